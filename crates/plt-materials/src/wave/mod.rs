//! Wave BSDFs: the materials of `bdpt_plt` (plt-spec §4–§6), built from the same `<bsdf>` elements as
//! the classical ones, so that a scene does not change when its integrator does.
//!
//! # The interface
//! Per wavelength a [`WaveBsdf`] offers
//! 1. the scalar, maximally incoherent **envelope** (plt-spec §4, Eqs. 23–24: the incident coherence
//!    replaced by σ²_min I): [`WaveBsdf::eval`], [`WaveBsdf::sample`], [`WaveBsdf::pdf`] with exactly the
//!    classical [`crate::Bsdf`] conventions (local frame, `wi` toward the previous vertex, `f` without the
//!    cosine, [`crate::TransportMode`]), usable from either end of a path, so that the bdpt subpath
//!    machinery runs on it unchanged; `plt chi2` tests it like any BSDF;
//! 2. the **full evaluation** on beams travelling from the light, [`WaveBsdf::scatter_beams`]: the
//!    scattered Stokes radiance through the Mueller pBSDF in the right frames, and the scattered shape
//!    matrices (Eq. 20 with the frame rule θ′ = Rᵀθ R), everything the forward walk of
//!    [`state::LightState`] needs to continue the beam;
//! 3. its scalar counterpart [`WaveBsdf::eval_scalar`] for the radiometric state.
//!
//! Envelope and full evaluation are physical values of light going from ŝ (toward the light) to r̂
//! (toward the sensor). The envelope maps (`wi`, `wo`) to (ŝ, r̂) by the transport mode: radiance
//! (camera subpaths) ŝ = `wo`, importance (light subpaths) ŝ = `wi`. Diffraction is not reciprocal
//! (plt-spec §7), so both orders matter.
//!
//! # Frames and angles (every plugin)
//! Angles and axes on a surface are given in its **shading frame**: x̂ = the normalised ∂p/∂u (for a
//! `rectangle`, the shape's local +x), ẑ = the shading normal, ŷ = ẑ × x̂ (right-handed). `theta` turns
//! from x̂ toward ŷ. The frame is geometric: it is never flipped toward the side the light comes from
//! (two-sided materials turn it by π about x̂, a proper rotation, so Stokes handedness survives). The f32
//! shading frame of the integrators relates to plt-beam's f64 frames by [`crate::Frame::to_beam`]
//! (s → x̂, t → ŷ, n → ẑ, re-orthonormalised in f64); integrators must build it with
//! [`crate::Frame::from_normal_tangent`] for wave materials.
//!
//! # Delta lobes
//! Mirror, Snell and pass-through lobes are Dirac deltas. As for a classical delta
//! [`crate::BsdfSample`], their value in `scatter_beams`/`eval_scalar` (with `delta = true`) is
//! `R/|cos θo|`, R the lobe's reflectance (Mueller matrix for beams), so that the integrator's
//! `|cos θo|/pdf` with pdf = the lobe's selection probability gives the sample weight.
//!
//! # Plugins and the mapping of classical BSDFs
//! See [`build_wave_bsdf`] and [`describe`]: `conductor`/`dielectric` (with `q`, `sigma2`) are
//! Gaussian rough surfaces ([`gaussian`]); rough conductors and dielectrics map to Gaussian surfaces
//! whose lobe matches the microfacet width at 550 nm; `diffuse` is the ideal depolariser
//! ([`depolariser`]); `polarizer`/`retarder` are thin sheets ([`sheet`]); `thindielectric` is a thin
//! slab, birefringent or not ([`birefringent`]), with Gaussian-rough faces ([`birefringent_rough`]); `thinfilm` sums a film's internal reflections with
//! the light's coherence ([`thinfilm`]); `grating` diffracts into orders broadened by the light's
//! coherence ([`grating`]); wrappers wrap their wave
//! children ([`wrappers`]); the other classical lobes scatter as unpolarised, incoherent light
//! ([`incoherent`]).

pub mod apply;
pub mod birefringent;
pub mod birefringent_rough;
pub mod build;
mod coat_alphas;
pub mod coated;
pub mod depolariser;
pub mod disk_table;
pub mod envelope;
pub mod gaussian;
pub mod grating;
pub mod grating_orders;
pub mod incoherent;
mod last;
pub mod model;
pub mod polarised;
pub mod prefix;
pub mod scale_mixture;
pub mod sheet;
pub mod state;
pub mod thinfilm;
pub mod thinfilm_plastic;
pub mod wrappers;

