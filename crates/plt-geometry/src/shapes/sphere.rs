//! `sphere`: an analytic sphere.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `center` | point | (0, 0, 0) | centre (before `toWorld`; see below) |
//! | `radius` | float | 1 | radius |
//! | `toWorld` | transform | identity | similarity transform (no non-uniform scale) |
//! | `flipNormals` | boolean | false | normals point inwards |
//!
//! As Mitsuba 0.6 (`sphere.cpp`): with `toWorld = M`, the world radius is `radius · |M(1,0,0)|` and
//! the world centre is `M(center / |M(1,0,0)|)` — the scale of `M` is removed before `center` is
//! applied. uv: `u = φ / 2π` (φ = atan2(y, x) in the sphere's own frame, in [0, 2π)), `v = θ / π`
//! (θ from +z). Intersection in double precision; the hit point is re-projected onto the sphere.
//!
//! ```xml
//! <shape type="sphere">
//!     <point name="center" x="0" y="1" z="0"/>
//!     <float name="radius" value="0.5"/>
//!     <bsdf type="diffuse"/>
//! </shape>
//! ```

use crate::ray::{gamma, Hit, Ray, SurfaceSample};
use crate::shape::{read_bool, ShapeGeometry};
use glam::{DMat3, DVec3, Mat3, Vec2, Vec3};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
    /// Rotation from the sphere's frame to world (scale removed), for uv and dpdu.
    pub frame: Mat3,
    pub flip_normals: bool,
    pub warnings: Vec<String>,
}

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let props = &obj.props;
    let center = props.point("center", DVec3::ZERO)?;
    let mut radius = props.float("radius", 1.0)?;
    let mut warnings = Vec::new();
    let (c, frame) = match props.transform_opt("toWorld")? {
        None => (center, DMat3::IDENTITY),
        Some(m) => {
            let m3 = DMat3::from_mat4(m);
            let s = (m3 * DVec3::X).length();
            if s <= 0.0 || !s.is_finite() {
                return Err(Error::at(
                    &obj.location,
                    "sphere: toWorld has no scale along x",
                ));
            }
            let (sy, sz) = ((m3 * DVec3::Y).length(), (m3 * DVec3::Z).length());
            if ((sy / s) - 1.0).abs() > 1e-3 || ((sz / s) - 1.0).abs() > 1e-3 {
                warnings.push(format!(
                    "{}: sphere: toWorld scales non-uniformly ({s}, {sy}, {sz}); as Mitsuba, only the x scale is used",
                    obj.location
                ));
            }
            radius *= s;
            (m.transform_point3(center / s), m3 / s)
        }
    };
    if !(radius.is_finite() && radius > 0.0 && c.is_finite()) {
        return Err(Error::at(
            &obj.location,
            format!("sphere: invalid radius {radius} or center {c}"),
        ));
    }
    let flip_normals = read_bool(props, "flipNormals")?;
    Ok(ShapeGeometry::Sphere(Sphere {
        center: c.as_vec3(),
        radius: radius as f32,
        frame: frame.as_mat3(),
        flip_normals,
        warnings,
    }))
}

impl Sphere {
    pub fn new(center: Vec3, radius: f32) -> Self {
        Sphere {
            center,
            radius,
            frame: Mat3::IDENTITY,
            flip_normals: false,
            warnings: Vec::new(),
        }
    }

