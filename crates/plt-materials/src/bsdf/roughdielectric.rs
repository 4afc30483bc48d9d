//! `roughdielectric`: a rough interface between two dielectrics (frosted glass), the microfacet
//! model of Walter et al. (2007) — Mitsuba 0.6's `RoughDielectric`.
//!
//! Reflection `F D G / (4 |cos θi cos θo|)` about the half vector `h ∝ wi + wo`; refraction
//! `(1 − F) D G η² |wi·h| |wo·h| / (|cos θi cos θo| (wi·h + η wo·h)²)` about the generalised half
//! vector `h ∝ wi + η wo` (η = the index ratio along `wo`), times 1/η² for radiance (the factor
//! Walter et al. omit; needed by bidirectional methods). A microfacet normal is sampled for the
//! side `wi` is on, then reflection or refraction with probability `F`, `1 − F`. Without
//! visible-normal sampling the sampling roughness is widened by `1.2 − 0.2 √|cos θi|` (Walter et
//! al.'s trick, as 0.6). Two-sided. Single scattering: energy is lost at high roughness.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `distribution` | string | `beckmann` | `beckmann`, `ggx`, `phong` (`as`) |
//! | `alpha` / `alphaU`, `alphaV` | float or texture | 0.1 | RMS slope |
//! | `sampleVisible` | boolean | true | visible-normal sampling |
//! | `intIOR`, `extIOR` | float or string | `bk7`, `air` | indices (must differ) |
//! | `specularReflectance`, `specularTransmittance` | spectrum or texture | 1 | factors |
//!
//! ```xml
//! <bsdf type="roughdielectric">
//!     <string name="distribution" value="ggx"/>
//!     <float name="alpha" value="0.304"/>
//!     <string name="intIOR" value="bk7"/>
//! </bsdf>
//! ```

use super::dielectric::refraction_scale;
use super::params::{relative_ior, EnergyConservation, MicrofacetParams};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::{reflect, refract};
use crate::microfacet::Microfacet;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct RoughDielectric {
    /// Interior over exterior index.
    pub eta: f32,
    pub distribution: MicrofacetParams,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
    /// A conformal thin film on every facet (`thinfilm`): replaces the facet's Fresnel term.
    pub film: Option<std::sync::Arc<super::film_coat::FilmCoat>>,
}

/// The half vector of a direction pair (on the exterior side, `h.z ≥ 0`), whether it is a
/// reflection, and the Jacobian dh/dwo.
#[inline]
fn half_vector(wi: Vec3, wo: Vec3, eta: f32) -> Option<(Vec3, bool, f32)> {
    let reflect = wi.z * wo.z > 0.0;
    let (h, jac) = if reflect {
        let h = (wi + wo).normalize();
        (h, 1.0 / (4.0 * wo.dot(h)))
    } else {
        let e = if wi.z > 0.0 { eta } else { 1.0 / eta };
        let h = (wi + wo * e).normalize();
        let denom = wi.dot(h) + e * wo.dot(h);
        (h, e * e * wo.dot(h) / (denom * denom))
    };
    if !h.is_finite() {
        return None;
    }
    let h = if h.z < 0.0 { -h } else { h };
    // Each direction must see the side of the microfacet it lies on (for refraction the two lie
    // on opposite sides); otherwise no microfacet connects them. (Mitsuba 0.6's pdf lacks this
    // test and reports a density for impossible refractions near the horizon; pbrt-v4 has it.)
    if wi.dot(h) * wi.z <= 0.0 || wo.dot(h) * wo.z <= 0.0 {
        return None;
    }
    Some((h, reflect, jac.abs()))
}

impl RoughDielectric {
    /// The probability of reflecting off facet `m`: the Fresnel reflectance `f`, or the film's mean.
    #[inline]
    fn selection<const N: usize>(&self, f: f32, wi: Vec3, m: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match &self.film {
            Some(film) => film.reflectance(wi.dot(m), ctx.uv, ctx.wl).average(),
            None => f,
        }
    }

    /// The distribution used for sampling (widened without visible-normal sampling).
    #[inline]
    fn sampling_distribution(&self, d: Microfacet, cos_i: f32) -> Microfacet {
        let mut s = d;
        if !d.sample_visible {
            s.scale_alpha(1.2 - 0.2 * cos_i.abs().sqrt());
        }
        s
    }
}

