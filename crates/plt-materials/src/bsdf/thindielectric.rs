//! `thindielectric`: a thin dielectric sheet (a window pane) whose two parallel faces are
//! modelled at once, Mitsuba 0.6's `ThinDielectric`.
//!
//! Light inside the sheet is reflected back and forth; summing the incoherent internal
//! reflections gives `R' = R + T²R/(1 − R²)` and `T' = 1 − R'` with the single-interface
//! Fresnel reflectance `R` (Airy's incoherent sum — interference is the wave BSDFs' business).
//! Transmitted light leaves in the incident direction (`wo = −wi`, no lateral shift). Two-sided.
//!
//! **Birefringence** (plt-spec §6, §8; the paper's renderer's parameters): the sheet may be a uniaxial
//! slab of ordinary index `intIOR` and extraordinary index `intIOR` + Δn, Δn = `birefringence` ×
//! `birefringenceScale`, thickness `thickness` × `thicknessScale` (metres), optic axis `opticAxis` in
//! the shading frame (x̂ = the normalised ∂p/∂u, ẑ = the shading normal, see [`crate::wave`]). Under
//! `bdpt_plt` it retards, splits and recombines the light with its coherence
//! ([`crate::wave::birefringent`], [`plt_beam::birefringent_slab`]); the classical integrators carry
//! unpolarised light, so they render it as the plain sheet above, and the loader warns once per
//! material with Δn ≠ 0 that the full model needs `bdpt_plt`.
//!
//! **Rough faces** (`q` > 0, plt-spec §4; [`super::thindielectric_rough`]): the fraction α of the
//! light is the smooth sheet's (mirror and straight through, weighted α); the rest leaves in two
//! glossy lobes, one about the mirror direction and one about the straight-through direction, which
//! share it as the sheet tilted to the local facet ĥ ∝ ŝ + r̂ (mirror member) reflects and transmits.
//! Classically the lobes are the wave model's maximally incoherent envelope (the default emitter's
//! σ²_min: nearly cosine-wide lobes) with the sheet's R′ above, so a classical render is the mean of
//! the `bdpt_plt` envelope; under `bdpt_plt` the lobes take the light's own coherence and
//! polarisation ([`crate::wave::birefringent_rough`]).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `intIOR`, `extIOR` | float or string | `bk7`, `air` | indices of the sheet (n_o) and its surroundings |
//! | `specularReflectance`, `specularTransmittance` | spectrum or texture | 1 | factors |
//! | `birefringence` | float or texture | 0 | Δn = n_e − n_o (0: the plain sheet) |
//! | `birefringenceScale` | float | 1 | factor on Δn |
//! | `opticAxis` | vector | (0, 0, 1) | optic axis in the shading frame (any length ≠ 0); the default is the paper's renderer's, a c-cut slab (axis along the normal: no retardance at normal incidence, some at oblique incidence); (1, 0, 0) lies in the slab plane along x̂ |
//! | `thickness` | float | 0.001 | slab thickness d (m) |
//! | `thicknessScale` | float | 1 | factor on d |
//! | `q` | float | 0 | rms height of the Gaussian-rough faces (µm); 0: smooth. The fraction α = exp(−(2 k q cos ϑi)²), k = 2π `extIOR`/λ, stays specular |
//! | `sigma2` | float | 1 | σs², squared correlation length of the faces (µm²); only with q > 0 |
//! | `birefringenceIntensityScale` | float | 1 | accepted for the paper's scenes; no effect (that renderer's intensity heuristic) |
//!
//! ```xml
//! <bsdf type="thindielectric">
//!     <string name="intIOR" value="bk7"/>
//! </bsdf>
//! <!-- frosted glass: rms height 0.2 µm, correlation length 1 µm -->
//! <bsdf type="thindielectric">
//!     <float name="q" value="0.2"/>
//!     <float name="sigma2" value="1"/>
//! </bsdf>
//! <!-- a quartz quarter-wave plate at 550 nm: Δn d = 137.5 nm -->
//! <bsdf type="thindielectric">
//!     <float name="intIOR" value="1.544"/>
//!     <float name="birefringence" value="0.009"/>
//!     <float name="thickness" value="1.528e-5"/>
//!     <vector name="opticAxis" x="1" y="1" z="0"/>
//! </bsdf>
//! ```

