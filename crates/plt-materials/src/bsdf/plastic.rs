//! `plastic`: a smooth dielectric coating over a diffuse base (plastic, varnish), Mitsuba 0.6's
//! `SmoothPlastic`.
//!
//! A delta reflection with the Fresnel reflectance `F(θi)` of the coating, plus a diffuse lobe
//! for light that enters, scatters diffusely in the base, and leaves: `ρ/(1 − F_dr,int) ·
//! (1 − F(θi))(1 − F(θo)) / (π η²)`, where `F_dr,int` is the coating's diffuse reflectance seen
//! from inside, which the internal scattering multiplies out. `nonlinear` divides by
//! `1 − ρ F_dr,int` instead (colour shift of dark, wet-looking materials). The lobe is chosen
//! in proportion to `F` and `1 − F`, steered by the two reflectances' luminances. One-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intIOR`, `extIOR` | float or string | `polypropylene` (1.49), `air` | indices of the coating |
//! | `diffuseReflectance` | spectrum or texture | 0.5 | albedo ρ of the base |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the coating's reflection |
//! | `nonlinear` | boolean | false | account for internal scattering colour shifts |
//!
//! ```xml
//! <bsdf type="plastic">
//!     <srgb name="diffuseReflectance" value="#18455c"/>
//!     <float name="intIOR" value="1.9"/>
//! </bsdf>
//! ```

use super::params::{relative_ior, EnergyConservation};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::{fresnel_dielectric, fresnel_diffuse_reflectance};
use crate::math::mirror;
use crate::sampling::{cosine_hemisphere_pdf, square_to_cosine_hemisphere};
use crate::texture::{texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Object, Result};
use std::f32::consts::FRAC_1_PI;

#[derive(Clone, Debug)]
pub struct Plastic {
    /// Interior over exterior index.
    pub eta: f32,
    pub diffuse_reflectance: Texture,
    pub specular_reflectance: Texture,
    pub nonlinear: bool,
    /// Diffuse reflectance of the coating from inside.
    pub fdr_int: f32,
    /// Probability weight of the specular lobe (before the Fresnel steering).
    pub specular_weight: f32,
    /// A thin film on the coat (`thinfilm` over `plastic`, [`super::plastic_film`]).
    pub film: Option<super::plastic_film::PlasticFilm>,
}

/// ρ/(1 − F_dr) or, `nonlinear`, ρ/(1 − ρ F_dr): the base albedo after internal scattering.
#[inline]
pub(crate) fn internal_scattering<const N: usize>(
    rho: SampledSpectrum<N>,
    fdr: f32,
    nonlinear: bool,
) -> SampledSpectrum<N> {
    if nonlinear {
        rho.map(|r| r / (1.0 - r * fdr))
    } else {
        rho * (1.0 / (1.0 - fdr))
    }
}

/// [`internal_scattering`] with a spectral inner diffuse reflectance (under a film).
#[inline]
pub(crate) fn internal_scattering_spectral<const N: usize>(
    rho: SampledSpectrum<N>,
    fdr: SampledSpectrum<N>,
    nonlinear: bool,
) -> SampledSpectrum<N> {
    let mut out = SampledSpectrum::zero();
    for i in 0..N {
        let d = if nonlinear {
            1.0 - rho[i] * fdr[i]
        } else {
            1.0 - fdr[i]
        };
        out[i] = if d > 0.0 { rho[i] / d } else { 0.0 };
    }
    out
}

/// The probability of the specular lobe, `F w / (F w + (1 − F)(1 − w))`.
#[inline]
pub(crate) fn steer(f: f32, w: f32) -> f32 {
    let a = f * w;
    let d = a + (1.0 - f) * (1.0 - w);
    if d > 0.0 {
        a / d
    } else {
        0.5
    }
}

/// `s/(s + d)` of the two reflectances' luminances (0.5 when both are black).
pub(crate) fn lobe_weight(specular: &Texture, diffuse: &Texture) -> f32 {
    let (s, d) = (specular.mean_luminance(), diffuse.mean_luminance());
    if s + d > 0.0 {
        s / (s + d)
    } else {
        0.5
    }
}

impl Plastic {
    /// ρ/(1 − F_dr,int)/(π η²) (or the `nonlinear` form): the diffuse term without (1 − F)(1 − F).
    /// Under a film, F_dr,int is the film's ([`super::plastic_film`]).
    pub fn base_albedo<const N: usize>(&self, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        let rho = self.diffuse_reflectance.lookup(ctx);
        let scale = FRAC_1_PI / (self.eta * self.eta);
        match &self.film {
            None => internal_scattering(rho, self.fdr_int, self.nonlinear) * scale,
            Some(film) => {
                let fdr = film.inner_fdr(self.fdr_int, ctx.uv, ctx.wl);
                internal_scattering_spectral(rho, fdr, self.nonlinear) * scale
            }
        }
    }

    /// The coat's reflectance at `cos` per wavelength (the film's under a film) and its mean, which
    /// steers the lobe choice.
    pub fn coat_reflectance<const N: usize>(
        &self,
        cos: f32,
        ctx: &BsdfContext<N>,
    ) -> (SampledSpectrum<N>, f32) {
        match &self.film {
            None => {
                let f = fresnel_dielectric(cos, self.eta).0;
                (SampledSpectrum::splat(f), f)
            }
            Some(film) => {
                let r = film.reflectance(cos, ctx.uv, ctx.wl);
                (r, r.average())
            }
        }
    }

