//! Mesh loaders on small files written here, including broken ones: every error names the file.

use super::*;
use crate::shapes::serialized;
use crate::{Ray, TriangleMesh};
use glam::{Vec2, Vec3};
use std::path::PathBuf;

struct Dir {
    dir: tempfile::TempDir,
}

impl Dir {
    fn new() -> Self {
        Dir {
            dir: tempfile::tempdir().unwrap(),
        }
    }
    fn write(&self, name: &str, data: &[u8]) -> PathBuf {
        let p = self.dir.path().join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, data).unwrap();
        p
    }
    /// Loads `file` (relative to the XML file `scene.xml` in this directory).
    fn load(
        &self,
        ty: &str,
        file: &str,
        mut extra: Vec<(&str, Value)>,
    ) -> Result<ShapeGeometry, String> {
        extra.push(("filename", Value::String(file.into())));
        let o = shape_obj(ty, &self.dir.path().join("scene.xml"), extra);
        let r = load_shape(&o).map_err(|e| e.to_string());
        if r.is_ok() {
            assert!(o.props.unused().is_empty(), "{:?}", o.props.unused());
        }
        r
    }
}

fn mesh(s: ShapeGeometry) -> TriangleMesh {
    match s {
        ShapeGeometry::Mesh(m) => m,
        _ => panic!("not a mesh"),
    }
}

fn expect_err(r: Result<ShapeGeometry, String>, file: &str, what: &str) {
    let e = r.expect_err("a broken file must be an error");
    assert!(e.contains(file), "error does not name {file}: {e}");
    assert!(
        e.to_lowercase().contains(what),
        "error does not say {what}: {e}"
    );
}

const QUAD_OBJ: &str = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1.0\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n";

#[test]
fn obj_loads_relative_to_the_xml_with_flipped_texcoords() {
    let d = Dir::new();
    d.write("meshes/quad.obj", QUAD_OBJ.as_bytes());
    let m = mesh(d.load("obj", "meshes/quad.obj", vec![]).unwrap());
    assert_eq!(m.indices.len(), 2, "the quad is triangulated as a fan");
    let uvs = m.uvs.as_ref().unwrap();
    let i0 = m.positions.iter().position(|p| *p == Vec3::ZERO).unwrap();
    // Mitsuba 0.6's default flipTexCoords: v ← 1 − v.
    assert_eq!(uvs[i0], Vec2::new(0.0, 1.0));
    let m = mesh(
        d.load(
            "obj",
            "meshes/quad.obj",
            vec![("flipTexCoords", Value::Boolean(false))],
        )
        .unwrap(),
    );
    let i0 = m.positions.iter().position(|p| *p == Vec3::ZERO).unwrap();
    assert_eq!(m.uvs.as_ref().unwrap()[i0], Vec2::ZERO);
    assert!(m.normals.unwrap().iter().all(|n| *n == Vec3::Z));
    let f = mesh(
        d.load(
            "obj",
            "meshes/quad.obj",
            vec![("faceNormals", Value::Boolean(true))],
        )
        .unwrap(),
    );
    assert!(f.normals.is_none());
    // toWorld and flipNormals through the intersector.
    let s = d
        .load(
            "obj",
            "meshes/quad.obj",
            vec![
                (
                    "toWorld",
                    tf(DMat4::from_translation(DVec3::new(0.0, 0.0, 2.0))),
                ),
                ("flipNormals", Value::Boolean(true)),
            ],
        )
        .unwrap();
    let h = Geometry::build(vec![s])
        .intersect(&Ray::new(Vec3::new(0.5, 0.5, 5.0), -Vec3::Z))
        .unwrap();
    assert!((h.t - 3.0).abs() < 1e-5 && h.ng == -Vec3::Z && h.ns == -Vec3::Z);
}

