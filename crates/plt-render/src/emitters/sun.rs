//! `sun`: the solar disk (Mitsuba 0.6's `SunEmitter`): uniform spectral radiance from Preetham
//! et al.'s model for the sun's zenith angle and the turbidity ([`solar_spectrum`]), inside a
//! cone of half-angle 0.2679° × `sunRadiusScale` around the sun's direction.
//!
//! The sun is an infinite light sampled as a cone: `sample_li` draws directions uniformly in it
//! (`pdf = 1 / 2π(1 − cos α)`, with `1 − cos α` kept in its own variable: in `f32` `cos α`
//! would lose half its digits), and rays that escape the scene inside the cone see its
//! radiance, so BSDF sampling and light sampling combine by MIS. `sunRadiusScale` changes
//! the disk's size at constant power (the radiance scales by the inverse solid angle);
//! `sunRadiusScale = 0` makes the sun a delta (directional) light of irradiance `L Ω☉`, as in
//! Mitsuba 0.6. Mitsuba 0.6 rasterises the disk into an environment map of `resolution`;
//! plt needs no map and reads `resolution` only to accept the parameter.
//!
//! Position: as `sky` ([`daylight`]); with `stretch` the sun's zenith angle is multiplied by it
//! (Mitsuba 0.6 moves the disk with the stretched sky) while the radiance uses the true angle.
//! A sun below the horizon is an error.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `turbidity` | float | 3 | in [1, 10] |
//! | time, place or `sunDirection` | | Tokyo, 2010-07-10 15:00 | the sun's position ([`daylight`]) |
//! | `sunRadiusScale` | float | 1 | disk radius factor at constant power; 0: a delta light |
//! | `stretch` | float | 1 | in [1, 2], see above |
//! | `resolution` | integer | 512 | accepted (Mitsuba's raster size) |
//! | `scale` | float | 1 | radiance scale |
//! | `toWorld` | transform | identity | rotation of the daylight frame |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <emitter type="sun">
//!     <vector name="sunDirection" x="0.3" y="1" z="-0.4"/>
//!     <float name="sunRadiusScale" value="4"/>
//! </emitter>
//! ```

