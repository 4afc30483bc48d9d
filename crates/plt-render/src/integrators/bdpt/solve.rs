//! `bdpt_plt`'s solve (plt-spec §7, issue 13): once a strategy (s, t) has connected its subpaths, the
//! path is walked forwards, from the emitter through every vertex to the sensor, with a
//! [`LightState`] — the full, polarimetric or coherence-aware wave BSDFs — per wavelength.
//!
//! The strategy's classical contribution `l` (the envelopes' values, geometry, pdfs, roulette) is
//! kept and re-weighted by D_model/D_radiometric, the ratio of the forward walks with the model's
//! state and with the radiometric one over the same vertices: the radiometric walk multiplies the
//! wave BSDFs' scalar, maximally incoherent values — the envelopes `l` was built from — so the ratio
//! swaps exactly the envelopes for the full evaluation and leaves everything else as `bdpt` computed
//! it. MIS weights stay the scalar ones.
//!
//! What it costs ([`walker`]): the light subpath's prefix is walked once per sample and cached per
//! vertex, so a strategy walks only its connection and its camera suffix; a path whose every
//! scattering vertex depolarises (diffuse, incoherent lobes) is not walked at all — its ratio is 1.
//!
//! Distances are scene units × `sceneUnit` (metres), each propagated in the index of its medium
//! ([`walker`]'s doc).

use super::super::vertex::{Vertex, VertexKind};
use super::walker::Walker;
use crate::scene::Scene;
use glam::DVec4;
use plt_beam::Stokes;
use plt_materials::wave::model::Model;
use plt_materials::wave::{Coherent, Polarimetric};
use plt_materials::Bsdf;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// The solve's settings, and what it knows of the scene's materials.
#[derive(Clone, Debug, PartialEq)]
pub struct Solve {
    pub scene_unit_m: f64,
    pub sigma_zz_m: f64,
    pub model: Model,
    /// Per shape: its wave BSDF depolarises ([`plt_materials::wave::WaveBsdf::depolarises`]).
    pub depolarising: Vec<bool>,
    /// Some infinite emitter sends polarised light (the sky).
    pub polarised_emitters: bool,
    /// [`unpolarised`]'s factors S0…S3 (the same at every wavelength), found once: the ratios of
    /// every depolarised path.
    unpolarised: [f32; 4],
}

impl Solve {
    pub fn new(scene: &Scene, model: Model, scene_unit_m: f64, sigma_zz_m: f64) -> Solve {
        let depolarising = scene
            .bsdfs
            .iter()
            .map(|b| matches!(b, Bsdf::Wave(w) if w.depolarises()))
            .collect();
        Solve {
            scene_unit_m,
            sigma_zz_m,
            model,
            depolarising,
            polarised_emitters: scene.emitters.infinite().any(|(_, e)| e.is_polarised()),
            unpolarised: unpolarised::<1>(scene, true).map(|f| f[0]),
        }
    }

    /// [`unpolarised`]`(scene, stokes)` for this solve's scene, bit for bit: the analyser treats
    /// every wavelength alike.
    pub fn unpolarised<const N: usize>(&self, stokes: bool) -> [SampledSpectrum<N>; 4] {
        let k = if stokes { 4 } else { 1 };
        std::array::from_fn(|i| {
            SampledSpectrum::splat(if i < k { self.unpolarised[i] } else { 0.0 })
        })
    }

    /// True if every scattering vertex of `path` depolarises, and there is one or the emitted light
    /// is unpolarised: the walk's ratio is exactly 1 — the analyser sees unpolarised light.
    pub fn depolarised<const N: usize>(&self, path: &StrategyPath<N>) -> bool {
        let n = path.len();
        if n == 2 && self.polarised_emitters && path.get(0).infinite {
            return false;
        }
        path.interior()
            .all(|v| v.kind == VertexKind::Surface && self.depolarising[v.shape as usize])
    }
}

/// The vertices of strategy (s, t), light → sensor, without copying them: `s` light vertices (the
/// first replaced by the emitter sample for s = 1), then the camera subpath's first `t` reversed (its
/// lens replaced by the sensor sample for t = 1).
#[derive(Clone, Copy)]
pub struct StrategyPath<'a, const N: usize> {
    pub light: &'a [Vertex<N>],
    pub camera: &'a [Vertex<N>],
    pub s: usize,
    pub t: usize,
    /// The endpoint the strategy sampled anew.
    pub sampled: Option<&'a Vertex<N>>,
}

impl<'a, const N: usize> StrategyPath<'a, N> {
    #[inline]
    pub fn len(&self) -> usize {
        self.s + self.t
    }

