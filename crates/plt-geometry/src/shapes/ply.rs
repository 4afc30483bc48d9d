//! `ply`: a Stanford PLY mesh, ASCII or binary of either endianness (read with `ply-rs-bw`).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | — | path, relative to the XML file that names it |
//! | `toWorld` | transform | identity | object-to-world transform |
//! | `faceNormals` | boolean | false | flat shading |
//! | `flipNormals` | boolean | false | reverse the normals |
//! | `maxSmoothAngle` | float | — | regenerate normals, splitting creases sharper than this (degrees) |
//! | `srgb` | boolean | true | vertex colours (`red green blue`, 8-bit /255 or float) are sRGB-encoded; false: linear |
//!
//! Vertex properties `x y z`, optional `nx ny nz` and texture coordinates named `u v`, `s t`,
//! `texture_u texture_v` or `texture_s texture_t`; faces from the list `vertex_indices` (or
//! `vertex_index`), polygons triangulated as fans.
//!
//! ```xml
//! <shape type="ply">
//!     <string name="filename" value="dragon.ply"/>
//! </shape>
//! ```

use crate::mesh::RawMesh;
use crate::shape::{file_error, mesh_options, read_file, resolve_filename, ShapeGeometry};
use glam::{DVec3, Vec2};
use plt_xml::{Object, Result};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};

/// The sRGB transfer function, decoded.
fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

fn list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&x| x as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&x| x as i64).collect(),
        _ => return None,
    })
}

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let (path, loc) = resolve_filename(obj)?;
    let opts = mesh_options(obj, false)?;
    let bytes = read_file(&loc, &path)?;
    let mut raw = parse(&bytes).map_err(|e| file_error(&loc, &path, e))?;
    // Mitsuba 0.6: vertex colours are sRGB-encoded unless `srgb` is false
    if obj.props.bool("srgb", true)? {
        if let Some(cs) = &mut raw.colors {
            for c in cs.iter_mut() {
                *c = c.map(srgb_to_linear);
            }
        }
    }
    let name = path.display().to_string();
    raw.finish(&name, &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| file_error(&loc, &path, e))
}

/// Parses PLY bytes into an object-space mesh.
pub fn parse(bytes: &[u8]) -> std::result::Result<RawMesh, String> {
    let parser = Parser::<DefaultElement>::new();
    let ply = parser
        .read_ply(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("invalid PLY file: {e}"))?;
    let verts = ply
        .payload
        .get("vertex")
        .ok_or("the PLY file has no \"vertex\" element")?;
    let get3 = |e: &DefaultElement, k: [&str; 3]| -> Option<DVec3> {
        Some(DVec3::new(
            scalar(e.get(k[0])?)?,
            scalar(e.get(k[1])?)?,
            scalar(e.get(k[2])?)?,
        ))
    };
    let mut raw = RawMesh::default();
    for (i, v) in verts.iter().enumerate() {
        raw.positions.push(
            get3(v, ["x", "y", "z"]).ok_or_else(|| format!("vertex {i} lacks numeric x, y, z"))?,
        );
    }
    if verts.first().is_some_and(|v| v.contains_key("nx")) {
        let ns: Option<Vec<DVec3>> = verts.iter().map(|v| get3(v, ["nx", "ny", "nz"])).collect();
        raw.normals = Some(ns.ok_or("some vertices lack nx, ny, nz")?);
    }
    for (ku, kv) in [
        ("u", "v"),
        ("s", "t"),
        ("texture_u", "texture_v"),
        ("texture_s", "texture_t"),
    ] {
        if verts
            .first()
            .is_some_and(|v| v.contains_key(ku) && v.contains_key(kv))
        {
            let uvs: Option<Vec<Vec2>> = verts
                .iter()
                .map(|v| {
                    Some(Vec2::new(
                        scalar(v.get(ku)?)? as f32,
                        scalar(v.get(kv)?)? as f32,
                    ))
                })
                .collect();
            raw.uvs = Some(uvs.ok_or("some vertices lack texture coordinates")?);
            break;
        }
    }
    if let Some(first) = verts.first() {
        if let Some(k) = ["red", "r", "diffuse_red"]
            .iter()
            .position(|k| first.contains_key(*k))
        {
            let keys = [
                ["red", "green", "blue"],
                ["r", "g", "b"],
                ["diffuse_red", "diffuse_green", "diffuse_blue"],
            ][k];
            let colors: Option<Vec<[f32; 3]>> = verts
                .iter()
                .map(|v| {
                    let mut c = [0.0f32; 3];
                    for (ci, key) in keys.iter().enumerate() {
                        let p = v.get(*key)?;
                        // 8-bit colours are 0..255 (Mitsuba 0.6 divides by 255)
                        let s = if matches!(p, Property::UChar(_)) {
                            255.0
                        } else {
                            1.0
                        };
                        c[ci] = (scalar(p)? / s) as f32;
                    }
                    Some(c)
                })
                .collect();
            raw.colors = Some(colors.ok_or("some vertices lack red, green, blue")?);
        }
    }
    let faces = ply.payload.get("face").map(|f| f.as_slice()).unwrap_or(&[]);
    let n = raw.positions.len() as i64;
    for (fi, f) in faces.iter().enumerate() {
        let idx = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .ok_or_else(|| format!("face {fi} has no integer list \"vertex_indices\""))?;
        if idx.len() < 3 {
            return Err(format!("face {fi} has {} vertices", idx.len()));
        }
        if let Some(&bad) = idx.iter().find(|&&i| i < 0 || i >= n) {
            return Err(format!(
                "face {fi} references vertex {bad}, but there are only {n} vertices"
            ));
        }
        for k in 1..idx.len() - 1 {
            raw.indices
                .push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
        }
    }
    Ok(raw)
}
