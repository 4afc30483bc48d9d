//! BSDF plugins built from XML as a user writes it: Mitsuba 0.6's defaults, every property read,
//! and located errors for bad input.

use crate::{build_bsdf, Bsdf, BsdfContext, BuildCache};
use glam::{Vec2, Vec3};
use plt_spectrum::SampledWavelengths;
use plt_xml::{LoadOptions, ObjectKind, SceneTree};
use std::path::Path;

fn tree(bsdfs: &str) -> SceneTree {
    let xml = format!("<scene version=\"0.6.0\">\n{bsdfs}\n</scene>");
    plt_xml::load_str(&xml, Path::new("bsdfs.xml"), &LoadOptions::default()).unwrap()
}

/// Builds the first top-level BSDF; returns it with the warnings and the unused properties.
fn build(xml: &str) -> (Result<Bsdf, String>, Vec<String>, Vec<String>) {
    let t = tree(xml);
    let objs = t.root.props.objects(ObjectKind::Bsdf);
    let mut cache = BuildCache::new();
    let b = build_bsdf(objs[0], &mut cache).map_err(|e| e.to_string());
    (b, cache.take_warnings(), t.unused_warnings())
}

fn ok(xml: &str) -> Bsdf {
    let (b, _, unused) = build(xml);
    assert!(unused.is_empty(), "{unused:?}");
    b.unwrap()
}

fn err(xml: &str) -> String {
    build(xml).0.unwrap_err()
}

fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::sample_uniform(0.4)
}

/// The sample weight of the delta lobe chosen with `u` at `wi`.
fn delta_weight(b: &Bsdf, wi: Vec3, u: f32) -> f32 {
    let w = wl();
    let ctx = BsdfContext::new(Vec2::ZERO, &w);
    let s = b.sample(wi, u, Vec2::splat(0.5), &ctx).unwrap();
    assert!(s.delta);
    s.weight()[0]
}

#[test]
fn every_plugin_builds_with_its_defaults() {
    for xml in [
        r#"<bsdf type="diffuse"/>"#,
        r#"<bsdf type="roughdiffuse"/>"#,
        r#"<bsdf type="difftrans"/>"#,
        r#"<bsdf type="null"/>"#,
        r#"<bsdf type="conductor"/>"#,
        r#"<bsdf type="roughconductor"/>"#,
        r#"<bsdf type="dielectric"/>"#,
        r#"<bsdf type="roughdielectric"/>"#,
        r#"<bsdf type="thindielectric"/>"#,
        r#"<bsdf type="plastic"/>"#,
        r#"<bsdf type="roughplastic"/>"#,
        r#"<bsdf type="coating"><bsdf type="diffuse"/></bsdf>"#,
        r#"<bsdf type="roughcoating"><bsdf type="conductor"/></bsdf>"#,
        r#"<bsdf type="phong"/>"#,
        r#"<bsdf type="ward"/>"#,
        r#"<bsdf type="twosided"><bsdf type="diffuse"/><bsdf type="roughconductor"/></bsdf>"#,
        r#"<bsdf type="mixturebsdf"><string name="weights" value="0.4 0.6"/><bsdf type="diffuse"/><bsdf type="conductor"/></bsdf>"#,
        r#"<bsdf type="blendbsdf"><bsdf type="diffuse"/><bsdf type="plastic"/></bsdf>"#,
        r#"<bsdf type="mask"><bsdf type="diffuse"/></bsdf>"#,
    ] {
        let b = ok(xml);
        assert!(xml.contains(b.type_name()), "{xml}");
    }
}

