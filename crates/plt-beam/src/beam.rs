//! The beam: generalised radiance with anisotropic Gaussian coherence (Definition 3.1, Eqs. 11–12),
//! its emission (Eq. 25 and the distant-source form of plt-spec §3), propagation, classical Stokes
//! (App. A, Eqs. 36–39), mutual coherence at a displacement (Eq. 38) and superposition (Property 3.2).
//!
//! A [`Beam`] is one wavelength. Shape matrices (Eq. 12): Θ_{x,y,½} = blockdiag((r²/k²) θ_{x,y,½}, σzz²)
//! in the beam frame, θ½ = (θx + θy)/2, r the **total** path length since emission (spec §2).
//! Classical Stokes at ξ = 0: (Lx+Ly, Lx−Ly, 2χ√(LxLy), 2ς√(LxLy)); inverse Lx,y = (L0 ± L1)/2,
//! χ = L2/(2√(LxLy)), ς = L3/(2√(LxLy)) (0 when LxLy = 0).
//!
//! Readings decided here (see the crate report): k is the vacuum wavenumber 2π/λ; in a medium of
//! index η the coherence grows as r/(ηk0), so [`Beam::propagate`] adds the *reduced* path
//! `distance/η` to r (exact for a single medium, and path-additive). A frame change about the
//! propagation axis rotates the Stokes vector exactly and the shape matrices by Eq. 20 with U = I (the
//! only representable approximation of the rotated x/y components).

use crate::frame::Frame;
use crate::mueller::Mueller;
use crate::shape_matrix::{inverse_spd, mix_and_rotate_cs};
use crate::stokes::Stokes;
use glam::{DMat2, DMat3, DVec2, DVec3};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Default longitudinal coherence length σzz (1 mm, paper §4).
pub const DEFAULT_SIGMA_ZZ_M: f64 = 1e-3;
/// Default radiator area A of area/point emitters (1 mm², Eq. 25 discussion).
pub const DEFAULT_AREA_M2: f64 = 1e-6;
/// Default emission solid angle Ω (1e−6 sr).
pub const DEFAULT_OMEGA_SR: f64 = 1e-6;
/// Sun distance (distant-source default, spec §3).
pub const SUN_DISTANCE_M: f64 = 1.496e11;
/// π R_sun² (distant-source default, spec §3).
pub const SUN_SOURCE_AREA_M2: f64 = 1.52e18;

/// Which shape matrix: the x or y transverse component, or the cross term ½.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    X,
    Y,
    Half,
}

/// One beam at one wavelength (Definition 3.1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beam {
    /// Vacuum wavelength (m).
    pub lambda_m: f64,
    /// Spectral radiance of the x̂ component.
    pub lx: f64,
    /// Spectral radiance of the ŷ component.
    pub ly: f64,
    /// Signed degree of diagonal polarisation.
    pub chi: f64,
    /// Signed degree of circular polarisation.
    pub varsigma: f64,
    /// Transverse shape matrix of the x component (SPD, 1/m²·…; Θ = (r²/k²)θ is in m²).
    pub theta_x: DMat2,
    /// Transverse shape matrix of the y component (SPD).
    pub theta_y: DMat2,
    /// Longitudinal coherence length σzz (m).
    pub sigma_zz: f64,
    /// Total (reduced) path length since emission (m).
    pub r: f64,
    /// The beam frame; `frame.z` is the propagation direction.
    pub frame: Frame,
}

/// The change of a beam's frame that [`Beam::to_frame`] makes: φ (Eq. 58) with the Stokes rotation
/// T(φ) and (cos φ, sin φ) for the shapes, found once for every beam between the same two frames
/// (the beams of a walk share their frame): `FrameChange::new(&b.frame, f).apply(&b)` is
/// `b.to_frame(f)`, bit for bit.
#[derive(Clone, Copy, Debug)]
pub struct FrameChange {
    to: Frame,
    stokes: Mueller,
    cs: (f64, f64),
}

