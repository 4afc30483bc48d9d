//! `checkerboard`: Mitsuba 0.6's procedural two-colour checkerboard.
//!
//! After the [`super::UvTransform`], with `x = ⌊2u⌋ mod 2` and `y = ⌊2v⌋ mod 2` (C++ `int`
//! truncation towards zero, then a non-negative modulo, exactly as Mitsuba 0.6's
//! `Checkerboard::eval`), the texture is `color0` where `x == y` and `color1` elsewhere: each
//! unit square of uv holds 2 × 2 patches.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `color0`, `color1` | spectrum | 0.4, 0.2 | the two patch colours |
//! | `uscale`, `vscale`, `uvscale`, `uoffset`, `voffset` | float | 1, 1, 1, 0, 0 | see [`super::UvTransform`] |
//!
//! ```xml
//! <texture type="checkerboard" name="reflectance">
//!     <rgb name="color0" value="0.4"/>
//!     <rgb name="color1" value="0.2"/>
//!     <float name="uscale" value="10"/>
//!     <float name="vscale" value="10"/>
//! </texture>
//! ```

use super::{spectrum_param_opt, Texture, UvTransform};
use crate::BuildCache;
use glam::Vec2;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Object, Result};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct Checkerboard {
    pub color0: Spectrum,
    pub color1: Spectrum,
    pub uv: UvTransform,
}

impl Checkerboard {
    /// True where `color0` shows (Mitsuba 0.6's test, including its truncation towards zero).
    #[inline]
    pub fn is_color0(&self, uv: Vec2) -> bool {
        let uv = self.uv.apply(uv);
        if !uv.is_finite() {
            return false;
        }
        // `as i64` truncates towards zero like C++'s `(int)`; rem_euclid is math::modulo.
        let x = ((uv.x * 2.0) as i64).rem_euclid(2);
        let y = ((uv.y * 2.0) as i64).rem_euclid(2);
        x == y
    }

    #[inline]
    pub fn eval<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        if self.is_color0(uv) {
            self.color0.sample(wl)
        } else {
            self.color1.sample(wl)
        }
    }
}

/// Builds a `checkerboard` texture.
pub fn build(obj: &Object, _cache: &mut BuildCache) -> Result<Texture> {
    let props = &obj.props;
    let color0 = spectrum_param_opt(props, "color0")?.unwrap_or(Spectrum::constant(0.4));
    let color1 = spectrum_param_opt(props, "color1")?.unwrap_or(Spectrum::constant(0.2));
    let uv = UvTransform::from_props(props)?;
    Ok(Texture::Checkerboard(Arc::new(Checkerboard {
        color0,
        color1,
        uv,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn board(uv: UvTransform) -> Checkerboard {
        Checkerboard {
            color0: Spectrum::constant(0.4),
            color1: Spectrum::constant(0.2),
            uv,
        }
    }

    #[test]
    fn pattern_at_known_uv() {
        let b = board(UvTransform::default());
        // (⌊2u⌋, ⌊2v⌋) parities: equal → color0
        assert!(b.is_color0(Vec2::new(0.1, 0.1))); // (0, 0)
        assert!(!b.is_color0(Vec2::new(0.6, 0.1))); // (1, 0)
        assert!(!b.is_color0(Vec2::new(0.1, 0.6))); // (0, 1)
        assert!(b.is_color0(Vec2::new(0.6, 0.6))); // (1, 1)
        assert!(b.is_color0(Vec2::new(1.1, 1.1))); // (2, 2) → (0, 0)
                                                   // truncation towards zero: u ∈ (−0.5, 0.5) all map to x = 0 (a double-width patch),
                                                   // as in Mitsuba 0.6
        assert!(b.is_color0(Vec2::new(-0.3, 0.1)));
        assert!(!b.is_color0(Vec2::new(-0.7, 0.1))); // (int)(−1.4) = −1 → 1
        let w = SampledWavelengths::<4>::sample_uniform(0.5);
        assert_eq!(b.eval(Vec2::new(0.1, 0.1), &w)[0], 0.4);
        assert_eq!(b.eval(Vec2::new(0.6, 0.1), &w)[2], 0.2);
        assert_eq!(b.eval(Vec2::NAN, &w)[0], 0.2);
    }

    #[test]
    fn uv_scale_and_offset() {
        // uscale 10: patches 0.05 wide in u
        let b = board(UvTransform {
            scale: Vec2::new(10.0, 1.0),
            offset: Vec2::ZERO,
        });
        assert!(b.is_color0(Vec2::new(0.01, 0.1)));
        assert!(!b.is_color0(Vec2::new(0.06, 0.1)));
        // offset 0.5 in u shifts by one patch
        let c = board(UvTransform {
            scale: Vec2::ONE,
            offset: Vec2::new(0.5, 0.0),
        });
        assert!(!c.is_color0(Vec2::new(0.1, 0.1)));
    }
}
