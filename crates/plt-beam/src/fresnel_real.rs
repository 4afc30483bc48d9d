//! Unpolarised Fresnel reflectance in closed real form: the fast path of [`crate::fresnel`].
//!
//! The classical BSDFs need only the power reflectance (|r_s|² + |r_p|²)/2 of the amplitude
//! coefficients in [`crate::fresnel::Fresnel`]; these functions compute exactly that without complex
//! arithmetic, so classical and wave materials share one Fresnel (plt-materials' `f32` functions are
//! thin wrappers over these). The tests hold them to the complex coefficients to 1e−12 over the whole
//! angle range (1e−10 next to the critical angle, where R has an infinite slope), from both sides of a dielectric (total internal reflection included) and for conductors
//! up to κ = 1e4.
//!
//! Conventions (Mitsuba 0.6's): `cos_i` is the cosine between the incident direction and the normal,
//! positive on the exterior side; `eta` is the interior index over the exterior one; light arriving from
//! the interior (`cos_i < 0`) sees the inverse ratio.

use crate::fresnel::Fresnel;
use num_complex::Complex64 as C;

/// Reflectance of a dielectric interface and the signed cosine of the refracted direction.
///
/// Returns `(R, cos_t)`, `cos_t` signed opposite to `cos_i`. Under total internal reflection `R = 1` and
/// `cos_t = 0`; for `eta = 1`, `R = 0` and `cos_t = −cos_i`.
#[inline]
pub fn dielectric_reflectance(cos_i: f64, eta: f64) -> (f64, f64) {
    if eta == 1.0 {
        return (0.0, -cos_i);
    }
    let ci = cos_i.abs().min(1.0);
    // cos²θt from Snell's law without cancellation near index matching: from the exterior
    // ((η − 1)(η + 1) + cos²θi)/η², from the interior cos²θi η² − (η − 1)(η + 1).
    let d = (eta - 1.0) * (eta + 1.0);
    let cos2_t = if cos_i >= 0.0 {
        (d + ci * ci) / (eta * eta)
    } else {
        ci * ci * eta * eta - d
    };
    if !(cos2_t > 0.0) {
        return (1.0, 0.0);
    }
    let ct = cos2_t.sqrt();
    // The unpolarised reflectance is symmetric under η ↔ 1/η with the two cosines fixed (r_s and r_p
    // exchange), so the exterior form serves both sides.
    let rs = (ci - eta * ct) / (ci + eta * ct);
    let rp = (eta * ci - ct) / (eta * ci + ct);
    let r = 0.5 * (rs * rs + rp * rp);
    let r = if r.is_finite() {
        r.clamp(0.0, 1.0)
    } else {
        1.0
    };
    (r, if cos_i >= 0.0 { -ct } else { ct })
}

/// (R_s, R_p) of light at `cos_i` (clamped to [0, 1]; NaN as 0) from a medium of index `eta_i` onto
/// a dielectric `eta_t` (both real): [`crate::fresnel::Fresnel::new`]`(cos_i, eta_i, eta_t)`'s
/// [`reflectance`](crate::fresnel::Fresnel::reflectance) in real arithmetic, the same formulas
/// ((ηt² − ηi²) + ηi² cos²ϑi under the root, r_p multiplied through by ηt); (1, 1) under total
/// internal reflection, (0, 0) where a coefficient is 0/0 (index-matched grazing).
#[inline]
pub fn dielectric_reflectance_sp(cos_i: f64, eta_i: f64, eta_t: f64) -> (f64, f64) {
    let ci = if cos_i.is_nan() {
        0.0
    } else {
        cos_i.clamp(0.0, 1.0)
    };
    let e2 = (eta_t * eta_t - eta_i * eta_i) + eta_i * eta_i * (ci * ci);
    if e2 < 0.0 {
        // ηt cos ϑt is imaginary: |r_s| = |r_p| = 1.
        return (1.0, 1.0);
    }
    let etc = e2.sqrt();
    let nic = eta_i * ci;
    let ets2 = eta_t * eta_t;
    let ratio = |num: f64, den: f64| {
        let r = num / den;
        if r.is_finite() {
            r * r
        } else {
            0.0
        }
    };
    (
        ratio(nic - etc, nic + etc),
        ratio(ets2 * ci - eta_i * etc, ets2 * ci + eta_i * etc),
    )
}