use super::dielectric::is_one;
use super::params::{ior_param, relative_ior, EnergyConservation};
use super::thindielectric_rough::RoughFaces;
use super::{Bsdf, BsdfContext, BsdfFlags, BsdfModel, BsdfSample};
use crate::fresnel::fresnel_dielectric;
use crate::math::mirror;
use crate::texture::{float_texture_param, texture_param, FloatTexture, Texture};
use crate::BuildCache;
use glam::{DVec3, Vec2, Vec3};
use plt_beam::birefringent_slab::BirefringentSlab;
use plt_spectrum::SampledSpectrum;
use plt_xml::{Error, Object, Result};

#[derive(Clone, Debug)]
pub struct ThinDielectric {
    pub eta: f32,
    pub specular_reflectance: Texture,
    pub specular_transmittance: Texture,
    /// The slab's wave-optics parameters (only `bdpt_plt` reads them).
    pub slab: SlabParams,
    /// The Gaussian-rough faces (`None`: smooth, q = 0).
    pub rough: Option<RoughFaces>,
}

/// The birefringent slab as written (see the module doc).
#[derive(Clone, Debug)]
pub struct SlabParams {
    /// Absolute indices n_o (`intIOR`) and of the surroundings (`extIOR`).
    pub int_ior: f64,
    pub ext_ior: f64,
    /// Δn before `birefringenceScale`.
    pub birefringence: FloatTexture,
    pub birefringence_scale: f64,
    /// Unit optic axis, shading frame.
    pub axis: DVec3,
    /// d = `thickness` × `thicknessScale` (m).
    pub thickness_m: f64,
}

impl SlabParams {
    /// A plain sheet (Δn = 0) of indices `int_ior` in `ext_ior`.
    pub fn plain(int_ior: f64, ext_ior: f64) -> Self {
        SlabParams {
            int_ior,
            ext_ior,
            birefringence: FloatTexture::constant(0.0),
            birefringence_scale: 1.0,
            axis: DVec3::X,
            thickness_m: 1e-3,
        }
    }

    /// Δn at texture coordinates `uv`.
    pub fn delta_n(&self, uv: Vec2) -> f64 {
        self.birefringence.eval(uv) as f64 * self.birefringence_scale
    }

    /// The slab at `uv`.
    pub fn at(&self, uv: Vec2) -> BirefringentSlab {
        BirefringentSlab {
            n_ext: self.ext_ior,
            n_o: self.int_ior,
            delta_n: self.delta_n(uv),
            d_m: self.thickness_m,
            axis: self.axis,
        }
    }

    /// True when Δn is 0 everywhere.
    pub fn is_plain(&self) -> bool {
        let (lo, hi) = self.birefringence.range();
        (lo == 0.0 && hi == 0.0) || self.birefringence_scale == 0.0
    }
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

impl ThinDielectric {
    /// The sheet's total reflectance at |cos θ| (f64 for the rough faces' lobes).
    fn refl(&self) -> impl Fn(f64) -> f64 + '_ {
        |c: f64| sheet_reflectance(fresnel_dielectric(c as f32, self.eta).0) as f64
    }

    fn spec(&self) -> [&Texture; 2] {
        [&self.specular_reflectance, &self.specular_transmittance]
    }
}

impl BsdfModel for ThinDielectric {
    fn eval<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> SampledSpectrum<N> {
        match &self.rough {
            Some(f) => f.eval(wi, wo, ctx, &self.refl(), self.spec()),
            None => SampledSpectrum::zero(),
        }
    }

