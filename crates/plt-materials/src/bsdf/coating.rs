//! `coating`: a smooth dielectric layer of given thickness and absorption over any BSDF,
//! Mitsuba 0.6's `SmoothCoating` (Weidlich & Wilkie 2007).
//!
//! The layer's top reflects with the Fresnel reflectance `R12` (a delta lobe); light that enters
//! is refracted, attenuated by `exp(−σa d (1/cos θi′ + 1/cos θo′))` on the way down and up,
//! scattered by the nested BSDF at the refracted directions, and refracted out:
//! `f = f_nested(wi′, wo′) (1 − R12)(1 − R21) A / η²`. Internal reflections at the layer's top
//! are not followed (a single bounce). Lobe selection follows `R12`, steered by the layer's mean
//! absorption. Works from both sides for the coat's reflection; the nested BSDF decides the rest.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intIOR`, `extIOR` | float or string | `bk7`, `air` | indices of the layer and its exterior (must differ) |
//! | `thickness` | float | 1 | layer thickness, in the inverse units of `sigmaA` |
//! | `sigmaA` | spectrum or texture | 0 | absorption coefficient of the layer |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the top reflection |
//! | (nested) | bsdf | required | the base |
//!
//! ```xml
//! <bsdf type="coating">
//!     <float name="intIOR" value="1.7"/>
//!     <bsdf type="roughconductor"/>
//! </bsdf>
//! ```

use super::params::{relative_ior, EnergyConservation};
use super::{build_bsdf, Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::mirror;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct Coating {
    /// Layer index over exterior index.
    pub eta: f32,
    pub thickness: f32,
    pub sigma_a: Texture,
    pub specular_reflectance: Texture,
    pub nested: Box<Bsdf>,
    pub specular_weight: f32,
}

/// Refraction into the layer keeping the side: `(R, w′)` with `w′.z` of `w.z`'s sign.
#[inline]
pub(crate) fn refract_in(w: Vec3, eta: f32) -> (f32, Vec3) {
    let (r, cos_t) = fresnel_dielectric(w.z.abs(), eta);
    (
        r,
        Vec3::new(w.x / eta, w.y / eta, cos_t.abs().copysign(w.z)),
    )
}

/// Refraction out of the layer keeping the side.
#[inline]
pub(crate) fn refract_out(w: Vec3, eta: f32) -> (f32, Vec3) {
    let (r, cos_t) = fresnel_dielectric(w.z.abs(), 1.0 / eta);
    (
        r,
        Vec3::new(w.x * eta, w.y * eta, cos_t.abs().copysign(w.z)),
    )
}

/// The nested BSDF the layer wraps: exactly one.
pub(crate) fn nested_bsdf(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    match obj.props.objects(ObjectKind::Bsdf).as_slice() {
        [one] => build_bsdf(one, cache),
        other => Err(Error::at(
            &obj.location,
            format!(
                "{} needs exactly one nested BSDF, found {}",
                obj.plugin_type,
                other.len()
            ),
        )),
    }
}

/// The specular sampling weight of a layer with mean absorption `sigma_a` over `thickness`.
pub(crate) fn layer_weight(sigma_a: &Texture, thickness: f32) -> f32 {
    let avg_absorption = (-2.0 * thickness * sigma_a.mean_luminance()).exp();
    1.0 / (avg_absorption + 1.0)
}

impl Coating {
    #[inline]
    fn p_specular(&self, r12: f32) -> f32 {
        super::plastic::steer(r12, self.specular_weight)
    }

    /// Absorption on the way through the layer along the refracted directions.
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
        let path = 1.0 / wi.z.abs() + 1.0 / wo.z.abs();
        (sigma * -path).exp()
    }
}

