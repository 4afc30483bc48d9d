//! glTF materials through the scene's shapes: one shape per material with the mapped BSDF, the
//! XML's `<bsdf>` overriding them, textures (files and data URIs) read at the right texel, emission,
//! and located errors for bad textures (`KHR_materials_iridescence`: [`super::gltf_film_tests`]).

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
pub(crate) fn gltf(materials: &str, prims: &[Option<usize>], extra: &str) -> String {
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
pub(crate) fn load(
    dir: &Path,
    json: &str,
    inner: &str,
) -> Result<(SceneShapes, Vec<String>), String> {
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

pub(crate) fn shapes(json: &str) -> SceneShapes {
    load(tempfile::tempdir().unwrap().path(), json, "")
        .unwrap()
        .0
}

/// A `<bsdf>` written in XML, built.
pub(crate) fn xml_bsdf(xml: &str) -> Bsdf {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, Path::new("x.xml"), &Default::default()).unwrap();
    build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap()
}

pub(crate) fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::from_parts([430.0, 510.0, 590.0, 670.0], [1.0; 4])
}

/// Reflectance at normal incidence of a BSDF with a specular reflection at `uv`.
pub(crate) fn normal_reflectance(b: &Bsdf, uv: Vec2) -> SampledSpectrum<4> {
    let w = wl();
    let ctx = BsdfContext::new(uv, &w);
    let s = b
        .sample(Vec3::Z, 0.5, Vec2::splat(0.5), &ctx)
        .expect("a reflection");
    assert!(s.delta && (s.wo - Vec3::Z).length() < 1e-6);
    s.f * s.wo.z / s.pdf
}

/// The albedo spectrum of linear RGB `c` at [`wl`].
pub(crate) fn albedo(c: [f32; 3]) -> [f32; 4] {
    let s = rgb_upsampler().albedo(c);
    let w = wl();
    std::array::from_fn(|i| s.eval(w.lambda(i)))
}

pub(crate) fn close(a: SampledSpectrum<4>, b: [f32; 4], tol: f32) -> bool {
    (0..4).all(|i| (a[i] - b[i]).abs() <= tol)
}

pub(crate) const GOLD: &str = r#"{"pbrMetallicRoughness":{"baseColorFactor":[0.9,0.6,0.2,1],"metallicFactor":1,"roughnessFactor":0}}"#;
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
pub(crate) fn png(dir: &Path, name: &str, tr: [f32; 3]) -> Vec<u8> {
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

/// A scene of the glTF file `json` (with `inner` in its shape) under `integrator`, seen from the
/// front, under a constant sky.
pub(crate) fn scene(dir: &Path, json: &str, integrator: &str, inner: &str) -> crate::Scene {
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

#[test]
fn a_gltf_shape_in_a_shapegroup_gives_the_group_all_its_parts_without_their_emission() {
    let d = tempfile::tempdir().unwrap();
    let json = gltf(
        &format!(r#"{GOLD},{{"emissiveFactor":[1,1,1]}}"#),
        &[Some(0), Some(1)],
        "",
    );
    std::fs::write(d.path().join("m.gltf"), json).unwrap();
    let xml = r#"<scene version="0.6.0">
        <shape type="shapegroup" id="g"><shape type="gltf"><string name="filename" value="m.gltf"/></shape></shape>
        <shape type="instance"><ref id="g"/></shape></scene>"#;
    let tree = plt_xml::load_str(xml, &d.path().join("scene.xml"), &Default::default()).unwrap();
    let mut cache = BuildCache::new();
    let s = SceneShapes::load(&tree.root.props.objects(ObjectKind::Shape), &mut cache).unwrap();
    assert_eq!(s.groups, [vec![0, 1]]);
    assert_eq!(s.instances.len(), 1);
    // shapes inside a group may not emit (Mitsuba 0.6): the emission is dropped, with a warning
    assert!(s
        .objects
        .iter()
        .all(|o| o.props.objects(ObjectKind::Emitter).is_empty()));
    let w = cache.take_warnings();
    assert!(
        w.iter()
            .any(|w| w.contains("material 1") && w.contains("shapegroup")),
        "{w:?}"
    );
}
