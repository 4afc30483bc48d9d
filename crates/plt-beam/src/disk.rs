//! Gaussian masses over the propagating disk |r̂⊥| ≤ 1 (plt-spec §4: lobes and envelopes are
//! renormalised over propagating directions), and the Gauss–Legendre rule used by tests and callers.
//!
//! [`DiskGaussian::disk_mass`]: in whitened coordinates about the mean, the mass is
//! (1/2π)∫ (e^(−ρ1²/2) − e^(−ρ2²/2)) dψ over the rays that cross the disk image (an ellipse), ρ1,2 the
//! crossing radii; a smooth periodic integrand, so the trapezoid rule converges exponentially (except for
//! a lobe centred exactly on the rim, where it is O(1/N)).
//!
//! Cost: each node is one 1 − e^(−ρ²/2) (centre inside the disk, the common case) or one e^(−ρ1²/2) and
//! one 1 − e^(−Δ) (on or outside the rim); the loops run branch-free over contiguous node arrays, four
//! nodes at a time with AVX2/FMA where the CPU has them (detected at run time), their exponentials a
//! Cody–Waite/Taylor evaluation ([`exp_neg_parts`], within 1e−15 relative of libm's `exp`/`expm1`,
//! tested; the sums within 1e−13 of the libm rule's, tested).

use glam::{DMat2, DVec2};
use std::f64::consts::TAU;

/// 16-point Gauss–Legendre nodes and weights on [−1, 1] (positive half; symmetric).
const GL16: [(f64, f64); 8] = [
    (0.09501250983763744, 0.18945061045506847),
    (0.2816035507792589, 0.1826034150449236),
    (0.45801677765722737, 0.16915651939500256),
    (0.6178762444026438, 0.14959598881657682),
    (0.755404408355003, 0.12462897125553395),
    (0.8656312023878318, 0.0951585116824929),
    (0.9445750230732326, 0.062253523938647776),
    (0.9894009349916499, 0.027152459411754058),
];

/// ∫_a^b f by composite 16-point Gauss–Legendre with `n`/16 panels (n rounded up to a multiple of 16).
pub fn gauss_legendre(a: f64, b: f64, n: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    let mut sum = 0.0;
    gauss_legendre_nodes(a, b, n, |x, w| sum += w * f(x));
    sum
}

/// The nodes x and weights w of [`gauss_legendre`]'s rule, passed to `visit(x, w)` (for integrands
/// that accumulate several integrals over the same nodes).
pub fn gauss_legendre_nodes(a: f64, b: f64, n: usize, mut visit: impl FnMut(f64, f64)) {
    let panels = n.div_ceil(16).max(1);
    let h = (b - a) / panels as f64;
    for p in 0..panels {
        let mid = a + (p as f64 + 0.5) * h;
        let half = 0.5 * h;
        for &(x, w) in &GL16 {
            visit(mid - half * x, w * half);
            visit(mid + half * x, w * half);
        }
    }
}

/// Largest number of trapezoid nodes [`DiskGaussian::disk_mass`] uses (doubling from 16).
pub const DISK_MASS_MAX_NODES: usize = 2048;

/// Smallest variance (on the narrow axis) at which [`DiskGaussian::disk_mass`] treats a lobe as flat.
const WIDE_VARIANCE: f64 = 100.0;

/// (sin ψ, cos ψ) at ψ = 2πk/[`DISK_MASS_MAX_NODES`]: the nodes of every rule `psi_sum` uses.
fn psi_nodes() -> &'static [(f64, f64); DISK_MASS_MAX_NODES] {
    static NODES: std::sync::OnceLock<[(f64, f64); DISK_MASS_MAX_NODES]> =
        std::sync::OnceLock::new();
    NODES.get_or_init(|| {
        std::array::from_fn(|k| (TAU * k as f64 / DISK_MASS_MAX_NODES as f64).sin_cos())
    })
}

/// (cos ψ, sin ψ) of the ψ-rule's nodes in doubling order, as two arrays: [0, 16) are the 16-node
/// rule's, and for n ≥ 16, [n, 2n) are the nodes that the 2n-node rule adds (offset ½ at n).
struct DoublingNodes {
    cos: [f64; DISK_MASS_MAX_NODES],
    sin: [f64; DISK_MASS_MAX_NODES],
}

