//! The boundary (flux) form of a Gaussian's mass over the propagating disk |r̂⊥| ≤ 1, the rule
//! [`crate::disk::DiskGaussian::disk_mass`] uses for lobes that are broad against the disk.
//!
//! In whitened coordinates w = L⁻¹(r − μ) (Σ = L Lᵀ) the density is e^(−|w|²/2)/2π, the divergence of
//! F(w) = h(|w|²) w / 2π with h(x) = (1 − e^(−x/2))/x (smooth, h(0) = ½: div(w h) = 2h + 2x h′ =
//! e^(−x/2)). By the divergence theorem the mass is the flux of F out of the disk's image, whose boundary
//! is the image of the unit circle r(φ) = (cos φ, sin φ): w × dw = |Σ|^(−½) (r − μ) × r′ dφ =
//! |Σ|^(−½) (1 − μ·r) dφ, so
//!
//!   mass = 1/(2π √|Σ|) ∮ h(x(φ)) (1 − μ·r(φ)) dφ,   x(φ) = (r − μ)ᵀ Σ⁻¹ (r − μ).
//!
//! x is a trigonometric polynomial and h is entire, so the integrand is entire in φ and the trapezoid
//! rule converges faster than any geometric rate, wherever the centre lies (no tangent rays, no square
//! roots). The rate is set by how fast e^(−x/2) grows off the real axis, i.e. by the lobe's width
//! against the disk: a lobe of standard deviation ≳ 0.2 needs 16–32 nodes, where the ψ-rule about the
//! centre (whose rate is set by the centre's distance to the rim) needs 64–256 near the rim. A narrow
//! lobe is a spike on the circle, for which the ψ-rule is the better one. For a centre inside the disk
//! every term is positive (|μ| < 1 ⇒ 1 − μ·r > 0): nothing cancels.
//!
//! Cost: one 1 − e^(−x/2) ([`crate::disk::one_minus_exp_neg`]) and one division per node, branch-free over
//! contiguous node arrays (AVX2/FMA where the CPU has them), as the ψ-rule's loops.

use crate::disk::{doubling_nodes_from, one_minus_exp_neg, DoublingNodes, DISK_MASS_MAX_NODES};
use glam::{DMat2, DVec2};

/// Nodes of the flux rule's first estimate (the next doubling's agreement with it decides).
pub const FLUX_FIRST_NODES: usize = 8;

/// The flux rule's nodes, in doubling order (shared with [`crate::disk_flux_line`]).
pub(crate) fn flux_nodes() -> &'static DoublingNodes {
    static NODES: std::sync::OnceLock<Box<DoublingNodes>> = std::sync::OnceLock::new();
    NODES.get_or_init(|| doubling_nodes_from(FLUX_FIRST_NODES))
}