#[test]
fn defaults_are_mitsuba_0_6s() {
    // conductor: copper against air at normal incidence
    let b = ok(r#"<bsdf type="conductor"/>"#);
    let w = wl();
    let cu = plt_spectrum::ior::conductor("Cu").unwrap();
    let l = w.lambda(0);
    let want =
        crate::fresnel::fresnel_conductor(1.0, cu.eta.eval(l) / 1.000277, cu.k.eval(l) / 1.000277);
    assert!((delta_weight(&b, Vec3::Z, 0.5) - want).abs() < 1e-5);
    // dielectric: bk7 in air, R(0) = ((η − 1)/(η + 1))²
    let b = ok(r#"<bsdf type="dielectric"/>"#);
    let eta = 1.5046f32 / 1.000277;
    let r0 = ((eta - 1.0) / (eta + 1.0)).powi(2);
    let Bsdf::Dielectric(d) = &b else { panic!() };
    assert!((d.eta - eta).abs() < 1e-6);
    assert!((crate::fresnel::fresnel_dielectric(1.0, d.eta).0 - r0).abs() < 1e-6);
    // plastic: polypropylene, diffuse 0.5
    let Bsdf::Plastic(p) = ok(r#"<bsdf type="plastic"/>"#) else {
        panic!()
    };
    assert!((p.eta - 1.49 / 1.000277).abs() < 1e-6);
    // roughconductor: beckmann, α = 0.1, visible normals
    let Bsdf::RoughConductor(r) = ok(r#"<bsdf type="roughconductor"/>"#) else {
        panic!()
    };
    let d = r.distribution.at(Vec2::ZERO);
    assert_eq!(
        (d.kind, d.alpha_u, d.alpha_v, d.sample_visible),
        (crate::microfacet::MicrofacetType::Beckmann, 0.1, 0.1, true)
    );
    // phong with the `as` alias is always sampled over all normals
    let Bsdf::RoughConductor(r) = ok(
        r#"<bsdf type="roughconductor"><string name="distribution" value="as"/><float name="alphaU" value="0.05"/><float name="alphaV" value="0.3"/></bsdf>"#,
    ) else {
        panic!()
    };
    let d = r.distribution.at(Vec2::ZERO);
    assert!(!d.sample_visible && d.alpha_u == 0.05 && d.alpha_v == 0.3);
    // named media as IORs
    let Bsdf::Dielectric(d) = ok(
        r#"<bsdf type="dielectric"><string name="intIOR" value="water"/><string name="extIOR" value="vacuum"/></bsdf>"#,
    ) else {
        panic!()
    };
    assert!((d.eta - 1.333).abs() < 1e-6);
    // material none: an ideal mirror
    let b = ok(r#"<bsdf type="conductor"><string name="material" value="none"/></bsdf>"#);
    assert!((delta_weight(&b, Vec3::new(0.6, 0.0, 0.8), 0.5) - 1.0).abs() < 1e-6);
}

#[test]
fn bad_input_is_a_located_error_naming_the_alternatives() {
    let e = err(r#"<bsdf type="conductor"><string name="material" value="Unobtainium"/></bsdf>"#);
    assert!(
        e.contains("bsdfs.xml:2") && e.contains("Unobtainium") && e.contains("Au"),
        "{e}"
    );
    let e = err(r#"<bsdf type="dielectric"><string name="intIOR" value="glass"/></bsdf>"#);
    assert!(
        e.contains("bsdfs.xml:2") && e.contains("glass") && e.contains("\"bk7\""),
        "{e}"
    );
    let e = err(r#"<bsdf type="dielectric"><float name="intIOR" value="-1.5"/></bsdf>"#);
    assert!(e.contains("positive"), "{e}");
    let e = err(r#"<bsdf type="roughdielectric"><float name="alpha" value="-0.1"/></bsdf>"#);
    assert!(e.contains("alpha") && e.contains("negative"), "{e}");
    let e =
        err(r#"<bsdf type="roughconductor"><string name="distribution" value="blinn"/></bsdf>"#);
    assert!(e.contains("blinn") && e.contains("ggx"), "{e}");
    let e = err(
        r#"<bsdf type="roughconductor"><float name="alpha" value="0.1"/><float name="alphaU" value="0.2"/><float name="alphaV" value="0.2"/></bsdf>"#,
    );
    assert!(e.contains("either alpha or alphaU"), "{e}");
    let e = err(r#"<bsdf type="roughconductor"><float name="alphaU" value="0.2"/></bsdf>"#);
    assert!(e.contains("together"), "{e}");
    let e = err(
        r#"<bsdf type="roughplastic"><float name="alphaU" value="0.1"/><float name="alphaV" value="0.3"/></bsdf>"#,
    );
    assert!(e.contains("anisotropic"), "{e}");
    let e = err(
        r#"<bsdf type="roughplastic"><float name="intIOR" value="1"/><float name="extIOR" value="1"/></bsdf>"#,
    );
    assert!(e.contains("must differ"), "{e}");
    let e = err(
        r#"<bsdf type="mixturebsdf"><string name="weights" value="0.5, -0.5"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(
        e.contains("non-negative") && e.contains("bsdfs.xml:2"),
        "{e}"
    );
    let e = err(
        r#"<bsdf type="mixturebsdf"><string name="weights" value="0.5"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(e.contains("2 nested BSDFs but 1 weights"), "{e}");
    let e = err(
        r#"<bsdf type="mixturebsdf"><string name="weights" value="0.5, x"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(e.contains("\"x\""), "{e}");
    let e = err(r#"<bsdf type="mask"><float name="opacity" value="0.5"/></bsdf>"#);
    assert!(e.contains("mask needs exactly one nested BSDF"), "{e}");
    let e = err(
        r#"<bsdf type="mask"><float name="opacity" value="1.5"/><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(e.contains("[0, 1]"), "{e}");
    let e = err(
        r#"<bsdf type="mask"><float name="opacity" value="-0.5"/><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(e.contains("[0, 1]"), "{e}");
    let e = err(r#"<bsdf type="coating"/>"#);
    assert!(
        e.contains("coating needs exactly one nested BSDF, found 0"),
        "{e}"
    );
    let e = err(r#"<bsdf type="blendbsdf"><bsdf type="diffuse"/></bsdf>"#);
    assert!(e.contains("exactly two"), "{e}");
    let e = err(r#"<bsdf type="ward"><string name="variant" value="blinn"/></bsdf>"#);
    assert!(e.contains("ward-duer"), "{e}");
    let e = err(
        r#"<bsdf type="bumpmap"><texture type="bitmap"><string name="filename" value="h.png"/></texture><bsdf type="diffuse"/></bsdf>"#,
    );
    assert!(e.contains("gamma") && e.contains("bsdfs.xml:2"), "{e}");
    let e = err(r#"<bsdf type="bumpmap"><bsdf type="diffuse"/></bsdf>"#);
    assert!(e.contains("exactly one nested texture"), "{e}");
    let e = err(r#"<bsdf type="twosided"><bsdf type="dielectric"/></bsdf>"#);
    assert!(e.contains("transmit"), "{e}");
}

#[test]
fn adjustments_warn_as_mitsuba_0_6_does() {
    // alpha = 0: warning, clamped to 1e-4
    let (b, warnings, _) =
        build(r#"<bsdf type="roughconductor"><float name="alpha" value="0"/></bsdf>"#);
    assert!(
        b.is_ok() && warnings.iter().any(|w| w.contains("clamped")),
        "{warnings:?}"
    );
    // mixture weights above 1: renormalised with a warning; kept with ensureEnergyConservation off
    let (b, warnings, _) = build(
        r#"<bsdf type="mixturebsdf"><string name="weights" value="1, 1"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
    );
    let Ok(Bsdf::Mixture(m)) = b else { panic!() };
    assert_eq!(m.weights, vec![0.5, 0.5]);
    assert!(
        warnings.iter().any(|w| w.contains("sum to 2")),
        "{warnings:?}"
    );
    let (b, warnings, _) = build(
        r#"<bsdf type="mixturebsdf"><boolean name="ensureEnergyConservation" value="false"/><string name="weights" value="1, 1"/><bsdf type="diffuse"/><bsdf type="diffuse"/></bsdf>"#,
    );
    let Ok(Bsdf::Mixture(m)) = b else { panic!() };
    assert!(m.weights == vec![1.0, 1.0] && warnings.is_empty());
    // a reflectance above 1 is scaled to 0.99 with a warning
    let (b, warnings, _) =
        build(r#"<bsdf type="diffuse"><float name="reflectance" value="2"/></bsdf>"#);
    let w = wl();
    let ctx = BsdfContext::new(Vec2::ZERO, &w);
    let f = b.unwrap().eval(Vec3::Z, Vec3::Z, &ctx)[0];
    assert!((f - 0.99 / std::f32::consts::PI).abs() < 1e-6, "{f}");
    assert!(
        warnings.iter().any(|w| w.contains("energy conservation")),
        "{warnings:?}"
    );
    // phong's two reflectances together
    let (_, warnings, _) = build(
        r#"<bsdf type="phong"><float name="specularReflectance" value="0.6"/><float name="diffuseReflectance" value="0.6"/></bsdf>"#,
    );
    assert!(warnings
        .iter()
        .any(|w| w.contains("specularReflectance\" + \"diffuseReflectance")));
}

#[test]
fn no_nan_or_inf_at_the_extremes() {
    // IOR → 1 and 3, roughness 0.001 and 1, for every distribution; grazing wi and wi exactly
    // on the horizon are covered by `no_nan_at_grazing` (every pair of six directions, and
    // sample() at the corners of the unit square).
    let mut xmls = vec![];
    for d in ["beckmann", "ggx", "phong"] {
        for a in ["0.001", "1"] {
            for ior in ["1.0001", "3"] {
                let p = format!(
                    r#"<string name="distribution" value="{d}"/><float name="alpha" value="{a}"/>"#
                );
                let i = format!(
                    r#"<float name="intIOR" value="{ior}"/><float name="extIOR" value="1"/>"#
                );
                xmls.push(format!(r#"<bsdf type="roughconductor">{p}</bsdf>"#));
                xmls.push(format!(r#"<bsdf type="roughdielectric">{p}{i}</bsdf>"#));
                xmls.push(format!(r#"<bsdf type="roughplastic">{p}{i}</bsdf>"#));
                xmls.push(format!(
                    r#"<bsdf type="roughcoating">{p}{i}<bsdf type="roughconductor">{p}</bsdf></bsdf>"#
                ));
            }
        }
    }
    for ior in ["1.0001", "3"] {
        let i = format!(r#"<float name="intIOR" value="{ior}"/><float name="extIOR" value="1"/>"#);
        for t in ["dielectric", "thindielectric", "plastic"] {
            xmls.push(format!(r#"<bsdf type="{t}">{i}</bsdf>"#));
        }
        xmls.push(format!(
            r#"<bsdf type="coating">{i}<bsdf type="diffuse"/></bsdf>"#
        ));
    }
    for a in ["0.001", "1"] {
        xmls.push(format!(
            r#"<bsdf type="roughdiffuse"><float name="alpha" value="{a}"/></bsdf>"#
        ));
        xmls.push(format!(
            r#"<bsdf type="ward"><float name="alpha" value="{a}"/></bsdf>"#
        ));
    }
    xmls.push(r#"<bsdf type="phong"><float name="exponent" value="100000"/></bsdf>"#.into());
    xmls.push(r#"<bsdf type="phong"><float name="exponent" value="0"/></bsdf>"#.into());
    xmls.push(r#"<bsdf type="conductor"><string name="material" value="W"/></bsdf>"#.into());
    xmls.push(
        r#"<bsdf type="conductor"><float name="eta" value="0.1"/><float name="k" value="10000"/></bsdf>"#
            .into(),
    );
    for xml in &xmls {
        let (b, _, _) = build(xml);
        let b = b.unwrap_or_else(|e| panic!("{xml}: {e}"));
        crate::bsdf::test_util::no_nan_at_grazing(&b);
    }
}

#[test]
fn reflection_models_are_reciprocal() {
    // f(wi, wo) = f(wo, wi) for every reflection-only model that is reciprocal by construction
    // (all but the single-scattering refraction of rough dielectrics, which is tested for
    // generalised reciprocity in its own file). Relative 1e-4: f32 evaluation of the same terms in
    // a different order.
    let w = wl();
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &w);
    let pairs = [
        (Vec3::new(0.3, 0.2, 0.93), Vec3::new(-0.5, 0.1, 0.86)),
        (Vec3::new(0.9, 0.0, 0.43), Vec3::new(-0.2, 0.6, 0.77)),
        (Vec3::new(0.1, -0.7, 0.7), Vec3::new(0.6, 0.3, 0.74)),
    ];
    for xml in [
        r#"<bsdf type="diffuse"/>"#,
        r#"<bsdf type="roughdiffuse"><float name="alpha" value="0.7"/></bsdf>"#,
        r#"<bsdf type="roughdiffuse"><boolean name="useFastApprox" value="true"/></bsdf>"#,
        r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alphaU" value="0.1"/><float name="alphaV" value="0.4"/></bsdf>"#,
        r#"<bsdf type="plastic"/>"#,
        r#"<bsdf type="roughplastic"><float name="alpha" value="0.3"/></bsdf>"#,
        r#"<bsdf type="coating"><bsdf type="roughconductor"/></bsdf>"#,
        r#"<bsdf type="roughcoating"><bsdf type="diffuse"/></bsdf>"#,
        r#"<bsdf type="phong"/>"#,
        r#"<bsdf type="ward"><float name="alphaU" value="0.1"/><float name="alphaV" value="0.3"/></bsdf>"#,
        r#"<bsdf type="ward"><string name="variant" value="ward"/></bsdf>"#,
        r#"<bsdf type="ward"><string name="variant" value="ward-duer"/></bsdf>"#,
    ] {
        let b = ok(xml);
        for (a, c) in pairs {
            let (a, c) = (a.normalize(), c.normalize());
            let (f, g) = (b.eval(a, c, &ctx), b.eval(c, a, &ctx));
            for i in 0..4 {
                assert!(f[i] > 0.0, "{xml}: no reflection at {a} {c}");
                assert!(
                    (f[i] - g[i]).abs() <= 1e-4 * f[i],
                    "{xml}: {} vs {}",
                    f[i],
                    g[i]
                );
            }
        }
    }
}
