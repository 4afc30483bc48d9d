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
///
/// For n ≥ 2, puruspe's `Jn` takes the upward recurrence J_{k+1} = (2k/x) J_k − J_{k−1} from its
/// J_0(x), J_1(x) where x > n, and below that Miller's downward recurrence from order
/// n + √(160 n), normalised by Σ J_2k — about five times the cost at the grating's orders n = 2, 3
/// and υ ≈ 1–3. The upward recurrence loses accuracy only gradually below x = n (its error grows
/// as the dominant solution Y_n over J_n), so it is taken from [`upward_from`] on, where it stays
/// within 1e−13 relative of the downward value (tested over n ≤ 32 against puruspe's and libm's
/// J_n): bit for bit puruspe's own where x > n, and the same function to rounding below.
///
/// Below x = [`SERIES_MAX`] (the gratings' υ = k (b/2)(cos ϑi + cos ϑo) for heights up to ~λ/2),
/// orders 2 ≤ n ≤ [`SERIES_MAX_ORDER`] take the power series instead, a third of the recurrences'
/// cost: J_n(x) = (x/2)ⁿ/n! Σ_k c_k u^k, u = −x²/4, c_k = n!/(k!(n + k)!), 18 terms by Horner's
/// rule (the remainder is below 2e−18 of the first term there). J_n has no zero below x = 5.13 for
/// n ≥ 2 and the largest term exceeds the sum by at most ~30 (n = 2, x = 5, where J_2 nears its zero
/// at 5.136), so it stays within 1e−13 relative of libm's J_n, the recurrences' accuracy (tested:
/// 1.5e−14 at worst).
pub fn bessel_j(n: i32, x: f64) -> f64 {
    let m = n.unsigned_abs();
    let sign_n = if n < 0 && m % 2 == 1 { -1.0 } else { 1.0 };
    let sign_x = if x < 0.0 && m % 2 == 1 { -1.0 } else { 1.0 };
    let ax = x.abs();
    let j = if (2..=SERIES_MAX_ORDER).contains(&m) && ax <= SERIES_MAX {
        bessel_j_series(m, ax)
    } else if m >= 2 && ax >= upward_from(m) && ax.is_finite() {
        bessel_j_upward(m, ax)
    } else {
        puruspe::Jn(m, ax)
    };
    sign_n * sign_x * j
}

/// Largest x of [`bessel_j`]'s power series.
pub const SERIES_MAX: f64 = 5.0;
/// Largest order of [`bessel_j`]'s power series (a grating's largest `lobeCount`).
pub const SERIES_MAX_ORDER: u32 = 32;
const SERIES_TERMS: usize = 18;

/// Per order n ≤ [`SERIES_MAX_ORDER`]: 1/n! and the series coefficients c_k = n!/(k!(n + k)!).
struct SeriesTable {
    inv_factorial: [f64; SERIES_MAX_ORDER as usize + 1],
    c: [[f64; SERIES_TERMS]; SERIES_MAX_ORDER as usize + 1],
}

const SERIES: SeriesTable = {
    let mut t = SeriesTable {
        inv_factorial: [1.0; SERIES_MAX_ORDER as usize + 1],
        c: [[1.0; SERIES_TERMS]; SERIES_MAX_ORDER as usize + 1],
    };
    let mut n = 0;
    while n <= SERIES_MAX_ORDER as usize {
        if n > 0 {
            t.inv_factorial[n] = t.inv_factorial[n - 1] / n as f64;
        }
        let mut k = 1;
        while k < SERIES_TERMS {
            t.c[n][k] = t.c[n][k - 1] / (k * (n + k)) as f64;
            k += 1;
        }
        n += 1;
    }
    t
};

/// J_n(x) by its power series (n ≤ [`SERIES_MAX_ORDER`], 0 ≤ x ≤ [`SERIES_MAX`]). For n ≥ 2 within
/// 1e−13 relative ([`bessel_j`]); for n = 0, 1, whose zeros lie below 5, within 1e−14 absolute (the
/// largest term, ~10 at n = 0, x = 5, times the rounding), so for the powers J_n² of a grating's
/// efficiencies within 2e−14 absolute at every n (tested).
pub fn bessel_j_series(n: u32, x: f64) -> f64 {
    let c = &SERIES.c[n as usize];
    let u = -0.25 * x * x;
    let mut p = c[SERIES_TERMS - 1];
    for &ck in c[..SERIES_TERMS - 1].iter().rev() {
        p = p * u + ck;
    }
    // (x/2)ⁿ by n products (n ≤ 32; `powi` is a library call).
    let h = 0.5 * x;
    let mut power = 1.0;
    for _ in 0..n {
        power *= h;
    }
    power * SERIES.inv_factorial[n as usize] * p
}

