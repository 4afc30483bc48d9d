//! `difftrans`: ideal diffuse transmission, Mitsuba 0.6's `DiffuseTransmitter`.
//!
//! Light arriving on either side leaves the other side with the Lambertian distribution:
//! `f = τ/π` for `wi`, `wo` on opposite sides, 0 otherwise. It models a thin translucent sheet
//! (paper, a lampshade); combine it with a reflecting BSDF through `mixturebsdf` for both.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `transmittance` (or `diffuseTransmittance`) | spectrum or texture | 0.5 | transmitted albedo τ |
//!
//! ```xml
//! <bsdf type="difftrans">
//!     <spectrum name="transmittance" value="0.8"/>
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
pub struct DiffTrans {
    pub transmittance: Texture,
}

impl BsdfModel for DiffTrans {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z * wo.z >= 0.0 {
            return SampledSpectrum::zero();
        }
        self.transmittance.lookup(ctx) * FRAC_1_PI
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        _u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z == 0.0 {
            return None;
        }
        let mut wo = square_to_cosine_hemisphere(u2);
        if wi.z > 0.0 {
            wo.z = -wo.z;
        }
        let pdf = cosine_hemisphere_pdf(wo.z.abs());
        (pdf > 0.0).then(|| {
            let f = self.transmittance.lookup(ctx) * FRAC_1_PI;
            BsdfSample::smooth(wo, f, pdf, self.flags(), 1.0)
        })
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, _ctx: &BsdfContext<N>) -> f32 {
        if wi.z * wo.z >= 0.0 {
            return 0.0;
        }
        cosine_hemisphere_pdf(wo.z.abs())
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DIFFUSE | BsdfFlags::TRANSMISSION
    }
}

/// Builds a `difftrans` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    let name = if props.has("transmittance") || !props.has("diffuseTransmittance") {
        "transmittance"
    } else {
        "diffuseTransmittance"
    };
    let t = texture_param(props, name, 0.5, cache)?;
    let transmittance = EnergyConservation::new(obj)?.check(t, name, 1.0, cache);
    Ok(Bsdf::DiffTrans(DiffTrans { transmittance }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    #[test]
    fn transmits_lambertian_to_the_other_side_only() {
        let b = Bsdf::DiffTrans(DiffTrans {
            transmittance: constant(0.6),
        });
        for wi in [
            Vec3::new(0.3, 0.1, 0.95).normalize(),
            Vec3::new(0.3, 0.1, -0.95).normalize(),
        ] {
            furnace_check(&b, wi, 0.6);
            chi2_check(&b, wi);
            sample_matches_eval(&b, wi);
        }
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        assert!(b.eval(Vec3::Z, Vec3::Z, &ctx).is_black());
        assert!((b.eval(Vec3::Z, -Vec3::Z, &ctx)[0] - 0.6 * FRAC_1_PI).abs() < 1e-7);
        no_nan_at_grazing(&b);
    }
}
