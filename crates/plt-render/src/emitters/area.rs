//! `area`: a diffuse area light attached to the shape it is nested in (Mitsuba 0.6's
//! `AreaLight`): constant radiance `L` leaving the side the shape's normal points to.
//!
//! Next-event estimation samples the shape uniformly by area (for meshes: a triangle ∝ its
//! area with `u.x`, reused for the point in it), so `pdf = d² / (A |cos θₗ|)` per solid angle;
//! spheres seen from outside are sampled uniformly in the cone they subtend (as Mitsuba 0.6's
//! `Sphere::sampleDirect`), `pdf = 1 / (2π (1 − cos θ_max))`. Power `π A L̄`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `radiance` | spectrum | D65 × 1 | emitted radiance, W·m⁻²·sr⁻¹·nm⁻¹ |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `A`, `Omega` | float | 1e−6 m², 1e−6 sr | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <shape type="rectangle">
//!     <emitter type="area">
//!         <rgb name="radiance" value="17, 12, 4"/>
//!     </emitter>
//! </shape>
//! ```

use super::source::Source;
use super::{
    emission_param, sampling_weight, spectrum_mean, EmissionSample, Emitter, EmitterBuildContext,
    LightSample,
};
use glam::{Vec2, Vec3};
use plt_geometry::{offset_ray_origin, Geometry, Hit, Ray, ShapeGeometry};
use plt_materials::sampling::{square_to_cosine_hemisphere, Distribution1D};
use plt_materials::{BuildCache, Frame};
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};
use std::f32::consts::{FRAC_1_PI, PI};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct AreaLight {
    pub shape: u32,
    pub radiance: Spectrum,
    /// Surface area of the shape.
    pub area: f32,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
    /// For meshes: triangle selection ∝ area.
    triangles: Option<Arc<Distribution1D>>,
    /// For spheres: centre, radius and whether the normals point inwards (cone sampling).
    sphere: Option<(Vec3, f32, bool)>,
}

/// `1 − cos θ_max` of the cone subtended by a sphere of radius `r` at distance² `d2 > r²`, exact
/// also for tiny cones (pbrt-v4's Taylor branch below sin² θ_max ≈ 6.9e-4).
#[inline]
fn one_minus_cos_max(r: f32, d2: f32) -> f32 {
    let sin2 = (r * r / d2).min(1.0);
    if sin2 < 0.000_685_23 {
        0.5 * sin2
    } else {
        1.0 - (1.0 - sin2).max(0.0).sqrt()
    }
}

/// A point on the light: position, its error bound, geometric normal.
struct SurfacePoint {
    p: Vec3,
    p_error: Vec3,
    n: Vec3,
}

impl AreaLight {
    /// An area light on shape `shape` of `geom`.
    pub fn new(geom: &Geometry, shape: u32, radiance: Spectrum, sampling_weight: f32) -> AreaLight {
        let area = geom.shape_area(shape as usize);
        let triangles = match geom.shape(shape as usize) {
            ShapeGeometry::Mesh(m) => {
                let w: Vec<f32> = (0..m.num_triangles()).map(|t| m.triangle_area(t)).collect();
                Some(Arc::new(Distribution1D::new(&w)))
            }
            _ => None,
        };
        let sphere = match geom.shape(shape as usize) {
            ShapeGeometry::Sphere(sp) => Some((sp.center, sp.radius, sp.flip_normals)),
            _ => None,
        };
        let power = PI * area * spectrum_mean(&radiance);
        AreaLight {
            shape,
            radiance,
            area,
            power,
            sampling_weight,
            triangles,
            sphere,
            source: Source::LOCAL_DEFAULT,
        }
    }

    /// The sphere's centre, radius, inward normals and distance² when `ref_p` is clearly
    /// outside it (cone sampling applies).
    #[inline]
    fn cone_of(&self, ref_p: Vec3) -> Option<(Vec3, f32, bool, f32)> {
        let (c, r, flip) = self.sphere?;
        let d2 = (c - ref_p).length_squared();
        (d2 > r * r * 1.0001).then_some((c, r, flip, d2))
    }

