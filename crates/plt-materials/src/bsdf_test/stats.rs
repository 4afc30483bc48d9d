//! The distributions behind the BSDF tests: χ² and normal tail probabilities (from the regularised
//! incomplete gamma function, evaluated in `f64` by its series or continued fraction), Pearson's
//! statistic with pooling of sparse cells, a count test for Poisson/binomial outcomes, and Šidák's
//! correction for a family of tests.
//!
//! Everything returns a probability in `[0, 1]` for any input: a non-finite statistic gives
//! `p = 0` (reject), never NaN, so a broken BSDF cannot pass by producing NaN.

use std::f64::consts::PI;

/// `ln Γ(x)` for `x > 0`: Stirling's series after shifting `x` up to at least 10 with the
/// recurrence `Γ(x + 1) = x Γ(x)`; absolute error below 1e-13.
pub fn ln_gamma(x: f64) -> f64 {
    let mut shift = 0.0;
    let mut z = x;
    while z < 10.0 {
        shift += z.ln();
        z += 1.0;
    }
    let z2 = z * z;
    // 1/(12z) − 1/(360z³) + 1/(1260z⁵) − 1/(1680z⁷) + 1/(1188z⁹); the next term is
    // 691/(360360 z¹¹) < 1e-14 at z ≥ 10.
    let series = (1.0 / 12.0
        - (1.0 / 360.0 - (1.0 / 1260.0 - (1.0 / 1680.0 - 1.0 / (1188.0 * z2)) / z2) / z2) / z2)
        / z;
    (z - 0.5) * z.ln() - z + 0.5 * (2.0 * PI).ln() + series - shift
}

/// `(P(a, x), Q(a, x))`, the regularised lower and upper incomplete gamma functions, each
/// computed directly where it is the smaller one (so tiny tails keep their relative accuracy).
fn gamma_pq(a: f64, x: f64) -> (f64, f64) {
    if a.is_nan() || x.is_nan() || a <= 0.0 || x < 0.0 {
        return (f64::NAN, f64::NAN);
    }
    if x == 0.0 {
        return (0.0, 1.0);
    }
    if x.is_infinite() {
        return (1.0, 0.0);
    }
    // x^a e^{-x} / Γ(a), in logs.
    let log_prefix = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P = x^a e^{-x} / Γ(a + 1) · Σₙ xⁿ / ((a + 1)…(a + n)); terms shrink by x / (a + n) < 1.
        let (mut term, mut sum, mut n) = (1.0 / a, 1.0 / a, a);
        for _ in 0..100_000 {
            n += 1.0;
            term *= x / n;
            sum += term;
            if term.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        let p = (log_prefix.exp() * sum).clamp(0.0, 1.0);
        (p, 1.0 - p)
    } else {
        // Q by the continued fraction 1/(x+1−a− 1·(1−a)/(x+3−a− 2·(2−a)/(x+5−a− …))), modified Lentz.
        let tiny = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / tiny;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..100_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < tiny {
                d = tiny;
            }
            c = b + an / c;
            if c.abs() < tiny {
                c = tiny;
            }
            d = 1.0 / d;
            let delta = d * c;
            h *= delta;
            if (delta - 1.0).abs() < 1e-16 {
                break;
            }
        }
        let q = (log_prefix.exp() * h).clamp(0.0, 1.0);
        (1.0 - q, q)
    }
}

/// Regularised upper incomplete gamma `Q(a, x) = Γ(a, x) / Γ(a)`; NaN only for invalid
/// arguments (`a ≤ 0`, `x < 0`, NaN).
pub fn gamma_q(a: f64, x: f64) -> f64 {
    gamma_pq(a, x).1
}

/// Regularised lower incomplete gamma `P(a, x) = 1 − Q(a, x)`.
pub fn gamma_p(a: f64, x: f64) -> f64 {
    gamma_pq(a, x).0
}

/// Upper tail `P(X ≥ x)` of the χ² distribution with `dof` degrees of freedom. NaN or `+∞` give
/// 0; the incomplete gamma is the primary method, Wilson–Hilferty the fallback should it ever
/// fail to produce a number.
pub fn chi2_sf(x: f64, dof: f64) -> f64 {
    if !(x.is_finite() && dof > 0.0) {
        return 0.0;
    }
    if x <= 0.0 {
        return 1.0;
    }
    let q = gamma_q(0.5 * dof, 0.5 * x);
    if q.is_finite() {
        q
    } else {
        wilson_hilferty_sf(x, dof)
    }
}

