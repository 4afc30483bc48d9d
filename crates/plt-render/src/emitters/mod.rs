//! Emitters: all of Mitsuba 0.6's — `area`, `point`, `spot`, `directional`, `collimated`,
//! `constant`, `envmap`, `sky`, `sun` and `sunsky`.
//!
//! [`Emitter`] is a closed enum (one file per plugin, named after its XML `type`); [`Emitters`]
//! holds a scene's lights, the light-selection distribution and the shape → area-light map.
//! [`daylight`] holds what the sun and sky share (solar position, the Hosek–Wilkie sky model,
//! the solar spectrum); [`source`] what each emitter reports for coherent rendering.
//!
//! # Conventions
//! * [`Emitter::sample_li`] (next-event estimation) samples a direction `wi` from a reference
//!   point towards the light. [`LightSample::li`] is the radiance arriving along `wi` (for the
//!   delta lights: `I / d²` for point and spot, the irradiance for directional) — not divided by
//!   the pdf. [`LightSample::pdf`] is per solid angle at the reference point (1 for delta
//!   lights); [`LightSample::dist`] is the distance to the light point (`INFINITY` for
//!   infinite lights), so a shadow ray goes to `ref_p + wi · dist`.
//! * [`Emitter::pdf_li`] is the same density for a direction found by BSDF sampling (for area
//!   lights, pass the hit on the light if you have it; otherwise a ray is traced).
//! * [`Emitter::le`]: radiance leaving an area light at a camera-path hit towards `wo`
//!   (`wo = −ray.d`). Area lights emit on the side of the geometric normal `ng` only (Mitsuba
//!   0.6's `AreaLight::eval`; `ng` and `ns` are on the same side in plt-geometry), and the same
//!   side test is used in `sample_li`, so both MIS strategies agree.
//! * [`Emitter::le_escaped`]: radiance of an infinite light (constant, envmap, sky, sun,
//!   sunsky) seen along a ray direction that left the scene.
//! * [`Emitter::sample_le`] (light tracing, bdpt): a ray leaving the light with its position
//!   density (per area, or 1 for a delta position) and direction density (per solid angle, or 1
//!   for a delta direction); [`EmissionSample::le`] is the emitted radiance (area, constant,
//!   envmap, sky, sun), intensity (point, spot), irradiance (directional, the delta sun) or
//!   power (collimated), so the light-path throughput is `le · |cos θ| / (pdf_pos · pdf_dir)`
//!   (cosine only for area lights) and its mean is the emitted power. Infinite lights start
//!   their rays on the disk of the bounding sphere's radius perpendicular to the direction,
//!   one radius upstream of the centre (`pdf_pos = 1 / πR²`). [`Emitter::pdf_le`] gives the
//!   two densities for an existing ray; a delta component reports 0 (pbrt-v4's convention).
//!   `sunsky` with a delta sun is a mixture: its sun branch reports `pdf_dir = p` (the
//!   probability of that discrete choice) with `delta_dir` set.
//! * [`Emitter::power`]: emitted power in W (spectrum averaged over 360–830 nm), used by
//!   [`LightSelection::Power`].
//!
//! Light selection: [`LightSelection::SamplingWeight`] (the default) picks a light with
//! probability ∝ its `samplingWeight` (default 1: uniform), as Mitsuba 0.6's
//! `Scene::sampleEmitterDirect`; [`LightSelection::Power`] ∝ `samplingWeight × power`.
//!
//! Default emission values: where Mitsuba 0.6 defaults an emitter's spectrum to 1, plt uses
//! D65 × 1, the meaning a written value of 1 has inside an emitter (`spectrum_from_value`).
//! Infinite lights (directional, constant, envmap, sky, sun, sunsky) use the bounding sphere
//! of the scene's geometry ([`BoundingSphere`]).

pub mod area;
mod bounding_sphere;
pub mod collimated;
pub mod constant;
pub mod daylight;
pub mod directional;
pub mod envmap;
pub mod point;
pub mod sky;
pub mod sky_polarisation;
pub mod source;
pub mod spot;
pub mod sun;
pub mod sunsky;

pub use area::AreaLight;
pub use bounding_sphere::BoundingSphere;
pub use collimated::CollimatedBeam;
pub use constant::ConstantLight;
pub use directional::DirectionalLight;
pub use envmap::EnvMap;
pub use point::PointLight;
pub use sky::SkyLight;
pub use source::Source;
pub use spot::SpotLight;
pub use sun::SunLight;
pub use sunsky::SunSkyLight;

