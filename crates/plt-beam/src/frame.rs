//! Reference frames `[μ] = (x̂, ŷ, ẑ)` and the signed rotation angle between two of them.
//!
//! plt-spec §1: a frame is orthonormal and right-handed; a beam's frame has ẑ = its propagation
//! direction, and a Stokes vector (or a shape matrix) means something only together with its frame.
//! [`Frame::rotation_angle_to`] is the angle φ of the paper's Eq. (58): the signed angle from x̂ to x̂′⊥
//! (the projection of the new x̂′ onto the old transverse plane), counter-clockwise about ẑ; when x̂′ is
//! perpendicular to that plane, the angle from ŷ to ŷ′⊥. The Mueller rotation T(φ) of Eq. (59) that goes
//! with it lives in [`crate::mueller::Mueller::rotation`].
//!
//! [`Frame::sp_frames`] builds the s/p frames of a scattering event with x̂ = s (plt-spec §6).

use glam::DVec3;

/// An orthonormal, right-handed frame: `x × y = z`. The beam frame has `z` = propagation direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub x: DVec3,
    pub y: DVec3,
    pub z: DVec3,
}

impl Default for Frame {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Frame {
    /// The world axes.
    pub const IDENTITY: Frame = Frame {
        x: DVec3::X,
        y: DVec3::Y,
        z: DVec3::Z,
    };

    /// A frame with the given axes (not checked; see [`Frame::is_orthonormal`]).
    pub const fn new(x: DVec3, y: DVec3, z: DVec3) -> Self {
        Self { x, y, z }
    }

    /// Some frame with this `z` (branchless ONB of Duff et al. 2017). A zero or non-finite `z` gives
    /// the identity frame.
    pub fn from_z(z: DVec3) -> Self {
        let z = z.try_normalize().unwrap_or(DVec3::Z);
        let sign = 1f64.copysign(z.z);
        let a = -1.0 / (sign + z.z);
        let b = z.x * z.y * a;
        let x = DVec3::new(1.0 + sign * z.x * z.x * a, sign * b, -sign * z.x);
        let y = DVec3::new(b, sign + z.y * z.y * a, -z.y);
        Self { x, y, z }
    }

    /// The frame with this `z` whose `x` is the projection of `x_hint` onto the plane ⊥ `z`
    /// (Gram–Schmidt); falls back to [`Frame::from_z`] if `x_hint` is (nearly) parallel to `z`.
    pub fn from_z_x(z: DVec3, x_hint: DVec3) -> Self {
        let z = z.try_normalize().unwrap_or(DVec3::Z);
        let xp = x_hint - z * z.dot(x_hint);
        if xp.length_squared() <= 1e-24 * x_hint.length_squared().max(1e-300) {
            return Self::from_z(z);
        }
        let x = xp.normalize();
        Self {
            x,
            y: z.cross(x),
            z,
        }
    }

    /// World vector → components in this frame.
    #[inline]
    pub fn to_local(&self, v: DVec3) -> DVec3 {
        DVec3::new(v.dot(self.x), v.dot(self.y), v.dot(self.z))
    }

    /// Components in this frame → world vector.
    #[inline]
    pub fn to_world(&self, v: DVec3) -> DVec3 {
        self.x * v.x + self.y * v.y + self.z * v.z
    }

    /// This frame turned by `phi` (radians) counter-clockwise about its own `z`:
    /// x̂′ = cos φ x̂ + sin φ ŷ. `self.rotated(phi).rotation_angle_to(..)` is consistent with
    /// `self.rotation_angle_to(&self.rotated(phi)) == phi` (mod 2π).
    pub fn rotated(&self, phi: f64) -> Self {
        let (s, c) = phi.sin_cos();
        Self {
            x: self.x * c + self.y * s,
            y: self.y * c - self.x * s,
            z: self.z,
        }
    }

