//! `bdpt_plt`'s solve (plt-spec §7, issue 13): once a strategy (s, t) has connected its subpaths, the
//! path is walked forwards, from the emitter through every vertex to the sensor, with a
//! [`LightState`] — the full, coherence-aware wave BSDFs for [`Coherent`] — per wavelength.
//!
//! The strategy's classical contribution `l` (the envelopes' values, geometry, pdfs, roulette) is
//! kept and re-weighted by D_model/D_radiometric, the ratio of the forward walks with the model's
//! state and with the radiometric one over the same vertices: the radiometric walk multiplies the
//! wave BSDFs' scalar, maximally incoherent values — the envelopes `l` was built from — so the ratio
//! swaps exactly the envelopes for the full evaluation and leaves everything else as `bdpt` computed
//! it. MIS weights stay the scalar ones.
//!
//! Distances are scene units × `sceneUnit` (metres). Every segment is taken in a medium of index 1
//! (the beams' coherence grows as in air also inside glass: a limitation of this version).

use super::super::vertex::{Vertex, VertexKind};
use crate::emitters::Source;
use crate::scene::Scene;
use glam::DVec4;
use plt_beam::{Mueller, Stokes};
use plt_materials::wave::{Coherence, LightState, Radiometric, WaveContext, WaveVertex};
use plt_materials::Bsdf;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// The solve's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solve {
    pub scene_unit_m: f64,
    pub sigma_zz_m: f64,
}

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

/// The coherence of the light at the path's first vertex.
fn emitter_coherence<const N: usize>(scene: &Scene, v: &Vertex<N>) -> Coherence {
    let source = match v.light {
        Some(i) => scene.emitters.get(i as usize).source(),
        // An escaped camera ray: the environment (the first infinite emitter's source).
        None => scene
            .emitters
            .infinite()
            .next()
            .map_or(Source::DISTANT_DEFAULT, |(_, e)| e.source()),
    };
    coherence(source)
}

/// Walks `path` (light → sensor: emitter, scattering vertices, lens) once with the model's `state`
/// and the radiometric `rad` side by side, for unit emission, and returns what the sensor records per
/// wavelength: the model's through the sensor's analyser — with `stokes` its image-frame Stokes
/// vector after the analyser, else S0 and zeros — and the radiometric S0 without it (the classical
/// contribution `rad` stands for has none). `connection` is the index of the light-side endpoint of
/// the connecting segment (its lobe and its successor's are not the sampled ones).
#[allow(clippy::too_many_arguments)]
fn walk<S: LightState<N>, const N: usize>(
    state: &mut S,
    rad: &mut Radiometric<N>,
    scene: &Scene,
    wl: &SampledWavelengths<N>,
    path: &[&Vertex<N>],
    connection: Option<usize>,
    solve: &Solve,
    stokes: bool,
) -> ([SampledSpectrum<N>; 4], SampledSpectrum<N>) {
    let n = path.len();
    let dir = (path[1].p - path[0].p).normalize().as_dvec3();
    let (one, coherence) = (
        SampledSpectrum::splat(1.0),
        emitter_coherence(scene, path[0]),
    );
    state.emit(wl, &one, dir, coherence);
    rad.emit(wl, &one, dir, coherence);
    state.set_sigma_zz(solve.sigma_zz_m);
    for i in 1..n {
        let (prev, v) = (path[i - 1], path[i]);
        if !(i == 1 && prev.infinite) {
            let d = (v.p - prev.p).length() as f64 * solve.scene_unit_m;
            state.propagate(d, 1.0);
        }
        if i == n - 1 || v.kind != VertexKind::Surface {
            break;
        }
        let Bsdf::Wave(bsdf) = &scene.bsdfs[v.shape as usize] else {
            continue;
        };
        let next = path[i + 1];
        let at_connection = connection.is_some_and(|c| i == c || i == c + 1);
        let wv = WaveVertex {
            frame: v.frame.to_beam(),
            to_light: (prev.p - v.p).normalize().as_dvec3(),
            to_sensor: (next.p - v.p).normalize().as_dvec3(),
            delta: v.delta && !at_connection,
        };
        let ctx = WaveContext::new(v.uv, wl);
        state.scatter(bsdf, &wv, &ctx);
        rad.scatter(bsdf, &wv, &ctx);
    }
    let scalar = rad.detect(None);
    let travel = (path[n - 1].p - path[n - 2].p).normalize().as_dvec3();
    if stokes {
        let s = state.detect_stokes(&scene.camera.image_frame(travel));
        return (analysed(scene, s), scalar);
    }
    let mut out = [SampledSpectrum::zero(); 4];
    out[0] = match scene.camera.analyser {
        Some(a) => {
            let frame = scene.camera.image_frame(travel);
            let through = state.detect(Some((a.theta_rad, &frame)));
            let w = a.intensity as f32;
            state.detect(None) * (1.0 - w) + through * w
        }
        None => state.detect(None),
    };
    (out, scalar)
}

/// The sensor's analyser, M = (1 − w)·I + w·M_P(θ), applied to image-frame Stokes spectra.
pub fn analysed<const N: usize>(
    scene: &Scene,
    s: [SampledSpectrum<N>; 4],
) -> [SampledSpectrum<N>; 4] {
    let Some(a) = scene.camera.analyser else {
        return s;
    };
    let m = Mueller::linear_polariser(a.theta_rad);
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

/// D_model/D_radiometric for the strategy's path (see the module doc), 0 where the radiometric walk is
/// dark: S0 through the analyser, and with `stokes` the image-frame Stokes vector S0…S3 after it
/// (else zeros after S0).
pub fn ratios<S: LightState<N>, const N: usize>(
    state: &mut S,
    scene: &Scene,
    wl: &SampledWavelengths<N>,
    path: &[&Vertex<N>],
    connection: Option<usize>,
    solve: &Solve,
    stokes: bool,
) -> [SampledSpectrum<N>; 4] {
    let mut out = [SampledSpectrum::zero(); 4];
    if path.len() < 2 {
        return out;
    }
    let mut rad = Radiometric::new(wl);
    let (full, scalar) = walk(state, &mut rad, scene, wl, path, connection, solve, stokes);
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

/// The path of strategy (s, t), light → sensor, with the index of the connection's light-side
/// endpoint; `sampled` is the endpoint the strategy sampled anew.
pub fn path<'a, const N: usize>(
    light: &'a [Vertex<N>],
    camera: &'a [Vertex<N>],
    s: usize,
    t: usize,
    sampled: Option<&'a Vertex<N>>,
    out: &mut Vec<&'a Vertex<N>>,
) -> Option<usize> {
    out.clear();
    if s == 0 {
        out.extend(camera[..t].iter().rev());
        return None;
    }
    match (s, sampled) {
        (1, Some(lv)) => out.push(lv),
        _ => out.extend(&light[..s]),
    }
    if t == 1 {
        match sampled {
            Some(cam) if s != 1 => out.push(cam),
            _ => out.push(&camera[0]),
        }
    } else {
        out.extend(camera[..t].iter().rev());
    }
    Some(s - 1)
}
