//! The classical `grating`: its base surface, its parameters as the paper's scenes write them, the
//! once-per-element warning, and located errors.

use super::*;
use plt_spectrum::SampledWavelengths;

/// (the built bsdf, warnings, unused properties), or the error text.
fn build_xml(xml: &str) -> std::result::Result<(Bsdf, Vec<String>, Vec<String>), String> {
    let doc = format!("<scene version=\"0.6.0\">\n{xml}</scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
    let mut cache = BuildCache::new();
    let b = build_bsdf(t.root.props.objects(ObjectKind::Bsdf)[0], &mut cache)
        .map_err(|e| e.to_string())?;
    Ok((b, cache.take_warnings(), t.unused_warnings()))
}

fn grating(xml: &str) -> (Grating, Vec<String>) {
    let (b, warnings, unused) = build_xml(xml).unwrap();
    assert!(unused.is_empty(), "{unused:?}");
    match b {
        Bsdf::Grating(g) => (g, warnings),
        other => panic!("{}", other.type_name()),
    }
}

#[test]
fn renders_as_its_base_and_warns_once() {
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let ctx = BsdfContext::new(Vec2::new(0.2, 0.3), &wl);
    // Its own conductor: the same mirror as `conductor` with the same parameters.
    let (g, warnings) =
        grating("<bsdf type=\"grating\"><string name=\"material\" value=\"Au\"/></bsdf>");
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("f.xml:2") && warnings[0].contains("bdpt_plt"));
    let au = build_xml("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>")
        .unwrap()
        .0;
    let wi = Vec3::new(0.3, -0.2, 0.9).normalize();
    let a = g.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
    let b = au.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
    assert!(a.delta && a.wo == b.wo && a.weight() == b.weight());
    // A nested base: eval, pdf and flags are the base's.
    let (g, _) = grating(
        "<bsdf type=\"grating\"><bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.3\"/></bsdf></bsdf>",
    );
    let wo = Vec3::new(-0.2, 0.1, 0.97).normalize();
    assert_eq!(g.eval(wi, wo, &ctx), g.base.eval(wi, wo, &ctx));
    assert_eq!(g.pdf(wi, wo, &ctx), g.base.pdf(wi, wo, &ctx));
    assert_eq!(g.flags(), g.base.flags());
    assert!(g.eval(wi, wo, &ctx)[0] > 0.0);
}

#[test]
fn paper_renderer_parameters_load_unchanged() {
    let (g, warnings) = grating(
        "<bsdf type=\"grating\"><string name=\"lobes\" value=\"0.5, 0.3;0.2\"/><float name=\"pitch\" value=\"1.5\"/>\
         <float name=\"q\" value=\"0.2\"/><string name=\"gratingType\" value=\"radial\"/>\
         <boolean name=\"gratingInDirectionU\" value=\"false\"/><float name=\"lobesSamplingWeight\" value=\"0.7\"/>\
         <bsdf type=\"conductor\"/></bsdf>",
    );
    assert_eq!(warnings.len(), 1);
    let p = &g.params;
    assert_eq!(p.pitch_m, 1.5e-6);
    assert_eq!(p.kind, GratingType::Radial);
    assert_eq!(p.lobe_count, 3);
    assert_eq!(p.sampling_weight, 0.7);
    // Order 0 carries q, ±n (1 − q)·ℓ_n/(2 Σ ℓ): all orders together 1.
    let Efficiencies::Fixed { q, lobes } = &p.efficiencies else {
        panic!("{:?}", p.efficiencies)
    };
    assert_eq!(*q, 0.2);
    for (l, want) in lobes.iter().zip([0.5, 0.3, 0.2]) {
        assert!((l - 0.8 * want / 2.0).abs() < 1e-15, "{lobes:?}");
    }
    assert!((q + 2.0 * lobes.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    // Defaults: Cu base, uv grating with grooves along u, 3 orders of height 0.1 µm.
    let (g, _) = grating("<bsdf type=\"grating\"/>");
    assert!(g.own_base);
    assert_eq!(g.params.kind, GratingType::Uv { along_u: true });
    assert_eq!(g.params.lobe_count, 3);
    assert_eq!(g.params.efficiencies, Efficiencies::Height { b_m: 0.1e-6 });
}

#[test]
fn height_with_lobes_warns_and_wins() {
    let (g, warnings) = grating(
        "<bsdf type=\"grating\"><float name=\"height\" value=\"0.2\"/><string name=\"lobes\" value=\"1\"/><float name=\"q\" value=\"0.3\"/></bsdf>",
    );
    assert_eq!(g.params.efficiencies, Efficiencies::Height { b_m: 0.2e-6 });
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(warnings.iter().any(|w| w.contains("both height and lobes")));
    let (_, warnings) = grating("<bsdf type=\"grating\"><float name=\"q\" value=\"0.3\"/></bsdf>");
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("q (the specular weight")),
        "{warnings:?}"
    );
}

#[test]
fn bad_parameters_are_located_errors() {
    let err = |xml: &str| build_xml(xml).expect_err(xml);
    for (xml, what) in [
        ("<float name=\"pitch\" value=\"0\"/>", "pitch must be > 0"),
        (
            "<float name=\"height\" value=\"-0.1\"/>",
            "height must be ≥ 0",
        ),
        (
            "<string name=\"gratingType\" value=\"spiral\"/>",
            "unknown gratingType",
        ),
        ("<string name=\"lobes\" value=\"0.5 x\"/>", "not a number"),
        (
            "<string name=\"lobes\" value=\"0.5 -1\"/>",
            "lobes must be ≥ 0",
        ),
        ("<string name=\"lobes\" value=\" ; \"/>", "lobes is empty"),
        (
            "<string name=\"lobes\" value=\"1\"/><float name=\"q\" value=\"1.5\"/>",
            "q must be in [0, 1]",
        ),
        (
            "<integer name=\"lobeCount\" value=\"-1\"/>",
            "lobeCount must be in",
        ),
        (
            "<float name=\"lobesSamplingWeight\" value=\"2\"/>",
            "lobesSamplingWeight must be in",
        ),
        (
            "<string name=\"material\" value=\"Unobtainium\"/>",
            "unknown material",
        ),
    ] {
        let e = err(&format!("<bsdf type=\"grating\">\n{xml}</bsdf>"));
        assert!(e.contains("f.xml:3") && e.contains(what), "{xml}: {e}");
    }
    let e = err("<bsdf type=\"grating\"><bsdf type=\"diffuse\"/>\n<bsdf type=\"diffuse\"/></bsdf>");
    assert!(
        e.contains("f.xml:3") && e.contains("at most one nested bsdf"),
        "{e}"
    );
}
