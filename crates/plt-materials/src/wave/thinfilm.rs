//! `thinfilm` under `bdpt_plt`: the film's mirror reflection with the incident beam's own coherence
//! between the internally reflected beams ([`plt_beam::thin_film`]).
//!
//! Per beam: σ⊥ = the beam's transverse coherence width along the p axis (in the plane of incidence,
//! across the beam; the conditional width 1/√(p̂ᵀ Θ½⁻¹ p̂) of its ½ component), σzz its longitudinal
//! width; the reflection's Mueller matrix in the s/p frames (x̂ = s) scales the incident Stokes vector,
//! shapes are re-expressed (U = I, a specular lobe). The envelope (maximally incoherent light) is the
//! incoherent multiple-reflection sum, s/p averaged.

use super::apply::Event;
use super::{darken, scale_beam, WaveContext};
use crate::bsdf::thinfilm::ThinFilm;
use crate::math::mirror;
use crate::{BsdfContext, BsdfFlags, BsdfSample};
use glam::{DMat2, DVec3, Vec3};
use plt_beam::{Beam, Component};
use plt_spectrum::SampledSpectrum;

#[derive(Clone, Debug)]
pub struct WaveThinFilm {
    pub film: ThinFilm,
}

impl WaveThinFilm {
    /// The incoherent (σ → 0) reflectance, s/p averaged, per wavelength.
    fn incoherent<const N: usize>(&self, cos: f32, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        self.film.reflectance(cos, ctx.uv, ctx.wl, 0.0) * self.film.specular_reflectance.lookup(ctx)
    }

    pub fn sample<const N: usize>(&self, wi: Vec3, ctx: &BsdfContext<N>) -> Option<BsdfSample<N>> {
        if wi.z <= 0.0 {
            return None;
        }
        let r = self.incoherent(wi.z, ctx);
        BsdfSample::delta(mirror(wi), r, 1.0, self.flags(), 1.0)
    }

    pub fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::REFLECTION
    }

    /// The physical scalar value (maximally incoherent light): R/|cos θo| on the mirror direction.
    pub fn eval_scalar<const N: usize>(
        &self,
        to_light: Vec3,
        to_sensor: Vec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) -> SampledSpectrum<N> {
        if !delta || to_light.z <= 0.0 || to_sensor.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.incoherent(to_light.z, &ctx.bsdf()) * (1.0 / to_sensor.z)
    }

    pub fn scatter_beams<const N: usize>(
        &self,
        beams: &mut [Beam; N],
        s: DVec3,
        r: DVec3,
        delta: bool,
        ctx: &WaveContext<N>,
    ) {
        if !delta || s.z <= 0.0 || r.z <= 0.0 {
            beams.iter_mut().for_each(darken);
            return;
        }
        let spec = self.film.specular_reflectance.eval(ctx.uv, ctx.wl);
        for (i, b) in beams.iter_mut().enumerate() {
            let ev = Event::new(b, s, r);
            // The p axis of the incident s/p frame, in the beam's transverse coordinates.
            let p = DVec3::new(ev.fi.y.dot(b.frame.x), ev.fi.y.dot(b.frame.y), 0.0);
            let ti = b.shape_matrix_inverse(Component::Half);
            let q = p.dot(ti * p);
            let sigma_perp = if q > 0.0 {
                1.0 / q.sqrt()
            } else {
                f64::INFINITY
            };
            let m = self
                .film
                .film(ctx.uv, ctx.wl, i)
                .reflection(s.z, b.lambda_m, sigma_perp, b.sigma_zz)
                .mueller();
            let out = m.scale(1.0 / r.z).apply(ev.incident_stokes(b));
            ev.finish(b, out, DMat2::IDENTITY, DMat2::IDENTITY);
            if b.radiance().is_finite() {
                scale_beam(b, spec[i] as f64);
            } else {
                darken(b);
            }
        }
    }

    /// Unused by the envelope (a pure delta): kept for the uniform interface.
    pub fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    pub fn pdf(&self, _: Vec3, _: Vec3) -> f32 {
        0.0
    }

    pub fn model_name(&self) -> &'static str {
        "thin film on a conductor (Airy, partially coherent)"
    }
}