/// [`Fresnel::new`]`(cos_i, eta_i, eta_t)` for a real `eta_t` (a dielectric) in real arithmetic: the
/// same formulas and fallbacks (r = 0, t = 1 where a coefficient is 0/0), the same to rounding
/// (tested), at a fraction of the complex divisions' and square root's cost. Total internal
/// reflection (an imaginary ηt cos ϑt) takes [`Fresnel::new`] itself.
pub fn dielectric_fresnel(cos_i: f64, eta_i: f64, eta_t: f64) -> Fresnel {
    let ci = if cos_i.is_nan() {
        0.0
    } else {
        cos_i.clamp(0.0, 1.0)
    };
    let e2 = (eta_t * eta_t - eta_i * eta_i) + eta_i * eta_i * (ci * ci);
    if !(e2 >= 0.0) {
        return Fresnel::new(cos_i, eta_i, C::new(eta_t, 0.0));
    }
    let etc = e2.sqrt();
    let div = |a: f64, b: f64| {
        let q = a / b;
        (b != 0.0 && b.is_finite() && q.is_finite()).then_some(q)
    };
    let nic = eta_i * ci;
    let ets2 = eta_t * eta_t;
    let den_s = nic + etc;
    let den_p = ets2 * ci + eta_i * etc;
    let (rs, ts) = match (div(nic - etc, den_s), div(2.0 * nic, den_s)) {
        (Some(r), Some(t)) => (r, t),
        _ => (0.0, 1.0),
    };
    let (rp, tp) = match (
        div(ets2 * ci - eta_i * etc, den_p),
        div(2.0 * nic * eta_t, den_p),
    ) {
        (Some(r), Some(t)) => (r, t),
        _ => (0.0, 1.0),
    };
    let c = |v: f64| C::new(v, 0.0);
    Fresnel {
        rs: c(rs),
        rp: c(rp),
        ts: c(ts),
        tp: c(tp),
        cos_i: ci,
        eta_t_cos_t: c(etc),
        eta_i,
        eta_t: c(eta_t),
    }
}

