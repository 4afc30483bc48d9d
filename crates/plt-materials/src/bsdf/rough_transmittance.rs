//! The energy a rough dielectric interface transmits, tabulated at load time for
//! `roughplastic` and `roughcoating` (Mitsuba 0.6's `RoughTransmittance`).
//!
//! `T(μ)` is the directional albedo of the refraction lobe of `roughdielectric` for light
//! arriving at `cos θ = μ` (importance transport: no 1/η² factor), i.e. the expected
//! `(1 − F(wi·m)) G(wi, wt, m) |wi·m| D(m) / (p(m) μ)` over sampled microfacet normals `m`; its
//! cosine-weighted hemispherical average `2 ∫ T(μ) μ dμ` is the diffuse transmittance. Mitsuba
//! ships these as a precomputed 3-D table (η × α × μ) read from `data/microfacet/*.dat`; plt
//! computes the slice a material needs when the scene loads — a 1-D table in μ for a constant
//! roughness, a 2-D table over the roughness range of a texture — with deterministic stratified
//! quadrature over the microfacet sampler, so there is no data file and no range limit.
//!
//! Grid: μ = t⁴ with t uniform (as 0.6: dense at grazing angles where T changes fastest),
//! linear interpolation; the first node at t = Δt/10. The diffuse average is not taken from the
//! table but by Gauss–Legendre quadrature in μ split at the critical angle (light leaving a
//! denser medium has a kink there that a table would smear). The stratified quadrature
//! converges like 1/strata (the refraction cut-off is a discontinuity in the sample square):
//! with 64² strata T is within 1e-3 of a 4× finer rule (2e-3 for Phong at grazing angles, which
//! has no visible-normal sampler; tested).

use crate::fresnel::fresnel_dielectric;
use crate::math::refract;
use crate::microfacet::{Microfacet, MicrofacetType};
use crate::microfacet_visible::VisibleNormals;
use glam::{Vec2, Vec3};

/// Nodes in t = μ^¼.
const MU_NODES: usize = 64;
/// Strata per axis of the microfacet sample square.
const STRATA: usize = 64;
/// Roughness nodes of a textured roughness.
const ALPHA_NODES: usize = 16;

/// Which half of a [`RoughTransmittance`] a material reads: the directional table T(μ) (light
/// entering from outside, both ways through the coat) or the diffuse averages (light scattered
/// inside leaving through it). Each costs about as much as the other to build, and no material
/// reads both of one table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Part {
    Directional,
    Diffuse,
}

/// `T(μ)` or its diffuse average ([`Part`]) for one distribution type and relative index, over a
/// roughness range.
#[derive(Clone, Debug)]
pub struct RoughTransmittance {
    alpha_min: f32,
    alpha_max: f32,
    /// `alphas × MU_NODES` values, row per roughness node (empty for [`Part::Diffuse`]).
    table: Vec<f32>,
    /// Diffuse transmittance per roughness node (empty for [`Part::Directional`]).
    diffuse: Vec<f32>,
}

/// t of μ-node `i`.
fn node_t(i: usize) -> f32 {
    let dt = 1.0 / (MU_NODES - 1) as f32;
    if i == 0 {
        dt / 10.0
    } else {
        i as f32 * dt
    }
}

/// T(μ) by stratified quadrature over the sample square of `d`'s normal sampler.
///
/// The weight is (1 − F) D G |wi·m| / (pdf μ); for visible normals what depends on `wi` alone
/// (the sampler's set-up, G1(wi) of G) is found once for the 4096 normals
/// ([`VisibleNormals`]), and D(m) once for the weight and the pdf: the same values, bit for bit,
/// as drawing each normal with [`Microfacet::sample`] and evaluating D and G afresh.
pub fn transmittance(d: &Microfacet, eta: f32, mu: f32, strata: usize) -> f32 {
    let mu = mu.clamp(1e-6, 1.0);
    let wi = Vec3::new((1.0 - mu * mu).max(0.0).sqrt(), 0.0, mu);
    let visible = if d.sample_visible {
        match VisibleNormals::new(d, wi) {
            Some(v) => Some(v),
            None => return 0.0,
        }
    } else {
        None
    };
    let g1_wi = d.g1_front(wi);
    let mut sum = 0.0f64;
    for i in 0..strata {
        for j in 0..strata {
            let u = Vec2::new(
                (i as f32 + 0.5) / strata as f32,
                (j as f32 + 0.5) / strata as f32,
            );
            let sampled = match &visible {
                Some(v) => v.sample(u),
                None => d.sample(wi, u).map(|(m, pdf)| (m, pdf, d.d(m))),
            };
            let Some((m, pdf, dm)) = sampled else {
                continue;
            };
            let (f, cos_t) = fresnel_dielectric(wi.dot(m), eta);
            if cos_t == 0.0 {
                continue;
            }
            let wt = refract(wi, m, eta, cos_t);
            if wt.z >= 0.0 {
                continue;
            }
            // d.g(wi, wt, m) with G1(wi, m) from its front value.
            let g1i = if wi.dot(m) * wi.z <= 0.0 { 0.0 } else { g1_wi };
            let g = g1i * d.g1(wt, m);
            let w = (1.0 - f) * dm * g * wi.dot(m).abs() / (pdf * mu);
            if w.is_finite() {
                sum += w as f64;
            }
        }
    }
    ((sum / (strata * strata) as f64) as f32).clamp(0.0, 1.0)
}

