//! glTF materials through the scene's shapes: one shape per material with the mapped BSDF, the
//! XML's `<bsdf>` overriding them, textures (files and data URIs) read at the right texel,
//! `KHR_materials_iridescence` as the `thinfilm` plugin, and located errors for bad textures.

use crate::scene_shapes::SceneShapes;
use glam::{Vec2, Vec3};
use plt_image::{write_png, Image};
use plt_materials::{build_bsdf, Bsdf, BsdfContext, BuildCache};
use plt_spectrum::{rgb_upsampler, SampledSpectrum, SampledWavelengths};
use plt_xml::ObjectKind;
use std::path::Path;

fn b64(data: &[u8]) -> String {
    const T: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for i in 0..4 {
            s.push(if i <= c.len() {
                T[(n >> (18 - 6 * i) & 63) as usize] as char
            } else {
                '='
            });
        }
    }
    s
}

/// A glTF file: a unit quad (uv = xy) as one primitive per entry of `prims` (its material index),
/// the `materials` array, and `extra` top-level members (each starting with a comma).
fn gltf(materials: &str, prims: &[Option<usize>], extra: &str) -> String {
    let mut bin = Vec::new();
    for f in [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0,
    ] {
        bin.extend_from_slice(&f.to_le_bytes());
    }
    for f in [0.0f32, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0] {
        bin.extend_from_slice(&f.to_le_bytes());
    }
    for i in [0u16, 1, 2, 0, 2, 3] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let prims: Vec<String> = prims
        .iter()
        .map(|m| {
            let mat = m.map_or(String::new(), |m| format!(r#","material":{m}"#));
            format!(r#"{{"attributes":{{"POSITION":0,"TEXCOORD_0":1}},"indices":2{mat}}}"#)
        })
        .collect();
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{}]}}],"materials":[{materials}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
          {{"bufferView":1,"componentType":5126,"count":4,"type":"VEC2"}},
          {{"bufferView":2,"componentType":5123,"count":6,"type":"SCALAR"}}],
        "bufferViews":[{{"buffer":0,"byteLength":48}},{{"buffer":0,"byteOffset":48,"byteLength":32}},
          {{"buffer":0,"byteOffset":80,"byteLength":12}}],
        "buffers":[{{"byteLength":92,"uri":"data:application/octet-stream;base64,{}"}}]{extra}}}"#,
        prims.join(","),
        b64(&bin)
    )
}

/// Loads `<shape type="gltf">` (with `inner` XML) naming `json` written to `m.gltf` in `dir`.
fn load(dir: &Path, json: &str, inner: &str) -> Result<(SceneShapes, Vec<String>), String> {
    std::fs::write(dir.join("m.gltf"), json).unwrap();
    let xml = format!(
        "<scene version=\"0.6.0\">\n<shape type=\"gltf\">\n<string name=\"filename\" value=\"m.gltf\"/>{inner}</shape></scene>"
    );
    let tree = plt_xml::load_str(&xml, &dir.join("scene.xml"), &Default::default()).unwrap();
    let mut cache = BuildCache::new();
    let s = SceneShapes::load(&tree.root.props.objects(ObjectKind::Shape), &mut cache)
        .map_err(|e| e.to_string())?;
    Ok((s, cache.take_warnings()))
}

fn shapes(json: &str) -> SceneShapes {
    load(tempfile::tempdir().unwrap().path(), json, "")
        .unwrap()
        .0
}

/// A `<bsdf>` written in XML, built.
fn xml_bsdf(xml: &str) -> Bsdf {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, Path::new("x.xml"), &Default::default()).unwrap();
    build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap()
}

fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::from_parts([430.0, 510.0, 590.0, 670.0], [1.0; 4])
}

/// Reflectance at normal incidence of a BSDF with a specular reflection at `uv`.
fn normal_reflectance(b: &Bsdf, uv: Vec2) -> SampledSpectrum<4> {
    let w = wl();
    let ctx = BsdfContext::new(uv, &w);
    let s = b
        .sample(Vec3::Z, 0.5, Vec2::splat(0.5), &ctx)
        .expect("a reflection");
    assert!(s.delta && (s.wo - Vec3::Z).length() < 1e-6);
    s.f * s.wo.z / s.pdf
}

/// The albedo spectrum of linear RGB `c` at [`wl`].
fn albedo(c: [f32; 3]) -> [f32; 4] {
    let s = rgb_upsampler().albedo(c);
    let w = wl();
    std::array::from_fn(|i| s.eval(w.lambda(i)))
}

fn close(a: SampledSpectrum<4>, b: [f32; 4], tol: f32) -> bool {
    (0..4).all(|i| (a[i] - b[i]).abs() <= tol)
}

const GOLD: &str = r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.6,0.2,1],"metallicFactor":1,"roughnessFactor":0}}"#;
const BLUE_PLASTIC: &str = r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.2,0.5,0.8,1],"metallicFactor":0,"roughnessFactor":0.5}}"#;

