//! `spot`: a spot light with Mitsuba 0.6's linear falloff (`SpotEmitter`).
//!
//! In its local frame the light sits at the origin and points along `+z`. With θ the angle to
//! the axis, the intensity is `I` for θ ≤ `beamWidth`, `I · (cutoff − θ) / (cutoff − beamWidth)`
//! between, and 0 beyond `cutoffAngle` (both in degrees in the file). A delta light; power
//! `Ī ∫ falloff dω`. The projection `texture` of Mitsuba is not supported.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intensity` | spectrum | D65 × 1 | radiant intensity on the axis, W·sr⁻¹·nm⁻¹ |
//! | `cutoffAngle` | float | 20 | degrees; black beyond |
//! | `beamWidth` | float | ¾ · cutoffAngle | degrees; full intensity within |
//! | `toWorld` | transform | identity | placement (`lookat` is convenient) |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//!
//! ```xml
//! <emitter type="spot">
//!     <transform name="toWorld"><lookat origin="1, 1, 1" target="1, 2, 1"/></transform>
//!     <spectrum name="intensity" value="50"/>
//!     <float name="cutoffAngle" value="30"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    emission_param, linear_part, sampling_weight, spectrum_mean, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{DVec3, Mat3, Vec2, Vec3};
use plt_geometry::{Geometry, Ray};
use plt_materials::sampling::{square_to_uniform_cone, uniform_cone_pdf};
use plt_materials::BuildCache;
use plt_spectrum::{SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct SpotLight {
    pub position: Vec3,
    to_world: Mat3,
    to_local: Mat3,
    pub intensity: Spectrum,
    /// Radians.
    pub cutoff: f32,
    /// Radians.
    pub beam_width: f32,
    cos_cutoff: f32,
    cos_beam: f32,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl SpotLight {
    /// `to_world`: the linear part of the placement (its columns map local x, y, z).
    pub fn new(
        position: Vec3,
        to_world: Mat3,
        intensity: Spectrum,
        cutoff_deg: f32,
        beam_deg: f32,
        sampling_weight: f32,
    ) -> SpotLight {
        let (cutoff, beam_width) = (cutoff_deg.to_radians(), beam_deg.to_radians());
        let mut s = SpotLight {
            position,
            to_world,
            to_local: to_world.inverse(),
            intensity,
            cutoff,
            beam_width,
            cos_cutoff: cutoff.cos(),
            cos_beam: beam_width.cos(),
            power: 0.0,
            sampling_weight,
            source: Source::LOCAL_DEFAULT,
        };
        // ∫ falloff dω = 2π ∫₀^cutoff falloff(θ) sin θ dθ (midpoint rule, 1024 steps: < 1e-5).
        let steps = 1024;
        let h = cutoff / steps as f32;
        let solid: f32 = (0..steps)
            .map(|i| {
                let t = (i as f32 + 0.5) * h;
                s.falloff(t.cos()) * t.sin() * h
            })
            .sum::<f32>()
            * 2.0
            * PI;
        s.power = spectrum_mean(&s.intensity) * solid;
        s
    }

    /// Mitsuba 0.6's `falloffCurve` for a local direction with `cos θ = cos_theta`.
    #[inline]
    pub fn falloff(&self, cos_theta: f32) -> f32 {
        if cos_theta <= self.cos_cutoff {
            return 0.0;
        }
        if cos_theta >= self.cos_beam {
            return 1.0;
        }
        ((self.cutoff - cos_theta.clamp(-1.0, 1.0).acos()) / (self.cutoff - self.beam_width))
            .clamp(0.0, 1.0)
    }

    /// Falloff for a world direction leaving the light.
    #[inline]
    fn falloff_world(&self, d: Vec3) -> f32 {
        let l = (self.to_local * d).normalize_or_zero();
        self.falloff(l.z)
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
        let wi = d / dist;
        let f = self.falloff_world(-wi);
        if f <= 0.0 {
            return None;
        }
        Some(LightSample {
            wi,
            dist,
            li: self.intensity.sample(wl) * (f / dist2),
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
        let local = square_to_uniform_cone(u_dir, self.cos_cutoff);
        let d = (self.to_world * local).normalize_or_zero();
        let f = self.falloff(local.z);
        if f <= 0.0 || d == Vec3::ZERO {
            return None;
        }
        Some(EmissionSample {
            ray: Ray::new(self.position, d),
            n: Vec3::ZERO,
            le: self.intensity.sample(wl) * f,
            pdf_pos: 1.0,
            pdf_dir: uniform_cone_pdf(self.cos_cutoff),
            delta_pos: true,
            delta_dir: false,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, d: Vec3) -> (f32, f32) {
        let l = (self.to_local * d).normalize_or_zero();
        if l.z > self.cos_cutoff {
            (0.0, uniform_cone_pdf(self.cos_cutoff))
        } else {
            (0.0, 0.0)
        }
    }
}

/// Builds a `spot` emitter.
pub fn build(obj: &Object, _ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let m = props.transform("toWorld")?;
    let (to_world, _) = linear_part(m, props)?;
    let cutoff = props.float("cutoffAngle", 20.0)? as f32;
    let beam = props.float("beamWidth", cutoff as f64 * 0.75)? as f32;
    if !(cutoff > 0.0 && cutoff <= 180.0 && beam >= 0.0 && beam <= cutoff) {
        return Err(Error::at(
            &obj.location,
            format!("spot: need 0 ≤ beamWidth ≤ cutoffAngle ≤ 180 degrees, got beamWidth {beam}, cutoffAngle {cutoff}"),
        ));
    }
    let intensity = emission_param(props, "intensity")?;
    let w = sampling_weight(props)?;
    let position = m.transform_point3(DVec3::ZERO).as_vec3();
    Ok(Emitter::Spot(SpotLight::new(
        position, to_world, intensity, cutoff, beam, w,
    )))
}
