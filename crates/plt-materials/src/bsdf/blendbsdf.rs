//! `blendbsdf`: a spatially varying blend of two BSDFs, Mitsuba 0.6's `BlendBSDF`.
//!
//! `f = (1 − w) f₀ + w f₁` with the weight `w` (clamped to [0, 1]) a number or a texture (its
//! mean RGB value); each side is sampled with its weight.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `weight` | float or texture | 0.5 | blend weight of the second BSDF |
//! | (nested) | bsdf | 2 | the two BSDFs |
//!
//! ```xml
//! <bsdf type="blendbsdf">
//!     <texture name="weight" type="bitmap"><string name="filename" value="mask.png"/></texture>
//!     <bsdf type="conductor"/>
//!     <bsdf type="roughplastic"/>
//! </bsdf>
//! ```

use super::{build_bsdf, mix, Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::texture::{float_texture_param, FloatTexture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct Blend {
    pub weight: FloatTexture,
    pub parts: Box<[Bsdf; 2]>,
}

impl Blend {
    #[inline]
    fn weights(&self, uv: Vec2) -> [f32; 2] {
        let w = self.weight.eval(uv).clamp(0.0, 1.0);
        [1.0 - w, w]
    }
}

impl BsdfModel for Blend {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        let w = self.weights(ctx.uv);
        mix::eval(&self.parts[..], |i| w[i], wi, wo, ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let w = self.weights(ctx.uv);
        mix::sample(&self.parts[..], |i| w[i], |i| w[i], wi, u, u2, ctx)
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        let w = self.weights(ctx.uv);
        mix::pdf(&self.parts[..], |i| w[i], wi, wo, ctx)
    }

    fn flags(&self) -> BsdfFlags {
        self.parts[0].flags() | self.parts[1].flags()
    }

    fn is_lossless(&self) -> bool {
        self.parts.iter().all(Bsdf::is_lossless)
    }
}

/// Builds a `blendbsdf`.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let weight = float_texture_param(&obj.props, "weight", 0.5, cache)?;
    let nested = obj.props.objects(ObjectKind::Bsdf);
    let [a, b] = nested.as_slice() else {
        return Err(Error::at(
            &obj.location,
            format!(
                "blendbsdf needs exactly two nested BSDFs, found {}",
                nested.len()
            ),
        ));
    };
    Ok(Bsdf::Blend(Blend {
        weight,
        parts: Box::new([build_bsdf(a, cache)?, build_bsdf(b, cache)?]),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::roughconductor::tests::mirror_metal;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::microfacet::MicrofacetType;

    #[test]
    fn blend_is_the_weighted_sum() {
        let d = Bsdf::Diffuse(Diffuse {
            reflectance: constant(0.6),
        });
        let m = mirror_metal(MicrofacetType::Beckmann, 0.3, 0.3, true);
        let b = Bsdf::Blend(Blend {
            weight: FloatTexture::constant(0.25),
            parts: Box::new([d.clone(), m.clone()]),
        });
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let (wi, wo) = (Vec3::new(0.3, 0.0, 0.954), Vec3::new(-0.2, 0.1, 0.97));
        let (wi, wo) = (wi.normalize(), wo.normalize());
        let want = 0.75 * d.eval(wi, wo, &ctx)[0] + 0.25 * m.eval(wi, wo, &ctx)[0];
        assert!((b.eval(wi, wo, &ctx)[0] - want).abs() < 1e-6);
        chi2_check(&b, wi);
        sample_matches_eval(&b, wi);
        no_nan_at_grazing(&b);
    }
}