/// Wilson–Hilferty: `(X/ν)^{1/3}` is nearly normal with mean `1 − 2/(9ν)` and variance
/// `2/(9ν)`. Relative error of the tail a few per cent at ν ≥ 30.
pub fn wilson_hilferty_sf(x: f64, dof: f64) -> f64 {
    let v = 2.0 / (9.0 * dof);
    normal_sf(((x / dof).cbrt() - (1.0 - v)) / v.sqrt())
}

/// Upper tail of the standard normal, `P(Z ≥ z) = ½ erfc(z/√2)`, with `erfc(t) = Q(½, t²)`.
pub fn normal_sf(z: f64) -> f64 {
    if z.is_nan() {
        return 0.0;
    }
    if z >= 0.0 {
        0.5 * gamma_q(0.5, 0.5 * z * z)
    } else {
        1.0 - normal_sf(-z)
    }
}

/// The `z` with `P(Z ≥ z) = p` (`0 < p < 1`), by bisection on [`normal_sf`] (60 halvings of
/// [−40, 40]: exact to 1e-16, and called a handful of times per test).
pub fn normal_isf(p: f64) -> f64 {
    let (mut lo, mut hi) = (-40.0f64, 40.0f64);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if normal_sf(mid) > p {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// `x ≤ bound`, false when either is NaN: a check written as `within(error, tolerance)` never
/// passes on NaN.
pub fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

/// Šidák's per-test significance for `m` independent tests with family-wise significance
/// `alpha`: `1 − (1 − α)^{1/m}`, computed without cancellation.
pub fn sidak(alpha: f64, m: usize) -> f64 {
    -((-alpha).ln_1p() / m.max(1) as f64).exp_m1()
}

/// Minimum expected count of a cell in Pearson's test (the usual rule of thumb; cells below it are
/// pooled).
pub const MIN_EXPECTED: f64 = 5.0;

/// Pearson's χ² goodness of fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pearson {
    pub statistic: f64,
    pub dof: usize,
    /// Cells merged into pooled cells because their expected count was below [`MIN_EXPECTED`].
    pub pooled: usize,
    /// `P(χ²_dof ≥ statistic)`; 1 when there are no degrees of freedom (nothing to test).
    pub p_value: f64,
}

/// Pearson's statistic `Σ (o − e)² / (e + δ²)` over cells that together hold every outcome (so
/// the counts sum to the number of trials and `dof = cells − 1`). `delta[i]` is the uncertainty
/// of `expected[i]` (numerical integration), added to the variance; pass zeros for exact
/// expectations. Cells with `e < 5` are pooled, in increasing order of `e`, into groups that
/// reach 5 (a remainder joins the last group), as in Mitsuba's test. A cell with expectation 0
/// and observations makes the statistic infinite (`p = 0`).
pub fn pearson(observed: &[f64], expected: &[f64], delta: &[f64]) -> Pearson {
    let mut order: Vec<usize> = (0..expected.len()).collect();
    order.sort_by(|&a, &b| expected[a].total_cmp(&expected[b]));
    let term = |o: f64, e: f64, d2: f64| {
        let var = e + d2;
        if var > 0.0 {
            (o - e) * (o - e) / var
        } else if o > 0.0 {
            f64::INFINITY
        } else {
            0.0
        }
    };
    // Observations where nothing at all is expected reject outright (pooling would hide them).
    if (0..expected.len())
        .any(|i| (expected[i].is_nan() || expected[i] <= 0.0) && observed[i] > 0.0)
    {
        return Pearson {
            statistic: f64::INFINITY,
            dof: expected.len().saturating_sub(1),
            pooled: 0,
            p_value: 0.0,
        };
    }
    let (mut stat, mut cells, mut pooled) = (0.0, 0usize, 0usize);
    let (mut po, mut pe, mut pd2, mut pn) = (0.0, 0.0, 0.0, 0usize);
    let mut last_group: Option<(f64, f64, f64)> = None;
    for &i in &order {
        let (o, e, d2) = (observed[i], expected[i].max(0.0), delta[i] * delta[i]);
        if e >= MIN_EXPECTED && pn == 0 {
            stat += term(o, e, d2);
            cells += 1;
            continue;
        }
        po += o;
        pe += e;
        pd2 += d2;
        pn += 1;
        if pe >= MIN_EXPECTED {
            stat += term(po, pe, pd2);
            cells += 1;
            pooled += pn;
            last_group = Some((po, pe, pd2));
            (po, pe, pd2, pn) = (0.0, 0.0, 0.0, 0);
        }
    }
    if pn > 0 {
        pooled += pn;
        match last_group {
            // Fold the remainder into the last pooled group: replace that group's term.
            Some((lo, le, ld2)) => {
                stat += term(lo + po, le + pe, ld2 + pd2) - term(lo, le, ld2);
            }
            // Cells that expect and hold nothing carry no information (a delta-only BSDF).
            None if pe == 0.0 && po == 0.0 => {}
            None => {
                stat += term(po, pe, pd2);
                cells += 1;
            }
        }
    }
    let dof = cells.saturating_sub(1);
    let p_value = if dof == 0 {
        1.0
    } else {
        chi2_sf(stat, dof as f64)
    };
    Pearson {
        statistic: stat,
        dof,
        pooled,
        p_value,
    }
}

/// Two-sided test that `count` of `n` independent trials is consistent with success probability
/// `q`, where `q` itself is known only to `± q_err` (numerical integration). For a rare outcome
/// (the smaller of `nq`, `n(1 − q)` below 1000) the exact Poisson tail is used, with the rate
/// moved towards the observation by at most `n·q_err`; otherwise the normal approximation with
/// binomial variance plus `(n·q_err)²`. Returns the p-value.
pub fn count_pvalue(count: f64, n: f64, q: f64, q_err: f64) -> f64 {
    if !(count.is_finite() && q.is_finite() && n > 0.0) {
        return 0.0;
    }
    // A probability outside [0, 1] by more than its error is wrong whatever the count.
    if q - q_err.abs() > 1.0 || q + q_err.abs() < 0.0 {
        return 0.0;
    }
    let q = q.clamp(0.0, 1.0);
    // Work with the rarer outcome, whose count is nearly Poisson.
    let (k, q) = if q > 0.5 {
        (n - count, 1.0 - q)
    } else {
        (count, q)
    };
    let slack = n * q_err.abs();
    let lambda = n * q;
    if lambda < 1000.0 {
        // Least extreme rate within the integration error.
        let lam = if k > lambda {
            (lambda + slack).min(k)
        } else {
            (lambda - slack).max(k)
        };
        if lam <= 0.0 {
            return if k <= 0.0 { 1.0 } else { 0.0 };
        }
        // P(X ≥ k) = P(k, λ) for k ≥ 1; P(X ≤ k) = Q(k + 1, λ).
        let upper = if k <= 0.0 { 1.0 } else { gamma_p(k, lam) };
        let lower = gamma_q(k + 1.0, lam);
        (2.0 * upper.min(lower)).min(1.0)
    } else {
        let var = lambda * (1.0 - q) + slack * slack;
        2.0 * normal_sf((k - lambda).abs() / var.sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn chi2_tail_matches_tabulated_quantiles() {
        // (dof, quantile, upper tail): standard tables (also mpmath at 30 digits).
        let table = [
            (1.0, 3.841458820694124, 0.05),
            (10.0, 23.209251158954356, 0.01),
            (100.0, 124.34211340400407, 0.05),
            (100.0, 135.80672317102676, 0.01),
            (1000.0, 1106.9689943522173, 0.01),
            (1000.0, 1227.1524211875755, 1e-6),
        ];
        for (dof, x, p) in table {
            let got = chi2_sf(x, dof);
            assert!(close(got, p, 1e-9), "dof {dof} x {x}: {got} vs {p}");
        }
        // Far tails keep relative accuracy (mpmath: 7.989_179_244_951_47e-11, 0.99999999999994235).
        assert!(close(chi2_sf(50.0, 3.0), 7.989_179_244_951_47e-11, 1e-9));
        assert!(close(
            chi2_sf(300.0, 1000.0),
            0.999_999_999_999_942_3,
            1e-13
        ));
        assert!(close(chi2_sf(1400.0, 1151.0), 5.571626788025237e-7, 1e-8));
        // Two degrees of freedom: exactly e^{-x/2}.
        for x in [1e-3, 0.7, 5.0, 60.0] {
            assert!(close(chi2_sf(x, 2.0), (-0.5 * x).exp(), 1e-12), "{x}");
        }
    }

    #[test]
    fn chi2_tail_is_a_probability_for_any_input() {
        for x in [
            0.0,
            1e-300,
            1e-10,
            1.0,
            1e3,
            1e6,
            1e300,
            f64::INFINITY,
            f64::NAN,
        ] {
            for dof in [1.0, 2.0, 7.0, 99.0, 1151.0, 1e5] {
                let p = chi2_sf(x, dof);
                assert!((0.0..=1.0).contains(&p), "{x} {dof}: {p}");
            }
        }
        assert_eq!(chi2_sf(f64::NAN, 10.0), 0.0);
        assert_eq!(chi2_sf(f64::INFINITY, 10.0), 0.0);
        // Wilson–Hilferty agrees with the exact tail to a few per cent at moderate dof.
        let (x, dof) = (135.80672317102676, 100.0);
        assert!(close(wilson_hilferty_sf(x, dof), 0.01, 0.05));
    }

    #[test]
    fn ln_gamma_matches_factorials_and_sqrt_pi() {
        assert!((ln_gamma(0.5) - 0.5 * PI.ln()).abs() < 1e-14);
        let mut f = 1.0f64;
        for k in 1..30 {
            f *= k as f64;
            assert!(
                (ln_gamma(k as f64 + 1.0) - f.ln()).abs() < 1e-13 * f.ln().max(1.0),
                "{k}"
            );
        }
    }

    #[test]
    fn normal_tail_and_its_inverse() {
        // erfc(1) = 0.15729920705028513, erfc(5) = 1.5374597944280349e-12.
        assert!(close(
            normal_sf(std::f64::consts::SQRT_2),
            0.5 * 0.157_299_207_050_285_13,
            1e-12
        ));
        assert!(close(
            normal_sf(5.0 * std::f64::consts::SQRT_2),
            0.5 * 1.537_459_794_428_035e-12,
            1e-9
        ));
        assert!(close(normal_sf(-1.0), 1.0 - normal_sf(1.0), 1e-15));
        assert!((normal_isf(0.025) - 1.959_963_984_540_054).abs() < 1e-9);
        assert!((normal_isf(1e-6) - 4.753_424_308_822_899).abs() < 1e-9);
        assert_eq!(normal_sf(f64::NAN), 0.0);
    }

    #[test]
    fn sidak_correction() {
        let a = sidak(0.01, 100);
        assert!(close(1.0 - (1.0 - a).powi(100), 0.01, 1e-12));
        assert!(close(sidak(0.01, 1), 0.01, 1e-15));
        assert!(close(sidak(0.01, 1_000_000), 1.005_033_585e-8, 1e-8));
    }

    #[test]
    fn pearson_pools_sparse_cells_and_counts_dof() {
        // Exact fit: statistic 0, p = 1.
        let e = [100.0, 200.0, 300.0, 2.0, 3.0, 1.0];
        let r = pearson(&e, &e, &[0.0; 6]);
        assert_eq!(r.statistic, 0.0);
        // 3 big cells + one pooled group of 6 → 4 cells, 3 dof.
        assert_eq!((r.dof, r.pooled), (3, 3));
        assert_eq!(r.p_value, 1.0);
        // Observations where nothing is expected reject.
        let r = pearson(&[10.0, 5.0], &[15.0, 0.0], &[0.0; 2]);
        assert_eq!(r.p_value, 0.0);
        // Integration uncertainty is added to the variance: (o − e)² / (e + δ²).
        let r = pearson(&[110.0, 90.0], &[100.0, 100.0], &[10.0, 0.0]);
        assert!(close(r.statistic, 100.0 / 200.0 + 100.0 / 100.0, 1e-12));
    }

    #[test]
    fn count_test_poisson_and_normal_regimes() {
        // Poisson: 10 events at rate 3 (mpmath: P(X ≥ 10 | 3) = 0.0011024881301154797).
        let p = count_pvalue(10.0, 1e6, 3e-6, 0.0);
        assert!(close(p, 2.0 * 0.001_102_488_130_115_479_7, 1e-9), "{p}");
        // Nothing expected, nothing seen; nothing expected, something seen.
        assert_eq!(count_pvalue(0.0, 1e5, 0.0, 0.0), 1.0);
        assert_eq!(count_pvalue(3.0, 1e5, 0.0, 0.0), 0.0);
        // The integration error absorbs a small shift.
        assert!(count_pvalue(3.0, 1e5, 0.0, 3e-5) > 0.5);
        // A probability above 1 (a pdf integrating to 1.01) rejects even a perfect count.
        assert_eq!(count_pvalue(1e5, 1e5, 1.01, 1e-4), 0.0);
        assert!(count_pvalue(1e5, 1e5, 1.000_01, 1e-4) > 0.5);
        // Normal regime, symmetric around q = ½, and 4σ away is rejected at ~6e-5.
        let n = 1e6;
        let sd = (n * 0.25f64).sqrt();
        let p = count_pvalue(0.5 * n + 4.0 * sd, n, 0.5, 0.0);
        assert!(close(p, 2.0 * normal_sf(4.0), 1e-9));
        assert!(close(count_pvalue(0.3 * n, n, 0.3, 0.0), 1.0, 1e-12));
        assert!(close(
            count_pvalue(n - 10.0, n, 1.0 - 3e-6, 0.0),
            2.0 * 0.001_102_488_130_115_479_7,
            1e-9
        ));
    }
}
