//! `directional`: a distant light of irradiance `E` travelling along one direction (Mitsuba
//! 0.6's `DirectionalEmitter`; by default along local `+z`). A delta light: `sample_li`
//! returns `wi = −direction` with `li = E`. Power `π R² Ē` over the scene's bounding sphere.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `irradiance` | spectrum | D65 × 1 | irradiance on a surface facing the light, W·m⁻²·nm⁻¹ |
//! | `direction` | vector | — | propagation direction (alternative to `toWorld`) |
//! | `toWorld` | transform | identity | light travels along `toWorld · (0, 0, 1)` |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <emitter type="directional">
//!     <vector name="direction" x="0" y="-1" z="-1"/>
//!     <spectrum name="irradiance" value="3"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    emission_param, sampling_weight, spectrum_mean, BoundingSphere, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{DVec3, Vec2, Vec3};
use plt_geometry::Geometry;
use plt_materials::BuildCache;
use plt_spectrum::{SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct DirectionalLight {
    /// Unit propagation direction.
    pub direction: Vec3,
    pub irradiance: Spectrum,
    pub sphere: BoundingSphere,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl DirectionalLight {
    pub fn new(
        direction: Vec3,
        irradiance: Spectrum,
        sphere: BoundingSphere,
        sampling_weight: f32,
    ) -> Self {
        let power = PI * sphere.radius * sphere.radius * spectrum_mean(&irradiance);
        DirectionalLight {
            direction,
            irradiance,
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
        _u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        Some(LightSample {
            wi: -self.direction,
            dist: f32::INFINITY,
            n: Vec3::ZERO,
            li: self.irradiance.sample(wl),
            pdf: 1.0,
            delta: true,
        })
    }

    pub fn sample_le<const N: usize>(
        &self,
        _geom: &Geometry,
        u_pos: Vec2,
        _u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let (ray, pdf_pos) = self.sphere.ray_from_disk(self.direction, u_pos);
        Some(EmissionSample {
            ray,
            n: self.direction,
            le: self.irradiance.sample(wl),
            pdf_pos,
            pdf_dir: 1.0,
            delta_pos: false,
            delta_dir: true,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, _d: Vec3) -> (f32, f32) {
        let r = self.sphere.radius;
        (1.0 / (PI * r * r), 0.0)
    }
}

/// Builds a `directional` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let d = match props.point_opt("direction")? {
        Some(d) => {
            if props.has("toWorld") {
                return Err(Error::at(
                    &obj.location,
                    "directional: give either direction or toWorld, not both",
                ));
            }
            d
        }
        None => props.transform("toWorld")?.transform_vector3(DVec3::Z),
    };
    let d = d.as_vec3().normalize_or_zero();
    if d == Vec3::ZERO || !d.is_finite() {
        return Err(Error::at(
            &obj.location,
            "directional: the direction is zero or not finite",
        ));
    }
    let irradiance = emission_param(props, "irradiance")?;
    let w = sampling_weight(props)?;
    let mut light = DirectionalLight::new(d, irradiance, ctx.sphere, w);
    light.source = Source::distant(props)?;
    Ok(Emitter::Directional(light))
}
