//! [`Frame`]: an orthonormal basis (the local shading frame of BSDFs and emitters).
//!
//! In the local frame the normal is `+z`; `cos θ = w.z`. BSDFs work only in this frame.

use glam::Vec3;

/// An orthonormal basis `(s, t, n)`; `to_local` and `to_world` are inverse rotations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    pub s: Vec3,
    pub t: Vec3,
    pub n: Vec3,
}

impl Frame {
    /// A frame around the unit normal `n`, with a tangent chosen without branches on `n`'s
    /// orientation (Duff et al. 2017, "Building an orthonormal basis, revisited").
    pub fn from_normal(n: Vec3) -> Self {
        let sign = 1.0f32.copysign(n.z);
        let a = -1.0 / (sign + n.z);
        let b = n.x * n.y * a;
        let s = Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        let t = Vec3::new(b, sign + n.y * n.y * a, -n.y);
        Frame { s, t, n }
    }

    /// A frame around the unit normal `n` whose `s` axis follows the tangent `dpdu` projected
    /// onto the tangent plane (Gram–Schmidt); falls back to [`Frame::from_normal`] when `dpdu`
    /// is (nearly) parallel to `n` or not finite.
    pub fn from_normal_tangent(n: Vec3, dpdu: Vec3) -> Self {
        let s = dpdu - n * n.dot(dpdu);
        let len2 = s.length_squared();
        if len2 <= 1e-12 || !len2.is_finite() {
            return Frame::from_normal(n);
        }
        let s = s / len2.sqrt();
        Frame {
            s,
            t: n.cross(s),
            n,
        }
    }

    /// World → local coordinates.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// Local → world coordinates.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        self.s * v.x + self.t * v.y + self.n * v.z
    }

    /// The same frame as plt-beam's `f64` frame — the one stated relation between the two: x̂ = `s`
    /// (the normalised ∂p/∂u of [`Frame::from_normal_tangent`]), ẑ = `n`, ŷ = ẑ × x̂ (= `t`),
    /// re-orthonormalised in `f64` (Gram–Schmidt of `s` against `n`) so plt-beam's rotation angles are
    /// exact to f64 rounding.
    #[inline]
    pub fn to_beam(&self) -> plt_beam::Frame {
        let z = self.n.as_dvec3().normalize_or(glam::DVec3::Z);
        plt_beam::Frame::from_z_x(z, self.s.as_dvec3())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_orthonormal_and_invertible() {
        let normals = [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.5, 0.8).normalize(),
            Vec3::new(1e-8, 0.0, -1.0).normalize(),
        ];
        for n in normals {
            for f in [
                Frame::from_normal(n),
                Frame::from_normal_tangent(n, Vec3::new(1.0, 2.0, 0.5)),
            ] {
                // f32 orthonormality: errors of a few ulp of 1.
                assert!((f.s.length() - 1.0).abs() < 1e-5, "{f:?}");
                assert!((f.t.length() - 1.0).abs() < 1e-5, "{f:?}");
                assert!(
                    f.s.dot(f.t).abs() < 1e-5
                        && f.s.dot(f.n).abs() < 1e-5
                        && f.t.dot(f.n).abs() < 1e-5
                );
                // right-handed: s × t = n
                assert!((f.s.cross(f.t) - f.n).length() < 1e-5, "{f:?}");
                let v = Vec3::new(0.2, -0.7, 0.4);
                assert!((f.to_world(f.to_local(v)) - v).length() < 1e-5);
                assert!((f.to_local(n) - Vec3::Z).length() < 1e-5);
            }
        }
    }
}
