//! Rays, surface hits, area samples and robust ray spawning.
//!
//! Spawned rays start at the hit point offset along the geometric normal by the point's
//! floating-point error bound (pbrt-v4, §6.8.6, "Robust Spawned Ray Origins"): each hit carries
//! `p_error`, a conservative per-axis bound on |p_computed − p_exact| derived from how `p` was
//! computed (barycentric interpolation for triangles, reprojection for analytic shapes). Offsetting
//! by `dot(|n|, p_error)` along `n` moves the origin outside the error box, so the spawned ray cannot
//! re-hit the surface it leaves; rounding the result away from the surface keeps that true after the
//! addition itself is rounded. This is tighter than a scene-scaled epsilon (no light leaks at contact
//! points) and never fails at large coordinates (the bound scales with |p|).

use glam::{Vec2, Vec3};

/// A ray `o + t d`, `t ∈ (0, t_max)`. `d` need not be normalised: `t` is in units of `|d|`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    pub o: Vec3,
    pub d: Vec3,
    pub t_max: f32,
}

impl Ray {
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray {
            o,
            d,
            t_max: f32::INFINITY,
        }
    }
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + self.d * t
    }
}

/// A surface intersection.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Ray parameter of the hit, in units of the ray's `|d|`.
    pub t: f32,
    pub p: Vec3,
    /// Conservative per-axis bound of the absolute floating-point error in `p`.
    pub p_error: Vec3,
    /// Unit geometric normal. Its orientation is the shape's: outward for spheres, cubes, cylinders;
    /// +z of the local frame for rectangles and disks; the winding for meshes without vertex
    /// normals, the vertex normals' side for meshes with them; all reversed by `flipNormals`.
    pub ng: Vec3,
    /// Unit shading normal (interpolated vertex normals; `ng` where there are none), in the same
    /// hemisphere as `ng`.
    pub ns: Vec3,
    /// Texture coordinates: the shape's parameterisation; interpolated vertex uvs for meshes, (0, 0)
    /// for meshes without uvs (as Mitsuba 0.6).
    pub uv: Vec2,
    /// ∂p/∂u (not normalised; an arbitrary tangent when the parameterisation is degenerate).
    pub dpdu: Vec3,
    /// ∂p/∂v (not normalised; `ng × dpdu` when the parameterisation is degenerate, as Mitsuba's
    /// `coordinateSystem`).
    pub dpdv: Vec3,
    /// Index of the shape in the `Vec` given to [`crate::Geometry::build`].
    pub shape: u32,
    /// Triangle index within a mesh; 0 for analytic shapes.
    pub prim: u32,
    /// The instance the hit came through ([`NO_INSTANCE`] for a shape placed in the world): with
    /// it, `p` maps back into the group space the shape's data is in.
    pub instance: u32,
}

/// [`Hit::instance`] of a shape that is not instanced.
pub const NO_INSTANCE: u32 = u32::MAX;

impl Hit {
    /// A ray leaving the surface in direction `d`, its origin offset to the side `d` points to.
    pub fn spawn_ray(&self, d: Vec3) -> Ray {
        Ray {
            o: offset_ray_origin(self.p, self.p_error, self.ng, d),
            d,
            t_max: f32::INFINITY,
        }
    }

    /// A shadow ray towards `target`: `d = target − o` and `t_max = 1 − SHADOW_EPSILON`, so that a
    /// surface at `target` itself (a light sample) does not occlude.
    pub fn spawn_ray_to(&self, target: Vec3) -> Ray {
        spawn_ray_to(self.p, self.p_error, self.ng, target)
    }
}

/// Shortening of shadow rays towards a target point, as a fraction of the distance (pbrt's value).
pub const SHADOW_EPSILON: f32 = 1e-4;

/// Shadow ray from a surface point (with its error bound and normal) towards `target`.
#[inline]
pub fn spawn_ray_to(p: Vec3, p_error: Vec3, n: Vec3, target: Vec3) -> Ray {
    shadow_ray(offset_ray_origin(p, p_error, n, target - p), target)
}

/// The shadow ray of [`spawn_ray_to`] from its (offset) origin `o` to `target`.
#[inline]
pub fn shadow_ray(o: Vec3, target: Vec3) -> Ray {
    Ray {
        o,
        d: target - o,
        t_max: 1.0 - SHADOW_EPSILON,
    }
}

/// Whether [`offset_ray_origin`] moves the point to the back of `n` for direction `w`: the only
/// way its result depends on `w`, so that an origin offset for one direction serves every
/// direction on the same side (bdpt's connections from a vertex its walk left).
#[inline]
pub fn offset_is_below(n: Vec3, w: Vec3) -> bool {
    w.dot(n) < 0.0
}

/// pbrt-v4's `OffsetRayOrigin`: moves `p` out of its error box along `n`, to the side of `w`.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    #[cfg(target_arch = "x86_64")]
    {
        crate::float_step::offset_sse2(p, p_error, n, w)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let d = n.abs().dot(p_error);
        let mut offset = n * d;
        if offset_is_below(n, w) {
            offset = -offset;
        }
        crate::float_step::step_away(p + offset, offset)
    }
}

/// A point sampled on a shape's surface, uniformly by area.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceSample {
    pub p: Vec3,
    pub p_error: Vec3,
    /// Geometric normal, oriented as [`Hit::ng`] would be there.
    pub n: Vec3,
    /// Shading normal, as [`Hit::ns`] would be there.
    pub ns: Vec3,
    /// Texture coordinates: the shape's parameterisation; interpolated vertex uvs for meshes, (0, 0)
    /// for meshes without uvs (as Mitsuba 0.6).
    pub uv: Vec2,
    /// Density with respect to surface area: `1 / area` of the shape.
    pub pdf_area: f32,
}

/// pbrt's γ(n) = nε / (1 − nε) with ε = 2⁻²⁴, the bound on the relative error of n chained
/// floating-point operations.
#[inline]
pub fn gamma(n: i32) -> f32 {
    let e = f32::EPSILON * 0.5;
    (n as f32 * e) / (1.0 - n as f32 * e)
}

#[inline]
pub fn next_float_up(v: f32) -> f32 {
    if v.is_infinite() && v > 0.0 {
        return v;
    }
    let v = if v == -0.0 { 0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v >= 0.0 { bits + 1 } else { bits - 1 };
    f32::from_bits(bits)
}

#[inline]
pub fn next_float_down(v: f32) -> f32 {
    if v.is_infinite() && v < 0.0 {
        return v;
    }
    let v = if v == 0.0 { -0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v > 0.0 { bits - 1 } else { bits + 1 };
    f32::from_bits(bits)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_float_moves_by_one_ulp() {
        for v in [0.0f32, -0.0, 1.0, -1.0, 1e-30, 3.5e7] {
            assert!(next_float_up(v) > v);
            assert!(next_float_down(v) < v);
        }
        assert_eq!(next_float_up(1.0), 1.0 + f32::EPSILON);
    }

    #[test]
    fn offset_origin_leaves_the_error_box_on_the_side_of_w() {
        let p = Vec3::new(1000.0, 2.0, -3.0);
        let err = Vec3::splat(1e-3);
        let n = Vec3::Z;
        let up = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, 1.0));
        let down = offset_ray_origin(p, err, n, Vec3::new(0.3, 0.0, -1.0));
        assert!(up.z > p.z + 1e-3 - 1e-7 && down.z < p.z - 1e-3 + 1e-7);
        assert_eq!(up.x, p.x);
    }
}
