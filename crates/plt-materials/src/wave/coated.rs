//! `plastic` and `roughplastic` under `bdpt_plt`: a dielectric interface over an ideal depolariser.
//!
//! - The **coat** is the interface's reflection as a wave BSDF of its own ([`GaussianInterface`] with
//!   `reflect_only`): the Fresnel mirror for `plastic`; for `roughplastic` a Gaussian surface whose lobe
//!   matches the microfacet lobe ([`super::build::gaussian_for_microfacet`]), direct + scattered by
//!   Davies' α. It polarises as a varnish does (s-polarised at Brewster's angle) and carries the
//!   shape matrices of Eq. 20.
//! - The **base** is the light that crossed the coat, was scattered by the diffuse base and crossed
//!   back, with the internal reflections multiplied out: Mitsuba 0.6's layered diffuse term
//!   ρ/(1 − F_dr) T(θi) T(θo)/(π η²) (or ρ/(1 − ρF_dr) when `nonlinear`), but with T = 1 − the
//!   **coat's own** hemispherical reflectance and F_dr from the Stokes relation
//!   η²(1 − F_dr) = ∫T cos dω/π, so that coat + base conserve energy exactly for a white base
//!   (for `plastic` this is the classical term: T = 1 − F). The coat's reflectance is the envelope's
//!   for maximally incoherent light (`eval`, `eval_scalar`) and each beam's in the full evaluation.
//!   It leaves unpolarised and incoherent (no interference in the coat).
//!
//! Envelope: coat envelope + base term; sampling picks the coat with the classical plugin's
//! Fresnel-steered probability, else a cosine-weighted direction; pdf the mixture of both. The full
//! evaluation of a smooth direction sums the coat's scattered lobe and the base incoherently
//! (Stokes added, shapes of the brighter part); a delta direction is the coat's mirror alone.
//! One-sided, as the classical plugins are.

use super::apply::scatter_unpolarised;
use super::gaussian::GaussianInterface;
use super::polarised::Polarised;
use super::wrappers::BeamSum;
use super::{darken, WaveContext};
use crate::bsdf::plastic::{steer, Plastic};
use crate::bsdf::roughplastic::RoughPlastic;
use crate::fresnel::fresnel_dielectric;
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DVec3, Vec2, Vec3};
use plt_beam::Beam;
use plt_spectrum::SampledSpectrum;

/// The classical plugin whose diffuse term is the base.
#[derive(Clone, Debug)]
pub enum Base {
    Smooth(Plastic),
    Rough(RoughPlastic),
}

impl Base {
    fn eta(&self) -> f32 {
        match self {
            Base::Smooth(p) => p.eta,
            Base::Rough(p) => p.eta,
        }
    }

    fn specular_weight(&self) -> f32 {
        match self {
            Base::Smooth(p) => p.specular_weight,
            Base::Rough(p) => p.specular_weight,
        }
    }