/// [`bessel_j_series`] of one order n at several arguments (0 ≤ x ≤ [`SERIES_MAX`]), lane by lane
/// in the same operations and order, so each lane's value is `bessel_j_series(n, x[i])` bit for bit
/// (tested); the lanes share the order's coefficients, so the loops vectorise.
#[inline]
pub fn bessel_j_series_lanes<const N: usize>(n: u32, x: &[f64; N]) -> [f64; N] {
    let c = &SERIES.c[n as usize];
    let u: [f64; N] = std::array::from_fn(|i| -0.25 * x[i] * x[i]);
    let mut p = [c[SERIES_TERMS - 1]; N];
    for &ck in c[..SERIES_TERMS - 1].iter().rev() {
        for i in 0..N {
            p[i] = p[i] * u[i] + ck;
        }
    }
    let h: [f64; N] = std::array::from_fn(|i| 0.5 * x[i]);
    let mut power = [1.0; N];
    for _ in 0..n {
        for i in 0..N {
            power[i] *= h[i];
        }
    }
    let inv = SERIES.inv_factorial[n as usize];
    std::array::from_fn(|i| power[i] * inv * p[i])
}

/// The smallest x at which [`bessel_j`] takes the upward recurrence for order `n` ≥ 2: n/2 for
/// n ≤ 3 (relative error ≤ 1e−13 there, measured 9e−14 at n = 3, x = 1.5), n − 1 above (≤ 2e−14).
fn upward_from(n: u32) -> f64 {
    if n <= 3 {
        0.5 * n as f64
    } else {
        n as f64 - 1.0
    }
}

