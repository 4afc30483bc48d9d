//! Reading EXR, PNG and JPEG files into a linear [`Image`].

use crate::{srgb_to_linear, Image};
use anyhow::{bail, Context, Result};
use std::io::Read;
use std::path::Path;

const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Reads an image file, recognised by its content (EXR magic number, else whatever the `image`
/// crate recognises: PNG, JPEG).
///
/// * EXR: the first valid layer at full resolution; channels `R, G, B` (missing ones are 0
///   when at least one is present), optional `A`, or luminance `Y` (replicated to RGB). Layer
///   prefixes (`diffuse.R`) are accepted when the bare names are absent. Half, float and uint
///   samples are converted to `f32` without any transfer function.
/// * PNG/JPEG: 8 or 16 bit; colour decoded from sRGB to linear, alpha kept linear; grey images
///   become RGB.
///
/// Errors name the file and what was wrong.
pub fn read_image(path: impl AsRef<Path>) -> Result<Image> {
    let path = path.as_ref();
    let mut magic = [0u8; 4];
    let n = std::fs::File::open(path)
        .with_context(|| format!("{}: cannot open image", path.display()))?
        .read(&mut magic)
        .with_context(|| format!("{}: cannot read image", path.display()))?;
    if n == 4 && magic == EXR_MAGIC {
        read_exr(path)
    } else {
        read_ldr(path)
    }
}

/// Reads the layer `layer` of an OpenEXR file: channels `layer.R`, `layer.G`, `layer.B` (and
/// `layer.A`), as [`write_exr_layers`](crate::write_exr_layers) writes them.
pub fn read_exr_layer(path: impl AsRef<Path>, layer: &str) -> Result<Image> {
    read_exr_channels(path.as_ref(), Some(layer))
}

fn read_exr(path: &Path) -> Result<Image> {
    read_exr_channels(path, None)
}

fn read_exr_channels(path: &Path, prefix: Option<&str>) -> Result<Image> {
    use exr::prelude::*;
    let img = read_first_flat_layer_from_file(path)
        .with_context(|| format!("{}: cannot read OpenEXR file", path.display()))?;
    let layer = &img.layer_data;
    let (width, height) = (layer.size.width(), layer.size.height());
    let chans = &layer.channel_data.list;
    for c in chans.iter() {
        if c.sampling != Vec2(1, 1) {
            bail!(
                "{}: channel {} is subsampled ({}x{}); only full-resolution channels are supported",
                path.display(),
                c.name,
                c.sampling.x(),
                c.sampling.y()
            );
        }
    }
    let names: Vec<String> = chans.iter().map(|c| c.name.to_string()).collect();
    // The channels of one layer: the named one; else the unnamed layer (bare `R`, `G`, …) when
    // it has colour, else the first layer-prefixed colour channel's layer ("diffuse.R").
    let colour = |n: &str| matches!(n, "R" | "G" | "B" | "Y");
    let prefix: String = match prefix {
        Some(p) => format!("{p}."),
        None if names.iter().any(|n| colour(n)) => String::new(),
        None => names
            .iter()
            .find_map(|n| {
                let (p, c) = n.rsplit_once('.')?;
                colour(c).then(|| format!("{p}."))
            })
            .unwrap_or_default(),
    };
    let find = |want: &str| -> Option<usize> {
        let full = format!("{prefix}{want}");
        names.iter().position(|n| *n == full)
    };
    let (r, g, b, a, y) = (find("R"), find("G"), find("B"), find("A"), find("Y"));
    let values = |i: usize| -> Vec<f32> { chans[i].sample_data.values_as_f32().collect() };
    let npix = width * height;
    let rgb: [Option<Vec<f32>>; 3] = if r.is_some() || g.is_some() || b.is_some() {
        [r.map(values), g.map(values), b.map(values)]
    } else if let Some(y) = y {
        let v = values(y);
        [Some(v.clone()), Some(v.clone()), Some(v)]
    } else {
        bail!(
            "{}: no colour channels: expected {}R, G, B (or Y), found {}",
            path.display(),
            if prefix.is_empty() {
                String::new()
            } else {
                format!("layer {}: ", prefix.trim_end_matches('.'))
            },
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        );
    };
    let alpha = a.map(values);
    let channels = if alpha.is_some() { 4 } else { 3 };
    let mut data = vec![0.0f32; npix * channels];
    for (c, plane) in rgb.iter().enumerate() {
        if let Some(plane) = plane {
            check_len(path, plane.len(), npix)?;
            for (p, v) in plane.iter().enumerate() {
                data[p * channels + c] = *v;
            }
        }
    }
    if let Some(plane) = &alpha {
        check_len(path, plane.len(), npix)?;
        for (p, v) in plane.iter().enumerate() {
            data[p * channels + 3] = *v;
        }
    }
    Ok(crate::Image {
        width,
        height,
        channels,
        data,
    })
}

fn check_len(path: &Path, got: usize, want: usize) -> Result<()> {
    if got != want {
        bail!(
            "{}: channel has {got} samples, expected {want}",
            path.display()
        );
    }
    Ok(())
}

fn read_ldr(path: &Path) -> Result<Image> {
    let dynimg = image::ImageReader::open(path)
        .with_context(|| format!("{}: cannot open image", path.display()))?
        .with_guessed_format()
        .with_context(|| format!("{}: cannot read image", path.display()))?
        .decode()
        .with_context(|| {
            format!(
                "{}: cannot decode image (expected OpenEXR, PNG or JPEG)",
                path.display()
            )
        })?;
    Ok(ldr_image(dynimg, true))
}

/// Decodes a PNG or JPEG image held in memory (a texture embedded in a glTF file), recognised by
/// its content; `name` says what it is in errors. With `srgb` the colour is decoded from sRGB to
/// linear as [`read_image`] does; without it the stored values are kept (data textures: roughness,
/// metalness, thickness). Alpha is always kept as stored.
pub fn read_image_bytes(bytes: &[u8], name: &str, srgb: bool) -> Result<Image> {
    let dynimg = image::ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .with_context(|| format!("{name}: cannot read image"))?
        .decode()
        .with_context(|| format!("{name}: cannot decode image (expected PNG or JPEG)"))?;
    Ok(ldr_image(dynimg, srgb))
}

fn ldr_image(dynimg: image::DynamicImage, srgb: bool) -> Image {
    let (width, height) = (dynimg.width() as usize, dynimg.height() as usize);
    let has_alpha = dynimg.color().has_alpha();
    let (channels, mut data) = if has_alpha {
        (4, dynimg.into_rgba32f().into_raw())
    } else {
        (3, dynimg.into_rgb32f().into_raw())
    };
    if srgb {
        for px in data.chunks_exact_mut(channels) {
            for v in &mut px[..3] {
                *v = srgb_to_linear(*v);
            }
        }
    }
    Image {
        width,
        height,
        channels,
        data,
    }
}
