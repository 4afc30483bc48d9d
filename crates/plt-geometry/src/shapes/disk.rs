//! `disk`: an analytic disk of radius 1 in the z = 0 plane, facing +z.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `toWorld` | transform | identity | object-to-world transform |
//! | `flipNormals` | boolean | false | the normal faces −z (object space) |
//!
//! As Mitsuba 0.6 (`disk.cpp`): uv = (r, φ / 2π) with r the local radius and φ = atan2(y, x) in
//! [0, 2π); ∂p/∂u = M(cos φ, sin φ, 0) (radial); the normal is M⁻ᵀ(0, 0, ±1), normalised;
//! `flipNormals` mirrors z in object space. Area sampling uses the concentric map.
//!
//! ```xml
//! <shape type="disk">
//!     <transform name="toWorld"><scale value="0.3"/><translate y="1"/></transform>
//!     <emitter type="area"><spectrum name="radiance" value="4"/></emitter>
//! </shape>
//! ```

use crate::ray::{gamma, Hit, Ray, SurfaceSample};
use crate::shape::{read_bool, ShapeGeometry};
use glam::{DMat4, DVec3, Mat4, Vec2, Vec3};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct Disk {
    pub to_world: Mat4,
    pub to_object: Mat4,
    pub normal: Vec3,
    pub area: f32,
    pub warnings: Vec<String>,
}

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let mut m = obj.props.transform("toWorld")?;
    if read_bool(&obj.props, "flipNormals")? {
        m *= DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0));
    }
    Disk::new(m)
        .map(ShapeGeometry::Disk)
        .map_err(|e| Error::at(&obj.location, e))
}

impl Disk {
    pub fn new(m: DMat4) -> std::result::Result<Self, String> {
        let inv = m.inverse();
        if !inv.is_finite() || m.determinant() == 0.0 {
            return Err("disk: toWorld is not invertible".into());
        }
        let normal = (inv.transpose().transform_vector3(DVec3::Z)).normalize();
        let a = m.transform_vector3(DVec3::X);
        let b = m.transform_vector3(DVec3::Y);
        Ok(Disk {
            to_world: m.as_mat4(),
            to_object: inv.as_mat4(),
            normal: normal.as_vec3(),
            area: (std::f64::consts::PI * a.cross(b).length()) as f32,
            warnings: Vec::new(),
        })
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        let c = self.to_world.transform_point3(Vec3::ZERO);
        let a = self.to_world.transform_vector3(Vec3::X);
        let b = self.to_world.transform_vector3(Vec3::Y);
        let ext = (a * a + b * b).powf(0.5);
        (c - ext, c + ext)
    }

    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let lo = self.to_object.transform_point3(o);
        let ld = self.to_object.transform_vector3(d);
        let t = -lo.z / ld.z;
        if !(t > 0.0 && t < t_max) {
            return None;
        }
        let l = lo + ld * t;
        (l.x * l.x + l.y * l.y <= 1.0).then_some(t)
    }

    fn at_local(&self, x: f32, y: f32) -> (Vec3, Vec3, Vec2, Vec3, Vec3) {
        let r = (x * x + y * y).sqrt();
        let mut phi = y.atan2(x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        // u = r, v = φ/2π
        let (dpdu, dpdv) = if r > 0.0 {
            (
                self.to_world
                    .transform_vector3(Vec3::new(x / r, y / r, 0.0)),
                self.to_world
                    .transform_vector3(Vec3::new(-y, x, 0.0) * (2.0 * PI)),
            )
        } else {
            (
                self.to_world.transform_vector3(Vec3::X),
                self.to_world.transform_vector3(Vec3::Y),
            )
        };
        let m = &self.to_world;
        let p = m.transform_point3(Vec3::new(x, y, 0.0));
        let err = gamma(6)
            * ((m.x_axis.truncate() * x).abs()
                + (m.y_axis.truncate() * y).abs()
                + m.w_axis.truncate().abs());
        (p, err, Vec2::new(r, phi / (2.0 * PI)), dpdu, dpdv)
    }

    pub fn hit(&self, ray: &Ray, t: f32) -> Hit {
        let lo = self.to_object.transform_point3(ray.o);
        let ld = self.to_object.transform_vector3(ray.d);
        let l = lo + ld * t;
        let (p, p_error, uv, dpdu, dpdv) = self.at_local(l.x, l.y);
        Hit {
            t,
            p,
            p_error,
            ng: self.normal,
            ns: self.normal,
            uv,
            dpdu,
            dpdv,
            shape: 0,
            prim: 0,
            instance: crate::ray::NO_INSTANCE,
        }
    }

    pub fn sample(&self, u: Vec2) -> SurfaceSample {
        let d = concentric_disk(u);
        let (p, p_error, uv, _, _) = self.at_local(d.x, d.y);
        SurfaceSample {
            p,
            p_error,
            n: self.normal,
            ns: self.normal,
            uv,
            pdf_area: 1.0 / self.area,
        }
    }
}

/// Shirley & Chiu's concentric square-to-disk map.
pub(crate) fn concentric_disk(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o == Vec2::ZERO {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, PI / 4.0 * (o.y / o.x))
    } else {
        (o.y, PI / 2.0 - PI / 4.0 * (o.x / o.y))
    };
    Vec2::new(r * theta.cos(), r * theta.sin())
}
