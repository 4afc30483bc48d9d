//! `envmap`: an environment light from a latitude–longitude image (Mitsuba 0.6's
//! `EnvironmentMap`), importance sampled.
//!
//! Mapping (Mitsuba 0.6 `envmap.cpp`, checked against its source): a world direction `w` is
//! taken to the emitter frame, `v = toWorld⁻¹ w` (normalised), and looked up at
//! `u = atan2(v.x, −v.z) / 2π`, `v = acos(v.y) / π` — `+y` is the top row, the image centre
//! (`u = ½`) looks along `+z`, `u = ¼` along `+x`. Inversely `θ = π v`, `φ = 2π u`,
//! `v = (sin φ sin θ, cos θ, −cos φ sin θ)`. Lookups are bilinear (texel centres at
//! `(x + ½)/w`), repeating in `u` and clamped in `v`. Texels are linear RGB upsampled as
//! illuminants (unbounded spectrum × D65, Mitsuba's `Spectrum::EIlluminant`), times `scale`.
//!
//! Sampling: a 2-D piecewise-constant distribution over the pixels, weighted by each pixel's
//! integral of the bilinear luminance (so it is positive wherever the lookup is) times
//! `sin θ` of the pixel's row; the solid-angle density is `p(u, v) / (2π² sin θ)`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | required | EXR (or PNG/JPEG) lat-long image, relative to the XML file |
//! | `scale` | float | 1 | radiance scale |
//! | `toWorld` | transform | identity | emitter-to-world rotation |
//! | `gamma` | float | 0 (auto) | as for `bitmap` |
//! | `cache` | boolean | | accepted and ignored |
//! | `samplingWeight` | float | 1 | relative light-selection weight |
//! | `distance`, `source_area` | float | the sun's | coherence (see [`source`](super::source)) |
//!
//! ```xml
//! <emitter type="envmap">
//!     <string name="filename" value="envmap.exr"/>
//!     <transform name="toWorld"><rotate y="1" angle="-180"/></transform>
//!     <float name="scale" value="2"/>
//! </emitter>
//! ```

use super::source::Source;
use super::{
    linear_part, sampling_weight, spectrum_mean, BoundingSphere, EmissionSample, Emitter,
    EmitterBuildContext, LightSample,
};
use glam::{Mat3, Vec2, Vec3};
use plt_geometry::Geometry;
use plt_image::Image;
use plt_materials::sampling::Distribution2D;
use plt_materials::texture::bitmap::{load_image_linear, resolve_filename};
use plt_materials::texture::{SpectralImage, WrapMode};
use plt_materials::BuildCache;
use plt_spectrum::named::d65;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Object, Result};
use std::f32::consts::PI;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct EnvMap {
    image: Arc<SpectralImage>,
    pub scale: f32,
    to_world: Mat3,
    to_local: Mat3,
    distribution: Arc<Distribution2D>,
    pub sphere: BoundingSphere,
    pub power: f32,
    pub sampling_weight: f32,
    pub source: Source,
}

/// Rec. 709 luminance of linear RGB (negative and NaN → 0).
fn luminance(rgb: [f32; 3]) -> f32 {
    let y = 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
    if y > 0.0 && y.is_finite() {
        y
    } else {
        0.0
    }
}

/// Emitter-frame direction → lat-long uv (u in (−½, ½], not wrapped).
#[inline]
pub fn direction_to_uv(v: Vec3) -> Vec2 {
    Vec2::new(
        v.x.atan2(-v.z) * (0.5 / PI),
        v.y.clamp(-1.0, 1.0).acos() / PI,
    )
}

/// Lat-long uv → emitter-frame direction, and sin θ.
#[inline]
pub fn uv_to_direction(uv: Vec2) -> (Vec3, f32) {
    let (sin_phi, cos_phi) = (2.0 * PI * uv.x).sin_cos();
    let (sin_theta, cos_theta) = (PI * uv.y).sin_cos();
    (
        Vec3::new(sin_phi * sin_theta, cos_theta, -cos_phi * sin_theta),
        sin_theta,
    )
}

