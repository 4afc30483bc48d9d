//! Pearson's χ² test of a direction sampler against its density, on a (cos θ, φ) grid.

use glam::Vec3;
use plt_materials::Frame;
use std::f32::consts::PI;

/// A cell grid on the sphere around `axis` for χ² tests: cos θ between consecutive `cos_edges`
/// (descending from 1 to −1), φ in `n_phi` equal slices.
pub struct Grid {
    pub frame: Frame,
    pub cos_edges: Vec<f32>,
    pub n_phi: usize,
}

impl Grid {
    pub fn uniform(axis: Vec3, n_cos: usize, n_phi: usize) -> Grid {
        let cos_edges = (0..=n_cos)
            .map(|i| 1.0 - 2.0 * i as f32 / n_cos as f32)
            .collect();
        Grid {
            frame: Frame::from_normal(axis),
            cos_edges,
            n_phi,
        }
    }

    fn cells(&self) -> usize {
        (self.cos_edges.len() - 1) * self.n_phi
    }

    fn cell(&self, d: Vec3) -> usize {
        let l = self.frame.to_local(d);
        let k = self.cos_edges[1..]
            .iter()
            .position(|&c| l.z >= c)
            .unwrap_or(self.cos_edges.len() - 2);
        let phi = l.y.atan2(l.x).rem_euclid(2.0 * PI);
        let j = ((phi / (2.0 * PI) * self.n_phi as f32) as usize).min(self.n_phi - 1);
        k * self.n_phi + j
    }

    /// `∫ pdf dω` over each cell by an `s × s` midpoint rule in (cos θ, φ). Densities with
    /// edges inside a cell (a horizon, a disk's rim) need `s` large enough that a thin sliver
    /// of the cell on the bright side still gets sub-samples.
    pub fn integrate(&self, pdf: impl Fn(Vec3) -> f32, s: usize) -> Vec<f64> {
        let mut out = vec![0.0; self.cells()];
        let dphi = 2.0 * PI as f64 / self.n_phi as f64;
        for k in 0..self.cos_edges.len() - 1 {
            let (hi, lo) = (self.cos_edges[k] as f64, self.cos_edges[k + 1] as f64);
            for j in 0..self.n_phi {
                let mut sum = 0.0;
                for a in 0..s {
                    let c = hi - (hi - lo) * (a as f64 + 0.5) / s as f64;
                    let st = (1.0 - c * c).max(0.0).sqrt();
                    for b in 0..s {
                        let phi = dphi * (j as f64 + (b as f64 + 0.5) / s as f64);
                        let l =
                            Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, c as f32);
                        sum += pdf(self.frame.to_world(l).normalize()) as f64;
                    }
                }
                out[k * self.n_phi + j] = sum * (hi - lo) * dphi / (s * s) as f64;
            }
        }
        out
    }
}

/// Pearson's χ² test of `n` draws of `sample` (None: a failed draw, which counts in no cell)
/// against the densities `expected` per cell (each `∫ pdf dω`); cells with an expected count
/// below 5 are pooled. Returns the p-value (upper tail of χ² with cells − 1 degrees of freedom).
pub fn chi2_p_value(
    grid: &Grid,
    expected: &[f64],
    n: usize,
    mut sample: impl FnMut() -> Option<Vec3>,
) -> f64 {
    let mut observed = vec![0.0f64; grid.cells()];
    let mut drawn = 0usize;
    for _ in 0..n {
        if let Some(d) = sample() {
            observed[grid.cell(d)] += 1.0;
            drawn += 1;
        }
    }
    let total: f64 = expected.iter().sum();
    assert!((total - 1.0).abs() < 2e-3, "∫ pdf dω = {total}");
    let (mut chi2, mut cells) = (0.0, 0usize);
    let (mut pooled_o, mut pooled_e) = (0.0, 0.0);
    for (o, e) in observed.iter().zip(expected) {
        let e = e * drawn as f64;
        if e < 5.0 {
            pooled_o += o;
            pooled_e += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            cells += 1;
        }
    }
    if pooled_e > 0.0 {
        chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        cells += 1;
    } else {
        assert_eq!(pooled_o, 0.0, "samples where the density is 0");
    }
    let dof = (cells - 1) as f64;
    gamma_q(0.5 * dof, 0.5 * chi2)
}

/// The regularised upper incomplete gamma function Q(a, x) (the χ² survival function is
/// `Q(k/2, χ²/2)`): the power series of P for x < a + 1, the continued fraction of Q (modified
/// Lentz) otherwise. (`puruspe::gammq` returns NaN for a ≳ 100 near x ≈ a.)
fn gamma_q(a: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    let log_prefactor = -x + a * x.ln() - puruspe::ln_gamma(a);
    if x < a + 1.0 {
        let (mut term, mut sum, mut ap) = (1.0 / a, 1.0 / a, a);
        for _ in 0..100_000 {
            ap += 1.0;
            term *= x / ap;
            sum += term;
            if term.abs() < sum.abs() * 1e-15 {
                break;
            }
        }
        1.0 - sum * log_prefactor.exp()
    } else {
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
            if (delta - 1.0).abs() < 1e-15 {
                break;
            }
        }
        log_prefactor.exp() * h
    }
}

#[test]
fn gamma_q_matches_closed_forms() {
    // Q(1, x) = e^{−x}; Q(½, x) = erfc(√x); Q(n, x) = e^{−x} Σ_{k<n} x^k / k!
    // (1e-9: `puruspe::ln_gamma` is good to ≈ 5e-12)
    for x in [0.1, 0.7, 1.5, 3.0, 12.0] {
        assert!((gamma_q(1.0, x) - (-x).exp()).abs() < 1e-9);
        assert!((gamma_q(0.5, x) - puruspe::erfc(x.sqrt())).abs() < 1e-9);
        let (mut term, mut sum) = (1.0, 0.0);
        for k in 0..5 {
            if k > 0 {
                term *= x / k as f64;
            }
            sum += term;
        }
        assert!((gamma_q(5.0, x) - (-x).exp() * sum).abs() < 1e-9);
    }
    // large a at its mean: Q(a, a) → ½ − 1/(3√(2πa)) (the median of Γ(a) is ≈ a − ⅓)
    let a: f64 = 303.0;
    let want = 0.5 - 1.0 / (3.0 * (2.0 * std::f64::consts::PI * a).sqrt());
    assert!((gamma_q(a, a) - want).abs() < 1e-4, "{}", gamma_q(a, a));
}