    /// Signed angle φ ∈ (−π, π] from this frame to `other` about this frame's `z` (Eq. 58):
    /// the angle from x̂ to x̂′⊥, counter-clockwise about ẑ; if `other.x` is perpendicular to the
    /// transverse plane, the angle from ŷ to ŷ′⊥. Returns 0 if both projections vanish.
    pub fn rotation_angle_to(&self, other: &Frame) -> f64 {
        let xp = other.x - self.z * self.z.dot(other.x);
        if xp.length_squared() > 1e-20 {
            return xp.dot(self.y).atan2(xp.dot(self.x));
        }
        let yp = other.y - self.z * self.z.dot(other.y);
        if yp.length_squared() > 1e-20 {
            // ŷ rotated by φ is (−sin φ, cos φ) in (x̂, ŷ).
            return (-yp.dot(self.x)).atan2(yp.dot(self.y));
        }
        0.0
    }

    /// (cos 2φ, sin 2φ) of φ = [`Frame::rotation_angle_to`], from the projections alone (no
    /// trigonometric functions): what a Stokes rotation (Eq. 59) needs. (1, 0) where φ is 0 by
    /// convention (both projections vanish).
    pub fn double_angle_to(&self, other: &Frame) -> (f64, f64) {
        let (a, b) = self.angle_projections(other);
        double_angle(a, b)
    }

    /// φ = [`Frame::rotation_angle_to`] with (cos φ, sin φ) from the same projections (one
    /// atan2, no sine or cosine): for callers that rotate several beams and shape matrices by it.
    pub fn angle_cs_to(&self, other: &Frame) -> (f64, (f64, f64)) {
        let ((a, b), cs) = self.projections_cs_to(other);
        (b.atan2(a), cs)
    }

    /// The projections (a, b) = ρ (cos φ, sin φ) behind [`Frame::angle_cs_to`] ((0, 0) where φ is 0 by
    /// convention) and (cos φ, sin φ): φ is `b.atan2(a)`, bit for bit `angle_cs_to`'s, for callers
    /// that need the angle itself only sometimes (its atan2 is most of the cost).
    pub fn projections_cs_to(&self, other: &Frame) -> ((f64, f64), (f64, f64)) {
        let (a, b) = self.angle_projections(other);
        let rho = (a * a + b * b).sqrt();
        if !(rho > 0.0) {
            return ((0.0, 0.0), (1.0, 0.0));
        }
        ((a, b), (a / rho, b / rho))
    }

    /// (ρ cos φ, ρ sin φ) for some ρ > 0, φ as [`Frame::rotation_angle_to`] defines it; (0, 0)
    /// where both projections vanish.
    #[inline]
    fn angle_projections(&self, other: &Frame) -> (f64, f64) {
        let xp = other.x - self.z * self.z.dot(other.x);
        if xp.length_squared() > 1e-20 {
            return (xp.dot(self.x), xp.dot(self.y));
        }
        let yp = other.y - self.z * self.z.dot(other.y);
        if !(yp.length_squared() > 1e-20) {
            return (0.0, 0.0);
        }
        // ŷ rotated by φ is (−sin φ, cos φ) in (x̂, ŷ).
        (yp.dot(self.y), -yp.dot(self.x))
    }

    /// True if the axes are unit, orthogonal and right-handed to `tol`.
    pub fn is_orthonormal(&self, tol: f64) -> bool {
        (self.x.length() - 1.0).abs() <= tol
            && (self.y.length() - 1.0).abs() <= tol
            && (self.z.length() - 1.0).abs() <= tol
            && self.x.dot(self.y).abs() <= tol
            && (self.x.cross(self.y) - self.z).length() <= tol
    }

