//! A rough surface of any supported PSD as a sum of Gaussian-PSD components, so that its diffraction
//! operator (Eq. 15, plt-spec §4) is evaluated in closed form component by component — stably, at any
//! coherence and any |h|.
//!
//! - **Gaussian** PSD (Eq. 27): one component, exactly [`GaussianSurface`].
//! - **K-correlation** (ABC) PSD p(ζ) = A/(1 + B²|ζ|²)^ν, ν = (C + 1)/2 (see [`KCorrelationPsd`]).
//!   With (1 + x)^(−ν) = Γ(ν)⁻¹ ∫ t^(ν−1) e^(−t) e^(−tx) dt and A = 2q²B²(ν − 1), the PSD is a
//!   gamma-weighted scale mixture of Gaussian PSDs:
//!   p(ζ) = ∫ Gamma(t; a) · p_Gauss(ζ; q, σs² = 2tB²) dt, a = ν − 1 = (C − 1)/2,
//!   so the diffraction operator D = (1/2π)(p ∗ N_T)(h) (T = the tangent block of Ξ⁻¹) is
//!   D(h) = q² ∫ Gamma(t; a) N(h; T + (2tB²)⁻¹ I) dt — exactly the Gaussian surface's D averaged over
//!   σs² = 2tB². The integral is taken by the trapezoid rule in u = ln t with step
//!   Δu = [`KC_STEP`]·min(1, a^(−½)) (the gamma density in u is e^(au − e^u), of width ~a^(−½)); the
//!   integrand is smooth and analytic, so the rule converges geometrically: measured ≤ 1e−4 relative
//!   against the closed-form PSD in the coherent limit (tests). The nodes run from the
//!   gamma tail (t ≈ a + 40) down to the σs at which a lobe is 100× wider than the propagating disk at the
//!   largest wavenumber the caller names; the remaining gamma mass (finer, evanescent roughness) is
//!   one more component at that mass's mean σs² (which keeps D(0) exact), so the weights sum to 1 and
//!   ∫ D d²h = q² exactly.
//!
//! The gamma tail is cut where its mass is below 1e−10 (a sharper PSD's far tail, below 1e−10 of the peak,
//! is then the Gaussian components' tail).
//!
//! Every component keeps rms height q_i = q √w_i (Σ q_i² = q²). A lobe renormalised over the propagating
//! disk (spec §4) is renormalised as a whole: Σ w_i lobe_i / Σ w_i mass_i.

use crate::diffraction::{unit_gaussian, xi_inverse_in_matter, LobeGeometry};
use crate::psd::KCorrelationPsd;
use crate::shape_matrix::symmetrise;
use crate::{Frame, GaussianSurface};
use glam::{DMat2, DMat3, DVec2};

/// Trapezoid step in ln t of the K-correlation mixture (module doc).
pub const KC_STEP: f64 = 0.75;

/// Most components a mixture may have (the node range is capped to keep evaluation bounded).
pub const MAX_COMPONENTS: usize = 64;

/// Which PSD the components represent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PsdKind {
    Gaussian,
    KCorrelation { b_m: f64, c: f64 },
}

/// A rough surface as Gaussian components (module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct RoughSurface {
    components: Vec<GaussianSurface>,
    q_m: f64,
    kind: PsdKind,
}

impl From<GaussianSurface> for RoughSurface {
    fn from(g: GaussianSurface) -> Self {
        RoughSurface {
            q_m: g.q_m,
            components: vec![g],
            kind: PsdKind::Gaussian,
        }
    }
}

