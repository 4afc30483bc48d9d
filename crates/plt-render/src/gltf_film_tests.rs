//! `KHR_materials_iridescence` imported as the `thinfilm` plugin: equal to the plugin written in
//! XML (over the metal and over the dielectric's plastic), the thickness texture mapping G from minimum
//! to maximum, a factor below 1 blending the bare and the filmed parts, and `bdpt_plt` choosing its
//! coherent model for a glTF film.

use crate::gltf_tests::*;
use glam::{Vec2, Vec3};
use plt_materials::{Bsdf, BsdfContext};
use plt_spectrum::SampledSpectrum;

/// `thinfilm` (film index 1.3, in vacuum) over a smooth conductor of real index `n`, as XML.
fn thinfilm_xml(thickness: f32, n: [f32; 3]) -> Bsdf {
    xml_bsdf(&format!(
        r#"<bsdf type="thinfilm"><float name="thickness" value="{thickness}"/><float name="filmIOR" value="1.3"/>
        <float name="extIOR" value="1"/><bsdf type="conductor"><rgb name="eta" value="{}, {}, {}" intent="unbounded"/>
        <float name="k" value="0"/><float name="extEta" value="1"/></bsdf></bsdf>"#,
        n[0], n[1], n[2]
    ))
}

/// The real index with normal-incidence reflectance F0.
fn index_of(f0: f32) -> f32 {
    (1.0 + f0.sqrt()) / (1.0 - f0.sqrt())
}

/// A smooth metal of base colour `base` under the iridescence extension (`ext`: more of its members).
fn iridescent(base: [f32; 3], ext: &str, extra: &str) -> String {
    gltf(
        &format!(
            r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[{},{},{},1],"metallicFactor":1,"roughnessFactor":0}},
            "extensions":{{"KHR_materials_iridescence":{{"iridescenceFactor":1,"iridescenceIor":1.3{ext}}}}}}}"#,
            base[0], base[1], base[2]
        ),
        &[Some(0)],
        &format!(r#","extensionsUsed":["KHR_materials_iridescence"]{extra}"#),
    )
}

#[test]
fn iridescence_is_the_thinfilm_plugin_over_the_metal() {
    let base = [0.9, 0.7, 0.4];
    let s = shapes(&iridescent(
        base,
        r#","iridescenceThicknessMaximum":380"#,
        "",
    ));
    assert_eq!(s.bsdfs[0].type_name(), "thinfilm");
    let got = normal_reflectance(&s.bsdfs[0], Vec2::ZERO);
    let want = normal_reflectance(&thinfilm_xml(380.0, base.map(index_of)), Vec2::ZERO);
    assert!(
        (0..4).all(|i| (got[i] - want[i]).abs() <= 1e-6),
        "{got:?} {want:?}"
    );
    // a film this thick makes colours: the reflectance is not the bare metal's
    let bare = normal_reflectance(&thinfilm_xml(0.0, base.map(index_of)), Vec2::ZERO);
    assert!(
        (0..4).any(|i| (got[i] - bare[i]).abs() > 0.02),
        "{got:?} {bare:?}"
    );
    // without a film the substrate reflects F0 at normal incidence (grey: the index is a
    // constant, so exactly ((n − 1)/(n + 1))² = 0.81 up to f32 rounding)
    let s = shapes(&iridescent(
        [0.81; 3],
        r#","iridescenceThicknessMaximum":0"#,
        "",
    ));
    let r = normal_reflectance(&s.bsdfs[0], Vec2::ZERO);
    assert!(close(r, [0.81; 4], 1e-5), "{r:?}");
}

