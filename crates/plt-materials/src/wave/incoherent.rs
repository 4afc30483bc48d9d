//! A classical lobe under `bdpt_plt`: unpolarised, incoherent scattering. The envelope *is* the
//! classical BSDF (`phong`, `ward`, `roughdiffuse`, `difftrans`, ...), and a beam leaves unpolarised
//! with S₀ = f·S₀(incident) (an ideal depolariser with the classical lobe's f), its shape matrices only
//! re-expressed in the outgoing frame (U = I). Delta lobes of the classical BSDF are found by probing
//! its sampler: the delta that sends r̂ to ŝ gives its value R/|cos θo|.
//!
//! Layered plugins (`plastic`, `coating`) are a dielectric interface over a base: their mirror
//! reflection off the coat is the Fresnel reflection of the coat's index, so under the full evaluation
//! its Mueller matrix is the coat's Fresnel matrix (x̂ = s), normalised to the classical delta's value
//! (which includes `specularReflectance`): it polarises as a real varnish does (fully s-polarised at
//! Brewster's angle). The light that crossed the coat scatters off the base and leaves unpolarised and
//! incoherent, without interference in the coat.

use super::apply::{scatter_unpolarised, Event, Events};
use super::polarised::Polarised;
use super::{darken, WaveContext};
use crate::{Bsdf, BsdfContext, BsdfSample};
use glam::{DMat2, DVec3, Vec2, Vec3};
use num_complex::Complex64;
use plt_beam::{Beam, Fresnel, Mueller, Stokes};
use plt_spectrum::SampledSpectrum;

#[derive(Clone, Debug)]
pub struct Incoherent {
    pub bsdf: Bsdf,
    /// The coat's index relative to the exterior, for layered plugins: the polarising mirror.
    pub coat_eta: Option<f64>,
}

impl Incoherent {
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        self.bsdf.eval(wi, wo, ctx)
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        self.bsdf.sample(wi, u, u2, ctx)
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        self.bsdf.pdf(wi, wo, ctx)
    }

    /// The physical value for light from ŝ to r̂: the classical radiance-mode f(wi = r̂, wo = ŝ).
    pub fn eval_forward<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let bctx = ctx.bsdf();
        if !delta {
            return self.bsdf.eval(to_sensor, to_light, &bctx);
        }
        // Probe the lobe choices of the classical sampler for the delta that maps r̂ to ŝ. Its f is
        // w·pdf/|cos ŝ| (the classical sample weight w over the cosine of the sampled direction);
        // the forward delta value is w·pdf/|cos r̂| (module doc of `wave`): they differ for refraction.
        for u in [0.0, 0.25, 0.5, 0.75, 0.999_999] {
            if let Some(s) = self.bsdf.sample(to_sensor, u, Vec2::splat(0.5), &bctx) {
                if s.delta && (s.wo - to_light).length_squared() < 1e-6 {
                    return s.f * (to_light.z.abs() / to_sensor.z.abs());
                }
            }
        }
        SampledSpectrum::zero()
    }

    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        self.scatter_beams_scalar(beams, s, r, delta, ctx, None);
    }

    /// [`Self::scatter_beams`], returning the scalar value f = [`Self::eval_forward`] (the wave
    /// BSDF's `eval_scalar`) the beams are scaled by (`known` where the caller holds it:
    /// [`super::WaveBsdf::scatter_beams_known`]).
    pub fn scatter_beams_scalar<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
        known: Option<&SampledSpectrum<N>>,
    ) -> SampledSpectrum<N> {
        let f = known
            .copied()
            .unwrap_or_else(|| self.eval_forward(s.as_vec3(), r.as_vec3(), delta, ctx));
        let Some(m) = self.coat_mirror(s, r, delta) else {
            scatter_unpolarised(beams, &f, s, r);
            return f;
        };
        let mut events = Events::default();
        for (i, b) in beams.iter_mut().enumerate() {
            if !(f[i] > 0.0) {
                darken(b);
                continue;
            }
            let ev = events.of(b, s, r);
            let out = Stokes(m.apply(ev.incident_stokes(b)).0 * f[i] as f64);
            ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
        }
        f
    }

    /// A layered plugin's mirror off its coat, from ŝ into r̂ (both above): the coat's Fresnel
    /// matrix normalised to m00 = 1 (the classical delta's value carries the intensity).
    fn coat_mirror(&self, s: DVec3, r: DVec3, delta: bool) -> Option<Mueller> {
        match self.coat_eta {
            Some(eta) if delta && s.z > 0.0 && r.z > 0.0 => {
                let m = Fresnel::new(s.z, 1.0, Complex64::new(eta, 0.0)).reflection_mueller();
                let m00 = m.m(0, 0);
                (m00 > 0.0).then(|| m.scale(1.0 / m00))
            }
            _ => None,
        }
    }

    /// [`Self::scatter_beams_scalar`] for polarised, coherence-blind light.
    pub fn scatter_polarised<const N: usize>(
        &self,
        light: &mut Polarised<N>,
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        let f = self.eval_forward(s.as_vec3(), r.as_vec3(), delta, ctx);
        let ev = Event::of_frame(&light.frame, s, r);
        match self.coat_mirror(s, r, delta) {
            Some(m) => {
                light.apply(&ev, |_| m);
                for i in 0..N {
                    light.scale(i, f[i] as f64);
                }
            }
            None => light.depolarise(&f, ev.fo),
        }
        f
    }
}
