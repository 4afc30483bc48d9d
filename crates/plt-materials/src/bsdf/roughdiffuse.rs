//! `roughdiffuse`: the Oren–Nayar (1994) model of a rough diffuse surface, Mitsuba 0.6's
//! `RoughDiffuse`.
//!
//! A surface of V-cavities with Lambertian facets whose slopes have RMS `alpha` (Beckmann
//! convention; Oren–Nayar's σ is `alpha/√2`, the conversion 0.6 uses). The full model includes
//! the interreflection term (∝ ρ²); `useFastApprox` selects the simpler two-coefficient
//! approximation. `alpha` = 0 is exactly Lambertian. Sampling is cosine-weighted; the model
//! loses a little energy at high roughness and grazing angles (plt chi2 reports it). One-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `reflectance` (or `diffuseReflectance`) | spectrum or texture | 0.5 | albedo ρ of the facets |
//! | `alpha` | float or texture | 0.2 | RMS facet slope |
//! | `useFastApprox` | boolean | false | the qualitative approximation instead of the full model |
//!
//! ```xml
//! <bsdf type="roughdiffuse">
//!     <rgb name="reflectance" value="0.6, 0.3, 0.2"/>
//!     <float name="alpha" value="0.5"/>
//! </bsdf>
//! ```

use super::params::EnergyConservation;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::texture::{float_texture_param, texture_param, FloatTexture, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, Result};
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Debug)]
pub struct RoughDiffuse {
    pub reflectance: Texture,
    pub alpha: FloatTexture,
    pub fast_approx: bool,
}

impl RoughDiffuse {
    /// `f(wi, wo)/ρ`-style factors: returns `(A, B)` with `f = ρ/π · (A + B)` where `B` is the
    /// interreflection factor multiplying ρ (zero for the fast approximation).
    fn factors(&self, wi: Vec3, wo: Vec3, sigma2: f32) -> (f32, f32) {
        let sin_i = (1.0 - wi.z * wi.z).max(0.0).sqrt();
        let sin_o = (1.0 - wo.z * wo.z).max(0.0).sqrt();
        // cos(φo − φi) from the tangential components
        let cos_phi = if sin_i > 1e-4 && sin_o > 1e-4 {
            ((wi.x * wo.x + wi.y * wo.y) / (sin_i * sin_o)).clamp(-1.0, 1.0)
        } else {
            0.0
        };
        // α = max(θi, θo), β = min(θi, θo)
        let (sin_alpha, sin_beta, tan_beta) = if wi.z > wo.z {
            (sin_o, sin_i, sin_i / wi.z)
        } else {
            (sin_i, sin_o, sin_o / wo.z)
        };
        if self.fast_approx {
            let a = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
            let b = 0.45 * sigma2 / (sigma2 + 0.09);
            return (a + b * cos_phi.max(0.0) * sin_alpha * tan_beta, 0.0);
        }
        let theta_i = wi.z.clamp(-1.0, 1.0).acos();
        let theta_o = wo.z.clamp(-1.0, 1.0).acos();
        let (alpha, beta) = (theta_i.max(theta_o), theta_i.min(theta_o));
        let tmp = sigma2 / (sigma2 + 0.09);
        let tmp2 = 4.0 * FRAC_1_PI * FRAC_1_PI * alpha * beta;
        let tmp3 = 2.0 * beta * FRAC_1_PI;
        let c1 = 1.0 - 0.5 * sigma2 / (sigma2 + 0.33);
        let mut c2 = 0.45 * tmp;
        let c3 = 0.125 * tmp * tmp2 * tmp2;
        let c4 = 0.17 * sigma2 / (sigma2 + 0.13);
        if cos_phi > 0.0 {
            c2 *= sin_alpha;
        } else {
            c2 *= sin_alpha - tmp3 * tmp3 * tmp3;
        }
        // tan((α + β)/2) by the half-angle formula, with the cosines taken from the directions
        // (cos α = the smaller cosine) so that grazing pairs stay finite
        let (cos_alpha, cos_beta) = (wi.z.min(wo.z), wi.z.max(wo.z));
        let tan_half = (sin_alpha + sin_beta) / (cos_alpha + cos_beta);
        let single = c1 + cos_phi * c2 * tan_beta + (1.0 - cos_phi.abs()) * c3 * tan_half;
        let double = c4 * (1.0 - cos_phi * tmp3 * tmp3);
        (single, double)
    }
}

