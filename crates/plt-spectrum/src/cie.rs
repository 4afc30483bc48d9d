//! CIE 1931 2° colour matching functions, spectrum → XYZ, and XYZ ↔ linear sRGB.
//!
//! The matching functions are the `colorbox` crate's 5 nm tables over 360–830 nm, linearly
//! interpolated (zero outside). XYZ is normalised by `∫ȳ dλ` ([`CIE_Y_INTEGRAL`]) so that a
//! constant spectrum of 1 has Y = 1, and [D65](crate::named::d65) (normalised to Y = 1) maps to
//! linear sRGB (1, 1, 1).

use crate::{SampledSpectrum, SampledWavelengths, Spectrum, LAMBDA_MAX_NM, LAMBDA_MIN_NM};
use colorbox::tables::cie_1931_xyz as cmf;

/// Spacing of the tables, nm.
pub const TABLE_STEP_NM: f32 = 5.0;
/// Number of table entries (360, 365, …, 830 nm).
pub const TABLE_LEN: usize = 95;

/// `∫ ȳ(λ) dλ` over the linearly interpolated table, in nm (≈ 106.857).
pub const CIE_Y_INTEGRAL: f32 = trapezoid(cmf::Y);

const _: () = assert!(cmf::X.len() == TABLE_LEN && cmf::Y.len() == TABLE_LEN);
const _: () = assert!(cmf::Z.len() == TABLE_LEN);
const _: () = assert!(cmf::MIN_WAVELENGTH == LAMBDA_MIN_NM && cmf::MAX_WAVELENGTH == LAMBDA_MAX_NM);

/// Exact integral of the piecewise-linear interpolant of a 5 nm table (trapezoid rule).
pub(crate) const fn trapezoid(t: &[f32]) -> f32 {
    let mut sum = 0.0f64;
    let mut i = 0;
    while i + 1 < t.len() {
        sum += 0.5 * (t[i] as f64 + t[i + 1] as f64);
        i += 1;
    }
    (sum * TABLE_STEP_NM as f64) as f32
}

/// Linear interpolation in a table sampled every 5 nm from 360 nm; 0 outside [360, 830] nm
/// (and for NaN).
#[inline]
pub(crate) fn lerp_table(t: &[f32], lambda_nm: f32) -> f32 {
    let x = (lambda_nm - LAMBDA_MIN_NM) / TABLE_STEP_NM;
    if x.is_nan() || x < 0.0 || x > (t.len() - 1) as f32 {
        return 0.0;
    }
    let i = (x as usize).min(t.len() - 2);
    let f = x - i as f32;
    t[i] + f * (t[i + 1] - t[i])
}

/// x̄(λ).
#[inline]
pub fn x_bar(lambda_nm: f32) -> f32 {
    lerp_table(cmf::X, lambda_nm)
}
/// ȳ(λ).
#[inline]
pub fn y_bar(lambda_nm: f32) -> f32 {
    lerp_table(cmf::Y, lambda_nm)
}
/// z̄(λ).
#[inline]
pub fn z_bar(lambda_nm: f32) -> f32 {
    lerp_table(cmf::Z, lambda_nm)
}

/// Monte Carlo estimate of XYZ from one set of sampled wavelengths:
/// `X = (1/N) Σᵢ s(λᵢ) x̄(λᵢ) / pdf(λᵢ) / ∫ȳ`, terms with pdf 0 (terminated secondaries) left
/// out. Unbiased; a constant spectrum 1 gives an expected Y of 1. For many spectra at the same
/// wavelengths, [`XyzWeights`] looks the matching functions up once.
#[inline]
pub fn to_xyz<const N: usize>(s: &SampledSpectrum<N>, wl: &SampledWavelengths<N>) -> [f32; 3] {
    XyzWeights::new(wl).to_xyz(s)
}

/// The matching functions and densities at one set of sampled wavelengths, for converting many
/// spectra at those wavelengths (bdpt adds a contribution per strategy): [`XyzWeights::to_xyz`]
/// is [`to_xyz`], bit for bit, without its table lookups.
#[derive(Clone, Copy, Debug)]
pub struct XyzWeights<const N: usize> {
    /// x̄, ȳ, z̄ at each wavelength.
    cmf: [[f32; 3]; N],
    pdf: [f32; N],
}

impl<const N: usize> XyzWeights<N> {
    #[inline]
    pub fn new(wl: &SampledWavelengths<N>) -> Self {
        let pdf = wl.pdf();
        let mut cmf = [[0.0f32; 3]; N];
        for (i, c) in cmf.iter_mut().enumerate() {
            let l = wl.lambda(i);
            *c = [x_bar(l), y_bar(l), z_bar(l)];
        }
        XyzWeights {
            cmf,
            pdf: std::array::from_fn(|i| pdf[i]),
        }
    }

