//! `thinfilm`: a thin dielectric film (soap, oxide, a beetle's cuticle, an anti-reflection coat)
//! on a smooth or rough conductor or dielectric.
//!
//! The film of index `filmIOR` and thickness `thickness` lies on the nested substrate — `conductor`,
//! `dielectric`, `roughconductor` or `roughdielectric` with its own parameters — under an exterior
//! of index `extIOR` (default: the substrate's `extEta`/`extIOR`). All internal reflections are
//! summed, s and p separately ([`plt_beam::thin_film`], [`super::film_coat`]); the film replaces the
//! substrate's Fresnel term: in reflection, and for dielectrics in transmission (T = 1 − R: the film
//! and the substrate are lossless), from either side of a dielectric. On a rough substrate every
//! microfacet carries the film at its own angle (a conformal film). Under the classical integrators the
//! film is **coherent** (Airy), s/p averaged, per wavelength — the classical iridescence model;
//! `bdpt_plt` weighs the internally reflected beams by the light's own coherence (the fringes fade for
//! weakly coherent light at oblique incidence), and the loader warns once that the full model needs
//! it. One-sided on conductors, as the substrate.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `thickness` | float or texture | 500 | film thickness d (nm) |
//! | `filmIOR` | float or string | 1.5 | film index n_f (real) |
//! | `extIOR` | float or string | the substrate's exterior | exterior index |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the reflectance (smooth substrates; a rough one takes its own) |
//! | (nested) | `conductor`, `dielectric`, `roughconductor`, `roughdielectric` | — | the substrate |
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
/// `extEta` (conductors) or `intIOR`/`extIOR` (dielectrics).
fn substrate_index(substrate_obj: &Object, conductor: bool) -> Result<(SubstrateIndex, f64)> {
    let sp = &substrate_obj.props;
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

const SUBSTRATES: [&str; 4] = [
    "conductor",
    "dielectric",
    "roughconductor",
    "roughdielectric",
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
                    "thinfilm: the substrate must be a conductor, dielectric, roughconductor or roughdielectric, got {}",
                    c.plugin_type
                ),
            ))
        }
        _ => {
            return Err(Error::at(
                &obj.location,
                format!(
                    "thinfilm needs exactly one nested bsdf (the substrate: conductor, dielectric, roughconductor or roughdielectric), got {}",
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
mod tests {
    use super::*;
    use plt_spectrum::SampledWavelengths;

    fn film(xml: &str) -> ThinFilm {
        let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
        let b = crate::build_bsdf(
            t.root.props.objects(ObjectKind::Bsdf)[0],
            &mut BuildCache::new(),
        )
        .unwrap();
        assert!(t.unused_warnings().is_empty(), "{:?}", t.unused_warnings());
        match b {
            Bsdf::ThinFilm(f) => f,
            other => panic!("{}", other.type_name()),
        }
    }

    #[test]
    fn classical_thin_film_reflects_the_airy_figures() {
        // The spec's scarab: 3 µm, n = 1.5 on η = 0.2 + 3i, normal incidence.
        let f = film(
            "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"3000\"/><float name=\"filmIOR\" value=\"1.5\"/>\
             <string name=\"extIOR\" value=\"vacuum\"/>\
             <bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.2\"/><spectrum name=\"k\" value=\"3\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf></bsdf>",
        );
        let wl = SampledWavelengths::<2>::from_parts([550.0, 650.0], [1.0, 1.0]);
        let ctx = BsdfContext::new(Vec2::ZERO, &wl);
        let s = f.sample(Vec3::Z, 0.5, Vec2::splat(0.5), &ctx).unwrap();
        let r = s.f * s.wo.z / s.pdf;
        assert!(
            (r[0] - 0.853).abs() < 5e-4 && (r[1] - 0.932).abs() < 5e-4,
            "{r:?}"
        );
    }

    #[test]
    fn bad_substrates_and_thickness_are_located_errors() {
        let err = |xml: &str| {
            let doc = format!("<scene version=\"0.6.0\">\n{xml}</scene>");
            let t = plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default())
                .unwrap();
            crate::build_bsdf(
                t.root.props.objects(ObjectKind::Bsdf)[0],
                &mut BuildCache::new(),
            )
            .unwrap_err()
            .to_string()
        };
        let e = err("<bsdf type=\"thinfilm\"><bsdf type=\"diffuse\"/></bsdf>");
        assert!(
            e.contains("f.xml:2") && e.contains("must be a conductor, dielectric"),
            "{e}"
        );
        let e = err("<bsdf type=\"thinfilm\"/>");
        assert!(e.contains("exactly one nested bsdf"), "{e}");
        let e = err("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"-3\"/><bsdf type=\"conductor\"/></bsdf>");
        assert!(e.contains("thickness must be ≥ 0"), "{e}");
    }

    fn any(xml: &str) -> Bsdf {
        let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
        let b = crate::build_bsdf(
            t.root.props.objects(ObjectKind::Bsdf)[0],
            &mut BuildCache::new(),
        )
        .unwrap();
        assert!(t.unused_warnings().is_empty(), "{:?}", t.unused_warnings());
        b
    }

    /// The mean sample weight per wavelength over stratified `u` (the albedo of a delta BSDF).
    fn delta_albedo(b: &Bsdf, wi: Vec3, ctx: &BsdfContext<4>) -> [f32; 4] {
        let n = 4000;
        let mut sum = [0.0f64; 4];
        for k in 0..n {
            let u = (k as f32 + 0.5) / n as f32;
            if let Some(s) = b.sample(wi, u, Vec2::splat(0.5), ctx) {
                let w = s.weight();
                for (i, v) in sum.iter_mut().enumerate() {
                    *v += w[i] as f64;
                }
            }
        }
        sum.map(|v| (v / n as f64) as f32)
    }

    #[test]
    fn a_film_on_glass_conserves_energy_from_both_sides() {
        // Lossless film and substrate: R + T = 1 per wavelength from outside, from inside, and beyond
        // the critical angle inside (importance mode: no radiance scaling).
        let b = any("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"700\"/><float name=\"filmIOR\" value=\"1.33\"/>\
             <bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/></bsdf></bsdf>");
        let wl = SampledWavelengths::<4>::from_parts([400.0, 500.0, 600.0, 700.0], [1.0; 4]);
        let ctx = BsdfContext::new(Vec2::ZERO, &wl).with_mode(crate::TransportMode::Importance);
        for wi in [
            Vec3::Z,
            Vec3::new(0.7, 0.0, 0.714),
            Vec3::new(0.3, 0.2, -0.93),
            Vec3::new(0.9, 0.0, -0.436),
        ] {
            let a = delta_albedo(&b, wi.normalize(), &ctx);
            for v in a {
                // Stratified u: the branch choice is exact to 1/4000.
                assert!((v - 1.0).abs() < 1e-3, "{wi}: {a:?}");
            }
        }
    }

    #[test]
    fn a_quarter_wave_coat_on_glass_reflects_nothing_at_its_design_wavelength() {
        // n_f = √1.5, d = 550 nm/(4 n_f) on n = 1.5 glass, all in vacuum: the classic AR coat.
        let d = 550.0 / (4.0 * 1.5f32.sqrt());
        let b = any(&format!(
            "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"{d}\"/><float name=\"filmIOR\" value=\"{}\"/>\
             <bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><string name=\"extIOR\" value=\"vacuum\"/></bsdf></bsdf>",
            1.5f32.sqrt()
        ));
        let wl = SampledWavelengths::<4>::from_parts([550.0, 400.0, 700.0, 830.0], [1.0; 4]);
        let ctx = BsdfContext::new(Vec2::ZERO, &wl);
        // The reflection branch's weight times its probability is the reflectance per wavelength.
        let s = b.sample(Vec3::Z, 0.0, Vec2::splat(0.5), &ctx).unwrap();
        let r = s.weight() * s.pdf;
        // Uncoated glass reflects 4 %; the coat ≈ 0 at 550 nm and less than bare glass elsewhere.
        assert!(r[0] < 1e-6, "{r:?}");
        for i in 1..4 {
            assert!(r[i] > 1e-3 && r[i] < 0.04, "{r:?}");
        }
    }

    #[test]
    fn a_film_on_a_nearly_smooth_rough_metal_reflects_like_the_smooth_film() {
        let smooth = any(
            "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"400\"/>\
             <bsdf type=\"conductor\"><string name=\"material\" value=\"Al\"/></bsdf></bsdf>",
        );
        let rough = any("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"400\"/>\
             <bsdf type=\"roughconductor\"><string name=\"material\" value=\"Al\"/><float name=\"alpha\" value=\"0.002\"/></bsdf></bsdf>");
        let wl = SampledWavelengths::<4>::from_parts([420.0, 510.0, 590.0, 680.0], [1.0; 4]);
        let ctx = BsdfContext::new(Vec2::ZERO, &wl);
        let wi = Vec3::new(0.5, 0.0, 0.866);
        let s = smooth.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
        let want = s.weight();
        let n = 400;
        let mut sum = [0.0f32; 4];
        for k in 0..n {
            let u2 = Vec2::new(
                (k % 20) as f32 / 20.0 + 0.025,
                (k / 20) as f32 / 20.0 + 0.025,
            );
            if let Some(s) = rough.sample(wi, 0.5, u2, &ctx) {
                let w = s.weight();
                for (i, v) in sum.iter_mut().enumerate() {
                    *v += w[i] / n as f32;
                }
            }
        }
        // α = 0.002: the facets tilt by ~0.1°, and masking is ~1e−5: the same reflectance to 1e−3.
        for i in 0..4 {
            assert!((sum[i] - want[i]).abs() < 1e-3, "{sum:?} vs {want:?}");
        }
        // …and the film makes a difference (the test could tell a missing film).
        let al = plt_spectrum::ior::conductor("Al").unwrap();
        let air = 1.0 / 1.000277;
        let bare = crate::fresnel::fresnel_conductor_spectral(
            wi.z,
            &(al.eta.sample(&wl) * air),
            &(al.k.sample(&wl) * air),
        );
        assert!(
            (0..4).any(|i| (bare[i] - want[i]).abs() > 0.02),
            "{bare:?} {want:?}"
        );
    }

    #[test]
    fn steinberg2021coating_is_a_film_in_micrometres_over_a_beckmann_metal() {
        let a = any("<bsdf type=\"steinberg2021coating\"><float name=\"thickness\" value=\"0.5\"/>\
             <float name=\"sigma\" value=\"0.1\"/><string name=\"material\" value=\"Au\"/><float name=\"coatingIOR\" value=\"1.4\"/></bsdf>");
        let b = any(&format!(
            "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"500\"/><float name=\"filmIOR\" value=\"1.4\"/>\
             <string name=\"extIOR\" value=\"vacuum\"/><bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"beckmann\"/>\
             <float name=\"alpha\" value=\"{}\"/><string name=\"material\" value=\"Au\"/></bsdf></bsdf>",
            0.1f32 * std::f32::consts::SQRT_2
        ));
        let wl = SampledWavelengths::<4>::from_parts([420.0, 510.0, 590.0, 680.0], [1.0; 4]);
        let ctx = BsdfContext::new(Vec2::ZERO, &wl);
        let wi = Vec3::new(0.3, 0.1, 0.95).normalize();
        for wo in [Vec3::new(-0.3, -0.1, 0.95), Vec3::new(-0.5, 0.2, 0.84)] {
            let wo = wo.normalize();
            let (fa, fb) = (a.eval(wi, wo, &ctx), b.eval(wi, wo, &ctx));
            for i in 0..4 {
                assert!(
                    fa[i] > 0.0 && (fa[i] - fb[i]).abs() < 1e-5 * fb[i],
                    "{fa:?} {fb:?}"
                );
            }
        }
        let err = {
            let doc = "<scene version=\"0.6.0\">\n<bsdf type=\"steinberg2021coating\"/></scene>";
            let t =
                plt_xml::load_str(doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
            crate::build_bsdf(
                t.root.props.objects(ObjectKind::Bsdf)[0],
                &mut BuildCache::new(),
            )
            .unwrap_err()
            .to_string()
        };
        assert!(
            err.contains("f.xml:2") && err.contains("thickness (µm) is required"),
            "{err}"
        );
    }
}
