//! `thinfilm`: a thin dielectric film (soap, oxide, a beetle's cuticle) on a smooth conductor.
//!
//! The film of index `filmIOR` and thickness `thickness` lies on the nested smooth `conductor` (the
//! substrate, its `material`/`eta`/`k` as absolute indices), under an exterior of index `extIOR`.
//! All internal reflections are summed, s and p separately ([`plt_beam::thin_film`]). Under the
//! classical integrators the mirror reflects the **coherent** Airy reflectance, s/p averaged, per
//! wavelength — the classical iridescence model; `bdpt_plt` weighs the internally reflected beams by
//! the light's own coherence (the fringes fade for weakly coherent light at oblique incidence), and
//! the loader warns once that the full model needs it. One-sided.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `thickness` | float or texture | 500 | film thickness d (nm) |
//! | `filmIOR` | float or string | 1.5 | film index n_f (real) |
//! | `extIOR` | float or string | `air` | exterior index |
//! | `specularReflectance` | spectrum or texture | 1 | factor on the reflectance |
//! | (nested) | `conductor` | — | the substrate (smooth; rough substrates are refused for now) |
//!
//! ```xml
//! <bsdf type="thinfilm">
//!     <float name="thickness" value="3000"/>
//!     <float name="filmIOR" value="1.5"/>
//!     <bsdf type="conductor"><string name="material" value="Au"/></bsdf>
//! </bsdf>
//! ```

use super::conductor::ConductorIndex;
use super::params::ior_param;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::math::mirror;
use crate::texture::{float_texture_param, texture_param, FloatTexture, Texture};
use crate::BuildCache;
use glam::{Vec2, Vec3};
use num_complex::Complex64;
use plt_beam::thin_film::ThinFilm as Film;
use plt_spectrum::{SampledSpectrum, SampledWavelengths};
use plt_xml::{Error, Object, ObjectKind, Result};

#[derive(Clone, Debug)]
pub struct ThinFilm {
    /// Thickness (nm).
    pub thickness_nm: FloatTexture,
    pub film_ior: f64,
    pub ext_ior: f64,
    /// The substrate's absolute complex index.
    pub substrate: ConductorIndex,
    pub specular_reflectance: Texture,
}

impl ThinFilm {
    /// The film at texture coordinates `uv` and wavelength `i` of `wl`.
    pub fn film<const N: usize>(&self, uv: Vec2, wl: &SampledWavelengths<N>, i: usize) -> Film {
        let (eta, k) = self.substrate.at(wl);
        Film {
            n0: self.ext_ior,
            n_f: self.film_ior,
            d_m: self.thickness_nm.eval(uv).max(0.0) as f64 * 1e-9,
            eta_s: Complex64::new(eta[i] as f64, k[i] as f64),
        }
    }

    /// The reflectance (s/p averaged) at `cos_i`, per wavelength, for coherence widths `sigma_m`
    /// (transverse and longitudinal): `f64::INFINITY` is the coherent Airy reflectance, 0 the
    /// incoherent multiple-reflection sum.
    pub fn reflectance<const N: usize>(
        &self,
        cos_i: f32,
        uv: Vec2,
        wl: &SampledWavelengths<N>,
        sigma_m: f64,
    ) -> SampledSpectrum<N> {
        let mut r = SampledSpectrum::zero();
        for i in 0..N {
            let lambda = wl.lambda(i) as f64 * 1e-9;
            let (rs, rp) = self
                .film(uv, wl, i)
                .reflection(cos_i as f64, lambda, sigma_m, sigma_m)
                .reflectance();
            r[i] = (0.5 * (rs + rp)) as f32;
        }
        r
    }
}

impl BsdfModel for ThinFilm {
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
        let r = self.reflectance(wi.z, ctx.uv, ctx.wl, f64::INFINITY)
            * self.specular_reflectance.lookup(ctx);
        BsdfSample::delta(mirror(wi), r, 1.0, self.flags(), 1.0)
    }

    fn pdf<const N: usize>(&self, _: Vec3, _: Vec3, _: &BsdfContext<N>) -> f32 {
        0.0
    }

    fn flags(&self) -> BsdfFlags {
        BsdfFlags::DELTA | BsdfFlags::REFLECTION
    }
}

/// Builds a `thinfilm` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let props = &obj.props;
    let children = props.objects(ObjectKind::Bsdf);
    let substrate = match children.as_slice() {
        [c] if c.plugin_type == "conductor" => c,
        [c] => {
            return Err(Error::at(
                &c.location,
                format!(
                    "thinfilm: the substrate must be a smooth conductor, got {} (dielectric and rough substrates are not supported yet)",
                    c.plugin_type
                ),
            ))
        }
        _ => {
            return Err(Error::at(
                &obj.location,
                format!(
                    "thinfilm needs exactly one nested conductor bsdf (the substrate), got {}",
                    children.len()
                ),
            ))
        }
    };
    // The substrate's η, κ as absolute indices: undo ConductorIndex's division by its extEta.
    let rel = ConductorIndex::from_object(substrate)?;
    let ext = ior_param(&substrate.props, "extEta", "air")?;
    let index = ConductorIndex {
        eta: rel.eta.scaled(ext),
        k: rel.k.scaled(ext),
    };
    let film_ior = if props.get("filmIOR").is_some() {
        ior_param(props, "filmIOR", "")? as f64
    } else {
        1.5
    };
    let ext_ior = ior_param(props, "extIOR", "air")? as f64;
    let thickness_nm = float_texture_param(props, "thickness", 500.0, cache)?;
    if let Some(t) = thickness_nm.as_constant() {
        if !(t >= 0.0) || !t.is_finite() {
            let loc = props.get("thickness").map(|p| p.location.clone());
            return Err(Error::at(
                loc.as_ref().unwrap_or(&obj.location),
                format!("thinfilm: thickness must be ≥ 0 nm, got {t}"),
            ));
        }
    }
    cache.warn(format!(
        "{}: thinfilm renders its coherent Airy reflectance classically; the coherence-aware model needs --integrator bdpt_plt",
        obj.location
    ));
    Ok(Bsdf::ThinFilm(ThinFilm {
        thickness_nm,
        film_ior,
        ext_ior,
        substrate: index,
        specular_reflectance: texture_param(props, "specularReflectance", 1.0, cache)?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let e = err("<bsdf type=\"thinfilm\"><bsdf type=\"roughconductor\"/></bsdf>");
        assert!(
            e.contains("f.xml:2") && e.contains("smooth conductor"),
            "{e}"
        );
        let e = err("<bsdf type=\"thinfilm\"/>");
        assert!(e.contains("exactly one nested conductor"), "{e}");
        let e = err("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"-3\"/><bsdf type=\"conductor\"/></bsdf>");
        assert!(e.contains("thickness must be ≥ 0"), "{e}");
    }
}
