//! The light state: what a path carries from the light to the sensor, as a type parameter of the
//! integrators (architecture: "light state as a type parameter").
//!
//! `bdpt_plt` samples both subpaths with the scalar envelopes and then *solves* each connected path
//! forwards, from the emitter to the sensor (plt-spec §7): the state is emitted, propagated over each
//! segment, scattered at each vertex and finally detected. The steps are the same for every model;
//! what the state holds is not:
//!
//! | state | per wavelength | scatter | cost |
//! |---|---|---|---|
//! | [`Radiometric`] | radiance | the wave BSDF's scalar, maximally incoherent value | one multiply |
//! | [`Coherent`] | a [`Beam`]: Stokes in its frame, θx, θy, r, σzz | the full wave BSDF (Stokes through the Mueller pBSDF, shape matrices by Eq. 20) | ≈ 1–10 µs |
//!
//! A state is mutated in place (`&mut self`): a [`Coherent`] of 16 beams is 3 KiB, so integrators keep
//! one per thread in their scratch and never pass it by value per vertex. Nothing here allocates.
//!
//! Units: distances in metres (the integrator multiplies scene distances by its `sceneUnit`), angles in
//! radians, directions in world space. Scattering takes the vertex's shading frame
//! ([`WaveVertex::frame`], plt-beam's `f64` frame built from the `f32` shading frame by
//! [`crate::Frame::to_beam`]) and the two directions at the vertex: `to_light` (ŝ, toward the previous
//! vertex on the light side) and `to_sensor` (r̂, the scattered direction).

use super::polarised::Polarised;
use super::{WaveBsdf, WaveContext};
use glam::DVec3;
use plt_beam::frame::double_angle;
use plt_beam::{Beam, Frame as BeamFrame, Mueller, Stokes};
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// An ideal linear analyser at angle `theta` (radians) in the sensor frame, with its Mueller matrix
/// M_P(θ) prepared once: the sensor's polariser is the same for every path, so its trigonometry is
/// not redone per detection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearAnalyser {
    pub theta: f64,
    pub mueller: Mueller,
}

impl LinearAnalyser {
    pub fn new(theta: f64) -> Self {
        Self {
            theta,
            mueller: Mueller::linear_polariser(theta),
        }
    }
}

/// How an emitter's light starts (plt-spec §3): a small radiator of area `A` into solid angle `Ω`, or a
/// distant source of area `source_area` at `distance`. Only the shape matrices depend on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Coherence {
    /// Area and point emitters: θ = (2πΩ/A) I, r = 0.
    Radiator { area_m2: f64, omega_sr: f64 },
    /// Directional, envmap, sun, sky: θ = ((2π)²/source_area) I, r = distance.
    Distant {
        distance_m: f64,
        source_area_m2: f64,
    },
}

impl Default for Coherence {
    fn default() -> Self {
        Coherence::Radiator {
            area_m2: plt_beam::beam::DEFAULT_AREA_M2,
            omega_sr: plt_beam::beam::DEFAULT_OMEGA_SR,
        }
    }
}

/// A scattering vertex as the forward walk sees it.
#[derive(Clone, Copy, Debug)]
pub struct WaveVertex {
    /// The shading frame (x̂ = normalised ∂p/∂u, ẑ = shading normal), world space.
    pub frame: BeamFrame,
    /// Unit direction toward the light side (ŝ), world space.
    pub to_light: DVec3,
    /// Unit scattered direction toward the sensor side (r̂), world space.
    pub to_sensor: DVec3,
    /// The sampled lobe was a Dirac delta (mirror, Snell, pass-through): the delta's value is applied
    /// as f·|cos θo| = its weight, exactly like a classical delta [`crate::BsdfSample`].
    pub delta: bool,
}