#[test]
fn obj_without_normals_gets_smooth_ones_and_broken_files_are_errors() {
    let d = Dir::new();
    // A tent: two faces meeting at 90°; the shared ridge vertices get the averaged normal.
    d.write(
        "tent.obj",
        b"v -1 0 0\nv 0 1 -1\nv 0 1 1\nv 1 0 0\nf 1 3 2\nf 2 3 4\n",
    );
    let m = mesh(d.load("obj", "tent.obj", vec![]).unwrap());
    let ridge = m
        .positions
        .iter()
        .position(|p| *p == Vec3::new(0.0, 1.0, 1.0))
        .unwrap();
    assert!((m.normals.as_ref().unwrap()[ridge] - Vec3::Y).length() < 1e-6);
    let m = mesh(
        d.load(
            "obj",
            "tent.obj",
            vec![("maxSmoothAngle", Value::Float(30.0))],
        )
        .unwrap(),
    );
    assert_eq!(m.positions.len(), 6, "the 90° ridge is split");

    expect_err(
        d.load("obj", "missing.obj", vec![]),
        "missing.obj",
        "cannot read",
    );
    d.write("badidx.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    expect_err(
        d.load("obj", "badidx.obj", vec![]),
        "badidx.obj",
        "invalid obj",
    );
    d.write("nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_err(d.load("obj", "nan.obj", vec![]), "nan.obj", "non-finite");
    d.write(
        "trunc.obj",
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 \xff\xfe",
    );
    expect_err(
        d.load("obj", "trunc.obj", vec![]),
        "trunc.obj",
        "invalid obj",
    );
}

fn ply_header(format: &str, nv: usize, nf: usize, with_normals: bool) -> String {
    let mut h = format!("ply\nformat {format} 1.0\nelement vertex {nv}\nproperty float x\nproperty float y\nproperty float z\n");
    if with_normals {
        h += "property float nx\nproperty float ny\nproperty float nz\n";
    }
    h += &format!("property float u\nproperty float v\nelement face {nf}\nproperty list uchar int vertex_indices\nend_header\n");
    h
}

fn ply_binary(big: bool, idx: [i32; 4], x1: f32) -> Vec<u8> {
    let fmt = if big {
        "binary_big_endian"
    } else {
        "binary_little_endian"
    };
    let mut b = ply_header(fmt, 4, 1, false).into_bytes();
    let verts = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [x1, 0.0, 0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0, 1.0, 1.0],
        [0.0, 1.0, 0.0, 0.0, 1.0],
    ];
    for v in verts {
        for f in v {
            b.extend_from_slice(&if big {
                f32::to_be_bytes(f)
            } else {
                f32::to_le_bytes(f)
            });
        }
    }
    b.push(4);
    for i in idx {
        b.extend_from_slice(&if big {
            i.to_be_bytes()
        } else {
            i.to_le_bytes()
        });
    }
    b
}

#[test]
fn ply_ascii_and_binary_of_both_endiannesses() {
    let d = Dir::new();
    let ascii = ply_header("ascii", 3, 1, true)
        + "0 0 0 0 0 1 0 0\n2 0 0 0 0 1 1 0\n0 2 0 0 0 1 0 1\n3 0 1 2\n";
    d.write("tri.ply", ascii.as_bytes());
    let m = mesh(d.load("ply", "tri.ply", vec![]).unwrap());
    assert_eq!(m.indices, vec![[0, 1, 2]]);
    assert_eq!(m.uvs.as_ref().unwrap()[1], Vec2::new(1.0, 0.0));
    assert_eq!(m.normals.as_ref().unwrap()[2], Vec3::Z);
    for big in [false, true] {
        d.write("quad.ply", &ply_binary(big, [0, 1, 2, 3], 1.0));
        let m = mesh(d.load("ply", "quad.ply", vec![]).unwrap());
        assert_eq!(m.indices.len(), 2);
        assert_eq!(m.positions[2], Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(m.uvs.as_ref().unwrap()[3], Vec2::new(0.0, 1.0));
    }
    // Broken: truncated payload, bad index, NaN vertex, missing file.
    let full = ply_binary(false, [0, 1, 2, 3], 1.0);
    d.write("trunc.ply", &full[..full.len() - 6]);
    expect_err(d.load("ply", "trunc.ply", vec![]), "trunc.ply", "ply");
    d.write("badidx.ply", &ply_binary(true, [0, 1, 2, 7], 1.0));
    expect_err(
        d.load("ply", "badidx.ply", vec![]),
        "badidx.ply",
        "vertex 7",
    );
    d.write("nan.ply", &ply_binary(false, [0, 1, 2, 3], f32::NAN));
    expect_err(d.load("ply", "nan.ply", vec![]), "nan.ply", "non-finite");
    expect_err(d.load("ply", "nope.ply", vec![]), "nope.ply", "cannot read");
}

type SerMesh = serialized::SerializedMesh;

fn ser_meshes() -> Vec<SerMesh> {
    let tri = (
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        Some(vec![[0.0, 0.0, 1.0]; 3]),
        Some(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]),
        vec![[0, 1, 2]],
    );
    let quad = (
        vec![
            [0.0, 0.0, 5.0],
            [2.0, 0.0, 5.0],
            [2.0, 2.0, 5.0],
            [0.0, 2.0, 5.0],
        ],
        None,
        None,
        vec![[0, 1, 2], [0, 2, 3]],
    );
    vec![tri, quad]
}

