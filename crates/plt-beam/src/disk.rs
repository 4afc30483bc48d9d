//! Gaussian masses over the propagating disk |r̂⊥| ≤ 1 (plt-spec §4: lobes and envelopes are
//! renormalised over propagating directions), and the Gauss–Legendre rule used by tests and callers.
//!
//! [`DiskCov::mass`] (and [`DiskGaussian::disk_mass`]) takes one of two trapezoid rules over an
//! angle, each converging exponentially where the other is slow: the flux rule of
//! [`crate::disk_flux`] (over the disk's rim; its node count falls with the lobe's width) for broad
//! lobes, and for narrow ones the ψ-rule (over rays from the centre; its node count falls with the
//! centre's distance to the rim): in whitened coordinates about the mean, the mass is
//! (1/2π)∫ (e^(−ρ1²/2) − e^(−ρ2²/2)) dψ over the rays that cross the disk image (an ellipse), ρ1,2 the
//! crossing radii; a smooth periodic integrand, so the trapezoid rule converges exponentially (except for
//! a lobe centred exactly on the rim, where it is O(1/N)).
//!
//! Cost: each ψ-rule node is one 1 − e^(−ρ²/2) (centre inside the disk, the common case) or one
//! e^(−ρ1²/2) and one 1 − e^(−Δ) (on or outside the rim); the loops run branch-free over contiguous node
//! arrays, four nodes at a time with AVX2/FMA where the CPU has them (detected at run time), their
//! exponentials a Cody–Waite/Taylor evaluation ([`exp_neg_parts`], within 1e−15 relative of libm's
//! `exp`/`expm1`, tested; the sums within 1e−13 of the libm rule's, tested).

pub use crate::fast_exp::{exp_neg_parts, one_minus_exp_neg};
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

/// (cos ψ, sin ψ) of a trapezoid rule's nodes in doubling order, as two arrays: [0, first) are the
/// `first`-node rule's, and for n ≥ first, [n, 2n) are the nodes that the 2n-node rule adds (offset ½
/// at n). Every node is one of the finest rule's.
pub(crate) struct DoublingNodes {
    pub(crate) cos: [f64; DISK_MASS_MAX_NODES],
    pub(crate) sin: [f64; DISK_MASS_MAX_NODES],
}

/// The [`DoublingNodes`] whose first rule has `first` nodes (a power of two ≤ [`DISK_MASS_MAX_NODES`]).
pub(crate) fn doubling_nodes_from(first: usize) -> Box<DoublingNodes> {
    let mut d = Box::new(DoublingNodes {
        cos: [0.0; DISK_MASS_MAX_NODES],
        sin: [0.0; DISK_MASS_MAX_NODES],
    });
    let fine = psi_nodes();
    let mut put = |slot: usize, k: usize| {
        d.sin[slot] = fine[k].0;
        d.cos[slot] = fine[k].1;
    };
    let stride0 = DISK_MASS_MAX_NODES / first;
    for j in 0..first {
        put(j, j * stride0);
    }
    let mut n = first;
    while n < DISK_MASS_MAX_NODES {
        let stride = DISK_MASS_MAX_NODES / n;
        for j in 0..n {
            put(n + j, stride / 2 + j * stride);
        }
        n *= 2;
    }
    d
}

/// The ψ-rule's nodes, from 16.
fn doubling_nodes() -> &'static DoublingNodes {
    static NODES: std::sync::OnceLock<Box<DoublingNodes>> = std::sync::OnceLock::new();
    NODES.get_or_init(|| doubling_nodes_from(16))
}

/// Σ over `cos`/`sin` nodes of 1 − e^(−ρ²/2), ρ where the ray μ + ρ(l11 cos, l21 cos + l22 sin)
/// leaves the unit disk (centre inside: cc = |μ|² − 1 < 0). The two forms of the root are the same
/// number, each cancellation-free for its sign of b. Branch-free over chunks, so it vectorises.
#[inline(always)]
fn inside_sum(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    let [l11, l21, l22] = l;
    chunk_sums(cos, sin, |co, s| {
        let (lx, ly) = (l11 * co, l21 * co + l22 * s);
        let a = lx * lx + ly * ly;
        let b = mu.x * lx + mu.y * ly;
        let sq = (b * b - a * cc).sqrt();
        let rmax = if b >= 0.0 {
            -cc / (b + sq)
        } else {
            (sq - b) / a
        };
        one_minus_exp_neg(0.5 * rmax * rmax)
    })
}

