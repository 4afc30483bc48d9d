//! `roughcoating`: a rough dielectric layer over any BSDF, Mitsuba 0.6's `RoughCoating`.
//!
//! As [`coating`](super::coating), with a microfacet top surface: its reflection is the
//! rough-dielectric reflection lobe `F D G / (4 |cos θi cos θo|)`, and light entering or
//! leaving is weighted by the rough transmittance `T` of [`super::rough_transmittance`] instead of
//! `1 − R` (refracted directions follow the macro-surface normal):
//! `f = f_nested(wi′, wo′) T(θi) T(θo) A / η²`. Isotropic roughness only (as 0.6).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `distribution` | string | `beckmann` | `beckmann`, `ggx`, `phong` |
//! | `alpha` | float or texture | 0.1 | RMS slope of the layer's surface |
//! | `sampleVisible` | boolean | true | visible-normal sampling |
//! | `intIOR`, `extIOR` | float or string | `bk7`, `air` | indices (must differ) |
//! | `thickness`, `sigmaA` | float, spectrum or texture | 1, 0 | layer absorption |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the top reflection |
//! | (nested) | bsdf | required | the base |
//!
//! ```xml
//! <bsdf type="roughcoating">
//!     <float name="alpha" value="0.2"/>
//!     <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
//! </bsdf>
//! ```

use super::coating::{layer_weight, nested_bsdf};
use super::params::{relative_ior, EnergyConservation, MicrofacetParams};
use super::plastic::steer;
use super::rough_transmittance::{Part, RoughTransmittance};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::reflect;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, Result};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct RoughCoating {
    pub eta: f32,
    pub distribution: MicrofacetParams,
    pub thickness: f32,
    pub sigma_a: Texture,
    pub specular_reflectance: Texture,
    pub nested: Box<Bsdf>,
    pub specular_weight: f32,
    pub transmittance: Arc<RoughTransmittance>,
}

/// Refraction through the macro-surface into (`inv_eta` = 1/η) or out of (`inv_eta` = η) the
/// layer, keeping the side; `None` under total internal reflection.
#[inline]
fn refract_to(w: Vec3, inv_eta: f32) -> Option<Vec3> {
    let sin2 = inv_eta * inv_eta * (1.0 - w.z * w.z).max(0.0);
    if sin2 >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2).sqrt();
    Some(Vec3::new(inv_eta * w.x, inv_eta * w.y, cos_t.copysign(w.z)))
}

/// Mirrors a pair into the upper hemisphere (the top reflection is symmetric in that).
#[inline]
fn upper(wi: Vec3, wo: Vec3) -> (Vec3, Vec3) {
    if wi.z < 0.0 {
        (Vec3::new(wi.x, wi.y, -wi.z), Vec3::new(wo.x, wo.y, -wo.z))
    } else {
        (wi, wo)
    }
}

impl RoughCoating {
    #[inline]
    fn p_specular(&self, cos_i: f32, alpha: f32) -> f32 {
        steer(
            1.0 - self.transmittance.eval(cos_i, alpha),
            self.specular_weight,
        )
    }

    #[inline]
    fn absorption<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        let sigma = self.sigma_a.lookup(ctx) * self.thickness;
        if sigma.is_black() {
            return SampledSpectrum::splat(1.0);
        }
        (sigma * -(1.0 / wi.z.abs() + 1.0 / wo.z.abs())).exp()
    }
}

