//! Classical Stokes vectors, tied to a [`Frame`], and the 2×2 coherency matrix they come from.
//!
//! plt-spec §1, paper Eq. (8): with C_αβ = ⟨E_α E_β*⟩ (time dependence e^(−iωt)),
//! S0 = Cxx + Cyy, S1 = Cxx − Cyy, S2 = Cxy + Cyx, S3 = i(Cxy − Cyx); the inverse is
//! C = ½ [[S0 + S1, S2 − iS3], [S2 + iS3, S0 − S1]]. Every Mueller matrix in this crate is derived
//! from a Jones matrix through this pair (see [`crate::jones`]). Named states (Eq. 4):
//! S_0 = (1,0,0,0), S_LHP = (1,1,0,0), S_LVP = (1,−1,0,0), S_c(χ,ς) = (0,0,2χ,2ς) (factor 2 per the
//! spec's correction). Degree of polarisation: Eq. (39).

use crate::frame::Frame;
use crate::mueller::Mueller;
use glam::DVec4;
use num_complex::Complex64;

/// A classical Stokes vector (S0, S1, S2, S3); meaningful in a frame (see [`FramedStokes`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stokes(pub DVec4);

impl Stokes {
    /// S_0 = (1,0,0,0): the intensity mask / unit unpolarised light (Eq. 4).
    pub const S0: Stokes = Stokes(DVec4::new(1.0, 0.0, 0.0, 0.0));
    /// S_LHP = (1,1,0,0): light polarised along x̂ (Eq. 4).
    pub const LHP: Stokes = Stokes(DVec4::new(1.0, 1.0, 0.0, 0.0));
    /// S_LVP = (1,−1,0,0): light polarised along ŷ (Eq. 4).
    pub const LVP: Stokes = Stokes(DVec4::new(1.0, -1.0, 0.0, 0.0));

    pub const fn new(s0: f64, s1: f64, s2: f64, s3: f64) -> Self {
        Self(DVec4::new(s0, s1, s2, s3))
    }

    /// Unpolarised light of intensity `i`.
    pub fn unpolarised(i: f64) -> Self {
        Self::new(i, 0.0, 0.0, 0.0)
    }

    /// S_c(χ, ς) = (0, 0, 2χ, 2ς) (Eq. 4, with the spec's factor 2).
    pub fn s_c(chi: f64, varsigma: f64) -> Self {
        Self::new(0.0, 0.0, 2.0 * chi, 2.0 * varsigma)
    }

    /// Fully linearly polarised light of intensity `i`, at angle `theta` from x̂ (counter-clockwise).
    pub fn linear(i: f64, theta: f64) -> Self {
        let (s, c) = (2.0 * theta).sin_cos();
        Self::new(i, i * c, i * s, 0.0)
    }

    /// Stokes vector of a fully polarised field with Jones vector (Ex, Ey) (Eq. 8).
    pub fn from_jones_vector(ex: Complex64, ey: Complex64) -> Self {
        Coherency::from_field(ex, ey).to_stokes()
    }

    /// Degree of polarisation √(S1²+S2²+S3²)/S0 (Eq. 39); 0 for S0 ≤ 0.
    pub fn degree_of_polarisation(&self) -> f64 {
        let p = self.0;
        if p.x <= 0.0 {
            return 0.0;
        }
        ((p.y * p.y + p.z * p.z + p.w * p.w).sqrt() / p.x).min(1.0)
    }

    /// Physically realisable: S0 ≥ √(S1²+S2²+S3²) (Eq. 9), with a relative tolerance `rel_tol`.
    pub fn is_physical(&self, rel_tol: f64) -> bool {
        let p = self.0;
        let pol = (p.y * p.y + p.z * p.z + p.w * p.w).sqrt();
        p.is_finite()
            && p.x >= -rel_tol * pol
            && pol <= p.x * (1.0 + rel_tol) + rel_tol * f64::MIN_POSITIVE
    }

    /// The same light in a frame turned by `phi` about the propagation axis (Eq. 59, spec §1 sign):
    /// S1′ = cos2φ S1 + sin2φ S2, S2′ = −sin2φ S1 + cos2φ S2.
    pub fn rotated(&self, phi: f64) -> Self {
        Mueller::rotation(phi).apply(*self)
    }

    /// [`Stokes::rotated`] given (cos 2φ, sin 2φ) (e.g. from [`Frame::double_angle_to`]).
    #[inline]
    pub fn rotated_by(&self, (c2, s2): (f64, f64)) -> Self {
        let v = self.0;
        Stokes(DVec4::new(
            v.x,
            c2 * v.y + s2 * v.z,
            c2 * v.z - s2 * v.y,
            v.w,
        ))
    }
}

/// A Stokes vector together with the frame it is expressed in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramedStokes {
    pub stokes: Stokes,
    pub frame: Frame,
}

impl FramedStokes {
    /// Re-expresses the light in `other` (same propagation axis: only the rotation about `z`,
    /// Eq. 58–59, is applied; the angle is measured on this frame's transverse plane).
    pub fn to_frame(&self, other: &Frame) -> FramedStokes {
        let phi = self.frame.rotation_angle_to(other);
        FramedStokes {
            stokes: self.stokes.rotated(phi),
            frame: *other,
        }
    }
}

