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
//! Binary files of the usual layout are decoded directly ([`super::ply_binary`]), 20× faster.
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

use super::ply_binary::{Column, Decoded};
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

/// Parses PLY bytes into an object-space mesh: binary files of the common layout directly
/// ([`super::ply_binary`]), everything else with `ply-rs-bw`; both into columns that
/// [`interpret`] turns into the mesh.
pub fn parse(bytes: &[u8]) -> std::result::Result<RawMesh, String> {
    match super::ply_binary::decode(bytes) {
        Some(d) => interpret(d),
        None => interpret(parse_general(bytes)?),
    }
}

/// Any PLY file, with `ply-rs-bw`, into the columns of [`super::ply_binary::Decoded`]. A vertex
/// property that is not a scalar gets no column (as a missing one).
pub(crate) fn parse_general(bytes: &[u8]) -> std::result::Result<Decoded, String> {
    let parser = Parser::<DefaultElement>::new();
    let ply = parser
        .read_ply(&mut std::io::Cursor::new(bytes))
        .map_err(|e| format!("invalid PLY file: {e}"))?;
    let verts = ply
        .payload
        .get("vertex")
        .ok_or("the PLY file has no \"vertex\" element")?;
    let mut columns = Vec::new();
    if let Some(first) = verts.first() {
        for (name, p) in first.iter() {
            let values: Option<Vec<f64>> =
                verts.iter().map(|v| v.get(name).and_then(scalar)).collect();
            if let Some(values) = values {
                let is_uchar = matches!(p, Property::UChar(_));
                columns.push(Column {
                    name: name.clone(),
                    is_uchar,
                    values,
                });
            }
        }
    }
    let faces = ply.payload.get("face").map(|f| f.as_slice()).unwrap_or(&[]);
    let mut face_counts = Vec::with_capacity(faces.len());
    let mut face_indices = Vec::with_capacity(3 * faces.len());
    for (fi, f) in faces.iter().enumerate() {
        let idx = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(list)
            .ok_or_else(|| format!("face {fi} has no integer list \"vertex_indices\""))?;
        face_counts.push(idx.len() as u32);
        face_indices.extend(idx);
    }
    Ok(Decoded {
        vertex_count: verts.len(),
        columns,
        face_counts,
        face_indices,
    })
}

/// The mesh from decoded PLY columns: positions, optional normals, texture coordinates and
/// colours by their usual property names, faces triangulated as fans.
pub(crate) fn interpret(d: Decoded) -> std::result::Result<RawMesh, String> {
    let col = |k: &str| d.columns.iter().find(|c| c.name == k);
    let col3 = |k: [&str; 3]| Some([col(k[0])?, col(k[1])?, col(k[2])?]);
    let n = d.vertex_count;
    let mut raw = RawMesh::default();
    if n > 0 {
        let [x, y, z] = col3(["x", "y", "z"]).ok_or("vertex 0 lacks numeric x, y, z")?;
        raw.positions = (0..n)
            .map(|i| DVec3::new(x.values[i], y.values[i], z.values[i]))
            .collect();
        if col("nx").is_some() {
            let [a, b, c] = col3(["nx", "ny", "nz"]).ok_or("some vertices lack nx, ny, nz")?;
            raw.normals = Some(
                (0..n)
                    .map(|i| DVec3::new(a.values[i], b.values[i], c.values[i]))
                    .collect(),
            );
        }
        for (ku, kv) in [
            ("u", "v"),
            ("s", "t"),
            ("texture_u", "texture_v"),
            ("texture_s", "texture_t"),
        ] {
            if let (Some(u), Some(v)) = (col(ku), col(kv)) {
                raw.uvs = Some(
                    (0..n)
                        .map(|i| Vec2::new(u.values[i] as f32, v.values[i] as f32))
                        .collect(),
                );
                break;
            }
        }
        if let Some(k) = ["red", "r", "diffuse_red"]
            .iter()
            .position(|k| col(k).is_some())
        {
            let keys = [
                ["red", "green", "blue"],
                ["r", "g", "b"],
                ["diffuse_red", "diffuse_green", "diffuse_blue"],
            ][k];
            let cs = col3(keys).ok_or("some vertices lack red, green, blue")?;
            // 8-bit colours are 0..255 (Mitsuba 0.6 divides by 255)
            let scale = cs.map(|c| if c.is_uchar { 255.0 } else { 1.0 });
            raw.colors = Some(
                (0..n)
                    .map(|i| std::array::from_fn(|ci| (cs[ci].values[i] / scale[ci]) as f32))
                    .collect(),
            );
        }
    }
    let nv = raw.positions.len() as i64;
    let mut at = 0;
    for (fi, &k) in d.face_counts.iter().enumerate() {
        let idx = &d.face_indices[at..at + k as usize];
        at += k as usize;
        if idx.len() < 3 {
            return Err(format!("face {fi} has {} vertices", idx.len()));
        }
        if let Some(&bad) = idx.iter().find(|&&i| i < 0 || i >= nv) {
            return Err(format!(
                "face {fi} references vertex {bad}, but there are only {nv} vertices"
            ));
        }
        for k in 1..idx.len() - 1 {
            raw.indices
                .push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
        }
    }
    Ok(raw)
}