impl FrameChange {
    pub fn new(from: &Frame, to: &Frame) -> Self {
        let phi = from.rotation_angle_to(to);
        let (s, c) = phi.sin_cos();
        FrameChange {
            to: *to,
            stokes: Mueller::rotation(phi),
            cs: (c, s),
        }
    }

    /// A Stokes vector of the old frame in the new one ([`Stokes::rotated`] by φ).
    #[inline]
    pub fn stokes(&self, s: Stokes) -> Stokes {
        self.stokes.apply(s)
    }

    /// The beam (in the old frame) expressed in the new one.
    pub fn apply(&self, beam: &Beam) -> Beam {
        let mut b = *beam;
        b.set_stokes(self.stokes(beam.stokes()));
        let (tx, ty) = mix_and_rotate_cs(beam.theta_x, beam.theta_y, self.cs);
        b.theta_x = tx;
        b.theta_y = ty;
        b.frame = self.to;
        b
    }
}

impl Beam {
    /// An emitted beam (Eq. 25): unpolarised (Lx = Ly = L/2, χ = ς = 0), θx = θy = (2πΩ/A) I, r = 0,
    /// so that σ²(r) = r²λ²Ω/(2πA). Non-positive A or Ω fall back to the defaults.
    pub fn emitted(
        lambda_m: f64,
        radiance: f64,
        frame: Frame,
        area_m2: f64,
        omega_sr: f64,
    ) -> Beam {
        let a = if area_m2 > 0.0 {
            area_m2
        } else {
            DEFAULT_AREA_M2
        };
        let o = if omega_sr > 0.0 {
            omega_sr
        } else {
            DEFAULT_OMEGA_SR
        };
        let t = DMat2::from_diagonal(DVec2::splat(TAU * o / a));
        Self::unpolarised(lambda_m, radiance, frame, t, 0.0)
    }

    /// A beam from a distant source (spec §3): θ = ((2π)²/source_area) I with r = `distance_m`,
    /// i.e. σ² = distance²λ²/source_area (≈ (61 µm)² at 500 nm with the sun defaults).
    pub fn distant(
        lambda_m: f64,
        radiance: f64,
        frame: Frame,
        distance_m: f64,
        source_area_m2: f64,
    ) -> Beam {
        let a = if source_area_m2 > 0.0 {
            source_area_m2
        } else {
            SUN_SOURCE_AREA_M2
        };
        let d = if distance_m > 0.0 {
            distance_m
        } else {
            SUN_DISTANCE_M
        };
        let t = DMat2::from_diagonal(DVec2::splat(TAU * TAU / a));
        Self::unpolarised(lambda_m, radiance, frame, t, d)
    }

    fn unpolarised(lambda_m: f64, radiance: f64, frame: Frame, theta: DMat2, r: f64) -> Beam {
        let l = radiance.max(0.0);
        Beam {
            lambda_m,
            lx: 0.5 * l,
            ly: 0.5 * l,
            chi: 0.0,
            varsigma: 0.0,
            theta_x: theta,
            theta_y: theta,
            sigma_zz: DEFAULT_SIGMA_ZZ_M,
            r,
            frame,
        }
    }

    /// Vacuum wavenumber k = 2π/λ (rad/m).
    #[inline]
    pub fn k(&self) -> f64 {
        TAU / self.lambda_m
    }

    /// Total spectral radiance L = Lx + Ly.
    #[inline]
    pub fn radiance(&self) -> f64 {
        self.lx + self.ly
    }

    /// θ½ = (θx + θy)/2.
    pub fn theta_half(&self) -> DMat2 {
        (self.theta_x + self.theta_y) * 0.5
    }

    /// The transverse θ of a component.
    pub fn theta(&self, c: Component) -> DMat2 {
        match c {
            Component::X => self.theta_x,
            Component::Y => self.theta_y,
            Component::Half => self.theta_half(),
        }
    }