use super::daylight::{self, solar_spectrum, SunCoordinates};
use super::source::Source;
use super::{
    linear_part, param_error, sampling_weight, spectrum_mean, BoundingSphere, EmissionSample,
    Emitter, EmitterBuildContext, LightSample,
};
use glam::{Mat3, Vec2, Vec3};
use plt_geometry::Geometry;
use plt_materials::{BuildCache, Frame};
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Object, Properties, Result};
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct SunLight {
    /// Unit world direction towards the sun's centre.
    pub to_sun: Vec3,
    frame: Frame,
    /// `1 − cos α` of the disk; 0 for the delta sun.
    one_minus_cos: f32,
    /// Inside the disk: the radiance (W·m⁻²·sr⁻¹·nm⁻¹); for the delta sun: the irradiance on a
    /// surface facing it (W·m⁻²·nm⁻¹).
    pub emission: Spectrum,
    pub sphere: BoundingSphere,
    /// `π R² Ē`, W.
    pub power: f32,
    /// Mean irradiance over 360–830 nm on a surface facing the sun, W·m⁻²·nm⁻¹.
    pub irradiance_mean: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

/// The sun's parameters, shared with `sunsky`.
#[derive(Clone, Debug)]
pub struct SunParams {
    /// Radiance of the unscaled disk at the ground × the scale.
    pub radiance: Spectrum,
    /// The sun in the emitter frame, as drawn (stretched).
    pub position: SunCoordinates,
    /// Half-angle of the drawn disk, radians (0: delta).
    pub half_angle_rad: f64,
}

impl SunParams {
    /// Reads `turbidity`, the position, `stretch`, `sunRadiusScale` and the scale (under
    /// `scale_name`, default `default_scale`).
    pub fn from_props(
        props: &Properties,
        to_local: Mat3,
        scale_name: &str,
        default_scale: f64,
    ) -> Result<SunParams> {
        let sun = daylight::sun_coordinates(props, to_local.as_dmat3())?;
        daylight::check_above_horizon(props, &sun)?;
        let turbidity = daylight::turbidity(props)?;
        let stretch = daylight::stretch(props)?;
        let scale = props.float(scale_name, default_scale)?;
        if !(scale >= 0.0 && scale.is_finite()) {
            return Err(param_error(
                props,
                scale_name,
                format!("{scale_name} must be ≥ 0"),
            ));
        }
        let radius_scale = props.float("sunRadiusScale", 1.0)?;
        let half_angle_rad = daylight::sun_half_angle_rad() * radius_scale;
        if !(radius_scale >= 0.0 && half_angle_rad <= std::f64::consts::FRAC_PI_2) {
            return Err(param_error(
                props,
                "sunRadiusScale",
                format!("sunRadiusScale must be ≥ 0 with a disk of at most 90° radius, got {radius_scale}"),
            ));
        }
        Ok(SunParams {
            radiance: solar_spectrum::sun_radiance_spectrum(sun.zenith_rad, turbidity, scale),
            position: sun.stretched(stretch),
            half_angle_rad,
        })
    }
}

impl SunLight {
    /// A sun towards `to_sun` (world, unit) of `radiance` for the true disk, drawn with
    /// half-angle `half_angle_rad` at the same power (0: a delta light).
    pub fn new(
        to_sun: Vec3,
        radiance: &Spectrum,
        half_angle_rad: f64,
        sphere: BoundingSphere,
        sampling_weight: f32,
        source: Source,
    ) -> SunLight {
        // Solid angles as 4π sin²(α/2), exact for tiny disks.
        let solid = |a: f64| 4.0 * std::f64::consts::PI * (0.5 * a).sin().powi(2);
        let true_solid = solid(daylight::sun_half_angle_rad());
        let (one_minus_cos, emission) = if half_angle_rad > 0.0 {
            let drawn = solid(half_angle_rad);
            let omc = 2.0 * (0.5 * half_angle_rad).sin().powi(2);
            (omc as f32, radiance.scaled((true_solid / drawn) as f32))
        } else {
            (0.0, radiance.scaled(true_solid as f32))
        };
        let irradiance_mean = spectrum_mean(radiance) * true_solid as f32;
        SunLight {
            to_sun,
            frame: Frame::from_normal(to_sun),
            one_minus_cos,
            emission,
            sphere,
            power: PI * sphere.radius * sphere.radius * irradiance_mean,
            irradiance_mean,
            sampling_weight,
            source,
        }
    }

    /// A sun drawn with `sunRadiusScale = 0`.
    #[inline]
    pub fn is_delta(&self) -> bool {
        self.one_minus_cos == 0.0
    }

    /// Solid angle of the drawn disk (0 for the delta sun).
    pub fn solid_angle(&self) -> f32 {
        2.0 * PI * self.one_minus_cos
    }

    /// True when the world direction `dir` (unit) points into the drawn disk. Compared by the
    /// chord `|dir − to_sun|² = 2(1 − cos θ)` (accurate for tiny disks), with a relative margin
    /// of 1e−4 so that sampled directions on the rim, rounded in `f32`, are inside.
    #[inline]
    pub fn contains(&self, dir: Vec3) -> bool {
        (dir - self.to_sun).length_squared() <= 2.0 * self.one_minus_cos * (1.0 + 1e-4)
    }

    #[inline]
    fn cone_pdf(&self) -> f32 {
        1.0 / (2.0 * PI * self.one_minus_cos)
    }

    /// A direction uniformly in the disk.
    #[inline]
    fn sample_cone(&self, u: Vec2) -> Vec3 {
        let um = u.y * self.one_minus_cos;
        let cos_t = 1.0 - um;
        let sin_t = (um * (2.0 - um)).max(0.0).sqrt();
        let (s, c) = (2.0 * PI * u.x).sin_cos();
        self.frame
            .to_world(Vec3::new(sin_t * c, sin_t * s, cos_t))
            .normalize()
    }

    /// Radiance arriving from the world direction `dir` (zero for the delta sun).
    #[inline]
    pub fn le_escaped<const N: usize>(
        &self,
        dir: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        if !self.is_delta() && self.contains(dir) {
            self.emission.sample(wl)
        } else {
            SampledSpectrum::zero()
        }
    }

    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        _ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        if self.is_delta() {
            return Some(LightSample {
                wi: self.to_sun,
                dist: f32::INFINITY,
                n: Vec3::ZERO,
                li: self.emission.sample(wl),
                pdf: 1.0,
                delta: true,
            });
        }
        Some(LightSample {
            wi: self.sample_cone(u),
            dist: f32::INFINITY,
            n: Vec3::ZERO,
            li: self.emission.sample(wl),
            pdf: self.cone_pdf(),
            delta: false,
        })
    }

    /// Solid-angle density of `sample_li` at `wi` (0 for the delta sun).
    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        if !self.is_delta() && self.contains(wi) {
            self.cone_pdf()
        } else {
            0.0
        }
    }

    pub fn sample_le<const N: usize>(
        &self,
        geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let ls = self.sample_li(geom, Vec3::ZERO, u_dir, wl)?;
        Some(self.sphere.emission_from(ls, u_pos))
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, d: Vec3) -> (f32, f32) {
        (self.sphere.disk_pdf(), self.pdf_li(-d))
    }
}

/// Builds a `sun` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let (to_world, to_local) = linear_part(props.transform("toWorld")?, props)?;
    let p = SunParams::from_props(props, to_local, "scale", 1.0)?;
    daylight::resolution(props)?;
    let w = sampling_weight(props)?;
    let source = Source::distant(props)?;
    let to_sun = (to_world * p.position.direction().as_vec3()).normalize();
    Ok(Emitter::Sun(SunLight::new(
        to_sun,
        &p.radiance,
        p.half_angle_rad,
        ctx.sphere,
        w,
        source,
    )))
}
