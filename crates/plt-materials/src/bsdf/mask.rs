//! `mask`: makes a BSDF partially transparent (leaves, fences), Mitsuba 0.6's `Mask`.
//!
//! `opacity` α blends the nested BSDF with a pass-through: a fraction α scatters as the nested
//! BSDF, `1 − α` continues straight on (`wo = −wi`, the [`BsdfFlags::NULL`] delta lobe). The
//! lobe is chosen with the opacity averaged over the path's wavelengths, so a spectral opacity
//! stays unbiased.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `opacity` | spectrum or texture | 0.5 | opacity in [0, 1] (1 = opaque) |
//! | (nested) | bsdf | required | the opaque part's BSDF |
//!
//! ```xml
//! <bsdf type="mask">
//!     <texture name="opacity" type="bitmap">
//!         <string name="filename" value="leaf_alpha.png"/>
//!     </texture>
//!     <bsdf type="diffuse"/>
//! </bsdf>
//! ```

use super::coating::nested_bsdf;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::sampling::ONE_MINUS_EPSILON;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::{SampledSpectrum, Spectrum};
use plt_xml::{Error, Object, Result};

#[derive(Clone, Debug)]
pub struct Mask {
    pub opacity: Texture,
    pub nested: Box<Bsdf>,
}

impl BsdfModel for Mask {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        self.nested.eval(wi, wo, ctx) * self.opacity.lookup(ctx)
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        let alpha = self.opacity.lookup(ctx);
        let p = alpha.average().clamp(0.0, 1.0);
        if u < p {
            let s = self
                .nested
                .sample(wi, (u / p).min(ONE_MINUS_EPSILON), u2, ctx)?;
            if s.delta {
                return BsdfSample::delta(s.wo, s.weight() * alpha / p, s.pdf * p, s.flags, s.eta);
            }
            // The pass-through is a delta: the continuous part is the nested one, scaled.
            return Some(BsdfSample::smooth(
                s.wo,
                s.f * alpha,
                s.pdf * p,
                s.flags,
                s.eta,
            ));
        }
        let w = (SampledSpectrum::splat(1.0) - alpha) / (1.0 - p);
        BsdfSample::delta(
            -wi,
            w,
            1.0 - p,
            BsdfFlags::NULL | BsdfFlags::TRANSMISSION,
            1.0,
        )
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        let p = self.opacity.lookup(ctx).average().clamp(0.0, 1.0);
        self.nested.pdf(wi, wo, ctx) * p
    }

    fn flags(&self) -> BsdfFlags {
        self.nested.flags() | BsdfFlags::NULL | BsdfFlags::TRANSMISSION | BsdfFlags::DELTA
    }

    fn is_lossless(&self) -> bool {
        self.nested.is_lossless()
    }
}

/// Builds a `mask` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let opacity = texture_param(&obj.props, "opacity", 0.5, cache)?;
    let negative = matches!(&opacity, Texture::Constant(Spectrum::Constant(v)) if *v < 0.0);
    if negative || opacity.max_value() > 1.0 {
        return Err(Error::at(
            &obj.location,
            format!(
                "mask: opacity must lie in [0, 1] (its maximum is {})",
                opacity.max_value()
            ),
        ));
    }
    let nested = nested_bsdf(obj, cache)?;
    Ok(Bsdf::Mask(Mask {
        opacity,
        nested: Box::new(nested),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    #[test]
    fn opacity_splits_between_the_bsdf_and_a_pass_through() {
        let b = Bsdf::Mask(Mask {
            opacity: constant(0.3),
            nested: Box::new(Bsdf::Diffuse(Diffuse {
                reflectance: constant(0.5),
            })),
        });
        let wi = Vec3::new(0.2, 0.1, 0.97).normalize();
        chi2_check(&b, wi);
        sample_matches_eval(&b, wi);
        // albedo = 0.3·0.5 + 0.7
        let (a, se) = albedo_se(&b, wi);
        assert!((a - 0.85).abs() < 4.0 * se + 1e-4, "{a}");
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let s = b.sample(wi, 0.9, Vec2::splat(0.3), &ctx).unwrap();
        assert!(s.flags.contains(BsdfFlags::NULL) && s.wo == -wi);
        no_nan_at_grazing(&b);
    }
}