    /// The base albedo ρ and the `nonlinear` flag.
    fn albedo<const N: usize>(&self, ctx: &BsdfContext<N>) -> (SampledSpectrum<N>, bool) {
        match self {
            Base::Smooth(p) => (p.diffuse_reflectance.lookup(ctx), p.nonlinear),
            Base::Rough(p) => (p.diffuse_reflectance.lookup(ctx), p.nonlinear),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Coated {
    pub coat: GaussianInterface,
    pub base: Base,
}

impl Coated {
    /// The base's part of f for light between `wi` and `wo` (both above), the coat's transmittances
    /// for `beams`' coherence and the light's ŝ⊥ (None: maximally incoherent light, the envelope's).
    fn base_term<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        beams: Option<(&[Beam; N], glam::DVec2)>,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let (rho, nonlinear) = self.base.albedo(ctx);
        let eta2 = (self.base.eta() as f64).powi(2);
        let t = self
            .coat
            .coat_transmittance(beams, wi.z as f64, wo.z as f64, ctx.wl);
        let mut f = SampledSpectrum::zero();
        for i in 0..N {
            let [ti, to, mean] = t[i];
            // F_dr from inside, by the Stokes relation η²(1 − F_dr,int) = 1 − F_dr,ext = ∫T cos/π.
            let fdr = 1.0 - mean / eta2;
            let r = rho[i] as f64;
            let a = if nonlinear {
                r / (1.0 - r * fdr)
            } else {
                r / (1.0 - fdr)
            };
            let v = a * ti * to / (std::f64::consts::PI * eta2);
            f[i] = if v.is_finite() {
                v.max(0.0) as f32
            } else {
                0.0
            };
        }
        f
    }

    /// Probability of sampling the coat for light at `cos_i`.
    fn p_coat(&self, cos_i: f32) -> f32 {
        let f = fresnel_dielectric(cos_i, self.base.eta()).0;
        steer(f, self.base.specular_weight()).clamp(0.05, 0.95)
    }

    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.coat.eval(wi, wo, ctx) + self.base_term(wi, wo, None, ctx)
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z <= 0.0 {
            return None;
        }
        let p = self.p_coat(wi.z);
        if u < p {
            let mut s = self.coat.sample(wi, u / p, u2, ctx)?;
            if s.delta {
                // f stays the delta's value; the choice of the coat enters the pdf.
                s.pdf *= p;
                return Some(s);
            }
            let pdf = self.pdf(wi, s.wo, ctx);
            return (pdf > 0.0)
                .then(|| BsdfSample::smooth(s.wo, self.eval(wi, s.wo, ctx), pdf, s.flags, 1.0));
        }
        let wo = square_to_cosine_hemisphere(u2);
        let pdf = self.pdf(wi, wo, ctx);
        let flags = BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION;
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, flags, 1.0))
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let p = self.p_coat(wi.z);
        p * self.coat.pdf(wi, wo, ctx) + (1.0 - p) * cosine_hemisphere_pdf(wo.z)
    }

    pub fn flags(&self) -> BsdfFlags {
        self.coat.flags() | BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }

    /// The physical scalar value for light from `to_light` to `to_sensor`.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if to_light.z <= 0.0 || to_sensor.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let coat = self.coat.eval_scalar(to_light, to_sensor, delta, ctx);
        if delta {
            return coat;
        }
        coat + self.base_term(to_sensor, to_light, None, &ctx.bsdf())
    }

    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        if s.z <= 0.0 || r.z <= 0.0 {
            beams.iter_mut().for_each(darken);
            return;
        }
        if delta {
            return self.coat.scatter_beams(beams, s, r, true, ctx);
        }
        let incident = *beams;
        let mut acc = BeamSum::new();
        let mut coat = incident;
        self.coat.scatter_beams(&mut coat, s, r, false, ctx);
        acc.add(beams, &coat, 1.0);
        // The base under this light's coherence: the coat's transmittances for these beams.
        let f = self.base_term(
            r.as_vec3(),
            s.as_vec3(),
            Some((&incident, s.truncate())),
            &ctx.bsdf(),
        );
        let mut base = incident;
        scatter_unpolarised(&mut base, &f, s, r);
        acc.add(beams, &base, 1.0);
        acc.finish(beams);
    }

    /// [`Self::scatter_beams`] for polarised, coherence-blind light: a delta direction is the coat's
    /// mirror directly (its scalar is the coat's, as `eval_scalar`'s); a smooth one goes through
    /// coherence-blind beams. Returns the scalar value.
    pub fn scatter_polarised<const N: usize>(
        &self,
        light: &mut Polarised<N>,
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if !delta {
            light.through_beams(ctx.wl, |beams| {
                self.scatter_beams(beams, s, r, false, ctx);
                self.eval_scalar(s.as_vec3(), r.as_vec3(), false, ctx)
            })
        } else if s.z <= 0.0 || r.z <= 0.0 {
            light.darken();
            SampledSpectrum::zero()
        } else {
            self.coat.scatter_polarised(light, s, r, true, ctx)
        }
    }

    pub fn model_name(&self) -> &'static str {
        match self.base {
            Base::Smooth(_) => "smooth dielectric coat over an ideal depolariser",
            Base::Rough(_) => "gaussian dielectric coat over an ideal depolariser",
        }
    }
}