    fn sample<const N: usize>(
        &self,
        wi: Vec3,
        u: f32,
        u2: Vec2,
        ctx: &BsdfContext<N>,
    ) -> Option<BsdfSample<N>> {
        if let Some(f) = &self.rough {
            return f.sample(wi, u, u2, ctx, &self.refl(), self.spec());
        }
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

    fn pdf<const N: usize>(&self, wi: Vec3, wo: Vec3, ctx: &BsdfContext<N>) -> f32 {
        match &self.rough {
            Some(f) => f.pdf(wi, wo, ctx.wl, &self.refl()),
            None => 0.0,
        }
    }

    fn flags(&self) -> BsdfFlags {
        let f = BsdfFlags::DELTA | BsdfFlags::REFLECTION | BsdfFlags::TRANSMISSION;
        if self.rough.is_some() {
            f | BsdfFlags::GLOSSY
        } else {
            f
        }
    }

    fn is_lossless(&self) -> bool {
        is_one(&self.specular_reflectance) && is_one(&self.specular_transmittance)
    }
}

/// Reads the slab parameters and the faces' roughness; bad values are errors at the property's
/// location.
fn slab_params(obj: &Object, cache: &mut BuildCache) -> Result<(SlabParams, Option<RoughFaces>)> {
    let props = &obj.props;
    let loc = |n: &str| {
        props
            .get(n)
            .map(|p| p.location.clone())
            .unwrap_or(obj.location.clone())
    };
    let bad = |n: &str, what: String| Err(Error::at(&loc(n), format!("thindielectric: {what}")));
    let int_ior = ior_param(props, "intIOR", "bk7")? as f64;
    let ext_ior = ior_param(props, "extIOR", "air")? as f64;
    let birefringence = float_texture_param(props, "birefringence", 0.0, cache)?;
    let birefringence_scale = props.float("birefringenceScale", 1.0)?;
    if !birefringence_scale.is_finite() {
        return bad(
            "birefringenceScale",
            format!("birefringenceScale must be finite, got {birefringence_scale}"),
        );
    }
    let (lo, hi) = birefringence.range();
    let n_e_min = int_ior + (lo as f64 * birefringence_scale).min(hi as f64 * birefringence_scale);
    if !(n_e_min > 0.0) || !lo.is_finite() || !hi.is_finite() {
        return bad(
            "birefringence",
            format!("the extraordinary index intIOR + birefringence × birefringenceScale must be positive, got {n_e_min}"),
        );
    }
    let axis = props.vector("opticAxis", DVec3::Z)?;
    let Some(axis) = axis.try_normalize() else {
        return bad(
            "opticAxis",
            format!("opticAxis must be a non-zero finite vector, got {axis}"),
        );
    };
    let thickness = props.float("thickness", 1e-3)?;
    let scale = props.float("thicknessScale", 1.0)?;
    for (n, v) in [("thickness", thickness), ("thicknessScale", scale)] {
        if !(v >= 0.0) || !v.is_finite() {
            return bad(n, format!("{n} must be ≥ 0 (thickness in metres), got {v}"));
        }
    }
    let q = props.float("q", 0.0)?;
    let sigma2 = props.float("sigma2", 1.0)?;
    if !(q >= 0.0) || !q.is_finite() {
        return bad("q", format!("q must be ≥ 0 µm, got {q}"));
    }
    if !(sigma2 > 0.0) || !sigma2.is_finite() {
        return bad("sigma2", format!("sigma2 must be > 0 µm², got {sigma2}"));
    }
    let _ = props.float("birefringenceIntensityScale", 1.0)?;
    let p = SlabParams {
        int_ior,
        ext_ior,
        birefringence,
        birefringence_scale,
        axis,
        thickness_m: thickness * scale,
    };
    if !p.is_plain() {
        cache.warn(format!(
            "{}: thindielectric with birefringence renders as a plain thin dielectric classically; the birefringent slab needs --integrator bdpt_plt",
            obj.location
        ));
    }
    // σ²_min of the default emitter; `bdpt_plt` sets the scene's (wave::build).
    let sigma2_min = crate::wave::WaveSettings::default().sigma2_min_m2;
    let rough = RoughFaces::from_um(q, sigma2, ext_ior, sigma2_min);
    Ok((p, rough))
}

/// Builds a `thindielectric` BSDF.
pub fn build(obj: &Object, cache: &mut BuildCache) -> Result<Bsdf> {
    let eta = relative_ior(obj, "bk7", "air", false)?;
    let ec = EnergyConservation::new(obj)?;
    let sr = texture_param(&obj.props, "specularReflectance", 1.0, cache)?;
    let st = texture_param(&obj.props, "specularTransmittance", 1.0, cache)?;
    let (slab, rough) = slab_params(obj, cache)?;
    Ok(Bsdf::ThinDielectric(ThinDielectric {
        eta,
        specular_reflectance: ec.check(sr, "specularReflectance", 1.0, cache),
        specular_transmittance: ec.check(st, "specularTransmittance", 1.0, cache),
        slab,
        rough,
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
            slab: SlabParams::plain(1.5, 1.0),
            rough: None,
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

    fn load(xml: &str) -> (Result<Bsdf>, Vec<String>, Vec<String>) {
        let doc = format!("<scene version=\"0.6.0\">\n{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
        let mut cache = BuildCache::new();
        let b = crate::build_bsdf(
            t.root.props.objects(plt_xml::ObjectKind::Bsdf)[0],
            &mut cache,
        );
        (b, cache.take_warnings(), t.unused_warnings())
    }

    #[test]
    fn birefringent_sheet_is_the_plain_sheet_classically_and_warns_once() {
        let (b, warnings, unused) = load(
            "<bsdf type=\"thindielectric\"><float name=\"intIOR\" value=\"1.544\"/>\
             <float name=\"birefringence\" value=\"0.009\"/><float name=\"birefringenceScale\" value=\"2\"/>\
             <vector name=\"opticAxis\" x=\"0\" y=\"2\" z=\"0\"/><float name=\"thickness\" value=\"0.002\"/>\
             <float name=\"thicknessScale\" value=\"0.5\"/><float name=\"q\" value=\"0\"/>\
             <float name=\"sigma2\" value=\"0.5\"/><float name=\"birefringenceIntensityScale\" value=\"1\"/></bsdf>",
        );
        assert!(unused.is_empty(), "{unused:?}");
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("bdpt_plt"), "{warnings:?}");
        let Ok(Bsdf::ThinDielectric(t)) = b else {
            panic!("not a thindielectric")
        };
        assert_eq!(t.slab.axis, DVec3::Y);
        assert!((t.slab.thickness_m - 1e-3).abs() < 1e-15);
        assert!((t.slab.delta_n(Vec2::ZERO) - 0.018).abs() < 1e-7);
        // Classically the plain sheet of intIOR.
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let wi = Vec3::new(0.6, 0.0, 0.8);
        let s = t.sample(wi, 0.0, Vec2::ZERO, &ctx).unwrap();
        let r = sheet_reflectance(fresnel_dielectric(0.8, t.eta).0);
        assert!((t.eta - 1.544).abs() < 1e-3);
        assert!((s.pdf - r).abs() < 1e-6);
        // No birefringence: no warning.
        let (_, warnings, _) = load("<bsdf type=\"thindielectric\"/>");
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn rough_faces_load_without_warning_and_scatter() {
        let (b, warnings, unused) = load(
            "<bsdf type=\"thindielectric\"><float name=\"q\" value=\"0.2\"/>\
             <float name=\"sigma2\" value=\"0.5\"/><float name=\"extIOR\" value=\"1.33\"/></bsdf>",
        );
        assert!(
            unused.is_empty() && warnings.is_empty(),
            "{unused:?} {warnings:?}"
        );
        let Ok(Bsdf::ThinDielectric(t)) = b else {
            panic!("not a thindielectric")
        };
        let f = t.rough.as_ref().expect("rough faces");
        let g = f.surface.as_gaussian().unwrap();
        assert!((g.q_m - 0.2e-6).abs() < 1e-15 && (g.sigma_s2_m2 - 0.5e-12).abs() < 1e-24);
        assert!((f.n_ext - 1.33).abs() < 1e-6);
        assert!(t.flags().contains(BsdfFlags::GLOSSY));
        let (b, _, _) =
            load("<bsdf type=\"thindielectric\"><float name=\"q\" value=\"0\"/></bsdf>");
        let Ok(Bsdf::ThinDielectric(t)) = b else {
            panic!("not a thindielectric")
        };
        assert!(t.rough.is_none() && !t.flags().contains(BsdfFlags::GLOSSY));
    }

    #[test]
    fn bad_slab_values_are_located_errors() {
        for (xml, want) in [
            (
                "<float name=\"thickness\" value=\"-1\"/>",
                "thickness must be ≥ 0",
            ),
            (
                "<float name=\"thicknessScale\" value=\"-1\"/>",
                "thicknessScale must be ≥ 0",
            ),
            (
                "<vector name=\"opticAxis\" x=\"0\" y=\"0\" z=\"0\"/>",
                "opticAxis must be a non-zero",
            ),
            (
                "<float name=\"birefringence\" value=\"-3\"/>",
                "extraordinary index",
            ),
            ("<float name=\"q\" value=\"-1\"/>", "q must be ≥ 0"),
            ("<float name=\"sigma2\" value=\"0\"/>", "sigma2 must be > 0"),
        ] {
            let (b, _, _) = load(&format!("<bsdf type=\"thindielectric\">\n{xml}</bsdf>"));
            let e = b.unwrap_err().to_string();
            assert!(e.contains("f.xml:3") && e.contains(want), "{xml}: {e}");
        }
    }
}