#[test]
fn two_materials_become_two_shapes_with_their_bsdfs() {
    let s = shapes(&gltf(
        &format!("{GOLD},{BLUE_PLASTIC}"),
        &[Some(1), Some(0), None],
        "",
    ));
    let names: Vec<&str> = s.bsdfs.iter().map(|b| b.type_name()).collect();
    // file order of the materials, then the primitives without one (Mitsuba's default)
    assert_eq!(names, ["conductor", "roughplastic", "diffuse"]);
    assert_eq!(s.shapes.len(), 3);
    assert!(s.shapes.iter().all(|g| (g.area() - 1.0).abs() < 1e-6));
    assert_eq!(s.objects.len(), 3);
}

#[test]
fn metallic_one_reflects_the_base_colour_at_normal_incidence() {
    let s = shapes(&gltf(GOLD, &[Some(0)], ""));
    // the base colour's own spectrum; f32 rounding of the Fresnel term of a perfect mirror
    let r = normal_reflectance(&s.bsdfs[0], Vec2::ZERO);
    assert!(close(r, albedo([0.9, 0.6, 0.2]), 1e-5), "{r:?}");
    // a saturated colour is kept as it is (its upsampled spectrum overshoots 1 by ~1e-4, which
    // Mitsuba's energy-conservation rule would scale by 0.99 with a warning)
    let d = tempfile::tempdir().unwrap();
    let json = gltf(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,0.78,0.34,1],"roughnessFactor":0}}"#,
        &[Some(0)],
        "",
    );
    let (s, warnings) = load(d.path(), &json, "").unwrap();
    let r = normal_reflectance(&s.bsdfs[0], Vec2::ZERO);
    assert!(close(r, albedo([1.0, 0.78, 0.34]), 1e-5), "{r:?}");
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn metallic_zero_is_the_plastic_and_half_blends_them() {
    let s = shapes(&gltf(
        &format!(
            r#"{BLUE_PLASTIC},{{"pbrMetallicRoughness":{{"baseColorFactor":[0.2,0.5,0.8,1],"metallicFactor":0.25,"roughnessFactor":0.5}}}}"#
        ),
        &[Some(0), Some(1)],
        "",
    ));
    let plastic = xml_bsdf(
        r#"<bsdf type="roughplastic"><string name="distribution" value="ggx"/><float name="alpha" value="0.25"/>
           <float name="intIOR" value="1.5"/><float name="extIOR" value="1"/><rgb name="diffuseReflectance" value="0.2, 0.5, 0.8"/></bsdf>"#,
    );
    let metal = xml_bsdf(
        r#"<bsdf type="roughconductor"><string name="distribution" value="ggx"/><float name="alpha" value="0.25"/>
           <string name="material" value="none"/><rgb name="specularReflectance" value="0.2, 0.5, 0.8"/></bsdf>"#,
    );
    let w = wl();
    let ctx = BsdfContext::new(Vec2::ZERO, &w);
    let (wi, wo) = (
        Vec3::new(0.3, 0.1, 0.95).normalize(),
        Vec3::new(-0.4, 0.2, 0.89).normalize(),
    );
    let (p, m) = (plastic.eval(wi, wo, &ctx), metal.eval(wi, wo, &ctx));
    let got0 = s.bsdfs[0].eval(wi, wo, &ctx);
    let got1 = s.bsdfs[1].eval(wi, wo, &ctx);
    for i in 0..4 {
        assert!(
            (got0[i] - p[i]).abs() <= 1e-6 * p[i].max(1.0),
            "{got0:?} {p:?}"
        );
        // blendbsdf: (1 − w) plastic + w metal, w = metallic
        let want = 0.75 * p[i] + 0.25 * m[i];
        assert!((got1[i] - want).abs() <= 1e-5 * want, "{got1:?} {want}");
    }
    assert!(p[0] > 0.0 && m[0] > 0.0);
}

#[test]
fn an_xml_bsdf_overrides_the_files_materials() {
    let d = tempfile::tempdir().unwrap();
    let json = gltf(&format!("{GOLD},{BLUE_PLASTIC}"), &[Some(0), Some(1)], "");
    let (s, _) = load(d.path(), &json, "<bsdf type=\"diffuse\"/>").unwrap();
    assert_eq!(s.bsdfs.len(), 1);
    assert_eq!(s.bsdfs[0].type_name(), "diffuse");
    assert!((s.shapes[0].area() - 2.0).abs() < 1e-6);
}

/// A 2×2 image: black but the top-right texel `tr` (linear RGB; 0 and 1 are exact in 8-bit sRGB).
fn png(dir: &Path, name: &str, tr: [f32; 3]) -> Vec<u8> {
    let mut img = Image::new(2, 2, 3);
    img.pixel_mut(1, 0).copy_from_slice(&tr);
    let p = dir.join(name);
    write_png(&p, &img).unwrap();
    std::fs::read(p).unwrap()
}

