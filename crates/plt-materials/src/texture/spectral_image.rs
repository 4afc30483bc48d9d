//! [`SpectralImage`]: an image whose texels are upsampled to spectra once, at load, and
//! interpolated as spectra (the environment map's representation; `bitmap` filters RGB instead,
//! see [`super::mipmap`]).

use super::bitmap::{Texel, WrapMode};
use glam::Vec2;
use plt_image::Image;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// An image of texel spectra, row-major, top row first.
#[derive(Clone, Debug)]
pub struct SpectralImage {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Texel>,
    /// The largest linear RGB component of any texel (Mitsuba's `getMaximum`, for the BSDFs'
    /// energy-conservation check).
    pub max_rgb: f32,
    /// The mean linear luminance of the texels (Mitsuba's `getAverage().getLuminance()`, for
    /// the BSDFs' lobe-sampling weights).
    pub mean_luminance: f32,
}

impl SpectralImage {
    /// Upsamples every pixel of a linear RGB(A) image (alpha ignored); see [`Texel::from_rgb`].
    pub fn from_image(img: &Image, albedo: bool) -> SpectralImage {
        let (w, h, c) = (img.width, img.height, img.channels);
        let max_rgb = (0..w * h)
            .flat_map(|i| img.data[i * c..i * c + c.min(3)].iter().copied())
            .filter(|v| !v.is_nan())
            .fold(0.0f32, f32::max);
        let lum_sum: f64 = (0..w * h)
            .map(|i| {
                let p = &img.data[i * c..];
                let rgb = if c >= 3 {
                    [p[0], p[1], p[2]]
                } else {
                    [p[0]; 3]
                };
                (0..3)
                    .map(|k| (super::rgb::LUMINANCE[k] * rgb[k]) as f64)
                    .sum::<f64>()
            })
            .filter(|v| v.is_finite())
            .sum();
        let mean_luminance = (lum_sum / (w * h).max(1) as f64) as f32;
        let texels = (0..w * h)
            .map(|i| {
                let p = &img.data[i * c..];
                let rgb = if c >= 3 {
                    [p[0], p[1], p[2]]
                } else {
                    [p[0]; 3]
                };
                Texel::from_rgb(rgb, albedo)
            })
            .collect();
        SpectralImage {
            width: w,
            height: h,
            texels,
            max_rgb,
            mean_luminance,
        }
    }

    #[inline]
    pub fn texel(&self, x: i64, y: i64, wrap_u: WrapMode, wrap_v: WrapMode) -> Texel {
        let xi = match wrap_u.wrap(x, self.width) {
            Ok(i) => i,
            Err(v) => return Texel::constant(v),
        };
        let yi = match wrap_v.wrap(y, self.height) {
            Ok(i) => i,
            Err(v) => return Texel::constant(v),
        };
        self.texels[yi * self.width + xi]
    }

    /// Bilinear interpolation of the texel spectra at `uv` (texel centres at `(x + ½)/w`).
    /// Non-finite `uv` gives 0.
    pub fn eval_bilinear<const N: usize>(
        &self,
        uv: Vec2,
        wrap_u: WrapMode,
        wrap_v: WrapMode,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !uv.is_finite() {
            return SampledSpectrum::zero();
        }
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        let mut s = SampledSpectrum::zero();
        for (dx, dy, w) in [
            (0, 0, (1.0 - fx) * (1.0 - fy)),
            (1, 0, fx * (1.0 - fy)),
            (0, 1, (1.0 - fx) * fy),
            (1, 1, fx * fy),
        ] {
            if w > 0.0 {
                s += self.texel(xi + dx, yi + dy, wrap_u, wrap_v).sample(wl) * w;
            }
        }
        s
    }

    /// The texel containing `uv`.
    pub fn eval_nearest<const N: usize>(
        &self,
        uv: Vec2,
        wrap_u: WrapMode,
        wrap_v: WrapMode,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !uv.is_finite() {
            return SampledSpectrum::zero();
        }
        let x = (uv.x * self.width as f32).floor() as i64;
        let y = (uv.y * self.height as f32).floor() as i64;
        self.texel(x, y, wrap_u, wrap_v).sample(wl)
    }
}