/// J_n(x) (n ≥ 1, x > 0) by the upward recurrence from puruspe's J_0(x) and J_1(x), in the order of
/// operations of puruspe's own upward branch (so bit for bit its `Jn` where x > n).
fn bessel_j_upward(n: u32, x: f64) -> f64 {
    let tox = 2.0 / x;
    let mut bjm = puruspe::Jn(0, x);
    let mut bj = puruspe::Jn(1, x);
    for j in 1..n {
        let bjp = j as f64 * tox * bj - bjm;
        bjm = bj;
        bj = bjp;
    }
    bj
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane is the one-argument series bit for bit, at every order and across the range.
    #[test]
    fn series_lanes_are_the_series() {
        for n in 0..=SERIES_MAX_ORDER {
            for x in [[0.0, 0.3, 1.7, 5.0], [4.99, 2.5, 1e-9, 3.3]] {
                let lanes = bessel_j_series_lanes(n, &x);
                for i in 0..4 {
                    assert_eq!(
                        lanes[i].to_bits(),
                        bessel_j_series(n, x[i]).to_bits(),
                        "n {n} x {}",
                        x[i]
                    );
                }
            }
        }
    }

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

    /// The upward branch against two independent downward evaluations (puruspe's Miller recurrence
    /// and libm's continued fraction, which agree to 5e−15): within 1e−13 relative (to the larger of
    /// |J_n| and 1 % of |J_0| + |J_1|, which matters only near J_n's zeros) from where it is
    /// taken up to x = n, for every order a grating can have (n ≤ 32), and bit for bit puruspe's
    /// `Jn` above x = n (to n + 40); below [`upward_from`], x → 0, and at n = 0, 1, the crate's own
    /// values.
    #[test]
    fn bessel_upward_branch_matches_downward_evaluations() {
        let mut worst = 0.0f64;
        for n in 2u32..=32 {
            let lo = upward_from(n);
            for i in 0..4000 {
                let x = lo + (n as f64 + 40.0 - lo) * (i as f64 / 3999.0).powi(3);
                let got = bessel_j(n as i32, x);
                let (p, l) = (puruspe::Jn(n, x), libm::jn(n as i32, x));
                // Near a zero of J_n any evaluation errs by ε times the neighbouring orders' size
                // (puruspe and libm differ by 1e−16 at J_2's zero 5.1356): relative to the larger
                // of |J_n| and 1 % of |J_0| + |J_1|.
                let scale = l
                    .abs()
                    .max(1e-2 * (puruspe::Jn(0, x).abs() + puruspe::Jn(1, x).abs()));
                if x > n as f64 && x > SERIES_MAX {
                    assert_eq!(got.to_bits(), p.to_bits(), "J_{n}({x})");
                } else if x > SERIES_MAX {
                    for want in [p, l] {
                        let err = (got - want).abs() / scale;
                        assert!(err <= 1e-13, "J_{n}({x}) = {got} vs {want}");
                        worst = worst.max(err);
                    }
                }
                assert_eq!(
                    bessel_j(-(n as i32), x),
                    if n % 2 == 1 { -got } else { got }
                );
                assert_eq!(bessel_j(n as i32, -x), if n % 2 == 1 { -got } else { got });
            }
            for x in [0.0, 1e-300, 1e-12, 1e-3, 0.3, 0.999 * lo] {
                let (got, want) = (bessel_j(n as i32, x), puruspe::Jn(n, x));
                if x > SERIES_MAX {
                    assert_eq!(got.to_bits(), want.to_bits());
                } else {
                    assert!(
                        (got - want).abs() <= 1e-13 * want.abs(),
                        "J_{n}({x}): {got} vs {want}"
                    );
                }
            }
        }
        assert!(worst > 0.0 && worst < 1e-13, "{worst}");
        for x in [0.0, 1e-9, 0.5, 3.0, 40.0] {
            assert_eq!(bessel_j(0, x), puruspe::Jn(0, x));
            assert_eq!(bessel_j(1, x), puruspe::Jn(1, x));
        }
        assert!(bessel_j(3, f64::INFINITY).is_finite() || bessel_j(3, f64::INFINITY).is_nan());
    }

    /// The power series below x = 5 against libm's J_n (and puruspe's), orders 2…32, x from 0 to 5:
    /// within 1e−13 relative (J_n has no zero there; the worst, 1.5e−14, is J_2 near 5), underflowing
    /// to 0 together (x = 5 itself included: the other branches, puruspe's, agree there).
    #[test]
    fn bessel_series_branch_matches_libm() {
        let mut worst = 0.0f64;
        for n in 2u32..=SERIES_MAX_ORDER {
            for i in 0..=2000 {
                let x = SERIES_MAX * (i as f64 / 2000.0).powi(2);
                let got = bessel_j(n as i32, x);
                let want = libm::jn(n as i32, x);
                if want == 0.0 || x == 0.0 {
                    assert!(got.abs() <= 1e-300, "J_{n}({x}) = {got}");
                    continue;
                }
                let err = (got - want).abs() / want.abs();
                assert!(err <= 1e-13, "J_{n}({x}) = {got} vs {want} ({err:e})");
                worst = worst.max(err);
                let p = puruspe::Jn(n, x);
                assert!(
                    (got - p).abs() <= 1e-13 * p.abs(),
                    "J_{n}({x}) = {got} vs {p}"
                );
            }
        }
        assert!(worst > 0.0 && worst < 3e-14, "{worst:e}");
    }

    /// The series at orders 0 and 1 (a grating's efficiencies take it there too): within 1e−14
    /// absolute of puruspe's J_0, J_1 up to x = 5, zeros included, and so J² within 2e−14.
    #[test]
    fn bessel_series_at_orders_0_and_1_is_absolutely_accurate() {
        let mut worst = 0.0f64;
        for n in 0u32..=1 {
            for i in 0..=4000 {
                let x = SERIES_MAX * i as f64 / 4000.0;
                let (got, want) = (bessel_j_series(n, x), puruspe::Jn(n, x));
                worst = worst.max((got - want).abs());
                assert!((got - want).abs() <= 1e-14, "J_{n}({x}) = {got} vs {want}");
                assert!((got * got - want * want).abs() <= 2e-14);
            }
        }
        assert!(worst > 0.0, "{worst:e}");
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