#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_birefringent;
#[cfg(test)]
mod tests_birefringent_rough;
#[cfg(test)]
mod tests_coated;
#[cfg(test)]
mod tests_full_energy;
#[cfg(test)]
mod tests_grating;
#[cfg(test)]
mod tests_grating_rough;
#[cfg(test)]
mod tests_kcorrelation;
#[cfg(test)]
mod tests_polarised;
#[cfg(test)]
mod tests_thinfilm;
#[cfg(test)]
mod tests_thinfilm_plastic;
#[cfg(test)]
mod tests_twosided;

pub use build::{build_wave_bsdf, describe, WaveSettings};
pub use state::{
    Coherence, Coherent, LightState, LinearAnalyser, Polarimetric, Radiometric, WaveVertex,
};

use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DVec3, Vec2, Vec3};
use plt_beam::Beam;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};

/// What the full evaluation needs besides the directions: texture coordinates and wavelengths.
#[derive(Clone, Copy, Debug)]
pub struct WaveContext<'a, const N: usize> {
    pub uv: Vec2,
    pub wl: &'a SampledWavelengths<N>,
}

impl<'a, const N: usize> WaveContext<'a, N> {
    pub fn new(uv: Vec2, wl: &'a SampledWavelengths<N>) -> Self {
        WaveContext { uv, wl }
    }

    /// The classical context at the same point (radiance mode).
    pub fn bsdf(&self) -> BsdfContext<'a, N> {
        BsdfContext::new(self.uv, self.wl)
    }
}

/// A render-time wave BSDF (closed enum, `match` dispatch).
#[derive(Clone, Debug)]
pub enum WaveBsdf {
    /// `diffuse`: Lambertian ideal depolariser.
    Depolariser(depolariser::Depolariser),
    /// `conductor`, `dielectric` (and the mapped rough ones): Gaussian rough surfaces.
    Gaussian(Box<gaussian::GaussianInterface>),
    /// `polarizer`, `retarder`: thin sheets transmitting straight through.
    Sheet(crate::bsdf::sheet::Sheet),
    /// `null`: invisible.
    Null,
    /// A classical lobe scattering unpolarised, incoherent light (phong, ward, roughdiffuse, ...).
    Incoherent(incoherent::Incoherent),
    /// `plastic`, `roughplastic`: a dielectric coat over an ideal depolariser.
    Coated(Box<coated::Coated>),
    /// `thindielectric`: a thin slab, birefringent or not, all internal reflections.
    ThinDielectric(Box<birefringent::WaveThinDielectric>),
    /// `thinfilm`: a film on a conductor, dielectric or plastic, all internal reflections with the light's coherence.
    ThinFilm(Box<thinfilm::WaveThinFilm>),
    /// `grating`: diffraction orders on a smooth or rough base, each broadened by the light's coherence.
    Grating(Box<grating::WaveGrating>),
    /// `twosided`, `mask`, `mixturebsdf`/`blendbsdf`, bump/normal maps: wrappers of wave children.
    Wrapper(Box<wrappers::Wrapper>),
}

