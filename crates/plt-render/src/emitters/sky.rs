//! `sky`: the Hosek–Wilkie 2012 spectral skylight (Mitsuba 0.6's `SkyEmitter`), an infinite
//! light evaluated from the model at every lookup and importance sampled like `envmap`.
//!
//! The radiance towards a direction is the model of [`hosek_wilkie`] for the zenith angle θ
//! and the angle γ to the sun, × `scale` (W·m⁻²·sr⁻¹·nm⁻¹). The frame is the daylight one
//! ([`daylight`]: `+y` up, `+x` east, `−z` north), placed by `toWorld`. Below the horizon the
//! sky is black, except:
//! * `stretch` s ∈ [1, 2] evaluates the model at θ / s, squeezing the sky dome over the polar
//!   angles [0, s·90°] (Mitsuba 0.6's "kludge" for scenes whose horizon is too high);
//! * `extend` (undocumented in 0.6's `sky`, listed for `sunsky`) repeats the horizon's radiance
//!   below it, faded by `smoothstep(2 − 2θ/π)` to black at the nadir.
//!
//! Mitsuba 0.6 rasterises the model into a `resolution × resolution/2` environment map; plt
//! evaluates the model exactly and uses that grid only for sampling: a 2-D piecewise-constant
//! distribution over the lat–long pixels, each weighted by its mean radiance over 360–830 nm
//! (half the centre, one eighth of each corner, so a pixel is positive wherever the sky is)
//! times sin θ; the density per solid angle is `p(u, v) / (2π² sin θ)`. Spectral range: see
//! [`hosek_wilkie`] (320–720 nm tables; plt extrapolates to 830 nm).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `turbidity` | float | 3 | aerosol content, 1 (arctic clear) … 10 (hazy) |
//! | `albedo` | spectrum | 0.2 | ground albedo in [0, 1], read as a reflectance (no D65 factor) at 320, 360, …, 720 nm |
//! | time, place or `sunDirection` | | Tokyo, 2010-07-10 15:00 | the sun's position ([`daylight`]) |
//! | `stretch` | float | 1 | in [1, 2], see above |
//! | `extend` | boolean | false | see above |
//! | `resolution` | integer | 512 | width of the sampling grid (height: half) |
//! | `scale` | float | 1 | radiance scale |
//! | `toWorld` | transform | identity | rotation of the sky frame |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//! | `polarization` | float | 1 | in [0, 1]: the degree of the Rayleigh polarisation pattern under `bdpt_plt` ([`sky_polarisation`](super::sky_polarisation)); 0 is unpolarised |
//!
//! Mitsuba 0.6's documentation gives the albedo default as 0.15; its code uses 0.2, as plt
//! does. A sun below the horizon is an error, as in Mitsuba 0.6.
//!
//! ```xml
//! <emitter type="sky">
//!     <float name="turbidity" value="3"/>
//!     <float name="hour" value="10.5"/>
//!     <transform name="toWorld"><rotate x="1" angle="90"/></transform>  <!-- z up -->
//! </emitter>
//! ```

use super::daylight::hosek_wilkie::{self, SkyDirection, SkyModel, CHANNELS};
use super::daylight::{self, SunCoordinates};
use super::envmap::{direction_to_uv, uv_to_direction};
use super::source::Source;
use super::{
    linear_part, param_error, sampling_weight, BoundingSphere, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{Mat3, Vec2, Vec3};
use plt_geometry::Geometry;
use plt_materials::sampling::{Distribution2D, ONE_MINUS_EPSILON};
use plt_materials::{try_spectrum_from_value, BuildCache};
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Intent, Object, Properties, Result, SpectrumValue};
use std::f32::consts::PI;
use std::sync::Arc;

/// Wavelengths (nm) over which a sampling-table entry averages the radiance.
const TABLE_NM: [f32; 48] = {
    let mut l = [0.0; 48];
    let mut i = 0;
    while i < 48 {
        l[i] = 360.0 + 10.0 * i as f32;
        i += 1;
    }
    l
};

/// Polar angle (radians) below the horizon that `extend` clamps to (Mitsuba 0.6's `Epsilon`).
const HORIZON_EPSILON: f32 = 1e-4;

/// The sky's parameters, shared with `sunsky`.
#[derive(Clone, Debug, PartialEq)]
pub struct SkyParams {
    pub turbidity: f64,
    /// Ground albedo at 320, 360, …, 720 nm.
    pub albedo: [f64; CHANNELS],
    /// The sun in the emitter frame (unstretched).
    pub sun: SunCoordinates,
    pub stretch: f64,
    pub extend: bool,
    pub resolution: usize,
    pub scale: f32,
    /// The Rayleigh pattern's degree factor (`polarization`).
    pub polarization: f32,
}

#[derive(Debug)]
struct SkyData {
    model: SkyModel,
    distribution: Distribution2D,
}