/// Σ f(cos, sin) over the nodes, summed per chunk of 16 terms and then over the chunks: the whole
/// chunks (every ψ-rule node count is a multiple of 16) in a fixed-length loop that vectorises
/// without a partial chunk's bounds handling, then any rest.
#[inline(always)]
fn chunk_sums(cos: &[f64], sin: &[f64], f: impl Fn(f64, f64) -> f64) -> f64 {
    const CHUNK: usize = 16;
    let mut total = 0.0;
    for (cc, ss) in cos.chunks_exact(CHUNK).zip(sin.chunks_exact(CHUNK)) {
        let (cc, ss): (&[f64; CHUNK], &[f64; CHUNK]) =
            (cc.try_into().unwrap(), ss.try_into().unwrap());
        let mut v = [0.0; CHUNK];
        for ((out, &c), &s) in v.iter_mut().zip(cc).zip(ss) {
            *out = f(c, s);
        }
        total += v.iter().sum::<f64>();
    }
    let (cr, sr) = (
        cos.chunks_exact(CHUNK).remainder(),
        sin.chunks_exact(CHUNK).remainder(),
    );
    let rest = cr.len().min(sr.len());
    if rest > 0 {
        let mut v = [0.0; CHUNK];
        for (out, (&c, &s)) in v.iter_mut().zip(cr.iter().zip(sr)) {
            *out = f(c, s);
        }
        total += v[..rest].iter().sum::<f64>();
    }
    total
}

/// The outside counterpart of [`inside_sum`] (cc = |μ|² − 1 ≥ 0): the rays with b < 0 that cross the
/// disk image do so between ρ1 and ρ2, each adding e^(−ρ1²/2)(1 − e^(−(ρ2² − ρ1²)/2)); the others 0.
#[inline(always)]
fn outside_sum(cos: &[f64], sin: &[f64], l: [f64; 3], mu: DVec2, cc: f64) -> f64 {
    let [l11, l21, l22] = l;
    chunk_sums(cos, sin, |co, s| {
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
        if crosses {
            val
        } else {
            0.0
        }
    })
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

/// `cov` as a finite SPD matrix: symmetrised, its eigenvalues clamped to [1e−200, 1e200].
fn clamp_cov(cov: DMat2) -> DMat2 {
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
    DMat2::from_cols(
        v * (l1 * v.x) + u * (l2 * u.x),
        v * (l1 * v.y) + u * (l2 * u.y),
    )
}

/// Narrow-axis variance from which [`DiskCov::mass`] takes the flux rule wherever the centre lies.
const FLUX_VARIANCE: f64 = 0.2 * 0.2;
/// Narrow-axis variance from which it takes the flux rule for a centre at |μ| ≥ [`FLUX_NEAR_RIM`].
const FLUX_VARIANCE_NEAR_RIM: f64 = 0.08 * 0.08;
const FLUX_NEAR_RIM: f64 = 0.9;
/// Agreement of two successive flux-rule estimates at which the finer one is taken.
const FLUX_TOL: f64 = 1e-8;
/// The error, relative, that the flux rule's extrapolation may leave in a broad lobe's mass
/// ([`crate::disk_flux::FluxStop`]): about one f32 ulp (6e−8) of the image that the mass scales,
/// and far below any Monte Carlo noise (a bias of 1e−7 of a pixel is seen above a relative noise
/// of 1/√spp only past 1e14 samples); observed within 5e−9 (within 1e−11 over the LED demo's).
const FLUX_EXTRAPOLATED_TOL: f64 = 1e-7;

/// A covariance over r̂⊥ prepared for the disk masses of the Gaussians that share it (a grating's
/// orders differ only in their centres): clamped as [`DiskGaussian::new`] clamps it, with its
/// eigenvalues. `DiskCov::new(cov).mass(mean)` is `DiskGaussian::new(mean, cov).disk_mass()` bit for
/// bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiskCov {
    cov: DMat2,
    /// Eigenvalues, l1 ≥ l2.
    l1: f64,
    l2: f64,
}

