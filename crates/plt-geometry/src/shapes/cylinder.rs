//! `cylinder`: an analytic open cylinder (no end caps).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `p0` | point | (0, 0, 0) | start of the axis |
//! | `p1` | point | (0, 0, 1) | end of the axis |
//! | `radius` | float | 1 | radius |
//! | `toWorld` | transform | identity | similarity transform applied after p0/p1/radius |
//! | `flipNormals` | boolean | false | normals point inwards |
//!
//! As Mitsuba 0.6 (`cylinder.cpp`): object space is `toWorld · T(p0) · Frame(d̂) · S(r, r, |d|)` with
//! the scale then removed, `Frame` built by Mitsuba's `coordinateSystem`; uv = (φ / 2π, z / length),
//! ∂p/∂u = 2π(−y, x, 0), ∂p/∂v = (0, 0, length), normal = normalize(∂p/∂u × ∂p/∂v) (outward).
//!
//! ```xml
//! <shape type="cylinder">
//!     <point name="p0" x="0" y="0" z="0"/> <point name="p1" x="0" y="2" z="0"/>
//!     <float name="radius" value="0.3"/>
//! </shape>
//! ```

use crate::ray::{gamma, Hit, Ray, SurfaceSample};
use crate::shape::{read_bool, ShapeGeometry};
use crate::shapes::sphere::solve_quadratic;
use glam::{DMat4, DVec3, DVec4, Mat4, Vec2, Vec3};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct Cylinder {
    /// Rigid object-to-world transform; the object is the z-axis cylinder of `radius`, z ∈ [0, length].
    pub to_world: DMat4,
    pub to_object: DMat4,
    pub radius: f64,
    pub length: f64,
    pub flip_normals: bool,
    to_world_f: Mat4,
    pub warnings: Vec<String>,
}

/// Mitsuba 0.6's `coordinateSystem(a)`: returns (b, c) with (b, c, a) right-handed.
pub(crate) fn coordinate_system(a: DVec3) -> (DVec3, DVec3) {
    let c = if a.x.abs() > a.y.abs() {
        let inv = 1.0 / (a.x * a.x + a.z * a.z).sqrt();
        DVec3::new(a.z * inv, 0.0, -a.x * inv)
    } else {
        let inv = 1.0 / (a.y * a.y + a.z * a.z).sqrt();
        DVec3::new(0.0, a.z * inv, -a.y * inv)
    };
    (c.cross(a), c)
}

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let props = &obj.props;
    let radius = props.float("radius", 1.0)?;
    let p0 = props.point("p0", DVec3::ZERO)?;
    let p1 = props.point("p1", DVec3::Z)?;
    let to_world = props.transform("toWorld")?;
    let flip = read_bool(props, "flipNormals")?;
    Cylinder::new(p0, p1, radius, to_world, flip)
        .map(ShapeGeometry::Cylinder)
        .map_err(|e| Error::at(&obj.location, e))
}

impl Cylinder {
    pub fn new(
        p0: DVec3,
        p1: DVec3,
        radius: f64,
        to_world: DMat4,
        flip_normals: bool,
    ) -> std::result::Result<Self, String> {
        let d = p1 - p0;
        let len = d.length();
        if !(len.is_finite() && radius.is_finite() && len > 0.0 && radius > 0.0) {
            return Err(format!(
                "cylinder: needs p0 ≠ p1 and radius > 0 (got |p1 − p0| = {len}, radius = {radius})"
            ));
        }
        let n = d / len;
        let (s, t) = coordinate_system(n);
        let frame = DMat4::from_cols(s.extend(0.0), t.extend(0.0), n.extend(0.0), DVec4::W);
        let m = to_world
            * DMat4::from_translation(p0)
            * frame
            * DMat4::from_scale(DVec3::new(radius, radius, len));
        let r = m.transform_vector3(DVec3::X).length();
        let l = m.transform_vector3(DVec3::Z).length();
        let ry = m.transform_vector3(DVec3::Y).length();
        let mut warnings = Vec::new();
        if ((ry / r) - 1.0).abs() > 1e-3 {
            warnings.push(format!("cylinder: toWorld scales the cross-section non-uniformly ({r} vs {ry}); as Mitsuba, the x scale is used"));
        }
        let m = m * DMat4::from_scale(DVec3::new(1.0 / r, 1.0 / r, 1.0 / l));
        let inv = m.inverse();
        if !inv.is_finite() {
            return Err("cylinder: toWorld is not invertible".into());
        }
        Ok(Cylinder {
            to_world: m,
            to_object: inv,
            radius: r,
            length: l,
            flip_normals,
            to_world_f: m.as_mat4(),
            warnings,
        })
    }

