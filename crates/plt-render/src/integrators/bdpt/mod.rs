//! `bdpt`: bidirectional path tracing (Veach & Guibas 1995; Veach 1997, ch. 10), Mitsuba 0.6's
//! `bdpt`. For every camera sample a camera subpath and a light subpath are traced, and every
//! pair of prefixes (s light vertices, t camera vertices) is connected; the strategies are
//! combined with the power heuristic. Light tracing (t = 1) lands anywhere on the film and is
//! splatted, normalised by the number of samples.
//!
//! `maxDepth` counts segments as in `path`: a strategy (s, t) forms a path of s + t − 1 segments.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `maxDepth` | integer | −1 | longest path (segments); −1 = unlimited |
//! | `rrDepth` | integer | 5 | subpath depth at which Russian roulette starts |
//! | `lightImage` | boolean | true | use the light-tracing strategies (t = 1), splatted to the film |
//! | `sampleDirect` | boolean | true | sample emitters (s = 1) and the sensor (t = 1) directly |
//!
//! ```xml
//! <integrator type="bdpt">
//!     <integer name="maxDepth" value="8"/>
//! </integrator>
//! ```
//!
//! Both built-in sensors (pinhole and thin lens) have an importance function, so light tracing
//! and direct sensor sampling are always available; a sensor without one would have to refuse
//! `lightImage` and `sampleDirect` here rather than render wrong. `--strategies K` (the CLI)
//! writes, for every strategy of at most K segments, its MIS-weighted contribution
//! (`sSTt`) and its unweighted one (`sSTt.unweighted`) as extra image layers.

mod connect;
mod endpoint;
mod mis;
mod solve;
mod subpath;
mod walker;

use super::vertex::{Vertex, VertexKind};
use super::{BdptSettings, CameraSample, Counters, Integrator, PltSettings, SampleSink};
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use plt_materials::wave::model::Model;
use plt_spectrum::SampledSpectrum;
use subpath::Walk;

/// Subpath length when `maxDepth` is unlimited (Russian roulette ends paths long before).
const UNLIMITED_VERTICES: usize = 1024;

/// The `bdpt` integrator for `N` wavelengths.
pub struct Bdpt {
    pub settings: BdptSettings,
    /// Most camera subpath vertices (camera included): maxDepth + 1.
    camera_vertices: usize,
    /// Most light subpath vertices (light included): maxDepth.
    light_vertices: usize,
    /// The strategies with debug layers, in layer order.
    layer_table: Vec<(usize, usize)>,
    /// `bdpt_plt` with a non-radiometric model: solve every strategy with the wave BSDFs.
    solve: Option<solve::Solve>,
    /// `bdpt_plt`'s radiometric model: the sensor analyser's transmission of unpolarised light.
    unpolarised_analyser: f32,
    /// `bdpt_plt --stokes`: the index of layer `S0` (S1…S3 follow).
    stokes_layer: Option<usize>,
}

/// Per-thread memory: the two subpaths (and `bdpt_plt`'s light states).
pub struct Scratch<const N: usize> {
    camera: Vec<Vertex<N>>,
    light: Vec<Vertex<N>>,
    /// The endpoint a strategy sampled anew ([`connect::connect`]).
    sampled: Option<Vertex<N>>,
    walkers: solve::Walkers<N>,
}

impl Bdpt {
    pub fn new(settings: BdptSettings) -> Self {
        let (camera_vertices, light_vertices) = if settings.max_depth < 0 {
            (UNLIMITED_VERTICES + 1, UNLIMITED_VERTICES)
        } else {
            let d = settings.max_depth as usize;
            (d + 1, d)
        };
        Bdpt {
            settings,
            camera_vertices,
            light_vertices,
            layer_table: Self::layer_strategies(settings.strategy_layers),
            solve: None,
            unpolarised_analyser: 1.0,
            stokes_layer: None,
        }
    }

    /// `bdpt_plt`: `bdpt` on the scene's materials (the wave envelopes unless the scene's model is
    /// radiometric), each strategy solved with the wave BSDFs ([`solve`]).
    pub fn new_plt(settings: PltSettings, scene: &Scene) -> Self {
        let mut b = Bdpt::new(settings.bdpt);
        let model = scene
            .wave_model
            .as_ref()
            .map_or(Model::Radiometric, |c| c.model);
        if model != Model::Radiometric {
            b.solve = Some(solve::Solve::new(
                scene,
                model,
                settings.scene_unit_m,
                settings.sigma_zz_m,
            ));
        } else if let Some(a) = scene.camera.analyser {
            b.unpolarised_analyser = (1.0 - 0.5 * a.intensity) as f32;
        }
        if settings.stokes {
            b.stokes_layer = Some(1 + 2 * b.layer_table.len());
        }
        b
    }

    /// The strategies that get debug layers (every (s, t) of at most `k` segments), in order.
    fn layer_strategies(k: i32) -> Vec<(usize, usize)> {
        let k = k.max(0) as usize;
        let mut v = Vec::new();
        for depth in 1..=k {
            for s in 0..=depth + 1 {
                let t = depth + 1 - s;
                if t >= 1 && (s, t) != (1, 1) {
                    v.push((s, t));
                }
            }
        }
        v
    }

