//! Diffraction operators of a Gaussian rough surface (Eqs. 15, 27–28, 31; plt-spec §4), Davies' α,
//! the D½ clamp and sinusoidal-grating efficiencies (spec §6).
//!
//! - Incident shape matrices in the matter frame (spec §4): Ξ = Q Θ Qᵀ, Q's columns are the beam axes
//!   in matter coordinates (the paper's `Q_[μ]` is its transpose). We only ever need Ξ⁻¹ = Q Θ⁻¹ Qᵀ,
//!   computed from the exact block inverse of Θ ([`crate::beam::Beam::shape_matrix_inverse`]).
//! - Gaussian surface (Eq. 28 as corrected): S = σs⁻² I + [Ξ⁻¹]_tangent (the tangent-plane 2×2 block of
//!   Ξ⁻¹, *not* the inverse of Ξ's block), D = (q²/2π)|S|^(−½) exp(−½ h⊥ᵀ S⁻¹ h⊥), ∫ D d²h⊥ = q².
//! - Lobe: (k²/q²)D as a density over r̂⊥ (unit integral over the plane of projected directions);
//!   [`LobeGeometry`] maps r̂⊥ ↔ h⊥: h⊥ = k_in ŝ⊥ + k_out r̂⊥ (reflection k_in = k_out = k0 ηi;
//!   transmission k_in = k0 ηi, k_out = k0 ηt, centred on the refracted direction). Renormalised over
//!   the propagating disk |r̂⊥| ≤ 1 with [`crate::disk::DiskGaussian::disk_mass`].
//! - Envelope (Eq. 31): D{σ²_min I} = q²/(2πw) g_w(h_x) g_w(h_y), w = 1/σ²_min + 1/σs² a **variance**.
//! - α_direct (spec §4, Davies' TIS): exp(−(2 k q cos ϑi)²), k = k0 ηi (the paper drops the 2).
//! - Clamp D{Ξ½} ≤ √(D{Ξx} D{Ξy}).
//! - Grating (spec §6): efficiency of order n is J_n(υ)², υ = k (b/2)(cos ϑi + cos ϑo).

use crate::disk::{DiskCov, DiskGaussian};
use crate::frame::Frame;
use crate::psd::GaussianPsd;
use crate::shape_matrix::{inverse_spd, symmetrise};
use crate::special::bessel_j;
use glam::{DMat2, DMat3, DVec2};
use std::f64::consts::TAU;

/// Ξ⁻¹ = Q Θ⁻¹ Qᵀ in the matter frame, Q = the beam axes in matter coordinates.
pub fn xi_inverse_in_matter(theta_inv: &DMat3, beam: &Frame, matter: &Frame) -> DMat3 {
    let q = DMat3::from_cols(
        matter.to_local(beam.x),
        matter.to_local(beam.y),
        matter.to_local(beam.z),
    );
    q * *theta_inv * q.transpose()
}

/// α_direct = exp(−(2 k q cos ϑi)²) (Davies, spec §4); k = k0 ηi in a medium. q = 0 gives 1.
pub fn alpha_direct(k: f64, q_m: f64, cos_i: f64) -> f64 {
    // A smooth surface (the common case) without the exp: exp(−0) is exactly 1.
    if q_m == 0.0 && k.is_finite() && cos_i.is_finite() {
        return 1.0;
    }
    let x = 2.0 * k * q_m * cos_i.abs();
    let a = (-(x * x)).exp();
    if a.is_nan() {
        0.0
    } else {
        a
    }
}

/// The cross-term clamp D{Ξ½} ≤ √(D{Ξx} D{Ξy}) (spec §4).
pub fn clamp_half(d_half: f64, d_x: f64, d_y: f64) -> f64 {
    d_half.min((d_x.max(0.0) * d_y.max(0.0)).sqrt()).max(0.0)
}

/// Efficiency of grating order n: J_n(υ)² (spec §6, Σ_n J_n² = 1), within 2e−14 absolute.
pub fn grating_efficiency(n: i32, upsilon: f64) -> f64 {
    use crate::special::{bessel_j_series, SERIES_MAX, SERIES_MAX_ORDER};
    let (m, x) = (n.unsigned_abs(), upsilon.abs());
    // J_n² is even in n and in υ; below υ = 5 the power series serves every order, within 2e−14
    // absolute of J_n² (tested in `special`).
    let j = if m <= SERIES_MAX_ORDER && x <= SERIES_MAX {
        bessel_j_series(m, x)
    } else {
        bessel_j(n, upsilon)
    };
    j * j
}

