//! `thinfilm`: a thin dielectric film (soap, oxide, a beetle's cuticle, an anti-reflection coat)
//! on a smooth or rough conductor, dielectric or plastic.
//!
//! The film of index `filmIOR` and thickness `thickness` lies on the nested substrate, with its own
//! parameters, under an exterior of index `extIOR` (default: the substrate's `extEta`/`extIOR`). All
//! internal reflections are summed, s and p separately ([`plt_beam::thin_film`], [`super::film_coat`]);
//! the film replaces the substrate's Fresnel term:
//!
//! | substrate | where the film acts |
//! |---|---|
//! | `conductor`, `roughconductor` | the reflection (one-sided, as the substrate) |
//! | `dielectric`, `roughdielectric` | reflection and transmission (T = 1 − R: film and substrate lossless), from either side |
//! | `plastic`, `roughplastic` | on the varnish coat: the specular lobe (R_f), the light crossing to the diffuse base (1 − R_f; on `roughplastic` the rough transmittance × the smooth film's change), the coat's inner diffuse reflectance by the Stokes relation ([`super::plastic_film`]) |
//!
//! On a rough substrate every microfacet carries the film at its own angle (a conformal film). Under
//! the classical integrators the film is **coherent** (Airy), s/p averaged, per wavelength — the
//! classical iridescence model; `bdpt_plt` weighs the internally reflected beams by the light's own
//! coherence (the fringes fade for weakly coherent light at oblique incidence; on a plastic the coat's
//! reflection does, the diffuse base leaves unpolarised), and the loader warns once that the full model
//! needs it. Any other nested plugin is an error at its line. An `extIOR` other than the substrate's
//! own exterior changes the substrate's relative index to match the film's exterior.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `thickness` | float or texture | 500 | film thickness d (nm) |
//! | `filmIOR` | float or string | 1.5 | film index n_f (real) |
//! | `extIOR` | float or string | the substrate's exterior | exterior index |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the reflectance (smooth conductors and dielectrics; rough ones and plastics take their own) |
//! | (nested) | `conductor`, `dielectric`, `roughconductor`, `roughdielectric`, `plastic`, `roughplastic` | — | the substrate |
//!
//! ```xml
//! <bsdf type="thinfilm">
//!     <float name="thickness" value="3000"/>
//!     <float name="filmIOR" value="1.5"/>
//!     <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
//! </bsdf>
//! ```
//!
//! `steinberg2021coating` (the paper's renderer) loads as a `thinfilm` over a Beckmann
//! `roughconductor`: `material` (Cu), `eta`, `k` (absolute), `coatingIOR` (bk7) as `filmIOR`,
//! `thickness` **in µm** (required), `sigma` (0.5) as α = σ√2, `specularReflectance`. There the coat's
//! top face is smooth over a rough metal and only two beams interfere; here the film is conformal with
//! all internal reflections, and its coherence is the light's ([`build_steinberg2021`]).

use super::conductor::ConductorIndex;
use super::film_coat::{FilmCoat, SubstrateIndex};
use super::params::ior_param;
use super::plastic_film::PlasticFilm;
use super::rough_transmittance::Part;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::texture::{float_texture_param, texture_param, FloatTexture};
use crate::{build_bsdf, BuildCache};
use glam::{Vec2, Vec3};
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, ObjectKind, Result};
use std::sync::Arc;

#[derive(Clone, Debug)]
pub struct ThinFilm {
    /// The substrate, with the film in place of its Fresnel term.
    pub substrate: Box<Bsdf>,
    /// The film (shared with the substrate).
    pub coat: Arc<FilmCoat>,
}

impl BsdfModel for ThinFilm {
    #[inline]
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        self.substrate.eval(wi, wo, ctx)
    }

    #[inline]
    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        self.substrate.sample(wi, u, u2, ctx)
    }

    #[inline]
    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        self.substrate.pdf(wi, wo, ctx)
    }

    fn flags(&self) -> BsdfFlags {
        self.substrate.flags()
    }

    fn is_lossless(&self) -> bool {
        self.substrate.is_lossless()
    }
}

