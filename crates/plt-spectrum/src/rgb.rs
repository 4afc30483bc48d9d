//! RGB → spectrum upsampling by Jakob & Hanika 2019, "A Low-Dimensional Function Space for
//! Efficient Spectral Upsampling" (Eq. 3: `s(λ) = ½ + x / (2√(1 + x²))`, `x = c₀λ² + c₁λ + c₂`).
//!
//! The coefficient table for linear sRGB (Rec. 709 primaries, D65) is optimised in this
//! crate's `build.rs` (`build/rgb2spec_opt.rs`: the `rgb2spec` optimiser with geometric
//! brightness knots and continuation, 32 × 32 chromaticity × 64 brightness knots per largest
//! channel), embedded with `include_bytes!`, and parsed once on first use
//! ([`rgb_upsampler`]). Nothing is optimised at render time.
//!
//! Intents (pbrt-v4's `RGBAlbedoSpectrum` / `RGBUnboundedSpectrum` / `RGBIlluminantSpectrum`):
//! * [`RgbIntent::Albedo`]: components clamped to [0, 1], spectrum in [0, 1].
//! * [`RgbIntent::Unbounded`]: `m = max(r, g, b)`, spectrum `2m · s_{rgb/2m}(λ)`.
//! * [`RgbIntent::Illuminant`]: the unbounded spectrum × D65 (luminance 1), so RGB (1, 1, 1)
//!   is D65 and renders as linear sRGB (1, 1, 1).

use std::sync::OnceLock;

/// How an RGB triple becomes a spectrum.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RgbIntent {
    /// Reflectance / transmittance: clamped to [0, 1].
    Albedo,
    /// Any non-negative quantity (e.g. a scattering coefficient).
    Unbounded,
    /// Emission: unbounded × D65.
    Illuminant,
}

/// Jakob–Hanika sigmoid polynomial in λ (nm): `s(λ) = S(c₀λ² + c₁λ + c₂)`, values in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RgbSigmoid {
    /// Polynomial coefficients (λ in nm), highest power first.
    pub c: [f32; 3],
}

impl RgbSigmoid {
    /// The constant spectrum `v ∈ [0, 1]` (exact; c₂ = ±∞ at 0 and 1).
    pub fn constant(v: f32) -> Self {
        let v = v.clamp(0.0, 1.0);
        Self {
            c: [0.0, 0.0, (v - 0.5) / (v * (1.0 - v)).sqrt()],
        }
    }

    /// Value at `lambda_nm`, in [0, 1].
    #[inline]
    pub fn eval(&self, lambda_nm: f32) -> f32 {
        let x = (self.c[0] * lambda_nm + self.c[1]) * lambda_nm + self.c[2];
        if x.is_infinite() {
            return if x > 0.0 { 1.0 } else { 0.0 };
        }
        if x.is_nan() {
            return 0.0;
        }
        0.5 + 0.5 * x / (1.0 + x * x).sqrt()
    }
}

/// Build statistics of the embedded table (`TABLE_BUILD_SECONDS`, `TABLE_WORST_DELTA_E`,
/// `TABLE_BYTES`).
pub mod table_stats {
    include!(concat!(env!("OUT_DIR"), "/srgb_jh19_stats.rs"));
}

/// The sRGB coefficient table: for the largest channel `l`, brightness `z = rgb[l]` (on
/// geometric knots) and chromaticity `x = rgb[l+1]/z`, `y = rgb[l+2]/z` (uniform knots),
/// the sigmoid coefficients; looked up with trilinear interpolation (as pbrt-v4 does).
pub struct RgbUpsampler {
    res_xy: usize,
    z_knots: Vec<f32>,
    data: Vec<f32>,
}

impl std::fmt::Debug for RgbUpsampler {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "RgbUpsampler {{ res_xy: {}, res_z: {} }}",
            self.res_xy,
            self.z_knots.len()
        )
    }
}

static TABLE_BYTES: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/srgb_jh19.table"));

/// Parses the table written by build.rs (header, knots, coefficients; little-endian).
fn parse_table(bytes: &[u8]) -> Option<RgbUpsampler> {
    let rest = bytes.strip_prefix(b"PLTJH19\0")?;
    let u32_at = |b: &[u8], i: usize| -> Option<usize> {
        Some(u32::from_le_bytes(b.get(4 * i..4 * i + 4)?.try_into().ok()?) as usize)
    };
    let (res_xy, res_z) = (u32_at(rest, 0)?, u32_at(rest, 1)?);
    let floats: Vec<f32> = rest[8..]
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    if res_xy < 2 || res_z < 2 || floats.len() != res_z + 3 * res_z * res_xy * res_xy * 3 {
        return None;
    }
    let (z, data) = floats.split_at(res_z);
    Some(RgbUpsampler {
        res_xy,
        z_knots: z.to_vec(),
        data: data.to_vec(),
    })
}

