//! `roughconductor`: a rough metal, the microfacet model of Walter et al. (2007) with measured
//! complex indices — Mitsuba 0.6's `RoughConductor`.
//!
//! `f = F(wi·h) D(h) G(wi, wo, h) / (4 cos θi cos θo)` with the half vector `h`, the exact
//! conductor Fresnel term per wavelength and one of the distributions of
//! [`crate::microfacet`]. Anisotropic roughness follows the surface's `dpdu` (`alphaU`) and
//! `dpdv` (`alphaV`). Sampling draws visible normals (`sampleVisible`, default) or all normals.
//! Single scattering only: energy is lost at high roughness and grazing angles (plt chi2 reports
//! it). One-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `distribution` | string | `beckmann` | `beckmann`, `ggx`, `phong` (`as`) |
//! | `alpha` / `alphaU`, `alphaV` | float or texture | 0.1 | RMS slope (0 warns, clamped to 1e-4; < 0 is an error) |
//! | `sampleVisible` | boolean | true | visible-normal sampling (not for `phong`) |
//! | `material`, `eta`, `k`, `extEta` | | `Cu`, from material, `air` | as [`conductor`](super::conductor) |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the reflectance |
//!
//! ```xml
//! <bsdf type="roughconductor">
//!     <string name="material" value="Al"/>
//!     <string name="distribution" value="phong"/>
//!     <float name="alphaU" value="0.05"/>
//!     <float name="alphaV" value="0.3"/>
//! </bsdf>
//! ```

use super::conductor::ConductorIndex;
use super::params::{EnergyConservation, MicrofacetParams};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::math::reflect;
use crate::microfacet::Microfacet;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct RoughConductor {
    pub index: ConductorIndex,
    pub distribution: MicrofacetParams,
    pub specular_reflectance: Texture,
    /// A conformal thin film on every facet (`thinfilm`): replaces the facet's Fresnel term.
    pub film: Option<std::sync::Arc<super::film_coat::FilmCoat>>,
}

impl RoughConductor {
    /// f for the reflection pair (wi, wo) through the half vector `h` of distribution `d`.
    #[inline]
    fn f<const N: usize>(
        &self,
        d: &Microfacet,
        wi: Vec3,
        wo: Vec3,
        h: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let dv = d.d(h);
        if dv == 0.0 {
            return SampledSpectrum::zero();
        }
        let g = d.g(wi, wo, h);
        let f = match &self.film {
            Some(film) => film.reflectance(wi.dot(h), ctx.uv, ctx.wl),
            None => self.index.fresnel(wi.dot(h), ctx.wl),
        } * self.specular_reflectance.lookup(ctx);
        f * (dv * g / (4.0 * wi.z * wo.z))
    }
}

impl BsdfModel for RoughConductor {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let h = (wi + wo).normalize();
        self.f(&self.distribution.at(ctx.uv), wi, wo, h, ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        _u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z <= 0.0 {
            return None;
        }
        let d = self.distribution.at(ctx.uv);
        let (m, _) = d.sample(wi, u2)?;
        if wi.dot(m) <= 0.0 {
            return None; // a back-facing normal (all-normal sampling): reflects nothing
        }
        let wo = reflect(wi, m);
        if wo.z <= 0.0 {
            return None;
        }
        // Evaluate at the recomputed half vector, exactly as eval/pdf will for this wo.
        let h = (wi + wo).normalize();
        let pdf = d.pdf(wi, h) / (4.0 * wo.dot(h));
        if !(pdf > 0.0) {
            return None;
        }
        Some(BsdfSample::smooth(
            wo,
            self.f(&d, wi, wo, h, ctx),
            pdf,
            self.flags(),
            1.0,
        ))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let h = (wi + wo).normalize();
        self.distribution.at(ctx.uv).pdf(wi, h) / (4.0 * wo.dot(h))
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::REFLECTION
    }
}