/// (Σ, Σ|·|) over `cos`/`sin` nodes of h(x)(1 − μ·r), `p` = Σ⁻¹ as (p11, p12, p22) (module doc).
/// With `ABS` false the terms are known to be ≥ 0 (a centre inside the disk) and Σ|·| is Σ itself,
/// summed in the same order: not summed twice.
#[inline(always)]
fn flux_terms<const ABS: bool>(cos: &[f64], sin: &[f64], p: [f64; 3], mu: DVec2) -> (f64, f64) {
    const CHUNK: usize = 8;
    let [p11, p12, p22] = p;
    let term = |c: f64, s: f64| {
        let (dx, dy) = (c - mu.x, s - mu.y);
        let x = p11 * dx * dx + (2.0 * p12 * dx + p22 * dy) * dy;
        // h(x) = (1 − e^(−x/2))/x; the floor keeps x → 0 (a centre on the rim) at h = ½.
        let h = one_minus_exp_neg(0.5 * x) / x.max(1e-300);
        h * (1.0 - mu.x * c - mu.y * s)
    };
    let (mut total, mut total_abs) = (0.0, 0.0);
    // Whole chunks (every rule's node count is a multiple of CHUNK), without the bounds handling of
    // a partial one; then any rest, summed the same way.
    let (cos_rest, sin_rest) = (
        cos.chunks_exact(CHUNK).remainder(),
        sin.chunks_exact(CHUNK).remainder(),
    );
    for (cc, ss) in cos.chunks_exact(CHUNK).zip(sin.chunks_exact(CHUNK)) {
        let (cc, ss): (&[f64; CHUNK], &[f64; CHUNK]) =
            (cc.try_into().unwrap(), ss.try_into().unwrap());
        let mut v = [0.0; CHUNK];
        for ((out, &c), &s) in v.iter_mut().zip(cc).zip(ss) {
            *out = term(c, s);
        }
        total += v.iter().sum::<f64>();
        if ABS {
            total_abs += v.iter().map(|t| t.abs()).sum::<f64>();
        }
    }
    let rest = cos_rest.len().min(sin_rest.len());
    if rest > 0 {
        let mut v = [0.0; CHUNK];
        for (out, (&c, &s)) in v.iter_mut().zip(cos_rest.iter().zip(sin_rest)) {
            *out = term(c, s);
        }
        total += v[..rest].iter().sum::<f64>();
        if ABS {
            total_abs += v[..rest].iter().map(|t| t.abs()).sum::<f64>();
        }
    }
    (total, if ABS { total_abs } else { total })
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn flux_terms_avx2<const ABS: bool>(
    cos: &[f64],
    sin: &[f64],
    p: [f64; 3],
    mu: DVec2,
) -> (f64, f64) {
    flux_terms::<ABS>(cos, sin, p, mu)
}

/// [`flux_terms`], with AVX2/FMA where the CPU has them.
/// `positive`: every term is known to be ≥ 0 (see [`flux_terms`]).
fn flux_terms_dispatch(
    cos: &[f64],
    sin: &[f64],
    p: [f64; 3],
    mu: DVec2,
    positive: bool,
) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has the features the function is compiled for.
            return unsafe {
                if positive {
                    flux_terms_avx2::<false>(cos, sin, p, mu)
                } else {
                    flux_terms_avx2::<true>(cos, sin, p, mu)
                }
            };
        }
    }
    if positive {
        flux_terms::<false>(cos, sin, p, mu)
    } else {
        flux_terms::<true>(cos, sin, p, mu)
    }
}

/// μ lies inside the disk with a margin for its rounding (~3ε): every flux term is positive,
/// 1 − μ·r ≥ 1 − |μ| > 0.
#[inline]
pub(crate) fn inside(mu: DVec2) -> bool {
    mu.length_squared() < 1.0 - 1e-9
}

/// What [`flux_mass`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxMass {
    /// The finer of the last two estimates (unclamped).
    pub mass: f64,
    /// Its node count.
    pub nodes: usize,
    /// Σ|term| / |Σ term| of that estimate: 1 for a centre inside the disk (every term positive); its
    /// product with the rounding error of a term (≈ 1e−16) bounds the rounding error of the mass.
    pub cancellation: f64,
}

/// When the flux rule stops doubling (shared by [`flux_mass_stopping`] and
/// [`crate::disk_flux_line`]).
///
/// - Agreement: two successive estimates agree to `agree` (relative). The rule converges faster
///   than any geometric rate, so the finer one is then far more accurate than that, and one
///   doubling more than the accuracy needs has been spent: over the LED demo's broad lobes the
///   32-node estimate is within 1e−11 of the converged mass, yet only the 64-node one agrees with
///   it to 1e−8.
/// - With `extrapolate` = Some(tol), also an estimate whose error the last two changes put within
///   tol: where each doubling shrinks the error at least by the ratio the one before did
///   (log-concave decay), the error is at most change²/last change (the geometric, Aitken, bound),
///   taken once the rule is clearly converging (the change at least 4 times smaller than the
///   last). Valid for broad lobes, standard deviation ≥ 0.2 on the narrow axis: with tol = 1e−7,
///   within 5e−9 of the chord quadrature from 0.2 to 8 wide, up to 100:1 in variance, anywhere to
///   |μ| = 1.5 (tested to 1e−8). Not for narrower ones, whose error ratios are not monotone before
///   the rule resolves the spike (σ = 0.08 at |μ| = 0.97: errors 2e−2, 4e−6, 5e−8, 2e−15 at 16…128
///   nodes, where the bound would take the 64-node estimate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FluxStop {
    pub agree: f64,
    pub extrapolate: Option<f64>,
}

impl FluxStop {
    /// Stop when two successive estimates agree to `agree`.
    pub fn agreement(agree: f64) -> Self {
        Self {
            agree,
            extrapolate: None,
        }
    }