impl DiskCov {
    pub fn new(cov: DMat2) -> Self {
        Self::clamped(clamp_cov(cov))
    }

    /// `cov` already clamped ([`clamp_cov`]).
    fn clamped(cov: DMat2) -> Self {
        let (l1, l2, _) = crate::shape_matrix::eigen_sym(cov);
        Self { cov, l1, l2 }
    }

    /// ∫_{|r|≤1} N(r; `mean`, cov) d²r (a non-finite mean is taken as 0, as [`DiskGaussian::new`]
    /// takes it), within 1e−9 relative (tested against an independent chord quadrature) except for
    /// the ψ-rule's lobes centred on or outside the rim (within 1e−5).
    ///
    /// Two closed-form limits skip the quadrature: a lobe whose 6σ ellipse lies inside the disk has
    /// mass 1 (to e^(−18) ≈ 1.5e−8, the quadrature's own tolerance), and a lobe at least 10 wide on
    /// its narrow axis is flat over the disk to second order: mass = |Σ|^(−½)/2 · exp(−½(μᵀΣ⁻¹μ +
    /// tr Σ⁻¹/4)) (the mean of the exponent over the disk; the neglected variance term is
    /// ≤ |Σ⁻¹μ|²/8 ≤ 1.3e−5 relative). Otherwise the rule whose convergence suits the lobe: the flux
    /// rule ([`crate::disk_flux`]), whose node count falls with the lobe's width, for a lobe at least
    /// 0.2 wide on its narrow axis (0.08 for a centre at |μ| ≥ 0.9, on or outside the rim, where the
    /// ψ-rule is slow); the ψ-rule ([`DiskGaussian::disk_mass_with_nodes`]), whose node count falls
    /// with the centre's distance to the rim, for narrower ones. Where the flux rule's terms cancel
    /// (a narrow lobe far outside the disk) beyond 1e−10 of the result, the ψ-rule is taken instead.
    pub fn mass(&self, mean: DVec2) -> f64 {
        let mean = if mean.is_finite() { mean } else { DVec2::ZERO };
        match self.rule(mean) {
            Rule::Value(v) => v,
            Rule::Flux => {
                let f = crate::disk_flux::flux_mass_stopping(mean, self.cov, self.flux_stop());
                self.flux_or_psi(mean, f)
            }
            Rule::Psi => self.psi(mean),
        }
    }

    /// [`Self::mass`] at μ₀ + j d into `out[j]` for every j < `want.len()` with `want[j]` (the
    /// others untouched): the same rule per centre, the flux rule's centres evaluated together
    /// ([`crate::disk_flux_line`]), so the same masses to rounding (1e−12 relative plus 1e−15 × the
    /// flux terms' cancellation, which is ≤ 1e6 where the flux rule is kept; tested) at a fraction of
    /// the cost: a grating's orders share their lobes' covariance.
    pub fn masses_on_line(&self, mu0: DVec2, d: DVec2, want: &[bool], out: &mut [f64]) {
        use crate::disk_flux_line::BLOCK;
        for (b, (want, out)) in want.chunks(BLOCK).zip(out.chunks_mut(BLOCK)).enumerate() {
            self.masses_on_block(mu0 + d * (b * BLOCK) as f64, d, want, out);
        }
    }