/// The forward light state; see the module documentation.
pub trait LightState<const N: usize>: Send + Sync + Sized + 'static {
    /// The model's name ("radiometric", "coherent"), for logs and statistics.
    const NAME: &'static str;

    /// [`LightState::propagate`] reads its distance and medium index (else it does nothing, and a
    /// walk need not find the medium each segment lies in).
    const PROPAGATES: bool = true;

    /// A dark state at the given wavelengths (allocate once per thread, then [`LightState::emit`]).
    fn new(wl: &SampledWavelengths<N>) -> Self;

    /// Starts the walk at an emitter: unpolarised radiance `le` leaving along `dir` (world, unit).
    fn emit(
        &mut self,
        wl: &SampledWavelengths<N>,
        le: &SampledSpectrum<N>,
        dir: DVec3,
        coherence: Coherence,
    );

    /// Free propagation over `distance_m` metres in a medium of index `eta` (radiance is constant).
    fn propagate(&mut self, distance_m: f64, eta: f64);

    /// Sets the longitudinal coherence σzz (m) of freshly emitted light (states without one ignore
    /// it).
    fn set_sigma_zz(&mut self, _sigma_zz_m: f64) {}

    /// Makes freshly emitted light partially linearly polarised: degree `degree` per wavelength,
    /// electric field along `axis` (world, unit, transverse), S0 unchanged (states without
    /// polarisation ignore it).
    fn polarise(&mut self, _degree: &SampledSpectrum<N>, _axis: DVec3) {}

    /// Scatters through `bsdf` at `v`: the state becomes f·(state), f without the cosine (the
    /// integrator applies cosines, pdfs and MIS through [`LightState::scale`]).
    fn scatter(&mut self, bsdf: &WaveBsdf, v: &WaveVertex, ctx: &WaveContext<N>);

    /// [`LightState::scatter`] of this state and of the radiometric state `rad` that walks beside it
    /// (`bdpt_plt`'s ratio D_model/D_radiometric), each as by itself — bit for bit, except that a
    /// grating's envelope is taken at the f64 directions — with what both evaluations need computed
    /// once ([`WaveBsdf::scatter_beams_scalar`]). Returns the factor `rad` was multiplied by;
    /// `known` is that factor where the caller holds it from an earlier call at the same vertex and
    /// directions (then it need not be evaluated again: the same result, bit for bit).
    fn scatter_beside(
        &mut self,
        rad: &mut Radiometric<N>,
        bsdf: &WaveBsdf,
        v: &WaveVertex,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        self.scatter(bsdf, v, ctx);
        let f = known
            .copied()
            .unwrap_or_else(|| Radiometric::factor(bsdf, v, ctx));
        rad.0 *= f;
        f
    }

    /// Multiplies by a model-independent factor per wavelength (cos/pdf, MIS weight, roulette).
    fn scale(&mut self, k: &SampledSpectrum<N>);

    /// What the sensor records: S₀ per wavelength after an optional ideal linear analyser (its angle
    /// in the frame `sensor_frame`, whose ẑ is the arriving direction).
    fn detect(&self, analyser: Option<(&LinearAnalyser, &BeamFrame)>) -> SampledSpectrum<N>;

    /// The arriving Stokes vector per wavelength in `frame` (ẑ = the arriving direction): S0…S3.
    /// A state without polarisation holds unpolarised light, (S0, 0, 0, 0).
    fn detect_stokes(&self, _frame: &BeamFrame) -> [SampledSpectrum<N>; 4] {
        let z = SampledSpectrum::zero();
        [self.detect(None), z, z, z]
    }
}

/// Classical spectral radiance: one value per wavelength; scattering multiplies by the wave BSDF's
/// scalar, unpolarised, maximally incoherent value ([`WaveBsdf::eval_scalar`]). An analyser transmits
/// ½ of unpolarised light.
#[derive(Clone, Copy, Debug)]
pub struct Radiometric<const N: usize>(pub SampledSpectrum<N>);

impl<const N: usize> LightState<N> for Radiometric<N> {
    const NAME: &'static str = "radiometric";
    const PROPAGATES: bool = false;

    fn new(_wl: &SampledWavelengths<N>) -> Self {
        Radiometric(SampledSpectrum::zero())
    }