    /// Classical Stokes vector at ξ = 0 in the beam frame (spec §2, App. A).
    pub fn stokes(&self) -> Stokes {
        let c = 2.0 * (self.lx * self.ly).max(0.0).sqrt();
        Stokes::new(
            self.lx + self.ly,
            self.lx - self.ly,
            c * self.chi,
            c * self.varsigma,
        )
    }

    /// Replaces Lx, Ly, χ, ς from a classical Stokes vector (inverse of [`Beam::stokes`]); keeps θ,
    /// σzz, r and the frame. Non-physical input is projected: Lx,y ≥ 0 and χ² + ς² ≤ 1.
    pub fn set_stokes(&mut self, s: Stokes) {
        let [l0, l1, l2, l3] = s.0.to_array();
        let ok = |v: f64| if v.is_finite() { v } else { 0.0 };
        let (l0, l1, l2, l3) = (ok(l0), ok(l1), ok(l2), ok(l3));
        self.lx = (0.5 * (l0 + l1)).max(0.0);
        self.ly = (0.5 * (l0 - l1)).max(0.0);
        let c = 2.0 * (self.lx * self.ly).sqrt();
        if c > 0.0 {
            let (mut chi, mut vs) = (l2 / c, l3 / c);
            let n2 = chi * chi + vs * vs;
            if n2 > 1.0 {
                let n = n2.sqrt();
                chi /= n;
                vs /= n;
            }
            self.chi = chi;
            self.varsigma = vs;
        } else {
            self.chi = 0.0;
            self.varsigma = 0.0;
        }
    }

    /// This beam with its polarimetric state replaced by `s` (see [`Beam::set_stokes`]).
    pub fn with_stokes(mut self, s: Stokes) -> Beam {
        self.set_stokes(s);
        self
    }

    /// Degree of polarisation (Eq. 39 at ξ = 0).
    pub fn degree_of_polarisation(&self) -> f64 {
        self.stokes().degree_of_polarisation()
    }

    /// The transverse block (r²/k²) θ_c of Θ_c (Eq. 12), the coherence variance in m².
    pub fn transverse_shape(&self, c: Component) -> DMat2 {
        let f = self.r * self.r / (self.k() * self.k());
        self.theta(c) * f
    }

    /// Θ_c (Eq. 12), 3×3 in the beam frame.
    pub fn shape_matrix(&self, c: Component) -> DMat3 {
        let t = self.transverse_shape(c);
        DMat3::from_cols(
            DVec3::new(t.x_axis.x, t.x_axis.y, 0.0),
            DVec3::new(t.y_axis.x, t.y_axis.y, 0.0),
            DVec3::new(0.0, 0.0, self.sigma_zz * self.sigma_zz),
        )
    }

    /// Θ_c⁻¹ = blockdiag((k²/r²) θ⁻¹, σzz⁻²), exact block inverse (never through a 3×3 inversion,
    /// whose conditioning would destroy the transverse block). r is floored at 1 pm (a beam is never
    /// scattered before it has propagated; the floor only keeps the value finite).
    pub fn shape_matrix_inverse(&self, c: Component) -> DMat3 {
        let r = self.r.max(1e-12);
        let f = self.k() * self.k() / (r * r);
        let ti = inverse_spd(self.theta(c)) * f;
        let szz = self.sigma_zz.max(1e-30);
        DMat3::from_cols(
            DVec3::new(ti.x_axis.x, ti.x_axis.y, 0.0),
            DVec3::new(ti.y_axis.x, ti.y_axis.y, 0.0),
            DVec3::new(0.0, 0.0, 1.0 / (szz * szz)),
        )
    }