/// Attaches `coat` to a substrate built by its own plugin.
fn attach(substrate: &mut Bsdf, coat: &Arc<FilmCoat>, eta: f32) {
    match substrate {
        Bsdf::Conductor(c) => c.film = Some(coat.clone()),
        Bsdf::RoughConductor(c) => c.film = Some(coat.clone()),
        Bsdf::Dielectric(d) => {
            d.eta = eta;
            d.film = Some(coat.clone());
        }
        Bsdf::RoughDielectric(d) => {
            d.eta = eta;
            d.film = Some(coat.clone());
        }
        Bsdf::Plastic(p) => {
            if p.eta != eta {
                p.eta = eta;
                p.fdr_int = crate::fresnel::fresnel_diffuse_reflectance(1.0 / eta);
            }
            p.film = Some(PlasticFilm::new(coat.clone()));
        }
        Bsdf::RoughPlastic(p) => {
            // A different exterior than the plastic's own: build_film re-tabulated its transmittances.
            p.eta = eta;
            p.film = Some(PlasticFilm::new(coat.clone()));
        }
        _ => unreachable!("the substrate type was checked"),
    }
}

fn thickness_param(obj: &Object, cache: &mut BuildCache, default: f32) -> Result<FloatTexture> {
    let props = &obj.props;
    let thickness = float_texture_param(props, "thickness", default, cache)?;
    if let Some(t) = thickness.as_constant() {
        if !(t >= 0.0) || !t.is_finite() {
            let loc = props.get("thickness").map(|p| p.location.clone());
            return Err(Error::at(
                loc.as_ref().unwrap_or(&obj.location),
                format!("{}: thickness must be ≥ 0, got {t}", obj.plugin_type),
            ));
        }
    }
    Ok(thickness)
}

/// The film's description: index, thickness and its unit.
struct FilmParams {
    film_ior: f64,
    thickness: FloatTexture,
    thickness_unit_m: f64,
}

/// The substrate's absolute index and exterior index from an element with `material`/`eta`/`k`/
/// `extEta` (conductors) or `intIOR`/`extIOR` (dielectrics; plastics default to polypropylene).
fn substrate_index(substrate_obj: &Object, conductor: bool) -> Result<(SubstrateIndex, f64)> {
    let sp = &substrate_obj.props;
    if matches!(
        substrate_obj.plugin_type.as_str(),
        "plastic" | "roughplastic"
    ) {
        let int = ior_param(sp, "intIOR", "polypropylene")? as f64;
        return Ok((
            SubstrateIndex::Dielectric(int),
            ior_param(sp, "extIOR", "air")? as f64,
        ));
    }
    let sub_ext = ior_param(sp, if conductor { "extEta" } else { "extIOR" }, "air")? as f64;
    let index = if conductor {
        // The substrate's η, κ as absolute indices: undo ConductorIndex's division by its extEta.
        let rel = ConductorIndex::from_object(substrate_obj)?;
        SubstrateIndex::Conductor(ConductorIndex {
            eta: rel.eta.scaled(sub_ext as f32),
            k: rel.k.scaled(sub_ext as f32),
        })
    } else {
        SubstrateIndex::Dielectric(ior_param(sp, "intIOR", "bk7")? as f64)
    };
    Ok((index, sub_ext))
}

/// Attaches the film to `substrate` (built by its own plugin from `substrate_obj`) and wraps it.
fn build_film(
    obj: &Object,
    substrate_obj: &Object,
    mut substrate: Bsdf,
    film: FilmParams,
    ext_ior: Option<f64>,
    cache: &mut BuildCache,
) -> Result<Bsdf> {
    let conductor = matches!(substrate, Bsdf::Conductor(_) | Bsdf::RoughConductor(_));
    let (index, sub_ext) = substrate_index(substrate_obj, conductor)?;
    let coat = Arc::new(FilmCoat {
        thickness: film.thickness,
        thickness_unit_m: film.thickness_unit_m,
        film_ior: film.film_ior,
        ext_ior: ext_ior.unwrap_or(sub_ext),
        substrate: index,
        sigma_m: f64::INFINITY,
    });
    // Smooth substrates take the film's `specularReflectance` (default 1) on their reflection.
    let own = obj.plugin_type == "thinfilm";
    if let Bsdf::Conductor(c) = &mut substrate {
        if own && obj.props.get("specularReflectance").is_some() {
            c.specular_reflectance = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
        }
    }
    if let Bsdf::Dielectric(d) = &mut substrate {
        if own && obj.props.get("specularReflectance").is_some() {
            d.specular_reflectance = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
        }
    }
    if let Bsdf::RoughPlastic(p) = &mut substrate {
        let eta = coat.relative_eta();
        if p.eta != eta {
            let (lo, hi) = p.distribution.alpha_range();
            let (lo, hi) = (
                lo.max(crate::microfacet::ALPHA_MIN),
                hi.max(crate::microfacet::ALPHA_MIN),
            );
            let kind = p.distribution.kind;
            p.external = cache.rough_transmittance(Part::Directional, kind, eta, lo, hi);
            p.internal = cache.rough_transmittance(Part::Diffuse, kind, 1.0 / eta, lo, hi);
        }
    }
    attach(&mut substrate, &coat, coat.relative_eta());
    cache.warn(format!(
        "{}: {} renders its coherent Airy reflectance classically; the coherence-aware model needs --integrator bdpt_plt",
        obj.location, obj.plugin_type
    ));
    Ok(Bsdf::ThinFilm(ThinFilm {
        substrate: Box::new(substrate),
        coat,
    }))
}

