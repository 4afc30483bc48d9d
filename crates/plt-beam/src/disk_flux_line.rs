//! The flux rule of [`crate::disk_flux`] for many Gaussians of one covariance whose centres lie at
//! integer steps along a line, μ_j = μ₀ + j d (j = 0…count − 1): a grating's diffraction orders
//! (plt-spec §6), whose lobes share the beam's covariance and differ only in their centres.
//!
//! The exponent is quadratic in j: x_j(φ) = (r − μ_j)ᵀ P (r − μ_j) = A − 2jB + j²C with
//! A = (r − μ₀)ᵀP(r − μ₀), B = dᵀP(r − μ₀), C = dᵀPd, so e^(−x_j/2) = e^(−x_{j−1}/2) · e^B ·
//! e^(−(2j − 1)C/2): two exponentials per node serve every point, where [`crate::disk_flux::flux_mass`]
//! takes one per node and point. Each point keeps that rule's own stopping test (two successive
//! doublings agreeing to `tol`), so a point's mass is `flux_mass`'s to rounding: the recurrence's
//! products (≤ 2j + 2 roundings of e^(−x/2)); where x < 0.02 (a node near a centre on the rim) the
//! one-point form of 1 − e^(−x/2), which the product-built e^(−x/2) would lose to cancellation.
//! Tested within 1e−12 relative of `flux_mass` plus 1e−15 × the terms' cancellation Σ|t|/|Σt|.
//! Lines are taken [`BLOCK`] points at a time (the per-point state is that many).
//!
//! Range: the recurrence's factors must stay finite and normal: e^(−A/2) ≥ e^(−700), e^(|B|) and
//! e^(count·C) ≤ e^(690). [`line_supported`] checks it from bounds on P, |μ| and |d|; the caller
//! takes the one-point rule elsewhere.

use crate::disk::DISK_MASS_MAX_NODES;
use crate::disk_flux::{flux_nodes, inside, FluxMass, FluxStop, FLUX_FIRST_NODES};
use crate::fast_exp::{exp_fast, one_minus_exp_neg};
use glam::{DMat2, DVec2};

/// Nodes per chunk of the inner loops: one AVX2 register per quantity, so that a lane's state
/// (six quantities) and the constants stay in registers along the line.
const CHUNK: usize = 4;

/// True when the line's recurrence stays in range (module doc) for `count` points from `mu0` in
/// steps of `d`, P = Σ⁻¹ with largest eigenvalue at most `p_max`.
pub fn line_supported(mu0: DVec2, d: DVec2, count: usize, p_max: f64) -> bool {
    // |μ_j| is largest at an end of the line; |r − μ_j| ≤ 1 + |μ_j| at every node.
    let last = mu0 + d * count.saturating_sub(1) as f64;
    let far = mu0.length().max(last.length());
    let reach = 1.0 + far;
    let ok = p_max * reach * reach <= 1400.0
        && p_max * d.length() * reach <= 690.0
        && p_max * d.length_squared() * count as f64 <= 690.0;
    ok && far.is_finite() && p_max.is_finite()
}

/// Points evaluated together: a line is taken in blocks of this many (a grating's default
/// `lobeCount` 3 gives 7 orders), so that the per-point state stays small.
pub const BLOCK: usize = 8;

/// The step factors e^(−(2t + 1)C/2), C = dᵀPd, that carry e^(−x/2) from a line's point t to t + 1
/// counted from any first point (x_t − x_(t+1) = 2B_t − (2t + 1)C about it, module doc).
fn step_factors(p: [f64; 3], d: DVec2) -> [f64; BLOCK] {
    let [p11, p12, p22] = p;
    let c = d.x * (p11 * d.x + p12 * d.y) + d.y * (p12 * d.x + p22 * d.y);
    std::array::from_fn(|t| exp_fast(-0.5 * (2 * t + 1) as f64 * c))
}