fn textured(uri: &str) -> String {
    gltf(
        r#"{"pbrMetallicRoughness":{"baseColorFactor":[1,0.5,1,1],"baseColorTexture":{"index":0},"metallicFactor":1,"roughnessFactor":0}}"#,
        &[Some(0)],
        &format!(
            r#","textures":[{{"source":0,"sampler":0}}],"samplers":[{{"wrapS":33071,"wrapT":33071}}],"images":[{{"uri":"{uri}"}}]"#
        ),
    )
}

#[test]
fn the_base_colour_texture_is_read_at_its_texel_from_a_file_or_a_data_uri() {
    let d = tempfile::tempdir().unwrap();
    let bytes = png(d.path(), "tex.png", [1.0, 1.0, 0.0]);
    let from_file = load(d.path(), &textured("tex.png"), "").unwrap().0;
    let data = format!("data:image/png;base64,{}", b64(&bytes));
    let from_data = load(d.path(), &textured(&data), "").unwrap().0;
    for s in [from_file, from_data] {
        // (0.75, 0.25) is the centre of the top-right texel (uv origin at the top-left): factor ×
        // texel; (0.25, 0.75) the bottom-left, black
        let r = normal_reflectance(&s.bsdfs[0], Vec2::new(0.75, 0.25));
        assert!(close(r, albedo([1.0, 0.5, 0.0]), 1e-5), "{r:?}");
        let r = normal_reflectance(&s.bsdfs[0], Vec2::new(0.25, 0.75));
        assert!(close(r, [0.0; 4], 1e-6), "{r:?}");
    }
}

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
fn iridescence_factor_below_one_blends_bare_and_filmed_and_the_dielectric_warns() {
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
    assert_eq!(s.bsdfs[0].type_name(), "roughplastic");
    assert_eq!(s.bsdfs[1].type_name(), "blendbsdf");
    assert!(
        warnings
            .iter()
            .any(|w| w.contains("material 0") && w.contains("iridescence")),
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
fn bad_textures_are_errors_naming_the_xml_line_and_the_files() {
    let d = tempfile::tempdir().unwrap();
    let e = load(d.path(), &textured("nothere.png"), "").err().unwrap();
    for part in ["scene.xml:3", "m.gltf", "material 0", "nothere.png"] {
        assert!(e.contains(part), "{part} missing in {e}");
    }
    let e = load(d.path(), &textured("data:image/webp;base64,AAAAAAAA"), "")
        .err()
        .unwrap();
    for part in ["scene.xml:3", "m.gltf", "image 0", "decode"] {
        assert!(e.contains(part), "{part} missing in {e}");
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

/// A scene of the glTF file `json` (with `inner` in its shape) under `integrator`, seen from the
/// front, under a constant sky.
fn scene(dir: &Path, json: &str, integrator: &str, inner: &str) -> crate::Scene {
    std::fs::write(dir.join("m.gltf"), json).unwrap();
    let xml = format!(
        r#"<scene version="0.6.0">
        <integrator type="{integrator}"><integer name="maxDepth" value="3"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="40"/>
            <transform name="toWorld"><lookat origin="0.5, 0.5, 2" target="0.5, 0.5, 0" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="2"/></sampler>
            <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        </sensor>
        <shape type="gltf"><string name="filename" value="m.gltf"/>{inner}</shape>
        <emitter type="constant"><spectrum name="radiance" value="1"/></emitter>
        </scene>"#
    );
    let tree = plt_xml::load_str(&xml, &dir.join("scene.xml"), &Default::default()).unwrap();
    crate::Scene::build(&tree).unwrap()
}

#[test]
fn emissive_materials_are_area_emitters_of_their_radiance() {
    let d = tempfile::tempdir().unwrap();
    let emissive = gltf(
        &format!(
            r#"{GOLD},{{"emissiveFactor":[1,0.5,0.25],"extensions":{{"KHR_materials_emissive_strength":{{"emissiveStrength":2}}}}}}"#
        ),
        &[Some(0), Some(1)],
        r#","extensionsUsed":["KHR_materials_emissive_strength"]"#,
    );
    let s = scene(d.path(), &emissive, "path", "");
    // only the emissive material's shape (the second) emits
    assert!(s.emitters.area_light(0).is_none());
    let got = s.emitters.get(s.emitters.area_light(1).unwrap()).power();
    // the same radiance given in the XML, on a file without emission (both parts emit then)
    let plain = gltf(GOLD, &[Some(0)], "");
    let xml = r#"<emitter type="area"><rgb name="radiance" value="2, 1, 0.5"/></emitter>"#;
    let s = scene(d.path(), &plain, "path", xml);
    let want = s.emitters.get(s.emitters.area_light(0).unwrap()).power();
    assert!(
        want > 0.0 && (got - want).abs() <= 1e-6 * want,
        "{got} {want}"
    );
}