/// [`grating_efficiency`] of order `n` at several υ, each lane its value bit for bit (the power series
/// over the lanes together where it serves, the recurrences per lane elsewhere).
pub fn grating_efficiency_lanes<const N: usize>(n: i32, upsilon: &[f64; N]) -> [f64; N] {
    use crate::special::{bessel_j_series_lanes, SERIES_MAX, SERIES_MAX_ORDER};
    let m = n.unsigned_abs();
    let x: [f64; N] = std::array::from_fn(|i| upsilon[i].abs());
    let mut j = if m <= SERIES_MAX_ORDER {
        bessel_j_series_lanes(m, &x)
    } else {
        [0.0; N]
    };
    for i in 0..N {
        if !(m <= SERIES_MAX_ORDER && x[i] <= SERIES_MAX) {
            j[i] = bessel_j(n, upsilon[i]);
        }
    }
    std::array::from_fn(|i| j[i] * j[i])
}

/// υ = k (b/2)(cos ϑi + cos ϑo), b the peak-to-peak height (spec §6).
pub fn grating_upsilon(k: f64, b_m: f64, cos_i: f64, cos_o: f64) -> f64 {
    k * 0.5 * b_m * (cos_i + cos_o)
}

/// Mapping between projected outgoing directions r̂⊥ and the tangent wave-vector change h⊥.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobeGeometry {
    /// Wavenumber on the incident side, k0 ηi.
    pub k_in: f64,
    /// Wavenumber on the outgoing side (k0 ηi for reflection, k0 ηt for transmission).
    pub k_out: f64,
    /// Tangent components of ŝ (toward the light) in the matter frame.
    pub s_perp: DVec2,
}

impl LobeGeometry {
    /// Reflection: h⊥ = k(ŝ⊥ + r̂⊥), k = k0 ηi.
    pub fn reflection(k: f64, s_perp: DVec2) -> Self {
        Self {
            k_in: k,
            k_out: k,
            s_perp,
        }
    }

    /// Transmission: h⊥ = k0(ηi ŝ⊥ + ηt r̂⊥) (centred on the refracted direction, spec §4).
    pub fn transmission(k0: f64, eta_i: f64, eta_t: f64, s_perp: DVec2) -> Self {
        Self {
            k_in: k0 * eta_i,
            k_out: k0 * eta_t,
            s_perp,
        }
    }

    /// The same geometry with h⊥ replaced by h⊥ − `dh` (rad/m): the lobe of a surface whose angular
    /// spectrum is shifted by `dh`, e.g. a grating's order n, dh = n (2π/Λ) ĝ (spec §6), centred on
    /// the order's direction. Only the effective ŝ⊥ changes: ŝ⊥ − dh/k_in.
    pub fn shifted(self, dh: DVec2) -> Self {
        Self {
            s_perp: self.s_perp - dh / self.k_in,
            ..self
        }
    }

    /// h⊥ for a projected outgoing direction.
    #[inline]
    pub fn h(&self, r_perp: DVec2) -> DVec2 {
        self.s_perp * self.k_in + r_perp * self.k_out
    }

    /// The r̂⊥ with h⊥ = 0 (mirror or Snell direction; outside the disk under TIR).
    #[inline]
    pub fn centre(&self) -> DVec2 {
        -self.s_perp * (self.k_in / self.k_out)
    }

    /// A Gaussian of covariance `s` in h⊥ seen as a distribution over r̂⊥.
    pub fn to_disk_gaussian(&self, s: DMat2) -> DiskGaussian {
        DiskGaussian::new(self.centre(), s / (self.k_out * self.k_out))
    }

    /// The covariance over r̂⊥ of [`Self::to_disk_gaussian`], prepared for the masses of every lobe
    /// of covariance `s` with this `k_out` (it does not depend on ŝ⊥, so the shifted geometries of a
    /// grating's orders share it): `disk_cov(s).mass(centre())` is `to_disk_gaussian(s).disk_mass()`.
    pub fn disk_cov(&self, s: DMat2) -> DiskCov {
        DiskCov::new(s / (self.k_out * self.k_out))
    }
}

