//! Writing EXR and PNG files atomically: a temporary file in the destination directory,
//! renamed over the path when complete (removed on any error).

use crate::{linear_to_srgb, Image};
use anyhow::{bail, Context, Result};
use std::io::{BufWriter, Write};
use std::path::Path;

/// Writes to a temporary file next to `path` with `body`, then renames it to `path`.
pub(crate) fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<&mut std::fs::File>) -> Result<()>,
) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .with_context(|| format!("{}: not a file path", path.display()))?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // A temporary file is private (0600) by default; the finished image should have the permissions
    // of any file the user creates (0666 less the umask).
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder.tempfile_in(dir).with_context(|| {
        format!(
            "{}: cannot create a temporary file in {}",
            path.display(),
            dir.display()
        )
    })?;
    {
        let mut w = BufWriter::new(tmp.as_file_mut());
        body(&mut w).with_context(|| format!("{}: cannot write image", path.display()))?;
        w.flush()
            .with_context(|| format!("{}: cannot write image", path.display()))?;
    }
    tmp.as_file().sync_all().ok();
    // On error `persist` hands the temp file back; dropping it deletes it.
    tmp.persist(path).map_err(|e| e.error).with_context(|| {
        format!(
            "{}: cannot move the finished image into place",
            path.display()
        )
    })?;
    Ok(())
}

/// Writes a float OpenEXR file (channels R, G, B, and A for 4-channel images; ZIP compressed).
pub fn write_exr(path: impl AsRef<Path>, img: &Image) -> Result<()> {
    write_exr_layers(path, img, &[])
}

/// Writes a float OpenEXR file holding `img` as the unnamed layer (R, G, B[, A]) and every
/// `(name, image)` of `layers` as channels `name.R`, `name.G`, … of the same part: the OpenEXR
/// layer convention that viewers (tev, Nuke, `exrheader`) show as layers. All images must have
/// the size of `img`; names must be distinct, non-empty and free of whitespace.
pub fn write_exr_layers(
    path: impl AsRef<Path>,
    img: &Image,
    layers: &[(String, Image)],
) -> Result<()> {
    use exr::prelude::*;
    let path = path.as_ref();
    img.validate()
        .with_context(|| format!("{}: cannot write image", path.display()))?;
    let mut seen = std::collections::HashSet::new();
    for (name, l) in layers {
        l.validate()
            .with_context(|| format!("{}: cannot write layer {name}", path.display()))?;
        if (l.width, l.height) != (img.width, img.height) {
            bail!(
                "{}: layer {name} is {}x{}, the image {}x{}",
                path.display(),
                l.width,
                l.height,
                img.width,
                img.height
            );
        }
        if name.is_empty() || name.chars().any(char::is_whitespace) || !seen.insert(name) {
            bail!("{}: bad or repeated layer name {name:?}", path.display());
        }
    }
    let mut list: SmallVec<[AnyChannel<FlatSamples>; 4]> = SmallVec::new();
    let mut add = |prefix: &str, im: &crate::Image| {
        for (c, name) in ["R", "G", "B", "A"].iter().enumerate().take(im.channels) {
            let plane: Vec<f32> = im.data.chunks_exact(im.channels).map(|px| px[c]).collect();
            let mut ch = AnyChannel::new(
                Text::from(format!("{prefix}{name}").as_str()),
                FlatSamples::F32(plane),
            );
            ch.quantize_linearly = c == 3;
            list.push(ch);
        }
    };
    add("", img);
    for (name, l) in layers {
        add(&format!("{name}."), l);
    }
    let layer = Layer::new(
        (img.width, img.height),
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list),
    );
    let exr_img = exr::image::Image::from_layer(layer);
    write_atomically(path, |w| {
        exr_img.write().to_buffered(w).map_err(anyhow::Error::from)
    })
}

/// Writes an 8-bit PNG: colour sRGB-encoded, alpha (4-channel images) linear; values clamped to
/// [0, 1], NaN written as 0.
pub fn write_png(path: impl AsRef<Path>, img: &Image) -> Result<()> {
    use image::ImageEncoder;
    let path = path.as_ref();
    img.validate()
        .with_context(|| format!("{}: cannot write image", path.display()))?;
    let (Ok(w), Ok(h)) = (u32::try_from(img.width), u32::try_from(img.height)) else {
        bail!(
            "{}: image too large for PNG ({}x{})",
            path.display(),
            img.width,
            img.height
        );
    };
    let quantise = |v: f32| -> u8 {
        if v.is_nan() {
            0
        } else {
            (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
        }
    };
    let bytes: Vec<u8> = img
        .data
        .chunks_exact(img.channels)
        .flat_map(|px| {
            let mut out = [0u8; 4];
            for c in 0..img.channels {
                out[c] = if c < 3 {
                    quantise(linear_to_srgb(px[c]))
                } else {
                    quantise(px[c])
                };
            }
            out.into_iter().take(img.channels)
        })
        .collect();
    let color = if img.channels == 4 {
        image::ExtendedColorType::Rgba8
    } else {
        image::ExtendedColorType::Rgb8
    };
    write_atomically(path, |out| {
        image::codecs::png::PngEncoder::new(out)
            .write_image(&bytes, w, h, color)
            .map_err(anyhow::Error::from)
    })
}

/// Writes `.exr` or `.png` by the path's extension (case-insensitive); other extensions are an
/// error.
pub fn write_image(path: impl AsRef<Path>, img: &Image) -> Result<()> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("exr") => write_exr(path, img),
        Some("png") => write_png(path, img),
        _ => bail!(
            "{}: unknown image format; expected a .exr or .png file name",
            path.display()
        ),
    }
}
