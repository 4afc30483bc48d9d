//! `spot`: a spot light with Mitsuba 0.6's linear falloff (`SpotEmitter`).
//!
//! In its local frame the light sits at the origin and points along `+z`. With θ the angle to
//! the axis, the intensity is `I` for θ ≤ `beamWidth`, `I · (cutoff − θ) / (cutoff − beamWidth)`
//! between, and 0 beyond `cutoffAngle` (both in degrees in the file). A delta light; power
//! `Ī ∫ falloff dω` (× the texture's mean over the cone when there is one).
//!
//! A nested `texture` is projected along the beam (Mitsuba 0.6): the direction `d` (local) looks
//! the texture up at `uv = (½ + ½ d.x / (d.z tan cutoff), ½ + ½ d.y / (d.z tan cutoff))`, so the
//! image spans the square circumscribing the cutoff cone, and multiplies the intensity. As in
//! Mitsuba 0.6 only a texture object counts: a plain spectrum named `texture` has no effect
//! there, and plt leaves it unread (so the loader warns). A texture needs `cutoffAngle < 90°`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intensity` | spectrum | D65 × 1 | radiant intensity on the axis, W·sr⁻¹·nm⁻¹ |
//! | `cutoffAngle` | float | 20 | degrees; black beyond |
//! | `beamWidth` | float | ¾ · cutoffAngle | degrees; full intensity within |
//! | `texture` | texture | — | projected image (a filter: its values multiply `intensity`) |
//! | `toWorld` | transform | identity | placement (`lookat` is convenient) |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//!
//! ```xml
//! <emitter type="spot">
//!     <transform name="toWorld"><lookat origin="1, 1, 1" target="1, 2, 1"/></transform>
//!     <spectrum name="intensity" value="50"/>
//!     <float name="cutoffAngle" value="30"/>
//!     <texture type="bitmap" name="texture"><string name="filename" value="slide.png"/></texture>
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
use plt_materials::texture::{build_texture, Texture};
use plt_materials::BuildCache;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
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
    /// The projected texture, if any.
    texture: Option<Texture>,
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
            texture: None,
            power: 0.0,
            sampling_weight,
            source: Source::LOCAL_DEFAULT,
        };
        s.power = spectrum_mean(&s.intensity) * s.texture_weighted_solid_angle();
        s
    }

    /// This light with a projected texture (`cutoff < 90°`), its power updated.
    pub fn with_texture(mut self, texture: Texture) -> SpotLight {
        self.texture = Some(texture);
        self.power = spectrum_mean(&self.intensity) * self.texture_weighted_solid_angle();
        self
    }

    /// `∫ falloff · T̄ dω` over the cone, T̄ the texture's mean over 16 wavelengths (1 without a
    /// texture): midpoint rule in θ (1024 steps, < 1e-5 for the falloff alone) and, with a
    /// texture, 256 steps in φ.
    fn texture_weighted_solid_angle(&self) -> f32 {
        let (nt, np) = (1024, if self.texture.is_some() { 256 } else { 1 });
        let wl = SampledWavelengths::<16>::sample_uniform(0.5);
        let h = self.cutoff / nt as f32;
        let mut sum = 0.0f64;
        for i in 0..nt {
            let t = (i as f32 + 0.5) * h;
            let (st, ct) = t.sin_cos();
            let f = self.falloff(ct);
            if f <= 0.0 {
                continue;
            }
            let tex: f32 = match &self.texture {
                None => 1.0,
                Some(tex) => {
                    (0..np)
                        .map(|j| {
                            let (sp, cp) = (2.0 * PI * (j as f32 + 0.5) / np as f32).sin_cos();
                            let d = Vec3::new(st * cp, st * sp, ct);
                            tex.eval(self.uv(d), &wl).average()
                        })
                        .sum::<f32>()
                        / np as f32
                }
            };
            sum += (f * tex * st * h) as f64;
        }
        (sum * 2.0 * PI as f64) as f32
    }

    /// Texture coordinates of the local direction `d` (`d.z > 0`).
    #[inline]
    fn uv(&self, d: Vec3) -> Vec2 {
        let k = 0.5 / (d.z * self.cutoff.tan());
        Vec2::new(0.5 + d.x * k, 0.5 + d.y * k)
    }

    /// Intensity towards the local unit direction `d` (falloff and texture applied).
    #[inline]
    pub fn intensity_towards<const N: usize>(
        &self,
        d: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let f = self.falloff(d.z);
        if f <= 0.0 {
            return SampledSpectrum::zero();
        }
        let i = self.intensity.sample(wl) * f;
        match &self.texture {
            None => i,
            Some(t) => i * t.eval(self.uv(d), wl),
        }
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
        let local = (self.to_local * -wi).normalize_or_zero();
        let i = self.intensity_towards(local, wl);
        if i.is_black() {
            return None;
        }
        Some(LightSample {
            wi,
            dist,
            n: Vec3::ZERO,
            li: i * (1.0 / dist2),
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
        let le = self.intensity_towards(local, wl);
        if le.is_black() || d == Vec3::ZERO {
            return None;
        }
        Some(EmissionSample {
            ray: Ray::new(self.position, d),
            n: Vec3::ZERO,
            le,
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
pub fn build(obj: &Object, _ctx: &EmitterBuildContext, cache: &mut BuildCache) -> Result<Emitter> {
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
    let mut light = SpotLight::new(position, to_world, intensity, cutoff, beam, w);
    if let Some(tex) = props.object("texture") {
        if !(cutoff < 90.0) {
            return Err(Error::at(
                &tex.location,
                format!("spot: a projected texture needs cutoffAngle < 90 degrees, got {cutoff}"),
            ));
        }
        light = light.with_texture(build_texture(tex, cache)?);
    }
    Ok(Emitter::Spot(light))
}