/// A Gaussian rough surface: rms height q, correlation length σs (PSD Eq. 27).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussianSurface {
    /// rms height q (m); 0 is smooth.
    pub q_m: f64,
    /// σs² (m²).
    pub sigma_s2_m2: f64,
}

impl GaussianSurface {
    /// From the scene-file units of spec §8: q in µm, σs² in µm².
    pub fn from_um(q_um: f64, sigma2_um2: f64) -> Self {
        Self {
            q_m: q_um.max(0.0) * 1e-6,
            sigma_s2_m2: sigma2_um2.max(0.0) * 1e-12,
        }
    }

    /// The surface's PSD.
    pub fn psd(&self) -> GaussianPsd {
        GaussianPsd {
            q_m: self.q_m,
            sigma_s2_m2: self.sigma_s2_m2,
        }
    }

    fn inv_sigma_s2(&self) -> f64 {
        1.0 / self.sigma_s2_m2.max(1e-300)
    }

    /// S = σs⁻² I + [Ξ⁻¹]_tangent (spec §4; `xi_inv` in the matter frame, z = normal).
    pub fn s_matrix(&self, xi_inv: &DMat3) -> DMat2 {
        let t = DMat2::from_cols(xi_inv.x_axis.truncate(), xi_inv.y_axis.truncate());
        symmetrise(t + DMat2::IDENTITY * self.inv_sigma_s2())
    }

    /// S of the maximally incoherent envelope: w I with w = 1/σ²_min + 1/σs² (Eq. 31).
    pub fn envelope_w(&self, sigma2_min_m2: f64) -> f64 {
        1.0 / sigma2_min_m2.max(1e-300) + self.inv_sigma_s2()
    }

    /// D = (q²/2π)|S|^(−½) exp(−½ h⊥ᵀ S⁻¹ h⊥) (Eq. 28 with S of [`Self::s_matrix`]).
    pub fn d(&self, s: DMat2, h: DVec2) -> f64 {
        self.q_m * self.q_m * unit_gaussian(s, h)
    }

    /// The envelope D{σ²_min I} = q²/(2πw) g_w(h_x) g_w(h_y) (Eq. 31).
    pub fn envelope_d(&self, sigma2_min_m2: f64, h: DVec2) -> f64 {
        let w = self.envelope_w(sigma2_min_m2);
        let g = (-0.5 * h.length_squared() / w).exp();
        self.q_m * self.q_m / (TAU * w) * g
    }

    /// The lobe (k_out²/q²)·D as a density over r̂⊥ (unit integral over the whole plane).
    pub fn lobe_density(&self, s: DMat2, geom: &LobeGeometry, r_perp: DVec2) -> f64 {
        geom.k_out * geom.k_out * unit_gaussian(s, geom.h(r_perp))
    }

    /// The lobe renormalised over the propagating disk |r̂⊥| ≤ 1 (spec §4): unit integral over the
    /// disk; 0 outside it or when the disk carries no mass.
    pub fn lobe_density_disk(&self, s: DMat2, geom: &LobeGeometry, r_perp: DVec2) -> f64 {
        if r_perp.length_squared() > 1.0 {
            return 0.0;
        }
        let mass = geom.to_disk_gaussian(s).disk_mass();
        if mass > 0.0 {
            self.lobe_density(s, geom, r_perp) / mass
        } else {
            0.0
        }
    }
}

impl GaussianSurface {
    /// The bracket of the scattering wBSDF (Eq. 16, spec §4) for one incident beam and one projected
    /// outgoing direction r̂⊥, in the **incident beam frame**, before M:
    /// Lx·lobe{Ξx}·S_LHP + Ly·lobe{Ξy}·S_LVP + √(LxLy)·lobe{Ξ½}·S_c(χ, ς), with lobe = (k_out²/q²)D
    /// (a density over r̂⊥), each renormalised over the propagating disk by its own mass when
    /// `renormalise`, and lobe{Ξ½} clamped to √(lobe{Ξx} lobe{Ξy}) (the spec's D½ clamp, so the degree
    /// of polarisation stays ≤ 1). The caller multiplies by the incident solid angle × cos ϑi (radiance →
    /// irradiance), by cos ϑo · M · T(beam → s/p), and by (1 − α).
    pub fn scattered_lobe_stokes(
        &self,
        beam: &crate::beam::Beam,
        matter: &Frame,
        geom: &LobeGeometry,
        r_perp: DVec2,
        renormalise: bool,
    ) -> crate::stokes::Stokes {
        use crate::beam::Component;
        use crate::stokes::Stokes;
        if renormalise && r_perp.length_squared() > 1.0 {
            return Stokes::default();
        }
        let lobe = |c: Component| {
            let xi = xi_inverse_in_matter(&beam.shape_matrix_inverse(c), &beam.frame, matter);
            let s = self.s_matrix(&xi);
            if renormalise {
                self.lobe_density_disk(s, geom, r_perp)
            } else {
                self.lobe_density(s, geom, r_perp)
            }
        };
        bracket_stokes(beam, lobe)
    }
}