    /// The transverse coherence width of the ½ component measured along direction `w` (in the
    /// coordinates the beam's frame is given in): 1/√(pᵀ Θ½⁻¹ p) with p the transverse part of ŵ, so
    /// a displacement along ŵ keeps coherence exp(−½ (d/width)²). Infinite for a zero direction or a
    /// degenerate shape.
    pub fn coherence_width_along(&self, w: DVec3) -> f64 {
        let Some(w) = w.try_normalize() else {
            return f64::INFINITY;
        };
        // pᵀ Θ½⁻¹ p with p = (p⊥, 0): only the transverse block (k²/r²) θ½⁻¹ of
        // [`Self::shape_matrix_inverse`] is read, in the same order (the longitudinal terms are
        // exact zeros), so the same number without building the 3×3.
        let p = DVec2::new(w.dot(self.frame.x), w.dot(self.frame.y));
        let r = self.r.max(1e-12);
        let ti = inverse_spd(self.theta_half()) * (self.k() * self.k() / (r * r));
        let q = p.dot(ti * p);
        if q > 0.0 {
            1.0 / q.sqrt()
        } else {
            f64::INFINITY
        }
    }

    /// (|w|/σ⊥(ŵ))² for each displacement `w` (m, in the coordinates the beam's frame is given in),
    /// σ⊥ = [`Self::coherence_width_along`]: the quadratic form pᵀ Θ½⁻¹ p of the transverse part p
    /// of w itself, with one inverse of θ½ for all of them and no square root; the same to rounding
    /// (tested). 0 for a zero displacement, a degenerate shape or a form that is not positive
    /// (an infinite width, as there); +∞ where the width is 0.
    pub fn transverse_exponents<const M: usize>(&self, ws: [DVec3; M]) -> [f64; M] {
        self.transverse_exponents_with(ws, inverse_spd(self.theta_half()))
    }

    /// [`Self::transverse_exponents`] given `theta_half_inverse` = `inverse_spd(self.theta_half())`
    /// (the beams of a walk share θ until a deforming lobe: one inverse for all of them).
    pub fn transverse_exponents_with<const M: usize>(
        &self,
        ws: [DVec3; M],
        theta_half_inverse: DMat2,
    ) -> [f64; M] {
        let r = self.r.max(1e-12);
        let ti = theta_half_inverse * (self.k() * self.k() / (r * r));
        ws.map(|w| {
            let p = DVec2::new(w.dot(self.frame.x), w.dot(self.frame.y));
            let q = p.dot(ti * p);
            if q > 0.0 {
                q
            } else {
                0.0
            }
        })
    }

    /// g_Θc(ξ) = exp(−½ ξᵀ Θc⁻¹ ξ) for a displacement ξ in the beam frame (Eq. 1).
    pub fn coherence_gaussian(&self, c: Component, xi: DVec3) -> f64 {
        let t = DVec2::new(xi.x, xi.y);
        let qt = t.dot(inverse_spd(self.theta(c)) * t);
        let k2 = self.k() * self.k();
        let r2 = self.r * self.r;
        let transverse = if qt == 0.0 { 0.0 } else { qt * k2 / r2 };
        let szz = self.sigma_zz.max(1e-300);
        let longitudinal = xi.z * xi.z / (szz * szz);
        let e = -0.5 * (transverse + longitudinal);
        if e.is_nan() {
            0.0
        } else {
            e.exp()
        }
    }

    /// The generalised radiance L(r, ξ) of Eq. (11) in the beam frame (complex: e^(ikξz) phase).
    pub fn generalized_radiance(&self, xi: DVec3) -> [Complex64; 4] {
        let gx = self.lx * self.coherence_gaussian(Component::X, xi);
        let gy = self.ly * self.coherence_gaussian(Component::Y, xi);
        let gh = (self.lx * self.ly).max(0.0).sqrt() * self.coherence_gaussian(Component::Half, xi);
        let ph = Complex64::from_polar(1.0, self.k() * xi.z);
        [
            ph * (gx + gy),
            ph * (gx - gy),
            ph * (2.0 * self.chi * gh),
            ph * (2.0 * self.varsigma * gh),
        ]
    }

