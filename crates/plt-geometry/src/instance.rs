//! Instancing (Mitsuba 0.6's `shapegroup` and `instance`): a group's shapes get one BVH of their
//! own, in the group's space; an instance places the group in the world by its `toWorld`
//! transform and appears in the top-level BVH as one primitive bounded by the transformed group
//! box. A ray reaching an instance is carried into group space (`o' = M⁻¹o`, `d' = M⁻¹d`, not
//! renormalised, so the ray parameter `t` is the same in both spaces) and the hit is carried back.
//!
//! ```xml
//! <shape type="shapegroup" id="tree">
//!     <shape type="ply"><string name="filename" value="tree.ply"/><ref id="bark"/></shape>
//! </shape>
//! <shape type="instance">
//!     <ref id="tree"/>
//!     <transform name="toWorld"><translate x="3"/></transform>
//! </shape>
//! ```
//!
//! As in Mitsuba 0.6 the shapes of a group keep their own BSDFs (an instance has none of its own),
//! may not be emitters, and groups do not nest; the renderer enforces these rules at load time.

use crate::ray::{gamma, Hit, Ray};
use glam::{Affine3A, Mat3, Vec3};

/// The `type`s of the instancing plugins (they are no geometry of their own).
pub const INSTANCING_TYPES: &[&str] = &["shapegroup", "instance"];

/// One placement of a group.
#[derive(Clone, Copy, Debug)]
pub struct Instance {
    /// Index into the groups given to [`crate::Geometry::build_instanced`].
    pub group: u32,
    pub to_world: Affine3A,
    to_local: Affine3A,
    /// Inverse transpose of the linear part: carries normals.
    normal_matrix: Mat3,
}

impl Instance {
    /// `None` when `to_world` is singular or not finite (the caller reports it).
    pub fn new(group: u32, to_world: Affine3A) -> Option<Instance> {
        let det = to_world.matrix3.determinant();
        if !(det.is_finite() && det != 0.0 && to_world.translation.is_finite()) {
            return None;
        }
        let to_local = to_world.inverse();
        Some(Instance {
            group,
            to_world,
            to_local,
            normal_matrix: Mat3::from(to_world.matrix3).inverse().transpose(),
        })
    }

    /// `ray` in group space, up to `t_max`.
    #[inline]
    pub fn to_local_ray(&self, ray: &Ray, t_max: f32) -> Ray {
        Ray {
            o: self.to_local.transform_point3(ray.o),
            d: self.to_local.transform_vector3(ray.d),
            t_max,
        }
    }

    /// A world point in group space.
    #[inline]
    pub fn to_local_point(&self, p: Vec3) -> Vec3 {
        self.to_local.transform_point3(p)
    }

    /// World bounds of a group-space box.
    pub fn world_bounds(&self, lo: Vec3, hi: Vec3) -> (Vec3, Vec3) {
        let mut out = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
        for k in 0..8 {
            let c = Vec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            let w = self.to_world.transform_point3(c);
            out = (out.0.min(w), out.1.max(w));
        }
        // the corners carry the rounding of one transform
        let pad = gamma(3) * out.0.abs().max(out.1.abs());
        (out.0 - pad, out.1 + pad)
    }

    /// A group-space hit carried into the world: point and tangents by the transform, normals by
    /// its inverse transpose; the error bound grows by the transform's rounding (pbrt-v4 §6.8.4).
    pub fn hit_to_world(&self, h: Hit) -> Hit {
        let m = Mat3::from(self.to_world.matrix3);
        let abs = Mat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        let t = Vec3::from(self.to_world.translation);
        let p = self.to_world.transform_point3(h.p);
        let p_error = abs * h.p_error * (1.0 + gamma(3)) + gamma(3) * (abs * h.p.abs() + t.abs());
        let ng = (self.normal_matrix * h.ng).normalize();
        let ns = (self.normal_matrix * h.ns).normalize();
        Hit {
            p,
            p_error,
            ng,
            ns,
            dpdu: m * h.dpdu,
            dpdv: m * h.dpdv,
            ..h
        }
    }
}
