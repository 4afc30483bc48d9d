//! `gridtexture`: Mitsuba 0.6's procedural grid of lines.
//!
//! After the [`super::UvTransform`], with `x = u − ⌊u⌋` and `y = v − ⌊v⌋` each shifted into
//! `(−½, ½]`, the texture is `color1` where `|x| < lineWidth` or `|y| < lineWidth` (the lines,
//! on integer uv) and `color0` elsewhere. Not filtered (as in Mitsuba 0.6).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `color0` | spectrum | 0.2 | background |
//! | `color1` | spectrum | 0.4 | lines |
//! | `lineWidth` | float | 0.01 | line half-width in uv |
//! | `uscale`, `vscale`, `uvscale`, `uoffset`, `voffset` | float | 1, 1, 1, 0, 0 | see [`super::UvTransform`] |
//!
//! ```xml
//! <texture type="gridtexture" name="reflectance">
//!     <rgb name="color0" value="0.1"/>
//!     <rgb name="color1" value="0.8"/>
//!     <float name="lineWidth" value="0.02"/>
//! </texture>
//! ```

use super::{spectrum_param_opt, Texture, UvTransform};
use crate::BuildCache;
use glam::Vec2;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Object, Result};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct GridTexture {
    pub color0: Spectrum,
    pub color1: Spectrum,
    pub line_width: f32,
    pub uv: UvTransform,
}

impl GridTexture {
    /// True on a line (Mitsuba 0.6's test).
    #[inline]
    pub fn is_line(&self, uv: Vec2) -> bool {
        let uv = self.uv.apply(uv);
        if !uv.is_finite() {
            return false;
        }
        let shift = |t: f32| {
            let x = t - t.floor();
            if x > 0.5 {
                x - 1.0
            } else {
                x
            }
        };
        shift(uv.x).abs() < self.line_width || shift(uv.y).abs() < self.line_width
    }

    #[inline]
    pub fn eval<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        if self.is_line(uv) {
            self.color1.sample(wl)
        } else {
            self.color0.sample(wl)
        }
    }

    /// The fraction of a uv cell covered by lines (Mitsuba's `getAverage` weights).
    pub fn line_fraction(&self) -> f32 {
        let interior = (1.0 - 2.0 * self.line_width).max(0.0);
        1.0 - interior * interior
    }
}

/// Builds a `gridtexture`.
pub fn build(obj: &Object, _cache: &mut BuildCache) -> Result<Texture> {
    let props = &obj.props;
    let color0 = spectrum_param_opt(props, "color0")?.unwrap_or(Spectrum::constant(0.2));
    let color1 = spectrum_param_opt(props, "color1")?.unwrap_or(Spectrum::constant(0.4));
    let line_width = props.float("lineWidth", 0.01)? as f32;
    let uv = UvTransform::from_props(props)?;
    Ok(Texture::Grid(Arc::new(GridTexture {
        color0,
        color1,
        line_width,
        uv,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_on_integer_uv() {
        let g = GridTexture {
            color0: Spectrum::constant(0.2),
            color1: Spectrum::constant(0.4),
            line_width: 0.05,
            uv: UvTransform::default(),
        };
        assert!(g.is_line(Vec2::new(0.02, 0.5)));
        assert!(g.is_line(Vec2::new(0.5, 0.97)));
        assert!(g.is_line(Vec2::new(-1.03, 0.5)));
        assert!(!g.is_line(Vec2::new(0.5, 0.5)));
        assert!(!g.is_line(Vec2::new(0.06, 0.94)));
        let w = SampledWavelengths::<4>::sample_uniform(0.5);
        assert_eq!(g.eval(Vec2::new(0.5, 0.5), &w)[0], 0.2);
        assert!((g.line_fraction() - (1.0 - 0.81)).abs() < 1e-6);
    }
}