/// Lx·D{Ξx}·S_LHP + Ly·D{Ξy}·S_LVP + √(LxLy)·D{Ξ½}·S_c with the D½ clamp (Eq. 16), `lobe` evaluated
/// once per *distinct* shape matrix: until a diattenuating interaction θx = θy = θ½, and the one value
/// is reused (bit-identical to evaluating it three times).
pub fn bracket_stokes(
    beam: &crate::beam::Beam,
    lobe: impl Fn(crate::beam::Component) -> f64,
) -> crate::stokes::Stokes {
    use crate::beam::Component;
    let dx = lobe(Component::X);
    let (y, half) = distinct_shapes(beam);
    let dy = if y { lobe(Component::Y) } else { dx };
    let dh = if half { lobe(Component::Half) } else { dx };
    bracket_of(beam, dx, dy, dh)
}

/// Whether the Y and the ½ components' shape matrices differ from X's, i.e. which lobes beyond X's
/// [`bracket_stokes`] evaluates (for callers that evaluate them ahead, many at once).
pub fn distinct_shapes(beam: &crate::beam::Beam) -> (bool, bool) {
    use crate::beam::Component;
    (
        beam.theta_y != beam.theta_x,
        beam.theta(Component::Half) != beam.theta_x,
    )
}

/// The bracket of [`bracket_stokes`] from the three components' lobe values (X, Y, ½), the ½
/// value before the clamp.
pub fn bracket_of(beam: &crate::beam::Beam, dx: f64, dy: f64, half: f64) -> crate::stokes::Stokes {
    let dh = clamp_half(half, dx, dy);
    let c = (beam.lx * beam.ly).max(0.0).sqrt() * dh;
    let (a, b) = (beam.lx * dx, beam.ly * dy);
    crate::stokes::Stokes::new(a + b, a - b, 2.0 * beam.chi * c, 2.0 * beam.varsigma * c)
}

/// |S|^(−½)/(2π) exp(−½ hᵀS⁻¹h): the unit-mass Gaussian of covariance S, finite for any input.
pub fn unit_gaussian(s: DMat2, h: DVec2) -> f64 {
    UnitGaussian::new(s).map_or(0.0, |g| g.at(h))
}

/// [`unit_gaussian`] of one covariance S prepared for many `h` (S⁻¹ and the normalisation found
/// once): `UnitGaussian::new(s).map_or(0.0, |g| g.at(h))` is `unit_gaussian(s, h)` bit for bit.
#[derive(Clone, Copy, Debug)]
pub struct UnitGaussian {
    inverse: DMat2,
    norm: f64,
}

impl UnitGaussian {
    /// None where S is not positive definite or not finite (the density is then taken as 0).
    pub fn new(s: DMat2) -> Option<Self> {
        let det = s.determinant();
        (det > 0.0 && det.is_finite()).then(|| UnitGaussian {
            inverse: inverse_spd(s),
            norm: TAU * det.sqrt(),
        })
    }

