//! `ldrfilm`: a low-dynamic-range film: the linear image is exposed, tonemapped and written as an
//! 8-bit PNG (or JPEG).
//!
//! Takes every parameter of [`hdrfilm`](super::hdrfilm) plus:
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `fileFormat` | string | `png` | `png` or `jpeg` |
//! | `tonemapMethod` | string | `gamma` | `gamma` (exposure + gamma curve) or `reinhard` |
//! | `gamma` | float | −1 | display gamma; −1 selects the sRGB transfer curve |
//! | `exposure` | float | 0 | exposure in f-stops (`gamma` method): values are scaled by 2^exposure |
//! | `key` | float | 0.18 | `reinhard`: the log-average luminance is mapped to `key` |
//! | `burn` | float | 0 | `reinhard`: 0 = no burn-out, 1 = the brightest pixel burns out |
//! | `pixelFormat` | string | `rgb` | `rgb`, `rgba` (alpha = coverage), `luminance` (grey), `luminanceAlpha` |
//!
//! ```xml
//! <film type="ldrfilm">
//!     <integer name="width" value="1024"/>
//!     <integer name="height" value="1024"/>
//!     <float name="gamma" value="2.2"/>
//!     <rfilter type="tent"/>
//! </film>
//! ```

use super::{common, Film, FilmKind, PixelFormat};
use plt_xml::{Error, Object, Result};

/// How an ldrfilm maps linear values to display values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tonemap {
    Gamma,
    Reinhard { key: f32, burn: f32 },
}

/// The ldrfilm's display settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LdrSettings {
    pub tonemap: Tonemap,
    /// Display gamma; negative selects the sRGB curve.
    pub gamma: f32,
    pub exposure: f32,
}

pub fn build(obj: &Object) -> Result<Film> {
    let p = &obj.props;
    let method = p.string("tonemapMethod", "gamma")?.to_ascii_lowercase();
    let key = p.float("key", 0.18)? as f32;
    let burn = p.float("burn", 0.0)? as f32;
    let tonemap = match method.as_str() {
        "gamma" => Tonemap::Gamma,
        "reinhard" => Tonemap::Reinhard {
            key,
            burn: burn.clamp(0.0, 1.0),
        },
        other => {
            return Err(Error::at(
                &obj.location,
                format!("tonemapMethod \"{other}\": expected gamma or reinhard"),
            ))
        }
    };
    let settings = LdrSettings {
        tonemap,
        gamma: p.float("gamma", -1.0)? as f32,
        exposure: p.float("exposure", 0.0)? as f32,
    };
    let formats = [
        PixelFormat::Luminance,
        PixelFormat::LuminanceAlpha,
        PixelFormat::Rgb,
        PixelFormat::Rgba,
    ];
    let film = common(obj, FilmKind::Ldr(settings), "png", &formats, false)?;
    if film.output.formats.len() > 1 {
        return Err(Error::at(
            &obj.location,
            "ldrfilm: pixelFormat takes a single format (lists are for hdrfilm's OpenEXR output)",
        ));
    }
    Ok(film)
}

impl LdrSettings {
    /// Tonemaps linear RGB pixels (`channels` values per pixel, the first three RGB) in place into
    /// *display-referred linear sRGB*: values that an sRGB-encoding PNG writer turns into exactly the
    /// display values Mitsuba's ldrfilm writes (its gamma curve is undone into sRGB's).
    pub fn apply(&self, data: &mut [f32], channels: usize) {
        let scale = match self.tonemap {
            Tonemap::Gamma => 2f32.powf(self.exposure),
            Tonemap::Reinhard { .. } => 1.0,
        };
        let (mut log_sum, mut max_lum, mut n) = (0.0f64, 0.0f32, 0usize);
        if let Tonemap::Reinhard { .. } = self.tonemap {
            for px in data.chunks_exact(channels) {
                let l = luminance(px);
                if l.is_finite() {
                    log_sum += (l.max(0.0) as f64 + 1e-3).ln();
                    max_lum = max_lum.max(l);
                    n += 1;
                }
            }
        }
        for px in data.chunks_exact_mut(channels) {
            let mut rgb = [px[0] * scale, px[1] * scale, px[2] * scale];
            if let Tonemap::Reinhard { key, burn } = self.tonemap {
                let log_avg = (log_sum / n.max(1) as f64).exp() as f32;
                let s = key / log_avg.max(1e-8);
                let l = luminance(&rgb);
                let lw = l * s;
                let white = (max_lum * s * (1.0 - burn)).max(1e-8);
                let ld = lw * (1.0 + lw / (white * white)) / (1.0 + lw);
                let f = if l > 0.0 { ld / l } else { 0.0 };
                rgb = rgb.map(|c| c * f);
            }
            for (c, v) in rgb.iter().enumerate() {
                let v = v.clamp(0.0, 1.0);
                px[c] = if self.gamma > 0.0 {
                    srgb_decode(v.powf(1.0 / self.gamma))
                } else {
                    v
                };
            }
        }
    }
}

fn luminance(px: &[f32]) -> f32 {
    0.212_671 * px[0] + 0.715_160 * px[1] + 0.072_169 * px[2]
}

/// sRGB display value → linear (so that an sRGB encoder reproduces the display value).
fn srgb_decode(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn srgb_encode(v: f32) -> f32 {
        if v <= 0.003_130_8 {
            v * 12.92
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        }
    }

    /// With gamma 2.2 the value an sRGB PNG writer produces equals v^(1/2.2); with exposure 1 the
    /// input is doubled first; gamma −1 leaves linear values for the sRGB writer.
    #[test]
    fn gamma_and_exposure() {
        let s = LdrSettings {
            tonemap: Tonemap::Gamma,
            gamma: 2.2,
            exposure: 1.0,
        };
        let mut px = [0.1f32, 0.2, 0.7];
        s.apply(&mut px, 3);
        let expect = [0.2f32, 0.4, 1.0].map(|v: f32| v.powf(1.0 / 2.2));
        for c in 0..3 {
            assert!((srgb_encode(px[c]) - expect[c]).abs() < 1e-4, "{c}");
        }
        let s = LdrSettings {
            tonemap: Tonemap::Gamma,
            gamma: -1.0,
            exposure: 0.0,
        };
        let mut px = [0.25f32, 0.5, 2.0];
        s.apply(&mut px, 3);
        assert_eq!(px, [0.25, 0.5, 1.0]);
    }
}