    pub fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }

    pub fn bounds(&self) -> (Vec3, Vec3) {
        (
            self.center - Vec3::splat(self.radius),
            self.center + Vec3::splat(self.radius),
        )
    }

    /// The nearest root in (0, t_max), computed in double precision (Mitsuba's choice, which keeps
    /// huge spheres used as planes usable).
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
        let oc = o.as_dvec3() - self.center.as_dvec3();
        let d = d.as_dvec3();
        let a = d.length_squared();
        let b = 2.0 * oc.dot(d);
        let r = self.radius as f64;
        let c = oc.length_squared() - r * r;
        let (t0, t1) = solve_quadratic(a, b, c)?;
        for t in [t0, t1] {
            let tf = t as f32;
            if t > 0.0 && tf > 0.0 && tf < t_max {
                return Some(tf);
            }
        }
        None
    }

    fn local_geometry(&self, p: Vec3) -> (Vec3, Vec2, Vec3, Vec3) {
        let n = (p - self.center).normalize();
        let local = self.frame.transpose() * n;
        let theta = local.z.clamp(-1.0, 1.0).acos();
        let mut phi = local.y.atan2(local.x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
        let uv = Vec2::new(phi / (2.0 * PI), theta / PI);
        let mut dpdu = self.frame * (Vec3::new(-local.y, local.x, 0.0) * (2.0 * PI * self.radius));
        // v = θ/π: ∂p/∂v = π r (cos θ cos φ, cos θ sin φ, −sin θ)
        let rxy = (local.x * local.x + local.y * local.y).sqrt();
        let (cp, sp) = if rxy > 0.0 {
            (local.x / rxy, local.y / rxy)
        } else {
            (1.0, 0.0)
        };
        let mut dpdv =
            self.frame * (Vec3::new(local.z * cp, local.z * sp, -rxy) * (PI * self.radius));
        if dpdu.length_squared() == 0.0 {
            dpdu = n.any_orthonormal_vector();
            dpdv = n.cross(dpdu);
        }
        (n, uv, dpdu, dpdv)
    }

    pub fn hit(&self, ray: &Ray, t: f32) -> Hit {
        let p0 = ray.at(t);
        let dir = (p0.as_dvec3() - self.center.as_dvec3()).normalize();
        let p = (self.center.as_dvec3() + dir * self.radius as f64).as_vec3();
        let (n, uv, dpdu, dpdv) = self.local_geometry(p);
        let n = if self.flip_normals { -n } else { n };
        // Re-projection leaves ≈ 1 ulp of |p| plus the rounding of the centre addition.
        let p_error = gamma(5) * (p.abs() + self.center.abs());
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

    /// Uniform by area (Mitsuba's `squareToUniformSphere`).
    pub fn sample(&self, u: Vec2) -> SurfaceSample {
        let z = 1.0 - 2.0 * u.x;
        let r = (1.0 - z * z).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        let v = self.frame * Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let p = self.center + v * self.radius;
        let (n, uv, _, _) = self.local_geometry(p);
        let n = if self.flip_normals { -n } else { n };
        SurfaceSample {
            p,
            p_error: gamma(5) * (p.abs() + self.center.abs()),
            n,
            ns: n,
            uv,
            pdf_area: 1.0 / self.area(),
        }
    }
}

impl Sphere {
    /// Sine² of the half-angle of the cone the sphere subtends from `p`; `None` when `p` is inside
    /// (or on) the sphere, where only area sampling applies.
    fn sin2_theta_max(&self, p: Vec3) -> Option<f32> {
        let d2 = (self.center - p).length_squared();
        let r2 = self.radius * self.radius;
        (d2 > r2 * 1.0001).then(|| r2 / d2)
    }

    /// Samples the cone of directions the sphere subtends from `p` uniformly (Shirley et al. 1996,
    /// as Mitsuba's sphere emitter; the point computed as in pbrt-v4's `Sphere::Sample`, with its
    /// small-angle branch). Returns the visible point and the density per unit **solid angle** at
    /// `p`; `None` when `p` is inside the sphere (use [`Sphere::sample`] then).
    pub fn sample_cone(&self, p: Vec3, u: Vec2) -> Option<(SurfaceSample, f32)> {
        let sin2_max = self.sin2_theta_max(p)?;
        let sin_max = sin2_max.sqrt();
        let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
        let mut one_minus_cos_max = 1.0 - cos_max;
        let mut cos_theta = (cos_max - 1.0) * u.x + 1.0;
        let mut sin2_theta = 1.0 - cos_theta * cos_theta;
        if sin2_max < 0.000_685_23 {
            // Small cones: 1 − cos underflows; use its series.
            sin2_theta = sin2_max * u.x;
            cos_theta = (1.0 - sin2_theta).sqrt();
            one_minus_cos_max = sin2_max / 2.0;
        }
        // Angle α at the centre between −w_c and the sampled point.
        let cos_alpha =
            sin2_theta / sin_max + cos_theta * (1.0 - sin2_theta / sin2_max).max(0.0).sqrt();
        let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        let wc = (self.center - p).normalize();
        let (t1, t2) = wc.any_orthonormal_pair();
        let n = -(t1 * (sin_alpha * phi.cos()) + t2 * (sin_alpha * phi.sin()) + wc * cos_alpha);
        let pt = self.center + n * self.radius;
        let (_, uv, _, _) = self.local_geometry(pt);
        let n = if self.flip_normals { -n } else { n };
        let sample = SurfaceSample {
            p: pt,
            p_error: gamma(5) * (pt.abs() + self.center.abs()),
            n,
            ns: n,
            uv,
            pdf_area: 1.0 / self.area(),
        };
        Some((sample, 1.0 / (2.0 * PI * one_minus_cos_max)))
    }

    /// The solid-angle density of [`Sphere::sample_cone`] at `p` for any direction inside the cone;
    /// `None` when `p` is inside the sphere.
    pub fn cone_pdf(&self, p: Vec3) -> Option<f32> {
        let sin2_max = self.sin2_theta_max(p)?;
        let one_minus_cos_max = if sin2_max < 0.000_685_23 {
            sin2_max / 2.0
        } else {
            1.0 - (1.0 - sin2_max).max(0.0).sqrt()
        };
        Some(1.0 / (2.0 * PI * one_minus_cos_max))
    }
}

/// Real roots of a t² + b t + c, ordered, with the cancellation-free formula.
pub(crate) fn solve_quadratic(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        if b == 0.0 {
            return None;
        }
        let t = -c / b;
        return Some((t, t));
    }
    let disc = b * b - 4.0 * a * c;
    if disc.is_nan() || disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let q = if b < 0.0 {
        -0.5 * (b - s)
    } else {
        -0.5 * (b + s)
    };
    let (mut t0, mut t1) = (q / a, c / q);
    if q == 0.0 {
        t0 = 0.0;
        t1 = 0.0;
    }
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    Some((t0, t1))
}