    /// The density at `h`, 0 where it is not finite.
    #[inline]
    pub fn at(&self, h: DVec2) -> f64 {
        let v = (-0.5 * h.dot(self.inverse * h)).exp() / self.norm;
        if v.is_finite() {
            v
        } else {
            0.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every lane is the one-υ efficiency bit for bit: by the power series (υ ≤ 5) and by the
    /// recurrences beyond it, mixed in one call, at every order a grating can have, both signs.
    #[test]
    fn efficiency_lanes_are_the_one_argument_efficiency() {
        for n in -32..=32 {
            for u in [
                [0.0, 0.4, 2.9, 5.0],
                [5.01, 1.3, 7.5, -3.2],
                [12.0, 0.01, -0.5, 4.999],
            ] {
                let lanes = grating_efficiency_lanes(n, &u);
                for i in 0..4 {
                    let one = grating_efficiency(n, u[i]);
                    assert_eq!(lanes[i].to_bits(), one.to_bits(), "n {n} υ {}", u[i]);
                }
            }
        }
    }
    use crate::beam::{Beam, Component};
    use crate::disk::gauss_legendre;
    use crate::shape_matrix::eigen_sym;
    use glam::DVec3;

    /// A beam at 45° incidence whose transverse coherence variance is Σ·diag(1, 2.5) (m²) at r = 1 m.
    fn incident(sigma2: f64, lambda: f64) -> (Beam, Frame) {
        let s_hat = DVec3::new(0.0, 0.6, 0.8);
        let frame = Frame::from_z_x(-s_hat, DVec3::X);
        let mut b = Beam::emitted(lambda, 1.0, frame, 1e-6, 1e-6);
        b.r = 1.0;
        let k2 = b.k() * b.k();
        b.theta_x = DMat2::from_diagonal(DVec2::new(1.0, 2.5)) * (sigma2 * k2);
        b.theta_y = b.theta_x;
        (b, Frame::IDENTITY)
    }

    fn integrate_2d_eigen(s: DMat2, f: impl Fn(DVec2) -> f64) -> f64 {
        // Gauss–Legendre over ±12 standard deviations along S's principal axes.
        let (l1, l2, v1) = eigen_sym(s);
        let v2 = DVec2::new(-v1.y, v1.x);
        let (a, b) = (12.0 * l1.sqrt(), 12.0 * l2.sqrt());
        gauss_legendre(-a, a, 64, |x| {
            gauss_legendre(-b, b, 64, |y| f(v1 * x + v2 * y))
        })
    }

    #[test]
    fn d_integrates_to_q2_for_every_coherence() {
        let surf = GaussianSurface {
            q_m: 0.05e-6,
            sigma_s2_m2: 1e-12,
        };
        for sigma2 in [1e-18, 1e-16, 1e-14, 1e-12, 1e-10, 1e-8, 1e-6] {
            let (b, matter) = incident(sigma2, 550e-9);
            let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(Component::X), &b.frame, &matter);
            let s = surf.s_matrix(&xi);
            let total = integrate_2d_eigen(s, |h| surf.d(s, h));
            assert!(
                (total / (surf.q_m * surf.q_m) - 1.0).abs() < 1e-10,
                "Σ={sigma2}: {total}"
            );
        }
    }

    #[test]
    fn tangent_block_of_inverse_not_inverse_of_block() {
        // Oblique incidence with σzz ≫ transverse coherence: S must stay ≈ 1/Σ in the tangent plane
        // (up to the 1/cos² stretch along the plane of incidence), not collapse to ~1/σzz².
        let (b, matter) = incident(1e-14, 550e-9);
        let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(Component::X), &b.frame, &matter);
        let s = GaussianSurface {
            q_m: 1e-7,
            sigma_s2_m2: 1.0,
        }
        .s_matrix(&xi);
        let (l1, l2, _) = eigen_sym(s);
        assert!(l2 > 0.5 / 2.5e-14 && l1 < 4.0 / 1e-14, "{l1} {l2}");
    }