impl RoughSurface {
    /// The K-correlation surface of `psd`, resolved up to wavenumbers `k_max` (rad/m: the largest
    /// k0·η the surface will see). `psd.c` ≤ 1 is clamped as [`KCorrelationPsd`] does.
    pub fn k_correlation(psd: KCorrelationPsd, k_max: f64) -> Self {
        let q = psd.q_m.max(0.0);
        let b = psd.b_m.abs().max(1e-300);
        let c = psd.c.max(1.0 + 1e-6);
        let a = 0.5 * (c - 1.0);
        // Widest node: a lobe of standard deviation 1/(k σs) = 100 in r̂⊥ at k_max.
        let sigma_floor = 0.01 / k_max.abs().max(1.0);
        let u_floor = (sigma_floor * sigma_floor / (2.0 * b * b)).ln();
        let u_top = (a + 40.0 + 10.0 * a.sqrt()).ln();
        // ln Γ(a) = ln Γ(a + 1) − ln a, accurate as a → 0.
        let ln_gamma_a1 = puruspe::ln_gamma(a + 1.0);
        let ln_gamma_a = ln_gamma_a1 - a.ln();
        // The integrand's width in u is ~1/√a for large a: the step shrinks with it.
        let step = KC_STEP * (1.0 / a.sqrt()).min(1.0);
        let mut nodes: Vec<(f64, f64)> = Vec::new();
        let mut u = u_top;
        loop {
            let w = step * (a * u - u.exp() - ln_gamma_a).exp();
            if w > 1e-14 || nodes.is_empty() {
                nodes.push((u, if w.is_finite() { w } else { 0.0 }));
            }
            u -= step;
            // Stop at the resolution floor, or where the gamma mass below, ≈ tᵃ/Γ(a + 1) for t ≪ 1,
            // is negligible.
            let ln_below = a * u - ln_gamma_a1;
            if u < u_floor || (u < -1.0 && ln_below < -23.0) || nodes.len() + 1 >= MAX_COMPONENTS {
                break;
            }
        }
        // The gamma mass below the widest node (t < t_f) becomes one more component whose σs² has
        // that mass's mean, 2B² E[t | t < t_f] ≈ 2B² t_f a/(a + 1) (t_f ≪ 1), so the DC value
        // D(0) ∝ E[σs²] stays exact even when nearly all of q is evanescent (C → 1). Then Σ w = 1.
        let sum: f64 = nodes.iter().map(|n| n.1).sum();
        let mut nodes: Vec<(f64, f64)> = nodes
            .into_iter()
            .map(|(u, w)| (2.0 * u.exp() * b * b, w))
            .collect();
        let t_f = (u + 0.5 * step).exp();
        if sum < 1.0 {
            nodes.push((2.0 * b * b * t_f * a / (a + 1.0), 1.0 - sum));
        }
        let total: f64 = nodes.iter().map(|n| n.1).sum();
        let components = nodes
            .iter()
            .filter(|n| n.1 > 0.0 && n.0 > 0.0)
            .map(|&(sigma_s2_m2, w)| GaussianSurface {
                q_m: q * (w / total).sqrt(),
                sigma_s2_m2,
            })
            .collect();
        RoughSurface {
            components,
            q_m: q,
            kind: PsdKind::KCorrelation { b_m: b, c },
        }
    }

    /// rms height q (m).
    pub fn q_m(&self) -> f64 {
        self.q_m
    }

    pub fn kind(&self) -> PsdKind {
        self.kind
    }

    pub fn components(&self) -> &[GaussianSurface] {
        &self.components
    }

