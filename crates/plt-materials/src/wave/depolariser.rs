//! `diffuse` under `bdpt_plt`: the ideal depolariser (plt-spec §6). Lambertian, `f = ρ/π`, one-sided
//! as the classical `diffuse`; whatever the incident polarisation, the scattered light is unpolarised:
//! M = (ρ/π)·diag(1, 0, 0, 0) (not "(m00/π)·T", which would keep the incident polarisation). α = 0; the
//! shape matrices are only re-expressed in the outgoing frame (U = I).

use super::apply::scatter_unpolarised;
use super::polarised::Polarised;
use super::WaveContext;
use crate::bsdf::diffuse::Diffuse;
use crate::bsdf::BsdfModel;
use crate::{BsdfContext, BsdfSample};
use glam::{DVec3, Vec2, Vec3};
use plt_beam::{Beam, Frame};
use plt_spectrum::SampledSpectrum;

#[derive(Clone, Debug)]
pub struct Depolariser {
    /// The classical plugin: the envelope is exactly Lambert (cosine sampling).
    pub lambert: Diffuse,
}

impl Depolariser {
    pub fn eval<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        self.lambert.eval(wi, wo, ctx)
    }

    pub fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        self.lambert.sample(wi, u, u2, ctx)
    }

    pub fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        self.lambert.pdf(wi, wo, ctx)
    }

    /// ρ/π for ŝ and r̂ both above the surface.
    pub fn eval_forward<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        self.lambert.eval(to_sensor, to_light, &ctx.bsdf())
    }

    /// The full evaluation's scalar: ρ/π for the smooth lobe, nothing for a delta.
    fn value<const N: usize>(
        &self,
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if delta {
            SampledSpectrum::zero()
        } else {
            self.eval_forward(s.as_vec3(), r.as_vec3(), ctx)
        }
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

    /// [`Self::scatter_beams`], returning the scalar value (the wave BSDF's `eval_scalar`) the beams
    /// are scaled by (`known` where the caller holds it: [`super::WaveBsdf::scatter_beams_known`]).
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
            .unwrap_or_else(|| self.value(s, r, delta, ctx));
        scatter_unpolarised(beams, &f, s, r);
        f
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
        let f = self.value(s, r, delta, ctx);
        light.depolarise(&f, Frame::sp_frames(s, r, light.frame.x).1);
        f
    }
}