    #[test]
    fn fully_coherent_limit_is_the_psd() {
        let surf = GaussianSurface {
            q_m: 0.1e-6,
            sigma_s2_m2: 4e-12,
        };
        // Σ = 1 m² and σzz = 1 m (the longitudinal coherence also limits an oblique beam): [Ξ⁻¹]_t ~ 1 ≪ σs⁻².
        let (mut b, matter) = incident(1.0, 500e-9);
        b.sigma_zz = 1.0;
        let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(Component::X), &b.frame, &matter);
        let s = surf.s_matrix(&xi);
        for h in [DVec2::ZERO, DVec2::new(3e5, -1e5), DVec2::new(1e6, 0.0)] {
            let want = surf.psd().eval(h) / TAU;
            assert!(
                (surf.d(s, h) / want - 1.0).abs() < 1e-9,
                "{h}: {} vs {want}",
                surf.d(s, h)
            );
        }
        // With the default σzz = 1 mm the oblique beam is *not* fully coherent along the surface: the
        // beam axis has tangent component sin ϑ = 0.6, adding 0.36/σzz² to S along ŷ, so
        // D(0)/(p(0)/2π) = (1 + 0.36 σs²/σzz²)^(−½) (the Σ = 1 m² terms are 4e−12 relative).
        let (b, _) = incident(1.0, 500e-9);
        let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(Component::X), &b.frame, &matter);
        let s = surf.s_matrix(&xi);
        let ratio = surf.d(s, DVec2::ZERO) / (surf.psd().eval(DVec2::ZERO) / TAU);
        let want = (1.0 + 0.36 * surf.sigma_s2_m2 / 1e-6f64).powf(-0.5);
        assert!((ratio - want).abs() < 1e-10, "{ratio} vs {want}");
        {}
    }

    #[test]
    fn envelope_equals_d_of_sigma_min_identity() {
        let surf = GaussianSurface {
            q_m: 0.2e-6,
            sigma_s2_m2: 2e-12,
        };
        let s2min = (15e-9f64).powi(2);
        let xi_inv = DMat3::from_diagonal(DVec3::new(1.0 / s2min, 1.0 / s2min, 1e6));
        let s = surf.s_matrix(&xi_inv);
        for h in [DVec2::ZERO, DVec2::new(5e7, 2e7)] {
            assert!((surf.envelope_d(s2min, h) / surf.d(s, h) - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn a_shifted_geometry_subtracts_the_shift_from_h_and_moves_the_centre() {
        // Oracle: h⊥ − dh written out from the definition h⊥ = k_in ŝ⊥ + k_out r̂⊥, and the centre
        // where it vanishes, for reflection and transmission.
        let s_perp = DVec2::new(0.3, -0.2);
        let dh = DVec2::new(2.0e6, -0.5e6);
        for g in [
            LobeGeometry::reflection(1.1e7, s_perp),
            LobeGeometry::transmission(1.1e7, 1.0, 1.5, s_perp),
        ] {
            let sh = g.shifted(dh);
            for r in [DVec2::ZERO, DVec2::new(0.4, 0.1), DVec2::new(-0.7, 0.6)] {
                let want = s_perp * g.k_in + r * g.k_out - dh;
                assert!((sh.h(r) - want).length() <= 1e-9 * want.length().max(1.0));
            }
            let c = (dh - s_perp * g.k_in) / g.k_out;
            assert!((sh.centre() - c).length() < 1e-15, "{} {c}", sh.centre());
        }
    }

    #[test]
    fn alpha_limits() {
        let k = TAU / 500e-9;
        assert_eq!(alpha_direct(k, 0.0, 1.0), 1.0);
        // q → 0: α = 1 − (2kq cos ϑ)² + …
        let q = 1e-12;
        assert!((1.0 - alpha_direct(k, q, 0.5) - (2.0 * k * q * 0.5f64).powi(2)).abs() < 1e-15);
        // Grazing: specular again (α → 1), rough at normal incidence: α → 0 without NaN.
        assert_eq!(alpha_direct(k, 1e-6, 0.0), 1.0);
        assert_eq!(alpha_direct(k, 1.0, 1.0), 0.0);
        // Undefined input stays dark on a smooth surface too, as exp(NaN) gives it.
        assert_eq!(alpha_direct(k, 0.0, f64::NAN), 0.0);
        assert_eq!(alpha_direct(f64::INFINITY, 0.0, 1.0), 0.0);
    }

    #[test]
    fn clamp_half_bounds_by_geometric_mean() {
        assert_eq!(clamp_half(5.0, 4.0, 1.0), 2.0);
        assert_eq!(clamp_half(1.0, 4.0, 1.0), 1.0);
        assert_eq!(clamp_half(1.0, -1.0, 1.0), 0.0);
    }

    #[test]
    fn lobe_renormalised_over_disk_integrates_to_one() {
        // Independent quadrature on a polar grid about the origin (not the ψ-rule of disk_mass).
        let surf = GaussianSurface {
            q_m: 0.1e-6,
            sigma_s2_m2: 1e-12,
        };
        for (lambda, s_perp, sigma2, trans) in [
            (360e-9, DVec2::new(0.0, 0.0), 0.04e-12, false),
            (830e-9, DVec2::new(0.5, 0.6), 0.04e-12, false),
            (550e-9, DVec2::new(0.97, 0.0), 1e-12, false),
            (550e-9, DVec2::new(0.3, -0.2), 1e-14, true),
        ] {
            let k0 = TAU / lambda;
            let geom = if trans {
                LobeGeometry::transmission(k0, 1.0, 1.5, s_perp)
            } else {
                LobeGeometry::reflection(k0, s_perp)
            };
            let s = DMat2::from_cols(
                DVec2::new(1.0 / sigma2, 0.2 / sigma2),
                DVec2::new(0.2 / sigma2, 0.5 / sigma2),
            ) + DMat2::IDENTITY * 1e12;
            let mass = geom.to_disk_gaussian(s).disk_mass();
            let probe = DVec2::new(0.1, -0.2);
            let want = surf.lobe_density(s, &geom, probe) / mass;
            assert!((surf.lobe_density_disk(s, &geom, probe) - want).abs() <= 1e-15 * want);
            let total = gauss_legendre(0.0, 1.0, 96, |rho| {
                gauss_legendre(0.0, TAU, 192, |psi| {
                    rho * surf.lobe_density(s, &geom, DVec2::new(rho * psi.cos(), rho * psi.sin()))
                        / mass
                })
            });
            // Both quadratures are spectrally accurate here (observed error ~1e−15).
            assert!((total - 1.0).abs() < 1e-10, "{lambda} {s_perp}: {total}");
        }
    }

    #[test]
    fn scattered_lobe_stokes_conventions() {
        let surf = GaussianSurface {
            q_m: 0.1e-6,
            sigma_s2_m2: 1e-12,
        };
        let (b0, matter) = incident(1e-13, 550e-9);
        let s_perp = DVec2::new(-b0.frame.z.x, -b0.frame.z.y); // ŝ = −beam z
        let geom = LobeGeometry::reflection(b0.k(), s_perp);
        let b = b0.with_stokes(crate::stokes::Stokes::new(1.0, 0.3, 0.4, -0.5));
        // θx = θy: all three lobes coincide, so the bracket is lobe × the beam's Stokes vector.
        for r in [DVec2::new(0.0, -0.6), DVec2::new(0.2, -0.5)] {
            let xi = xi_inverse_in_matter(&b.shape_matrix_inverse(Component::X), &b.frame, &matter);
            let l = surf.lobe_density(surf.s_matrix(&xi), &geom, r);
            let st = surf.scattered_lobe_stokes(&b, &matter, &geom, r, false);
            assert!(
                (st.0 - b.stokes().0 * l).abs().max_element() <= 1e-12 * l,
                "{st:?}"
            );
        }
        // θx ≠ θy and a fully polarised beam: the D½ clamp keeps the output physical.
        let mut c = b.with_stokes(crate::stokes::Stokes::new(1.0, 0.0, 0.6, 0.8));
        c.theta_y = c.theta_x * 30.0;
        for r in [
            DVec2::new(0.0, -0.6),
            DVec2::new(0.3, -0.2),
            DVec2::new(-0.5, -0.7),
        ] {
            let st = surf.scattered_lobe_stokes(&c, &matter, &geom, r, true);
            assert!(st.is_physical(1e-12) && st.0.x > 0.0, "{st:?}");
        }
        assert_eq!(
            surf.scattered_lobe_stokes(&c, &matter, &geom, DVec2::new(0.9, 0.9), true)
                .0
                .x,
            0.0
        );
    }

    #[test]
    fn grating_efficiencies_sum_to_one() {
        for ups in [0.0, 0.3, 1.0, 2.4048, 7.5] {
            let sum: f64 = (-40..=40).map(|n| grating_efficiency(n, ups)).sum();
            assert!((sum - 1.0).abs() < 1e-12, "{ups}: {sum}");
        }
        // υ at the first zero of J0 removes the zeroth order.
        assert!(grating_efficiency(0, 2.404825557695773) < 1e-24);
        let k = TAU / 500e-9;
        assert!((grating_upsilon(k, 1e-7, 1.0, 1.0) - k * 1e-7).abs() < 1e-9);
    }
}