use glam::{DMat4, Mat3, Vec2, Vec3};
use plt_geometry::{Geometry, Hit, Ray};
use plt_materials::sampling::Distribution1D;
use plt_materials::{spectrum_param_opt, BuildCache};
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, ObjectKind, Properties, Result};
use std::sync::Arc;

/// A light sample for next-event estimation (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct LightSample<const N: usize> {
    /// Unit direction from the reference point towards the light.
    pub wi: Vec3,
    /// Distance to the sampled light point; `f32::INFINITY` for infinite lights.
    pub dist: f32,
    /// Surface normal at the sampled point of an area light; zero for point, spot and infinite
    /// lights.
    pub n: Vec3,
    /// Arriving radiance (delta lights: `I/d²` or irradiance), not divided by `pdf`.
    pub li: SampledSpectrum<N>,
    /// Solid-angle density of `wi` (1 for delta lights).
    pub pdf: f32,
    /// The light is a delta distribution (point, spot, directional): no MIS.
    pub delta: bool,
}

/// A ray leaving a light (see the module doc).
#[derive(Clone, Copy, Debug)]
pub struct EmissionSample<const N: usize> {
    pub ray: Ray,
    /// Surface normal at the origin (zero for point and spot lights; the propagation direction
    /// for directional and infinite lights).
    pub n: Vec3,
    pub le: SampledSpectrum<N>,
    /// Density of the origin per area (1 for a delta position).
    pub pdf_pos: f32,
    /// Density of the direction per solid angle (1 for a delta direction).
    pub pdf_dir: f32,
    pub delta_pos: bool,
    pub delta_dir: bool,
}

/// A render-time emitter.
#[derive(Clone, Debug)]
pub enum Emitter {
    Area(AreaLight),
    Point(PointLight),
    Spot(SpotLight),
    Directional(DirectionalLight),
    Collimated(CollimatedBeam),
    Constant(ConstantLight),
    EnvMap(EnvMap),
    Sky(SkyLight),
    Sun(SunLight),
    SunSky(SunSkyLight),
}

macro_rules! dispatch {
    ($self:ident, $l:ident => $e:expr) => {
        match $self {
            Emitter::Area($l) => $e,
            Emitter::Point($l) => $e,
            Emitter::Spot($l) => $e,
            Emitter::Directional($l) => $e,
            Emitter::Collimated($l) => $e,
            Emitter::Constant($l) => $e,
            Emitter::EnvMap($l) => $e,
            Emitter::Sky($l) => $e,
            Emitter::Sun($l) => $e,
            Emitter::SunSky($l) => $e,
        }
    };
}

impl Emitter {
    /// Samples a direction towards the light from `ref_p` (see [`LightSample`]).
    #[inline]
    pub fn sample_li<const N: usize>(
        &self,
        geom: &Geometry,
        ref_p: Vec3,
        u: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<LightSample<N>> {
        dispatch!(self, l => l.sample_li(geom, ref_p, u, wl))
    }

    /// Solid-angle density of [`Emitter::sample_li`] choosing `wi` from `ref_p` (0 for delta
    /// lights). `hit`: the intersection of the ray `(ref_p, wi)` with this area light, if known.
    #[inline]
    pub fn pdf_li(&self, geom: &Geometry, ref_p: Vec3, wi: Vec3, hit: Option<&Hit>) -> f32 {
        match self {
            Emitter::Area(l) => l.pdf_li(geom, ref_p, wi, hit),
            Emitter::Constant(l) => l.pdf_li(wi),
            Emitter::EnvMap(l) => l.pdf_li(wi),
            Emitter::Sky(l) => l.pdf_li(wi),
            Emitter::Sun(l) => l.pdf_li(wi),
            Emitter::SunSky(l) => l.pdf_li(wi),
            Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_) => 0.0,
        }
    }