    /// Component weights w_i = q_i²/q² (sum 1), with the components.
    pub fn weighted(&self) -> impl Iterator<Item = (f64, &GaussianSurface)> + '_ {
        let q2 = (self.q_m * self.q_m).max(1e-300);
        self.components.iter().map(move |g| (g.q_m * g.q_m / q2, g))
    }

    /// The single Gaussian, if that is what this is.
    pub fn as_gaussian(&self) -> Option<&GaussianSurface> {
        match self.kind {
            PsdKind::Gaussian => self.components.first(),
            PsdKind::KCorrelation { .. } => None,
        }
    }

    /// D(h) = Σ q_i² N(h; T + σ_i⁻² I), T = the tangent block of Ξ⁻¹ (`xi_inv` in the matter frame).
    pub fn d(&self, xi_inv: &DMat3, h: DVec2) -> f64 {
        self.components
            .iter()
            .map(|g| g.d(g.s_matrix(xi_inv), h))
            .sum()
    }

    /// The maximally incoherent envelope D{σ²_min I} (Eq. 31 per component).
    pub fn envelope_d(&self, sigma2_min_m2: f64, h: DVec2) -> f64 {
        self.components
            .iter()
            .map(|g| g.envelope_d(sigma2_min_m2, h))
            .sum()
    }

    /// The lobe (k_out²/q²)·D over r̂⊥ for incident Ξ⁻¹ (matter frame), renormalised over the
    /// propagating disk when `renormalise` (0 outside it or when the disk carries no mass).
    pub fn lobe(
        &self,
        xi_inv: &DMat3,
        geom: &LobeGeometry,
        r_perp: DVec2,
        renormalise: bool,
    ) -> f64 {
        if renormalise && r_perp.length_squared() > 1.0 {
            return 0.0;
        }
        let t = DMat2::from_cols(xi_inv.x_axis.truncate(), xi_inv.y_axis.truncate());
        let (mut num, mut mass) = (0.0, 0.0);
        for (w, g) in self.weighted() {
            let s = symmetrise(t + DMat2::IDENTITY * (1.0 / g.sigma_s2_m2.max(1e-300)));
            num += w * geom.k_out * geom.k_out * unit_gaussian(s, geom.h(r_perp));
            if renormalise {
                mass += w * geom.to_disk_gaussian(s).disk_mass();
            }
        }
        if !renormalise {
            return num;
        }
        if mass > 0.0 && (num / mass).is_finite() {
            num / mass
        } else {
            0.0
        }
    }

    /// The bracket of Eq. 16 as [`GaussianSurface::scattered_lobe_stokes`], for the mixture.
    pub fn scattered_lobe_stokes(
        &self,
        beam: &crate::beam::Beam,
        matter: &Frame,
        geom: &LobeGeometry,
        r_perp: DVec2,
        renormalise: bool,
    ) -> crate::stokes::Stokes {
        if let Some(g) = self.as_gaussian() {
            return g.scattered_lobe_stokes(beam, matter, geom, r_perp, renormalise);
        }
        if renormalise && r_perp.length_squared() > 1.0 {
            return crate::stokes::Stokes::default();
        }
        crate::diffraction::bracket_stokes(beam, |c| {
            let xi = xi_inverse_in_matter(&beam.shape_matrix_inverse(c), &beam.frame, matter);
            self.lobe(&xi, geom, r_perp, renormalise)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::disk::gauss_legendre;
    use glam::DVec3;
    use std::f64::consts::TAU;

    const K_MAX: f64 = 4.0 * TAU / 360e-9;

    fn kc(q: f64, b: f64, c: f64) -> (KCorrelationPsd, RoughSurface) {
        let psd = KCorrelationPsd { q_m: q, b_m: b, c };
        (psd, RoughSurface::k_correlation(psd, K_MAX))
    }

    /// Ξ⁻¹ whose tangent block is t·I.
    fn xi_iso(t: f64) -> DMat3 {
        DMat3::from_diagonal(DVec3::new(t, t, 1e6))
    }

    /// ∫ f d²h over the plane in polar coordinates about 0, in ln ρ from `lo` to `hi` (composite
    /// Gauss–Legendre, 16 points per unit of ln ρ), so a narrow core, a power-law tail and very wide
    /// components are all resolved.
    fn plane_integral(lo: f64, hi: f64, f: impl Fn(DVec2) -> f64) -> f64 {
        let (a, b) = (lo.ln(), hi.ln());
        let panels = (b - a).ceil() as usize;
        let step = (b - a) / panels as f64;
        (0..panels)
            .map(|i| {
                let v0 = a + i as f64 * step;
                gauss_legendre(v0, v0 + step, 16, |v| {
                    let rho = v.exp();
                    let ring = gauss_legendre(0.0, TAU, 32, |psi| {
                        f(DVec2::new(psi.cos(), psi.sin()) * rho)
                    });
                    ring * rho * rho
                })
            })
            .sum()
    }

    #[test]
    fn gaussian_is_one_component_and_the_same_operator() {
        let g = GaussianSurface::from_um(0.1, 2.0);
        let r = RoughSurface::from(g);
        let xi = xi_iso(3e12);
        let h = DVec2::new(2e5, -1e5);
        assert_eq!(r.d(&xi, h), g.d(g.s_matrix(&xi), h));
        assert_eq!(r.components().len(), 1);
    }

    #[test]
    fn k_correlation_coherent_limit_is_the_psd_from_dc_to_the_far_tail() {
        // T → 0 (fully coherent): D = p/(2π), the closed form, from h = 0 to 1e4 knee frequencies.
        for (b, c) in [
            (1e-6, 1.2),
            (1e-6, 2.0),
            (5e-7, 3.5),
            (2e-5, 8.0),
            (1e-6, 1.000001),
        ] {
            let (psd, s) = kc(2e-8, b, c);
            let xi = xi_iso(1e-3);
            for x in [0.0, 0.1, 1.0, 7.0, 100.0, 1e4] {
                let h = DVec2::new(x / b, 0.0);
                let want = psd.eval(h) / TAU;
                let got = s.d(&xi, h);
                if x / b > K_MAX {
                    continue; // beyond the resolved band (lumped)
                }
                // Relative 2e−4, or 1e−10 of the peak where the gamma tail is cut (mass < 1e−10).
                let peak = psd.eval(DVec2::ZERO) / TAU;
                assert!(
                    (got - want).abs() < 2e-4 * want + 1e-10 * peak,
                    "B={b} C={c} Bh={x}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn k_correlation_partially_coherent_matches_a_direct_convolution() {
        // D(h) = (1/2π) ∫ p(ζ) N(h − ζ; tI) d²ζ by brute-force quadrature centred on h, for √t of the
        // order of the knee 1/B (where neither limit applies).
        let b = 1e-6;
        for c in [1.5, 3.0] {
            let (psd, s) = kc(1e-8, b, c);
            for t in [0.25 / (b * b), 4.0 / (b * b)] {
                let sd = t.sqrt();
                for x in [0.0, 1.0, 3.0] {
                    let h = DVec2::new(x / b, 0.3 / b);
                    let conv = gauss_legendre(0.0, 12.0 * sd, 160, |rho| {
                        let n = (-0.5 * rho * rho / t).exp() / (TAU * t);
                        rho * n
                            * gauss_legendre(0.0, TAU, 96, |psi| {
                                psd.eval(h + DVec2::new(psi.cos(), psi.sin()) * rho)
                            })
                    }) / TAU;
                    let got = s.d(&xi_iso(t), h);
                    assert!(
                        (got / conv - 1.0).abs() < 1e-4,
                        "C={c} t={t} Bh={x}: {got} vs {conv}"
                    );
                }
            }
        }
    }

    #[test]
    fn k_correlation_incoherent_limit_is_the_coherence_gaussian() {
        // T ≫ 1/B²: D → q² N(h; T).
        let b = 2e-6;
        let (_, s) = kc(3e-8, b, 2.5);
        let t = 1e6 / (b * b);
        for x in [0.0, 1.0, 2.0] {
            let h = DVec2::new(x * t.sqrt(), 0.0);
            let want = 9e-16 * (-0.5 * x * x).exp() / (TAU * t);
            let got = s.d(&xi_iso(t), h);
            assert!((got / want - 1.0).abs() < 1e-4, "x={x}: {got} vs {want}");
        }
    }

    #[test]
    fn k_correlation_d_integrates_to_q2_for_every_coherence() {
        let q = 5e-8;
        for (b, c) in [(1e-6, 1.3), (1e-6, 2.0), (1e-5, 6.0), (1e-7, 1.000001)] {
            let (_, s) = kc(q, b, c);
            for t in [1e-3, 1.0 / (b * b), 1e4 / (b * b)] {
                // Anisotropic T: stretch one axis.
                let xi = DMat3::from_diagonal(DVec3::new(t, 3.0 * t, 1e6));
                let widest = s
                    .components()
                    .iter()
                    .map(|g| g.sigma_s2_m2)
                    .fold(f64::INFINITY, f64::min)
                    .sqrt();
                let total = plane_integral(1e-6 / b, 1e3 / widest, |h| s.d(&xi, h));
                assert!(
                    (total / (q * q) - 1.0).abs() < 1e-3,
                    "B={b} C={c} t={t}: {}",
                    total / (q * q)
                );
            }
        }
    }

    #[test]
    fn k_correlation_is_finite_at_the_extremes() {
        for (q, b, c) in [
            (0.0, 1e-6, 2.0),
            (1e-6, 1e-12, 2.0),
            (1e-6, 1.0, 2.0),
            (1e-9, 1e-6, 1.0),
            (1e-9, 1e-6, 0.5),
            (1e-9, 1e-6, 60.0),
        ] {
            let (_, s) = kc(q, b, c);
            assert!(!s.components().is_empty() && s.components().len() <= MAX_COMPONENTS);
            let wsum: f64 = s.weighted().map(|w| w.0).sum();
            assert!(q == 0.0 || (wsum - 1.0).abs() < 1e-12, "{wsum}");
            for t in [0.0, 1e-30, 1.0, 1e20, 1e300] {
                for h in [0.0, 1.0, 1e7, 1e12, 1e300] {
                    let d = s.d(&xi_iso(t), DVec2::new(h, 0.0));
                    assert!(d.is_finite() && d >= 0.0, "{q} {b} {c} t={t} h={h}: {d}");
                    let e = s.envelope_d(2e-16, DVec2::new(h, 0.0));
                    assert!(e.is_finite() && e >= 0.0);
                }
            }
        }
    }

    #[test]
    fn renormalised_mixture_lobe_integrates_to_one_over_the_disk() {
        let (_, s) = kc(1e-8, 1e-6, 2.0);
        let k = TAU / 550e-9;
        for (sp, t) in [
            (DVec2::ZERO, 1e12),
            (DVec2::new(0.6, 0.2), 3e13),
            (DVec2::new(0.95, 0.0), 1e10),
        ] {
            let geom = LobeGeometry::reflection(k, sp);
            let xi = xi_iso(t);
            let total = gauss_legendre(0.0, 1.0, 128, |rho| {
                rho * gauss_legendre(0.0, TAU, 192, |psi| {
                    s.lobe(&xi, &geom, DVec2::new(psi.cos(), psi.sin()) * rho, true)
                })
            });
            assert!((total - 1.0).abs() < 2e-3, "{sp} {t}: {total}");
        }
    }
}
