//! Planck's law: `<blackbody temperature="T" scale="s">` = s × B(λ, T) in W·m⁻²·sr⁻¹·nm⁻¹,
//! Mitsuba 0.6's convention (no normalisation).
//!
//! ```xml
//! <emitter type="area"><blackbody name="radiance" temperature="5000K" scale="1e-6"/></emitter>
//! ```

/// Speed of light, m/s (exact, SI 2019).
pub const C_M_S: f64 = 299_792_458.0;
/// Planck constant, J·s (exact, SI 2019).
pub const H_J_S: f64 = 6.626_070_15e-34;
/// Boltzmann constant, J/K (exact, SI 2019).
pub const K_B_J_K: f64 = 1.380_649e-23;
/// Wien's displacement constant b = hc / (k x) with x the root of x = 5(1 − e⁻ˣ), m·K.
pub const WIEN_B_M_K: f64 = 2.897_771_955e-3;

/// Spectral radiance of a black body, W·m⁻²·sr⁻¹·nm⁻¹:
/// `B(λ, T) = 2hc² / λ⁵ / (exp(hc / (λ k T)) − 1)`, ×10⁻⁹ for per-nm. 0 for `T ≤ 0` or
/// `λ ≤ 0`, or NaN input.
pub fn planck_nm(lambda_nm: f32, temperature_k: f32) -> f32 {
    if !(temperature_k > 0.0 && lambda_nm > 0.0) {
        return 0.0;
    }
    let l = lambda_nm as f64 * 1e-9;
    let x = H_J_S * C_M_S / (l * K_B_J_K * temperature_k as f64);
    // exp_m1 keeps precision in the Rayleigh–Jeans limit; x > 700 overflows to inf → 0.
    let b = 2.0 * H_J_S * C_M_S * C_M_S / l.powi(5) / x.exp_m1();
    (b * 1e-9) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_planck_value() {
        // T = 5000 K, λ = 500 nm:
        // hc/(λkT) = 1.98644586e-25 / (5e-7 · 1.380649e-23 · 5000) = 5.755108
        // exp(5.755108) − 1 = 314.7995
        // 2hc²/λ⁵ = 1.19104297e-16 / 3.125e-32 = 3.81133751e15 W·m⁻³·sr⁻¹
        // B = 1.210719e13 W·m⁻³·sr⁻¹ = 1.210719e4 W·m⁻²·sr⁻¹·nm⁻¹
        // (f32 result: relative rounding ~1e-7; 1e-5 leaves room for the 7-digit constants)
        let b = planck_nm(500.0, 5000.0);
        assert!((b / 1.210_719e4 - 1.0).abs() < 1e-5, "{b}");
    }

    #[test]
    fn wien_displacement_law() {
        for t in [3000.0f32, 5000.0, 6500.0, 8000.0] {
            let peak_nm = (WIEN_B_M_K / t as f64 * 1e9) as f32;
            let b = planck_nm(peak_nm, t);
            // the peak is a maximum: 1 nm either side is lower
            assert!(
                b > planck_nm(peak_nm - 1.0, t) && b > planck_nm(peak_nm + 1.0, t),
                "T={t}"
            );
            // and a grid search finds it within 0.1 nm
            let best = (0..2000)
                .map(|i| peak_nm - 10.0 + i as f32 * 0.01)
                .max_by(|a, b| planck_nm(*a, t).total_cmp(&planck_nm(*b, t)))
                .unwrap();
            assert!((best - peak_nm).abs() < 0.1, "T={t}: {best} vs {peak_nm}");
        }
    }

    #[test]
    fn degenerate_inputs_are_zero_and_extremes_finite() {
        assert_eq!(planck_nm(500.0, 0.0), 0.0);
        assert_eq!(planck_nm(500.0, -5.0), 0.0);
        assert_eq!(planck_nm(f32::NAN, 5000.0), 0.0);
        assert_eq!(planck_nm(360.0, 10.0), 0.0); // exp overflow → 0, not NaN
        for t in [100.0f32, 1000.0, 1e5, 1e7] {
            for l in [360.0f32, 830.0] {
                let b = planck_nm(l, t);
                assert!(b.is_finite() && b >= 0.0, "T={t} λ={l}: {b}");
            }
        }
    }
}