fn doubling_nodes() -> &'static DoublingNodes {
    static NODES: std::sync::OnceLock<Box<DoublingNodes>> = std::sync::OnceLock::new();
    NODES.get_or_init(|| {
        let mut d = Box::new(DoublingNodes {
            cos: [0.0; DISK_MASS_MAX_NODES],
            sin: [0.0; DISK_MASS_MAX_NODES],
        });
        let fine = psi_nodes();
        let mut put = |slot: usize, k: usize| {
            d.sin[slot] = fine[k].0;
            d.cos[slot] = fine[k].1;
        };
        let stride0 = DISK_MASS_MAX_NODES / 16;
        for j in 0..16 {
            put(j, j * stride0);
        }
        let mut n = 16;
        while n < DISK_MASS_MAX_NODES {
            let stride = DISK_MASS_MAX_NODES / n;
            for j in 0..n {
                put(n + j, stride / 2 + j * stride);
            }
            n *= 2;
        }
        d
    })
}

/// 1 − e^(−x) for x ≥ 0 (x > 700 gives 1; NaN gives NaN), within 1e−15 relative of
/// `-(-x).exp_m1()` (tested): x = k ln 2 + r, |r| ≤ ln2/2, e^(−r) − 1 by its degree-13 Taylor
/// polynomial (remainder < 5e−18), 1 − e^(−x) = (1 − 2^(−k)) − 2^(−k)(e^(−r) − 1), exact in the k = 0
/// case where the cancellation would be. Branch-free; k by the 1.5·2^52 rounding trick.
#[inline(always)]
pub fn one_minus_exp_neg(x: f64) -> f64 {
    exp_neg_parts(x).1
}

/// (e^(−x), 1 − e^(−x)) for x ≥ 0 by the evaluation of [`one_minus_exp_neg`]; e^(−x) is 0 for x ≥ 700
/// (within 1e−15 relative of libm's `exp` below, tested).
#[inline(always)]
pub fn exp_neg_parts(x: f64) -> (f64, f64) {
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    const C: [f64; 13] = [
        1.0,
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
        1.0 / 39916800.0,
        1.0 / 479001600.0,
        1.0 / 6227020800.0,
    ];
    let big = x >= 700.0;
    let x = x.clamp(0.0, 700.0);
    let shifted = x * std::f64::consts::LOG2_E + ROUND;
    let k = shifted - ROUND;
    let t = -((x - k * LN2_HI) - k * LN2_LO); // −r
    let mut p = C[12];
    for c in C[..12].iter().rev() {
        p = p * t + c;
    }
    let em1 = t * p; // e^(−r) − 1
    let ki = shifted.to_bits() & 0xffff_ffff; // k, 0 ≤ k ≤ 1010
    let scale = f64::from_bits((1023 - ki) << 52); // 2^(−k)
    let e = if big { 0.0 } else { scale + scale * em1 };
    (e, (1.0 - scale) - scale * em1)
}

/// Σ over `cos`/`sin` nodes of 1 − e^(−ρ²/2), ρ where the ray μ + ρ(l11 cos, l21 cos + l22 sin)
/// leaves the unit disk (centre inside: cc = |μ|² − 1 < 0). The two forms of the root are the same
/// number, each cancellation-free for its sign of b. Branch-free over chunks, so it vectorises.
#[inline(always)]
fn inside_sum(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    const CHUNK: usize = 16;
    let [l11, l21, l22] = l;
    let mut total = 0.0;
    for (cc_, ss_) in cos.chunks(CHUNK).zip(sin.chunks(CHUNK)) {
        let mut v = [0.0; CHUNK];
        for ((out, &co), &s) in v.iter_mut().zip(cc_).zip(ss_) {
            let (lx, ly) = (l11 * co, l21 * co + l22 * s);
            let a = lx * lx + ly * ly;
            let b = mu.x * lx + mu.y * ly;
            let sq = (b * b - a * cc).sqrt();
            let rmax = if b >= 0.0 {
                -cc / (b + sq)
            } else {
                (sq - b) / a
            };
            *out = one_minus_exp_neg(0.5 * rmax * rmax);
        }
        total += v.iter().sum::<f64>();
    }
    total
}