    /// [`Self::masses_on_line`] for at most [`crate::disk_flux_line::BLOCK`] centres.
    fn masses_on_block(&self, mu0: DVec2, d: DVec2, want: &[bool], out: &mut [f64]) {
        use crate::disk_flux::FluxMass;
        use crate::disk_flux_line::{flux_masses_on_line, line_supported, BLOCK};
        let count = want.len().min(out.len()).min(BLOCK);
        let mean = |j: usize| mu0 + d * j as f64;
        let mut flux = [false; BLOCK];
        let (mut first, mut last) = (usize::MAX, 0);
        for j in (0..count).filter(|&j| want[j]) {
            let m = mean(j);
            if !m.is_finite() {
                out[j] = self.mass(m);
                continue;
            }
            match self.rule(m) {
                Rule::Value(v) => out[j] = v,
                Rule::Psi => out[j] = self.psi(m),
                Rule::Flux => {
                    flux[j] = true;
                    (first, last) = (first.min(j), j);
                }
            }
        }
        if first > last {
            return;
        }
        let span = first..last + 1;
        if !line_supported(mean(first), d, span.len(), 1.0 / self.l2) {
            for j in span.filter(|&j| flux[j]) {
                out[j] = self.mass(mean(j));
            }
            return;
        }
        let mut found = [FluxMass {
            mass: 0.0,
            nodes: 0,
            cancellation: f64::INFINITY,
        }; BLOCK];
        flux_masses_on_line(
            mean(first),
            d,
            self.cov,
            self.flux_stop(),
            &flux[span.clone()],
            &mut found[..span.len()],
        );
        for j in span.filter(|&j| flux[j]) {
            out[j] = self.flux_or_psi(mean(j), found[j - first]);
        }
    }

    /// The flux rule's stopping test: extrapolated for lobes at least 0.2 wide on their narrow axis,
    /// where it is valid; agreement for the narrower ones it takes near the rim.
    fn flux_stop(&self) -> crate::disk_flux::FluxStop {
        use crate::disk_flux::FluxStop;
        FluxStop {
            agree: FLUX_TOL,
            extrapolate: (self.l2 >= FLUX_VARIANCE).then_some(FLUX_EXTRAPOLATED_TOL),
        }
    }

    /// Which rule [`Self::mass`] takes at a finite `mean`, or the value of a closed form.
    fn rule(&self, mean: DVec2) -> Rule {
        let (l1, l2) = (self.l1, self.l2);
        let m = mean.length();
        if m + 6.0 * l1.max(0.0).sqrt() <= 1.0 {
            return Rule::Value(1.0);
        }
        if l2 >= WIDE_VARIANCE {
            let p = crate::shape_matrix::inverse_spd(self.cov);
            let e = mean.dot(p * mean) + 0.25 * (p.x_axis.x + p.y_axis.y);
            let v = (-0.5 * e).exp() / (2.0 * (l1 * l2).sqrt());
            if v.is_finite() {
                return Rule::Value(v.clamp(0.0, 1.0));
            }
        }
        if l2 >= FLUX_VARIANCE || (m >= FLUX_NEAR_RIM && l2 >= FLUX_VARIANCE_NEAR_RIM) {
            Rule::Flux
        } else {
            Rule::Psi
        }
    }

    /// The flux rule's result where its terms do not cancel beyond 1e−10 of it, else the ψ-rule's.
    fn flux_or_psi(&self, mean: DVec2, f: crate::disk_flux::FluxMass) -> f64 {
        if f.cancellation <= 1e6 {
            f.mass.clamp(0.0, 1.0)
        } else {
            self.psi(mean)
        }
    }

    fn psi(&self, mean: DVec2) -> f64 {
        DiskGaussian {
            mean,
            cov: self.cov,
        }
        .disk_mass_with_nodes()
        .0
    }
}

