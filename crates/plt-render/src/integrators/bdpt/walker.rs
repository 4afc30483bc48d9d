//! The forward walk of `bdpt_plt`'s solve ([`super::solve`]) for one light state, with the light
//! subpath's prefix cached: the states arriving at each light vertex are computed once per sample
//! (the walk from the emitter through the light subpath is the same for every strategy that uses
//! it), and a strategy (s ≥ 2, t) resumes from the state arriving at its light endpoint, walking only
//! the connection and its camera suffix. The cached and the direct walk take the same steps in the
//! same order, so the result is the same bit for bit.
//!
//! Media: each segment is propagated in the index of the medium it lies in (r grows by d/η,
//! plt-spec §2 with k = ηk₀), tracked along the walk from the emitter, which is taken to be in a
//! medium of index 1: a transmission through a refracting interface
//! ([`plt_materials::wave::WaveBsdf::interface_ior`]) enters its interior or returns to its exterior,
//! by the side of the geometric normal the light arrives from. Sheets change nothing.

use super::super::vertex::{Vertex, VertexKind};
use super::solve::{analysed, Solve, StrategyPath};
use crate::emitters::{Emitter, Source};
use crate::scene::Scene;
use plt_materials::wave::{
    Coherence, LightState, Polarimetric, Radiometric, WaveContext, WaveVertex,
};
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
    /// Emits unit light at `emitter` toward `next` and carries it there; returns the index of the
    /// medium it travels in (1).
    fn start<S: LightState<N>>(
        &self,
        state: &mut S,
        rad: &mut Radiometric<N>,
        emitter: &Vertex<N>,
        next: &Vertex<N>,
    ) -> f64 {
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
        1.0
    }

    /// Scatters the light arriving at surface vertex `v` from `prev` (in a medium of index `eta`)
    /// toward `next` (the lobe as sampled when `delta`), and carries it there; returns the index of
    /// the medium it now travels in (`eta` for a state that does not propagate). `scalar` is the
    /// radiometric factor of this scattering: used where it holds one (from an earlier walk through
    /// the same three vertices), else set to the one found.
    fn scatter<S: LightState<N>>(
        &self,
        state: &mut S,
        rad: &mut Radiometric<N>,
        (prev, v, next): (&Vertex<N>, &Vertex<N>, &Vertex<N>),
        delta: bool,
        eta: f64,
        scalar: &mut Option<SampledSpectrum<N>>,
    ) -> f64 {
        let mut eta_out = eta;
        if let Bsdf::Wave(bsdf) = &self.scene.bsdfs[v.shape as usize] {
            let wv = WaveVertex {
                frame: v.frame.to_beam(),
                to_light: (prev.p - v.p).normalize().as_dvec3(),
                to_sensor: (next.p - v.p).normalize().as_dvec3(),
                delta,
            };
            let ctx = WaveContext::new(v.uv, self.wl);
            *scalar = Some(state.scatter_beside(rad, bsdf, &wv, &ctx, scalar.as_ref()));
            // (A state that does not propagate never reads the index.)
            let interface = if S::PROPAGATES {
                bsdf.interface_ior()
            } else {
                None
            };
            if let Some((int_ior, ext_ior)) = interface {
                let (a, b) = (v.ng.dot(prev.p - v.p), v.ng.dot(next.p - v.p));
                if a * b < 0.0 {
                    eta_out = if a > 0.0 { int_ior } else { ext_ior };
                }
            }
        }
        state.propagate(self.distance(v, next), eta_out);
        eta_out
    }

    fn distance(&self, a: &Vertex<N>, b: &Vertex<N>) -> f64 {
        (b.p - a.p).length() as f64 * self.solve.scene_unit_m
    }
}

/// One light state's walk, with the light prefix cache (per thread).
pub struct Walker<S, const N: usize> {
    state: S,
    rad: Radiometric<N>,
    /// The index of the medium the light travels in.
    eta: f64,
    /// `prefix[j]`: the states arriving at light vertex j + 1 (and their medium's index); the first
    /// `valid` are this sample's.
    prefix: Vec<(S, Radiometric<N>, f64)>,
    valid: usize,
    /// `camera_scalars[j]`: the radiometric factor at camera vertex j (≥ 1) for light arriving from
    /// camera vertex j + 1 — the same for every strategy that walks through both — once a walk of
    /// this sample has found it.
    camera_scalars: Vec<Option<SampledSpectrum<N>>>,
}