impl RoughTransmittance {
    /// Both parts for `kind` with relative index `eta` (the side light arrives from over the
    /// other) and roughness in `[alpha_min, alpha_max]` (one row when they are equal).
    pub fn new(kind: MicrofacetType, eta: f32, alpha_min: f32, alpha_max: f32, vis: bool) -> Self {
        Self::build(kind, eta, (alpha_min, alpha_max), vis, (true, true))
    }

    /// The one `part` a material reads, as [`Self::new`] computes it.
    pub fn part(
        part: Part,
        kind: MicrofacetType,
        eta: f32,
        (alpha_min, alpha_max): (f32, f32),
        vis: bool,
    ) -> Self {
        let parts = (part == Part::Directional, part == Part::Diffuse);
        Self::build(kind, eta, (alpha_min, alpha_max), vis, parts)
    }

    /// The tables of the parts asked for (directional, diffuse).
    ///
    /// Every T(μ) of every row — the table's nodes and the diffuse rule's — is an independent
    /// quadrature, so they are found in parallel (a scene's roughplastic plates took seconds to
    /// load on one thread) and then summed in the order of [`diffuse_transmittance`], so the
    /// tables are the same for any number of threads.
    fn build(
        kind: MicrofacetType,
        eta: f32,
        (alpha_min, alpha_max): (f32, f32),
        vis: bool,
        (directional, diffuse_part): (bool, bool),
    ) -> Self {
        use rayon::prelude::*;
        let rows = if alpha_max > alpha_min {
            ALPHA_NODES
        } else {
            1
        };
        let dists: Vec<Microfacet> = (0..rows)
            .map(|r| {
                let alpha = if rows == 1 {
                    alpha_min
                } else {
                    alpha_min + (alpha_max - alpha_min) * r as f32 / (rows - 1) as f32
                };
                Microfacet::new(kind, alpha, alpha, vis)
            })
            .collect();
        let rule = if diffuse_part {
            diffuse_rule(eta)
        } else {
            Vec::new()
        };
        let nodes = if directional { MU_NODES } else { 0 };
        let per_row = nodes + rule.len();
        let mu = |j: usize| {
            if j < nodes {
                node_t(j).powi(4)
            } else {
                rule[j - nodes].0
            }
        };
        let values: Vec<f32> = (0..rows * per_row)
            .into_par_iter()
            .map(|k| transmittance(&dists[k / per_row], eta, mu(k % per_row), STRATA))
            .collect();
        let mut table = Vec::with_capacity(rows * nodes);
        let mut diffuse = Vec::with_capacity(rows);
        for row in values.chunks_exact(per_row) {
            table.extend_from_slice(&row[..nodes]);
            if diffuse_part {
                diffuse.push(diffuse_sum(&rule, &row[nodes..]));
            }
        }
        RoughTransmittance {
            alpha_min,
            alpha_max,
            table,
            diffuse,
        }
    }

    /// The roughness row coordinate of `alpha` (clamped to the table's range).
    #[inline]
    fn row(&self, alpha: f32) -> (usize, f32) {
        let rows = self.diffuse.len().max(self.table.len() / MU_NODES);
        if rows == 1 {
            return (0, 0.0);
        }
        let x = ((alpha - self.alpha_min) / (self.alpha_max - self.alpha_min)).clamp(0.0, 1.0)
            * (rows - 1) as f32;
        let r = (x as usize).min(rows - 2);
        (r, x - r as f32)
    }

    /// `T(|μ|)` at roughness `alpha` (a table with its [`Part::Directional`]).
    #[inline]
    pub fn eval(&self, mu: f32, alpha: f32) -> f32 {
        debug_assert!(
            !self.table.is_empty(),
            "a diffuse-only table read directionally"
        );
        let t = mu.abs().min(1.0).sqrt().sqrt();
        let dt = 1.0 / (MU_NODES - 1) as f32;
        let i = ((t / dt) as usize).min(MU_NODES - 2);
        let at_row = |r: usize| {
            let row = &self.table[r * MU_NODES..(r + 1) * MU_NODES];
            // node 0 sits at dt/10: below it, hold its value (T varies little there)
            if i == 0 && t < node_t(0) {
                return row[0];
            }
            let (t0, t1) = (node_t(i), node_t(i + 1));
            let g = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
            row[i] + g * (row[i + 1] - row[i])
        };
        let (r, fr) = self.row(alpha);
        if fr == 0.0 {
            return at_row(r);
        }
        at_row(r) * (1.0 - fr) + at_row(r + 1) * fr
    }