    /// [`to_xyz`] of `s`.
    #[inline]
    pub fn to_xyz(&self, s: &SampledSpectrum<N>) -> [f32; 3] {
        let mut xyz = [0.0f32; 3];
        for i in 0..N {
            if self.pdf[i] == 0.0 {
                continue;
            }
            let w = s[i] / self.pdf[i];
            xyz[0] += w * self.cmf[i][0];
            xyz[1] += w * self.cmf[i][1];
            xyz[2] += w * self.cmf[i][2];
        }
        let k = 1.0 / (N as f32 * CIE_Y_INTEGRAL);
        xyz.map(|v| v * k)
    }
}

/// Deterministic XYZ of a whole spectrum by midpoint quadrature on a 0.25 nm grid (f64
/// accumulation), with the same normalisation as [`to_xyz`]. For tests, light power and
/// precomputation — not for per-sample use.
pub fn integrate_xyz(s: &Spectrum) -> [f32; 3] {
    const STEPS: usize = 4 * 470;
    let h = (LAMBDA_MAX_NM - LAMBDA_MIN_NM) as f64 / STEPS as f64;
    let mut xyz = [0.0f64; 3];
    for k in 0..STEPS {
        let l = (LAMBDA_MIN_NM as f64 + (k as f64 + 0.5) * h) as f32;
        let v = s.eval(l) as f64;
        xyz[0] += v * x_bar(l) as f64;
        xyz[1] += v * y_bar(l) as f64;
        xyz[2] += v * z_bar(l) as f64;
    }
    xyz.map(|v| (v * h / CIE_Y_INTEGRAL as f64) as f32)
}

/// The linear sRGB colour of a reflectance spectrum seen under D65 (the illuminant sRGB and the
/// RGB upsampling are defined for): `XYZ(s · D65)` → sRGB, so the constant 1 is (1, 1, 1) and an
/// RGB albedo round-trips. Precomputation only (1 nm steps).
pub fn reflectance_to_linear_srgb(s: &Spectrum) -> [f32; 3] {
    let mut xyz = [0.0f64; 3];
    let mut norm = 0.0f64;
    for k in 0..=470 {
        let l = LAMBDA_MIN_NM + k as f32;
        let w = if k == 0 || k == 470 { 0.5 } else { 1.0 };
        let d = crate::named::d65(l) as f64 * w;
        let v = s.eval(l) as f64 * d;
        xyz[0] += v * x_bar(l) as f64;
        xyz[1] += v * y_bar(l) as f64;
        xyz[2] += v * z_bar(l) as f64;
        norm += d * y_bar(l) as f64;
    }
    xyz_to_linear_srgb(xyz.map(|v| (v / norm) as f32))
}

/// XYZ → linear sRGB (Rec. 709 primaries, D65 white; IEC 61966-2-1 matrix).
pub const XYZ_TO_SRGB: [[f32; 3]; 3] = [
    [3.240_454_2, -1.537_138_5, -0.498_531_4],
    [-0.969_266, 1.876_010_8, 0.041_556],
    [0.055_643_4, -0.204_025_9, 1.057_225_2],
];

/// Linear sRGB → XYZ (inverse of [`XYZ_TO_SRGB`]).
pub const SRGB_TO_XYZ: [[f32; 3]; 3] = [
    [0.412_456_4, 0.357_576_1, 0.180_437_5],
    [0.212_672_9, 0.715_152_2, 0.072_175],
    [0.019_333_9, 0.119_192, 0.950_304_1],
];

#[inline]
fn mat_vec(m: &[[f32; 3]; 3], v: [f32; 3]) -> [f32; 3] {
    [0, 1, 2].map(|r| m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2])
}

/// XYZ → linear sRGB.
#[inline]
pub fn xyz_to_linear_srgb(xyz: [f32; 3]) -> [f32; 3] {
    mat_vec(&XYZ_TO_SRGB, xyz)
}

/// Linear sRGB → XYZ.
#[inline]
pub fn linear_srgb_to_xyz(rgb: [f32; 3]) -> [f32; 3] {
    mat_vec(&SRGB_TO_XYZ, rgb)
}

#[cfg(test)]
mod reflectance_tests {
    use super::*;
    use crate::RgbIntent;