/// f per wavelength of `a` and `b` at a few direction pairs (and the smooth mirror's sample weight)
/// agree to `tol` relative.
fn same_bsdf(a: &Bsdf, b: &Bsdf, tol: f32) {
    let w = wl();
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &w);
    let dirs = [
        Vec3::Z,
        Vec3::new(0.4, 0.1, 0.91).normalize(),
        Vec3::new(-0.7, 0.3, 0.65).normalize(),
        Vec3::new(0.9, -0.2, 0.39).normalize(),
    ];
    let ok = |x: f32, y: f32| (x - y).abs() <= tol * y.abs().max(1e-3);
    for wi in dirs {
        for wo in dirs {
            let (fa, fb) = (a.eval(wi, wo, &ctx), b.eval(wi, wo, &ctx));
            assert!((0..4).all(|i| ok(fa[i], fb[i])), "{wi} {wo}: {fa:?} {fb:?}");
            assert!(fa.max_component() > 0.0);
        }
        for u in [0.0, 0.7] {
            match (
                a.sample(wi, u, Vec2::splat(0.3), &ctx),
                b.sample(wi, u, Vec2::splat(0.3), &ctx),
            ) {
                (Some(sa), Some(sb)) => {
                    let (wa, wb) = (sa.weight(), sb.weight());
                    assert!((0..4).all(|i| ok(wa[i], wb[i])), "{wi}: {wa:?} {wb:?}");
                }
                (None, None) => {}
                (x, y) => panic!("{wi}: {x:?} vs {y:?}"),
            }
        }
    }
}

#[test]
fn iridescence_on_the_dielectric_is_the_thinfilm_plugin_over_the_plastic() {
    let base = [0.2, 0.5, 0.8];
    for roughness in [0.0f32, 0.5] {
        let json = gltf(
            &format!(
                r#"{{"pbrMetallicRoughness":{{"baseColorFactor":[{},{},{},1],"metallicFactor":0,"roughnessFactor":{roughness}}},
                "extensions":{{"KHR_materials_iridescence":{{"iridescenceFactor":1,"iridescenceIor":1.8,"iridescenceThicknessMaximum":420}}}}}}"#,
                base[0], base[1], base[2]
            ),
            &[Some(0)],
            r#","extensionsUsed":["KHR_materials_iridescence"]"#,
        );
        let (s, warnings) = load(tempfile::tempdir().unwrap().path(), &json, "").unwrap();
        // (thinfilm's own note that its full model needs bdpt_plt is the only one)
        assert!(
            !warnings.iter().any(|w| w.contains("iridescence")),
            "{warnings:?}"
        );
        assert_eq!(s.bsdfs[0].type_name(), "thinfilm");
        let rough = if roughness > 0.0 {
            format!(
                r#"<string name="distribution" value="ggx"/><float name="alpha" value="{}"/>"#,
                roughness * roughness
            )
        } else {
            String::new()
        };
        let plastic = format!(
            r#"<bsdf type="{}"><boolean name="ensureEnergyConservation" value="false"/><float name="intIOR" value="1.5"/>
            <float name="extIOR" value="1"/><rgb name="diffuseReflectance" value="{}, {}, {}"/>{rough}</bsdf>"#,
            if roughness > 0.0 {
                "roughplastic"
            } else {
                "plastic"
            },
            base[0],
            base[1],
            base[2]
        );
        let want = xml_bsdf(&format!(
            r#"<bsdf type="thinfilm"><float name="thickness" value="420"/><float name="filmIOR" value="1.8"/>
            <float name="extIOR" value="1"/>{plastic}</bsdf>"#
        ));
        // The same plugins with the same parameters: equal to f32 rounding.
        same_bsdf(&s.bsdfs[0], &want, 1e-6);
        // …and the film shows: the imported material is not the bare plastic.
        let bare = xml_bsdf(&plastic);
        let w = wl();
        let ctx = BsdfContext::new(Vec2::ZERO, &w);
        let wi = Vec3::new(0.4, 0.1, 0.91).normalize();
        let (sf, sb) = (
            s.bsdfs[0].sample(wi, 0.0, Vec2::splat(0.3), &ctx).unwrap(),
            bare.sample(wi, 0.0, Vec2::splat(0.3), &ctx).unwrap(),
        );
        let (rf, rb) = (sf.weight() * sf.pdf, sb.weight() * sb.pdf);
        if roughness == 0.0 {
            assert!(
                (0..4).any(|i| (rf[i] - rb[i]).abs() > 0.02),
                "{rf:?} {rb:?}"
            );
        }
        let (ff, fb) = (
            s.bsdfs[0].eval(wi, Vec3::Z, &ctx),
            bare.eval(wi, Vec3::Z, &ctx),
        );
        assert!(
            (0..4).any(|i| (ff[i] - fb[i]).abs() > 0.01 * fb[i]),
            "{ff:?} {fb:?}"
        );
    }
}