    /// The diffuse transmittance `2 ∫ T(μ) μ dμ` at roughness `alpha` (a table with its
    /// [`Part::Diffuse`]).
    #[inline]
    pub fn eval_diffuse(&self, alpha: f32) -> f32 {
        debug_assert!(
            !self.diffuse.is_empty(),
            "a directional table read for its average"
        );
        let (r, fr) = self.row(alpha);
        if fr == 0.0 {
            return self.diffuse[r];
        }
        self.diffuse[r] * (1.0 - fr) + self.diffuse[r + 1] * fr
    }
}

/// `2 ∫₀¹ T(μ) μ dμ` by 24-point Gauss–Legendre on each side of the critical cosine
/// `√(1 − η²)` (for `eta` < 1; one interval otherwise).
pub fn diffuse_transmittance(d: &Microfacet, eta: f32) -> f32 {
    let rule = diffuse_rule(eta);
    let t: Vec<f32> = rule
        .iter()
        .map(|&(mu, _)| transmittance(d, eta, mu, STRATA))
        .collect();
    diffuse_sum(&rule, &t)
}

/// The nodes μ of [`diffuse_transmittance`]'s rule and their weights, 2μ included.
fn diffuse_rule(eta: f32) -> Vec<(f32, f64)> {
    let mu_c = if eta < 1.0 {
        (1.0 - eta * eta).max(0.0).sqrt()
    } else {
        0.0
    };
    let mut rule = Vec::with_capacity(48);
    for (a, b) in [(0.0f64, mu_c as f64), (mu_c as f64, 1.0)] {
        if b <= a {
            continue;
        }
        for (x, w) in GAUSS_LEGENDRE_24 {
            let mu = 0.5 * (a + b) + 0.5 * (b - a) * x;
            rule.push((mu as f32, 0.5 * (b - a) * w * 2.0 * mu));
        }
    }
    rule
}

/// [`diffuse_transmittance`] from T at its rule's nodes, summed in the rule's order.
fn diffuse_sum(rule: &[(f32, f64)], t: &[f32]) -> f32 {
    let mut sum = 0.0f64;
    for (&(_, w), &t) in rule.iter().zip(t) {
        sum += w * t as f64;
    }
    (sum as f32).clamp(0.0, 1.0)
}