impl<S: LightState<N> + Clone, const N: usize> Walker<S, N> {
    pub fn new(wl: &SampledWavelengths<N>) -> Self {
        Walker {
            state: S::new(wl),
            rad: Radiometric::new(wl),
            eta: 1.0,
            prefix: Vec::new(),
            valid: 0,
            camera_scalars: Vec::new(),
        }
    }

    /// Forgets this sample's cached prefix and camera factors.
    pub fn reset(&mut self) {
        self.valid = 0;
        self.camera_scalars.clear();
    }

    /// Caches the states arriving at light vertices 1…`k`.
    fn extend_prefix(&mut self, step: &Step<N>, light: &[Vertex<N>], k: usize) {
        while self.valid < k {
            let j = self.valid;
            if j == 0 {
                self.eta = step.start(&mut self.state, &mut self.rad, &light[0], &light[1]);
            } else {
                let (s, r, eta) = &self.prefix[j - 1];
                self.state.clone_from(s);
                self.rad = *r;
                let v = &light[j];
                self.eta = step.scatter(
                    &mut self.state,
                    &mut self.rad,
                    (&light[j - 1], v, &light[j + 1]),
                    v.delta,
                    *eta,
                    &mut None,
                );
            }
            if self.prefix.len() <= j {
                self.prefix.push((self.state.clone(), self.rad, self.eta));
            } else {
                self.prefix[j].0.clone_from(&self.state);
                self.prefix[j].1 = self.rad;
                self.prefix[j].2 = self.eta;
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
            return solve.unpolarised(stokes);
        }
        let step = Step { scene, wl, solve };
        if n == 2 {
            return unscattered(&step, path, stokes);
        }
        let first = if path.shares_light_prefix() {
            let k = path.s - 1;
            self.extend_prefix(&step, path.light, k);
            let (s, r, eta) = &self.prefix[k - 1];
            self.state.clone_from(s);
            self.rad = *r;
            self.eta = *eta;
            k
        } else {
            self.eta = step.start(&mut self.state, &mut self.rad, path.get(0), path.get(1));
            1
        };
        let conn = path.connection();
        for i in first..n - 1 {
            let v = path.get(i);
            if v.kind != VertexKind::Surface {
                break;
            }
            let at_connection = conn.is_some_and(|c| i == c || i == c + 1);
            // Past the connection's camera endpoint the walk scatters at camera vertex j between
            // j + 1 and j − 1, whatever the strategy: its radiometric factor is kept for the others.
            let mut none = None;
            let scalar = match path.camera_suffix_index(i) {
                Some(j) => {
                    if self.camera_scalars.len() <= j {
                        self.camera_scalars.resize(j + 1, None);
                    }
                    &mut self.camera_scalars[j]
                }
                _ => &mut none,
            };
            self.eta = step.scatter(
                &mut self.state,
                &mut self.rad,
                (path.get(i - 1), v, path.get(i + 1)),
                v.delta && !at_connection,
                self.eta,
                scalar,
            );
        }
        ratios_at_sensor(&self.state, &self.rad, scene, path, stokes)
    }
}

/// The ratios of a path with no scattering vertex (emitter → sensor: the polarised sky seen
/// directly). Unscattered light's intensity through the analyser depends on its polarisation only —
/// coherence matters where light scatters — so whatever the model it is walked with the
/// polarimetric state, which emits no beams: the same ratios to rounding (tested).
fn unscattered<const N: usize>(
    step: &Step<N>,
    path: &StrategyPath<N>,
    stokes: bool,
) -> [SampledSpectrum<N>; 4] {
    let (mut state, mut rad) = (Polarimetric::<N>::new(step.wl), Radiometric::new(step.wl));
    step.start(&mut state, &mut rad, path.get(0), path.get(1));
    ratios_at_sensor(&state, &rad, step.scene, path, stokes)
}

/// D_model/D_radiometric at the sensor, from the states arriving there (see [`Walker::ratios`]):
/// 0 where the radiometric walk is dark; S1…S3 only with `stokes` (else zeros after S0).
fn ratios_at_sensor<S: LightState<N>, const N: usize>(
    state: &S,
    rad: &Radiometric<N>,
    scene: &Scene,
    path: &StrategyPath<N>,
    stokes: bool,
) -> [SampledSpectrum<N>; 4] {
    let (full, scalar) = detect(state, rad, scene, path, stokes);
    let mut out = [SampledSpectrum::zero(); 4];
    let components = if stokes { 4 } else { 1 };
    for i in 0..N {
        if scalar[i] > 0.0 {
            for k in 0..components {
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
fn detect<S: LightState<N>, const N: usize>(
    state: &S,
    rad: &Radiometric<N>,
    scene: &Scene,
    path: &StrategyPath<N>,
    stokes: bool,
) -> ([SampledSpectrum<N>; 4], SampledSpectrum<N>) {
    let n = path.len();
    let scalar = rad.detect(None);
    let travel = (path.get(n - 1).p - path.get(n - 2).p)
        .normalize()
        .as_dvec3();
    if stokes {
        let s = state.detect_stokes(&scene.camera.image_frame(travel));
        return (analysed(scene, s), scalar);
    }
    let mut out = [SampledSpectrum::zero(); 4];
    out[0] = match scene.camera.analyser {
        Some(a) => {
            let frame = scene.camera.image_frame(travel);
            let through = state.detect(Some((&a.polariser, &frame)));
            let w = a.intensity as f32;
            // (A full-strength analyser passes only the analysed light: the same sum, as the
            // detected values are finite.)
            if w == 1.0 {
                through
            } else {
                state.detect(None) * (1.0 - w) + through * w
            }
        }
        None => state.detect(None),
    };
    (out, scalar)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use plt_geometry::Ray;
    use plt_materials::wave::model::Model;
    use plt_materials::wave::Coherent;
    use plt_spectrum::SampledWavelengths;
    use std::path::Path;

    /// A glass sphere (radius 1, index `ior`, in vacuum: `extIOR` 1, not Mitsuba's default air) between
    /// an area light at z = 3 and the camera side.
    fn glass_scene(ior: f64) -> Scene {
        let xml = format!(
            r#"<scene version="0.6.0">
            <integrator type="bdpt_plt"><string name="model" value="coherent"/></integrator>
            <sensor type="perspective"><transform name="toWorld"><lookat origin="0,0,-3" target="0,0,0" up="0,1,0"/></transform>
                <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>
            <shape type="sphere"><float name="radius" value="1"/><bsdf type="dielectric"><float name="intIOR" value="{ior}"/><float name="extIOR" value="1"/></bsdf></shape>
            <shape type="rectangle"><transform name="toWorld"><rotate x="1" angle="180"/><translate z="3"/></transform>
                <emitter type="area"><spectrum name="radiance" value="1"/></emitter></shape>
            </scene>"#
        );
        let tree = plt_xml::load_str(&xml, Path::new("t.xml"), &Default::default()).unwrap();
        Scene::build(&tree).unwrap()
    }

    /// A camera ray that escapes to the polarised sky (s = 0, t = 2: no scattering vertex) is walked
    /// with the polarimetric state whatever the model; its ratios are the coherent beams' to f32
    /// rounding, through a polariser at several angles, half-strength, and into Stokes layers.
    #[test]
    fn unscattered_sky_light_gives_the_coherent_walks_ratios() {
        let sky = |analyser: &str| {
            let xml = format!(
                r#"<scene version="0.6.0">
                <integrator type="bdpt_plt"><string name="model" value="coherent"/></integrator>
                <sensor type="perspective">{analyser}
                    <transform name="toWorld"><lookat origin="0,0,0" target="0,0.5,-1" up="0,1,0"/></transform>
                    <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film></sensor>
                <emitter type="sky"><vector name="sunDirection" x="0.3" y="1" z="0.2"/></emitter>
                </scene>"#
            );
            let tree = plt_xml::load_str(&xml, Path::new("t.xml"), &Default::default()).unwrap();
            Scene::build(&tree).unwrap()
        };
        let wl = SampledWavelengths::<4>::sample_uniform(0.6);
        let one = SampledSpectrum::splat(1.0);
        let mut compared = 0;
        for analyser in [
            "",
            r#"<float name="polarizer" value="0"/>"#,
            r#"<float name="polarizer" value="70"/>"#,
            r#"<float name="polarizer" value="-35"/><float name="polarizerIntensity" value="0.5"/>"#,
        ] {
            let scene = sky(analyser);
            let solve = Solve::new(&scene, Model::Coherent, 1.0, 1e-3);
            for dir in [
                Vec3::new(0.0, 0.5, -1.0),
                Vec3::new(0.4, 0.2, -1.0),
                Vec3::new(-0.3, 0.9, -0.4),
            ] {
                let dir = dir.normalize();
                let camera = [
                    Vertex::camera(Vec3::ZERO, dir, one),
                    Vertex::escaped(Vec3::ZERO, dir, one, 1.0),
                ];
                let path = StrategyPath {
                    light: &[],
                    camera: &camera,
                    s: 0,
                    t: 2,
                    sampled: None,
                };
                assert!(!solve.depolarised(&path), "the sky is polarised");
                for stokes in [false, true] {
                    let got = Walker::<Coherent<4>, 4>::new(&wl)
                        .ratios(&solve, &scene, &wl, &path, stokes);
                    // The walk as the coherent state takes it.
                    let step = Step {
                        scene: &scene,
                        wl: &wl,
                        solve: &solve,
                    };
                    let (mut state, mut rad) = (Coherent::<4>::new(&wl), Radiometric::new(&wl));
                    step.start(&mut state, &mut rad, path.get(0), path.get(1));
                    let want = ratios_at_sensor(&state, &rad, &scene, &path, stokes);
                    for k in 0..4 {
                        for i in 0..4 {
                            let (g, w) = (got[k][i], want[k][i]);
                            assert!(
                                (g - w).abs() <= 1e-6 * w.abs().max(1e-3),
                                "{analyser} {dir} S{k}: {g} vs {w}"
                            );
                        }
                    }
                    assert!(want[0][0] > 0.0 && want[0][0].is_finite());
                    compared += 1;
                }
            }
        }
        assert_eq!(compared, 24);
    }

    #[test]
    fn a_beam_inside_glass_travels_r_by_distance_over_the_index() {
        // Light → sphere entry (z = 1) → exit (z = −1) → lens (z = −3) along the axis: r = 2 + 2/η + 2.
        for ior in [1.5, 2.4, 1.0] {
            let scene = glass_scene(ior);
            let wl = SampledWavelengths::<4>::sample_uniform(0.3);
            let down = Vec3::new(0.0, 0.0, -1.0);
            let hit = |z: f32| {
                scene
                    .geometry
                    .intersect(&Ray::new(Vec3::new(0.0, 0.0, z), down))
                    .expect("hit")
            };
            let one = SampledSpectrum::splat(1.0);
            let light_index = scene.emitters.area_light(1).expect("the rectangle emits") as u32;
            let light = [
                Vertex::light(light_index, Vec3::new(0.0, 0.0, 3.0), down, one, 1.0),
                Vertex::surface(&scene, &hit(2.0), -down, one, 1.0),
                Vertex::surface(&scene, &hit(0.0), -down, one, 1.0),
            ];
            let mut light = light;
            for v in &mut light[1..] {
                v.delta = true;
            }
            let camera = [Vertex::camera(Vec3::new(0.0, 0.0, -3.0), -down, one)];
            let path = StrategyPath {
                light: &light,
                camera: &camera,
                s: 3,
                t: 1,
                sampled: None,
            };
            let solve = Solve::new(&scene, Model::Coherent, 1.0, 1e-3);
            let mut w = Walker::<Coherent<4>, 4>::new(&wl);
            let f = w.ratios(&solve, &scene, &wl, &path, false);
            // (The f32 hit points lie within ~1e−4 of the axis points: measure their distances.)
            let d = |a: &Vertex<4>, b: &Vertex<4>| (b.p - a.p).length() as f64;
            let want =
                d(&light[0], &light[1]) + d(&light[1], &light[2]) / ior + d(&light[2], &camera[0]);
            assert!((want - (4.0 + 2.0 / ior)).abs() < 1e-3);
            for b in &w.state.beams {
                // (The index is read as f32: 1e−7 relative.)
                assert!((b.r - want).abs() < 1e-6, "η {ior}: r {} vs {want}", b.r);
            }
            assert!(f[0].0.iter().all(|v| v.is_finite()), "{f:?}");
        }
    }
}