#[test]
fn the_thickness_texture_maps_green_from_minimum_to_maximum() {
    let d = tempfile::tempdir().unwrap();
    png(d.path(), "thick.png", [0.0, 1.0, 0.0]);
    let json = iridescent(
        [0.9; 3],
        r#","iridescenceThicknessMinimum":200,"iridescenceThicknessMaximum":600,"iridescenceThicknessTexture":{"index":0}"#,
        r#","textures":[{"source":0,"sampler":0}],"samplers":[{"wrapS":33071,"wrapT":33071}],"images":[{"uri":"thick.png"}]"#,
    );
    let s = load(d.path(), &json, "").unwrap().0;
    let n = [index_of(0.9); 3];
    // texel centres: G = 1 → the maximum, G = 0 → the minimum; halfway between them the
    // thickness (not the reflectance) is interpolated
    for (uv, t) in [
        ((0.75, 0.25), 600.0),
        ((0.25, 0.25), 200.0),
        ((0.5, 0.25), 400.0),
    ] {
        let got = normal_reflectance(&s.bsdfs[0], Vec2::new(uv.0, uv.1));
        let want = normal_reflectance(&thinfilm_xml(t, n), Vec2::ZERO);
        assert!(
            (0..4).all(|i| (got[i] - want[i]).abs() <= 1e-5),
            "{uv:?}: {got:?} {want:?}"
        );
    }
}

#[test]
fn iridescence_factor_below_one_blends_bare_and_filmed_on_both_parts() {
    let d = tempfile::tempdir().unwrap();
    let json = gltf(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.9,0.9,1],"metallicFactor":0,"roughnessFactor":0.3},
           "extensions":{"KHR_materials_iridescence":{"iridescenceFactor":0.5}}},
           {"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.9,0.9,1],"metallicFactor":1,"roughnessFactor":0},
           "extensions":{"KHR_materials_iridescence":{"iridescenceFactor":0.5}}}"#,
        &[Some(0), Some(1)],
        r#","extensionsUsed":["KHR_materials_iridescence","KHR_materials_sheen"]"#,
    );
    let (s, warnings) = load(d.path(), &json, "").unwrap();
    assert_eq!(s.bsdfs[0].type_name(), "blendbsdf");
    assert_eq!(s.bsdfs[1].type_name(), "blendbsdf");
    // the film is imported on the dielectric too: no warning about it
    assert!(
        !warnings.iter().any(|w| w.contains("iridescence")),
        "{warnings:?}"
    );
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("KHR_materials_sheen") && w.contains("m.gltf")),
        "{warnings:?}"
    );
    // the blend weighs both halves: its reflectance at normal incidence lies between the bare
    // mirror's (0.9) and the 400 nm film's, at their mean (a Dirac blend: expected value)
    let w = wl();
    let ctx = BsdfContext::new(Vec2::ZERO, &w);
    let filmed = normal_reflectance(&thinfilm_xml(400.0, [index_of(0.9); 3]), Vec2::ZERO);
    let mut mean = SampledSpectrum::<4>::zero();
    let n = 64;
    for k in 0..n {
        let s = s.bsdfs[1]
            .sample(Vec3::Z, (k as f32 + 0.5) / n as f32, Vec2::splat(0.5), &ctx)
            .unwrap();
        mean += s.f * (s.wo.z / s.pdf / n as f32);
    }
    for i in 0..4 {
        let want = 0.5 * albedo([0.9; 3])[i] + 0.5 * filmed[i];
        assert!((mean[i] - want).abs() < 1e-4, "{mean:?} {want}");
    }
}

