//! glTF files split by material (`load_parts`): the meshes of each material, the materials' values
//! with the spec's defaults, `KHR_materials_iridescence`, and where the images are (a `.glb`'s
//! buffer view, a file beside the glTF file).

use super::*;
use crate::shapes::gltf::{load_parts, GltfParts};
use crate::shapes::gltf_material::{GltfImage, GltfTexture};

/// A `.glb`: two triangles (material 1, then material 0) and one without a material, and a
/// 4-byte "image" in the binary chunk after the geometry (`image_view` names its buffer view).
fn glb(materials: &str, extra: &str) -> Vec<u8> {
    let mut bin = Vec::new();
    for f in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&f.to_le_bytes());
    }
    bin.extend_from_slice(b"IMG!");
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"material":1}},{{"attributes":{{"POSITION":0}},"material":0}},{{"attributes":{{"POSITION":0}}}},{{"attributes":{{"POSITION":0}},"material":1}}]}}],
        "materials":[{materials}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":4}}],
        "buffers":[{{"byteLength":40}}]{extra}}}"#
    );
    let mut j = json.into_bytes();
    while j.len() % 4 != 0 {
        j.push(b' ');
    }
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

fn parts(data: &[u8]) -> Result<GltfParts, String> {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(d.path().join("m.glb"), data).unwrap();
    let o = shape_obj(
        "gltf",
        &d.path().join("scene.xml"),
        vec![("filename", Value::String("m.glb".into()))],
    );
    load_parts(&o).map_err(|e| e.to_string())
}

#[test]
fn one_mesh_per_material_in_material_order_then_the_unassigned() {
    let p = parts(&glb("{},{}", "")).unwrap();
    let got: Vec<(usize, Option<usize>)> = p
        .meshes
        .iter()
        .map(|(m, i)| (m.num_triangles(), *i))
        .collect();
    assert_eq!(got, [(1, Some(0)), (2, Some(1)), (1, None)]);
    assert!(p.warnings.is_empty(), "{:?}", p.warnings);
}

#[test]
fn material_values_and_the_specs_defaults() {
    let p = parts(&glb(
        r#"{"name":"gold","doubleSided":true,"emissiveFactor":[1,0.5,0],
            "extensions":{"KHR_materials_emissive_strength":{"emissiveStrength":4}},
            "pbrMetallicRoughness":{"baseColorFactor":[0.9,0.6,0.2,0.5],"metallicFactor":0.25,"roughnessFactor":0.75,
            "baseColorTexture":{"index":0},"metallicRoughnessTexture":{"index":1,"texCoord":1}}},
           {"extensions":{"KHR_materials_iridescence":{"iridescenceFactor":1}}},
           {"pbrMetallicRoughness":{"baseColorFactor":[2,-1,0.5,1],"roughnessFactor":1.5}}"#,
        r#","extensionsUsed":["KHR_materials_iridescence","KHR_materials_emissive_strength","KHR_materials_sheen"],
            "samplers":[{"wrapS":33071,"wrapT":33648}],"textures":[{"source":0,"sampler":0},{"source":1}],
            "images":[{"bufferView":1,"mimeType":"image/png"},{"uri":"sub%20dir/mr.png"}]"#,
    ))
    .unwrap();
    let (a, b) = (&p.materials[0], &p.materials[1]);
    assert_eq!(a.name, "material 0 (\"gold\")");
    assert_eq!(a.base_color, [0.9, 0.6, 0.2, 0.5]);
    assert_eq!(
        (a.metallic, a.roughness, a.double_sided),
        (0.25, 0.75, true)
    );
    assert_eq!(a.emissive, [4.0, 2.0, 0.0]);
    assert_eq!(
        a.base_color_texture,
        Some(GltfTexture {
            image: 0,
            wrap: ["clamp", "mirror"],
            tex_coord: 0
        })
    );
    assert_eq!(
        a.metallic_roughness_texture,
        Some(GltfTexture {
            image: 1,
            wrap: ["repeat", "repeat"],
            tex_coord: 1
        })
    );
    assert!(a.iridescence.is_none());
    // glTF's defaults: white, fully metallic and rough, one-sided; the extension's: 1.3, 100–400 nm
    assert_eq!(b.base_color, [1.0; 4]);
    assert_eq!((b.metallic, b.roughness, b.double_sided), (1.0, 1.0, false));
    let ir = b.iridescence.as_ref().unwrap();
    assert_eq!(
        (ir.factor, ir.ior, ir.thickness_min_nm, ir.thickness_max_nm),
        (1.0, 1.3, 100.0, 400.0)
    );
    assert!(ir.texture.is_none() && ir.thickness_texture.is_none());
    // factors outside the spec's [0, 1] are clamped into it
    assert_eq!(p.materials[2].base_color, [1.0, 0.0, 0.5, 1.0]);
    assert_eq!(p.materials[2].roughness, 1.0);
    // the .glb's buffer view holds the embedded image; a URI is a file beside the glTF file
    match &p.images[0] {
        GltfImage::Embedded { bytes, what } => {
            assert_eq!(&bytes[..], b"IMG!");
            assert!(
                what.contains("image 0") && what.contains("image/png"),
                "{what}"
            );
        }
        other => panic!("{other:?}"),
    }
    match &p.images[1] {
        GltfImage::File(f) => assert!(f.ends_with("sub dir/mr.png"), "{f:?}"),
        other => panic!("{other:?}"),
    }
    // one warning naming the ignored extension only
    assert_eq!(p.warnings.len(), 1, "{:?}", p.warnings);
    assert!(p.warnings[0].contains("KHR_materials_sheen") && p.warnings[0].contains("m.glb"));
    assert!(!p.warnings[0].contains("iridescence"));
}

#[test]
fn bad_iridescence_values_are_errors_naming_the_file_and_material() {
    for (ext, what) in [
        (
            r#"{"iridescenceThicknessTexture":{"index":7}}"#,
            "no texture",
        ),
        (r#"{"iridescenceIor":0.5}"#, "iridescenceIor"),
        (r#"{"iridescenceFactor":"x"}"#, "iridescenceFactor"),
    ] {
        let m = format!(r#"{{}},{{"extensions":{{"KHR_materials_iridescence":{ext}}}}}"#);
        let e = parts(&glb(&m, "")).unwrap_err();
        for part in ["scene.xml:2", "m.glb", "material 1", what] {
            assert!(e.contains(part), "{part} missing in {e}");
        }
    }
}