impl BsdfModel for RoughDielectric {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z == 0.0 || wo.z == 0.0 {
            return SampledSpectrum::zero();
        }
        let Some((h, is_reflection, _)) = half_vector(wi, wo, self.eta) else {
            return SampledSpectrum::zero();
        };
        let d = self.distribution.at(ctx.uv);
        let dv = d.d(h);
        if dv == 0.0 {
            return SampledSpectrum::zero();
        }
        let g = d.g(wi, wo, h);
        let cos = (wi.z * wo.z).abs();
        // Without a film the Fresnel term stays scalar (the plain plugin's arithmetic, unchanged).
        let (f, film) = match &self.film {
            None => (fresnel_dielectric(wi.dot(h), self.eta).0, None),
            Some(film) => (1.0, Some(film.reflectance(wi.dot(h), ctx.uv, ctx.wl))),
        };
        if is_reflection {
            let v = self.specular_reflectance.lookup(ctx) * (f * dv * g / (4.0 * cos));
            film.map_or(v, |r| v * r)
        } else {
            let e = if wi.z > 0.0 { self.eta } else { 1.0 / self.eta };
            let denom = wi.dot(h) + e * wo.dot(h);
            let t = if film.is_some() { 1.0 } else { 1.0 - f };
            let value = t * dv * g * e * e * (wi.dot(h) * wo.dot(h)).abs() / (cos * denom * denom);
            let v =
                self.specular_transmittance.lookup(ctx) * (value * refraction_scale(ctx.mode, e));
            film.map_or(v, |r| v * (SampledSpectrum::splat(1.0) - r))
        }
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z == 0.0 {
            return None;
        }
        let d = self.distribution.at(ctx.uv);
        let sd = self.sampling_distribution(d, wi.z);
        let side = wi.z.signum();
        let (m, _) = sd.sample(wi * side, u2)?;
        // A normal facing away from wi (possible when all normals are sampled) connects nothing:
        // 0.6 gives it zero weight through G1; here it would pair wi with a direction whose own
        // half vector differs from m.
        if wi.dot(m) * side <= 0.0 {
            return None;
        }
        let (f, cos_t) = fresnel_dielectric(wi.dot(m), self.eta);
        let f = self.selection(f, wi, m, ctx);
        let (wo, eta, flags) = if u < f {
            let wo = reflect(wi, m);
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            (wo, 1.0, BsdfFlags::GLOSSY | BsdfFlags::REFLECTION)
        } else {
            if cos_t == 0.0 {
                return None;
            }
            let wo = refract(wi, m, self.eta, cos_t);
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            let e = if cos_t < 0.0 {
                self.eta
            } else {
                1.0 / self.eta
            };
            (wo, e, BsdfFlags::GLOSSY | BsdfFlags::TRANSMISSION)
        };
        let pdf = self.pdf(wi, wo, ctx);
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, flags, eta))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z == 0.0 || wo.z == 0.0 {
            return 0.0;
        }
        let Some((h, is_reflection, jac)) = half_vector(wi, wo, self.eta) else {
            return 0.0;
        };
        let sd = self.sampling_distribution(self.distribution.at(ctx.uv), wi.z);
        let prob = sd.pdf(wi * wi.z.signum(), h);
        let (f, _) = fresnel_dielectric(wi.dot(h), self.eta);
        let f = self.selection(f, wi, h, ctx);
        let p = prob * if is_reflection { f } else { 1.0 - f } * jac;
        if p.is_finite() {
            p
        } else {
            0.0
        }
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION
    }
}

/// Builds a `roughdielectric` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", true)?;
    let distribution = MicrofacetParams::from_object(obj, 0.1, false, cache)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let st = texture_param(&obj.props, "specularTransmittance", 1.0, cache)?;
    Ok(Bsdf::RoughDielectric(RoughDielectric {
        eta,
        distribution,
        specular_reflectance: ec.check(sr, "specularReflectance", 1.0, cache),
        specular_transmittance: ec.check(st, "specularTransmittance", 1.0, cache),
        film: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::super::TransportMode;
    use super::*;
    use crate::microfacet::MicrofacetType;

    pub(crate) fn frosted(kind: MicrofacetType, alpha: f32, eta: f32, vis: bool) -> Bsdf {
        Bsdf::RoughDielectric(RoughDielectric {
            eta,
            distribution: MicrofacetParams::constant(kind, alpha, vis),
            specular_reflectance: constant(1.0),
            specular_transmittance: constant(1.0),
            film: None,
        })
    }

    #[test]
    fn sampling_matches_pdf_from_both_sides() {
        for kind in [
            MicrofacetType::Beckmann,
            MicrofacetType::Ggx,
            MicrofacetType::Phong,
        ] {
            for vis in [true, false] {
                let b = frosted(kind, 0.3, 1.5, vis);
                for wi in [
                    Vec3::new(0.3, 0.1, 0.95),
                    Vec3::new(0.7, 0.0, -0.71),
                    Vec3::new(0.2, 0.4, -0.89),
                ] {
                    let wi = wi.normalize();
                    chi2_check(&b, wi);
                    sample_matches_eval(&b, wi);
                }
                no_nan_at_grazing(&b);
            }
        }
    }

    #[test]
    fn nearly_smooth_glass_conserves_energy_and_is_symmetric_in_importance() {
        // α = 0.01: almost no masking, so R + T ≈ 1 in importance mode (no 1/η² factor)
        let b = frosted(MicrofacetType::Ggx, 0.01, 1.5, true);
        let w = wl();
        for wi in [Vec3::new(0.3, 0.0, 0.954), Vec3::new(0.2, 0.0, -0.98)] {
            let wi = wi.normalize();
            let ctx = BsdfContext::new(Vec2::ZERO, &w).with_mode(TransportMode::Importance);
            let mut rng = rng(4);
            use rand::Rng;
            let n = 100_000;
            let mut sum = 0.0f64;
            for _ in 0..n {
                if let Some(s) = b.sample(
                    wi,
                    rng.random(),
                    Vec2::new(rng.random(), rng.random()),
                    &ctx,
                ) {
                    sum += s.weight()[0] as f64;
                }
            }
            let a = sum / n as f64;
            assert!((a - 1.0).abs() < 0.01, "{wi}: albedo {a}");
        }
        // The radiance form of f times η_o² is symmetric (Veach's generalised reciprocity):
        // f(wi, wo)/η_o² = f(wo, wi)/η_i².
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let rough = frosted(MicrofacetType::Beckmann, 0.3, 1.5, true);
        let (a, c) = (
            Vec3::new(0.3, 0.1, 0.95).normalize(),
            Vec3::new(-0.4, 0.2, -0.89).normalize(),
        );
        let f_ac = rough.eval(a, c, &ctx)[0]; // a outside (η 1), c inside (η 1.5)
        let f_ca = rough.eval(c, a, &ctx)[0];
        assert!((f_ac * 2.25 - f_ca).abs() < 1e-4 * f_ca, "{f_ac} {f_ca}");
    }
}