/// The outside counterpart of [`inside_sum`] (cc = |μ|² − 1 ≥ 0): the rays with b < 0 that cross the
/// disk image do so between ρ1 and ρ2, each adding e^(−ρ1²/2)(1 − e^(−(ρ2² − ρ1²)/2)); the others 0.
#[inline(always)]
fn outside_sum(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    const CHUNK: usize = 16;
    let [l11, l21, l22] = l;
    let mut total = 0.0;
    for (cc_, ss_) in cos.chunks(CHUNK).zip(sin.chunks(CHUNK)) {
        let mut v = [0.0; CHUNK];
        for ((out, &co), &s) in v.iter_mut().zip(cc_).zip(ss_) {
            let (lx, ly) = (l11 * co, l21 * co + l22 * s);
            let a = lx * lx + ly * ly;
            let b = mu.x * lx + mu.y * ly;
            let disc = b * b - a * cc;
            let crosses = disc >= 0.0 && b < 0.0 && a > 0.0;
            let sq = disc.max(0.0).sqrt();
            let r2 = (sq - b) / a;
            let r1 = cc / (a * r2);
            let (e1, _) = exp_neg_parts(0.5 * r1 * r1);
            let (_, d) = exp_neg_parts(0.5 * (r2 * r2 - r1 * r1));
            let val = e1 * d;
            *out = if crosses { val } else { 0.0 };
        }
        total += v.iter().sum::<f64>();
    }
    total
}

#[inline(always)]
fn rule_sum(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    if cc < 0.0 {
        inside_sum(cos, sin, l, mu, cc)
    } else {
        outside_sum(cos, sin, l, mu, cc)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn rule_sum_avx2(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    rule_sum(cos, sin, l, mu, cc)
}

/// [`rule_sum`], with AVX2/FMA where the CPU has them.
fn rule_sum_dispatch(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
        {
            // SAFETY: the CPU has the features the function is compiled for.
            return unsafe { rule_sum_avx2(cos, sin, l, mu, cc) };
        }
    }
    rule_sum(cos, sin, l, mu, cc)
}

/// A 2D Gaussian over r̂⊥ (mean, covariance), and its mass over the unit disk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiskGaussian {
    pub mean: DVec2,
    pub cov: DMat2,
}

impl DiskGaussian {
    /// `cov` is clamped to a finite SPD matrix (variances in [1e−200, 1e200]).
    pub fn new(mean: DVec2, cov: DMat2) -> Self {
        let c = crate::shape_matrix::symmetrise(cov);
        let (l1, l2, v) = crate::shape_matrix::eigen_sym(c);
        let clamp = |l: f64| {
            if l.is_finite() {
                l.clamp(1e-200, 1e200)
            } else {
                1e200
            }
        };
        let (l1, l2) = (clamp(l1), clamp(l2));
        let u = DVec2::new(-v.y, v.x);
        let cov = DMat2::from_cols(
            v * (l1 * v.x) + u * (l2 * u.x),
            v * (l1 * v.y) + u * (l2 * u.y),
        );
        let mean = if mean.is_finite() { mean } else { DVec2::ZERO };
        Self { mean, cov }
    }

    /// Density over the plane (unit integral over ℝ²).
    pub fn density_plane(&self, r: DVec2) -> f64 {
        crate::diffraction::unit_gaussian(self.cov, r - self.mean)
    }