impl BsdfModel for RoughCoating {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        let d = self.distribution.at(ctx.uv);
        let mut f = SampledSpectrum::zero();
        if wi.z * wo.z > 0.0 {
            let (a, b) = upper(wi, wo);
            let h = (a + b).normalize();
            let dv = d.d(h);
            if dv > 0.0 {
                let fr = fresnel_dielectric(a.dot(h), self.eta).0;
                let v = fr * dv * d.g(a, b, h) / (4.0 * a.z * b.z);
                f = self.specular_reflectance.lookup(ctx) * v;
            }
        }
        let inv = 1.0 / self.eta;
        if let (Some(wi_in), Some(wo_in)) = (refract_to(wi, inv), refract_to(wo, inv)) {
            let t =
                self.transmittance.eval(wi.z, d.alpha_u) * self.transmittance.eval(wo.z, d.alpha_u);
            f += self.nested.eval(wi_in, wo_in, ctx)
                * self.absorption(wi_in, wo_in, ctx)
                * (t / (self.eta * self.eta));
        }
        f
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
        let p_spec = self.p_specular(wi.z, d.alpha_u);
        let (wo, flags, eta) = if u < p_spec {
            let a = Vec3::new(wi.x, wi.y, wi.z.abs());
            let (m, _) = d.sample(a, u2)?;
            if a.dot(m) <= 0.0 {
                return None; // a back-facing normal (all-normal sampling): reflects nothing
            }
            let mut wo = reflect(a, m);
            if wo.z <= 0.0 {
                return None;
            }
            wo.z = wo.z.copysign(wi.z);
            (wo, BsdfFlags::GLOSSY | BsdfFlags::REFLECTION, 1.0)
        } else {
            let wi_in = refract_to(wi, 1.0 / self.eta)?;
            let un = ((u - p_spec) / (1.0 - p_spec)).min(crate::sampling::ONE_MINUS_EPSILON);
            let s = self.nested.sample(wi_in, un, u2, ctx)?;
            let wo = refract_to(s.wo, self.eta)?;
            if s.delta {
                let t = self.transmittance.eval(wi.z, d.alpha_u)
                    * self.transmittance.eval(wo.z, d.alpha_u);
                let w = s.weight() * self.absorption(wi_in, s.wo, ctx) * (t / (1.0 - p_spec));
                return BsdfSample::delta(wo, w, s.pdf * (1.0 - p_spec), s.flags, s.eta);
            }
            (wo, s.flags, s.eta)
        };
        let pdf = self.pdf(wi, wo, ctx);
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, flags, eta))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        let d = self.distribution.at(ctx.uv);
        let p_spec = self.p_specular(wi.z, d.alpha_u);
        let mut pdf = 0.0;
        if wi.z * wo.z > 0.0 {
            let (a, b) = upper(wi, wo);
            let h = (a + b).normalize();
            pdf += p_spec * d.pdf(a, h) / (4.0 * b.dot(h).abs());
        }
        let inv = 1.0 / self.eta;
        if let (Some(wi_in), Some(wo_in)) = (refract_to(wi, inv), refract_to(wo, inv)) {
            let jac = wo.z.abs() / (self.eta * self.eta * wo_in.z.abs());
            pdf += (1.0 - p_spec) * self.nested.pdf(wi_in, wo_in, ctx) * jac;
        }
        if pdf.is_finite() {
            pdf
        } else {
            0.0
        }
    }

    fn flags(&self) -> BsdfFlags {
        self.nested.flags() | BsdfFlags::GLOSSY | BsdfFlags::REFLECTION
    }
}

/// Builds a `roughcoating` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", true)?;
    let distribution = MicrofacetParams::from_object(obj, 0.1, true, cache)?;
    let nested = nested_bsdf(obj, cache)?;
    let thickness = obj.props.float("thickness", 1.0)? as f32;
    if !(thickness >= 0.0 && thickness.is_finite()) {
        return Err(Error::at(
            &obj.location,
            format!(
                "{}: thickness must be ≥ 0, got {thickness}",
                obj.plugin_type
            ),
        ));
    }
    let sigma_a = texture_param(&obj.props, "sigmaA", 0.0, cache)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let specular_reflectance =
        EnergyConservation::new(obj)?.check(sr, "specularReflectance", 1.0, cache);
    let (lo, hi) = distribution.alpha_range();
    let (lo, hi) = (
        lo.max(crate::microfacet::ALPHA_MIN),
        hi.max(crate::microfacet::ALPHA_MIN),
    );
    Ok(Bsdf::RoughCoating(RoughCoating {
        eta,
        transmittance: cache.rough_transmittance(Part::Directional, distribution.kind, eta, lo, hi),
        distribution,
        thickness,
        specular_weight: layer_weight(&sigma_a, thickness),
        sigma_a,
        specular_reflectance,
        nested: Box::new(nested),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::microfacet::MicrofacetType;

    fn rough_coat(nested: Bsdf, alpha: f32) -> Bsdf {
        let kind = MicrofacetType::Beckmann;
        Bsdf::RoughCoating(RoughCoating {
            eta: 1.5,
            distribution: MicrofacetParams::constant(kind, alpha, true),
            thickness: 1.0,
            sigma_a: constant(0.1),
            specular_reflectance: constant(1.0),
            nested: Box::new(nested),
            specular_weight: layer_weight(&constant(0.1), 1.0),
            transmittance: Arc::new(RoughTransmittance::new(kind, 1.5, alpha, alpha, true)),
        })
    }

    #[test]
    fn sampling_matches_pdf_over_rough_and_smooth_bases() {
        let diffuse = Bsdf::Diffuse(Diffuse {
            reflectance: constant(0.7),
        });
        let metal =
            super::super::roughconductor::tests::mirror_metal(MicrofacetType::Ggx, 0.3, 0.3, true);
        for nested in [diffuse, metal] {
            let b = rough_coat(nested, 0.2);
            for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.8, 0.0, 0.6)] {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                sample_matches_eval(&b, wi);
                let (a, se) = albedo_se(&b, wi);
                assert!(a <= 1.0 + 4.0 * se, "albedo {a}");
            }
            no_nan_at_grazing(&b);
        }
    }
}