    #[test]
    fn rgb_albedos_round_trip_under_d65() {
        let white = reflectance_to_linear_srgb(&Spectrum::constant(1.0));
        for c in white {
            assert!((c - 1.0).abs() < 0.01, "{white:?}");
        }
        for rgb in [[0.25f32, 0.29, 0.54], [0.9, 0.1, 0.05], [0.5, 0.5, 0.5]] {
            let back = reflectance_to_linear_srgb(&Spectrum::from_rgb(rgb, RgbIntent::Albedo));
            for i in 0..3 {
                assert!((back[i] - rgb[i]).abs() < 0.01, "{rgb:?} → {back:?}");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cached weights give the estimator's formula bit for bit, terminated secondaries
    /// (pdf 0) left out.
    #[test]
    fn xyz_weights_equal_the_formula_bit_for_bit() {
        let mut wl = SampledWavelengths::<4>::sample_visible(0.37);
        let s = SampledSpectrum::new([0.3, 1.7, 0.02, 5.0]);
        let formula = |wl: &SampledWavelengths<4>| {
            let (pdf, mut xyz) = (wl.pdf(), [0.0f32; 3]);
            for i in (0..4).filter(|&i| pdf[i] != 0.0) {
                let (l, w) = (wl.lambda(i), s[i] / pdf[i]);
                xyz[0] += w * x_bar(l);
                xyz[1] += w * y_bar(l);
                xyz[2] += w * z_bar(l);
            }
            xyz.map(|v| (v * (1.0 / (4.0 * CIE_Y_INTEGRAL))).to_bits())
        };
        let bits = |v: [f32; 3]| v.map(f32::to_bits);
        assert_eq!(bits(XyzWeights::new(&wl).to_xyz(&s)), formula(&wl));
        assert_eq!(bits(to_xyz(&s, &wl)), formula(&wl));
        wl.terminate_secondary();
        assert_eq!(bits(XyzWeights::new(&wl).to_xyz(&s)), formula(&wl));
        assert_ne!(
            formula(&wl),
            bits(to_xyz(&s, &SampledWavelengths::sample_visible(0.37)))
        );
    }

    #[test]
    fn y_integral_matches_published_value() {
        // pbrt-v4's CIE_Y_integral (1 nm table) is 106.856895; the 5 nm table's trapezoid
        // integral agrees to < 0.05 %.
        assert!(
            (CIE_Y_INTEGRAL - 106.856_895).abs() < 0.05,
            "{CIE_Y_INTEGRAL}"
        );
    }

    #[test]
    fn matching_functions_at_table_points_and_outside() {
        assert_eq!(y_bar(555.0), cmf::Y[39]);
        assert!((y_bar(557.5) - 0.5 * (cmf::Y[39] + cmf::Y[40])).abs() < 1e-6);
        assert_eq!(x_bar(359.0), 0.0);
        assert_eq!(z_bar(831.0), 0.0);
        assert_eq!(y_bar(f32::NAN), 0.0);
        assert!(x_bar(LAMBDA_MIN_NM).is_finite() && x_bar(LAMBDA_MAX_NM).is_finite());
        assert!(y_bar(LAMBDA_MAX_NM) > 0.0);
    }

    #[test]
    fn matrices_are_inverse() {
        for c in [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.3, 0.5, 0.9],
        ] {
            let back = xyz_to_linear_srgb(linear_srgb_to_xyz(c));
            for k in 0..3 {
                // both matrices have 7 significant digits
                assert!((back[k] - c[k]).abs() < 1e-5, "{c:?} -> {back:?}");
            }
        }
        // sRGB white (1, 1, 1) has Y = 1.
        assert!((linear_srgb_to_xyz([1.0; 3])[1] - 1.0).abs() < 1e-6);
    }

    #[test]
    fn constant_one_has_y_one_exactly_by_quadrature() {
        let xyz = integrate_xyz(&Spectrum::constant(1.0));
        // midpoint rule on a piecewise-linear ȳ is exact except at the 95 kinks: < 1e-5.
        assert!((xyz[1] - 1.0).abs() < 1e-4, "{xyz:?}");
    }

    /// xorshift32 uniform numbers in [0, 1) (deterministic, no dependency).
    fn uniforms(n: usize) -> impl Iterator<Item = f32> {
        let mut x = 0x9E37_79B9u32;
        (0..n).map(move |_| {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            (x >> 8) as f32 / (1u32 << 24) as f32
        })
    }

    #[test]
    fn constant_one_has_y_one_by_monte_carlo() {
        // Independent hero samples: the estimator's mean must be within 4 standard errors
        // (σ/√M, σ measured from the same samples) of 1, and its standard error small.
        let m = 20_000;
        let ys: Vec<f64> = uniforms(m)
            .map(|u| {
                let wl = SampledWavelengths::<4>::sample_uniform(u);
                to_xyz(&SampledSpectrum::splat(1.0), &wl)[1] as f64
            })
            .collect();
        let mean = ys.iter().sum::<f64>() / m as f64;
        let var = ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (m - 1) as f64;
        let se = (var / m as f64).sqrt();
        assert!(
            (mean - 1.0).abs() < 4.0 * se,
            "mean {mean}, standard error {se}"
        );
        assert!(se < 0.01, "{se}");
        // Stratified over u, the same estimator converges much faster (error ≪ 1e-3).
        let strat = (0..4096)
            .map(|k| {
                let wl = SampledWavelengths::<4>::sample_uniform((k as f32 + 0.5) / 4096.0);
                to_xyz(&SampledSpectrum::splat(1.0), &wl)[1] as f64
            })
            .sum::<f64>()
            / 4096.0;
        assert!((strat - 1.0).abs() < 1e-3, "{strat}");
    }

    #[test]
    fn terminated_secondary_estimate_is_unbiased() {
        let m = 4096;
        let mut y = 0.0f64;
        for k in 0..m {
            let mut wl = SampledWavelengths::<4>::sample_uniform((k as f32 + 0.5) / m as f32);
            wl.terminate_secondary();
            y += to_xyz(&SampledSpectrum::splat(1.0), &wl)[1] as f64;
        }
        // Single hero per sample, stratified over u: a midpoint rule on ȳ, error ≪ 1 %.
        assert!((y / m as f64 - 1.0).abs() < 0.01, "{}", y / m as f64);
    }
}
