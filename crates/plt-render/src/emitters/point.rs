//! `point`: an isotropic point light of radiant intensity `I` (Mitsuba 0.6's `PointEmitter`).
//! Arriving radiance at distance `d` is `I / d²` (a delta light); power `4π Ī`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intensity` | spectrum | D65 × 1 | radiant intensity, W·sr⁻¹·nm⁻¹ |
//! | `position` | point | — | the light's position (alternative to `toWorld`) |
//! | `toWorld` | transform | identity | the light is at `toWorld · (0, 0, 0)` |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `A`, `Omega` | float | 1e−6 m², 1e−6 sr | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <emitter type="point">
//!     <point name="position" x="0" y="5" z="0"/>
//!     <spectrum name="intensity" value="100"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    emission_param, sampling_weight, spectrum_mean, EmissionSample, Emitter, EmitterBuildContext,
    LightSample,
};
use glam::{DVec3, Vec2, Vec3};
use plt_geometry::{Geometry, Ray};
use plt_materials::sampling::{square_to_uniform_sphere, UNIFORM_SPHERE_PDF};
use plt_materials::BuildCache;
use plt_spectrum::{SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Spectrum,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl PointLight {
    pub fn new(position: Vec3, intensity: Spectrum, sampling_weight: f32) -> PointLight {
        let power = 4.0 * PI * spectrum_mean(&intensity);
        PointLight {
            position,
            intensity,
            power,
            sampling_weight,
            source: Source::LOCAL_DEFAULT,
        }
    }

    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        ref_p: Vec3,
        _u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        let d = self.position - ref_p;
        let dist2 = d.length_squared();
        if !(dist2 > 0.0) {
            return None;
        }
        let dist = dist2.sqrt();
        Some(LightSample {
            wi: d / dist,
            dist,
            n: Vec3::ZERO,
            li: self.intensity.sample(wl) * (1.0 / dist2),
            pdf: 1.0,
            delta: true,
        })
    }

    pub fn sample_le<const N: usize>(
        &self,
        _geom: &Geometry,
        _u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        Some(EmissionSample {
            ray: Ray::new(self.position, square_to_uniform_sphere(u_dir)),
            n: Vec3::ZERO,
            le: self.intensity.sample(wl),
            pdf_pos: 1.0,
            pdf_dir: UNIFORM_SPHERE_PDF,
            delta_pos: true,
            delta_dir: false,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, _d: Vec3) -> (f32, f32) {
        (0.0, UNIFORM_SPHERE_PDF)
    }
}

/// Builds a `point` emitter.
pub fn build(obj: &Object, _ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let position = match props.point_opt("position")? {
        Some(p) => {
            if props.has("toWorld") {
                return Err(Error::at(
                    &obj.location,
                    "point: give either position or toWorld, not both",
                ));
            }
            p
        }
        None => props.transform("toWorld")?.transform_point3(DVec3::ZERO),
    };
    let intensity = emission_param(props, "intensity")?;
    let w = sampling_weight(props)?;
    let mut light = PointLight::new(position.as_vec3(), intensity, w);
    light.source = Source::local(props)?;
    Ok(Emitter::Point(light))
}