    /// Is the estimate `new` at `n` nodes taken, `change` = |`new` − the n/2-node estimate| and
    /// `last_change` the same for the n/2-node estimate (`None` before there are two)?
    pub(crate) fn converged(
        &self,
        n: usize,
        new: f64,
        change: f64,
        last_change: Option<f64>,
    ) -> bool {
        if n <= FLUX_FIRST_NODES {
            return false;
        }
        let scale = new.abs();
        let extrapolated =
            |tol: f64, last: f64| 4.0 * change <= last && change * change <= tol * scale * last;
        change <= self.agree * scale
            || matches!((self.extrapolate, last_change), (Some(tol), Some(last)) if extrapolated(tol, last))
    }
}

/// [`flux_mass_stopping`] with [`FluxStop::agreement`]: within 1e−12 of the chord quadrature over
/// the lobes of the demo scenes with `tol` = 1e−8 (tested to 1e−10).
pub fn flux_mass(mean: DVec2, cov: DMat2, tol: f64) -> FluxMass {
    flux_mass_stopping(mean, cov, FluxStop::agreement(tol))
}

/// The flux rule for the Gaussian (`mean`, `cov`; `cov` SPD): trapezoid nodes doubled from
/// [`FLUX_FIRST_NODES`] (so no node is evaluated twice) until `stop` takes an estimate or
/// [`DISK_MASS_MAX_NODES`] is reached.
pub fn flux_mass_stopping(mean: DVec2, cov: DMat2, stop: FluxStop) -> FluxMass {
    let p = crate::shape_matrix::inverse_spd(cov);
    let p = [p.x_axis.x, 0.5 * (p.x_axis.y + p.y_axis.x), p.y_axis.y];
    let d = flux_nodes();
    // A centre inside the disk makes every term positive: then Σ|term| is the sum itself.
    let positive = inside(mean);
    let sum_of = |range: std::ops::Range<usize>| {
        flux_terms_dispatch(&d.cos[range.clone()], &d.sin[range], p, mean, positive)
    };
    let mut n = FLUX_FIRST_NODES;
    let (mut sum, mut sum_abs) = sum_of(0..n);
    let mut est = sum / n as f64;
    let mut last_change = None;
    while n < DISK_MASS_MAX_NODES {
        let (s, a) = sum_of(n..2 * n);
        sum += s;
        sum_abs += a;
        n *= 2;
        let new = sum / n as f64;
        let change = (new - est).abs();
        let done = stop.converged(n, new, change, last_change);
        (est, last_change) = (new, Some(change));
        if done {
            break;
        }
    }
    let cancellation = if sum != 0.0 {
        sum_abs / sum.abs()
    } else {
        f64::INFINITY
    };
    // mass = (1/2π√|Σ|) ∮ f dφ = mean f / √|Σ|.
    FluxMass {
        mass: est / cov.determinant().sqrt(),
        nodes: n,
        cancellation,
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::disk::{gauss_legendre, DiskGaussian};
    use crate::special::erf_diff;
    use std::f64::consts::{SQRT_2, TAU};

    /// Independent disk mass of any Gaussian: in its principal axes (the disk is invariant under the
    /// rotation), Gauss–Legendre over x = cos φ and the exact erf mass of each chord in y.
    pub(crate) fn chord_mass(mean: DVec2, cov: DMat2) -> f64 {
        let (l1, l2, v) = crate::shape_matrix::eigen_sym(cov);
        let u = DVec2::new(-v.y, v.x);
        let (m, sx, sy) = (DVec2::new(mean.dot(v), mean.dot(u)), l1.sqrt(), l2.sqrt());
        let (lo, hi) = (
            (m.x + 12.0 * sx).min(1.0).acos(),
            (m.x - 12.0 * sx).max(-1.0).acos(),
        );
        gauss_legendre(lo, hi, 4096, |phi| {
            let (sn, x) = phi.sin_cos();
            let px = (-(x - m.x).powi(2) / (2.0 * sx * sx)).exp() / (sx * TAU.sqrt());
            let py = 0.5 * erf_diff((-sn - m.y) / (sy * SQRT_2), (sn - m.y) / (sy * SQRT_2));
            px * py * sn
        })
    }

    /// cov with variances `a` ≥ `b` along axes rotated by `t`.
    pub(crate) fn rotated(a: f64, b: f64, t: f64) -> DMat2 {
        let (sn, c) = t.sin_cos();
        let r = DMat2::from_cols(DVec2::new(c, sn), DVec2::new(-sn, c));
        r * DMat2::from_diagonal(DVec2::new(a, b)) * r.transpose()
    }

    /// The flux rule against the chord quadrature over centres inside, on and outside the rim,
    /// standard deviations from 0.1 (a spike the rule still resolves) to 5, isotropic and eccentric
    /// (10:1), rotated: within 1e−10 relative (1e−9 where the mass is below 1e−3, the cancelling
    /// outside lobes) and within the node counts that make it worth choosing.
    #[test]
    fn flux_rule_matches_chord_quadrature() {
        let mut worst = 0.0f64;
        for m in [0.0, 0.3, 0.6, 0.9, 0.99, 1.0, 1.01, 1.1, 1.5] {
            for ang in [0.0, 0.7, 2.0] {
                let mean = DVec2::new(m * f64::cos(ang), m * f64::sin(ang));
                for s in [0.1, 0.2, 0.4, 1.0, 5.0] {
                    for (ratio, rot) in [(1.0, 0.0), (0.3, 0.4), (0.01, 1.3)] {
                        let cov = rotated(s * s / ratio, s * s, rot);
                        let FluxMass {
                            mass: got,
                            nodes: n,
                            ..
                        } = flux_mass(mean, cov, 1e-8);
                        let want = chord_mass(mean, cov);
                        let err = (got - want).abs() / want;
                        let tol = if want < 1e-3 { 1e-9 } else { 1e-10 };
                        assert!(err <= tol, "{mean} {cov}: {got} vs {want} ({n} nodes)");
                        worst = worst.max(err);
                        // A lobe of standard deviation s on its narrow axis needs ≲ 32/s nodes.
                        assert!(n as f64 <= (32.0 / s).max(16.0), "{mean} {cov}: {n} nodes");
                    }
                }
            }
        }
        assert!(worst > 0.0);
    }

    /// The extrapolated stop (tol 1e−7) on the lobes it is for (narrow-axis standard deviation
    /// ≥ 0.2: from the threshold to 8, isotropic to 100:1 in variance, rotated), centred inside, on
    /// the rim (grazing directions) and outside it to |μ| = 1.5: within 1e−8 of the chord
    /// quadrature and never more nodes than the agreement test; for a line of the LED demo's lobes
    /// (σ ≈ 0.2–0.4, 3:1), where the agreement test takes 64 nodes each, 32 each within 1e−10.
    #[test]
    fn extrapolated_stop_is_within_its_bound_on_broad_lobes() {
        let stop = FluxStop {
            agree: 1e-8,
            extrapolate: Some(1e-7),
        };
        let mut fewer = 0;
        for m in [0.0, 0.4, 0.7, 0.9, 1.0, 1.05, 1.2, 1.5] {
            for ang in [0.0, 0.9, 2.3] {
                let mean = DVec2::new(m * f64::cos(ang), m * f64::sin(ang));
                for s in [0.2, 0.23, 0.3, 0.5, 1.0, 3.0, 8.0] {
                    for (ratio, rot) in [(1.0, 0.0), (0.33, 0.4), (0.05, 2.2), (0.01, 1.0)] {
                        let cov = rotated(s * s / ratio, s * s, rot);
                        let (got, old) = (
                            flux_mass_stopping(mean, cov, stop),
                            flux_mass(mean, cov, 1e-8),
                        );
                        let want = chord_mass(mean, cov);
                        let err = (got.mass - want).abs() / want;
                        assert!(
                            err <= 1e-8,
                            "{mean} {cov}: {} vs {want} ({} nodes)",
                            got.mass,
                            got.nodes
                        );
                        assert!(
                            got.nodes <= old.nodes,
                            "{mean} {cov}: {} vs {}",
                            got.nodes,
                            old.nodes
                        );
                        fewer += (got.nodes < old.nodes) as usize;
                    }
                }
            }
        }
        assert!(fewer > 100, "{fewer}");
        // A line of the LED demo's lobes (one beam's orders).
        let led = DMat2::from_cols(
            DVec2::new(0.15616, -0.0029045),
            DVec2::new(-0.0029045, 0.050546),
        );
        for j in 0..6 {
            let mean = DVec2::new(0.29636, -0.67616) + DVec2::new(-0.10632, -0.048777) * j as f64;
            let got = flux_mass_stopping(mean, led, stop);
            let want = chord_mass(mean, led);
            assert!(
                (got.mass - want).abs() <= 1e-10 * want,
                "{mean}: {} vs {want}",
                got.mass
            );
            assert_eq!(
                (got.nodes, flux_mass(mean, led, 1e-8).nodes),
                (32, 64),
                "{mean}"
            );
        }
    }

    /// The whole-chunk sums are the sums over `chunks(8)` with a zero-padded last chunk (the loop
    /// as first written) bit for bit, for whole and partial chunk counts.
    #[test]
    fn flux_terms_sum_chunk_by_chunk_as_written() {
        let reference = |cos: &[f64], sin: &[f64], p: [f64; 3], mu: DVec2| {
            let [p11, p12, p22] = p;
            let (mut total, mut total_abs) = (0.0, 0.0);
            for (cc, ss) in cos.chunks(8).zip(sin.chunks(8)) {
                let mut v = [0.0; 8];
                for ((out, &c), &s) in v.iter_mut().zip(cc).zip(ss) {
                    let (dx, dy) = (c - mu.x, s - mu.y);
                    let x = p11 * dx * dx + (2.0 * p12 * dx + p22 * dy) * dy;
                    let h = one_minus_exp_neg(0.5 * x) / x.max(1e-300);
                    *out = h * (1.0 - mu.x * c - mu.y * s);
                }
                total += v.iter().sum::<f64>();
                total_abs += v.iter().map(|t| t.abs()).sum::<f64>();
            }
            (total, total_abs)
        };
        let d = flux_nodes();
        for n in [1, 5, 8, 13, 16, 32, 64, 100] {
            for (mu, p) in [
                (DVec2::new(0.3, -0.2), [4.0, 0.7, 9.0]),
                (DVec2::new(0.7, 0.71), [60.0, 5.0, 1.5]),
                (DVec2::new(1.2, 0.4), [30.0, -3.0, 2.0]),
                (DVec2::X, [1.0, 0.0, 1.0]),
            ] {
                let (c, s) = (&d.cos[..n], &d.sin[..n]);
                let want = reference(c, s, p, mu);
                let got = flux_terms_dispatch(c, s, p, mu, false);
                assert_eq!(got.0.to_bits(), want.0.to_bits(), "{n} {mu}");
                assert_eq!(got.1.to_bits(), want.1.to_bits(), "{n} {mu}");
                if mu.length_squared() < 1.0 - 1e-9 {
                    // Inside: the terms are positive and Σ|·| is the same sum.
                    let pos = flux_terms_dispatch(c, s, p, mu, true);
                    assert_eq!(pos.0.to_bits(), want.0.to_bits(), "{n} {mu}");
                    assert_eq!(pos.1.to_bits(), want.1.to_bits(), "{n} {mu}");
                }
            }
        }
    }

    /// Closed forms: the centred isotropic lobe (the Rayleigh mass 1 − e^(−1/2s²)), which the rule
    /// integrates exactly at its first nodes; a centre on the rim (x → 0 at a node: h = ½, no NaN).
    #[test]
    fn flux_rule_limits() {
        for s in [0.2, 0.7, 3.0] {
            let FluxMass {
                mass: got,
                nodes: n,
                ..
            } = flux_mass(DVec2::ZERO, DMat2::IDENTITY * (s * s), 1e-8);
            let want = -(-0.5 / (s * s)).exp_m1();
            assert!((got - want).abs() <= 1e-15 * want, "{s}: {got} vs {want}");
            // The integrand is constant: the first doubling agrees.
            assert_eq!(n, 2 * FLUX_FIRST_NODES);
        }
        // Node 0 is φ = 0, exactly on the centre.
        let got = flux_mass(DVec2::X, DMat2::IDENTITY * 0.25, 1e-8).mass;
        let want = chord_mass(DVec2::X, DMat2::IDENTITY * 0.25);
        assert!(
            got.is_finite() && (got - want).abs() <= 1e-10 * want,
            "{got} vs {want}"
        );
        let g = DiskGaussian::new(DVec2::X, DMat2::IDENTITY * 0.25);
        assert!((g.disk_mass() - want).abs() <= 1e-10 * want);
    }
}
