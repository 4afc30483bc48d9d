//! Special functions, taken from crates (issue 4: not hand-rolled): `libm` for erf/erfc (accurate
//! to ~1 ulp also for tiny arguments), `puruspe` for erf⁻¹/erfc⁻¹ and the Bessel functions J_n.
//!
//! `puruspe::inverf(p)` is computed as `inverfc(1 − p)` and so loses relative precision for |p| ≪ 1;
//! [`erf_inv`] polishes it with two Newton steps on libm's erf (quadratic convergence).

use std::f64::consts::FRAC_2_SQRT_PI;

/// Error function (libm).
#[inline]
pub fn erf(x: f64) -> f64 {
    libm::erf(x)
}

/// Complementary error function (libm).
#[inline]
pub fn erfc(x: f64) -> f64 {
    libm::erfc(x)
}

/// erf(b) − erf(a) for a ≤ b without cancellation in the tails (uses erfc on the far side).
pub fn erf_diff(a: f64, b: f64) -> f64 {
    if a >= 0.0 {
        erfc(a) - erfc(b)
    } else if b <= 0.0 {
        erfc(-b) - erfc(-a)
    } else {
        erf(b) - erf(a)
    }
}

/// Inverse error function on (−1, 1); ±∞ at ±1 are clamped to ±6 (erf(6) = 1 − 2e−17).
pub fn erf_inv(p: f64) -> f64 {
    if !(p > -1.0) {
        return -6.0;
    }
    if !(p < 1.0) {
        return 6.0;
    }
    if p.abs() >= 0.5 {
        // 1 − p is exact here (Sterbenz), so puruspe's erfc⁻¹ is accurate.
        return puruspe::inverfc(1.0 - p).clamp(-6.0, 6.0);
    }
    let mut x = puruspe::inverf(p);
    for _ in 0..2 {
        let f = erf(x) - p;
        x -= f / (FRAC_2_SQRT_PI * (-x * x).exp());
    }
    x
}

/// Inverse complementary error function on (0, 2), clamped to ±27 at the ends.
pub fn erfc_inv(q: f64) -> f64 {
    if !(q > 0.0) {
        return 27.0;
    }
    if !(q < 2.0) {
        return -27.0;
    }
    puruspe::inverfc(q).clamp(-27.0, 27.0)
}

/// Bessel function of the first kind J_n(x) for integer n (J_−n = (−1)ⁿ J_n; x < 0 by parity).
pub fn bessel_j(n: i32, x: f64) -> f64 {
    let m = n.unsigned_abs();
    let sign_n = if n < 0 && m % 2 == 1 { -1.0 } else { 1.0 };
    let sign_x = if x < 0.0 && m % 2 == 1 { -1.0 } else { 1.0 };
    sign_n * sign_x * puruspe::Jn(m, x.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_inv_inverts_erf_including_tiny_arguments() {
        for p in [
            -0.999999,
            -0.7,
            -0.3,
            -1e-9,
            1e-14,
            1e-300,
            0.2,
            0.49,
            0.5,
            0.9,
            1.0 - 1e-12,
        ] {
            let x = erf_inv(p);
            let back = erf(x);
            let tol = if p.abs() < 0.5 {
                1e-14 * p.abs()
            } else {
                1e-12 * (1.0 - p.abs()).max(1e-16) / 1e-4
            };
            assert!((back - p).abs() <= tol.max(1e-310), "{p}: {x} → {back}");
        }
        assert_eq!(erf_inv(0.0), 0.0);
        assert!(erf_inv(1.0).is_finite() && erf_inv(-1.0).is_finite());
    }

    #[test]
    fn erf_diff_in_far_tail() {
        // erfc(10) ≈ 2.088e−45; erf(11) − erf(10) must be ≈ erfc(10), not 0.
        let d = erf_diff(10.0, 11.0);
        assert!((d / 2.088487583762545e-45 - 1.0).abs() < 1e-6, "{d}");
        assert!((erf_diff(-11.0, -10.0) - d).abs() < 1e-55);
    }

    #[test]
    fn bessel_values() {
        // J0(1) = 0.7651976865579666, J1(1) = 0.44005058574493355, J2(3) = 0.486_091_260_585_891 (A&S tables).
        assert!((bessel_j(0, 1.0) - 0.7651976865579666).abs() < 1e-14);
        assert!((bessel_j(1, 1.0) - 0.44005058574493355).abs() < 1e-14);
        assert!((bessel_j(-1, 1.0) + 0.44005058574493355).abs() < 1e-14);
        assert!((bessel_j(2, 3.0) - 0.486_091_260_585_891).abs() < 1e-13);
    }
}
