//! `twosided`: makes a one-sided BSDF two-sided, Mitsuba 0.6's `TwoSidedBRDF`.
//!
//! When `wi` is below the surface (`wi.z < 0`), both directions are mirrored through the
//! tangent plane (`z → −z`) and the back BSDF is evaluated on the front side; sampled `wo` are
//! mirrored back. With one nested BSDF it serves both sides; with two, the first is the front
//! and the second the back (Mitsuba 0.6 allows both forms).
//!
//! | parameter | type | meaning |
//! |---|---|---|
//! | (nested) | bsdf | one or two BSDFs without transmission |
//!
//! ```xml
//! <bsdf type="twosided" id="white">
//!     <bsdf type="diffuse">
//!         <rgb name="reflectance" value="0.725, 0.71, 0.68"/>
//!     </bsdf>
//! </bsdf>
//! ```

use super::{build_bsdf, Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct TwoSided {
    pub front: Box<Bsdf>,
    pub back: Box<Bsdf>,
}

#[inline]
fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

impl TwoSided {
    /// The side that serves incident direction `wi` and `wi` as that side sees it.
    #[inline]
    pub fn side(&self, wi: Vec3) -> (&Bsdf, Vec3) {
        if wi.z < 0.0 {
            (&self.back, flip(wi))
        } else {
            (&self.front, wi)
        }
    }
}

impl BsdfModel for TwoSided {
    #[inline]
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z < 0.0 {
            self.back.eval(flip(wi), flip(wo), ctx)
        } else {
            self.front.eval(wi, wo, ctx)
        }
    }

    #[inline]
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z < 0.0 {
            let mut s = self.back.sample(flip(wi), u, u2, ctx)?;
            s.wo = flip(s.wo);
            Some(s)
        } else {
            self.front.sample(wi, u, u2, ctx)
        }
    }

    #[inline]
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z < 0.0 {
            self.back.pdf(flip(wi), flip(wo), ctx)
        } else {
            self.front.pdf(wi, wo, ctx)
        }
    }

    fn flags(&self) -> BsdfFlags {
        self.front.flags() | self.back.flags()
    }

    fn is_lossless(&self) -> bool {
        self.front.is_lossless() && self.back.is_lossless()
    }
}

/// Builds a `twosided` BSDF from its one or two nested BSDFs.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let nested = obj.props.objects(ObjectKind::Bsdf);
    let (front, back) = match nested.as_slice() {
        [one] => {
            let b = build_bsdf(one, cache)?;
            (b.clone(), b)
        }
        [f, b] => (build_bsdf(f, cache)?, build_bsdf(b, cache)?),
        _ => {
            return Err(Error::at(
                &obj.location,
                format!(
                    "twosided needs one or two nested BSDFs, found {}",
                    nested.len()
                ),
            ))
        }
    };
    for b in [&front, &back] {
        if b.flags().contains(BsdfFlags::TRANSMISSION) {
            return Err(Error::at(
                &obj.location,
                "twosided: nested BSDFs must not transmit light (use them directly)",
            ));
        }
    }
    Ok(Bsdf::TwoSided(TwoSided {
        front: Box::new(front),
        back: Box::new(back),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::test_util::*;
    use super::*;
    use crate::texture::Texture;
    use plt_spectrum::Spectrum;

    fn diffuse(rho: f32) -> Bsdf {
        Bsdf::Diffuse(Diffuse {
            reflectance: Texture::Constant(Spectrum::constant(rho)),
        })
    }

    fn two(front: f32, back: f32) -> Bsdf {
        Bsdf::TwoSided(TwoSided {
            front: Box::new(diffuse(front)),
            back: Box::new(diffuse(back)),
        })
    }

    #[test]
    fn symmetric_under_mirroring() {
        let b = two(0.5, 0.5);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let mut r = rng(3);
        use rand::Rng;
        for _ in 0..1000 {
            let a = crate::sampling::square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
            let c = crate::sampling::square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
            assert_eq!(b.eval(a, c, &ctx).0, b.eval(flip(a), flip(c), &ctx).0);
            assert_eq!(b.pdf(a, c, &ctx), b.pdf(flip(a), flip(c), &ctx));
            // same side → ρ/π, opposite sides → 0 (no transmission)
            let same = a.z * c.z > 0.0;
            assert_eq!(!b.eval(a, c, &ctx).is_black(), same);
        }
        // sampling from below lands below
        let s = b
            .sample(Vec3::new(0.0, 0.6, -0.8), 0.5, Vec2::new(0.2, 0.7), &ctx)
            .unwrap();
        assert!(s.wo.z < 0.0);
    }

    #[test]
    fn back_material_and_furnace_from_both_sides() {
        let b = two(0.8, 0.2);
        furnace_check(&b, Vec3::new(0.3, 0.0, 0.954).normalize(), 0.8);
        furnace_check(&b, Vec3::new(0.3, 0.0, -0.954).normalize(), 0.2);
        chi2_check(&b, Vec3::new(0.1, 0.4, -0.91).normalize());
        no_nan_at_grazing(&b);
    }

    /// `diffuse_reflectance` names the texture of the side `wi` selects (none for other BSDFs),
    /// and a context carrying its value gives eval and sample bit for bit what the lookup gives.
    #[test]
    fn looked_up_reflectance_is_the_sides_and_gives_the_same_values() {
        let b = two(0.8, 0.2);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let (up, down) = (Vec3::new(0.3, 0.1, 0.95), Vec3::new(-0.2, 0.3, -0.93));
        for (wi, wo, rho) in [(up, Vec3::new(0.5, -0.1, 0.86), 0.8), (down, -up, 0.2)] {
            let tex = b.diffuse_reflectance(wi).expect("a diffuse side");
            let looked_up = tex.lookup(&ctx);
            assert_eq!(looked_up.0, Spectrum::constant(rho).sample(&w).0);
            let cached = ctx.with_reflectance(looked_up);
            assert_eq!(b.eval(wi, wo, &cached).0, b.eval(wi, wo, &ctx).0);
            assert!(!b.eval(wi, wo, &ctx).is_black());
            let (s0, s1) = (
                b.sample(wi, 0.3, Vec2::new(0.6, 0.2), &ctx).unwrap(),
                b.sample(wi, 0.3, Vec2::new(0.6, 0.2), &cached).unwrap(),
            );
            assert_eq!((s0.f.0, s0.wo, s0.pdf), (s1.f.0, s1.wo, s1.pdf));
            // the value is used, not looked up again
            let other = ctx.with_reflectance(SampledSpectrum::splat(0.5));
            let f = b.eval(wi, wo, &other);
            assert_eq!(f.0, [0.5 * std::f32::consts::FRAC_1_PI; 4]);
        }
        let half = Bsdf::TwoSided(TwoSided {
            front: Box::new(diffuse(0.5)),
            back: Box::new(Bsdf::Null(super::super::null::Null)),
        });
        assert!(half.diffuse_reflectance(down).is_none());
        assert!(half.diffuse_reflectance(up).is_some());
    }
}