    #[inline]
    fn emit(&mut self, _: &SampledWavelengths<N>, le: &SampledSpectrum<N>, _: DVec3, _: Coherence) {
        self.0 = *le;
    }

    #[inline]
    fn propagate(&mut self, _distance_m: f64, _eta: f64) {}

    #[inline]
    fn scatter(&mut self, bsdf: &WaveBsdf, v: &WaveVertex, ctx: &WaveContext<N>) {
        self.0 *= Self::factor(bsdf, v, ctx);
    }

    #[inline]
    fn scale(&mut self, k: &SampledSpectrum<N>) {
        self.0 *= *k;
    }

    #[inline]
    fn detect(&self, analyser: Option<(&LinearAnalyser, &BeamFrame)>) -> SampledSpectrum<N> {
        match analyser {
            Some(_) => self.0 * 0.5,
            None => self.0,
        }
    }
}

impl<const N: usize> Radiometric<N> {
    /// What scattering at `v` multiplies the radiance by: the scalar value at the f32 local
    /// directions.
    #[inline]
    fn factor(bsdf: &WaveBsdf, v: &WaveVertex, ctx: &WaveContext<N>) -> SampledSpectrum<N> {
        let s = v.frame.to_local(v.to_light).as_vec3();
        let r = v.frame.to_local(v.to_sensor).as_vec3();
        bsdf.eval_scalar(s, r, v.delta, ctx)
    }
}

/// Partially coherent, polarised light: one [`Beam`] per wavelength (world-space frames).
#[derive(Clone, Debug)]
pub struct Coherent<const N: usize> {
    pub beams: [Beam; N],
}

impl<const N: usize> LightState<N> for Coherent<N> {
    const NAME: &'static str = "coherent";

    fn new(wl: &SampledWavelengths<N>) -> Self {
        let beams = std::array::from_fn(|i| {
            Beam::emitted(
                wl.lambda(i) as f64 * 1e-9,
                0.0,
                BeamFrame::default(),
                0.0,
                0.0,
            )
        });
        Coherent { beams }
    }

    fn emit(
        &mut self,
        wl: &SampledWavelengths<N>,
        le: &SampledSpectrum<N>,
        dir: DVec3,
        coherence: Coherence,
    ) {
        let frame = BeamFrame::from_z(dir);
        for (i, b) in self.beams.iter_mut().enumerate() {
            let lambda = wl.lambda(i) as f64 * 1e-9;
            let l = le[i] as f64;
            *b = match coherence {
                Coherence::Radiator { area_m2, omega_sr } => {
                    Beam::emitted(lambda, l, frame, area_m2, omega_sr)
                }
                Coherence::Distant {
                    distance_m,
                    source_area_m2,
                } => Beam::distant(lambda, l, frame, distance_m, source_area_m2),
            };
        }
    }

    #[inline]
    fn propagate(&mut self, distance_m: f64, eta: f64) {
        for b in &mut self.beams {
            b.propagate(distance_m, eta);
        }
    }

    fn set_sigma_zz(&mut self, sigma_zz_m: f64) {
        for b in &mut self.beams {
            b.sigma_zz = sigma_zz_m;
        }
    }