/// Nodes and weights of the 24-point Gauss–Legendre rule on [−1, 1] (Abramowitz & Stegun,
/// table 25.4), as (node, weight) pairs for both signs.
const GAUSS_LEGENDRE_24: [(f64, f64); 24] = {
    const H: [(f64, f64); 12] = [
        (0.0640568928626056, 0.1279381953467522),
        (0.1911188674736163, 0.1258374563468283),
        (0.3150426796961634, 0.1216704729278034),
        (0.4337935076260451, 0.1155056680537256),
        (0.5454214713888395, 0.1074442701159656),
        (0.6480936519369755, 0.0976186521041139),
        (0.7401241915785544, 0.0861901615319533),
        (0.820001985973903, 0.0733464814110803),
        (0.886415527004401, 0.0592985849154368),
        (0.9382745520027328, 0.0442774388174198),
        (0.9747285559713095, 0.0285313886289337),
        (0.9951872199970214, 0.0123412297999872),
    ];
    let mut out = [(0.0, 0.0); 24];
    let mut i = 0;
    while i < 12 {
        out[2 * i] = (H[i].0, H[i].1);
        out[2 * i + 1] = (-H[i].0, H[i].1);
        i += 1;
    }
    out
};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fresnel::fresnel_diffuse_reflectance;

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        // exact up to degree 47: ∫ x^46 dx over [−1, 1] = 2/47
        let s: f64 = GAUSS_LEGENDRE_24.iter().map(|(x, w)| w * x.powi(46)).sum();
        assert!((s - 2.0 / 47.0).abs() < 1e-13, "{s}");
        let w: f64 = GAUSS_LEGENDRE_24.iter().map(|(_, w)| w).sum();
        assert!((w - 2.0).abs() < 1e-14);
    }

    #[test]
    fn smooth_limit_is_one_minus_fresnel() {
        // α → 0: T(μ) = 1 − F(μ), and the diffuse average 1 − F_dr.
        for eta in [1.33f32, 1.5, 1.0 / 1.5] {
            let t = RoughTransmittance::new(MicrofacetType::Ggx, eta, 1e-3, 1e-3, true);
            for mu in [1.0f32, 0.7, 0.3, 0.1] {
                let want = 1.0 - fresnel_dielectric(mu, eta).0;
                assert!((t.eval(mu, 1e-3) - want).abs() < 2e-3, "η {eta} μ {mu}");
            }
            let want = 1.0 - fresnel_diffuse_reflectance(eta);
            assert!(
                (t.eval_diffuse(1e-3) - want).abs() < 3e-3,
                "η {eta}: {}",
                t.eval_diffuse(1e-3)
            );
        }
    }

    #[test]
    fn quadrature_has_converged() {
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            let d = Microfacet::new(kind, 0.4, 0.4, true);
            for mu in [0.9f32, 0.3, 0.05] {
                let a = transmittance(&d, 1.5, mu, STRATA);
                let b = transmittance(&d, 1.5, mu, 4 * STRATA);
                // Phong has no visible-normal sampler: its weights grow like 1/μ at grazing
                // incidence (measured: 1.2e-3 at μ = 0.05), the others stay below 1e-3.
                let tol = if kind == MicrofacetType::Phong {
                    2e-3
                } else {
                    1e-3
                };
                assert!((a - b).abs() < tol, "{kind:?} μ {mu}: {a} vs {b}");
            }
        }
    }

    /// The tables, found in parallel, are the serial quadratures' values bit for bit: every node,
    /// and the diffuse average, of a constant roughness's row at 1 and 3 threads and of the first
    /// and last rows of a textured roughness's; and either part built alone is the same.
    #[test]
    fn parallel_tables_are_the_serial_quadratures() {
        let cases = [
            (1.5f32, 0.2f32, 0.2f32, 1),
            (1.5, 0.2, 0.2, 3),
            (1.0 / 1.5, 0.05, 0.6, 2),
        ];
        for (eta, lo, hi, threads) in cases {
            let kind = MicrofacetType::Ggx;
            let t = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| RoughTransmittance::new(kind, eta, lo, hi, true));
            let rows = t.diffuse.len();
            assert_eq!(rows, if hi > lo { ALPHA_NODES } else { 1 });
            for r in [0, rows - 1] {
                // The row's roughness as `new` spaces them.
                let alpha = if rows == 1 {
                    lo
                } else {
                    lo + (hi - lo) * r as f32 / (rows - 1) as f32
                };
                let d = Microfacet::new(kind, alpha, alpha, true);
                for i in 0..MU_NODES {
                    let want = transmittance(&d, eta, node_t(i).powi(4), STRATA);
                    assert_eq!(t.table[r * MU_NODES + i].to_bits(), want.to_bits());
                }
                let want = diffuse_transmittance(&d, eta);
                assert_eq!(t.diffuse[r].to_bits(), want.to_bits(), "η {eta} row {r}");
            }
            // Each part alone is that part of the whole, and holds nothing of the other.
            let part = |p| RoughTransmittance::part(p, kind, eta, (lo, hi), true);
            let (dir, dif) = (part(Part::Directional), part(Part::Diffuse));
            assert_eq!(dir.table, t.table);
            assert_eq!(dif.diffuse, t.diffuse);
            assert!(dir.diffuse.is_empty() && dif.table.is_empty());
            for mu in [0.05f32, 0.5, 1.0] {
                for a in [lo, 0.5 * (lo + hi), hi] {
                    assert_eq!(dir.eval(mu, a).to_bits(), t.eval(mu, a).to_bits());
                    assert_eq!(dif.eval_diffuse(a).to_bits(), t.eval_diffuse(a).to_bits());
                }
            }
        }
    }

    #[test]
    fn interpolation_and_roughness_rows() {
        let t = RoughTransmittance::new(MicrofacetType::Beckmann, 1.5, 0.1, 0.5, true);
        let d = Microfacet::new(MicrofacetType::Beckmann, 0.3, 0.3, true);
        for mu in [0.95f32, 0.5, 0.2] {
            let direct = transmittance(&d, 1.5, mu, STRATA);
            // α = 0.3 lies between rows; linear interpolation in α and t is accurate to 1e-2
            assert!((t.eval(mu, 0.3) - direct).abs() < 1e-2, "μ {mu}");
        }
        // values stay in [0, 1], also at and below the first node
        for a in [0.1f32, 0.3, 0.5] {
            for mu in [0.0f32, 1e-4, 0.5, 1.0] {
                let v = t.eval(mu, a);
                assert!((0.0..=1.0).contains(&v));
            }
            assert!((0.0..=1.0).contains(&t.eval_diffuse(a)));
        }
    }
}
