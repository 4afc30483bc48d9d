//! `thindielectric`: a thin dielectric sheet (a window pane) whose two parallel faces are
//! modelled at once, Mitsuba 0.6's `ThinDielectric`.
//!
//! Light inside the sheet is reflected back and forth; summing the incoherent internal
//! reflections gives `R' = R + T²R/(1 − R²)` and `T' = 1 − R'` with the single-interface
//! Fresnel reflectance `R` (Airy's incoherent sum — interference is the wave BSDFs' business).
//! Transmitted light leaves in the incident direction (`wo = −wi`, no lateral shift). Two-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intIOR`, `extIOR` | float or string | `bk7`, `air` | indices of the sheet and its surroundings |
//! | `specularReflectance`, `specularTransmittance` | spectrum or texture | 1 | factors |
//!
//! ```xml
//! <bsdf type="thindielectric">
//!     <string name="intIOR" value="bk7"/>
//! </bsdf>
//! ```

use super::dielectric::is_one;
use super::params::{relative_ior, EnergyConservation};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::mirror;
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct ThinDielectric {
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
}

/// The sheet's total reflectance from the single-interface reflectance `r`.
#[inline]
pub fn sheet_reflectance(r: f32) -> f32 {
    if r < 1.0 {
        let t = 1.0 - r;
        r + t * t * r / (1.0 - r * r)
    } else {
        1.0
    }
}

impl BsdfModel for ThinDielectric {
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
        let r = sheet_reflectance(fresnel_dielectric(wi.z.abs(), self.eta).0);
        if u < r {
            let w = self.specular_reflectance.lookup(ctx);
            BsdfSample::delta(mirror(wi), w, r, BsdfFlags::REFLECTION, 1.0)
        } else {
            let w = self.specular_transmittance.lookup(ctx);
            BsdfSample::delta(-wi, w, 1.0 - r, BsdfFlags::TRANSMISSION, 1.0)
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

/// Builds a `thindielectric` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", false)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let st = texture_param(&obj.props, "specularTransmittance", 1.0, cache)?;
    Ok(Bsdf::ThinDielectric(ThinDielectric {
        eta,
        specular_reflectance: ec.check(sr, "specularReflectance", 1.0, cache),
        specular_transmittance: ec.check(st, "specularTransmittance", 1.0, cache),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    #[test]
    fn sheet_sums_the_internal_reflections() {
        // Normal incidence on glass 1.5: R = 0.04 per face; the incoherent sum of the series
        // R + T²R + T²R³ + … = 2R/(1 + R) = 0.0769…
        let r = 0.04f32;
        assert!((sheet_reflectance(r) - 2.0 * r / (1.0 + r)).abs() < 1e-7);
        assert_eq!(sheet_reflectance(1.0), 1.0);
        let b = Bsdf::ThinDielectric(ThinDielectric {
            eta: 1.5,
            specular_reflectance: constant(1.0),
            specular_transmittance: constant(1.0),
        });
        assert!(b.is_lossless());
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        for wi in [
            Vec3::Z,
            Vec3::new(0.6, 0.0, -0.8),
            Vec3::new(0.99, 0.0, 0.141),
        ] {
            let wi = wi.normalize();
            let s = b.sample(wi, 0.999, Vec2::ZERO, &ctx).unwrap();
            assert_eq!(s.wo, -wi, "transmission goes straight through");
            assert!((s.weight()[0] - 1.0).abs() < 1e-6 && s.eta == 1.0);
            let rs = b.sample(wi, 0.0, Vec2::ZERO, &ctx).unwrap();
            assert!(rs.wo.z * wi.z > 0.0);
            assert!((albedo(&b, wi) - 1.0).abs() < 1e-5);
        }
        no_nan_at_grazing(&b);
    }
}
