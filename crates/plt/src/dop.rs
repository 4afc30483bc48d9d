//! `plt render --dop FILE.png`: a degree-of-polarisation preview from `bdpt_plt`'s image-frame
//! Stokes layers `S0`…`S3`.
//!
//! Per pixel, of the luminance (Rec. 709 weights on the linear RGB of each layer; the Stokes
//! parameters add like intensities, so the luminance of each is their luminance-weighted sum):
//! DoP = √(S1² + S2² + S3²) / S0, clamped to [0, 1] (a pixel filter with negative lobes can push a
//! sum of physical Stokes vectors slightly outside the cone), and 0 where S0 ≤ 0 (no light). The
//! PNG's grey level is 255 · DoP (black: unpolarised, white: fully polarised), written through a
//! temporary file renamed into place ([`plt_image::write_png`]).

use anyhow::{bail, Context};
use plt_image::Image;
use plt_render::RenderResult;
use std::path::Path;

/// Rec. 709 / sRGB luminance weights of linear RGB.
const LUMINANCE: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// The degree of polarisation of each pixel (row-major), from the four Stokes layers.
pub fn degree(s: [&Image; 4]) -> Vec<f32> {
    let lum = |img: &Image, i: usize| -> f64 {
        let px = &img.data[i * img.channels..i * img.channels + 3];
        (0..3).map(|c| LUMINANCE[c] * px[c] as f64).sum()
    };
    (0..s[0].width * s[0].height)
        .map(|i| {
            let s0 = lum(s[0], i);
            let pol = (1..4).map(|k| lum(s[k], i).powi(2)).sum::<f64>().sqrt();
            if s0 > 0.0 && pol.is_finite() {
                (pol / s0).clamp(0.0, 1.0) as f32
            } else {
                0.0
            }
        })
        .collect()
}

/// Writes the preview of `result`'s Stokes layers to `out`.
pub fn write(out: &Path, result: &RenderResult) -> anyhow::Result<()> {
    let layer = |name: &str| -> anyhow::Result<&Image> {
        match result.layers.iter().find(|(n, _)| n == name) {
            Some((_, img)) if img.channels >= 3 => Ok(img),
            Some(_) => bail!("--dop: the Stokes layer {name} is not RGB"),
            None => {
                bail!("--dop: the render has no Stokes layer {name} (is the integrator bdpt_plt?)")
            }
        }
    };
    let s = [layer("S0")?, layer("S1")?, layer("S2")?, layer("S3")?];
    let dop = degree(s);
    // write_png sRGB-encodes colour: store the linear value whose encoding is 255 · DoP.
    let data = dop
        .iter()
        .flat_map(|&d| [plt_image::srgb_to_linear(d); 3])
        .collect();
    let image = Image::from_data(s[0].width, s[0].height, 3, data)?;
    plt_image::write_png(out, &image).with_context(|| format!("cannot write {}", out.display()))
}