impl EnvMap {
    /// An environment light from a linear RGB(A) image.
    pub fn new(
        img: &Image,
        scale: f32,
        to_world: Mat3,
        sphere: BoundingSphere,
        sampling_weight: f32,
    ) -> EnvMap {
        let (w, h) = (img.width.max(1), img.height.max(1));
        let lum: Vec<f32> = (0..img.width * img.height)
            .map(|i| {
                let p = &img.data[i * img.channels..];
                luminance([p[0], p[1], p[2]])
            })
            .collect();
        let at = |x: i64, y: i64| -> f32 {
            if lum.is_empty() {
                return 0.0;
            }
            let xi = x.rem_euclid(w as i64) as usize;
            let yi = y.clamp(0, h as i64 - 1) as usize;
            lum[yi * w + xi]
        };
        // ∫ over a pixel of the bilinear reconstruction: weights ⅛, ¾, ⅛ per axis.
        const K: [f32; 3] = [0.125, 0.75, 0.125];
        let mut weights = vec![0.0f32; w * h];
        let mut integral = 0.0f64; // ∫ luminance dω
        for y in 0..h {
            let sin_theta = (PI * (y as f32 + 0.5) / h as f32).sin();
            for x in 0..w {
                let mut s = 0.0;
                for (dy, ky) in K.iter().enumerate() {
                    for (dx, kx) in K.iter().enumerate() {
                        s += kx * ky * at(x as i64 + dx as i64 - 1, y as i64 + dy as i64 - 1);
                    }
                }
                weights[y * w + x] = s * sin_theta;
                integral +=
                    (s * sin_theta) as f64 * (2.0 * PI as f64 / w as f64) * (PI as f64 / h as f64);
            }
        }
        let r = sphere.radius;
        let power = PI * r * r * integral as f32 * scale * spectrum_mean(&Spectrum::d65());
        EnvMap {
            image: Arc::new(SpectralImage::from_image(img, false)),
            scale,
            to_world,
            to_local: to_world.inverse(),
            distribution: Arc::new(Distribution2D::new(&weights, w, h)),
            sphere,
            power,
            sampling_weight,
            source: Source::DISTANT_DEFAULT,
        }
    }

    #[inline]
    fn eval_uv<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>) -> SampledSpectrum<N> {
        let mut s = self
            .image
            .eval_bilinear(uv, WrapMode::Repeat, WrapMode::Clamp, wl);
        for i in 0..N {
            s[i] *= self.scale * d65(wl.lambda(i));
        }
        s
    }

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
        self.eval_uv(direction_to_uv(v), wl)
    }

    pub fn sample_li<const N: usize>(
        &self,
        _geom: &Geometry,
        _ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        let (uv, pdf_uv) = self.distribution.sample(u);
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
            li: self.eval_uv(uv, wl),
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
        uv.y = uv.y.min(plt_materials::sampling::ONE_MINUS_EPSILON);
        self.distribution.pdf(uv) / (2.0 * PI * PI * sin_theta)
    }

    pub fn sample_le<const N: usize>(
        &self,
        geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        let ls = self.sample_li(geom, Vec3::ZERO, u_dir, wl)?;
        let d = -ls.wi;
        let (ray, pdf_pos) = self.sphere.ray_from_disk(d, u_pos);
        Some(EmissionSample {
            ray,
            n: d,
            le: ls.li,
            pdf_pos,
            pdf_dir: ls.pdf,
            delta_pos: false,
            delta_dir: false,
        })
    }

    pub fn pdf_le(&self, _p: Vec3, _n: Vec3, d: Vec3) -> (f32, f32) {
        let r = self.sphere.radius;
        (1.0 / (PI * r * r), self.pdf_li(-d))
    }
}

/// Builds an `envmap` emitter.
pub fn build(obj: &Object, ctx: &EmitterBuildContext, _cache: &mut BuildCache) -> Result<Emitter> {
    let props = &obj.props;
    let (path, loc) = resolve_filename(obj, "filename")?;
    let gamma = props.float("gamma", 0.0)? as f32;
    props.bool("cache", false)?;
    let scale = props.float("scale", 1.0)? as f32;
    let (to_world, _) = linear_part(props.transform("toWorld")?, props)?;
    let w = sampling_weight(props)?;
    let source = Source::distant(props)?;
    let img = load_image_linear(&path, gamma, &loc)?;
    let mut light = EnvMap::new(&img, scale, to_world, ctx.sphere, w);
    light.source = source;
    Ok(Emitter::EnvMap(light))
}
