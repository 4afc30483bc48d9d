//! Integrators (`<integrator>`): the plugin table, the render-time interface they share, and the
//! per-sample output they write.
//!
//! | type | what |
//! |---|---|
//! | [`path`] | unidirectional path tracing with next-event estimation and MIS |
//! | `direct` | Mitsuba 0.6's direct-illumination integrator, rendered as `path` with `maxDepth` = 2 (the same expectation: emission + direct lighting) |
//! | [`bdpt`] | bidirectional path tracing, every (s, t) strategy combined by the power heuristic |
//! | `bdpt_plt`, `plt` | `bdpt` sampled with the wave materials' envelopes, every strategy solved forwards with the coherence-aware wave BSDFs ([`crate::scene_wave`], `bdpt::solve`) |
//!
//! An integrator implements [`Integrator`]: for one camera sample it writes the estimate at the
//! sample's film position and, optionally, splats anywhere on the film and values of extra layers,
//! through a [`SampleSink`]. The render loop ([`crate::render`]) owns films, tiles and determinism;
//! [`settings`] holds what is read from the scene (load time only).

pub mod bdpt;
pub mod mis;
pub mod path;
pub mod settings;
pub mod vertex;

pub use settings::{BdptSettings, PathSettings, PltSettings};

use crate::films::Splat;
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use glam::{Vec2, Vec3};
use plt_geometry::Ray;
use plt_spectrum::{SampledSpectrum, SampledWavelengths, XyzWeights};
use plt_xml::{Object, Result};

/// The integrator of a scene and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorSettings {
    Path(PathSettings),
    Bdpt(BdptSettings),
    /// `bdpt_plt`/`plt`: bdpt whose strategies are solved with the coherence-aware wave BSDFs.
    BdptPlt(PltSettings),
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        IntegratorSettings::Path(PathSettings::default())
    }
}

type Constructor = fn(&Object) -> Result<IntegratorSettings>;

/// The plugin table: XML `type` → constructor.
pub const INTEGRATORS: &[(&str, Constructor)] = &[
    ("path", |o| {
        Ok(IntegratorSettings::Path(PathSettings::from_object(o)?))
    }),
    ("direct", |o| {
        Ok(IntegratorSettings::Path(PathSettings::direct_from_object(
            o,
        )?))
    }),
    ("bdpt", |o| {
        Ok(IntegratorSettings::Bdpt(BdptSettings::from_object(o)?))
    }),
    ("bdpt_plt", |o| {
        Ok(IntegratorSettings::BdptPlt(PltSettings::from_object(o)?))
    }),
    ("plt", |o| {
        Ok(IntegratorSettings::BdptPlt(PltSettings::from_object(o)?))
    }),
];

/// True when plt implements `<integrator type="...">`.
pub fn is_known_integrator(plugin_type: &str) -> bool {
    plt_xml::plugins::is_registered(INTEGRATORS, plugin_type)
}

impl IntegratorSettings {
    pub fn from_object(obj: &Object) -> Result<Self> {
        plt_xml::plugins::constructor(INTEGRATORS, obj)?(obj)
    }
}

/// Per-thread counters of a render.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Camera, bounce, connection and shadow rays traced.
    pub rays: u64,
    /// Camera samples taken.
    pub samples: u64,
    /// Samples (and splats) dropped because their value was not finite.
    pub nonfinite: u64,
}

impl std::ops::AddAssign for Counters {
    fn add_assign(&mut self, o: Counters) {
        self.rays += o.rays;
        self.samples += o.samples;
        self.nonfinite += o.nonfinite;
    }
}

/// One camera sample: its film position, ray and wavelengths.
#[derive(Clone, Copy, Debug)]
pub struct CameraSample<const N: usize> {
    /// Film position in full-film pixels.
    pub film: Vec2,
    /// The camera ray (near clip applied: it starts on the near plane).
    pub ray: Ray,
    /// The ray's point on the lens (the pinhole for the pinhole camera).
    pub lens: Vec3,
    pub wl: SampledWavelengths<N>,
    /// Scale of the ray differentials (Mitsuba 0.6: `1/√spp`).
    pub diff_scale: f32,
}

/// What an integrator writes for one camera sample: XYZ values at the sample's film position for
/// the main image and every extra layer (filtered and normalised by filter weight), and splats
/// anywhere on the film (normalised by the sample count).
pub struct SampleSink<'a, const N: usize> {
    /// The matching functions at the sample's wavelengths, looked up once per sample rather than
    /// once per contribution (bdpt adds one per strategy).
    xyz: XyzWeights<N>,
    /// Main image first, then the layers.
    pixel: &'a mut [[f32; 3]],
    splats: &'a mut Vec<Splat>,
    /// Full-film position of the crop window's corner.
    crop_origin: Vec2,
    /// Splats dropped for a non-finite value.
    pub nonfinite: u64,
    /// 1 when the camera ray hit geometry (the sample's coverage, `pixelFormat` `rgba`), else 0.
    pub alpha: f32,
}

impl<'a, const N: usize> SampleSink<'a, N> {
    pub fn new(
        wl: &'a SampledWavelengths<N>,
        pixel: &'a mut [[f32; 3]],
        splats: &'a mut Vec<Splat>,
        crop_origin: Vec2,
    ) -> Self {
        SampleSink {
            xyz: XyzWeights::new(wl),
            pixel,
            splats,
            crop_origin,
            nonfinite: 0,
            alpha: 0.0,
        }
    }

    /// Records that the camera ray hit geometry (Mitsuba 0.6: any valid first intersection,
    /// pass-through surfaces and hidden emitters included).
    #[inline]
    pub fn set_hit(&mut self) {
        self.alpha = 1.0;
    }

    /// Adds radiance `l` to image `layer` (0 = main) at the camera sample's position.
    #[inline]
    pub fn add(&mut self, layer: usize, l: &SampledSpectrum<N>) {
        let xyz = self.xyz.to_xyz(l);
        let p = &mut self.pixel[layer];
        p[0] += xyz[0];
        p[1] += xyz[1];
        p[2] += xyz[2];
    }

    /// Splats radiance `l` to image `layer` at `film` (full-film pixels). A non-finite value is
    /// dropped and counted.
    #[inline]
    pub fn splat(&mut self, layer: usize, film: Vec2, l: &SampledSpectrum<N>) {
        let xyz = self.xyz.to_xyz(l);
        if !xyz.iter().all(|v| v.is_finite()) {
            self.nonfinite += 1;
            return;
        }
        self.splats.push(Splat {
            pos: film - self.crop_origin,
            xyz,
            layer: layer as u32,
        });
    }
}

/// A render-time integrator for `N` hero wavelengths; see the module doc.
pub trait Integrator<const N: usize>: Sync {
    /// Memory reused from sample to sample by one thread (subpath vertices, …).
    type Scratch: Send;

    fn scratch(&self) -> Self::Scratch;

    /// Names of the extra layers `sample` writes (index 1, 2, … of the sink).
    fn layers(&self) -> Vec<String> {
        Vec::new()
    }

    /// True when `sample` may splat (the render loop then bounds the memory of the splat lists).
    fn splats(&self) -> bool {
        false
    }

    /// Estimates one camera sample; sample dimensions come from `sampler` in a fixed order.
    fn sample(
        &self,
        scene: &Scene,
        cs: &CameraSample<N>,
        sampler: &mut PixelSampler,
        scratch: &mut Self::Scratch,
        sink: &mut SampleSink<N>,
        counters: &mut Counters,
    );
}