/// The process-wide sRGB upsampler (parsed from the embedded 2.4 MB table on first call).
pub fn rgb_upsampler() -> &'static RgbUpsampler {
    static UPSAMPLER: OnceLock<RgbUpsampler> = OnceLock::new();
    UPSAMPLER.get_or_init(|| {
        parse_table(TABLE_BYTES).expect("build.rs writes a well-formed RGB coefficient table")
    })
}

impl RgbUpsampler {
    /// Sigmoid for a linear sRGB reflectance; components clamped to [0, 1] (NaN → 0). Greys
    /// (r = g = b) are exact constants. A trilinear table look-up: cheap enough per texel.
    #[inline]
    pub fn albedo(&self, rgb: [f32; 3]) -> RgbSigmoid {
        let rgb = rgb.map(|v| if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) });
        if rgb[0] == rgb[1] && rgb[1] == rgb[2] {
            return RgbSigmoid::constant(rgb[0]);
        }
        RgbSigmoid { c: self.fetch(rgb) }
    }

    /// Trilinear look-up of the coefficients of an RGB triple in [0, 1]³ (not all equal).
    fn fetch(&self, rgb: [f32; 3]) -> [f32; 3] {
        let mut l = 0;
        for c in 1..3 {
            if rgb[c] >= rgb[l] {
                l = c;
            }
        }
        let z = rgb[l];
        let n = self.res_xy;
        let inv = if z > 0.0 { 1.0 / z } else { 0.0 };
        let cell = |v: f32| -> (usize, f32) {
            let x = (v * inv).clamp(0.0, 1.0) * (n - 1) as f32;
            let i = (x as usize).min(n - 2);
            (i, x - i as f32)
        };
        let (xi, fx) = cell(rgb[(l + 1) % 3]);
        let (yi, fy) = cell(rgb[(l + 2) % 3]);
        let zs = &self.z_knots;
        let zi = (zs.partition_point(|&k| k <= z).max(1) - 1).min(zs.len() - 2);
        let fz = ((z - zs[zi]) / (zs[zi + 1] - zs[zi])).clamp(0.0, 1.0);
        let at = |k: usize, j: usize, i: usize| ((((l * zs.len() + k) * n + j) * n) + i) * 3;
        let mut out = [0.0f32; 3];
        for (dk, wk) in [(0, 1.0 - fz), (1, fz)] {
            for (dj, wj) in [(0, 1.0 - fy), (1, fy)] {
                for (di, wi) in [(0, 1.0 - fx), (1, fx)] {
                    let w = wk * wj * wi;
                    if w == 0.0 {
                        continue;
                    }
                    let o = at(zi + dk, yi + dj, xi + di);
                    for (acc, v) in out.iter_mut().zip(&self.data[o..o + 3]) {
                        *acc += w * v;
                    }
                }
            }
        }
        out
    }

    /// `(sigmoid, scale)` for an unbounded linear sRGB value (negative and NaN components → 0):
    /// spectrum = `scale · sigmoid(λ)` with `scale = 2·max(r, g, b)` and the sigmoid fitted to
    /// `rgb / scale` (max component ½, away from the saturated sigmoid).
    #[inline]
    pub fn unbounded(&self, rgb: [f32; 3]) -> (RgbSigmoid, f32) {
        let rgb = rgb.map(|v| if v.is_nan() { 0.0 } else { v.max(0.0) });
        let m = rgb[0].max(rgb[1]).max(rgb[2]);
        if m <= 0.0 {
            return (RgbSigmoid::constant(0.0), 0.0);
        }
        if !m.is_finite() {
            // infinite input: an infinite flat spectrum rather than NaN coefficients
            return (RgbSigmoid::constant(1.0), f32::INFINITY);
        }
        let scale = 2.0 * m;
        (self.albedo(rgb.map(|v| v / scale)), scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sigmoid_limits_and_constants() {
        assert_eq!(RgbSigmoid::constant(0.0).eval(500.0), 0.0);
        assert_eq!(RgbSigmoid::constant(1.0).eval(500.0), 1.0);
        assert!((RgbSigmoid::constant(0.25).eval(700.0) - 0.25).abs() < 1e-6);
        let s = RgbSigmoid { c: [1e3, 0.0, 0.0] };
        assert!((s.eval(830.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn table_loads_and_lookups_are_bounded() {
        let up = rgb_upsampler();
        for rgb in [
            [0.2, 0.5, 0.9],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0],
            [5.0, -1.0, f32::NAN],
        ] {
            let s = up.albedo(rgb);
            for l in [360.0f32, 500.0, 830.0] {
                let v = s.eval(l);
                assert!((0.0..=1.0).contains(&v), "{rgb:?} λ={l}: {v}");
            }
        }
        assert_eq!(up.unbounded([0.0, -1.0, 0.0]).1, 0.0);
        assert_eq!(up.unbounded([3.0, 1.0, 0.5]).1, 6.0);
    }

    #[test]
    fn table_entries_reproduce_their_colours() {
        // At the knots no interpolation happens: the fit itself must reproduce the colour.
        // build.rs reports the worst CIELAB ΔE over all entries (TABLE_WORST_DELTA_E, < 1);
        // here every 3rd knot per axis, brightness ≥ 0.05, within 0.5 % of the largest
        // component (ΔE < 1 is ≈ 1 % in lightness at most; measured: all within 0.1 %).
        let up = rgb_upsampler();
        assert_eq!(up.z_knots.first(), Some(&0.0));
        assert_eq!(up.z_knots.last(), Some(&1.0));
        assert!(up.z_knots.windows(2).all(|w| w[0] < w[1]));
        let n = up.res_xy;
        for l in 0..3 {
            for &z in up.z_knots.iter().step_by(3).filter(|&&z| z >= 0.05) {
                for j in (0..n).step_by(3) {
                    for i in (0..n).step_by(3) {
                        let mut rgb = [0.0; 3];
                        rgb[l] = z;
                        rgb[(l + 1) % 3] = z * i as f32 / (n - 1) as f32;
                        rgb[(l + 2) % 3] = z * j as f32 / (n - 1) as f32;
                        let got = reflected(&up.albedo(rgb));
                        let err = (0..3).map(|k| (got[k] - rgb[k]).abs()).fold(0.0, f32::max);
                        assert!(err < 0.005 * z, "{rgb:?} -> {got:?}");
                    }
                }
            }
        }
    }

    /// What a reflectance reflects under D65, as linear sRGB (5 nm midpoint quadrature, f64).
    fn reflected(s: &RgbSigmoid) -> [f32; 3] {
        let mut xyz = [0.0f64; 3];
        for k in 0..940 {
            let l = 360.0 + (k as f32 + 0.5) * 0.5;
            let v = (s.eval(l) * crate::named::d65(l)) as f64 * 0.5;
            xyz[0] += v * crate::cie::x_bar(l) as f64;
            xyz[1] += v * crate::cie::y_bar(l) as f64;
            xyz[2] += v * crate::cie::z_bar(l) as f64;
        }
        crate::xyz_to_linear_srgb(xyz.map(|v| (v / crate::CIE_Y_INTEGRAL as f64) as f32))
    }

    #[test]
    fn round_trip_on_a_grid_of_colours() {
        // 11³ grid (squared, so denser in the dark), between the table's knots. Colours with
        // max m ≥ 0.1 round-trip within 1 % of m; darker ones within 1 % of m + 0.0015
        // absolute (measured on a 41³ grid: ≤ 1 % of m + 0.00104; dark saturated colours need
        // narrow sigmoid peaks that interpolate poorly between knots — invisible in albedo).
        // The quadrature is accurate to < 0.05 %.
        let up = rgb_upsampler();
        let mut worst = 0.0f32;
        for r in 0..=10 {
            for g in 0..=10 {
                for b in 0..=10 {
                    let rgb = [r, g, b].map(|v| (v as f32 / 10.0 + 0.013).min(1.0).powi(2));
                    let m = rgb[0].max(rgb[1]).max(rgb[2]);
                    let got = reflected(&up.albedo(rgb));
                    let err = (0..3).map(|k| (got[k] - rgb[k]).abs()).fold(0.0, f32::max);
                    let tol = if m >= 0.1 {
                        0.01 * m
                    } else {
                        0.01 * m + 0.0015
                    };
                    assert!(err < tol, "{rgb:?} -> {got:?}: {err}");
                    worst = worst.max(err);
                }
            }
        }
        assert!(worst > 0.0);
    }
}