impl BsdfModel for RoughDiffuse {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        let sigma = self.alpha.eval(ctx.uv) * std::f32::consts::FRAC_1_SQRT_2;
        let (single, double) = self.factors(wi, wo, sigma * sigma);
        let rho = self.reflectance.lookup(ctx);
        (rho * single + rho * rho * double) * FRAC_1_PI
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
        let wo = square_to_cosine_hemisphere(u2);
        let pdf = cosine_hemisphere_pdf(wo.z);
        (pdf > 0.0).then(|| BsdfSample::smooth(wo, self.eval(wi, wo, ctx), pdf, self.flags(), 1.0))
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, _ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        cosine_hemisphere_pdf(wo.z)
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::GLOSSY | BsdfFlags::REFLECTION
    }
}

/// Builds a `roughdiffuse` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    let name = if props.has("reflectance") || !props.has("diffuseReflectance") {
        "reflectance"
    } else {
        "diffuseReflectance"
    };
    let reflectance = texture_param(props, name, 0.5, cache)?;
    let reflectance = EnergyConservation::new(obj)?.check(reflectance, name, 1.0, cache);
    let alpha = float_texture_param(props, "alpha", 0.2, cache)?;
    if alpha.range().0 < 0.0 {
        return Err(Error::at(
            &obj.location,
            "roughdiffuse: alpha must not be negative",
        ));
    }
    Ok(Bsdf::RoughDiffuse(RoughDiffuse {
        reflectance,
        alpha,
        fast_approx: props.bool("useFastApprox", false)?,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use plt_spectrum::Spectrum;

    fn oren_nayar(rho: f32, alpha: f32, fast: bool) -> Bsdf {
        Bsdf::RoughDiffuse(RoughDiffuse {
            reflectance: Texture::Constant(Spectrum::constant(rho)),
            alpha: FloatTexture::constant(alpha),
            fast_approx: fast,
        })
    }

    #[test]
    fn zero_roughness_is_lambert() {
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        for fast in [false, true] {
            let b = oren_nayar(0.7, 0.0, fast);
            for (wi, wo) in [
                (Vec3::Z, Vec3::new(0.6, 0.0, 0.8)),
                (Vec3::new(0.0, 0.8, 0.6), Vec3::new(0.6, 0.0, 0.8)),
            ] {
                let f = b.eval(wi, wo, &ctx)[0];
                assert!((f - 0.7 * FRAC_1_PI).abs() < 1e-6, "{f}");
            }
        }
    }

    #[test]
    fn oren_nayar_known_value() {
        // Fast model, σ² = α²/2 with α = √2·0.5 → σ² = 0.25: A = 1 − 0.5·0.25/0.58,
        // B = 0.45·0.25/0.34. Backscatter at θi = θo = 60°, φ equal: f = ρ/π (A + B sin60 tan60).
        let b = oren_nayar(1.0, std::f32::consts::SQRT_2 * 0.5, true);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let d = Vec3::new(0.866_025_4, 0.0, 0.5);
        let a = 1.0 - 0.5 * 0.25 / 0.58;
        let bb = 0.45 * 0.25 / 0.34;
        let want = (a + bb * 0.866_025_4 * 1.732_050_8) * FRAC_1_PI;
        assert!((b.eval(d, d, &ctx)[0] - want).abs() < 1e-5);
        // retro-reflection is stronger than forward scattering (the model's signature)
        let fwd = Vec3::new(-0.866_025_4, 0.0, 0.5);
        assert!(b.eval(d, d, &ctx)[0] > 1.5 * b.eval(d, fwd, &ctx)[0]);
    }

    #[test]
    fn sampling_albedo_and_finiteness() {
        for fast in [false, true] {
            let b = oren_nayar(0.8, 0.5, fast);
            chi2_check(&b, Vec3::new(0.5, 0.2, 0.84).normalize());
            no_nan_at_grazing(&b);
            // Energy: albedo below ρ·1.05 at normal incidence (the model's interreflection
            // term can add a few per cent at high roughness), above 0.8ρ.
            let a = albedo(&b, Vec3::Z);
            assert!(a < 0.8 * 1.05 && a > 0.8 * 0.8, "{a}");
        }
    }
}
