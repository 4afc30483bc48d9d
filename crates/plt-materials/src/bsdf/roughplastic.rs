//! `roughplastic`: a rough dielectric coating over a diffuse base, Mitsuba 0.6's
//! `RoughPlastic` (Weidlich & Wilkie's layered model with a microfacet interface).
//!
//! `f = F D G / (4 cos θi cos θo) · specularReflectance + ρ/(1 − F_dr) · T(θi) T(θo) / (π η²)`:
//! the coating's microfacet reflection plus light that is transmitted through the rough
//! interface twice (`T`, the rough transmittance of [`super::rough_transmittance`]), scattered
//! diffusely by the base in between, with the internal reflections multiplied out
//! (`F_dr` = 1 − the interface's diffuse transmittance from inside; `nonlinear` as in
//! [`plastic`](super::plastic)). Lobe selection follows `1 − T(θi)`, steered by the
//! reflectances' luminances. Isotropic roughness only (as 0.6). One-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `distribution` | string | `beckmann` | `beckmann`, `ggx`, `phong` |
//! | `alpha` | float or texture | 0.1 | RMS slope of the coating's surface |
//! | `sampleVisible` | boolean | true | visible-normal sampling |
//! | `intIOR`, `extIOR` | float or string | `polypropylene`, `air` | indices (must differ) |
//! | `diffuseReflectance`, `specularReflectance` | spectrum or texture | 0.5, 1 | base albedo, coating factor |
//! | `nonlinear` | boolean | false | account for internal scattering colour shifts |
//!
//! ```xml
//! <bsdf type="roughplastic">
//!     <string name="distribution" value="ggx"/>
//!     <float name="alpha" value="0.2"/>
//!     <srgb name="diffuseReflectance" value="#ff2020"/>
//! </bsdf>
//! ```

use super::params::{relative_ior, EnergyConservation, MicrofacetParams};
use super::plastic::{internal_scattering, internal_scattering_spectral, lobe_weight, steer};
use super::plastic_film::PlasticFilm;
use super::rough_transmittance::{Part, RoughTransmittance};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::reflect;
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};
use std::f32::consts::FRAC_1_PI;
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct RoughPlastic {
    pub eta: f32,
    pub distribution: MicrofacetParams,
    pub diffuse_reflectance: Texture,
    pub specular_reflectance: Texture,
    pub nonlinear: bool,
    pub specular_weight: f32,
    /// Transmittance entering from outside (η).
    pub external: Arc<RoughTransmittance>,
    /// Transmittance leaving from inside (1/η), for the diffuse internal reflectance.
    pub internal: Arc<RoughTransmittance>,
    /// A conformal thin film on the coat (`thinfilm` over `roughplastic`, [`super::plastic_film`]).
    pub film: Option<PlasticFilm>,
}

impl RoughPlastic {
    /// Probability of the specular lobe at `wi` for roughness `alpha`.
    #[inline]
    fn p_specular<const N: usize>(&self, cos_i: f32, alpha: f32, ctx: &BsdfContext<N>) -> f32 {
        let t = self.external.eval(cos_i, alpha);
        let t = match &self.film {
            None => t,
            Some(film) => (film.transmittance_ratio(cos_i, ctx.uv, ctx.wl) * t)
                .average()
                .min(1.0),
        };
        steer(1.0 - t, self.specular_weight)
    }

    /// The coat's microfacet reflection (without the diffuse base) for `wi`, `wo` above.
    pub fn specular_term<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let d = self.distribution.at(ctx.uv);
        let h = (wi + wo).normalize();
        let dv = d.d(h);
        if !(dv > 0.0) {
            return SampledSpectrum::zero();
        }
        match &self.film {
            None => {
                // The plain plugin's arithmetic, unchanged.
                let fr = fresnel_dielectric(wi.dot(h), self.eta).0;
                let spec = fr * dv * d.g(wi, wo, h) / (4.0 * wi.z * wo.z);
                self.specular_reflectance.lookup(ctx) * spec
            }
            Some(film) => {
                let g = dv * d.g(wi, wo, h) / (4.0 * wi.z * wo.z);
                let fr = film.reflectance(wi.dot(h), ctx.uv, ctx.wl);
                self.specular_reflectance.lookup(ctx) * fr * g
            }
        }
    }
}

