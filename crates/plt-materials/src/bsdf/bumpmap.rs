//! `bumpmap`: perturbs the shading normal of a nested BSDF by the gradient of a height texture
//! (Blinn 1978), Mitsuba 0.6's `BumpMap`.
//!
//! With the height `h(u, v)` = luminance of the texture × `scale`, the surface tangents become
//! `∂p/∂u + n (∂h/∂u − n·∂p/∂u)` and `∂p/∂v + n (∂h/∂v − n·∂p/∂v)`, and the perturbed normal is
//! their cross product (flipped to the side of the shading normal — 0.6 flips to the side of the
//! geometric normal, which plt's BSDFs do not see; the two agree except on shading-normal
//! meshes with extreme bumps). Only changes of the height matter, not its offset.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | (nested) | texture | required | the height map: a `bitmap` with an explicit `gamma` (as 0.6 requires; usually 1) |
//! | (nested) | bsdf | required | the BSDF whose normal is perturbed |
//! | `scale` | float | 1 | plt extension (as Mitsuba 3): height multiplier |
//!
//! ```xml
//! <bsdf type="bumpmap">
//!     <texture type="bitmap">
//!         <string name="filename" value="bumps.png"/>
//!         <float name="gamma" value="1"/>
//!     </texture>
//!     <bsdf type="roughplastic"/>
//! </bsdf>
//! ```

use super::coating::nested_bsdf;
use super::perturbed::Perturbed;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::texture::rgb::LUMINANCE;
use crate::texture::{build_rgb_texture, RgbTexture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct BumpMap {
    pub height: RgbTexture,
    pub scale: f32,
    pub nested: Box<Bsdf>,
}

impl BumpMap {
    /// The perturbed frame at the context's point (`None`: degenerate, use the BSDF as is).
    #[inline]
    pub(crate) fn frame<const N: usize>(&self, ctx: &BsdfContext<N>) -> Option<Perturbed> {
        let (_, g) = self.height.eval_gradient(ctx.uv);
        let lum = |c: [f32; 3]| c[0] * LUMINANCE[0] + c[1] * LUMINANCE[1] + c[2] * LUMINANCE[2];
        let (du, dv) = (self.scale * lum(g[0]), self.scale * lum(g[1]));
        let tu = Vec3::new(ctx.dpdu.x, ctx.dpdu.y, du);
        let tv = Vec3::new(ctx.dpdv.x, ctx.dpdv.y, dv);
        let mut n = tu.cross(tv);
        if n.z < 0.0 {
            n = -n;
        }
        Perturbed::new(n, tu)
    }
}

impl BsdfModel for BumpMap {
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

/// The one nested texture of a `bumpmap`/`normalmap`, read as RGB; a bitmap must state its
/// `gamma` (Mitsuba 0.6's rule: these are data, not colours).
pub(crate) fn map_texture(obj: &Object, cache: &mut BuildCache) -> Result<RgbTexture> {
    let textures = obj.props.objects(ObjectKind::Texture);
    let [tex] = textures.as_slice() else {
        return Err(Error::at(
            &obj.location,
            format!(
                "{} needs exactly one nested texture, found {}",
                obj.plugin_type,
                textures.len()
            ),
        ));
    };
    if tex.plugin_type == "bitmap" && !tex.props.has("gamma") {
        return Err(Error::at(
            &tex.location,
            format!(
                "a bitmap used by {} must give its gamma explicitly; usually \
                 <float name=\"gamma\" value=\"1\"/>",
                obj.plugin_type
            ),
        ));
    }
    build_rgb_texture(tex, cache)
}

/// Builds a `bumpmap` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let height = map_texture(obj, cache)?;
    let nested = nested_bsdf(obj, cache)?;
    Ok(Bsdf::BumpMap(BumpMap {
        height,
        scale: obj.props.float("scale", 1.0)? as f32,
        nested: Box::new(nested),
    }))
}

#[cfg(test)]
mod tests {
    use super::super::diffuse::Diffuse;
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::texture::bitmap::{FilterType, WrapMode};
    use crate::texture::rgb::RgbBitmap;
    use crate::texture::UvTransform;
    use plt_image::Image;
    use std::sync::Arc;

    /// A height ramp h = u (in texel units of a 2-texel-wide image: h rises by 1 over u ∈ [¼, ¾]).
    fn ramp_bump(scale: f32) -> Bsdf {
        let data = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        Bsdf::BumpMap(BumpMap {
            height: RgbTexture::Bitmap(Arc::new(RgbBitmap {
                image: Arc::new(Image::from_data(2, 1, 3, data).unwrap()),
                uv: UvTransform::default(),
                filter: FilterType::Bilinear,
                wrap_u: WrapMode::Clamp,
                wrap_v: WrapMode::Clamp,
            })),
            scale,
            nested: Box::new(Bsdf::Diffuse(Diffuse {
                reflectance: constant(1.0),
            })),
        })
    }

    #[test]
    fn a_ramp_tilts_the_normal_by_its_slope() {
        // ∂h/∂u = 2 (1 over half the uv range) × scale 0.5 = 1: with dpdu = x̂, dpdv = ŷ the
        // perturbed normal is (−1, 0, 1)/√2, so a Lambertian f·cos′/cos peaks towards −x.
        let b = ramp_bump(0.5);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::new(0.5, 0.5), &w);
        let n = Vec3::new(-1.0, 0.0, 1.0).normalize();
        let wo = Vec3::new(-0.6, 0.0, 0.8);
        let f = b.eval(Vec3::Z, wo, &ctx)[0];
        let want = std::f32::consts::FRAC_1_PI * wo.dot(n) / wo.z;
        assert!((f - want).abs() < 1e-5, "{f} vs {want}");
        // sampling stays consistent in the perturbed frame
        chi2_check(&b, Vec3::new(0.3, 0.1, 0.95).normalize());
        sample_matches_eval(&b, Vec3::new(0.3, 0.1, 0.95).normalize());
        no_nan_at_grazing(&b);
        // a flat region (clamped beyond the last texel centre) leaves the BSDF unchanged
        let flat = BsdfContext::new(Vec2::new(0.9, 0.5), &w);
        let g = b.eval(Vec3::Z, wo, &flat)[0];
        assert!((g - std::f32::consts::FRAC_1_PI).abs() < 1e-6);
    }
}
