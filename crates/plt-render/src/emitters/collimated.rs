//! `collimated`: a beam of spectral power Φ along one ray (Mitsuba 0.6's
//! `CollimatedBeamEmitter`), by default from the origin along `+z`: the limit of a spot light
//! whose cone shrinks to zero, delta in both position and direction.
//!
//! No other point can see the beam's source, so `sample_li` never returns a sample and camera
//! paths never hit it; only light tracing (`sample_le`: the ray itself with `le = Φ`,
//! `pdf_pos = pdf_dir = 1`) carries its light. Power Φ̄. As in Mitsuba 0.6, a `toWorld` with
//! scaling is an error.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `power` | spectrum | D65 × 1 | power along the beam, W·nm⁻¹ |
//! | `toWorld` | transform | identity | the beam starts at `toWorld · 0` along `toWorld · +z` |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//!
//! ```xml
//! <emitter type="collimated">
//!     <transform name="toWorld"><lookat origin="0, 2, 0" target="0, 0, 0"/></transform>
//!     <spectrum name="power" value="10"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    emission_param, linear_part, sampling_weight, spectrum_mean, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{DVec3, Vec2, Vec3};
use plt_geometry::{Geometry, Ray};
use plt_materials::BuildCache;
use plt_spectrum::{SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};

#[derive(Clone, Debug)]
pub struct CollimatedBeam {
    pub origin: Vec3,
    /// Unit propagation direction.
    pub direction: Vec3,
    /// W·nm⁻¹.
    pub beam_power: Spectrum,
    /// Φ̄, W.
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl CollimatedBeam {
    pub fn new(origin: Vec3, direction: Vec3, beam_power: Spectrum, sampling_weight: f32) -> Self {
        CollimatedBeam {
            origin,
            direction,
            power: spectrum_mean(&beam_power),
            beam_power,
            sampling_weight,
            source: Source::Beam,
        }
    }

    /// Never succeeds: the beam reaches no reference point with non-zero probability.
    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        _ref_p: Vec3,
        _u: Vec2,
        _wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        None
    }

    pub fn sample_le<const N: usize>(
        &self,
        _geom: &Geometry,
        _u_pos: Vec2,
        _u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        Some(EmissionSample {
            ray: Ray::new(self.origin, self.direction),
            n: self.direction,
            le: self.beam_power.sample(wl),
            pdf_pos: 1.0,
            pdf_dir: 1.0,
            delta_pos: true,
            delta_dir: true,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, _d: Vec3) -> (f32, f32) {
        (0.0, 0.0)
    }
}

/// Builds a `collimated` emitter.
pub fn build(obj: &Object, _ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let m = props.transform("toWorld")?;
    let (l, _) = linear_part(m, props)?;
    let unit = |v: Vec3| (v.length() - 1.0).abs() < 1e-3;
    if !(unit(l.x_axis) && unit(l.y_axis) && unit(l.z_axis)) {
        return Err(Error::at(
            &obj.location,
            "collimated: scale factors in toWorld are not allowed",
        ));
    }
    let origin = m.transform_point3(DVec3::ZERO).as_vec3();
    let direction = m.transform_vector3(DVec3::Z).as_vec3().normalize();
    let power = emission_param(props, "power")?;
    let w = sampling_weight(props)?;
    Ok(Emitter::Collimated(CollimatedBeam::new(
        origin, direction, power, w,
    )))
}