impl WaveBsdf {
    /// Envelope `f(wi, wo)` without the cosine (classical conventions, see the module doc).
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            WaveBsdf::Depolariser(b) => b.eval(wi, wo, ctx),
            WaveBsdf::Gaussian(b) => b.eval(wi, wo, ctx),
            WaveBsdf::Sheet(_) | WaveBsdf::Null => SampledSpectrum::zero(),
            WaveBsdf::Incoherent(b) => b.eval(wi, wo, ctx),
            WaveBsdf::Coated(b) => b.eval(wi, wo, ctx),
            WaveBsdf::ThinDielectric(b) => b.eval(wi, wo, ctx),
            WaveBsdf::ThinFilm(b) => b.eval(wi, wo, ctx),
            WaveBsdf::Grating(b) => b.eval(wi, wo, ctx),
            WaveBsdf::Wrapper(b) => b.eval(wi, wo, ctx),
        }
    }

    /// Samples the envelope: `u` picks a lobe, `u2` the direction.
    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        match self {
            WaveBsdf::Depolariser(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::Gaussian(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::Sheet(b) => b.wave_sample(wi),
            WaveBsdf::Null => BsdfSample::delta(
                -wi,
                SampledSpectrum::splat(1.0),
                1.0,
                BsdfFlags::NULL | BsdfFlags::TRANSMISSION,
                1.0,
            ),
            WaveBsdf::Incoherent(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::Coated(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::ThinDielectric(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::ThinFilm(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::Grating(b) => b.sample(wi, u, u2, ctx),
            WaveBsdf::Wrapper(b) => b.sample(wi, u, u2, ctx),
        }
    }

    /// Density of the non-delta part of [`WaveBsdf::sample`].
    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match self {
            WaveBsdf::Depolariser(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::Gaussian(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::Sheet(_) | WaveBsdf::Null => 0.0,
            WaveBsdf::Incoherent(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::Coated(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::ThinDielectric(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::ThinFilm(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::Grating(b) => b.pdf(wi, wo, ctx),
            WaveBsdf::Wrapper(b) => b.pdf(wi, wo, ctx),
        }
    }

    /// The union of the lobes' flags.
    #[inline]
    pub fn flags(&self) -> BsdfFlags {
        match self {
            WaveBsdf::Depolariser(_) => BsdfFlags::REFLECTION | BsdfFlags::DIFFUSE,
            WaveBsdf::Gaussian(b) => b.flags(),
            WaveBsdf::Sheet(_) | WaveBsdf::Null => {
                BsdfFlags::NULL | BsdfFlags::TRANSMISSION | BsdfFlags::DELTA
            }
            WaveBsdf::Incoherent(b) => b.bsdf.flags(),
            WaveBsdf::Coated(b) => b.flags(),
            WaveBsdf::ThinDielectric(b) => b.flags(),
            WaveBsdf::ThinFilm(b) => b.flags(),
            WaveBsdf::Grating(b) => b.flags(),
            WaveBsdf::Wrapper(b) => b.flags(),
        }
    }

    /// The scalar forward value (ŝ = `to_light`, r̂ = `to_sensor`, local frame) for unpolarised,
    /// maximally incoherent light: the radiometric state's scattering factor. `delta` selects the delta
    /// lobes (value R/|cos θo|) instead of the smooth ones.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        match self {
            WaveBsdf::Depolariser(b) => {
                if delta {
                    SampledSpectrum::zero()
                } else {
                    b.eval_forward(to_light, to_sensor, ctx)
                }
            }
            WaveBsdf::Gaussian(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
            WaveBsdf::Sheet(b) => b.eval_scalar(to_light, to_sensor, delta),
            WaveBsdf::Null => pass_through_scalar(to_light, to_sensor, delta),
            WaveBsdf::Incoherent(b) => b.eval_forward(to_light, to_sensor, delta, ctx),
            WaveBsdf::Coated(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
            WaveBsdf::ThinDielectric(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
            WaveBsdf::ThinFilm(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
            WaveBsdf::Grating(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
            WaveBsdf::Wrapper(b) => b.eval_scalar(to_light, to_sensor, delta, ctx),
        }
    }

    /// The full evaluation: each beam (local matter frame, travelling along −ŝ) is replaced by the
    /// scattered beam leaving along r̂: its Stokes vector is f applied to the incident one (f without
    /// the cosine; R/|cos θo| for `delta`), in the outgoing s/p frame (x̂ = s), with the scattered shape
    /// matrices; r (cumulative) and σzz are kept. Beams are dark afterwards when nothing scatters.
    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        to_light: DVec3,
        to_sensor: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        match self {
            WaveBsdf::Depolariser(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::Gaussian(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::Sheet(b) => b.scatter_beams(beams, to_light, to_sensor, delta),
            WaveBsdf::Null => {
                let k = pass_through_scalar::<N>(to_light.as_vec3(), to_sensor.as_vec3(), delta);
                for (i, b) in beams.iter_mut().enumerate() {
                    scale_beam(b, k[i] as f64);
                }
            }
            WaveBsdf::Incoherent(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::Coated(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::ThinDielectric(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::ThinFilm(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::Grating(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
            WaveBsdf::Wrapper(b) => b.scatter_beams(beams, to_light, to_sensor, delta, ctx),
        }
    }

    /// [`Self::scatter_beams`], returning [`Self::eval_scalar`] at the same directions rounded to
    /// f32 (as the radiometric state evaluates it), bit for bit as calling both: where the full
    /// evaluation scales the beams by that very value (ideal depolarisers, incoherent lobes, thin
    /// films, two-sided fronts of these) it is computed once. A grating evaluates both from one set
    /// of orders, its envelope at the f64 directions ([`grating::WaveGrating::scatter_beams_scalar`]).
    pub fn scatter_beams_scalar<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        to_light: DVec3,
        to_sensor: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        self.scatter_beams_known(beams, to_light, to_sensor, delta, ctx, None)
    }

    /// [`Self::scatter_beams_scalar`] where the caller may already hold the scalar it returns for
    /// these directions, `known` (from an earlier call at the same vertex and directions: `bdpt_plt`
    /// walks a camera vertex the same way for every strategy that reaches it through the camera
    /// subpath): then it is not evaluated again and `known` is returned — the same beams and the
    /// same value, bit for bit. A grating evaluates its envelope with its orders regardless.
    pub fn scatter_beams_known<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        to_light: DVec3,
        to_sensor: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        let (s, r) = (to_light, to_sensor);
        match self {
            WaveBsdf::Depolariser(b) => b.scatter_beams_scalar(beams, s, r, delta, ctx, known),
            WaveBsdf::Incoherent(b) => b.scatter_beams_scalar(beams, s, r, delta, ctx, known),
            WaveBsdf::ThinFilm(b) if !b.plastic => {
                b.scatter_beams_scalar(beams, s, r, delta, ctx, known)
            }
            WaveBsdf::Wrapper(w) => w.scatter_beams_scalar(beams, s, r, delta, ctx, known),
            WaveBsdf::Grating(b) => b.scatter_beams_scalar(beams, s, r, delta, ctx),
            _ => {
                self.scatter_beams(beams, s, r, delta, ctx);
                known
                    .copied()
                    .unwrap_or_else(|| self.eval_scalar(s.as_vec3(), r.as_vec3(), delta, ctx))
            }
        }
    }

    /// [`Self::scatter_beams_scalar`] for the polarimetric model's light (one frame, a Stokes vector
    /// per wavelength, no coherence; local frame as `scatter_beams`): the same values, up to
    /// rounding, where a material's Mueller matrix is in closed form (ideal depolarisers, incoherent
    /// lobes, sheets, null, the delta lobes of smooth interfaces and coats, two-sided wrappers of
    /// these), and exactly the beams' values elsewhere ([`polarised::Polarised::through_beams`]).
    /// The scalar is `eval_scalar`'s, except for the delta lobes of smooth interfaces and coats:
    /// there it is the unpolarised value m00 of the Mueller matrix applied, at the f64 directions
    /// (`eval_scalar` rounds them to f32: 1e−7 relative).
    pub fn scatter_polarised<const N: usize>(
        &self,
        light: &mut polarised::Polarised<N>,
        to_light: DVec3,
        to_sensor: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let (s, r) = (to_light, to_sensor);
        match self {
            WaveBsdf::Depolariser(b) => b.scatter_polarised(light, s, r, delta, ctx),
            WaveBsdf::Gaussian(b) => b.scatter_polarised(light, s, r, delta, ctx),
            WaveBsdf::Sheet(b) => b.scatter_polarised(light, s, r, delta),
            WaveBsdf::Null => {
                let k = pass_through_scalar::<N>(s.as_vec3(), r.as_vec3(), delta);
                for i in 0..N {
                    light.scale(i, k[i] as f64);
                }
                k
            }
            WaveBsdf::Incoherent(b) => b.scatter_polarised(light, s, r, delta, ctx),
            WaveBsdf::Coated(b) => b.scatter_polarised(light, s, r, delta, ctx),
            WaveBsdf::Wrapper(b) => b.scatter_polarised(light, s, r, delta, ctx),
            WaveBsdf::ThinDielectric(_) | WaveBsdf::ThinFilm(_) | WaveBsdf::Grating(_) => light
                .through_beams(ctx.wl, |beams| {
                    self.scatter_beams_scalar(beams, s, r, delta, ctx)
                }),
        }
    }

    /// True where the full evaluation is the envelope's scalar value on unpolarised light, whatever
    /// the incident state: the light leaves unpolarised with S₀ = [`WaveBsdf::eval_scalar`] × S₀ and
    /// its coherence is not read (ideal depolarisers, incoherent classical lobes without a polarising
    /// coat, two-sided pairs of these). A path whose every scattering vertex depolarises has the
    /// radiometric value exactly (up to rounding), so `bdpt_plt` need not walk it.
    pub fn depolarises(&self) -> bool {
        match self {
            WaveBsdf::Depolariser(_) => true,
            WaveBsdf::Incoherent(b) => b.coat_eta.is_none(),
            WaveBsdf::Wrapper(w) => match w.as_ref() {
                wrappers::Wrapper::TwoSided { front, back } => {
                    front.depolarises() && back.depolarises()
                }
                _ => false,
            },
            _ => false,
        }
    }

    /// The absolute (interior, exterior) indices of a refracting interface between two media, for
    /// the integrator's bookkeeping of the medium a segment lies in: Gaussian (smooth or rough)
    /// dielectrics, and films on a dielectric substrate (whose index is relative: exterior 1).
    /// Sheets (thin dielectrics, polarisers) leave the medium as it was: `None`.
    pub fn interface_ior(&self) -> Option<(f64, f64)> {
        match self {
            WaveBsdf::Gaussian(g) => match &g.interface {
                gaussian::Interface::Dielectric {
                    int_ior, ext_ior, ..
                } => Some((*int_ior, *ext_ior)),
                gaussian::Interface::Conductor { .. } => None,
            },
            WaveBsdf::ThinFilm(f) => match &f.envelope.bsdf {
                crate::Bsdf::Dielectric(d) => Some((d.eta as f64, 1.0)),
                crate::Bsdf::RoughDielectric(d) => Some((d.eta as f64, 1.0)),
                _ => None,
            },
            WaveBsdf::Wrapper(w) => match w.as_ref() {
                wrappers::Wrapper::Perturbed { nested, .. } => nested.interface_ior(),
                _ => None,
            },
            _ => None,
        }
    }

    /// The XML `type` this wave BSDF models, for logs.
    pub fn model_name(&self) -> &'static str {
        match self {
            WaveBsdf::Depolariser(_) => "ideal depolariser",
            WaveBsdf::Gaussian(b) => b.model_name(),
            WaveBsdf::Sheet(b) => b.model_name(),
            WaveBsdf::Null => "null",
            WaveBsdf::Incoherent(_) => "incoherent classical lobe",
            WaveBsdf::Coated(b) => b.model_name(),
            WaveBsdf::ThinDielectric(b) => b.model_name(),
            WaveBsdf::ThinFilm(b) => b.model_name(),
            WaveBsdf::Grating(b) => b.model_name(),
            WaveBsdf::Wrapper(b) => b.model_name(),
        }
    }
}

impl crate::bsdf::ScalarBsdf for WaveBsdf {
    #[inline]
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        WaveBsdf::eval(self, wi, wo, ctx)
    }
    #[inline]
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        WaveBsdf::sample(self, wi, u, u2, ctx)
    }
    #[inline]
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        WaveBsdf::pdf(self, wi, wo, ctx)
    }
    #[inline]
    fn flags(&self) -> BsdfFlags {
        WaveBsdf::flags(self)
    }
    /// The envelope's albedo check is always "≤ 1": even a lossless wave dielectric has its scattered
    /// transmission's energy from a table (3e−4).
    fn is_lossless(&self) -> bool {
        false
    }
}

/// A straight pass-through (`to_sensor = −to_light`) as a delta of weight 1: 1/|cos θo|.
pub(crate) fn pass_through_scalar<const N: usize>(
    to_light: Vec3,
    to_sensor: Vec3,
    delta: bool,
) -> SampledSpectrum<N> {
    let c = to_sensor.z.abs();
    if delta && c > 0.0 && (to_light + to_sensor).length_squared() < 1e-6 {
        SampledSpectrum::splat(1.0 / c)
    } else {
        SampledSpectrum::zero()
    }
}

/// Multiplies a beam's Stokes vector by `k` (≥ 0; NaN or negative gives a dark beam).
#[inline]
pub(crate) fn scale_beam(b: &mut Beam, k: f64) {
    let k = if k > 0.0 && k.is_finite() { k } else { 0.0 };
    b.lx *= k;
    b.ly *= k;
}

/// Sets a beam dark (nothing scattered).
#[inline]
pub(crate) fn darken(b: &mut Beam) {
    b.lx = 0.0;
    b.ly = 0.0;
    b.chi = 0.0;
    b.varsigma = 0.0;
}