impl RoughPlastic {
    /// The diffuse base's part of f (through the rough coat twice): ρ/(1 − F_dr) T(θi) T(θo)/(π η²),
    /// for `wi`, `wo` above the surface.
    pub fn base_term<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let alpha = self.distribution.at(ctx.uv).alpha_u;
        let t12 = self.external.eval(wi.z, alpha);
        let t21 = self.external.eval(wo.z, alpha);
        match &self.film {
            None => self.base_albedo(ctx) * (t12 * t21),
            Some(film) => {
                let ti = (film.transmittance_ratio(wi.z, ctx.uv, ctx.wl) * t12).map(|v| v.min(1.0));
                let to = (film.transmittance_ratio(wo.z, ctx.uv, ctx.wl) * t21).map(|v| v.min(1.0));
                self.base_albedo(ctx) * ti * to
            }
        }
    }

    /// ρ/(1 − F_dr)/(π η²) (or the `nonlinear` form): the base term without the two transmittances.
    pub fn base_albedo<const N: usize>(&self, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        let alpha = self.distribution.at(ctx.uv).alpha_u;
        let fdr = 1.0 - self.internal.eval_diffuse(alpha);
        let rho = self.diffuse_reflectance.lookup(ctx);
        let scale = FRAC_1_PI / (self.eta * self.eta);
        match &self.film {
            None => internal_scattering(rho, fdr, self.nonlinear) * scale,
            Some(film) => {
                let fdr = film.inner_fdr(fdr, ctx.uv, ctx.wl);
                internal_scattering_spectral(rho, fdr, self.nonlinear) * scale
            }
        }
    }
}

impl BsdfModel for RoughPlastic {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.specular_term(wi, wo, ctx) + self.base_term(wi, wo, ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z <= 0.0 {
            return None;
        }
        let d = self.distribution.at(ctx.uv);
        let (wo, flags) = if u < self.p_specular(wi.z, d.alpha_u, ctx) {
            let (m, _) = d.sample(wi, u2)?;
            if wi.dot(m) <= 0.0 {
                return None; // a back-facing normal (all-normal sampling): reflects nothing
            }
            let wo = reflect(wi, m);
            if wo.z <= 0.0 {
                return None;
            }
            (wo, BsdfFlags::GLOSSY | BsdfFlags::REFLECTION)
        } else {
            (
                square_to_cosine_hemisphere(u2),
                BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
            )
        };
        let pdf = self.pdf(wi, wo, ctx);
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, flags, 1.0))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let d = self.distribution.at(ctx.uv);
        let p_spec = self.p_specular(wi.z, d.alpha_u, ctx);
        let h = (wi + wo).normalize();
        let spec = d.pdf(wi, h) / (4.0 * wo.dot(h));
        p_spec * spec + (1.0 - p_spec) * cosine_hemisphere_pdf(wo.z)
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}

/// Builds a `roughplastic` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "polypropylene", "air", true)?;
    let distribution = MicrofacetParams::from_object(obj, 0.1, true, cache)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let dr = texture_param(&obj.props, "diffuseReflectance", 0.5, cache)?;
    let specular_reflectance = ec.check(sr, "specularReflectance", 1.0, cache);
    let diffuse_reflectance = ec.check(dr, "diffuseReflectance", 1.0, cache);
    let (lo, hi) = distribution.alpha_range();
    let (lo, hi) = (
        lo.max(crate::microfacet::ALPHA_MIN),
        hi.max(crate::microfacet::ALPHA_MIN),
    );
    Ok(Bsdf::RoughPlastic(RoughPlastic {
        eta,
        external: cache.rough_transmittance(Part::Directional, distribution.kind, eta, lo, hi),
        internal: cache.rough_transmittance(Part::Diffuse, distribution.kind, 1.0 / eta, lo, hi),
        distribution,
        specular_weight: lobe_weight(&specular_reflectance, &diffuse_reflectance),
        diffuse_reflectance,
        specular_reflectance,
        nonlinear: obj.props.bool("nonlinear", false)?,
        film: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::microfacet::MicrofacetType;

    pub(crate) fn rough_plastic(kind: MicrofacetType, alpha: f32, rho: f32) -> Bsdf {
        let eta = 1.49;
        Bsdf::RoughPlastic(RoughPlastic {
            eta,
            distribution: MicrofacetParams::constant(kind, alpha, true),
            diffuse_reflectance: constant(rho),
            specular_reflectance: constant(1.0),
            nonlinear: false,
            specular_weight: lobe_weight(&constant(1.0), &constant(rho)),
            external: Arc::new(RoughTransmittance::new(kind, eta, alpha, alpha, true)),
            internal: Arc::new(RoughTransmittance::new(kind, 1.0 / eta, alpha, alpha, true)),
            film: None,
        })
    }

    #[test]
    fn sampling_matches_pdf_and_energy_is_bounded() {
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            let b = rough_plastic(kind, 0.2, 0.8);
            for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.85, 0.0, 0.53)] {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                sample_matches_eval(&b, wi);
            }
            no_nan_at_grazing(&b);
            // a white base under a nearly smooth coat keeps (almost) all the energy: the
            // loss is the interface's masking, a few per cent at most
            let white = rough_plastic(kind, 0.05, 1.0);
            let (a, se) = albedo_se(&white, Vec3::Z);
            assert!(a <= 1.0 + 4.0 * se && a > 0.95, "{kind:?}: {a}");
        }
    }
}