/// Reflectance of a conductor of complex relative index `eta + i k` (both over the exterior index) at
/// incidence `cos_i` (its absolute value is used). `eta = 0, k = 1` (Mitsuba's `none`) is a perfect
/// mirror.
#[inline]
pub fn conductor_reflectance(cos_i: f64, eta: f64, k: f64) -> f64 {
    let c = cos_i.abs().min(1.0);
    let c2 = c * c;
    let s2 = 1.0 - c2;
    let (eta2, k2) = (eta * eta, k * k);
    let t0 = eta2 - k2 - s2;
    let a2b2 = (t0 * t0 + 4.0 * eta2 * k2).sqrt();
    let t1 = a2b2 + c2;
    let a = (0.5 * (a2b2 + t0)).max(0.0).sqrt();
    let t2 = 2.0 * c * a;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = c2 * a2b2 + s2 * s2;
    let t4 = t2 * s2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    let r = 0.5 * (rp + rs);
    if r.is_finite() {
        r.clamp(0.0, 1.0)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fresnel::Fresnel;
    use num_complex::Complex64;

    /// (ηi, ηt): both sides of glass and of a dense flint (total internal reflection from inside),
    /// index matching, and vacuum on both sides.
    const SIDES: [(f64, f64); 6] = [
        (1.0, 1.5),
        (1.5, 1.0),
        (1.0, 1.9),
        (1.9, 1.0),
        (1.33, 1.33),
        (1.0, 1.0),
    ];

    #[test]
    fn real_dielectric_fresnel_is_the_complex_one() {
        // All four coefficients and ηt cos ϑt, both sides of glass and a dense flint (TIR past the
        // critical angle falls back to the complex form), index matching, grazing, normal, NaN.
        let mut worst = 0.0f64;
        for (ni, nt) in SIDES {
            for c in (0..=400)
                .map(|i| i as f64 / 400.0)
                .chain([1.5, -0.2, 1e-300, f64::NAN])
            {
                let want = Fresnel::new(c, ni, Complex64::new(nt, 0.0));
                let got = dielectric_fresnel(c, ni, nt);
                for (g, w) in [
                    (got.rs, want.rs),
                    (got.rp, want.rp),
                    (got.ts, want.ts),
                    (got.tp, want.tp),
                    (got.eta_t_cos_t, want.eta_t_cos_t),
                ] {
                    let err = (g - w).norm();
                    assert!(
                        err <= 4e-16 * w.norm().max(1.0),
                        "{ni} → {nt} at {c}: {g} vs {w}"
                    );
                    worst = worst.max(err);
                }
                assert_eq!(
                    (got.cos_i, got.eta_i, got.eta_t),
                    (want.cos_i, want.eta_i, want.eta_t)
                );
            }
        }
        eprintln!("real Fresnel vs complex: {worst:.1e}");
    }

    #[test]
    fn sp_reflectances_are_the_complex_coefficients() {
        // Both sides of glass and of a dense flint (total internal reflection past the critical
        // angle, and right at it), index matching, grazing and normal incidence, out-of-range and
        // NaN cosines.
        let mut worst = 0.0f64;
        for (ni, nt) in SIDES {
            let crit = if ni > nt {
                (1.0 - (nt / ni) * (nt / ni)).sqrt()
            } else {
                0.0
            };
            for c in
                (0..=400)
                    .map(|i| i as f64 / 400.0)
                    .chain([crit, crit + 1e-12, 1.5, -0.2, 1e-300])
            {
                let want = Fresnel::new(c, ni, Complex64::new(nt, 0.0)).reflectance();
                let got = dielectric_reflectance_sp(c, ni, nt);
                let err = (got.0 - want.0).abs().max((got.1 - want.1).abs());
                assert!(err <= 1e-14, "{ni} → {nt} at {c}: {got:?} vs {want:?}");
                worst = worst.max(err);
            }
        }
        let nan = Fresnel::new(f64::NAN, 1.0, Complex64::new(1.5, 0.0)).reflectance();
        assert_eq!(dielectric_reflectance_sp(f64::NAN, 1.0, 1.5), nan);
        eprintln!("real s/p reflectances vs complex: {worst:.1e}");
    }

    fn complex(cos_i: f64, ni: f64, nt: f64, k: f64) -> f64 {
        Fresnel::new(cos_i, ni, Complex64::new(nt, k)).reflectance_unpolarised()
    }

    fn cosines() -> impl Iterator<Item = f64> {
        (0..=2000)
            .map(|i| i as f64 / 2000.0)
            .chain([1e-9, 1e-6, 1.0 - 1e-9])
    }

    #[test]
    fn dielectric_equals_the_complex_coefficients_from_both_sides() {
        for eta in [1.0001, 1.01, 1.33, 1.5, 2.4, 3.0] {
            for c in cosines() {
                let (r, ct) = dielectric_reflectance(c, eta);
                let want = complex(c, 1.0, eta, 0.0);
                assert!((r - want).abs() < 1e-12, "η {eta} cos {c}: {r} vs {want}");
                let st = (1.0 - c * c).sqrt() / eta;
                assert!((ct + (1.0 - st * st).sqrt()).abs() < 1e-12);
                if c == 0.0 {
                    continue;
                }
                let (r_in, ct_in) = dielectric_reflectance(-c, eta);
                let want_in = complex(c, eta, 1.0, 0.0);
                // Near the critical angle R has an infinite slope: rounding of cos²θt (1e−16) is
                // amplified to ~1e−12 there, in both implementations.
                assert!(
                    (r_in - want_in).abs() < 1e-10,
                    "η {eta} cos −{c}: {r_in} vs {want_in}"
                );
                assert!(ct_in >= 0.0);
                if (1.0 - c * c) * eta * eta > 1.0 {
                    assert_eq!((r_in, ct_in), (1.0, 0.0), "total internal reflection");
                }
            }
        }
    }

    #[test]
    fn conductor_equals_the_complex_coefficients() {
        for (n, k) in [
            (0.2, 3.0),
            (1.5, 0.0),
            (0.05, 4.0),
            (2.0, 0.5),
            (1.0, 1e-3),
            (0.1, 1e4),
        ] {
            for c in cosines() {
                let r = conductor_reflectance(c, n, k);
                let want = complex(c, 1.0, n, k);
                assert!(
                    (r - want).abs() < 1e-10,
                    "η {n}+{k}i cos {c}: {r} vs {want}"
                );
            }
        }
        for c in cosines() {
            assert_eq!(conductor_reflectance(c, 0.0, 1.0), 1.0, "Mitsuba's `none`");
        }
    }

    #[test]
    fn extremes_are_finite_and_bounded() {
        for c in [0.0, -0.0, 1.0, -1.0, 1e-300, f64::NAN] {
            for eta in [1e-4, 1.0001, 1e4] {
                let (r, ct) = dielectric_reflectance(c, eta);
                assert!((0.0..=1.0).contains(&r) && !ct.is_infinite(), "{c} {eta}");
                let r = conductor_reflectance(c, eta, eta);
                assert!((0.0..=1.0).contains(&r), "{c} {eta}");
            }
        }
        assert!((dielectric_reflectance(0.0, 1.5).0 - 1.0).abs() < 1e-12);
        assert!((conductor_reflectance(0.0, 0.2, 3.0) - 1.0).abs() < 1e-12);
    }
}
