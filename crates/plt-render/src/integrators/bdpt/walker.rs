//! The forward walk of `bdpt_plt`'s solve ([`super::solve`]) for one light state, with the light
//! subpath's prefix cached: the states arriving at each light vertex are computed once per sample
//! (the walk from the emitter through the light subpath is the same for every strategy that uses
//! it), and a strategy (s ≥ 2, t) resumes from the state arriving at its light endpoint, walking only
//! the connection and its camera suffix. The cached and the direct walk take the same steps in the
//! same order, so the result is the same bit for bit.

use super::super::vertex::{Vertex, VertexKind};
use super::solve::{analysed, unpolarised, Solve, StrategyPath};
use crate::emitters::{Emitter, Source};
use crate::scene::Scene;
use plt_materials::wave::{Coherence, LightState, Radiometric, WaveContext, WaveVertex};
use plt_materials::Bsdf;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// The coherence an emitter gives its light.
fn coherence(source: Source) -> Coherence {
    match source {
        Source::Local {
            area_m2,
            solid_angle_sr,
        } => Coherence::Radiator {
            area_m2,
            omega_sr: solid_angle_sr,
        },
        Source::Distant {
            distance_m,
            source_area_m2,
        } => Coherence::Distant {
            distance_m,
            source_area_m2,
        },
        // An ideal collimated beam: a point source at the sun's distance is coherent over metres.
        Source::Beam => Coherence::Distant {
            distance_m: crate::emitters::source::SUN_DISTANCE_M,
            source_area_m2: 1e-6,
        },
    }
}

/// The emitter of the path's first vertex: its own, or for an escaped camera ray the environment
/// (the first infinite emitter).
fn emitter_of<'a, const N: usize>(scene: &'a Scene, v: &Vertex<N>) -> Option<&'a Emitter> {
    match v.light {
        Some(i) => Some(scene.emitters.get(i as usize)),
        None => scene.emitters.infinite().next().map(|(_, e)| e),
    }
}

/// The coherence of the light at the path's first vertex.
fn emitter_coherence<const N: usize>(scene: &Scene, v: &Vertex<N>) -> Coherence {
    coherence(emitter_of(scene, v).map_or(Source::DISTANT_DEFAULT, Emitter::source))
}

/// What every step needs.
struct Step<'a, const N: usize> {
    scene: &'a Scene,
    wl: &'a SampledWavelengths<N>,
    solve: &'a Solve,
}

impl<const N: usize> Step<'_, N> {
    /// Emits unit light at `emitter` toward `next` and carries it there.
    fn start<S: LightState<N>>(
        &self,
        state: &mut S,
        rad: &mut Radiometric<N>,
        emitter: &Vertex<N>,
        next: &Vertex<N>,
    ) {
        let dir = (next.p - emitter.p).normalize().as_dvec3();
        let (one, coherence) = (
            SampledSpectrum::splat(1.0),
            emitter_coherence(self.scene, emitter),
        );
        state.emit(self.wl, &one, dir, coherence);
        rad.emit(self.wl, &one, dir, coherence);
        state.set_sigma_zz(self.solve.sigma_zz_m);
        // The polarised sky (radiometric states ignore it: S0 is unchanged).
        if emitter.infinite && self.solve.polarised_emitters {
            let e = emitter_of(self.scene, emitter);
            if let Some((degree, axis)) = e.and_then(|e| e.polarisation(-dir.as_vec3(), self.wl)) {
                state.polarise(&degree, axis.as_dvec3());
            }
        }
        // Light from an infinite emitter arrives with its distance already in its coherence.
        if !emitter.infinite {
            state.propagate(self.distance(emitter, next), 1.0);
        }
    }

    /// Scatters the light arriving at surface vertex `v` from `prev` toward `next` (the lobe as
    /// sampled when `delta`), and carries it there.
    fn scatter<S: LightState<N>>(
        &self,
        state: &mut S,
        rad: &mut Radiometric<N>,
        (prev, v, next): (&Vertex<N>, &Vertex<N>, &Vertex<N>),
        delta: bool,
    ) {
        if let Bsdf::Wave(bsdf) = &self.scene.bsdfs[v.shape as usize] {
            let wv = WaveVertex {
                frame: v.frame.to_beam(),
                to_light: (prev.p - v.p).normalize().as_dvec3(),
                to_sensor: (next.p - v.p).normalize().as_dvec3(),
                delta,
            };
            let ctx = WaveContext::new(v.uv, self.wl);
            state.scatter(bsdf, &wv, &ctx);
            rad.scatter(bsdf, &wv, &ctx);
        }
        state.propagate(self.distance(v, next), 1.0);
    }

    fn distance(&self, a: &Vertex<N>, b: &Vertex<N>) -> f64 {
        (b.p - a.p).length() as f64 * self.solve.scene_unit_m
    }
}

