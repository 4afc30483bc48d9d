//! `sunsky`: `sky` and `sun` for the same atmosphere and sun position, as one emitter (Mitsuba
//! 0.6's `SunSkyEmitter`, which merges both into one environment map, or a map and a
//! directional light when `sunRadiusScale` is 0).
//!
//! The radiance along a direction is the sky's plus the sun disk's. `sample_li` picks the sun
//! with probability `p` and the sky otherwise, and reports the mixture density
//! `p · pdf_sun + (1 − p) · pdf_sky` with the total radiance, so that light sampling and BSDF
//! sampling (which sees the same sum through `le_escaped` and `pdf_li`) combine by MIS; a delta
//! sun (`sunRadiusScale = 0`) is a discrete choice of probability `p` instead. `p` is the sun's
//! share of `∫ L̄ dω` (mean over 360–830 nm), kept within [0.1, 0.9] when both parts emit, so
//! that points in the sun's shadow still get sky samples.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `turbidity` | float | 3 | in [1, 10], for both |
//! | `albedo` | spectrum | 0.2 | ground albedo (sky) |
//! | time, place or `sunDirection` | | Tokyo, 2010-07-10 15:00 | the sun's position ([`daylight`](super::daylight)) |
//! | `scale` | float | 1 | default of both scales |
//! | `sunScale`, `skyScale` | float | `scale` | radiance scale of each part |
//! | `sunRadiusScale` | float | 1 | as `sun` |
//! | `stretch`, `extend`, `resolution` | | 1, false, 512 | as `sky` |
//! | `toWorld` | transform | identity | rotation of the daylight frame |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//! | `polarization` | float | 1 | the sky's Rayleigh polarisation under `bdpt_plt`, as `sky` (the sun is unpolarised) |
//!
//! ```xml
//! <emitter type="sunsky">
//!     <float name="turbidity" value="2.5"/>
//!     <float name="hour" value="9"/>
//!     <float name="sunScale" value="0.5"/>
//! </emitter>
//! ```

use super::sky::{SkyLight, SkyParams};
use super::source::Source;
use super::sun::{SunLight, SunParams};
use super::{
    linear_part, sampling_weight, EmissionSample, Emitter, EmitterBuildContext, LightSample,
};
use glam::{Vec2, Vec3};
use plt_geometry::Geometry;
use plt_materials::BuildCache;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct SunSkyLight {
    pub sky: SkyLight,
    pub sun: SunLight,
    /// Probability of sampling the sun.
    pub p_sun: f32,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

impl SunSkyLight {
    pub fn new(sky: SkyLight, sun: SunLight, sampling_weight: f32, source: Source) -> Self {
        let (a, b) = (sun.irradiance_mean, sky.radiance_integral);
        let p_sun = if !(a > 0.0) {
            0.0
        } else if !(b > 0.0) {
            1.0
        } else {
            (a / (a + b)).clamp(0.1, 0.9)
        };
        SunSkyLight {
            power: sky.power + sun.power,
            sky,
            sun,
            p_sun,
            sampling_weight,
            source,
        }
    }

    #[inline]
    pub fn le_escaped<const N: usize>(
        &self,
        dir: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        self.sky.le_escaped(dir, wl) + self.sun.le_escaped(dir, wl)
    }

    /// Density of the mixture at `wi` (the delta sun contributes none).
    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        let p = self.p_sun;
        let sun = if p > 0.0 {
            p * self.sun.pdf_li(wi)
        } else {
            0.0
        };
        let sky = if p < 1.0 {
            (1.0 - p) * self.sky.pdf_li(wi)
        } else {
            0.0
        };
        sun + sky
    }

    pub fn sample_li<const N: usize>(
        &self,
        geom: &Geometry,
        ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        let p = self.p_sun;
        let mut ls = if u.x < p {
            let u = Vec2::new((u.x / p).min(1.0), u.y);
            let ls = self.sun.sample_li(geom, ref_p, u, wl)?;
            if ls.delta {
                return Some(LightSample { pdf: p, ..ls });
            }
            ls
        } else {
            let u = Vec2::new(((u.x - p) / (1.0 - p)).min(1.0), u.y);
            self.sky.sample_li(geom, ref_p, u, wl)?
        };
        ls.li = self.le_escaped(ls.wi, wl);
        ls.pdf = self.pdf_li(ls.wi);
        (ls.pdf > 0.0).then_some(ls)
    }

    pub fn sample_le<const N: usize>(
        &self,
        geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let ls = self.sample_li(geom, Vec3::ZERO, u_dir, wl)?;
        Some(self.sky.sphere.emission_from(ls, u_pos))
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, d: Vec3) -> (f32, f32) {
        (self.sky.sphere.disk_pdf(), self.pdf_li(-d))
    }
}

/// Builds a `sunsky` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let (to_world, to_local) = linear_part(props.transform("toWorld")?, props)?;
    let scale = props.float("scale", 1.0)?;
    let sky_params = SkyParams::from_props(props, to_local, "skyScale", scale)?;
    let sun_params = SunParams::from_props(props, to_local, "sunScale", scale)?;
    let w = sampling_weight(props)?;
    let source = Source::distant(props)?;
    let sky = SkyLight::new(&sky_params, to_world, ctx.sphere, w, source);
    let to_sun = (to_world * sun_params.position.direction().as_vec3()).normalize();
    let sun = SunLight::new(
        to_sun,
        &sun_params.radiance,
        sun_params.half_angle_rad,
        ctx.sphere,
        w,
        source,
    );
    Ok(Emitter::SunSky(SunSkyLight::new(sky, sun, w, source)))
}