    /// The incident and outgoing s/p frames of a scattering event (plt-spec §6, x̂ = s, ŷ = p).
    ///
    /// `s_hat` points from the surface toward the light (the incident beam propagates along −ŝ),
    /// `r_hat` is the outgoing direction. s = normalize(ŝ × r̂) is perpendicular to the plane of
    /// incidence; when ŝ ∥ r̂ (normal incidence or straight-through), s is the projection of
    /// `fallback_x` (e.g. the incident beam's x̂) onto the plane ⊥ ŝ. The incident frame is
    /// (s, (−ŝ) × s, −ŝ), the outgoing one (s, r̂ × s, r̂); both are right-handed.
    pub fn sp_frames(s_hat: DVec3, r_hat: DVec3, fallback_x: DVec3) -> (Frame, Frame) {
        let (zi, zo, s) = Self::sp_axes(s_hat, r_hat, fallback_x);
        let fi = Frame {
            x: s,
            y: zi.cross(s),
            z: zi,
        };
        (fi, Self::sp_out(zo, s))
    }

    /// The outgoing s/p frame of [`Frame::sp_frames`] alone, bit for bit: for light whose incident
    /// frame is not needed (unpolarised light, the same in every frame).
    pub fn sp_frame_out(s_hat: DVec3, r_hat: DVec3, fallback_x: DVec3) -> Frame {
        let (_, zo, s) = Self::sp_axes(s_hat, r_hat, fallback_x);
        Self::sp_out(zo, s)
    }

    /// (−ŝ, r̂, s) of [`Frame::sp_frames`], normalised.
    #[inline]
    fn sp_axes(s_hat: DVec3, r_hat: DVec3, fallback_x: DVec3) -> (DVec3, DVec3, DVec3) {
        let zi = -s_hat.normalize_or_zero();
        let zo = r_hat.normalize_or_zero();
        let c = zi.cross(zo);
        let s = if c.length_squared() > 1e-24 {
            // (−ŝ) × r̂ = −(ŝ × r̂): keep the documented orientation ŝ × r̂.
            -c.normalize()
        } else {
            Frame::from_z_x(zi, fallback_x).x
        };
        (zi, zo, s)
    }

