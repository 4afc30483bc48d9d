//! `dielectric`: a smooth interface between two dielectrics (glass, water), Mitsuba 0.6's
//! `SmoothDielectric`.
//!
//! Light is reflected with the Fresnel reflectance `R` and refracted by Snell's law with `1 − R`
//! (total internal reflection included); the choice is sampled with those probabilities, so the
//! sample weight is `specularReflectance` or `specularTransmittance` (times 1/η² for radiance on
//! refraction, see [`super::TransportMode`]). The index is a number (no dispersion), as in 0.6.
//! Two-sided: `wi` below the surface means light inside the medium.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intIOR` | float or string | `bk7` (1.5046) | interior index, or a medium name |
//! | `extIOR` | float or string | `air` (1.000277) | exterior index, or a medium name |
//! | `specularReflectance`, `specularTransmittance` | spectrum or texture | 1 | factors (should stay 1) |
//!
//! ```xml
//! <bsdf type="dielectric">
//!     <string name="intIOR" value="water"/>
//!     <string name="extIOR" value="air"/>
//! </bsdf>
//! ```

use super::params::{relative_ior, EnergyConservation};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample, TransportMode};
use crate::fresnel::fresnel_dielectric;
use crate::math::mirror;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct Dielectric {
    /// Interior over exterior index.
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
    /// A thin film on the exterior face (`thinfilm`): replaces the Fresnel reflectance.
    pub film: Option<std::sync::Arc<super::film_coat::FilmCoat>>,
}

/// The radiance scale 1/η² of refraction into a medium of relative index `eta_t` (the η of
/// `wo`'s side over `wi`'s), 1 for importance.
#[inline]
pub fn refraction_scale(mode: TransportMode, eta_t: f32) -> f32 {
    match mode {
        TransportMode::Radiance => 1.0 / (eta_t * eta_t),
        TransportMode::Importance => 1.0,
    }
}

/// True for the constant texture 1 (a factor that changes nothing).
pub(crate) fn is_one(t: &Texture) -> bool {
    matches!(t, Texture::Constant(plt_spectrum::Spectrum::Constant(v)) if *v == 1.0)
}

impl BsdfModel for Dielectric {
    fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        _u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z == 0.0 {
            return None;
        }
        let (r, cos_t) = fresnel_dielectric(wi.z, self.eta);
        // Under a film the reflectance is spectral: choose by its mean, weigh per wavelength.
        let film_r = self
            .film
            .as_ref()
            .map(|f| f.reflectance(wi.z, ctx.uv, ctx.wl));
        let r = film_r.map_or(r, |f| f.average());
        if u < r {
            let mut w = self.specular_reflectance.lookup(ctx);
            if let Some(f) = film_r {
                w = w * f * (1.0 / r);
            }
            BsdfSample::delta(mirror(wi), w, r, BsdfFlags::REFLECTION, 1.0)
        } else {
            // Snell: the tangential components scale by 1/η_t (η_t = the index ratio along wo).
            let eta_t = if cos_t < 0.0 {
                self.eta
            } else {
                1.0 / self.eta
            };
            let wo = Vec3::new(-wi.x / eta_t, -wi.y / eta_t, cos_t);
            let mut w = self.specular_transmittance.lookup(ctx) * refraction_scale(ctx.mode, eta_t);
            if let Some(f) = film_r {
                w = w * (SampledSpectrum::splat(1.0) - f) * (1.0 / (1.0 - r));
            }
            BsdfSample::delta(wo, w, 1.0 - r, BsdfFlags::TRANSMISSION, eta_t)
        }
    }

    fn pdf<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> f32 {
        0.0
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION
    }

    fn is_lossless(&self) -> bool {
        is_one(&self.specular_reflectance) && is_one(&self.specular_transmittance)
    }
}

/// Builds a `dielectric` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", false)?;
    super::params::read_wave_roughness(obj)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let st = texture_param(&obj.props, "specularTransmittance", 1.0, cache)?;
    Ok(Bsdf::Dielectric(Dielectric {
        eta,
        specular_reflectance: ec.check(sr, "specularReflectance", 1.0, cache),
        specular_transmittance: ec.check(st, "specularTransmittance", 1.0, cache),
        film: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    fn glass(eta: f32) -> Bsdf {
        Bsdf::Dielectric(Dielectric {
            eta,
            specular_reflectance: constant(1.0),
            specular_transmittance: constant(1.0),
            film: None,
        })
    }

    #[test]
    fn reflected_plus_transmitted_is_one() {
        let w = wl();
        for eta in [1.0001, 1.5, 3.0] {
            let b = glass(eta);
            assert!(b.is_lossless());
            for wi in [
                Vec3::Z,
                Vec3::new(0.6, 0.0, 0.8),
                Vec3::new(0.0, 0.999, 0.0447),
                Vec3::new(0.3, 0.0, -0.954),
                Vec3::new(0.9, 0.0, -0.436), // beyond the critical angle for η ≥ 1.5
            ] {
                let wi = wi.normalize();
                // importance transport: the weights are exactly R/R and T/T → albedo 1
                let ctx = BsdfContext::new(Vec2::ZERO, &w).with_mode(TransportMode::Importance);
                let (mut refl, mut trans) = (0.0f64, 0.0f64);
                let n = 20_000;
                for i in 0..n {
                    let u = (i as f32 + 0.5) / n as f32;
                    let s = b.sample(wi, u, Vec2::splat(0.5), &ctx).unwrap();
                    assert!((s.wo.length() - 1.0).abs() < 1e-5);
                    let x = s.weight()[0] as f64 / n as f64;
                    if s.wo.z * wi.z > 0.0 {
                        refl += x;
                        assert!((s.wo - Vec3::new(-wi.x, -wi.y, wi.z)).length() < 1e-6);
                    } else {
                        trans += x;
                        // Snell's law with the right sides
                        let (ni, nt) = if wi.z > 0.0 { (1.0, eta) } else { (eta, 1.0) };
                        let si = (1.0 - wi.z * wi.z).sqrt();
                        let st = (1.0 - s.wo.z * s.wo.z).sqrt();
                        assert!((ni * si - nt * st).abs() < 1e-4, "Snell");
                        assert!((s.eta - nt / ni).abs() < 1e-6);
                    }
                }
                let (r, _) = fresnel_dielectric(wi.z, eta);
                assert!(
                    (refl - r as f64).abs() < 1e-3,
                    "η {eta} wi {wi}: R {refl} vs {r}"
                );
                assert!(
                    (refl + trans - 1.0).abs() < 1e-5,
                    "R + T = {}",
                    refl + trans
                );
            }
            no_nan_at_grazing(&b);
        }
    }

    #[test]
    fn radiance_is_compressed_entering_glass() {
        let b = glass(1.5);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        // u = 0.99 > R at normal incidence: refraction, weight 1/1.5² for radiance
        let s = b.sample(Vec3::Z, 0.99, Vec2::ZERO, &ctx).unwrap();
        assert!((s.weight()[0] - 1.0 / 2.25).abs() < 1e-6 && s.eta == 1.5);
        let s = b.sample(-Vec3::Z, 0.99, Vec2::ZERO, &ctx).unwrap();
        assert!((s.weight()[0] - 2.25).abs() < 1e-5);
    }
}