    /// Radiance leaving an area light at `hit` towards `wo` (zero for other emitters).
    #[inline]
    pub fn le<const N: usize>(
        &self,
        hit: &Hit,
        wo: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Emitter::Area(l) => l.le(hit, wo, wl),
            Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::Sun(_)
            | Emitter::SunSky(_) => SampledSpectrum::zero(),
        }
    }

    /// Radiance leaving an area light at a point with geometric normal `ng` towards `wo` (zero
    /// for other emitters): [`Emitter::le`] without the hit.
    #[inline]
    pub fn le_surface<const N: usize>(
        &self,
        ng: Vec3,
        wo: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Emitter::Area(l) => l.le_surface(ng, wo, wl),
            Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::Sun(_)
            | Emitter::SunSky(_) => SampledSpectrum::zero(),
        }
    }

    /// Lights whose emitted directions form a delta (directional, collimated, a point-like sun):
    /// no direction chosen elsewhere can reach them.
    pub fn has_delta_direction(&self) -> bool {
        match self {
            Emitter::Directional(_) | Emitter::Collimated(_) => true,
            Emitter::Sun(l) => l.is_delta(),
            Emitter::Area(_)
            | Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::SunSky(_) => false,
        }
    }

    /// Lights at infinity, whose light paths start on the disk of the scene's bounding sphere:
    /// directional, constant, envmap, sky, sun, sunsky.
    pub fn is_at_infinity(&self) -> bool {
        match self {
            Emitter::Directional(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::Sun(_)
            | Emitter::SunSky(_) => true,
            Emitter::Area(_) | Emitter::Point(_) | Emitter::Spot(_) | Emitter::Collimated(_) => {
                false
            }
        }
    }

    /// Radiance of an infinite light along an escaped ray direction `dir` (zero for others).
    #[inline]
    pub fn le_escaped<const N: usize>(
        &self,
        dir: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        match self {
            Emitter::Constant(l) => l.le_escaped(wl),
            Emitter::EnvMap(l) => l.le_escaped(dir, wl),
            Emitter::Sky(l) => l.le_escaped(dir, wl),
            Emitter::Sun(l) => l.le_escaped(dir, wl),
            Emitter::SunSky(l) => l.le_escaped(dir, wl),
            Emitter::Area(_)
            | Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_) => SampledSpectrum::zero(),
        }
    }

    /// Emitted power (W, averaged over 360–830 nm).
    pub fn power(&self) -> f32 {
        dispatch!(self, l => l.power)
    }

    /// `samplingWeight`.
    pub fn sampling_weight(&self) -> f32 {
        dispatch!(self, l => l.sampling_weight)
    }

    /// Samples a ray leaving the light (see [`EmissionSample`]).
    pub fn sample_le<const N: usize>(
        &self,
        geom: &Geometry,
        u_pos: Vec2,
        u_dir: Vec2,
        wl: &SampledWavelengths<N>,
    ) -> Option<EmissionSample<N>> {
        dispatch!(self, l => l.sample_le(geom, u_pos, u_dir, wl))
    }

    /// `(pdf_pos, pdf_dir)` of [`Emitter::sample_le`] producing a ray from `p` (normal `n`) in
    /// direction `d`; a delta component reports 0 (pbrt's convention).
    pub fn pdf_le(&self, p: Vec3, n: Vec3, d: Vec3) -> (f32, f32) {
        dispatch!(self, l => l.pdf_le(p, n, d))
    }

    /// What the emitter reports for coherent rendering (see [`source`]).
    pub fn source(&self) -> Source {
        dispatch!(self, l => l.source)
    }

    /// Lights that are delta distributions as a whole: point, spot, directional, collimated
    /// and a sun with `sunRadiusScale = 0` (a `sunsky` with such a sun is not: its sky is
    /// sampled by density, and each [`LightSample::delta`] says which part was drawn).
    pub fn is_delta(&self) -> bool {
        match self {
            Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_) => true,
            Emitter::Sun(l) => l.is_delta(),
            Emitter::Area(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::SunSky(_) => false,
        }
    }

    /// Lights at infinity that rays escaping the scene can see (constant, envmap, sky, a sun
    /// with a disk, sunsky).
    pub fn is_infinite(&self) -> bool {
        match self {
            Emitter::Constant(_) | Emitter::EnvMap(_) | Emitter::Sky(_) | Emitter::SunSky(_) => {
                true
            }
            Emitter::Sun(l) => !l.is_delta(),
            Emitter::Area(_)
            | Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_) => false,
        }
    }

    /// The shape an area light is attached to.
    pub fn shape(&self) -> Option<u32> {
        match self {
            Emitter::Area(l) => Some(l.shape),
            Emitter::Point(_)
            | Emitter::Spot(_)
            | Emitter::Directional(_)
            | Emitter::Collimated(_)
            | Emitter::Constant(_)
            | Emitter::EnvMap(_)
            | Emitter::Sky(_)
            | Emitter::Sun(_)
            | Emitter::SunSky(_) => None,
        }
    }
}