#[derive(Clone, Debug)]
pub struct SkyLight {
    data: Arc<SkyData>,
    to_world: Mat3,
    to_local: Mat3,
    /// Unit direction towards the (unstretched) sun, emitter frame.
    sun_local: Vec3,
    stretch: f32,
    extend: bool,
    pub scale: f32,
    pub sphere: BoundingSphere,
    /// `π R² ∫ L̄ dω`, W.
    pub power: f32,
    /// `∫ L̄ dω` (mean over 360–830 nm), W·m⁻²·nm⁻¹.
    pub radiance_integral: f32,
    pub sampling_weight: f32,
    pub source: Source,
    /// Unit direction towards the (unstretched) sun, world frame.
    pub sun_world: Vec3,
    /// The Rayleigh pattern's degree factor (`polarization`, 0 = unpolarised).
    pub polarization: f32,
}

/// The angle between two unit vectors, accurate also when it is tiny.
#[inline]
pub(crate) fn angle_between(a: Vec3, b: Vec3) -> f32 {
    2.0 * (a - b).length().atan2((a + b).length())
}

#[inline]
fn smoothstep(x: f32) -> f32 {
    let t = x.clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl SkyLight {
    pub fn new(
        p: &SkyParams,
        to_world: Mat3,
        sphere: BoundingSphere,
        sampling_weight: f32,
        source: Source,
    ) -> SkyLight {
        let model = SkyModel::new(p.turbidity, &p.albedo, p.sun.elevation_rad());
        let mut sky = SkyLight {
            data: Arc::new(SkyData {
                model,
                distribution: Distribution2D::new(&[1.0], 1, 1),
            }),
            to_world,
            to_local: to_world.inverse(),
            sun_local: p.sun.direction().as_vec3().normalize(),
            stretch: p.stretch as f32,
            extend: p.extend,
            scale: p.scale,
            sphere,
            power: 0.0,
            radiance_integral: 0.0,
            sampling_weight,
            source,
            sun_world: (to_world * p.sun.direction().as_vec3()).normalize(),
            polarization: p.polarization,
        };
        let (w, h) = (p.resolution, (p.resolution / 2).max(1));
        let mean = |uv: Vec2| -> f32 {
            let (v, _) = uv_to_direction(uv);
            match sky.geometry(v) {
                Some((d, fade)) => {
                    let c = sky.data.model.channels(&d);
                    let s: f32 = TABLE_NM
                        .iter()
                        .map(|&l| hosek_wilkie::radiance_from_channels(&c, l).max(0.0))
                        .sum();
                    s / TABLE_NM.len() as f32 * fade
                }
                None => 0.0,
            }
        };
        let corners: Vec<f32> = (0..=h)
            .flat_map(|y| (0..=w).map(move |x| (x, y)))
            .map(|(x, y)| mean(Vec2::new(x as f32 / w as f32, y as f32 / h as f32)))
            .collect();
        let mut weights = vec![0.0f32; w * h];
        let mut integral = 0.0f64;
        for y in 0..h {
            let sin_theta = (PI * (y as f32 + 0.5) / h as f32).sin();
            for x in 0..w {
                let centre = mean(Vec2::new(
                    (x as f32 + 0.5) / w as f32,
                    (y as f32 + 0.5) / h as f32,
                ));
                let c = |dx: usize, dy: usize| corners[(y + dy) * (w + 1) + x + dx];
                let l = 0.5 * centre + 0.125 * (c(0, 0) + c(1, 0) + c(0, 1) + c(1, 1));
                weights[y * w + x] = l * sin_theta;
                integral +=
                    (l * sin_theta) as f64 * (2.0 * PI as f64 / w as f64) * (PI as f64 / h as f64);
            }
        }
        let data = Arc::get_mut(&mut sky.data).expect("not shared yet");
        data.distribution = Distribution2D::new(&weights, w, h);
        sky.radiance_integral = integral as f32 * p.scale;
        sky.power = PI * sphere.radius * sphere.radius * sky.radiance_integral;
        sky
    }

    /// The model's direction for an emitter-frame unit vector `v` (stretch and horizon
    /// applied), with the `extend` fade; `None` where the sky is black.
    #[inline]
    fn geometry(&self, v: Vec3) -> Option<(SkyDirection, f32)> {
        let mut dir = v;
        if self.stretch != 1.0 || (self.extend && v.y <= 0.0) {
            let theta = v.y.clamp(-1.0, 1.0).acos() / self.stretch;
            let theta = if theta.cos() > 0.0 {
                theta
            } else if self.extend {
                0.5 * PI - HORIZON_EPSILON
            } else {
                return None;
            };
            let horizontal = Vec2::new(v.x, v.z).normalize_or(Vec2::new(0.0, -1.0));
            let (s, c) = theta.sin_cos();
            dir = Vec3::new(horizontal.x * s, c, horizontal.y * s);
        }
        if !(dir.y > 0.0) {
            return None;
        }
        let fade = if self.extend {
            smoothstep(2.0 - 2.0 * v.y.clamp(-1.0, 1.0).acos() / PI)
        } else {
            1.0
        };
        let d = SkyDirection {
            cos_theta: dir.y,
            gamma: angle_between(dir, self.sun_local),
        };
        Some((d, fade))
    }

    /// Radiance towards the emitter-frame unit direction `v`.
    #[inline]
    fn eval_local<const N: usize>(
        &self,
        v: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let Some((d, fade)) = self.geometry(v) else {
            return SampledSpectrum::zero();
        };
        let k = self.scale * fade;
        SampledSpectrum::new(std::array::from_fn(|i| {
            self.data.model.radiance(wl.lambda(i), &d).max(0.0) * k
        }))
    }

    /// Radiance arriving from the world direction `dir` (towards the sky).
    #[inline]
    pub fn le_escaped<const N: usize>(
        &self,
        dir: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let v = (self.to_local * dir).normalize_or_zero();
        if v == Vec3::ZERO || !v.is_finite() {
            return SampledSpectrum::zero();
        }
        self.eval_local(v, wl)
    }

    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        _ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        let (uv, pdf_uv) = self.data.distribution.sample(u);
        let (local, sin_theta) = uv_to_direction(uv);
        if !(pdf_uv > 0.0 && sin_theta > 0.0) {
            return None;
        }
        let wi = (self.to_world * local).normalize_or_zero();
        if wi == Vec3::ZERO {
            return None;
        }
        Some(LightSample {
            wi,
            dist: f32::INFINITY,
            n: Vec3::ZERO,
            li: self.eval_local(local, wl),
            pdf: pdf_uv / (2.0 * PI * PI * sin_theta),
            delta: false,
        })
    }

    pub fn pdf_li(&self, wi: Vec3) -> f32 {
        let v = (self.to_local * wi).normalize_or_zero();
        let sin_theta = (1.0 - v.y * v.y).max(0.0).sqrt();
        if !(sin_theta > 0.0) || !v.is_finite() {
            return 0.0;
        }
        let mut uv = direction_to_uv(v);
        uv.x = uv.x.rem_euclid(1.0);
        if uv.x >= 1.0 {
            uv.x = 0.0;
        }
        uv.y = uv.y.min(ONE_MINUS_EPSILON);
        self.data.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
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

/// `albedo`: a reflectance spectrum (values written inside the emitter lose their default
/// illuminant intent) evaluated at the model's channels, each in [0, 1].
fn albedo(props: &Properties) -> Result<[f64; CHANNELS]> {
    if props.object("albedo").is_some() {
        return Err(param_error(
            props,
            "albedo",
            "sky: albedo must be a spectrum, not a texture",
        ));
    }
    let spectrum = match props.spectrum_opt("albedo")? {
        None => Spectrum::constant(0.2),
        Some(v) => {
            let v = match v {
                SpectrumValue::Constant {
                    value,
                    intent: Intent::Illuminant,
                } => SpectrumValue::Constant {
                    value,
                    intent: Intent::Reflectance,
                },
                SpectrumValue::Rgb {
                    rgb,
                    srgb,
                    intent: Intent::Illuminant,
                } => SpectrumValue::Rgb {
                    rgb,
                    srgb,
                    intent: Intent::Reflectance,
                },
                other => other,
            };
            try_spectrum_from_value(&v)
                .map_err(|e| param_error(props, "albedo", format!("albedo: {e}")))?
        }
    };
    let mut a = [0.0; CHANNELS];
    for (c, a) in a.iter_mut().enumerate() {
        let lambda = hosek_wilkie::FIRST_NM + hosek_wilkie::STEP_NM * c as f32;
        let v = spectrum.eval(lambda) as f64;
        if !(0.0..=1.0).contains(&v) {
            return Err(param_error(
                props,
                "albedo",
                format!("the albedo must be in [0, 1]; it is {v} at {lambda} nm"),
            ));
        }
        *a = v;
    }
    Ok(a)
}

impl SkyParams {
    /// Reads the sky's parameters (`scale` under the name `scale_name`, default
    /// `default_scale`); the sun must be above the horizon.
    pub fn from_props(
        props: &Properties,
        to_local: Mat3,
        scale_name: &str,
        default_scale: f64,
    ) -> Result<SkyParams> {
        let sun = daylight::sun_coordinates(props, to_local.as_dmat3())?;
        daylight::check_above_horizon(props, &sun)?;
        let scale = props.float(scale_name, default_scale)?;
        if !(scale >= 0.0 && scale.is_finite()) {
            return Err(param_error(
                props,
                scale_name,
                format!("{scale_name} must be ≥ 0"),
            ));
        }
        Ok(SkyParams {
            turbidity: daylight::turbidity(props)?,
            albedo: albedo(props)?,
            sun,
            stretch: daylight::stretch(props)?,
            extend: props.bool("extend", false)?,
            resolution: daylight::resolution(props)?,
            scale: scale as f32,
            polarization: super::sky_polarisation::factor(props)?,
        })
    }
}

/// Builds a `sky` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let (to_world, to_local) = linear_part(props.transform("toWorld")?, props)?;
    let params = SkyParams::from_props(props, to_local, "scale", 1.0)?;
    let w = sampling_weight(props)?;
    let source = Source::distant(props)?;
    Ok(Emitter::Sky(SkyLight::new(
        &params, to_world, ctx.sphere, w, source,
    )))
}