    fn polarise(&mut self, degree: &SampledSpectrum<N>, axis: DVec3) {
        // The beams of a walk share their frame: one double angle for all of them.
        let mut last: Option<(BeamFrame, (f64, f64))> = None;
        // The previous beam's frame, degree, S0 and polarisation: a beam that shares all three
        // (emitted light of one radiance, a degree the same at every wavelength) takes its
        // polarisation as set_stokes gave it there, without setting it again.
        let mut done: Option<(BeamFrame, f32, f64, [f64; 4])> = None;
        for (i, b) in self.beams.iter_mut().enumerate() {
            if let Some((f, p, s0, [lx, ly, chi, vs])) = done {
                if f == b.frame && p == degree[i] && s0 == b.radiance() {
                    (b.lx, b.ly, b.chi, b.varsigma) = (lx, ly, chi, vs);
                    continue;
                }
            }
            // The axis at angle ψ from the beam's x̂: S = S0 (1, p cos 2ψ, p sin 2ψ, 0), with the
            // double angle from the projections (a, b) = ρ (cos ψ, sin ψ), no trigonometry.
            let (cs, sn) = match last {
                Some((f, r)) if f == b.frame => r,
                _ => {
                    let r = double_angle(axis.dot(b.frame.x), axis.dot(b.frame.y));
                    last = Some((b.frame, r));
                    r
                }
            };
            let p = (degree[i] as f64).clamp(0.0, 1.0);
            let s0 = b.radiance();
            b.set_stokes(Stokes::new(s0, s0 * p * cs, s0 * p * sn, 0.0));
            done = Some((b.frame, degree[i], s0, [b.lx, b.ly, b.chi, b.varsigma]));
        }
    }

    fn scatter(&mut self, bsdf: &WaveBsdf, v: &WaveVertex, ctx: &WaveContext<N>) {
        self.in_local_frame(v, |beams, s, r| {
            bsdf.scatter_beams(beams, s, r, v.delta, ctx)
        });
    }

    fn scatter_beside(
        &mut self,
        rad: &mut Radiometric<N>,
        bsdf: &WaveBsdf,
        v: &WaveVertex,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        // The radiometric state's factor: eval_scalar at the f32 local directions, which is what
        // scatter_beams_known returns (a grating's envelope at the f64 ones).
        let f = self.in_local_frame(v, |beams, s, r| {
            bsdf.scatter_beams_known(beams, s, r, v.delta, ctx, known)
        });
        rad.0 *= f;
        f
    }

    #[inline]
    fn scale(&mut self, k: &SampledSpectrum<N>) {
        for (i, b) in self.beams.iter_mut().enumerate() {
            let s = b.stokes();
            b.set_stokes(Stokes(s.0 * k[i] as f64));
        }
    }

    fn detect_stokes(&self, frame: &BeamFrame) -> [SampledSpectrum<N>; 4] {
        let mut out = [SampledSpectrum::zero(); 4];
        let mut to_frame = FrameRotations::default();
        for (i, b) in self.beams.iter().enumerate() {
            let s = to_frame.of(&b.frame, frame, b.stokes()).0;
            if s.is_finite() {
                for (k, v) in [s.x, s.y, s.z, s.w].into_iter().enumerate() {
                    out[k][i] = v as f32;
                }
            }
        }
        out
    }

    fn detect(&self, analyser: Option<(&LinearAnalyser, &BeamFrame)>) -> SampledSpectrum<N> {
        let mut out = SampledSpectrum::zero();
        // The analyser and the rotation into its frame are the same for every beam of a frame.
        let mut to_frame = FrameRotations::default();
        for (i, b) in self.beams.iter().enumerate() {
            let s0 = match analyser {
                // Only S0 of the analysed light: the first row of its matrix (glam's sum, in order).
                Some((a, frame)) => {
                    let v = to_frame.of(&b.frame, frame, b.stokes()).0;
                    let m = &a.mueller.0;
                    m.x_axis.x * v.x + m.y_axis.x * v.y + m.z_axis.x * v.z + m.w_axis.x * v.w
                }
                None => b.radiance(),
            };
            out[i] = if s0.is_finite() {
                s0.max(0.0) as f32
            } else {
                0.0
            };
        }
        out
    }
}

/// The double angle (cos 2φ, sin 2φ) from a beam's frame to a detector's (Eq. 58–59), from the
/// frames' projections ([`BeamFrame::double_angle_to`], no trigonometric function), computed once
/// per distinct beam frame: the beams of a walk share their frame, so every beam after the first
/// reuses it.
#[derive(Default)]
struct FrameRotations {
    last: Option<(BeamFrame, (f64, f64))>,
}