/// One light state's walk, with the light prefix cache (per thread).
pub struct Walker<S, const N: usize> {
    state: S,
    rad: Radiometric<N>,
    /// `prefix[j]`: the states arriving at light vertex j + 1; the first `valid` are this sample's.
    prefix: Vec<(S, Radiometric<N>)>,
    valid: usize,
}

impl<S: LightState<N> + Clone, const N: usize> Walker<S, N> {
    pub fn new(wl: &SampledWavelengths<N>) -> Self {
        Walker {
            state: S::new(wl),
            rad: Radiometric::new(wl),
            prefix: Vec::new(),
            valid: 0,
        }
    }

    pub fn reset(&mut self) {
        self.valid = 0;
    }

    /// Caches the states arriving at light vertices 1…`k`.
    fn extend_prefix(&mut self, step: &Step<N>, light: &[Vertex<N>], k: usize) {
        while self.valid < k {
            let j = self.valid;
            if j == 0 {
                step.start(&mut self.state, &mut self.rad, &light[0], &light[1]);
            } else {
                let (s, r) = &self.prefix[j - 1];
                self.state.clone_from(s);
                self.rad = *r;
                let v = &light[j];
                let delta = v.delta;
                step.scatter(
                    &mut self.state,
                    &mut self.rad,
                    (&light[j - 1], v, &light[j + 1]),
                    delta,
                );
            }
            if self.prefix.len() <= j {
                self.prefix.push((self.state.clone(), self.rad));
            } else {
                self.prefix[j].0.clone_from(&self.state);
                self.prefix[j].1 = self.rad;
            }
            self.valid += 1;
        }
    }

    /// D_model/D_radiometric for `path` (see the [`super::solve`] doc), 0 where the radiometric walk
    /// is dark: S0 through the analyser, and with `stokes` the image-frame Stokes vector S0…S3 after
    /// it (else zeros after S0).
    pub fn ratios(
        &mut self,
        solve: &Solve,
        scene: &Scene,
        wl: &SampledWavelengths<N>,
        path: &StrategyPath<N>,
        stokes: bool,
    ) -> [SampledSpectrum<N>; 4] {
        let n = path.len();
        if n < 2 {
            return [SampledSpectrum::zero(); 4];
        }
        if solve.depolarised(path) {
            return unpolarised(scene, stokes);
        }
        let step = Step { scene, wl, solve };
        let first = if path.shares_light_prefix() {
            let k = path.s - 1;
            self.extend_prefix(&step, path.light, k);
            let (s, r) = &self.prefix[k - 1];
            self.state.clone_from(s);
            self.rad = *r;
            k
        } else {
            step.start(&mut self.state, &mut self.rad, path.get(0), path.get(1));
            1
        };
        let conn = path.connection();
        for i in first..n - 1 {
            let v = path.get(i);
            if v.kind != VertexKind::Surface {
                break;
            }
            let at_connection = conn.is_some_and(|c| i == c || i == c + 1);
            step.scatter(
                &mut self.state,
                &mut self.rad,
                (path.get(i - 1), v, path.get(i + 1)),
                v.delta && !at_connection,
            );
        }
        let (full, scalar) = self.detect(scene, path, stokes);
        let mut out = [SampledSpectrum::zero(); 4];
        for i in 0..N {
            if scalar[i] > 0.0 {
                for k in 0..4 {
                    let r = full[k][i] / scalar[i];
                    out[k][i] = if r.is_finite() { r } else { 0.0 };
                }
            }
        }
        out
    }

    /// What the sensor records per wavelength: the model's through the sensor's analyser — with
    /// `stokes` its image-frame Stokes vector after the analyser, else S0 and zeros — and the
    /// radiometric S0 without it (the classical contribution the ratio corrects has none).
    fn detect(
        &self,
        scene: &Scene,
        path: &StrategyPath<N>,
        stokes: bool,
    ) -> ([SampledSpectrum<N>; 4], SampledSpectrum<N>) {
        let n = path.len();
        let scalar = self.rad.detect(None);
        let travel = (path.get(n - 1).p - path.get(n - 2).p)
            .normalize()
            .as_dvec3();
        if stokes {
            let s = self.state.detect_stokes(&scene.camera.image_frame(travel));
            return (analysed(scene, s), scalar);
        }
        let mut out = [SampledSpectrum::zero(); 4];
        out[0] = match scene.camera.analyser {
            Some(a) => {
                let frame = scene.camera.image_frame(travel);
                let through = self.state.detect(Some((a.theta_rad, &frame)));
                let w = a.intensity as f32;
                self.state.detect(None) * (1.0 - w) + through * w
            }
            None => self.state.detect(None),
        };
        (out, scalar)
    }
}
