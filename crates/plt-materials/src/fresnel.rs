//! Unpolarised Fresnel reflectance for the classical BSDFs, in `f32`.
//!
//! One Fresnel for classical and wave materials: these are `f32` wrappers over the closed real
//! forms in `plt_beam::fresnel_real`, which that crate's tests hold to its complex `f64`
//! coefficients (plt-spec §1) to 1e-12; the tests here check the `f32` rounding (1e-5) over the
//! whole angle range, so classical and wave materials cannot disagree.
//!
//! Conventions (Mitsuba 0.6's): `cos_i` is the cosine between the incident direction and the
//! surface normal, positive on the exterior side; `eta` is the interior index over the exterior
//! one. Light arriving from the interior (`cos_i < 0`) sees the inverse ratio.

use plt_spectrum::SampledSpectrum;

/// Reflectance of a dielectric interface and the cosine of the refracted direction:
/// [`plt_beam::fresnel_real::dielectric_reflectance`] in `f32` (evaluated in `f64`: near the
/// critical angle R has an infinite slope, and f32 cancellation in cos²θt would cost 1e-4 there).
///
/// Returns `(R, cos_t)`, `cos_t` signed opposite to `cos_i` (the refracted ray is on the other
/// side). Under total internal reflection `R = 1` and `cos_t = 0`; for `eta = 1`, `R = 0` and
/// `cos_t = −cos_i`.
#[inline]
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> (f32, f32) {
    let (r, ct) = plt_beam::fresnel_real::dielectric_reflectance(cos_i as f64, eta as f64);
    (r as f32, ct as f32)
}

/// Reflectance of a conductor of complex relative index `eta + i k` (both divided by the
/// exterior index) at incidence `cos_i` (its absolute value is used):
/// [`plt_beam::fresnel_real::conductor_reflectance`] in `f32`. `eta = 0, k = 1` (Mitsuba's
/// material `none`) is a perfect mirror.
#[inline]
pub fn fresnel_conductor(cos_i: f32, eta: f32, k: f32) -> f32 {
    plt_beam::fresnel_real::conductor_reflectance(cos_i as f64, eta as f64, k as f64) as f32
}

/// [`fresnel_conductor`] at every sampled wavelength.
#[inline]
pub fn fresnel_conductor_spectral<const N: usize>(
    cos_i: f32,
    eta: &SampledSpectrum<N>,
    k: &SampledSpectrum<N>,
) -> SampledSpectrum<N> {
    let mut r = SampledSpectrum::zero();
    for i in 0..N {
        r[i] = fresnel_conductor(cos_i, eta[i], k[i]);
    }
    r
}

