//! `conductor`: a perfectly smooth metal, Mitsuba 0.6's `SmoothConductor`.
//!
//! A mirror whose reflectance is the exact Fresnel reflectance of the complex index η + iκ,
//! spectrally (`material` names one of the measured tables of [`plt_spectrum::ior`], default
//! copper; `none` is an ideal 100 % mirror), relative to a dielectric exterior of index `extEta`.
//! One-sided: black from the back (wrap it in `twosided` otherwise).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `material` | string | `Cu` | a measured preset (`Ag`, `Al`, `Au`, `Cr`, `Cu`, … `none`; an unknown name lists them) |
//! | `eta`, `k` | spectrum | from `material` | real and imaginary part of the index (override the preset) |
//! | `extEta` | float or string | `air` (1.000277) | index of the exterior medium |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the reflectance (should stay 1) |
//!
//! ```xml
//! <bsdf type="conductor">
//!     <string name="material" value="Au"/>
//! </bsdf>
//! ```

use super::params::{ior_param, EnergyConservation};
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_conductor_spectral;
use crate::math::mirror;
use crate::texture::{spectrum_param_opt, texture_param, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use plt_spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use plt_xml::{Error, Object, Result};

/// The complex index of a conductor relative to its exterior: η/η_ext + iκ/η_ext.
#[derive(Clone, Debug)]
pub struct ConductorIndex {
    pub eta: Spectrum,
    pub k: Spectrum,
}

impl ConductorIndex {
    /// Reads `material` (default `Cu`), `eta`, `k` and `extEta` (default `air`).
    pub fn from_object(obj: &Object) -> Result<Self> {
        let props = &obj.props;
        let name = props.string("material", "Cu")?;
        let (eta, k) = if name.eq_ignore_ascii_case("none") {
            (Spectrum::constant(0.0), Spectrum::constant(1.0))
        } else {
            let ior = plt_spectrum::ior::conductor(&name).ok_or_else(|| {
                let loc = props.get("material").map(|p| p.location.clone());
                Error::at(
                    loc.as_ref().unwrap_or(&obj.location),
                    format!(
                        "{}: unknown material \"{name}\"; expected one of {}",
                        obj.plugin_type,
                        plt_spectrum::ior::conductor_names()
                    ),
                )
            })?;
            (ior.eta, ior.k)
        };
        let eta = spectrum_param_opt(props, "eta")?.unwrap_or(eta);
        let k = spectrum_param_opt(props, "k")?.unwrap_or(k);
        let ext = ior_param(props, "extEta", "air")?;
        Ok(ConductorIndex {
            eta: eta.scaled(1.0 / ext),
            k: k.scaled(1.0 / ext),
        })
    }

    /// η and κ at the sampled wavelengths.
    #[inline]
    pub fn at<const N: usize>(
        &self,
        wl: &SampledWavelengths<N>,
    ) -> (SampledSpectrum<N>, SampledSpectrum<N>) {
        (self.eta.sample(wl), self.k.sample(wl))
    }

    /// The unpolarised Fresnel reflectance at incidence `cos_i`.
    #[inline]
    pub fn fresnel<const N: usize>(
        &self,
        cos_i: f32,
        wl: &SampledWavelengths<N>,
    ) -> SampledSpectrum<N> {
        let (eta, k) = self.at(wl);
        fresnel_conductor_spectral(cos_i, &eta, &k)
    }
}

#[derive(Clone, Debug)]
pub struct Conductor {
    pub index: ConductorIndex,
    pub specular_reflectance: Texture,
    /// A thin film on the metal (`thinfilm`): replaces the Fresnel reflectance.
    pub film: Option<std::sync::Arc<super::film_coat::FilmCoat>>,
}

impl BsdfModel for Conductor {
    fn eval<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> SampledSpectrum<N> {
        SampledSpectrum::zero()
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        _u: f32,
        _u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if wi.z <= 0.0 {
            return None;
        }
        let f = match &self.film {
            Some(film) => film.reflectance(wi.z, ctx.uv, ctx.wl),
            None => self.index.fresnel(wi.z, ctx.wl),
        };
        let r = f * self.specular_reflectance.lookup(ctx);
        BsdfSample::delta(mirror(wi), r, 1.0, self.flags(), 1.0)
    }

    fn pdf<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> f32 {
        0.0
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::REFLECTION
    }
}

/// Builds a `conductor` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let index = ConductorIndex::from_object(obj)?;
    super::params::read_wave_roughness(obj)?;
    let spec = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let specular_reflectance =
        EnergyConservation::new(obj)?.check(spec, "specularReflectance", 1.0, cache);
    Ok(Bsdf::Conductor(Conductor {
        index,
        specular_reflectance,
        film: None,
    }))
}

#[cfg(test)]
mod tests {
    use super::super::test_extra::*;
    use super::super::test_util::*;
    use super::*;
    use crate::fresnel::fresnel_conductor;

    fn gold() -> Bsdf {
        let index = {
            let ior = plt_spectrum::ior::conductor("Au").unwrap();
            ConductorIndex {
                eta: ior.eta,
                k: ior.k,
            }
        };
        Bsdf::Conductor(Conductor {
            index,
            specular_reflectance: constant(1.0),
            film: None,
        })
    }

    #[test]
    fn mirror_with_the_fresnel_reflectance_of_gold() {
        let b = gold();
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let au = plt_spectrum::ior::conductor("Au").unwrap();
        for wi in [
            Vec3::Z,
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(0.0, 0.999, 0.0447),
        ] {
            let wi = wi.normalize();
            let s = b.sample(wi, 0.3, Vec2::splat(0.5), &ctx).unwrap();
            assert!((s.wo - Vec3::new(-wi.x, -wi.y, wi.z)).length() < 1e-6 && s.delta);
            for i in 0..4 {
                let l = w.lambda(i);
                let want = fresnel_conductor(wi.z, au.eta.eval(l), au.k.eval(l));
                assert!((s.weight()[i] - want).abs() < 1e-5);
            }
            // eval and pdf see no delta
            assert!(b.eval(wi, s.wo, &ctx).is_black() && b.pdf(wi, s.wo, &ctx) == 0.0);
        }
        // gold reflects red better than blue
        let r = |l: f32| fresnel_conductor(1.0, au.eta.eval(l), au.k.eval(l));
        assert!(
            r(650.0) > 0.9 && r(450.0) < 0.45,
            "{} {}",
            r(650.0),
            r(450.0)
        );
        assert!(
            b.sample(-Vec3::Z, 0.3, Vec2::ZERO, &ctx).is_none(),
            "one-sided"
        );
        no_nan_at_grazing(&b);
    }
}