    /// Layer index (weighted; the unweighted one follows it) of strategy (s, t), if it has one.
    #[inline]
    fn layer_of(&self, s: usize, t: usize) -> Option<usize> {
        if self.layer_table.is_empty() {
            return None;
        }
        self.layer_table
            .iter()
            .position(|&st| st == (s, t))
            .map(|i| 1 + 2 * i)
    }
}

impl Bdpt {
    /// `bdpt_plt`: the strategy's contribution solved with the wave BSDFs, or (radiometric model)
    /// through the analyser. Kept out of line so that plain `bdpt`'s loop stays as it was.
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn plt_reweight<const N: usize>(
        &self,
        c: &mut connect::Contribution<N>,
        scene: &Scene,
        wl: &plt_spectrum::SampledWavelengths<N>,
        light: &[Vertex<N>],
        camera: &[Vertex<N>],
        (s, t): (usize, usize),
        sampled: Option<&Vertex<N>>,
        walkers: &mut solve::Walkers<N>,
    ) -> Option<[SampledSpectrum<N>; 4]> {
        let stokes = self.stokes_layer.is_some();
        let factors = if let Some(sv) = &self.solve {
            let path = solve::StrategyPath {
                light,
                camera,
                s,
                t,
                sampled,
            };
            walkers.ratios(sv, scene, wl, &path, stokes)
        } else {
            // Unpolarised light through the analyser (the radiometric model).
            solve::unpolarised(scene, true)
        };
        let unweighted = c.l;
        c.l *= factors[0];
        stokes.then(|| factors.map(|f| unweighted * f * c.weight))
    }
}

impl<const N: usize> Integrator<N> for Bdpt {
    type Scratch = Scratch<N>;

    fn scratch(&self) -> Scratch<N> {
        Scratch {
            camera: Vec::with_capacity(self.camera_vertices.min(64)),
            light: Vec::with_capacity(self.light_vertices.min(64)),
            sampled: None,
            walkers: solve::Walkers::Unset,
        }
    }

    fn layers(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .layer_table
            .iter()
            .flat_map(|(s, t)| [format!("s{s}t{t}"), format!("s{s}t{t}.unweighted")])
            .collect();
        if self.stokes_layer.is_some() {
            names.extend(["S0", "S1", "S2", "S3"].map(String::from));
        }
        names
    }

    fn splats(&self) -> bool {
        self.settings.light_image
    }

    fn sample(
        &self,
        scene: &Scene,
        cs: &CameraSample<N>,
        sampler: &mut PixelSampler,
        scratch: &mut Scratch<N>,
        sink: &mut SampleSink<N>,
        counters: &mut Counters,
    ) {
        let walk = Walk {
            scene,
            camera: &scene.importance,
            wl: &cs.wl,
            rr_depth: self.settings.rr_depth,
        };
        let Scratch {
            camera,
            light,
            sampled,
            walkers,
        } = scratch;
        // The camera ray's differentials, as `path` has them: camera-subpath vertices filter
        // textures over the same footprints.
        let diff = scene
            .texture_footprints
            .then(|| scene.camera.differential(cs.film, cs.lens, cs.diff_scale));
        walk.camera_subpath(
            cs.ray,
            diff,
            cs.lens,
            self.camera_vertices,
            sampler,
            camera,
            counters,
        );
        if camera.get(1).is_some_and(|v| v.kind == VertexKind::Surface) {
            sink.set_hit();
        }
        walk.light_subpath(self.light_vertices, sampler, light, counters);
        mis::set_prefix_sums(self.settings.light_image, light, camera);
        walkers.reset();
        let max_depth = self.settings.max_depth;
        for t in 1..=camera.len() {
            for s in 0..=light.len() {
                let depth = s as i64 + t as i64 - 1;
                if depth < 1 || (max_depth >= 0 && depth > max_depth as i64) || (s, t) == (1, 1) {
                    continue;
                }
                if t == 1 && !self.settings.light_image {
                    continue;
                }
                let Some(mut c) = connect::connect(
                    &walk,
                    &self.settings,
                    light,
                    camera,
                    s,
                    t,
                    sampler,
                    sampled,
                    counters,
                ) else {
                    continue;
                };
                let mut stokes = None;
                if self.solve.is_some()
                    || self.unpolarised_analyser != 1.0
                    || self.stokes_layer.is_some()
                {
                    stokes = self.plt_reweight(
                        &mut c,
                        scene,
                        &cs.wl,
                        light,
                        camera,
                        (s, t),
                        sampled.as_ref(),
                        walkers,
                    );
                }
                if let (Some(first), Some(sk)) = (self.stokes_layer, &stokes) {
                    for (k, v) in sk.iter().enumerate() {
                        match c.raster {
                            Some(film) => sink.splat(first + k, film, v),
                            None => sink.add(first + k, v),
                        }
                    }
                }
                let weighted = c.l * c.weight;
                let layer = self.layer_of(s, t);
                match c.raster {
                    Some(film) => {
                        sink.splat(0, film, &weighted);
                        if let Some(i) = layer {
                            sink.splat(i, film, &weighted);
                            sink.splat(i + 1, film, &c.l);
                        }
                    }
                    None => {
                        sink.add(0, &weighted);
                        if let Some(i) = layer {
                            sink.add(i, &weighted);
                            sink.add(i + 1, &c.l);
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