    /// Complex spectral degree of coherence γ(ξ) = L0(ξ)/L0(0) (Eq. 38), |γ| ≤ 1; 0 for a dark beam.
    pub fn mutual_coherence(&self, xi: DVec3) -> Complex64 {
        let l = self.radiance();
        if l > 0.0 {
            self.generalized_radiance(xi)[0] / l
        } else {
            Complex64::new(0.0, 0.0)
        }
    }

    /// Free-space propagation over `distance_m` in a medium of index `eta` (radiance and θ are
    /// constant, Property 3.1; r grows by distance/η, see the module doc).
    pub fn propagate(&mut self, distance_m: f64, eta: f64) {
        let e = if eta > 0.0 && eta.is_finite() {
            eta
        } else {
            1.0
        };
        if distance_m > 0.0 && distance_m.is_finite() {
            self.r += distance_m / e;
        }
    }

    /// The same beam expressed in `frame` (assumed to share the propagation axis; only the rotation
    /// φ about z, Eq. 58, is applied): Stokes by T(φ), shape matrices by Eq. 20 with U = I.
    pub fn to_frame(&self, frame: &Frame) -> Beam {
        FrameChange::new(&self.frame, frame).apply(self)
    }

    /// All fields finite, L ≥ 0, χ² + ς² ≤ 1 (+1e−12), θ SPD, σzz > 0, r ≥ 0.
    pub fn is_valid(&self) -> bool {
        let spd = |m: DMat2| m.is_finite() && m.x_axis.x > 0.0 && m.determinant() > 0.0;
        self.lambda_m > 0.0
            && self.lx >= 0.0
            && self.ly >= 0.0
            && self.lx.is_finite()
            && self.ly.is_finite()
            && self.chi * self.chi + self.varsigma * self.varsigma <= 1.0 + 1e-12
            && spd(self.theta_x)
            && spd(self.theta_y)
            && self.sigma_zz > 0.0
            && self.r >= 0.0
            && self.r.is_finite()
    }
}

