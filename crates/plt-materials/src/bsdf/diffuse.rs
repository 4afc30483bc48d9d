//! `diffuse`: the ideal Lambertian reflector, `f = ρ / π`.
//!
//! One-sided, as Mitsuba 0.6's `SmoothDiffuse`: black when `wi` or `wo` is below the surface
//! (wrap it in [`twosided`](super::twosided) for a two-sided material). Sampling is
//! cosine-weighted (`pdf = cos θₒ / π`), so the sample weight `f·cos/pdf` is exactly `ρ`.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `reflectance` (or `diffuseReflectance`) | spectrum or texture | 0.5 | albedo ρ |
//! | `ensureEnergyConservation` | boolean | true | scale ρ down (with a warning) where it exceeds 1 |
//!
//! ```xml
//! <bsdf type="diffuse">
//!     <srgb name="reflectance" value="#6d7185"/>
//! </bsdf>
//! ```

use super::params::EnergyConservation;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Debug)]
pub struct Diffuse {
    pub reflectance: Texture,
}

impl Diffuse {
    /// ρ at the query: the caller's value when it has one ([`BsdfContext::reflectance`]).
    #[inline]
    fn rho<const N: usize>(&self, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        match ctx.reflectance {
            Some(rho) => rho,
            None => self.reflectance.lookup(ctx),
        }
    }
}

impl BsdfModel for Diffuse {
    #[inline]
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.rho(ctx) * FRAC_1_PI
    }

    #[inline]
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
        let wo = square_to_cosine_hemisphere(u2);
        let pdf = cosine_hemisphere_pdf(wo.z);
        if pdf <= 0.0 {
            return None;
        }
        Some(BsdfSample {
            wo,
            f: self.rho(ctx) * FRAC_1_PI,
            pdf,
            delta: false,
            flags: BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
            eta: 1.0,
        })
    }

    #[inline]
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, _ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        cosine_hemisphere_pdf(wo.z)
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}

/// Builds a `diffuse` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    let name = if props.has("reflectance") || !props.has("diffuseReflectance") {
        "reflectance"
    } else {
        "diffuseReflectance"
    };
    let reflectance = texture_param(props, name, 0.5, cache)?;
    let reflectance = EnergyConservation::new(obj)?.check(reflectance, name, 1.0, cache);
    Ok(Bsdf::Diffuse(Diffuse { reflectance }))
}

#[cfg(test)]
mod tests {
    use super::super::test_util::*;
    use super::*;
    use plt_spectrum::Spectrum;

    fn diffuse(rho: f32) -> Bsdf {
        Bsdf::Diffuse(Diffuse {
            reflectance: Texture::Constant(Spectrum::constant(rho)),
        })
    }

    #[test]
    fn white_furnace_integrates_to_albedo() {
        for rho in [0.3, 0.8, 1.0] {
            for wi in [
                Vec3::Z,
                Vec3::new(0.6, 0.0, 0.8),
                Vec3::new(0.0, -0.999, 0.0447).normalize(),
            ] {
                furnace_check(&diffuse(rho), wi, rho);
            }
        }
    }

    #[test]
    fn sampling_matches_pdf() {
        chi2_check(&diffuse(0.7), Vec3::new(0.3, 0.2, 0.93).normalize());
    }

    #[test]
    fn black_from_below_and_no_nan_at_grazing() {
        let b = diffuse(0.5);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let below = Vec3::new(0.0, 0.6, -0.8);
        assert!(b.eval(below, Vec3::Z, &ctx).is_black());
        assert!(b.eval(Vec3::Z, below, &ctx).is_black());
        assert_eq!(b.pdf(below, Vec3::Z, &ctx), 0.0);
        assert!(b.sample(below, 0.5, Vec2::new(0.3, 0.3), &ctx).is_none());
        no_nan_at_grazing(&b);
    }

    #[test]
    fn eval_is_rho_over_pi() {
        let b = diffuse(0.6);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let f = b.eval(Vec3::Z, Vec3::new(0.6, 0.0, 0.8), &ctx);
        assert!((f[0] - 0.6 * FRAC_1_PI).abs() < 1e-7);
    }
}