    /// The diffuse lobe's f for `wi`, `wo` above the surface.
    fn diffuse<const N: usize>(
        &self,
        wi: Vec3,
        wo: Vec3,
        ctx: &BsdfContext<N>,
    ) -> SampledSpectrum<N> {
        if self.film.is_none() {
            let fi = fresnel_dielectric(wi.z, self.eta).0;
            let fo = fresnel_dielectric(wo.z, self.eta).0;
            return self.base_albedo(ctx) * ((1.0 - fi) * (1.0 - fo));
        }
        let one = SampledSpectrum::splat(1.0);
        let (ri, _) = self.coat_reflectance(wi.z, ctx);
        let (ro, _) = self.coat_reflectance(wo.z, ctx);
        self.base_albedo(ctx) * (one - ri) * (one - ro)
    }
}

impl BsdfModel for Plastic {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return SampledSpectrum::zero();
        }
        self.diffuse(wi, wo, ctx)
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
        let (fi, mean) = self.coat_reflectance(wi.z, ctx);
        let p_spec = steer(mean, self.specular_weight);
        if u < p_spec {
            let w = match self.film {
                None => self.specular_reflectance.lookup(ctx) * (fi[0] / p_spec),
                Some(_) => self.specular_reflectance.lookup(ctx) * fi * (1.0 / p_spec),
            };
            return BsdfSample::delta(mirror(wi), w, p_spec, BsdfFlags::REFLECTION, 1.0);
        }
        let wo = square_to_cosine_hemisphere(u2);
        let pdf = (1.0 - p_spec) * cosine_hemisphere_pdf(wo.z);
        (pdf > 0.0).then(|| {
            BsdfSample::smooth(
                wo,
                self.eval(wi, wo, ctx),
                pdf,
                BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION,
                1.0,
            )
        })
    }

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        if wi.z <= 0.0 || wo.z <= 0.0 {
            return 0.0;
        }
        let (_, mean) = self.coat_reflectance(wi.z, ctx);
        (1.0 - steer(mean, self.specular_weight)) * cosine_hemisphere_pdf(wo.z)
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::DIFFUSE | BsdfFlags::REFLECTION
    }
}

/// Builds a `plastic` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "polypropylene", "air", false)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let dr = texture_param(&obj.props, "diffuseReflectance", 0.5, cache)?;
    let specular_reflectance = ec.check(sr, "specularReflectance", 1.0, cache);
    let diffuse_reflectance = ec.check(dr, "diffuseReflectance", 1.0, cache);
    Ok(Bsdf::Plastic(Plastic {
        eta,
        specular_weight: lobe_weight(&specular_reflectance, &diffuse_reflectance),
        diffuse_reflectance,
        specular_reflectance,
        nonlinear: obj.props.bool("nonlinear", false)?,
        fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
        film: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;

    fn plastic(rho: f32, eta: f32, nonlinear: bool) -> Bsdf {
        Bsdf::Plastic(Plastic {
            eta,
            diffuse_reflectance: constant(rho),
            specular_reflectance: constant(1.0),
            nonlinear,
            fdr_int: fresnel_diffuse_reflectance(1.0 / eta),
            specular_weight: lobe_weight(&constant(1.0), &constant(rho)),
            film: None,
        })
    }

    #[test]
    fn white_base_under_a_lossless_coat_conserves_energy() {
        // ρ = 1: every photon eventually leaves; the model's albedo at normal incidence is
        // F(0) + (1 − F(0))·(1 − F_dr,ext)/(η²(1 − F_dr,int)), which is 1 by the two sides'
        // energy balance (1 − F_dr,int = (1 − F_dr,ext)/η²).
        for eta in [1.33f32, 1.49, 2.0] {
            let b = plastic(1.0, eta, false);
            let (a, se) = albedo_se(&b, Vec3::Z);
            assert!((a - 1.0).abs() < 4.0 * se + 2e-3, "η {eta}: {a} ± {se}");
            let (a, se) = albedo_se(&b, Vec3::new(0.8, 0.0, 0.6).normalize());
            assert!(a <= 1.0 + 4.0 * se + 2e-3, "η {eta} oblique: {a}");
        }
    }

    #[test]
    fn sampling_matches_pdf_and_eval() {
        for nonlinear in [false, true] {
            let b = plastic(0.6, 1.49, nonlinear);
            for wi in [Vec3::new(0.2, 0.1, 0.97), Vec3::new(0.9, 0.0, 0.43)] {
                let wi = wi.normalize();
                chi2_check(&b, wi);
                sample_matches_eval(&b, wi);
            }
            no_nan_at_grazing(&b);
        }
        // `nonlinear` divides by 1 − ρ F_dr instead of 1 − F_dr: a smaller boost for ρ < 1.
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let lin = plastic(0.5, 1.49, false).eval(Vec3::Z, Vec3::Z, &ctx)[0];
        let non = plastic(0.5, 1.49, true).eval(Vec3::Z, Vec3::Z, &ctx)[0];
        assert!(non < lin, "ρ/(1 − ρF) < ρ/(1 − F) for ρ < 1");
    }
}