#[test]
fn bdpt_plt_renders_a_gltf_film_with_the_coherent_wave_model() {
    let d = tempfile::tempdir().unwrap();
    png(d.path(), "mr.png", [0.0, 1.0, 1.0]);
    let json = gltf(
        r#"{"doubleSided":true,"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.7,0.4,1],"metallicFactor":1,"roughnessFactor":0.4,
            "metallicRoughnessTexture":{"index":0}},
            "extensions":{"KHR_materials_iridescence":{"iridescenceFactor":1,"iridescenceThicknessTexture":{"index":0}}}}"#,
        &[Some(0)],
        r#","extensionsUsed":["KHR_materials_iridescence"],"textures":[{"source":0}],"images":[{"uri":"mr.png"}]"#,
    );
    let scene = scene(d.path(), &json, "bdpt_plt", "");
    let choice = scene.wave_model.as_ref().unwrap();
    assert_eq!(
        choice.model,
        plt_materials::wave::model::Model::Coherent,
        "{choice}"
    );
    let opts = crate::render::RenderOptions {
        threads: 1,
        wavelengths: 4,
        ..Default::default()
    };
    let r = crate::render::render(&scene, &opts, &|_| {}).unwrap();
    assert_eq!(r.stats.nonfinite_samples, 0);
    // the film reflects the sky: the centre pixels see the quad, lit
    let c = &r.image.data[(4 * 8 + 4) * r.image.channels..];
    assert!(c[0] > 0.0 && c[1] > 0.0 && c[2] > 0.0, "{:?}", &c[..3]);
}

#[test]
fn a_thickness_texture_on_the_dielectric_gives_the_plastic_film_of_that_thickness() {
    let d = tempfile::tempdir().unwrap();
    png(d.path(), "thick.png", [0.0, 1.0, 0.0]);
    let json = gltf(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.9,0.9,1],"metallicFactor":0,"roughnessFactor":0},
        "extensions":{"KHR_materials_iridescence":{"iridescenceFactor":1,"iridescenceIor":1.3,"iridescenceThicknessMinimum":200,
        "iridescenceThicknessMaximum":600,"iridescenceThicknessTexture":{"index":0}}}}"#,
        &[Some(0)],
        r#","extensionsUsed":["KHR_materials_iridescence"],"textures":[{"source":0,"sampler":0}],"samplers":[{"wrapS":33071,"wrapT":33071}],"images":[{"uri":"thick.png"}]"#,
    );
    let s = load(d.path(), &json, "").unwrap().0;
    let w = wl();
    // u = 0.6 between the texel centres 0.25 (G = 0) and 0.75 (G = 1): G = 0.7, 480 nm.
    let (at, origin) = (
        BsdfContext::new(Vec2::new(0.6, 0.25), &w),
        BsdfContext::new(Vec2::ZERO, &w),
    );
    let want = xml_bsdf(
        r#"<bsdf type="thinfilm"><float name="thickness" value="480"/><float name="filmIOR" value="1.3"/><float name="extIOR" value="1"/>
        <bsdf type="plastic"><boolean name="ensureEnergyConservation" value="false"/><float name="intIOR" value="1.5"/>
        <float name="extIOR" value="1"/><rgb name="diffuseReflectance" value="0.9, 0.9, 0.9"/></bsdf></bsdf>"#,
    );
    for wi in [Vec3::Z, Vec3::new(0.6, 0.0, 0.8)] {
        // The diffuse lobe reads the inner diffuse reflectance from the table over the texture's
        // thickness range (3.1 nm steps, linear): 1e−4 relative bounds its interpolation error.
        let wo = Vec3::new(-0.3, 0.2, 0.93).normalize();
        let (g, e) = (s.bsdfs[0].eval(wi, wo, &at), want.eval(wi, wo, &origin));
        assert!(
            (0..4).all(|i| (g[i] - e[i]).abs() <= 1e-4 * e[i]),
            "{g:?} {e:?}"
        );
        // The mirror is the film's Airy reflectance at that thickness (no table): 1e−5.
        let (sg, se) = (
            s.bsdfs[0].sample(wi, 0.0, Vec2::splat(0.5), &at).unwrap(),
            want.sample(wi, 0.0, Vec2::splat(0.5), &origin).unwrap(),
        );
        let (rg, re) = (sg.weight() * sg.pdf, se.weight() * se.pdf);
        assert!(
            (0..4).all(|i| (rg[i] - re[i]).abs() <= 1e-5),
            "{rg:?} {re:?}"
        );
    }
}