    #[inline]
    pub fn get(&self, i: usize) -> &'a Vertex<N> {
        let (s, t) = (self.s, self.t);
        if i < s {
            return match self.sampled {
                Some(lv) if s == 1 => lv,
                _ => &self.light[i],
            };
        }
        if t == 1 {
            return match self.sampled {
                Some(cam) if s != 1 => cam,
                _ => &self.camera[0],
            };
        }
        &self.camera[t - 1 - (i - s)]
    }

    /// The path's vertices between its endpoints (`get(1)` … `get(len − 2)`, in another order),
    /// straight from the subpaths: the light subpath's own vertices 1…s − 1 (the sampled endpoints
    /// replace only endpoints) and the camera subpath's 1…t − 1, its last (path vertex 0) excluded
    /// for s = 0.
    #[inline]
    pub fn interior(&self) -> impl Iterator<Item = &'a Vertex<N>> {
        let camera_end = if self.s == 0 { self.t - 1 } else { self.t };
        let light = self.light.get(1..self.s).unwrap_or_default();
        let camera = self.camera.get(1..camera_end).unwrap_or_default();
        light.iter().chain(camera)
    }

    /// The camera subpath's index j of path vertex `i` where it lies past the connection's camera
    /// endpoint (s < i < s + t − 1): lit from camera vertex j + 1 toward j − 1, whatever the strategy.
    #[inline]
    pub fn camera_suffix_index(&self, i: usize) -> Option<usize> {
        (i > self.s && i + 1 < self.len()).then(|| self.t - 1 - (i - self.s))
    }

    /// The index of the connecting segment's light-side endpoint (its lobe and its successor's are
    /// not the sampled ones); none for s = 0.
    #[inline]
    pub fn connection(&self) -> Option<usize> {
        self.s.checked_sub(1)
    }

    /// The path starts with the light subpath's own first two vertices, so its prefix is cached.
    #[inline]
    pub fn shares_light_prefix(&self) -> bool {
        self.s >= 2
    }
}

/// The sensor's analyser, M = (1 − w)·I + w·M_P(θ), applied to image-frame Stokes spectra.
pub fn analysed<const N: usize>(
    scene: &Scene,
    s: [SampledSpectrum<N>; 4],
) -> [SampledSpectrum<N>; 4] {
    let Some(a) = scene.camera.analyser else {
        return s;
    };
    let m = a.polariser.mueller;
    let w = a.intensity;
    let mut out = [SampledSpectrum::zero(); 4];
    for i in 0..N {
        let v = Stokes(DVec4::new(
            s[0][i] as f64,
            s[1][i] as f64,
            s[2][i] as f64,
            s[3][i] as f64,
        ));
        let o = v.0 * (1.0 - w) + m.apply(v).0 * w;
        for (k, c) in [o.x, o.y, o.z, o.w].into_iter().enumerate() {
            out[k][i] = c as f32;
        }
    }
    out
}

/// The factors for unpolarised light arriving at the sensor: S0 = 1 through the analyser (its
/// image-frame Stokes vector with `stokes`, else S0 and zeros).
pub fn unpolarised<const N: usize>(scene: &Scene, stokes: bool) -> [SampledSpectrum<N>; 4] {
    let (one, z) = (SampledSpectrum::splat(1.0), SampledSpectrum::zero());
    let s = analysed(scene, [one, z, z, z]);
    if stokes {
        s
    } else {
        [s[0], z, z, z]
    }
}

/// Declares the light states `bdpt_plt` instantiates, one per non-radiometric model: the
/// per-thread [`Walkers`] and the one `match` that dispatches a strategy to the monomorphised walk
/// of the scene's model (the radiometric model has no walk: it is `bdpt`).
macro_rules! light_states {
    ($($model:ident => $state:ident),* $(,)?) => {
        /// The per-thread walk of the scene's model (created at the first strategy it solves).
        pub enum Walkers<const N: usize> {
            Unset,
            $($model(Box<Walker<$state<N>, N>>),)*
        }

        impl<const N: usize> Walkers<N> {
            /// Forgets the cached light prefix (a new light subpath was traced).
            pub fn reset(&mut self) {
                match self {
                    Walkers::Unset => {}
                    $(Walkers::$model(w) => w.reset(),)*
                }
            }

            /// D_model/D_radiometric of `path` (see [`Walker::ratios`]).
            pub fn ratios(
                &mut self,
                solve: &Solve,
                scene: &Scene,
                wl: &SampledWavelengths<N>,
                path: &StrategyPath<N>,
                stokes: bool,
            ) -> [SampledSpectrum<N>; 4] {
                if let Walkers::Unset = self {
                    *self = match solve.model {
                        $(Model::$model => Walkers::$model(Box::new(Walker::new(wl))),)*
                        Model::Radiometric => unreachable!("the radiometric model does not walk"),
                    };
                }
                match self {
                    Walkers::Unset => unreachable!(),
                    $(Walkers::$model(w) => w.ratios(solve, scene, wl, path, stokes),)*
                }
            }
        }
    };
}

light_states!(Polarimetric => Polarimetric, Coherent => Coherent);
