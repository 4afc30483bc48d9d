//! The position and normals of a mesh triangle at barycentrics: the parts of
//! [`Geometry::triangle_hit`] that a point on an area light needs.
//!
//! Area lights sample a point per connection (bdpt's s = 1 strategies, next-event estimation)
//! and keep only its position, error bound and geometric normal; the full hit record also
//! interpolates uvs and builds the tangents, most of its cost. [`Geometry::triangle_point`]
//! skips those. Both go through the functions here, so its values are bit for bit the hit
//! record's (the tests check it).

use crate::ray::gamma;
use crate::{Geometry, ShapeGeometry, TriangleMesh};
use glam::Vec3;

/// A point of a mesh triangle: [`Geometry::triangle_hit`]'s `p`, `p_error` and `ng`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrianglePoint {
    pub p: Vec3,
    pub p_error: Vec3,
    /// Geometric normal, on the side of the shading normal (as [`crate::Hit::ng`]).
    pub ng: Vec3,
}

/// The position at barycentrics `b` of the triangle with vertices `v`, its error bound, the
/// edges `v1 − v0`, `v2 − v0` and the face normal (from the winding, not yet oriented).
#[inline(always)]
pub(crate) fn position(v: [Vec3; 3], b: [f32; 3]) -> (Vec3, Vec3, [Vec3; 2], Vec3) {
    let [p0, p1, p2] = v;
    let p = p0 * b[0] + p1 * b[1] + p2 * b[2];
    // pbrt-v4 (6.30): interpolation from barycentrics is exact to γ(7) Σ|bᵢ pᵢ|.
    let p_error = gamma(7) * ((p0 * b[0]).abs() + (p1 * b[1]).abs() + (p2 * b[2]).abs());
    let (e1, e2) = (p1 - p0, p2 - p0);
    (p, p_error, [e1, e2], e1.cross(e2).normalize())
}

/// The shading normal at `b` of triangle `idx` of `m` and the face normal `ng` turned to its side
/// (pbrt-v4); `ng` for both without vertex normals (or where they interpolate to zero).
#[inline(always)]
pub(crate) fn orient(m: &TriangleMesh, idx: [u32; 3], b: [f32; 3], ng: Vec3) -> (Vec3, Vec3) {
    let Some(ns) = &m.normals else {
        return (ng, ng);
    };
    let [n0, n1, n2] = idx.map(|i| ns[i as usize]);
    let n = (n0 * b[0] + n1 * b[1] + n2 * b[2]).normalize_or_zero();
    if n == Vec3::ZERO {
        (ng, ng)
    } else if n.dot(ng) < 0.0 {
        (n, -ng)
    } else {
        (n, ng)
    }
}

impl Geometry {
    /// [`Geometry::triangle_hit`]'s position, error bound and geometric normal at barycentrics
    /// `b` of triangle `tri` of mesh shape `shape`, without its uvs and tangents.
    pub fn triangle_point(&self, shape: u32, tri: u32, b: [f32; 3]) -> TrianglePoint {
        let ShapeGeometry::Mesh(m) = self.shape(shape as usize) else {
            unreachable!("triangle primitive of a non-mesh shape")
        };
        let (p, p_error, _, ng) = position(m.vertices(tri as usize), b);
        let (_, ng) = orient(m, m.indices[tri as usize], b, ng);
        TrianglePoint { p, p_error, ng }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bits(v: Vec3) -> [u32; 3] {
        v.to_array().map(f32::to_bits)
    }

    /// A fan of skewed triangles away from the origin (so that `p_error` is not trivially zero),
    /// with or without vertex normals (some of them against the winding) and uvs.
    fn mesh(normals: bool, uvs: bool) -> Geometry {
        let positions = vec![
            Vec3::new(1.5, -0.2, 3.0),
            Vec3::new(4.0, 0.3, 2.5),
            Vec3::new(2.2, 3.1, 3.4),
            Vec3::new(-1.0, 2.0, 2.0),
            Vec3::new(0.7, 0.9, 5.0),
        ];
        let n = |x: f32, y: f32, z: f32| Vec3::new(x, y, z).normalize();
        let m = TriangleMesh {
            name: "fan".into(),
            normals: normals.then(|| {
                vec![
                    n(0.1, 0.2, 1.0),
                    n(-0.3, 0.1, 1.0),
                    n(0.2, -0.4, -1.0),
                    n(0.0, 0.3, 1.0),
                    n(0.5, 0.5, 1.0),
                ]
            }),
            uvs: uvs.then(|| {
                positions
                    .iter()
                    .map(|p| glam::Vec2::new(p.x * 0.3, p.y * 0.7 + p.z))
                    .collect()
            }),
            positions,
            colors: None,
            indices: vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [1, 4, 2]],
            warnings: Vec::new(),
        };
        Geometry::build(vec![ShapeGeometry::Mesh(m)])
    }

    /// The point equals the full hit record's position, error bound and normal bit for bit, with
    /// and without vertex normals and uvs, at corners, edges and inside.
    #[test]
    fn triangle_point_equals_triangle_hit_bit_for_bit() {
        let bs = [
            [1.0, 0.0, 0.0],
            [0.0, 0.5, 0.5],
            [0.2, 0.3, 0.5],
            [0.7, 0.1, 0.2],
            [1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0],
        ];
        let mut flipped = 0;
        for (normals, uvs) in [(false, false), (true, false), (false, true), (true, true)] {
            let g = mesh(normals, uvs);
            for tri in 0..4 {
                for b in bs {
                    let h = g.triangle_hit(0, tri, b, 0.0);
                    let q = g.triangle_point(0, tri, b);
                    assert_eq!(bits(q.p), bits(h.p), "tri {tri} b {b:?}");
                    assert_eq!(bits(q.p_error), bits(h.p_error), "tri {tri} b {b:?}");
                    assert_eq!(bits(q.ng), bits(h.ng), "tri {tri} b {b:?}");
                    assert!(q.p_error.max_element() > 0.0);
                    let ShapeGeometry::Mesh(m) = g.shape(0) else {
                        unreachable!()
                    };
                    let [v0, v1, v2] = m.vertices(tri as usize);
                    flipped += (q.ng.dot((v1 - v0).cross(v2 - v0)) < 0.0) as usize;
                }
            }
        }
        // the vertex normals against the winding turned some geometric normals over
        assert!(flipped > 0);
    }
}