impl FrameRotations {
    /// `stokes` (in `from`) re-expressed in `to`.
    #[inline]
    fn of(&mut self, from: &BeamFrame, to: &BeamFrame, stokes: Stokes) -> Stokes {
        let rotation = match &self.last {
            Some((f, r)) if f == from => *r,
            _ => {
                let r = from.double_angle_to(to);
                self.last = Some((*from, r));
                r
            }
        };
        stokes.rotated_by(rotation)
    }
}

impl<const N: usize> Coherent<N> {
    /// Runs `scatter(beams, ŝ, r̂)` with the beams and directions in `v`'s local frame.
    #[inline]
    fn in_local_frame<T>(
        &mut self,
        v: &WaveVertex,
        scatter: impl FnOnce(&mut [Beam; N], DVec3, DVec3) -> T,
    ) -> T {
        let s = v.frame.to_local(v.to_light);
        let r = v.frame.to_local(v.to_sensor);
        convert_frames(&mut self.beams, |f| frame_to_local(&v.frame, f));
        let out = scatter(&mut self.beams, s, r);
        convert_frames(&mut self.beams, |f| frame_to_world(&v.frame, f));
        out
    }
}

/// Replaces every beam's frame by `convert(frame)`, converting each distinct frame once: the beams
/// of a walk share their frame (bit for bit the same result as converting each).
#[inline]
fn convert_frames<const N: usize>(
    beams: &mut [Beam; N],
    convert: impl Fn(&BeamFrame) -> BeamFrame,
) {
    let mut last: Option<(BeamFrame, BeamFrame)> = None;
    for b in beams.iter_mut() {
        let out = match last {
            Some((from, to)) if from == b.frame => to,
            _ => {
                let to = convert(&b.frame);
                last = Some((b.frame, to));
                to
            }
        };
        b.frame = out;
    }
}

/// Polarised, coherence-blind light: one frame and a Stokes vector per wavelength
/// ([`Polarised`]), never propagated (the polarimetric model is chosen only where no material's
/// evaluation depends on the incident coherence, `model.rs`). Scattering is the full Mueller
/// evaluation ([`WaveBsdf::scatter_polarised`]), so intensity follows the polarisation along the
/// path; it is the value of [`Coherent`] beams with zero shape matrices, without their per-beam
/// frames, shapes and transcendental frame angles.
#[derive(Clone, Debug)]
pub struct Polarimetric<const N: usize>(pub Polarised<N>);

impl<const N: usize> Polarimetric<N> {
    /// Runs `scatter(light, ŝ, r̂)` with the light and directions in `v`'s local frame.
    #[inline]
    fn in_local_frame<T>(
        &mut self,
        v: &WaveVertex,
        scatter: impl FnOnce(&mut Polarised<N>, DVec3, DVec3) -> T,
    ) -> T {
        let s = v.frame.to_local(v.to_light);
        let r = v.frame.to_local(v.to_sensor);
        self.0.frame = frame_to_local(&v.frame, &self.0.frame);
        let out = scatter(&mut self.0, s, r);
        self.0.frame = frame_to_world(&v.frame, &self.0.frame);
        out
    }
}

impl<const N: usize> LightState<N> for Polarimetric<N> {
    const NAME: &'static str = "polarimetric";
    const PROPAGATES: bool = false;

    fn new(_wl: &SampledWavelengths<N>) -> Self {
        Polarimetric(Polarised::dark())
    }

    fn emit(
        &mut self,
        _wl: &SampledWavelengths<N>,
        le: &SampledSpectrum<N>,
        dir: DVec3,
        coherence: Coherence,
    ) {
        let frame = BeamFrame::from_z(dir);
        // The path length a coherence-blind beam starts with (the distance of a distant source).
        let r_m = match coherence {
            Coherence::Radiator { .. } => 0.0,
            Coherence::Distant {
                distance_m,
                source_area_m2,
            } => Beam::distant(550e-9, 0.0, frame, distance_m, source_area_m2).r,
        };
        let light = &mut self.0;
        light.frame = frame;
        light.r_m = r_m;
        for (st, l) in light.stokes.iter_mut().zip(le.0) {
            *st = Stokes::unpolarised((l as f64).max(0.0));
        }
    }

