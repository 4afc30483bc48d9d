//! `phong`: the modified (energy-normalised) Phong model, Mitsuba 0.6's `Phong`.
//!
//! `f = ρd/π + ρs (n + 2)/(2π) cos^n α`, α the angle between `wo` and the mirror direction of
//! `wi` (Lafortune & Willems 1994). Not physically based — prefer the microfacet plugins — but
//! common in exported scenes. The two lobes are sampled in proportion to the reflectances'
//! luminances; the specular lobe by the `cos^(n+1)` density around the mirror direction.
//! One-sided. The reflectances' sum is kept ≤ 1 (`ensureEnergyConservation`).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `exponent` | float or texture | 30 | the Phong exponent n |
//! | `specularReflectance` | spectrum or texture | 0.2 | ρs |
//! | `diffuseReflectance` | spectrum or texture | 0.5 | ρd |
//!
//! ```xml
//! <bsdf type="phong">
//!     <float name="exponent" value="80"/>
//!     <spectrum name="specularReflectance" value="0.2"/>
//! </bsdf>
//! ```

use super::params::EnergyConservation;
use super::plastic::lobe_weight;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::frame::Frame;
use crate::math::mirror;
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::texture::{float_texture_param, texture_param, FloatTexture, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, Result};
use std::f32::consts::{FRAC_1_PI, PI};

#[derive(Clone, Debug)]
pub struct Phong {
    pub exponent: FloatTexture,
    pub specular_reflectance: Texture,
    pub diffuse_reflectance: Texture,
    pub specular_weight: f32,
}

/// `cos^n α` of the angle between `wo` and the mirror direction `r`, from `1 − cos α = |wo − r|²/2`
/// (accurate for the sharp lobes of large exponents, where `wo·r` rounds to 1 in f32); 0 when
/// α ≥ 90°.
#[inline]
fn lobe(wo: Vec3, r: Vec3, n: f32) -> f32 {
    let d2 = (wo - r).length_squared();
    if d2 >= 2.0 {
        return 0.0;
    }
    (n * libm::log1pf(-0.5 * d2)).exp()
}

impl BsdfModel for Phong {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let mut f = self.diffuse_reflectance.lookup(ctx) * FRAC_1_PI;
        let n = self.exponent.eval(ctx.uv);
        let c = lobe(wo, mirror(wi), n);
        if c > 0.0 {
            f += self.specular_reflectance.lookup(ctx) * ((n + 2.0) * 0.5 * FRAC_1_PI * c);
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
        if wi.z <= 0.0 {
            return None;
        }
        let (wo, flags) = if u < self.specular_weight {
            let n = self.exponent.eval(ctx.uv);
            // cos α = u^(1/(n+1)), sin²α = −expm1(2 ln u/(n+1)) (precise for sharp lobes)
            let l = u2.y.max(f32::MIN_POSITIVE).ln() / (n + 1.0);
            let cos_a = l.exp();
            let sin_a = (-libm::expm1f(2.0 * l)).clamp(0.0, 1.0).sqrt();
            let (s, c) = (2.0 * PI * u2.x).sin_cos();
            let local = Vec3::new(sin_a * c, sin_a * s, cos_a);
            let wo = Frame::from_normal(mirror(wi)).to_world(local);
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
        let n = self.exponent.eval(ctx.uv);
        let spec = lobe(wo, mirror(wi), n) * (n + 1.0) * 0.5 * FRAC_1_PI;
        let w = self.specular_weight;
        w * spec + (1.0 - w) * cosine_hemisphere_pdf(wo.z)
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}

/// Builds a `phong` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let exponent = float_texture_param(&obj.props, "exponent", 30.0, cache)?;
    if exponent.range().0 < 0.0 {
        return Err(Error::at(
            &obj.location,
            "phong: the exponent must not be negative",
        ));
    }
    let sr = texture_param(&obj.props, "specularReflectance", 0.2, cache)?;
    let dr = texture_param(&obj.props, "diffuseReflectance", 0.5, cache)?;
    let (specular_reflectance, diffuse_reflectance) = EnergyConservation::new(obj)?.check_pair(
        sr,
        dr,
        ("specularReflectance", "diffuseReflectance"),
        1.0,
        cache,
    );
    Ok(Bsdf::Phong(Phong {
        exponent,
        specular_weight: lobe_weight(&specular_reflectance, &diffuse_reflectance),
        specular_reflectance,
        diffuse_reflectance,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    fn phong(n: f32, s: f32, d: f32) -> Bsdf {
        Bsdf::Phong(Phong {
            exponent: FloatTexture::constant(n),
            specular_reflectance: constant(s),
            diffuse_reflectance: constant(d),
            specular_weight: lobe_weight(&constant(s), &constant(d)),
        })
    }

    #[test]
    fn lobes_sample_and_integrate_as_documented() {
        for (n, s, d) in [(30.0, 0.2, 0.5), (1.07, 0.03, 0.6), (500.0, 0.5, 0.0)] {
            let b = phong(n, s, d);
            for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.6, 0.0, 0.8)] {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                sample_matches_eval(&b, wi);
            }
            no_nan_at_grazing(&b);
            // At normal incidence the specular lobe, cut by the horizon only far out, integrates
            // to ρs·(n+2)/(n+1)·∫cos^n·cos... : the whole BSDF stays ≤ ρs + ρd.
            let (a, se) = albedo_se(&b, Vec3::Z);
            assert!(a <= s + d + 4.0 * se, "{a}");
        }
        // Normal incidence, normal exit: f = ρd/π + ρs (n+2)/2π.
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let f = phong(30.0, 0.2, 0.5).eval(Vec3::Z, Vec3::Z, &ctx)[0];
        assert!((f - (0.5 * FRAC_1_PI + 0.2 * 32.0 * 0.5 * FRAC_1_PI)).abs() < 1e-5);
    }
}