    /// Cone sampling of a sphere light seen from outside.
    fn sample_cone<const N: usize>(
        &self,
        ref_p: Vec3,
        (c, r, flip, d2): (Vec3, f32, bool, f32),
        u: Vec2,
        radiance: impl FnOnce() -> SampledSpectrum<N>,
    ) -> Option<LightSample<N>> {
        if flip {
            return None; // normals point inwards: nothing leaves towards an outside point
        }
        let dc = d2.sqrt();
        let omc = one_minus_cos_max(r, d2);
        // 1 − cos θ = u·m with m = 1 − cos θ_max; sin²θ = u·m (2 − u·m), without cancellation
        let um = u.y * omc;
        let cos_t = 1.0 - um;
        let sin_t = (um * (2.0 - um)).max(0.0).sqrt().min(1.0);
        let phi = 2.0 * PI * u.x;
        let axis = (c - ref_p) / dc;
        let local = Vec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t);
        let wi = Frame::from_normal(axis).to_world(local);
        // nearest intersection with the sphere along wi
        let disc = (r * r - d2 * sin_t * sin_t).max(0.0);
        let t = dc * cos_t - disc.sqrt();
        let n = (ref_p + wi * t - c).normalize_or_zero();
        let pdf = 1.0 / (2.0 * PI * omc);
        if !(-n.dot(wi) > 0.0 && pdf.is_finite() && t > 0.0) {
            return None;
        }
        Some(LightSample {
            wi,
            dist: t,
            n,
            li: radiance(),
            pdf,
            delta: false,
        })
    }

    /// A point uniformly distributed by area (density `1 / area`).
    fn sample_point(&self, geom: &Geometry, u: Vec2) -> Option<SurfacePoint> {
        if !(self.area > 0.0) {
            return None;
        }
        match &self.triangles {
            Some(d) => {
                let (tri, pmf, ux) = d.sample_discrete(u.x);
                if pmf <= 0.0 {
                    return None;
                }
                // Uniform barycentrics (Heitz 2019 variant, as plt-geometry's sample_shape).
                let (b0, b1) = if ux < u.y {
                    let b0 = ux / 2.0;
                    (b0, u.y - b0)
                } else {
                    let b1 = u.y / 2.0;
                    (ux - b1, b1)
                };
                // The position and normal only: the full hit record's uvs and tangents are
                // most of its cost, and a light point is sampled per connection.
                let q = geom.triangle_point(self.shape, tri as u32, [b0, b1, 1.0 - b0 - b1]);
                Some(SurfacePoint {
                    p: q.p,
                    p_error: q.p_error,
                    n: q.ng,
                })
            }
            None => {
                let s = geom.sample_shape(self.shape as usize, u, 0.0);
                (s.pdf_area > 0.0).then_some(SurfacePoint {
                    p: s.p,
                    p_error: s.p_error,
                    n: s.n,
                })
            }
        }
    }

    pub fn sample_li<const N: usize>(
        &self,
        geom: &Geometry,
        ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        self.sample_li_with(geom, ref_p, u, || self.radiance.sample(wl))
    }

    /// [`AreaLight::sample_li`] with the radiance at the wavelengths, `radiance()`, from the
    /// caller: the light's radiance is one spectrum, and bdpt, which samples it from every
    /// camera vertex, already has its value from the light subpath (`sample_le`'s `le`).
    /// Called only for samples that reach the light.
    #[inline]
    pub fn sample_li_with<const N: usize>(
        &self,
        geom: &Geometry,
        ref_p: Vec3,
        u: Vec2,
        radiance: impl FnOnce() -> SampledSpectrum<N>,
    ) -> Option<LightSample<N>> {
        if let Some(cone) = self.cone_of(ref_p) {
            return self.sample_cone(ref_p, cone, u, radiance);
        }
        let s = self.sample_point(geom, u)?;
        let d = s.p - ref_p;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) {
            return None;
        }
        let dist = dist2.sqrt();
        let wi = d / dist;
        let cos_l = -s.n.dot(wi);
        if !(cos_l > 0.0) {
            return None; // the back of the light, or grazing
        }
        let pdf = dist2 / (self.area * cos_l);
        if !pdf.is_finite() {
            return None;
        }
        Some(LightSample {
            wi,
            dist,
            n: s.n,
            li: radiance(),
            pdf,
            delta: false,
        })
    }

    pub fn pdf_li(&self, geom: &Geometry, ref_p: Vec3, wi: Vec3, hit: Option<&Hit>) -> f32 {
        let traced;
        let hit = match hit {
            Some(h) => h,
            None => {
                match geom.intersect(&Ray::new(ref_p, wi)) {
                    Some(h) if h.shape == self.shape => traced = h,
                    _ => return 0.0,
                }
                &traced
            }
        };
        let cos_l = -hit.ng.dot(wi);
        if !(cos_l > 0.0 && self.area > 0.0) {
            return 0.0;
        }
        if let Some((_, r, _, d2)) = self.cone_of(ref_p) {
            return 1.0 / (2.0 * PI * one_minus_cos_max(r, d2));
        }
        let pdf = (hit.p - ref_p).length_squared() / (self.area * cos_l);
        if pdf.is_finite() {
            pdf
        } else {
            0.0
        }
    }

    #[inline]
    pub fn le<const N: usize>(
        &self,
        hit: &Hit,
        wo: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        self.le_surface(hit.ng, wo, wl)
    }

    /// [`AreaLight::le`] at a point with geometric normal `ng`.
    #[inline]
    pub fn le_surface<const N: usize>(
        &self,
        ng: Vec3,
        wo: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        self.le_surface_with(ng, wo, || self.radiance.sample(wl))
    }

    /// [`AreaLight::le_surface`] with the radiance at the wavelengths, `radiance()`, from the
    /// caller (as [`AreaLight::sample_li_with`]); called only where light leaves.
    #[inline]
    pub fn le_surface_with<const N: usize>(
        &self,
        ng: Vec3,
        wo: Vec3,
        radiance: impl FnOnce() -> SampledSpectrum<N>,
    ) -> SampledSpectrum<N> {
        if ng.dot(wo) > 0.0 {
            radiance()
        } else {
            SampledSpectrum::zero()
        }
    }

    pub fn sample_le<const N: usize>(
        &self,
        geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let s = self.sample_point(geom, u_pos)?;
        let local = square_to_cosine_hemisphere(u_dir);
        let pdf_dir = local.z * FRAC_1_PI;
        if !(pdf_dir > 0.0) {
            return None;
        }
        let d = Frame::from_normal(s.n).to_world(local);
        let o = offset_ray_origin(s.p, s.p_error, s.n, d);
        Some(EmissionSample {
            ray: Ray::new(o, d),
            n: s.n,
            le: self.radiance.sample(wl),
            pdf_pos: 1.0 / self.area,
            pdf_dir,
            delta_pos: false,
            delta_dir: false,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, n: Vec3, d: Vec3) -> (f32, f32) {
        if !(self.area > 0.0) {
            return (0.0, 0.0);
        }
        (1.0 / self.area, n.dot(d).max(0.0) * FRAC_1_PI)
    }
}

/// Builds an `area` emitter; it must be nested in a shape.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let Some(shape) = ctx.shape else {
        return Err(Error::at(
            &obj.location,
            "an area emitter must be nested in a <shape>",
        ));
    };
    if props.has("toWorld") {
        return Err(Error::at(
            &obj.location,
            "area: a toWorld transform is not allowed (the light inherits its shape's)",
        ));
    }
    let radiance = emission_param(props, "radiance")?;
    let w = sampling_weight(props)?;
    let mut light = AreaLight::new(ctx.geometry, shape, radiance, w);
    light.source = Source::local(props)?;
    Ok(Emitter::Area(light))
}