    #[inline]
    fn propagate(&mut self, _distance_m: f64, _eta: f64) {}

    fn set_sigma_zz(&mut self, sigma_zz_m: f64) {
        self.0.sigma_zz_m = sigma_zz_m;
    }

    fn polarise(&mut self, degree: &SampledSpectrum<N>, axis: DVec3) {
        // The axis at angle ψ from x̂: S = S0 (1, p cos 2ψ, p sin 2ψ, 0), (cos 2ψ, sin 2ψ) from
        // the projections (one for every wavelength).
        let f = &self.0.frame;
        let axis_frame = BeamFrame::new(axis, f.z.cross(axis), f.z);
        let (cs, sn) = f.double_angle_to(&axis_frame);
        for (i, st) in self.0.stokes.iter_mut().enumerate() {
            let p = (degree[i] as f64).clamp(0.0, 1.0);
            let s0 = st.0.x;
            *st = Stokes::new(s0, s0 * p * cs, s0 * p * sn, 0.0);
        }
    }

    #[inline]
    fn scatter(&mut self, bsdf: &WaveBsdf, v: &WaveVertex, ctx: &WaveContext<N>) {
        self.in_local_frame(v, |light, s, r| {
            bsdf.scatter_polarised(light, s, r, v.delta, ctx)
        });
    }

    #[inline]
    fn scatter_beside(
        &mut self,
        rad: &mut Radiometric<N>,
        bsdf: &WaveBsdf,
        v: &WaveVertex,
        ctx: &WaveContext<N>,
        _known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        // (`known` is not used: the scalar is evaluated with the Mueller matrices.)
        let f = self.in_local_frame(v, |light, s, r| {
            bsdf.scatter_polarised(light, s, r, v.delta, ctx)
        });
        rad.0 *= f;
        f
    }

    #[inline]
    fn scale(&mut self, k: &SampledSpectrum<N>) {
        for (st, k) in self.0.stokes.iter_mut().zip(k.0) {
            *st = Stokes(st.0 * k as f64);
        }
    }

    fn detect(&self, analyser: Option<(&LinearAnalyser, &BeamFrame)>) -> SampledSpectrum<N> {
        let light = &self.0;
        // One rotation into the analyser's frame and one polariser for every wavelength.
        let through = analyser.map(|(a, frame)| (light.frame.double_angle_to(frame), a.mueller));
        let mut out = SampledSpectrum::zero();
        for (i, st) in light.stokes.iter().enumerate() {
            let s0 = match &through {
                Some((rotation, m)) => m.apply(st.rotated_by(*rotation)).0.x,
                None => st.0.x,
            };
            out[i] = if s0.is_finite() {
                s0.max(0.0) as f32
            } else {
                0.0
            };
        }
        out
    }

    fn detect_stokes(&self, frame: &BeamFrame) -> [SampledSpectrum<N>; 4] {
        let light = &self.0;
        let rotation = light.frame.double_angle_to(frame);
        let mut out = [SampledSpectrum::zero(); 4];
        for (i, st) in light.stokes.iter().enumerate() {
            let s = st.rotated_by(rotation).0;
            if s.is_finite() {
                for (k, v) in [s.x, s.y, s.z, s.w].into_iter().enumerate() {
                    out[k][i] = v as f32;
                }
            }
        }
        out
    }
}

/// `f` (world axes) expressed in the coordinates of `m`.
#[inline]
pub fn frame_to_local(m: &BeamFrame, f: &BeamFrame) -> BeamFrame {
    BeamFrame {
        x: m.to_local(f.x),
        y: m.to_local(f.y),
        z: m.to_local(f.z),
    }
}

/// The inverse of [`frame_to_local`].
#[inline]
pub fn frame_to_world(m: &BeamFrame, f: &BeamFrame) -> BeamFrame {
    BeamFrame {
        x: m.to_world(f.x),
        y: m.to_world(f.y),
        z: m.to_world(f.z),
    }
}