impl BsdfModel for Coating {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        let (r12, wi_in) = refract_in(wi, self.eta);
        let (r21, wo_in) = refract_in(wo, self.eta);
        if r12 >= 1.0 || r21 >= 1.0 {
            return SampledSpectrum::zero();
        }
        self.nested.eval(wi_in, wo_in, ctx)
            * self.absorption(wi_in, wo_in, ctx)
            * ((1.0 - r12) * (1.0 - r21) / (self.eta * self.eta))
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
        let (r12, wi_in) = refract_in(wi, self.eta);
        let p_spec = self.p_specular(r12);
        if u < p_spec {
            let w = self.specular_reflectance.lookup(ctx) * (r12 / p_spec);
            return BsdfSample::delta(mirror(wi), w, p_spec, BsdfFlags::REFLECTION, 1.0);
        }
        if r12 >= 1.0 {
            return None;
        }
        let un = ((u - p_spec) / (1.0 - p_spec)).min(crate::sampling::ONE_MINUS_EPSILON);
        let s = self.nested.sample(wi_in, un, u2, ctx)?;
        let (r21, wo) = refract_out(s.wo, self.eta);
        if r21 >= 1.0 || wo.z == 0.0 {
            return None;
        }
        if s.delta {
            let w = s.weight()
                * self.absorption(wi_in, s.wo, ctx)
                * ((1.0 - r12) * (1.0 - r21) / (1.0 - p_spec));
            return BsdfSample::delta(wo, w, s.pdf * (1.0 - p_spec), s.flags, s.eta);
        }
        let pdf = self.pdf(wi, wo, ctx);
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, s.flags, s.eta))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        let (r12, wi_in) = refract_in(wi, self.eta);
        let (r21, wo_in) = refract_in(wo, self.eta);
        if r12 >= 1.0 || r21 >= 1.0 || wo_in.z == 0.0 {
            return 0.0;
        }
        // dω′/dω = cos θo / (η² cos θo′)
        let jac = wo.z.abs() / (self.eta * self.eta * wo_in.z.abs());
        self.nested.pdf(wi_in, wo_in, ctx) * jac * (1.0 - self.p_specular(r12))
    }

    fn flags(&self) -> BsdfFlags {
        self.nested.flags() | BsdfFlags::DELTA | BsdfFlags::REFLECTION
    }
}

/// Builds a `coating` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", true)?;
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
    Ok(Bsdf::Coating(Coating {
        eta,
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

    fn coat(nested: Bsdf, sigma: f32) -> Bsdf {
        Bsdf::Coating(Coating {
            eta: 1.5,
            thickness: 1.0,
            sigma_a: constant(sigma),
            specular_reflectance: constant(1.0),
            specular_weight: layer_weight(&constant(sigma), 1.0),
            nested: Box::new(nested),
        })
    }

    fn lambert(rho: f32) -> Bsdf {
        Bsdf::Diffuse(Diffuse {
            reflectance: constant(rho),
        })
    }

    #[test]
    fn coated_diffuse_samples_consistently() {
        for sigma in [0.0, 0.5] {
            let b = coat(lambert(0.7), sigma);
            for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.85, 0.0, 0.53)] {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                sample_matches_eval(&b, wi);
            }
            no_nan_at_grazing(&b);
        }
    }

    #[test]
    fn energy_of_a_coated_mirror() {
        // A clear coat over an ideal mirror (conductor "none"): reflected R12 at the top, the
        // rest reaches the mirror and leaves with (1 − R21); single-bounce model, so the
        // albedo is R12 + (1 − R12)(1 − R21) with R21 = R12 by symmetry of the refraction.
        let mirror = Bsdf::Conductor(super::super::conductor::Conductor {
            film: None,
            index: super::super::conductor::ConductorIndex {
                eta: plt_spectrum::Spectrum::constant(0.0),
                k: plt_spectrum::Spectrum::constant(1.0),
            },
            specular_reflectance: constant(1.0),
        });
        let b = coat(mirror, 0.0);
        for wi in [Vec3::Z, Vec3::new(0.6, 0.0, 0.8)] {
            let r = fresnel_dielectric(wi.z, 1.5).0;
            let want = r + (1.0 - r) * (1.0 - r);
            let (a, se) = albedo_se(&b, wi);
            assert!((a - want).abs() < 4.0 * se + 1e-4, "{wi}: {a} vs {want}");
        }
        // absorption darkens: exp(−2σd/cos θ′) at normal incidence
        let dark = coat(lambert(1.0), 1.0);
        let clear = coat(lambert(1.0), 0.0);
        assert!(albedo(&dark, Vec3::Z) < 0.5 * albedo(&clear, Vec3::Z));
    }
}
