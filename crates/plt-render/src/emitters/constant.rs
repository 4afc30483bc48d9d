//! `constant`: uniform radiance `L` from every direction at infinity (Mitsuba 0.6's
//! `ConstantBackgroundEmitter`). `sample_li` picks a uniform direction on the sphere
//! (`pdf = 1/4π`); power `4π² R² L̄` over the scene's bounding sphere.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `radiance` | spectrum | D65 × 1 | radiance, W·m⁻²·sr⁻¹·nm⁻¹ |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <emitter type="constant">
//!     <spectrum name="radiance" value="1"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    emission_param, sampling_weight, spectrum_mean, BoundingSphere, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{Vec2, Vec3};
use plt_geometry::Geometry;
use plt_materials::sampling::{square_to_uniform_sphere, UNIFORM_SPHERE_PDF};
use plt_materials::BuildCache;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct ConstantLight {
    pub radiance: Spectrum,
    pub sphere: BoundingSphere,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl ConstantLight {
    pub fn new(radiance: Spectrum, sphere: BoundingSphere, sampling_weight: f32) -> Self {
        let r = sphere.radius;
        let power = 4.0 * PI * PI * r * r * spectrum_mean(&radiance);
        ConstantLight {
            radiance,
            sphere,
            power,
            sampling_weight,
            source: Source::DISTANT_DEFAULT,
        }
    }

    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        _ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        Some(LightSample {
            wi: square_to_uniform_sphere(u),
            dist: f32::INFINITY,
            n: Vec3::ZERO,
            li: self.radiance.sample(wl),
            pdf: UNIFORM_SPHERE_PDF,
            delta: false,
        })
    }

    pub fn pdf_li(&self, _wi: Vec3) -> f32 {
        UNIFORM_SPHERE_PDF
    }

    #[inline]
    pub fn le_escaped<const N: usize>(&self, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        self.radiance.sample(wl)
    }

    pub fn sample_le<const N: usize>(
        &self,
        _geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let d = -square_to_uniform_sphere(u_dir);
        let (ray, pdf_pos) = self.sphere.ray_from_disk(d, u_pos);
        Some(EmissionSample {
            ray,
            n: d,
            le: self.radiance.sample(wl),
            pdf_pos,
            pdf_dir: UNIFORM_SPHERE_PDF,
            delta_pos: false,
            delta_dir: false,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, _d: Vec3) -> (f32, f32) {
        let r = self.sphere.radius;
        (1.0 / (PI * r * r), UNIFORM_SPHERE_PDF)
    }
}

/// Builds a `constant` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let radiance = emission_param(props, "radiance")?;
    let w = sampling_weight(props)?;
    let mut light = ConstantLight::new(radiance, ctx.sphere, w);
    light.source = Source::distant(props)?;
    Ok(Emitter::Constant(light))
}
