//! `null`: a surface that does not interact with light (Mitsuba 0.6's `NullBSDF`).
//!
//! Every ray passes straight through (`wo = −wi`, weight 1), a delta lobe flagged
//! [`BsdfFlags::NULL`]. Useful for shapes that only bound a medium or carry an emitter.
//!
//! ```xml
//! <bsdf type="null"/>
//! ```

use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct Null;

impl BsdfModel for Null {
    fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        _u: f32,
        _u2: Vec2,
        _ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        BsdfSample::delta(-wi, SampledSpectrum::splat(1.0), 1.0, self.flags(), 1.0)
    }

    fn pdf<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> f32 {
        0.0
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::NULL | BsdfFlags::TRANSMISSION | BsdfFlags::DELTA
    }

    fn is_lossless(&self) -> bool {
        true
    }
}

/// Builds a `null` BSDF.
pub fn build(_obj: &Object, _cache: &mut BuildCache) -> Result<Bsdf> {
    Ok(Bsdf::Null(Null))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    #[test]
    fn passes_straight_through_with_weight_one() {
        let b = Bsdf::Null(Null);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let wi = Vec3::new(0.3, -0.2, 0.93).normalize();
        let s = b.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
        assert_eq!(s.wo, -wi);
        assert!(s.delta && s.flags.contains(BsdfFlags::NULL));
        assert!((s.weight()[0] - 1.0).abs() < 1e-6);
        assert!(b.eval(wi, -wi, &ctx).is_black() && b.pdf(wi, -wi, &ctx) == 0.0);
        assert!((albedo(&b, wi) - 1.0).abs() < 1e-6 && b.is_lossless());
        no_nan_at_grazing(&b);
    }
}