/// Σ over the nodes `cos`/`sin` of h(x_j)(1 − μ_j·r) and of its |·|, for j in `lo..hi` (< [`BLOCK`]),
/// added to `sum[j]`, `abs[j]` (module doc); Σ|·| only where μ_j lies outside the disk (inside every
/// term is positive: the caller takes Σ for it), and not summed at all without `ABS` (every μ_j of
/// the range inside). `k`: [`step_factors`].
#[inline(always)]
fn line_terms<const ABS: bool>(
    cos: &[f64],
    sin: &[f64],
    (p, mu0, d, k): ([f64; 3], DVec2, DVec2, &[f64; BLOCK]),
    (lo, hi): (usize, usize),
    sum: &mut [f64; BLOCK],
    abs: &mut [f64; BLOCK],
) {
    let [p11, p12, p22] = p;
    let p12x2 = 2.0 * p12;
    // x = (r − μ)ᵀ P (r − μ) for r − μ = (dx, dy).
    let quadratic = |dx: f64, dy: f64| (p11 * dx).mul_add(dx, p12x2.mul_add(dx, p22 * dy) * dy);
    // μ at the range's first point and P d.
    let base = mu0 + d * lo as f64;
    let (q1, q2) = (p11 * d.x + p12 * d.y, p12 * d.x + p22 * d.y);
    let count = (hi - lo).min(BLOCK);
    // Per point, lane-wise sums over the chunks, added up at the end (the one-point rule adds each
    // chunk's terms first: the same sum to rounding).
    let mut lanes = [[0.0; CHUNK]; BLOCK];
    let mut lanes_abs = [[0.0; CHUNK]; BLOCK];
    for (cc, ss) in cos.chunks_exact(CHUNK).zip(sin.chunks_exact(CHUNK)) {
        let (cc, ss): (&[f64; CHUNK], &[f64; CHUNK]) =
            (cc.try_into().unwrap(), ss.try_into().unwrap());
        // Each lane's state, carried from point j to j + 1: r − μ_j, e^(−x_j/2), e^B, 1 − μ_j·r
        // and d·r.
        let (mut dx, mut dy, mut e, mut g) =
            ([0.0; CHUNK], [0.0; CHUNK], [0.0; CHUNK], [0.0; CHUNK]);
        let (mut l, mut ld) = ([0.0; CHUNK], [0.0; CHUNK]);
        for i in 0..CHUNK {
            dx[i] = cc[i] - base.x;
            dy[i] = ss[i] - base.y;
            e[i] = exp_fast(-0.5 * quadratic(dx[i], dy[i]));
            g[i] = exp_fast(q1 * dx[i] + q2 * dy[i]);
            l[i] = 1.0 - base.x * cc[i] - base.y * ss[i];
            ld[i] = d.x * cc[i] + d.y * ss[i];
        }
        for ((acc, acc_abs), kj) in lanes.iter_mut().zip(&mut lanes_abs).zip(k).take(count) {
            let (mut v, mut x) = ([0.0; CHUNK], [0.0; CHUNK]);
            let mut small = false;
            for i in 0..CHUNK {
                x[i] = quadratic(dx[i], dy[i]);
                small |= x[i] < 0.02;
                v[i] = (1.0 - e[i]) / x[i] * l[i];
            }
            if small {
                // Near the centre 1 − e^(−x/2) from the product-built e^(−x/2) loses digits: the
                // one-point rule's own form there (rare: a centre within ~0.1σ of a rim node).
                for i in (0..CHUNK).filter(|&i| x[i] < 0.02) {
                    v[i] = one_minus_exp_neg(0.5 * x[i]) / x[i].max(1e-300) * l[i];
                }
            }
            for i in 0..CHUNK {
                acc[i] += v[i];
                if ABS {
                    acc_abs[i] += v[i].abs();
                }
                // On to point j + 1.
                e[i] *= g[i] * *kj;
                dx[i] -= d.x;
                dy[i] -= d.y;
                l[i] -= ld[i];
            }
        }
    }
    for j in 0..count {
        sum[lo + j] += lanes[j].iter().sum::<f64>();
        if ABS && !inside(mu0 + d * (lo + j) as f64) {
            abs[lo + j] += lanes_abs[j].iter().sum::<f64>();
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn line_terms_avx2<const ABS: bool>(
    cos: &[f64],
    sin: &[f64],
    geometry: ([f64; 3], DVec2, DVec2, &[f64; BLOCK]),
    range: (usize, usize),
    sum: &mut [f64; BLOCK],
    abs: &mut [f64; BLOCK],
) {
    line_terms::<ABS>(cos, sin, geometry, range, sum, abs)
}

/// [`line_terms`], with AVX2/FMA where the CPU has them; Σ|·| only where some point of `range` lies
/// outside the disk.
fn line_terms_dispatch(
    cos: &[f64],
    sin: &[f64],
    geometry: ([f64; 3], DVec2, DVec2, &[f64; BLOCK]),
    range: (usize, usize),
    sum: &mut [f64; BLOCK],
    abs: &mut [f64; BLOCK],
) {
    let (_, mu0, d, _) = geometry;
    let outside = (range.0..range.1).any(|j| !inside(mu0 + d * j as f64));
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has the features the function is compiled for.
            return unsafe {
                if outside {
                    line_terms_avx2::<true>(cos, sin, geometry, range, sum, abs)
                } else {
                    line_terms_avx2::<false>(cos, sin, geometry, range, sum, abs)
                }
            };
        }
    }
    if outside {
        line_terms::<true>(cos, sin, geometry, range, sum, abs)
    } else {
        line_terms::<false>(cos, sin, geometry, range, sum, abs)
    }
}

/// The flux rule's mass of N(μ₀ + j d, `cov`) for every j < `want.len()` with `want[j]`, into
/// `out[j]` (the others untouched): [`crate::disk_flux::flux_mass`]'s values, node counts and
/// cancellations to rounding (module doc), [`BLOCK`] points at a time. The caller checks
/// [`line_supported`].
pub fn flux_masses_on_line(
    mu0: DVec2,
    d: DVec2,
    cov: DMat2,
    stop: FluxStop,
    want: &[bool],
    out: &mut [FluxMass],
) {
    let pm = crate::shape_matrix::inverse_spd(cov);
    let p = [pm.x_axis.x, 0.5 * (pm.x_axis.y + pm.y_axis.x), pm.y_axis.y];
    let sqrt_det = cov.determinant().sqrt();
    for (b, (want, out)) in want.chunks(BLOCK).zip(out.chunks_mut(BLOCK)).enumerate() {
        let base = mu0 + d * (b * BLOCK) as f64;
        block_masses((p, base, d), sqrt_det, stop, want, out);
    }
}

/// [`flux_masses_on_line`] for at most [`BLOCK`] points from `mu0`; `p` = Σ⁻¹ as (p11, p12, p22).
fn block_masses(
    (p, mu0, d): ([f64; 3], DVec2, DVec2),
    sqrt_det: f64,
    stop: FluxStop,
    want: &[bool],
    out: &mut [FluxMass],
) {
    let count = want.len().min(out.len()).min(BLOCK);
    let nodes = flux_nodes();
    let (mut sum, mut abs, mut est) = ([0.0; BLOCK], [0.0; BLOCK], [0.0; BLOCK]);
    let mut last_change = [None; BLOCK];
    let mut open = [false; BLOCK];
    open[..count].copy_from_slice(&want[..count]);
    let k = step_factors(p, d);
    let (mut n, mut next) = (0, FLUX_FIRST_NODES);
    // The points still open: only their span is evaluated.
    while let Some(lo) = (0..count).find(|&j| open[j]) {
        let hi = (lo..count).rfind(|&j| open[j]).map_or(lo, |j| j) + 1;
        line_terms_dispatch(
            &nodes.cos[n..next],
            &nodes.sin[n..next],
            (p, mu0, d, &k),
            (lo, hi),
            &mut sum,
            &mut abs,
        );
        n = next;
        for j in lo..hi {
            if !open[j] {
                continue;
            }
            let new = sum[j] / n as f64;
            if inside(mu0 + d * j as f64) {
                abs[j] = sum[j]; // inside: every term is positive
            }
            // The first estimate has nothing to agree with; the last one is taken as it is.
            let change = (new - est[j]).abs();
            let done = stop.converged(n, new, change, last_change[j]);
            // The first estimate's change (from 0) is no change of the rule's.
            (est[j], last_change[j]) = (new, (n > FLUX_FIRST_NODES).then_some(change));
            if done || n >= DISK_MASS_MAX_NODES {
                out[j] = FluxMass {
                    mass: new / sqrt_det,
                    nodes: n,
                    cancellation: if sum[j] != 0.0 {
                        abs[j] / sum[j].abs()
                    } else {
                        f64::INFINITY
                    },
                };
                open[j] = false;
            }
        }
        next = 2 * n;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disk::DiskCov;
    use crate::disk_flux::flux_mass;
    use crate::disk_flux::tests::rotated;

    /// Lines of centres (a grating's orders: steps 0.02–0.4, across the disk, onto and past the rim)
    /// for isotropic and eccentric, rotated covariances the flux rule takes.
    fn lines() -> Vec<(DVec2, DVec2, DMat2, usize)> {
        let mut v = Vec::new();
        for (mu0, d, count) in [
            (DVec2::new(-0.9, 0.1), DVec2::new(0.15, 0.0), 13),
            (DVec2::new(-0.3, -0.95), DVec2::new(0.02, 0.13), 16),
            (DVec2::new(-1.3, 0.5), DVec2::new(0.4, -0.1), 7),
            (DVec2::new(0.2, 0.1), DVec2::new(0.0, 0.0), 3),
            (DVec2::new(0.5, 0.5), DVec2::new(-0.05, -0.05), 30),
            (DVec2::new(0.95, 0.0), DVec2::new(0.01, 0.0), 1),
        ] {
            for (a, b, t) in [
                (0.04, 0.04, 0.0),
                (0.2, 0.05, 0.4),
                (1.0, 0.0064, 1.3),
                (2.0, 0.5, 2.0),
                (30.0, 9.0, 0.7),
            ] {
                v.push((mu0, d, rotated(a, b, t), count));
            }
        }
        v
    }

    /// Every point's mass, node count and cancellation are the one-point rule's: the mass to 1e−12
    /// relative (the recurrence's roundings) plus 1e−15 × the cancellation Σ|term|/|Σ term|, where
    /// the terms do not cancel beyond 1e−6 (past that `DiskCov` takes the ψ-rule).
    #[test]
    fn line_matches_the_one_point_rule() {
        let mut compared = 0;
        for (mu0, d, cov, count) in lines() {
            let p_max = 1.0 / crate::shape_matrix::eigen_sym(cov).1;
            assert!(line_supported(mu0, d, count, p_max), "{mu0} {d} {cov}");
            let want = vec![true; count];
            let mut got = vec![flux_mass(DVec2::ZERO, cov, 1e-8); count];
            got.iter_mut().for_each(|g| g.nodes = 0);
            flux_masses_on_line(mu0, d, cov, FluxStop::agreement(1e-8), &want, &mut got);
            for (j, g) in got.iter().enumerate() {
                let m = mu0 + d * j as f64;
                let f = flux_mass(m, cov, 1e-8);
                assert_eq!(g.nodes, f.nodes, "{m} {cov}");
                if f.cancellation > 1e6 {
                    continue;
                }
                // Each term's rounding (~1e−15 of Σ|term|) is amplified by the cancellation.
                let err = (g.mass - f.mass).abs() / f.mass;
                let tol = 1e-12 + 1e-15 * f.cancellation;
                assert!(err <= tol, "{m} {cov}: {} vs {} ({err:e})", g.mass, f.mass);
                assert!((g.cancellation - f.cancellation).abs() <= 1e-9 * f.cancellation);
                compared += 1;
            }
        }
        assert!(compared > 300, "{compared}");
    }

    /// A centre exactly on a node of the rim (x = 0 there: h = ½ by the series, no 0/0), and one
    /// just off it, against the one-point rule.
    #[test]
    fn a_centre_on_a_rim_node_is_finite() {
        let cov = DMat2::IDENTITY * 0.05;
        for mu0 in [DVec2::new(0.8, 0.0), DVec2::new(0.8 - 1e-9, 0.0)] {
            let mut got = [flux_mass(DVec2::ZERO, cov, 1e-8); 3];
            flux_masses_on_line(
                mu0,
                DVec2::new(0.1, 0.0),
                cov,
                FluxStop::agreement(1e-8),
                &[true; 3],
                &mut got,
            );
            let f = flux_mass(mu0 + DVec2::new(0.2, 0.0), cov, 1e-8);
            assert!(got[2].mass.is_finite() && got[2].mass > 0.0, "{:?}", got[2]);
            assert!(
                (got[2].mass - f.mass).abs() <= 1e-12 * f.mass,
                "{got:?} vs {f:?}"
            );
        }
    }

    /// Points not wanted are left as they are; a gap in the middle does not disturb the others.
    #[test]
    fn unwanted_points_are_untouched() {
        let cov = rotated(0.3, 0.06, 0.5);
        let (mu0, d) = (DVec2::new(-0.7, 0.2), DVec2::new(0.12, 0.0));
        let want = [false, true, false, false, true, true, false];
        let marker = flux_mass(DVec2::new(7.0, 7.0), cov, 1e-8);
        let mut got = [marker; 7];
        flux_masses_on_line(mu0, d, cov, FluxStop::agreement(1e-8), &want, &mut got);
        for (j, w) in want.iter().enumerate() {
            if *w {
                let f = flux_mass(mu0 + d * j as f64, cov, 1e-8);
                assert!((got[j].mass - f.mass).abs() <= 1e-12 * f.mass);
            } else {
                assert_eq!(got[j], marker);
            }
        }
    }

    /// `DiskCov::masses_on_line` is `DiskCov::mass` per centre (the flux centres to rounding as above,
    /// the closed forms and the ψ-rule exactly), for every rule's lobes: narrow (ψ), broad (flux),
    /// wide (closed form), inside (mass 1), and a line outside the recurrence's range.
    #[test]
    fn disk_cov_line_is_mass_per_centre() {
        let mut cases = lines();
        cases.push((
            DVec2::new(-0.5, 0.0),
            DVec2::new(0.1, 0.0),
            rotated(1e-4, 1e-5, 0.3),
            11,
        ));
        cases.push((
            DVec2::new(0.0, 0.0),
            DVec2::new(0.01, 0.0),
            rotated(1e-3, 1e-3, 0.0),
            5,
        ));
        cases.push((
            DVec2::new(0.3, 0.0),
            DVec2::new(0.1, 0.0),
            rotated(400.0, 200.0, 0.1),
            5,
        ));
        // Steps too long for the recurrence: every centre by the one-point rule.
        cases.push((
            DVec2::new(-1.0, 0.0),
            DVec2::new(2.0, 0.0),
            rotated(0.01, 0.0065, 0.0),
            30,
        ));
        for (mu0, d, cov, count) in cases {
            let dc = DiskCov::new(cov);
            let want: Vec<bool> = (0..count).map(|j| j % 5 != 3).collect();
            let mut got = vec![-1.0; count];
            dc.masses_on_line(mu0, d, &want, &mut got);
            for j in 0..count {
                if !want[j] {
                    assert_eq!(got[j], -1.0);
                    continue;
                }
                let m = dc.mass(mu0 + d * j as f64);
                let cancellation = flux_mass(mu0 + d * j as f64, cov, 1e-8).cancellation;
                assert!(
                    (got[j] - m).abs() <= (1e-12 + 1e-15 * cancellation) * m,
                    "{} {cov}: {} vs {m}",
                    mu0 + d * j as f64,
                    got[j]
                );
            }
        }
    }
}