/// The rule [`DiskCov::mass`] takes.
enum Rule {
    Value(f64),
    Flux,
    Psi,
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
        let mean = if mean.is_finite() { mean } else { DVec2::ZERO };
        Self {
            mean,
            cov: clamp_cov(cov),
        }
    }

    /// Density over the plane (unit integral over ℝ²).
    pub fn density_plane(&self, r: DVec2) -> f64 {
        crate::diffraction::unit_gaussian(self.cov, r - self.mean)
    }

    /// ∫_{|r|≤1} density d²r ([`DiskCov::mass`]).
    pub fn disk_mass(&self) -> f64 {
        DiskCov::clamped(self.cov).mass(self.mean)
    }

    /// The ψ-rule of the module doc: trapezoid nodes doubled from 16 until two successive estimates
    /// agree to 1e−8 (relative; the finer one is then far more accurate) or [`DISK_MASS_MAX_NODES`] is
    /// reached; with the number of nodes it used. Smooth cases stop at 32–128 nodes; a lobe centred on
    /// the rim or outside the disk runs to the cap.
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

    /// The vectorised loops (and the dispatch) against the plain libm evaluation of the same ψ-rule,
    /// over a sweep of centres inside the disk (to 1e−3 from the rim), on it and outside, and
    /// covariances from needle-thin to wide, anisotropic and rotated.
    /// chunk_sums is the per-chunk summation of the loops as first written (chunks(16), a
    /// zero-padded last chunk) bit for bit, for whole and partial chunk counts, on both rules'
    /// terms (so the ψ-rule's sums did not change).
    #[test]
    fn chunk_sums_sum_as_the_chunked_loops_did() {
        let reference = |cos: &[f64], sin: &[f64], f: &dyn Fn(f64, f64) -> f64| {
            let mut total = 0.0;
            for (cc, ss) in cos.chunks(16).zip(sin.chunks(16)) {
                let mut v = [0.0; 16];
                for ((out, &c), &s) in v.iter_mut().zip(cc).zip(ss) {
                    *out = f(c, s);
                }
                total += v.iter().sum::<f64>();
            }
            total
        };
        let d = doubling_nodes();
        let (l, mu) = ([0.3, 0.1, 0.2], DVec2::new(0.4, -0.3));
        for n in [1, 7, 16, 33, 64, 512, DISK_MASS_MAX_NODES] {
            let (c, s) = (&d.cos[..n], &d.sin[..n]);
            for (mu, cc) in [
                (mu, mu.length_squared() - 1.0),
                (mu * 3.0, 9.0 * mu.length_squared() - 1.0),
            ] {
                let got = rule_sum_dispatch(c, s, l, mu, cc);
                let want = if cc < 0.0 {
                    reference(c, s, &|co, sn| inside_sum(&[co], &[sn], l, mu, cc))
                } else {
                    reference(c, s, &|co, sn| outside_sum(&[co], &[sn], l, mu, cc))
                };
                assert_eq!(got.to_bits(), want.to_bits(), "{n} {mu}");
            }
        }
    }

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
    /// [`DiskGaussian::disk_mass`] against the chord quadrature on both sides of the thresholds that
    /// choose its rule (narrow-axis standard deviation 0.2 anywhere, 0.08 from |μ| = 0.9 on): the
    /// same accuracy from either rule, 1e−9 relative, except the ψ-rule's lobes centred outside the
    /// disk (1e−5, its kinks); and a prepared covariance gives the same masses bit for bit.
    #[test]
    fn either_rule_matches_chord_quadrature_at_the_thresholds() {
        use crate::disk_flux::tests::{chord_mass, rotated};
        for m in [0.0, 0.5, 0.899, 0.9, 0.97, 1.0, 1.05, 1.3] {
            for s in [0.079, 0.08, 0.081, 0.199, 0.2, 0.201, 0.5] {
                for (ratio, rot) in [(1.0, 0.0), (0.25, 0.6), (0.05, 2.2)] {
                    let mean = DVec2::new(m * 0.8, -m * 0.6);
                    let cov = rotated(s * s / ratio, s * s, rot);
                    let g = DiskGaussian::new(mean, cov);
                    let (got, want) = (g.disk_mass(), chord_mass(mean, cov));
                    let flux = s * s >= FLUX_VARIANCE
                        || (m >= FLUX_NEAR_RIM && s * s >= FLUX_VARIANCE_NEAR_RIM);
                    let tol = if m >= 1.0 && !flux { 1e-5 } else { 1e-9 };
                    assert!(
                        (got - want).abs() <= tol * want,
                        "{mean} {cov} (flux {flux}): {got} vs {want}"
                    );
                    assert_eq!(DiskCov::new(cov).mass(mean).to_bits(), got.to_bits());
                }
            }
        }
    }
}