#[test]
fn serialized_versions_precisions_and_shape_index() {
    let d = Dir::new();
    for version in [3u16, 4] {
        for double in [false, true] {
            let name = format!("m{version}{double}.serialized");
            d.write(&name, &serialized::write(&ser_meshes(), version, double));
            let a = mesh(d.load("serialized", &name, vec![]).unwrap());
            assert_eq!(a.positions, vec![Vec3::ZERO, Vec3::X, Vec3::Y]);
            assert_eq!(a.uvs.as_ref().unwrap()[1], Vec2::X);
            assert_eq!(a.normals.as_ref().unwrap()[0], Vec3::Z);
            let b = mesh(
                d.load("serialized", &name, vec![("shapeIndex", Value::Integer(1))])
                    .unwrap(),
            );
            assert_eq!(b.indices.len(), 2);
            assert_eq!(b.positions[2], Vec3::new(2.0, 2.0, 5.0));
            assert!(b.normals.is_some(), "missing normals are generated");
            expect_err(
                d.load("serialized", &name, vec![("shapeIndex", Value::Integer(2))]),
                &name,
                "out of range",
            );
        }
    }
    // A mirroring toWorld reverses the winding (Mitsuba's serialized loader).
    let name = "m4falsefalse.serialized";
    d.write(name, &serialized::write(&ser_meshes(), 4, false));
    let m = mesh(
        d.load(
            "serialized",
            name,
            vec![
                ("shapeIndex", Value::Integer(1)),
                ("toWorld", tf(DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0)))),
            ],
        )
        .unwrap(),
    );
    let [p0, p1, p2] = m.vertices(0);
    assert!(
        (p1 - p0).cross(p2 - p0).z > 0.0,
        "winding kept facing +z after the mirror"
    );
}

#[test]
fn serialized_broken_files_are_errors_naming_the_file() {
    let d = Dir::new();
    let good = serialized::write(&ser_meshes(), 4, false);
    d.write("trunc.serialized", &good[..good.len() / 3]);
    expect_err(
        d.load("serialized", "trunc.serialized", vec![]),
        "trunc.serialized",
        "truncated",
    );
    let mut bad_header = good.clone();
    bad_header[0] = 0x00;
    d.write("hdr.serialized", &bad_header);
    expect_err(
        d.load("serialized", "hdr.serialized", vec![]),
        "hdr.serialized",
        "header",
    );
    let mut m = ser_meshes();
    m[0].3[0][2] = 3;
    d.write("idx.serialized", &serialized::write(&m, 3, true));
    expect_err(
        d.load("serialized", "idx.serialized", vec![]),
        "idx.serialized",
        "vertex 3",
    );
    let mut m = ser_meshes();
    m[0].0[1][1] = f32::INFINITY;
    d.write("inf.serialized", &serialized::write(&m, 4, false));
    expect_err(
        d.load("serialized", "inf.serialized", vec![]),
        "inf.serialized",
        "non-finite",
    );
    expect_err(
        d.load("serialized", "none.serialized", vec![]),
        "none.serialized",
        "cannot read",
    );
    d.write("empty.serialized", b"");
    expect_err(
        d.load("serialized", "empty.serialized", vec![]),
        "empty.serialized",
        "short",
    );
}