    /// ∫_{|r|≤1} density d²r by the ψ-rule of the module doc: trapezoid nodes doubled from 16 until
    /// two successive estimates agree to 1e−8 (relative; the finer one is then far more accurate) or [`DISK_MASS_MAX_NODES`] is reached.
    /// Smooth cases stop at 32–128 nodes; a lobe centred on the rim or outside the disk runs to the cap.
    ///
    /// Two closed-form limits skip the quadrature: a lobe whose 6σ ellipse lies inside the disk has
    /// mass 1 (to e^(−18) ≈ 1.5e−8, the quadrature's own tolerance), and a lobe at least 10 wide on its narrow axis is flat over the
    /// disk to second order: mass = |Σ|^(−½)/2 · exp(−½(μᵀΣ⁻¹μ + tr Σ⁻¹/4)) (the mean of the exponent
    /// over the disk; the neglected variance term is ≤ |Σ⁻¹μ|²/8 ≤ 1.3e−5 relative).
    pub fn disk_mass(&self) -> f64 {
        let (l1, l2, _) = crate::shape_matrix::eigen_sym(self.cov);
        let m = self.mean.length();
        if m + 6.0 * l1.max(0.0).sqrt() <= 1.0 {
            return 1.0;
        }
        if l2 >= WIDE_VARIANCE {
            let p = crate::shape_matrix::inverse_spd(self.cov);
            let e = self.mean.dot(p * self.mean) + 0.25 * (p.x_axis.x + p.y_axis.y);
            let v = (-0.5 * e).exp() / (2.0 * (l1 * l2).sqrt());
            if v.is_finite() {
                return v.clamp(0.0, 1.0);
            }
        }
        self.disk_mass_with_nodes().0
    }

    /// [`Self::disk_mass`] and the number of nodes it used.
    pub fn disk_mass_with_nodes(&self) -> (f64, usize) {
        let mut n = 16;
        let mut sum = self.psi_sum(n, 0.0);
        let mut est = sum / n as f64;
        while n < DISK_MASS_MAX_NODES {
            // The new nodes lie halfway between the old ones.
            sum += self.psi_sum(n, 0.5);
            n *= 2;
            let new = sum / n as f64;
            let done = (new - est).abs() <= 1e-8 * new;
            est = new;
            if done {
                break;
            }
        }
        (est.clamp(0.0, 1.0), n)
    }