/// The hemispherical average of the dielectric reflectance for diffuse (cosine-weighted)
/// illumination from the exterior, `2 ∫₀¹ R(μ) μ dμ` (Mitsuba 0.6's `fresnelDiffuseReflectance`),
/// for interior/exterior ratio `eta` (pass `1/eta` for light arriving from the interior).
/// Computed by composite Simpson quadrature in μ² on 2048 intervals, which resolves the
/// total-internal-reflection kink to < 1e-6 (tested against a finer rule).
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta == 1.0 {
        return 0.0;
    }
    // In x = μ², 2 ∫ R(μ) μ dμ = ∫₀¹ R(√x) dx.
    let n = 2048usize;
    let h = 1.0 / n as f64;
    let f = |x: f64| fresnel_dielectric(x.sqrt() as f32, eta).0 as f64;
    let mut sum = f(0.0) + f(1.0);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
    }
    (sum * h / 3.0) as f32
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;
    use plt_beam::fresnel::Fresnel;

    /// plt-beam's unpolarised reflectance for light from a medium of index `ni` onto `nt + i k`.
    fn reference(cos_i: f64, ni: f64, nt: f64, k: f64) -> f64 {
        Fresnel::new(cos_i, ni, Complex64::new(nt, k)).reflectance_unpolarised()
    }

    fn cosines() -> impl Iterator<Item = f32> {
        (0..=1000)
            .map(|i| i as f32 / 1000.0)
            .chain([1e-6, 1e-4, 0.999_9])
    }

    #[test]
    fn dielectric_matches_the_complex_fresnel_from_both_sides() {
        for eta in [1.0001f32, 1.01, 1.33, 1.5, 2.4, 3.0] {
            for c in cosines() {
                let (r, ct) = fresnel_dielectric(c, eta);
                let want = reference(c as f64, 1.0, eta as f64, 0.0);
                assert!(
                    (r as f64 - want).abs() < 1e-5,
                    "η {eta} cos {c}: {r} vs {want}"
                );
                // Snell: sin θt = sin θi / η, and the refracted cosine is negative.
                let st = (1.0 - c * c).sqrt() / eta;
                assert!((ct + (1.0 - st * st).sqrt()).abs() < 1e-5);
                // From the inside (−0 is the exterior side): the inverse ratio, with total
                // internal reflection beyond the critical angle.
                if c == 0.0 {
                    continue;
                }
                let (r_in, ct_in) = fresnel_dielectric(-c, eta);
                let want_in = reference(c as f64, eta as f64, 1.0, 0.0);
                assert!(
                    (r_in as f64 - want_in).abs() < 1e-5,
                    "η {eta} cos −{c}: {r_in} vs {want_in}"
                );
                assert!(ct_in >= 0.0, "refracted cosine on the exterior side");
                if (1.0 - c * c) * eta * eta > 1.0 {
                    assert_eq!((r_in, ct_in), (1.0, 0.0), "total internal reflection");
                }
            }
        }
        assert_eq!(fresnel_dielectric(0.3, 1.0), (0.0, -0.3));
    }

    #[test]
    fn conductor_matches_the_complex_fresnel() {
        for (n, k) in [
            (0.2f32, 3.0f32),
            (1.5, 0.0),
            (0.05, 4.0),
            (2.0, 0.5),
            (1.0, 1e-3),
            (0.1, 1e4),
        ] {
            for c in cosines() {
                let r = fresnel_conductor(c, n, k);
                let want = reference(c as f64, 1.0, n as f64, k as f64);
                assert!(
                    (r as f64 - want).abs() < 1e-5,
                    "η {n} + {k}i at cos {c}: {r} vs {want}"
                );
            }
        }
        // Mitsuba's `none`: η = 0, κ = 1 is a perfect mirror at every angle.
        for c in cosines() {
            assert_eq!(fresnel_conductor(c, 0.0, 1.0), 1.0);
        }
        // A conductor with κ = 0 is a dielectric.
        for c in cosines() {
            assert!((fresnel_conductor(c, 1.5, 0.0) - fresnel_dielectric(c, 1.5).0).abs() < 1e-5);
        }
    }

    #[test]
    fn extremes_are_finite() {
        for c in [0.0f32, -0.0, 1.0, -1.0, 1e-30, f32::MIN_POSITIVE] {
            for eta in [1e-4f32, 1.0001, 1e4] {
                let (r, ct) = fresnel_dielectric(c, eta);
                assert!(r.is_finite() && ct.is_finite() && (0.0..=1.0).contains(&r));
                let r = fresnel_conductor(c, eta, eta);
                assert!(r.is_finite() && (0.0..=1.0).contains(&r));
            }
        }
        // grazing incidence reflects everything
        assert!((fresnel_dielectric(0.0, 1.5).0 - 1.0).abs() < 1e-6);
        assert!((fresnel_conductor(0.0, 0.2, 3.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn diffuse_reflectance() {
        // Index-matched: nothing reflected.
        assert_eq!(fresnel_diffuse_reflectance(1.0), 0.0);
        // A finer rule agrees (the quadrature error is far below f32 noise).
        for eta in [1.33f32, 1.5, 1.0 / 1.5, 2.4] {
            let coarse = fresnel_diffuse_reflectance(eta) as f64;
            let n = 200_000;
            let fine: f64 = (0..n)
                .map(|i| {
                    let x = (i as f64 + 0.5) / n as f64;
                    fresnel_dielectric(x.sqrt() as f32, eta).0 as f64
                })
                .sum::<f64>()
                / n as f64;
            assert!((coarse - fine).abs() < 1e-5, "{eta}: {coarse} vs {fine}");
        }
        // Light from inside glass: everything beyond the critical angle is reflected, so the
        // diffuse reflectance is 1 − (1 − F_dr,ext)/η² (energy balance of the two sides).
        let ext = fresnel_diffuse_reflectance(1.5);
        let int = fresnel_diffuse_reflectance(1.0 / 1.5);
        assert!(
            (int - (1.0 - (1.0 - ext) / 2.25)).abs() < 1e-4,
            "{int} vs {ext}"
        );
        // Known value for η = 1.5 (Egan & Hilgeman's fit gives ≈ 0.092).
        assert!((ext - 0.092).abs() < 0.003, "{ext}");
    }
}