/// How [`Emitters::sample`] picks a light.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LightSelection {
    /// ∝ `samplingWeight` (Mitsuba 0.6; uniform by default).
    #[default]
    SamplingWeight,
    /// ∝ `samplingWeight × power`.
    Power,
}

/// All emitters of a scene.
#[derive(Clone, Debug)]
pub struct Emitters {
    lights: Vec<Emitter>,
    selection: Option<Distribution1D>,
    shape_light: Vec<Option<usize>>,
    infinite: Vec<usize>,
    strategy: LightSelection,
}

impl Emitters {
    /// `num_shapes`: the geometry's shape count (for the shape → area light map).
    pub fn new(lights: Vec<Emitter>, num_shapes: usize, strategy: LightSelection) -> Emitters {
        let weights: Vec<f32> = lights
            .iter()
            .map(|l| match strategy {
                LightSelection::SamplingWeight => l.sampling_weight(),
                LightSelection::Power => l.sampling_weight() * l.power(),
            })
            .collect();
        let selection = (!lights.is_empty()).then(|| {
            // All-zero power (or weights): fall back to uniform rather than never sampling.
            if weights.iter().any(|&w| w > 0.0 && w.is_finite()) {
                Distribution1D::new(&weights)
            } else {
                Distribution1D::new(&vec![1.0; lights.len()])
            }
        });
        let mut shape_light = vec![None; num_shapes];
        let mut infinite = Vec::new();
        for (i, l) in lights.iter().enumerate() {
            if let Some(s) = l.shape() {
                if let Some(slot) = shape_light.get_mut(s as usize) {
                    *slot = Some(i);
                }
            }
            if l.is_infinite() {
                infinite.push(i);
            }
        }
        Emitters {
            lights,
            selection,
            shape_light,
            infinite,
            strategy,
        }
    }

    pub fn len(&self) -> usize {
        self.lights.len()
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty()
    }

    pub fn get(&self, light: usize) -> &Emitter {
        &self.lights[light]
    }

    pub fn lights(&self) -> &[Emitter] {
        &self.lights
    }

    pub fn strategy(&self) -> LightSelection {
        self.strategy
    }

    /// Picks a light: `(index, probability)`; `None` without lights.
    #[inline]
    pub fn sample(&self, u: f32) -> Option<(usize, f32)> {
        let d = self.selection.as_ref()?;
        let (i, pmf, _) = d.sample_discrete(u);
        (pmf > 0.0).then_some((i, pmf))
    }

    /// Probability that [`Emitters::sample`] picks `light`.
    #[inline]
    pub fn pmf(&self, light: usize) -> f32 {
        self.selection.as_ref().map_or(0.0, |d| d.pmf(light))
    }

    /// The area light attached to shape `shape`, if any.
    #[inline]
    pub fn area_light(&self, shape: u32) -> Option<usize> {
        self.shape_light.get(shape as usize).copied().flatten()
    }

    /// The infinite lights (constant, envmap) with their indices.
    pub fn infinite(&self) -> impl Iterator<Item = (usize, &Emitter)> + '_ {
        self.infinite.iter().map(|&i| (i, &self.lights[i]))
    }

    /// Sum of the infinite lights' radiance along an escaped direction.
    #[inline]
    pub fn le_escaped<const N: usize>(
        &self,
        dir: Vec3,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let mut s = SampledSpectrum::zero();
        for (_, e) in self.infinite() {
            s += e.le_escaped(dir, wl);
        }
        s
    }
}

/// What a constructor needs besides the object.
pub struct EmitterBuildContext<'a> {
    pub geometry: &'a Geometry,
    /// The shape an emitter is nested in (index into the geometry).
    pub shape: Option<u32>,
    pub sphere: BoundingSphere,
}

/// An emitter plugin constructor.
pub type EmitterConstructor = fn(&Object, &EmitterBuildContext, &mut BuildCache) -> Result<Emitter>;