    /// Σ_j f(2π(j + offset)/n), f the mass of the ray at angle ψ (module doc); `n` a power of two
    /// from 16 to [`DISK_MASS_MAX_NODES`], `offset` 0 or ½ (n < the maximum): every node is one of
    /// the finest rule's, whose sines and cosines are tabulated once.
    fn psi_sum(&self, n: usize, offset: f64) -> f64 {
        // Cholesky cov = L Lᵀ; r = μ + ρ L e(ψ).
        let c = self.cov;
        let l11 = c.x_axis.x.sqrt();
        let l21 = c.x_axis.y / l11;
        let l22 = (c.y_axis.y - l21 * l21).max(0.0).sqrt();
        let mu = self.mean;
        let cc = mu.length_squared() - 1.0;
        debug_assert!(n.is_power_of_two() && (16..=DISK_MASS_MAX_NODES).contains(&n));
        let d = doubling_nodes();
        let range = if offset == 0.0 { 0..n } else { n..2 * n };
        rule_sum_dispatch(
            &d.cos[range.clone()],
            &d.sin[range],
            [l11, l21, l22],
            mu,
            cc,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::special::erf_diff;
    use std::f64::consts::SQRT_2;

    #[test]
    fn one_minus_exp_neg_matches_libm() {
        let mut worst = 0.0f64;
        let mut x = 1e-300;
        while x < 800.0 {
            for f in [1.0, 1.37, 2.9, 5.3] {
                let y = x * f;
                let (got, want) = (one_minus_exp_neg(y), -(-y).exp_m1());
                worst = worst.max((got - want).abs() / want);
            }
            x *= 1.09;
        }
        // Around the range-reduction switch points (k + ½) ln 2.
        for k in 0..40 {
            for d in [-1e-12, 0.0, 1e-12] {
                let y = (k as f64 + 0.5) * std::f64::consts::LN_2 + d;
                let (got, want) = (one_minus_exp_neg(y), -(-y).exp_m1());
                worst = worst.max((got - want).abs() / want);
            }
        }
        assert!(worst < 1e-15, "{worst}");
        let mut worst_e = 0.0f64;
        let mut x = 1e-300;
        while x < 699.0 {
            let (got, want) = (exp_neg_parts(x).0, (-x).exp());
            worst_e = worst_e.max((got - want).abs() / want);
            x *= 1.07;
        }
        assert!(worst_e < 1e-15, "{worst_e}");
        assert_eq!(exp_neg_parts(800.0).0, 0.0);
        assert_eq!(one_minus_exp_neg(0.0), 0.0);
        assert_eq!(one_minus_exp_neg(f64::INFINITY), 1.0);
    }

    /// The vectorised loops (and the dispatch) against the plain libm evaluation of the same ψ-rule,
    /// over a sweep of centres inside the disk (to 1e−3 from the rim), on it and outside, and
    /// covariances from needle-thin to wide, anisotropic and rotated.
    #[test]
    fn vectorised_loops_match_the_libm_psi_rule() {
        let reference = |g: &DiskGaussian, n: usize| {
            let c = g.cov;
            let l11 = c.x_axis.x.sqrt();
            let l21 = c.x_axis.y / l11;
            let l22 = (c.y_axis.y - l21 * l21).max(0.0).sqrt();
            let (mu, cc) = (g.mean, g.mean.length_squared() - 1.0);
            (0..n)
                .map(|j| {
                    let (s, co) = (TAU * j as f64 / n as f64).sin_cos();
                    let le = DVec2::new(l11 * co, l21 * co + l22 * s);
                    let (a, b) = (le.length_squared(), mu.dot(le));
                    let disc = b * b - a * cc;
                    if !(disc >= 0.0) || a == 0.0 {
                        return 0.0;
                    }
                    let sq = disc.sqrt();
                    if cc < 0.0 {
                        let rmax = if b >= 0.0 {
                            -cc / (b + sq)
                        } else {
                            (-b + sq) / a
                        };
                        -(-0.5 * rmax * rmax).exp_m1()
                    } else if b < 0.0 {
                        let r2 = (-b + sq) / a;
                        let r1 = cc / (a * r2);
                        (-0.5 * r1 * r1).exp() * -(-0.5 * (r2 * r2 - r1 * r1)).exp_m1()
                    } else {
                        0.0
                    }
                })
                .sum::<f64>()
        };
        let mut worst = 0.0f64;
        for m in [0.0, 0.3, 0.7, 0.95, 0.999, 1.0, 1.001, 1.05, 1.3, 2.0] {
            for ang in [0.0, 1.0, 2.5, 4.0] {
                let mean = DVec2::new(m * f64::cos(ang), m * f64::sin(ang));
                for l1 in [1e-4, 1e-2, 0.16, 1.0, 30.0] {
                    for (ratio, rot) in [(1.0, 0.0), (0.3, 0.5), (0.01, 2.0)] {
                        let (sn, c) = f64::sin_cos(rot);
                        let r = DMat2::from_cols(DVec2::new(c, sn), DVec2::new(-sn, c));
                        let cov =
                            r * DMat2::from_diagonal(DVec2::new(l1, l1 * ratio)) * r.transpose();
                        let g = DiskGaussian::new(mean, cov);
                        for n in [16, 128, 2048] {
                            // The rule at n nodes = the 16-node sum plus each doubling's new nodes.
                            let mut got = g.psi_sum(16, 0.0);
                            let mut k = 16;
                            while k < n {
                                got += g.psi_sum(k, 0.5);
                                k *= 2;
                            }
                            let want = reference(&g, n);
                            if want > 1e-250 {
                                worst = worst.max((got - want).abs() / want);
                            } else {
                                assert!(got <= 1e-250, "{mean} {cov} {n}: {got} {want}");
                            }
                        }
                    }
                }
            }
        }
        assert!(worst < 1e-13, "{worst}");
    }

    #[test]
    fn gauss_legendre_is_exact_for_degree_31() {
        let got = gauss_legendre(-1.0, 2.0, 16, |x| x.powi(31) + 3.0 * x.powi(30));
        let want = (2f64.powi(32) - 1.0) / 32.0 + 3.0 * (2f64.powi(31) + 1.0) / 31.0;
        assert!((got / want - 1.0).abs() < 1e-14);
    }

    /// Independent disk mass: GL over x, exact erf over the chord in y (isotropic or axis-aligned cov).
    fn disk_mass_chords(mean: DVec2, sx: f64, sy: f64) -> f64 {
        // x = cos φ over the ±12σ range of the Gaussian (removes the √ endpoint behaviour of the chords).
        let (lo, hi) = (
            (mean.x + 12.0 * sx).min(1.0).acos(),
            (mean.x - 12.0 * sx).max(-1.0).acos(),
        );
        gauss_legendre(lo, hi, 1024, |phi| {
            let (sn, x) = phi.sin_cos();
            let px = (-(x - mean.x).powi(2) / (2.0 * sx * sx)).exp() / (sx * TAU.sqrt());
            let py = 0.5
                * erf_diff(
                    (-sn - mean.y) / (sy * SQRT_2),
                    (sn - mean.y) / (sy * SQRT_2),
                );
            px * py * sn
        })
    }

    #[test]
    fn disk_mass_matches_chord_quadrature() {
        for (mean, sx, sy) in [
            (DVec2::ZERO, 0.3, 0.3),
            (DVec2::new(0.6, 0.2), 0.5, 0.1),
            (DVec2::new(0.9, 0.0), 0.05, 0.02),
            (DVec2::new(0.3, 0.3), 8.0, 8.0),
            (DVec2::new(1.3, 0.0), 0.4, 0.4),
            (DVec2::new(0.2, -0.1), 1e3, 1e3),
        ] {
            let g = DiskGaussian::new(mean, DMat2::from_diagonal(DVec2::new(sx * sx, sy * sy)));
            let ((a, nodes), b) = (g.disk_mass_with_nodes(), disk_mass_chords(mean, sx, sy));
            assert!(nodes <= DISK_MASS_MAX_NODES);
            // Centre inside the disk: the ψ-rule converges exponentially (1e−9 is far above its error);
            // centre outside (TIR lobes): kinks at the tangent rays make it algebraic, ≈ 8e−7 at 2048 nodes.
            let tol = if mean.length() < 1.0 { 1e-9 } else { 1e-5 };
            assert!((a - b).abs() <= tol * b, "{mean} {sx} {sy}: {a} vs {b}");
        }
        // Wide limit: mass → π/(2π s²) = 1/(2 s²); narrow inside: → 1; narrow on the rim: → ½.
        let g = DiskGaussian::new(DVec2::ZERO, DMat2::IDENTITY * 1e8);
        assert!((g.disk_mass() * 2e8 - 1.0).abs() < 1e-7);
        assert!(
            (DiskGaussian::new(DVec2::new(0.5, 0.0), DMat2::IDENTITY * 1e-8).disk_mass() - 1.0)
                .abs()
                < 1e-12
        );
        assert_eq!(
            DiskGaussian::new(DVec2::new(0.1, 0.0), DMat2::IDENTITY * 1e-6).disk_mass(),
            1.0
        );
        let rim = DiskGaussian::new(DVec2::new(1.0, 0.0), DMat2::IDENTITY * 1e-8).disk_mass();
        // The closed-form limits agree with the quadrature at the edges of their ranges.
        let rot = |a: f64, b: f64, t: f64| {
            let (sn, c) = t.sin_cos();
            let r = DMat2::from_cols(DVec2::new(c, sn), DVec2::new(-sn, c));
            r * DMat2::from_diagonal(DVec2::new(a, b)) * r.transpose()
        };
        for (mean, cov) in [
            (DVec2::new(0.9, 0.3), rot(100.0, 100.0, 0.0)),
            (DVec2::new(0.0, 0.95), rot(1e4, 100.0, 0.7)),
            (DVec2::new(-0.6, 0.1), rot(3e3, 150.0, 2.0)),
            (
                DVec2::new(0.5, 0.0),
                rot(0.0625f64.powi(2), 0.01f64.powi(2), 0.3),
            ),
        ] {
            let g = DiskGaussian::new(mean, cov);
            let (fast, exact) = (g.disk_mass(), g.disk_mass_with_nodes().0);
            assert!(
                (fast - exact).abs() <= 2e-5 * exact,
                "{mean} {cov}: {fast} vs {exact}"
            );
        }
        assert!((rim - 0.5).abs() < 5e-3, "{rim}");
    }
}