#[test]
fn gltf_with_embedded_buffer_and_node_transform() {
    // One triangle, positions as a base64 data URI, the node translated by +2 z.
    let mut bin = Vec::new();
    for f in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bin.extend_from_slice(&f.to_le_bytes());
    }
    let b64 = base64_encode(&bin);
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
        "nodes":[{{"mesh":0,"translation":[0,0,2]}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}}],
        "buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{b64}"}}]}}"#
    );
    let d = Dir::new();
    d.write("t.gltf", json.as_bytes());
    let m = mesh(d.load("gltf", "t.gltf", vec![]).unwrap());
    assert_eq!(
        m.positions,
        vec![
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::new(1.0, 0.0, 2.0),
            Vec3::new(0.0, 1.0, 2.0)
        ]
    );
    d.write("broken.gltf", &json.as_bytes()[..json.len() / 2]);
    expect_err(d.load("gltf", "broken.gltf", vec![]), "broken.gltf", "gltf");
}

fn base64_encode(data: &[u8]) -> String {
    const T: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

#[test]
fn unknown_type_and_missing_filename_are_errors_with_location() {
    let e = load_shape(&obj_at("hair", vec![])).unwrap_err().to_string();
    assert!(e.contains("scene.xml:1") && e.contains("hair"), "{e}");
    let e = load_shape(&obj_at("obj", vec![])).unwrap_err().to_string();
    assert!(e.contains("filename"), "{e}");
}

#[test]
fn ply_vertex_colours_are_read_decoded_and_interpolated() {
    let d = Dir::new();
    let ply = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n3 0 1 2\n";
    d.write("c.ply", ply);
    let m = mesh(d.load("ply", "c.ply", vec![]).unwrap());
    let cs = m.colors.as_ref().expect("colours read");
    assert_eq!(cs[0], [1.0, 0.0, 0.0]);
    assert_eq!(cs[2], [0.0, 0.0, 1.0]);
    let g = crate::Geometry::build(vec![ShapeGeometry::Mesh(m)]);
    // at the centroid every vertex weighs 1/3
    let c = g.vertex_color(
        0,
        0,
        Vec3::new(1.0 / 3.0, 1.0 / 3.0, 0.0),
        crate::NO_INSTANCE,
    );
    for v in c {
        assert!((v - 1.0 / 3.0).abs() < 1e-5, "{c:?}");
    }
    // 8-bit 128 is sRGB-encoded by default (≈ 0.2158 linear), linear with srgb = false
    let half = b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0 128 128 128\n1 0 0 128 128 128\n0 1 0 128 128 128\n3 0 1 2\n";
    d.write("h.ply", half);
    let srgb = mesh(d.load("ply", "h.ply", vec![]).unwrap());
    assert!((srgb.colors.unwrap()[0][0] - 0.2158).abs() < 1e-3);
    let lin = mesh(
        d.load("ply", "h.ply", vec![("srgb", Value::Boolean(false))])
            .unwrap(),
    );
    assert!((lin.colors.unwrap()[0][0] - 128.0 / 255.0).abs() < 1e-6);
}

/// Serialized meshes with colour data (flag 0x8) feed `vertexcolors` like PLY colours: the
/// colours are read (linear, as Mitsuba's TriMesh stores them) in single and double precision,
/// and interpolate barycentrically; the mesh after them is still found by shapeIndex.
#[test]
fn serialized_vertex_colours_are_read_and_interpolated() {
    let d = Dir::new();
    let colors = vec![
        Some(vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.5]]),
        None,
    ];
    for double in [false, true] {
        let name = format!("c{double}.serialized");
        d.write(
            &name,
            &serialized::write_with_colors(&ser_meshes(), &colors, 4, double),
        );
        let m = mesh(d.load("serialized", &name, vec![]).unwrap());
        assert_eq!(m.colors.as_ref().expect("colours read")[2], [0.0, 0.0, 0.5]);
        let g = crate::Geometry::build(vec![ShapeGeometry::Mesh(m)]);
        let c = g.vertex_color(0, 0, Vec3::new(0.5, 0.25, 0.0), crate::NO_INSTANCE);
        let expect = [0.25, 0.5, 0.125];
        for (v, e) in c.iter().zip(expect) {
            assert!((v - e).abs() < 1e-5, "{c:?}");
        }
        let b = mesh(
            d.load("serialized", &name, vec![("shapeIndex", Value::Integer(1))])
                .unwrap(),
        );
        assert!(b.colors.is_none() && b.indices.len() == 2);
    }
}