/// Superposition of mutually incoherent beams (Property 3.2): the sum of their generalised radiances
/// at a displacement `xi` given in `frame`, expressed in `frame` (each beam's vector is rotated by its
/// T(φ) — exact, since T acts linearly on every generalised Stokes vector).
pub fn superpose(beams: &[Beam], frame: &Frame, xi: DVec3) -> [Complex64; 4] {
    let mut sum = [Complex64::new(0.0, 0.0); 4];
    let xi_world = frame.to_world(xi);
    for b in beams {
        let g = b.generalized_radiance(b.frame.to_local(xi_world));
        let phi = b.frame.rotation_angle_to(frame);
        let (s, c) = (2.0 * phi).sin_cos();
        sum[0] += g[0];
        sum[1] += g[1] * c + g[2] * s;
        sum[2] += -g[1] * s + g[2] * c;
        sum[3] += g[3];
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn beam() -> Beam {
        Beam::emitted(
            500e-9,
            2.0,
            Frame::IDENTITY,
            DEFAULT_AREA_M2,
            DEFAULT_OMEGA_SR,
        )
    }

    #[test]
    fn emission_coherence_grows_as_eq25() {
        for lambda in [360e-9, 550e-9, 830e-9] {
            let mut b = Beam::emitted(lambda, 1.0, Frame::IDENTITY, 1e-6, 1e-6);
            b.propagate(1.0, 1.0);
            let want = lambda * lambda * 1e-6 / (TAU * 1e-6); // r²λ²Ω/(2πA), r = 1 m
            let got = b.transverse_shape(Component::X);
            assert!((got.x_axis.x / want - 1.0).abs() < 1e-13 && got.x_axis.y == 0.0);
            assert!(b.is_valid());
        }
        // σ ≈ 0.2 µm at 1 m and 500 nm (spec §3).
        let mut b = beam();
        b.propagate(1.0, 1.0);
        let s = b.transverse_shape(Component::X).x_axis.x.sqrt();
        assert!((s - 0.1995e-6).abs() < 0.001e-6, "{s}");
    }

    #[test]
    fn sun_coherence_is_61_um() {
        let b = Beam::distant(
            500e-9,
            1.0,
            Frame::IDENTITY,
            SUN_DISTANCE_M,
            SUN_SOURCE_AREA_M2,
        );
        let s = b.transverse_shape(Component::Y).y_axis.y.sqrt();
        // distance·λ/√area = 1.496e11·5e−7/√1.52e18 = 60.67 µm.
        assert!((s - 60.67e-6).abs() < 0.01e-6, "{s}");
    }

    #[test]
    fn stokes_round_trip_including_zero_components() {
        let mut b = beam();
        for (lx, ly, chi, vs) in [
            (1.0, 0.5, 0.3, -0.6),
            (0.0, 2.0, 0.0, 0.0),
            (3.0, 0.0, 0.0, 0.0),
            (1.0, 1.0, 0.6, 0.8),
        ] {
            b.lx = lx;
            b.ly = ly;
            b.chi = chi;
            b.varsigma = vs;
            let s = b.stokes();
            let back = b.with_stokes(s);
            assert!((back.lx - lx).abs() < 1e-15 && (back.ly - ly).abs() < 1e-15);
            assert!((back.chi - chi).abs() < 1e-15 && (back.varsigma - vs).abs() < 1e-15);
        }
        // Stokes → beam → Stokes for fully polarised and partially polarised light.
        for s in [
            Stokes::new(1.0, 0.0, 0.0, 1.0),
            Stokes::linear(2.0, 0.7),
            Stokes::new(1.0, 0.2, 0.3, 0.1),
            Stokes::LVP,
        ] {
            let back = beam().with_stokes(s).stokes();
            assert!(
                (back.0 - s.0).abs().max_element() < 1e-15,
                "{s:?} → {back:?}"
            );
        }
        // Non-physical input is projected onto χ² + ς² ≤ 1.
        let b = beam().with_stokes(Stokes::new(1.0, 0.0, 1.0, 1.0));
        assert!((b.chi * b.chi + b.varsigma * b.varsigma - 1.0).abs() < 1e-15);
        assert!((b.degree_of_polarisation() - 1.0).abs() < 1e-15);
    }

    proptest! {
        #[test]
        fn chi_varsigma_stay_in_unit_disk(s0 in 0.0f64..10.0, a in -20.0f64..20.0, b in -20.0f64..20.0, c in -20.0f64..20.0) {
            let bm = beam().with_stokes(Stokes::new(s0, a, b, c));
            prop_assert!(bm.chi * bm.chi + bm.varsigma * bm.varsigma <= 1.0 + 1e-12);
            prop_assert!(bm.stokes().is_physical(1e-12));
        }
    }

    #[test]
    fn mutual_coherence_is_the_gaussian() {
        let mut b = beam();
        b.propagate(1.0, 1.0);
        let sigma = b.transverse_shape(Component::X).x_axis.x.sqrt();
        assert!((b.mutual_coherence(DVec3::ZERO).re - 1.0).abs() < 1e-15);
        let g = b.mutual_coherence(DVec3::new(sigma, 0.0, 0.0));
        assert!((g.re - (-0.5f64).exp()).abs() < 1e-12 && g.im.abs() < 1e-15);
        // Along z: σzz and the propagator phase e^(ikξz).
        let dz = 0.25 * b.lambda_m;
        let g = b.mutual_coherence(DVec3::new(0.0, 0.0, dz));
        let want = (-0.5 * (dz / b.sigma_zz).powi(2)).exp();
        assert!(
            (g.norm() - want).abs() < 1e-15
                && (g.arg() - std::f64::consts::FRAC_PI_2).abs() < 1e-12
        );
        // r = 0 (at the source): incoherent, no NaN.
        let b0 = beam();
        assert_eq!(b0.mutual_coherence(DVec3::new(1e-9, 0.0, 0.0)).re, 0.0);
        assert_eq!(b0.mutual_coherence(DVec3::ZERO).re, 1.0);
    }

    #[test]
    fn superposition_of_orthogonal_incoherent_beams_is_unpolarised() {
        let mut b = beam();
        b.propagate(0.5, 1.0);
        let xb = b.with_stokes(Stokes::LHP);
        // A y-polarised beam written in a frame turned by 90°: there it is x-polarised.
        let f90 = b.frame.rotated(std::f64::consts::FRAC_PI_2);
        let yb = Beam {
            frame: f90,
            ..b.with_stokes(Stokes::LHP)
        };
        let sum = superpose(&[xb, yb], &b.frame, DVec3::new(1e-7, -2e-7, 3e-6));
        let un = b.with_stokes(Stokes::unpolarised(2.0));
        let want = un.generalized_radiance(DVec3::new(1e-7, -2e-7, 3e-6));
        for i in 0..4 {
            assert!(
                (sum[i] - want[i]).norm() < 1e-14,
                "{i}: {} vs {}",
                sum[i],
                want[i]
            );
        }
    }

    #[test]
    fn frame_change_by_90_degrees_swaps_components() {
        let mut b = beam().with_stokes(Stokes::new(1.0, 0.4, 0.2, 0.1));
        b.theta_x = DMat2::from_diagonal(DVec2::new(1.0, 4.0));
        b.theta_y = DMat2::from_diagonal(DVec2::new(2.0, 3.0));
        let c = b.to_frame(&b.frame.rotated(std::f64::consts::FRAC_PI_2));
        // x′ = y, y′ = −x: Lx′ = Ly, S2 negated; θx′ = rotated θy = diag(3, 2).
        assert!((c.lx - b.ly).abs() < 1e-15 && (c.chi + b.chi).abs() < 1e-12);
        assert!((c.theta_x - DMat2::from_diagonal(DVec2::new(3.0, 2.0)))
            .abs()
            .to_cols_array()
            .iter()
            .all(|e| *e < 1e-14));
        assert!((c.theta_y - DMat2::from_diagonal(DVec2::new(4.0, 1.0)))
            .abs()
            .to_cols_array()
            .iter()
            .all(|e| *e < 1e-14));
    }

    #[test]
    fn finite_over_extremes() {
        for lambda in [360e-9, 830e-9] {
            for (a, o) in [(1e-6, 1e-6), (1e-12, 1.0), (1.0, 1e-12), (0.0, -1.0)] {
                for r in [0.0, 1e-12, 0.1, 1.0, 1.5e11] {
                    for s in [
                        Stokes::unpolarised(1.0),
                        Stokes::LHP,
                        Stokes::LVP,
                        Stokes::new(1.0, 0.0, 0.0, -1.0),
                        Stokes::new(0.0, 0.0, 0.0, 0.0),
                    ] {
                        let mut b = Beam::emitted(
                            lambda,
                            1.0,
                            Frame::from_z(DVec3::new(0.3, 0.1, -0.9)),
                            a,
                            o,
                        )
                        .with_stokes(s);
                        b.r = r;
                        assert!(b.is_valid(), "{b:?}");
                        for c in [Component::X, Component::Y, Component::Half] {
                            assert!(
                                b.shape_matrix(c).is_finite()
                                    && b.shape_matrix_inverse(c).is_finite()
                            );
                        }
                        for xi in [
                            DVec3::ZERO,
                            DVec3::new(1e-9, 0.0, 0.0),
                            DVec3::new(1.0, 1.0, 1.0),
                            DVec3::new(0.0, 0.0, 1e-3),
                        ] {
                            let g = b.generalized_radiance(xi);
                            assert!(g.iter().all(|z| z.is_finite()));
                            assert!(b.mutual_coherence(xi).norm() <= 1.0 + 1e-15);
                        }
                        let t = b.to_frame(&b.frame.rotated(0.7));
                        assert!(t.is_valid() && t.stokes().0.is_finite());
                    }
                }
            }
        }
    }
}

#[cfg(test)]
#[path = "beam_coherence_tests.rs"]
mod coherence_tests;
