//! Named and tabulated spectra: CIE standard illuminant D65, and [`named`] look-up. The
//! conductor IOR tables (η, k) are in [`crate::ior`].

use crate::cie::{lerp_table, TABLE_LEN, TABLE_STEP_NM};
use crate::{Spectrum, CIE_Y_INTEGRAL, LAMBDA_MIN_NM};
use colorbox::tables::cie_1931_xyz as cmf;

/// A spectrum tabulated at regular spacing, linearly interpolated, zero outside its range.
#[derive(Debug, PartialEq)]
pub struct Tabulated {
    /// Name, as given to [`named`].
    pub name: &'static str,
    /// Wavelength of `values[0]`, nm.
    pub lambda_min_nm: f32,
    /// Spacing, nm.
    pub step_nm: f32,
    /// Samples.
    pub values: &'static [f32],
}

impl Tabulated {
    /// Value at `lambda_nm` (linear interpolation; 0 outside the table).
    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        let x = (lambda_nm - self.lambda_min_nm) / self.step_nm;
        if x.is_nan() || x < 0.0 || x > (self.values.len() - 1) as f32 {
            return 0.0;
        }
        let i = (x as usize).min(self.values.len() - 2);
        let f = x - i as f32;
        self.values[i] + f * (self.values[i + 1] - self.values[i])
    }
}

// `D65_RAW`: shared with build.rs (the RGB table is fitted under the same illuminant).
include!("d65_raw.rs");

/// Exact `∫ a(λ) b(λ) dλ` of two piecewise-linear interpolants on the same 5 nm grid.
const fn product_integral(a: &[f32], b: &[f32]) -> f64 {
    let mut sum = 0.0f64;
    let mut i = 0;
    while i + 1 < a.len() {
        let (a0, a1, b0, b1) = (a[i] as f64, a[i + 1] as f64, b[i] as f64, b[i + 1] as f64);
        sum += a0 * b0 / 3.0 + (a0 * b1 + a1 * b0) / 6.0 + a1 * b1 / 3.0;
        i += 1;
    }
    sum * TABLE_STEP_NM as f64
}

/// D65 scaled so that its luminance `∫ D65 ȳ dλ / ∫ ȳ dλ` is exactly 1 for the interpolated
/// tables (then linear sRGB of D65 is (1, 1, 1) up to the tables' white point).
const D65_NORMALISED: [f32; TABLE_LEN] = {
    let k = CIE_Y_INTEGRAL as f64 / product_integral(&D65_RAW, cmf::Y);
    let mut t = [0.0f32; TABLE_LEN];
    let mut i = 0;
    while i < TABLE_LEN {
        t[i] = (D65_RAW[i] as f64 * k) as f32;
        i += 1;
    }
    t
};

/// The D65 table (luminance 1).
pub static D65: Tabulated = Tabulated {
    name: "d65",
    lambda_min_nm: LAMBDA_MIN_NM,
    step_nm: TABLE_STEP_NM,
    values: &D65_NORMALISED,
};

/// D65 at `lambda_nm`, normalised to luminance Y = 1.
#[inline]
pub fn d65(lambda_nm: f32) -> f32 {
    lerp_table(&D65_NORMALISED, lambda_nm)
}

/// A spectrum by name (case-insensitive): `"d65"`. `None` for unknown names.
/// (Conductor indices are pairs of spectra: [`crate::ior::conductor`].)
pub fn named(name: &str) -> Option<Spectrum> {
    match name.to_ascii_lowercase().as_str() {
        "d65" | "cie-d65" | "stdillum-d65" => Some(Spectrum::d65()),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cie::integrate_xyz;
    use crate::xyz_to_linear_srgb;

    #[test]
    fn d65_has_unit_luminance_and_srgb_white() {
        let xyz = integrate_xyz(&Spectrum::d65());
        // quadrature on a 0.25 nm grid of a piecewise-linear product: error < 1e-4
        assert!((xyz[1] - 1.0).abs() < 1e-3, "{xyz:?}");
        let rgb = xyz_to_linear_srgb(xyz);
        for c in rgb {
            // D65 from the 5 nm tables has chromaticity (0.3127, 0.3290) to 4 digits.
            assert!((c - 1.0).abs() < 0.01, "{rgb:?}");
        }
    }

    #[test]
    fn d65_table_values() {
        // relative shape kept: 560 nm is the reference point (100), 460 nm is 117.812
        assert!((d65(460.0) / d65(560.0) - 1.178_12).abs() < 1e-5);
        assert_eq!(d65(359.0), 0.0);
        assert_eq!(d65(831.0), 0.0);
        assert!(d65(830.0) > 0.0);
        assert_eq!(D65.eval(500.0), d65(500.0));
    }

    #[test]
    fn named_lookup() {
        assert!(matches!(named("D65"), Some(Spectrum::Tabulated { .. })));
        assert!(named("nonsense").is_none());
    }
}