    #[inline]
    fn sp_out(zo: DVec3, s: DVec3) -> Frame {
        Frame {
            x: s,
            y: zo.cross(s),
            z: zo,
        }
    }
}

/// (cos 2ψ, sin 2ψ) of ψ = `b.atan2(a)` from the projections (a, b) = ρ (cos ψ, sin ψ), ρ > 0, without
/// trigonometric functions; (1, 0) where both vanish (ψ = 0, as atan2(0, 0)) or are not finite.
#[inline]
pub fn double_angle(a: f64, b: f64) -> (f64, f64) {
    let rho2 = a * a + b * b;
    if !(rho2 > 0.0 && rho2.is_finite()) {
        return (1.0, 0.0);
    }
    ((a * a - b * b) / rho2, 2.0 * a * b / rho2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_double_angle_of_projections_is_that_of_atan2() {
        for psi in [
            0.0, 1e-9, 0.4, 1.3, FRAC_PI_2, 2.5, PI, -0.2, -2.9, -FRAC_PI_2,
        ] {
            for rho in [1e-150, 1e-3, 1.0, 7.0, 1e150] {
                let (a, b) = (rho * f64::cos(psi), rho * f64::sin(psi));
                let (c2, s2) = double_angle(a, b);
                let want = 2.0 * b.atan2(a);
                assert!((c2 - want.cos()).abs() < 1e-14, "{psi} {rho}: {c2}");
                assert!((s2 - want.sin()).abs() < 1e-14, "{psi} {rho}: {s2}");
            }
        }
        assert_eq!(double_angle(0.0, 0.0), (1.0, 0.0));
        assert_eq!(double_angle(-0.0, 0.0), (1.0, 0.0));
        assert_eq!(double_angle(f64::NAN, 1.0), (1.0, 0.0));
    }
    use std::f64::consts::{FRAC_PI_2, PI};

    #[test]
    fn the_double_angle_is_that_of_the_rotation_angle_in_every_branch() {
        let f = Frame::from_z(DVec3::new(0.3, -0.5, 0.8));
        for phi in [0.0, 0.3, FRAC_PI_2, 2.0, PI, -0.7, -FRAC_PI_2 + 1e-9] {
            let g = f.rotated(phi);
            // The x̂ branch, the ŷ branch (x̂′ along ẑ) and a tilted target frame.
            let tipped = Frame::new(f.z, g.y, -g.x);
            let tilted = Frame::from_z_x(f.z + 0.2 * g.y, g.x);
            for h in [g, tipped, tilted] {
                let want = f.rotation_angle_to(&h);
                let (c2, s2) = f.double_angle_to(&h);
                assert!(
                    (c2 - (2.0 * want).cos()).abs() < 1e-12,
                    "{phi}: {c2} vs {want}"
                );
                assert!(
                    (s2 - (2.0 * want).sin()).abs() < 1e-12,
                    "{phi}: {s2} vs {want}"
                );
                let (angle, (c, s)) = f.angle_cs_to(&h);
                assert_eq!(angle, want);
                assert!((c - want.cos()).abs() < 1e-12 && (s - want.sin()).abs() < 1e-12);
            }
        }
        // Both projections vanish: φ = 0 by convention.
        let odd = Frame::new(f.z, f.z, f.z);
        assert_eq!(f.double_angle_to(&odd), (1.0, 0.0));
        assert_eq!(f.rotation_angle_to(&odd), 0.0);
        assert_eq!(f.angle_cs_to(&odd), (0.0, (1.0, 0.0)));
    }

    #[test]
    fn from_z_is_orthonormal_everywhere() {
        // Includes the branch point z = −Z of the Duff et al. construction.
        for z in [
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            DVec3::new(1.0, -2.0, 3.0),
            DVec3::new(0.0, 1e-300, -1.0),
        ] {
            let f = Frame::from_z(z);
            assert!(f.is_orthonormal(1e-12), "{f:?}");
            assert!((f.z - z.normalize()).length() < 1e-12);
        }
    }

    #[test]
    fn rotation_angle_round_trip() {
        let f = Frame::from_z(DVec3::new(0.3, -0.2, 0.9));
        for phi in [0.0, 0.1, FRAC_PI_2, -2.0, PI - 1e-9] {
            let g = f.rotated(phi);
            assert!(g.is_orthonormal(1e-12));
            let got = f.rotation_angle_to(&g);
            assert!((got - phi).abs() < 1e-12, "{phi} {got}");
        }
    }

    #[test]
    fn rotation_angle_degenerate_case_uses_y() {
        // Other frame's x̂′ is along our ẑ: its ŷ′ = −x̂ means ŷ turned by +π/2 (ŷ→−x̂ is CCW).
        let f = Frame::IDENTITY;
        let g = Frame::new(DVec3::Z, -DVec3::X, -DVec3::Y);
        assert!((f.rotation_angle_to(&g) - FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn sp_frames_are_right_handed_and_share_s() {
        let n = DVec3::Z;
        let s_hat = DVec3::new(0.6, 0.0, 0.8);
        let r_hat = DVec3::new(-0.6, 0.0, 0.8); // mirror direction
        let (fi, fo) = Frame::sp_frames(s_hat, r_hat, DVec3::X);
        assert!(fi.is_orthonormal(1e-12) && fo.is_orthonormal(1e-12));
        assert!((fi.x - fo.x).length() < 1e-15);
        assert!(
            fi.x.dot(n).abs() < 1e-15,
            "s is perpendicular to the plane of incidence"
        );
        // Normal incidence: s falls back to the hint.
        let (fi, fo) = Frame::sp_frames(n, n, DVec3::X);
        assert!(
            (fi.x - DVec3::X).length() < 1e-15
                && fi.is_orthonormal(1e-12)
                && fo.is_orthonormal(1e-12)
        );
        // Outgoing p is flipped in world space at normal incidence (the handedness flip).
        assert!((fo.y + fi.y).length() < 1e-15);
    }
}