/// Builds a `roughconductor` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let index = ConductorIndex::from_object(obj)?;
    let distribution = MicrofacetParams::from_object(obj, 0.1, false, cache)?;
    let spec = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let specular_reflectance =
        EnergyConservation::new(obj)?.check(spec, "specularReflectance", 1.0, cache);
    Ok(Bsdf::RoughConductor(RoughConductor {
        index,
        distribution,
        specular_reflectance,
        film: None,
    }))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::microfacet::MicrofacetType;
    use plt_spectrum::Spectrum;

    pub(crate) fn mirror_metal(kind: MicrofacetType, au: f32, av: f32, vis: bool) -> Bsdf {
        // η = 0, κ = 1: F = 1, so the albedo is the microfacet model's own.
        let mut p = MicrofacetParams::constant(kind, au, vis);
        if av != au {
            p.alpha_v = Some(crate::texture::FloatTexture::constant(av));
        }
        Bsdf::RoughConductor(RoughConductor {
            index: ConductorIndex {
                eta: Spectrum::constant(0.0),
                k: Spectrum::constant(1.0),
            },
            distribution: p,
            specular_reflectance: constant(1.0),
            film: None,
        })
    }

    #[test]
    fn sampling_matches_pdf_for_every_distribution() {
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            for vis in [true, false] {
                for (au, av) in [(0.3, 0.3), (0.1, 0.4)] {
                    let b = mirror_metal(kind, au, av, vis);
                    for wi in [Vec3::new(0.2, 0.1, 0.97), Vec3::new(0.8, -0.3, 0.52)] {
                        let wi = wi.normalize();
                        chi2_check(&b, wi);
                        sample_matches_eval(&b, wi);
                    }
                    no_nan_at_grazing(&b);
                }
            }
        }
    }

    #[test]
    fn energy_and_reciprocity() {
        let w = wl();
        let ctx = BsdfContext::new(Vec2::new(0.2, 0.2), &w);
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            let b = mirror_metal(kind, 0.2, 0.2, true);
            // A perfect conductor loses only what single scattering misses: at normal incidence
            // the normals tilted beyond 45° send light below the horizon — for GGX's long tail
            // 1/(1 + 1/α²) = 3.8 % of them at α = 0.2, for Beckmann e^{−1/α²} ≈ 0.
            let a = albedo_consistent(&b, Vec3::Z);
            let tail = match kind {
                MicrofacetType::Ggx => 1.0 / (1.0 + 1.0 / 0.04),
                _ => (-1.0f32 / 0.04).exp(),
            };
            assert!(
                a <= 1.0 - tail + 2e-3 && a > 1.0 - tail - 0.03,
                "{kind:?}: {a}"
            );
            let rough = mirror_metal(kind, 1.0, 1.0, true);
            let a = albedo_consistent(&rough, Vec3::new(0.9, 0.0, 0.436).normalize());
            assert!(a < 0.95, "{kind:?} rough grazing: {a}");
            // f(wi, wo) = f(wo, wi)
            for (wi, wo) in [
                (Vec3::new(0.3, 0.2, 0.93), Vec3::new(-0.5, 0.1, 0.86)),
                (Vec3::new(0.9, 0.0, 0.43), Vec3::new(-0.2, 0.6, 0.77)),
            ] {
                let (wi, wo) = (wi.normalize(), wo.normalize());
                let a = b.eval(wi, wo, &ctx)[0];
                let c = b.eval(wo, wi, &ctx)[0];
                assert!((a - c).abs() <= 1e-5 * a.max(1e-3), "{a} vs {c}");
            }
        }
    }

    #[test]
    fn phong_with_beckmann_shadowing_gains_energy_only_when_very_rough() {
        // 0.6's model (see the microfacet module): a perfect mirror at 85° keeps ≤ 1 at α = 0.3
        // but reflects more than it receives at α = 1.
        let grazing = Vec3::new(0.996, 0.0, 0.0872).normalize();
        let smooth = mirror_metal(MicrofacetType::Phong, 0.3, 0.3, false);
        assert!(albedo_consistent(&smooth, grazing) <= 1.0);
        let rough = mirror_metal(MicrofacetType::Phong, 1.0, 1.0, false);
        assert!(albedo_measured(&rough, grazing) > 1.05);
    }

    #[test]
    fn extreme_roughness_stays_finite() {
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            for alpha in [0.001, 1e-4, 1.0] {
                no_nan_at_grazing(&mirror_metal(kind, alpha, alpha, true));
            }
        }
    }
}