/// The 2×2 coherency (polarisation) matrix C_αβ = ⟨E_α E_β*⟩.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coherency(pub [[Complex64; 2]; 2]);

impl Coherency {
    /// C = E E† of a deterministic field.
    pub fn from_field(ex: Complex64, ey: Complex64) -> Self {
        Self([
            [ex * ex.conj(), ex * ey.conj()],
            [ey * ex.conj(), ey * ey.conj()],
        ])
    }

    /// C = ½ [[S0 + S1, S2 − iS3], [S2 + iS3, S0 − S1]] (inverse of Eq. 8; linear, so it is also
    /// used for non-physical basis vectors when building Mueller matrices).
    pub fn from_stokes(s: Stokes) -> Self {
        let [s0, s1, s2, s3] = s.0.to_array();
        let h = 0.5;
        Self([
            [
                Complex64::new(h * (s0 + s1), 0.0),
                Complex64::new(h * s2, -h * s3),
            ],
            [
                Complex64::new(h * s2, h * s3),
                Complex64::new(h * (s0 - s1), 0.0),
            ],
        ])
    }

    /// Eq. (8): S0 = Cxx + Cyy, S1 = Cxx − Cyy, S2 = Cxy + Cyx, S3 = i(Cxy − Cyx).
    pub fn to_stokes(&self) -> Stokes {
        let c = &self.0;
        let s3 = Complex64::i() * (c[0][1] - c[1][0]);
        Stokes::new(
            (c[0][0] + c[1][1]).re,
            (c[0][0] - c[1][1]).re,
            (c[0][1] + c[1][0]).re,
            s3.re,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_1_SQRT_2;

    #[test]
    fn rotated_by_the_double_angle_is_rotated() {
        let s = Stokes::new(1.0, 0.3, -0.5, 0.2);
        for phi in [0.0, 0.4, -1.3, 2.9] {
            let want = s.rotated(phi);
            let got = s.rotated_by(((2.0 * phi).cos(), (2.0 * phi).sin()));
            assert!((got.0 - want.0).abs().max_element() < 1e-15, "{phi}");
        }
    }

    #[test]
    fn named_states_from_fields() {
        let one = Complex64::new(1.0, 0.0);
        let zero = Complex64::new(0.0, 0.0);
        assert_eq!(Stokes::from_jones_vector(one, zero), Stokes::LHP);
        assert_eq!(Stokes::from_jones_vector(zero, one), Stokes::LVP);
        // (1, 1)/√2: linear at +45° → S2 = +1.
        let d = Stokes::from_jones_vector(one * FRAC_1_SQRT_2, one * FRAC_1_SQRT_2);
        assert!((d.0 - DVec4::new(1.0, 0.0, 1.0, 0.0)).abs().max_element() < 1e-15);
        // (1, i)/√2: Cxy = −i/2, Cyx = i/2, S3 = i(−i) = +1 (hand evaluation of Eq. 8).
        let c = Stokes::from_jones_vector(one * FRAC_1_SQRT_2, Complex64::i() * FRAC_1_SQRT_2);
        assert!((c.0 - DVec4::new(1.0, 0.0, 0.0, 1.0)).abs().max_element() < 1e-15);
    }

    #[test]
    fn coherency_round_trip() {
        let s = Stokes::new(2.0, 0.3, -0.7, 1.1);
        let back = Coherency::from_stokes(s).to_stokes();
        assert!((back.0 - s.0).abs().max_element() < 1e-15);
    }

    #[test]
    fn degree_of_polarisation_values() {
        assert_eq!(Stokes::unpolarised(3.0).degree_of_polarisation(), 0.0);
        assert!((Stokes::linear(2.0, 0.4).degree_of_polarisation() - 1.0).abs() < 1e-15);
        assert!((Stokes::new(2.0, 0.0, 0.0, 1.0).degree_of_polarisation() - 0.5).abs() < 1e-15);
        assert_eq!(
            Stokes::new(0.0, 0.0, 0.0, 0.0).degree_of_polarisation(),
            0.0
        );
    }

    #[test]
    fn rotation_conventions() {
        // T(0) = I; by π identity; by π/2 negates S1 and S2 (issue 4 checks).
        let s = Stokes::new(1.0, 0.3, -0.4, 0.5);
        assert_eq!(s.rotated(0.0), s);
        assert!(
            (s.rotated(std::f64::consts::PI).0 - s.0)
                .abs()
                .max_element()
                < 1e-15
        );
        let q = s.rotated(std::f64::consts::FRAC_PI_2);
        assert!((q.0 - DVec4::new(1.0, -0.3, 0.4, 0.5)).abs().max_element() < 1e-15);
        // Light polarised along the new x̂′ (at φ in the old frame) maps to (1,1,0,0).
        for phi in [0.2, -1.3, 2.9] {
            let old = Frame::from_z(glam::DVec3::new(0.1, 0.2, 1.0));
            let new = old.rotated(phi);
            let fs = FramedStokes {
                stokes: Stokes::linear(1.0, phi),
                frame: old,
            }
            .to_frame(&new);
            assert!(
                (fs.stokes.0 - Stokes::LHP.0).abs().max_element() < 1e-12,
                "{phi}: {:?}",
                fs.stokes
            );
        }
    }
}