const SUBSTRATES: [&str; 6] = [
    "conductor",
    "dielectric",
    "roughconductor",
    "roughdielectric",
    "plastic",
    "roughplastic",
];

/// Builds a `thinfilm` BSDF (or a `steinberg2021coating`).
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    if obj.plugin_type == "steinberg2021coating" {
        return build_steinberg2021(obj, cache);
    }
    let props = &obj.props;
    let children = props.objects(ObjectKind::Bsdf);
    let substrate = match children.as_slice() {
        [c] if SUBSTRATES.contains(&c.plugin_type.as_str()) => *c,
        [c] => {
            return Err(Error::at(
                &c.location,
                format!(
                    "thinfilm: the substrate must be a conductor, dielectric, roughconductor, roughdielectric, plastic or roughplastic, got {}",
                    c.plugin_type
                ),
            ))
        }
        _ => {
            return Err(Error::at(
                &obj.location,
                format!(
                    "thinfilm needs exactly one nested bsdf (the substrate: conductor, dielectric, roughconductor, roughdielectric, plastic or roughplastic), got {}",
                    children.len()
                ),
            ))
        }
    };
    let film_ior = if props.get("filmIOR").is_some() {
        ior_param(props, "filmIOR", "")? as f64
    } else {
        1.5
    };
    let film = FilmParams {
        film_ior,
        thickness: thickness_param(obj, cache, 500.0)?,
        thickness_unit_m: 1e-9,
    };
    let ext_ior = match props.get("extIOR") {
        Some(_) => Some(ior_param(props, "extIOR", "air")? as f64),
        None => None,
    };
    let built = build_bsdf(substrate, cache)?;
    build_film(obj, substrate, built, film, ext_ior, cache)
}

/// Builds a `steinberg2021coating` (see the module doc): a film over a Beckmann rough conductor.
pub fn build_steinberg2021(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    if props.get("thickness").is_none() {
        return Err(Error::at(
            &obj.location,
            "steinberg2021coating: thickness (µm) is required",
        ));
    }
    let sigma = props.float("sigma", 0.5)?;
    if !(sigma >= 0.0) || !sigma.is_finite() {
        let loc = props.get("sigma").map(|p| p.location.clone());
        return Err(Error::at(
            loc.as_ref().unwrap_or(&obj.location),
            format!("steinberg2021coating: sigma must be ≥ 0, got {sigma}"),
        ));
    }
    let film = FilmParams {
        film_ior: ior_param(props, "coatingIOR", "bk7")? as f64,
        thickness: thickness_param(obj, cache, 1.0)?,
        thickness_unit_m: 1e-6,
    };
    let spec = texture_param(props, "specularReflectance", 1.0, cache)?;
    let metal = Bsdf::RoughConductor(super::roughconductor::RoughConductor {
        index: ConductorIndex::from_object(obj)?,
        distribution: super::params::MicrofacetParams::constant(
            crate::microfacet::MicrofacetType::Beckmann,
            (sigma * std::f64::consts::SQRT_2).max(1e-4) as f32,
            true,
        ),
        specular_reflectance: spec,
        film: None,
    });
    // Its top face meets vacuum (the paper's renderer's exterior index is 1).
    build_film(obj, obj, metal, film, Some(1.0), cache)
}

#[cfg(test)]
#[path = "thinfilm_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "thinfilm_plastic_tests.rs"]
mod plastic_tests;
