//! `normalmap`: replaces the shading normal of a nested BSDF by one read from a texture,
//! Mitsuba 0.6's `NormalMap`.
//!
//! The texel's linear RGB `c` encodes the normal `2c − 1` in the local shading frame (x along
//! `dpdu`, z the shading normal: the usual tangent-space normal map); the tangent is `dpdu`
//! orthogonalised against it.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | (nested) | texture | required | the normal map: a `bitmap` with an explicit `gamma` (usually 1) |
//! | (nested) | bsdf | required | the BSDF whose normal is replaced |
//!
//! ```xml
//! <bsdf type="normalmap">
//!     <texture type="bitmap">
//!         <string name="filename" value="normals.png"/>
//!         <float name="gamma" value="1"/>
//!     </texture>
//!     <bsdf type="roughconductor"/>
//! </bsdf>
//! ```

use super::bumpmap::map_texture;
use super::coating::nested_bsdf;
use super::perturbed::Perturbed;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::texture::RgbTexture;
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};

#[derive(Clone, Debug)]
pub struct NormalMap {
    pub normals: RgbTexture,
    pub nested: Box<Bsdf>,
}

impl NormalMap {
    #[inline]
    pub(crate) fn frame<const N: usize>(&self, ctx: &BsdfContext<N>) -> Option<Perturbed> {
        let c = self.normals.eval(ctx.uv);
        let n = Vec3::new(2.0 * c[0] - 1.0, 2.0 * c[1] - 1.0, 2.0 * c[2] - 1.0);
        Perturbed::new(n, ctx.dpdu)
    }
}

impl BsdfModel for NormalMap {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        match self.frame(ctx) {
            Some(p) => p.eval(&*self.nested, wi, wo, ctx),
            None => self.nested.eval(wi, wo, ctx),
        }
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        match self.frame(ctx) {
            Some(p) => p.sample(&*self.nested, wi, u, u2, ctx),
            None => self.nested.sample(wi, u, u2, ctx),
        }
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match self.frame(ctx) {
            Some(p) => p.pdf(&*self.nested, wi, wo, ctx),
            None => self.nested.pdf(wi, wo, ctx),
        }
    }

    fn flags(&self) -> BsdfFlags {
        self.nested.flags()
    }
}

/// Builds a `normalmap` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let normals = map_texture(obj, cache)?;
    let nested = nested_bsdf(obj, cache)?;
    Ok(Bsdf::NormalMap(NormalMap {
        normals,
        nested: Box::new(nested),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    fn tilted(c: [f32; 3]) -> Bsdf {
        Bsdf::NormalMap(NormalMap {
            normals: RgbTexture::Constant(c),
            nested: Box::new(Bsdf::Diffuse(Diffuse {
                reflectance: constant(1.0),
            })),
        })
    }

    #[test]
    fn the_flat_colour_is_the_unperturbed_normal() {
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let flat = tilted([0.5, 0.5, 1.0]);
        let wo = Vec3::new(0.6, 0.0, 0.8);
        assert!((flat.eval(Vec3::Z, wo, &ctx)[0] - std::f32::consts::FRAC_1_PI).abs() < 1e-6);
        // (0.5 + 0.5·sin 30°, 0.5, 0.5 + 0.5·cos 30°) tilts the normal 30° towards +x
        let b = tilted([0.75, 0.5, 0.5 + 0.5 * 0.866_025_4]);
        let n = Vec3::new(0.5, 0.0, 0.866_025_4);
        let f = b.eval(Vec3::Z, wo, &ctx)[0];
        assert!((f - std::f32::consts::FRAC_1_PI * wo.dot(n) / wo.z).abs() < 1e-5);
        chi2_check(&b, Vec3::new(0.2, 0.1, 0.97).normalize());
        sample_matches_eval(&b, Vec3::new(0.2, 0.1, 0.97).normalize());
        no_nan_at_grazing(&b);
    }
}