/// XML `type` → constructor, one entry per file in this module.
pub const EMITTER_PLUGINS: &[(&str, EmitterConstructor)] = &[
    ("area", area::build),
    ("point", point::build),
    ("spot", spot::build),
    ("directional", directional::build),
    ("collimated", collimated::build),
    ("constant", constant::build),
    ("envmap", envmap::build),
    ("sky", sky::build),
    ("sun", sun::build),
    ("sunsky", sunsky::build),
];

/// True when plt implements `<emitter type="...">`.
pub fn is_known_emitter(plugin_type: &str) -> bool {
    plt_xml::plugins::is_registered(EMITTER_PLUGINS, plugin_type)
}

/// Builds one `<emitter>`; an unimplemented type is an error naming it and its location.
pub fn build_emitter(
    obj: &Object,
    ctx: &EmitterBuildContext,
    cache: &mut BuildCache,
) -> Result<Emitter> {
    let ctor = plt_xml::plugins::constructor(EMITTER_PLUGINS, obj)?;
    if ctx.shape.is_some() && obj.plugin_type != "area" {
        return Err(Error::at(
            &obj.location,
            format!(
                "a {} emitter cannot be attached to a shape (only area emitters can)",
                obj.plugin_type
            ),
        ));
    }
    ctor(obj, ctx, cache)
}

/// All emitters of a scene: those nested in `shapes` (index = shape index in `geometry`) and
/// those at the top level of `root`, with Mitsuba's light selection
/// ([`LightSelection::SamplingWeight`]).
pub fn build_scene_emitters(
    root: &Object,
    shapes: &[&Arc<Object>],
    geometry: &Geometry,
    cache: &mut BuildCache,
) -> Result<Emitters> {
    let sphere = BoundingSphere::of_geometry(geometry);
    let mut lights = Vec::new();
    for (i, shape) in shapes.iter().enumerate() {
        let nested = shape.props.objects(ObjectKind::Emitter);
        if let [_, second, ..] = nested.as_slice() {
            return Err(Error::at(
                &second.location,
                "a shape takes at most one emitter",
            ));
        }
        if let Some(e) = nested.first() {
            let ctx = EmitterBuildContext {
                geometry,
                shape: Some(i as u32),
                sphere,
            };
            lights.push(build_emitter(e, &ctx, cache)?);
        }
    }
    for e in root.props.objects(ObjectKind::Emitter) {
        let ctx = EmitterBuildContext {
            geometry,
            shape: None,
            sphere,
        };
        lights.push(build_emitter(e, &ctx, cache)?);
    }
    Ok(Emitters::new(
        lights,
        geometry.num_shapes(),
        LightSelection::default(),
    ))
}

// ---- helpers shared by the plugin files ----

/// `samplingWeight` (default 1, must be ≥ 0).
fn sampling_weight(props: &Properties) -> Result<f32> {
    let w = props.float("samplingWeight", 1.0)?;
    if !(w >= 0.0 && w.is_finite()) {
        return Err(Error::at(
            &props.location,
            format!("{}: samplingWeight must be ≥ 0, got {w}", props.plugin),
        ));
    }
    Ok(w as f32)
}

/// An error about parameter `name`, at its location (the emitter's when it is absent).
fn param_error(props: &Properties, name: &str, msg: impl Into<String>) -> Error {
    let loc = props
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.location.clone())
        .unwrap_or_else(|| props.location.clone());
    Error::at(&loc, format!("{}: {}", props.plugin, msg.into()))
}

/// An emission spectrum parameter, D65 × 1 when absent (see the module doc).
fn emission_param(props: &Properties, name: &str) -> Result<Spectrum> {
    Ok(spectrum_param_opt(props, name)?.unwrap_or_else(Spectrum::d65))
}

/// Mean of a spectrum over 360–830 nm (5 nm steps).
pub fn spectrum_mean(s: &Spectrum) -> f32 {
    let n = 95;
    (0..n).map(|i| s.eval(360.0 + 5.0 * i as f32)).sum::<f32>() / n as f32
}

/// The linear (3×3) part of a transform and its inverse; error when singular.
fn linear_part(m: DMat4, props: &Properties) -> Result<(Mat3, Mat3)> {
    let l = Mat3::from_mat4(m.as_mat4());
    if !(l.determinant().abs() > 1e-12) || !l.is_finite() {
        return Err(Error::at(
            &props.location,
            format!("{}: toWorld is singular", props.plugin),
        ));
    }
    Ok((l, l.inverse()))
}

#[cfg(test)]
mod tests;