    pub fn area(&self) -> f32 {
        (2.0 * std::f64::consts::PI * self.radius * self.length) as f32
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        let x1 = self
            .to_world
            .transform_vector3(DVec3::new(self.radius, 0.0, 0.0));
        let x2 = self
            .to_world
            .transform_vector3(DVec3::new(0.0, self.radius, 0.0));
        let a = self.to_world.transform_point3(DVec3::ZERO);
        let b = self
            .to_world
            .transform_point3(DVec3::new(0.0, 0.0, self.length));
        let range = (x1 * x1 + x2 * x2).powf(0.5);
        ((a.min(b) - range).as_vec3(), (a.max(b) + range).as_vec3())
    }

    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let lo = self.to_object.transform_point3(o.as_dvec3());
        let ld = self.to_object.transform_vector3(d.as_dvec3());
        let a = ld.x * ld.x + ld.y * ld.y;
        let b = 2.0 * (ld.x * lo.x + ld.y * lo.y);
        let c = lo.x * lo.x + lo.y * lo.y - self.radius * self.radius;
        let (t0, t1) = solve_quadratic(a, b, c)?;
        for t in [t0, t1] {
            let tf = t as f32;
            let z = lo.z + ld.z * t;
            if t > 0.0 && tf > 0.0 && tf < t_max && (0.0..=self.length).contains(&z) {
                return Some(tf);
            }
        }
        None
    }

    /// Geometry at a local point (projected onto the surface).
    fn at_local(&self, l: DVec3) -> (Vec3, Vec3, Vec3, Vec2, Vec3, Vec3) {
        let rxy = (l.x * l.x + l.y * l.y).sqrt();
        let l = if rxy > 0.0 {
            DVec3::new(l.x * self.radius / rxy, l.y * self.radius / rxy, l.z)
        } else {
            DVec3::new(self.radius, 0.0, l.z)
        };
        let mut phi = l.y.atan2(l.x);
        if phi < 0.0 {
            phi += 2.0 * std::f64::consts::PI;
        }
        let uv = Vec2::new(
            (phi / (2.0 * std::f64::consts::PI)) as f32,
            (l.z / self.length) as f32,
        );
        let dpdu = self
            .to_world
            .transform_vector3(DVec3::new(-l.y, l.x, 0.0) * (2.0 * std::f64::consts::PI));
        let dpdv = self
            .to_world
            .transform_vector3(DVec3::new(0.0, 0.0, self.length));
        let mut n = dpdu.cross(dpdv).normalize().as_vec3();
        if self.flip_normals {
            n = -n;
        }
        let p = self.to_world.transform_point3(l).as_vec3();
        let m = &self.to_world_f;
        let lf = l.as_vec3();
        let err = gamma(6)
            * ((m.x_axis.truncate() * lf.x).abs()
                + (m.y_axis.truncate() * lf.y).abs()
                + (m.z_axis.truncate() * lf.z).abs()
                + m.w_axis.truncate().abs());
        (p, err, n, uv, dpdu.as_vec3(), dpdv.as_vec3())
    }

    pub fn hit(&self, ray: &Ray, t: f32) -> Hit {
        let lo = self.to_object.transform_point3(ray.o.as_dvec3());
        let ld = self.to_object.transform_vector3(ray.d.as_dvec3());
        let (p, p_error, n, uv, dpdu, dpdv) = self.at_local(lo + ld * t as f64);
        Hit {
            t,
            p,
            p_error,
            ng: n,
            ns: n,
            uv,
            dpdu,
            dpdv,
            shape: 0,
            prim: 0,
            instance: crate::ray::NO_INSTANCE,
        }
    }

    /// Uniform by area: z = u.x · length, φ = 2π u.y (Mitsuba's `samplePosition`).
    pub fn sample(&self, u: Vec2) -> SurfaceSample {
        let phi = 2.0 * PI * u.y;
        let l = DVec3::new(
            (phi.cos() as f64) * self.radius,
            (phi.sin() as f64) * self.radius,
            u.x as f64 * self.length,
        );
        let (p, p_error, n, uv, _, _) = self.at_local(l);
        SurfaceSample {
            p,
            p_error,
            n,
            ns: n,
            uv,
            pdf_area: 1.0 / self.area(),
        }
    }
}
