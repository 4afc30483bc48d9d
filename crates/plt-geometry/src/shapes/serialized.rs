//! `serialized`: Mitsuba's compressed binary mesh format (versions 3 and 4).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | — | path, relative to the XML file that names it |
//! | `shapeIndex` | integer | 0 | which mesh of a multi-mesh file |
//! | `toWorld` | transform | identity | object-to-world transform (a mirroring one reverses the winding) |
//! | `faceNormals` | boolean | false | flat shading (the file's flag 0x0010 is overridden, as in Mitsuba) |
//! | `flipNormals` | boolean | false | reverse the normals |
//! | `maxSmoothAngle` | float | — | regenerate normals, splitting creases sharper than this (degrees) |
//!
//! Vertex colours (flag 0x8) are read as linear RGB, as Mitsuba's `TriMesh` stores them, and feed
//! the `vertexcolors` texture.
//!
//! Format (little endian; Mitsuba 0.6 `serialized.cpp` and `TriMesh::loadCompressed`): per mesh, an
//! uncompressed `u16 0x041C`, `u16 version`, then one zlib stream: `u32 flags` (0x1 normals, 0x2
//! uvs, 0x8 colours, 0x10 face normals, 0x1000 single, 0x2000 double precision), in version 4 a
//! NUL-terminated name, `u64` vertex and triangle counts, positions, [normals], [uvs], [colours],
//! `u32` triangle indices. The file ends with the mesh offsets (`u64` in v4, `u32` in v3) and a `u32`
//! mesh count.
//!
//! ```xml
//! <shape type="serialized">
//!     <string name="filename" value="scene.serialized"/>
//!     <integer name="shapeIndex" value="2"/>
//! </shape>
//! ```

use crate::mesh::RawMesh;
use crate::shape::{file_error, mesh_options, read_file, resolve_filename, ShapeGeometry};
use flate2::read::ZlibDecoder;
use glam::{DVec3, Vec2};
use plt_xml::{Object, Result};
use std::io::Read;

pub const HEADER: u16 = 0x041C;
pub const FLAG_NORMALS: u32 = 0x0001;
pub const FLAG_TEXCOORDS: u32 = 0x0002;
pub const FLAG_COLORS: u32 = 0x0008;
pub const FLAG_FACE_NORMALS: u32 = 0x0010;
pub const FLAG_SINGLE: u32 = 0x1000;
pub const FLAG_DOUBLE: u32 = 0x2000;

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let (path, loc) = resolve_filename(obj)?;
    let shape_index = obj.props.int("shapeIndex", 0)?;
    let opts = mesh_options(obj, true)?;
    let bytes = read_file(&loc, &path)?;
    if shape_index < 0 {
        return Err(file_error(
            &loc,
            &path,
            format!("shapeIndex must be ≥ 0, got {shape_index}"),
        ));
    }
    // Mitsuba 0.6 reads the file's face-normal flag, then overrides it with the `faceNormals`
    // parameter (default false); so do we.
    let (raw, _file_face_normals) =
        parse(&bytes, shape_index as usize).map_err(|e| file_error(&loc, &path, e))?;
    let name = format!("{}@{shape_index}", path.display());
    raw.finish(&name, &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| file_error(&loc, &path, e))
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(at..at + 2)?.try_into().ok()?))
}
fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}
fn u64_at(b: &[u8], at: usize) -> Option<u64> {
    Some(u64::from_le_bytes(b.get(at..at + 8)?.try_into().ok()?))
}

fn header(b: &[u8], at: usize) -> std::result::Result<u16, String> {
    let fmt = u16_at(b, at).ok_or("the file is too short for a header")?;
    if fmt == 0x1C04 {
        return Err(
            "geometry file from an old version of Mitsuba (byte-swapped header); re-export it"
                .into(),
        );
    }
    if fmt != HEADER {
        return Err(format!(
            "not a Mitsuba serialized mesh (header 0x{fmt:04X}, expected 0x041C)"
        ));
    }
    let version = u16_at(b, at + 2).ok_or("truncated header")?;
    if version != 3 && version != 4 {
        return Err(format!(
            "unsupported serialized version {version} (3 and 4 are supported)"
        ));
    }
    Ok(version)
}

/// Offset of mesh `index`: the end-of-file dictionary, as `TriMesh::readOffsetDictionary` (a file
/// too small to hold one is a single mesh at offset 0).
fn mesh_offset(b: &[u8], version: u16, index: usize) -> std::result::Result<usize, String> {
    let count = u32_at(b, b.len().saturating_sub(4)).ok_or("truncated file")? as usize;
    let min_size = 4usize.saturating_add(count.saturating_mul(4 + 4 + 1 + 16 + 12 + 12));
    if b.len() < min_size || count == 0 {
        if index == 0 {
            return Ok(0);
        }
        return Err(format!(
            "shapeIndex {index} is out of range: the file holds a single mesh"
        ));
    }
    if index >= count {
        return Err(format!(
            "shapeIndex {index} is out of range: the file holds {count} meshes (0..{})",
            count - 1
        ));
    }
    let off = if version == 4 {
        u64_at(b, b.len() - 4 - 8 * (count - index)).ok_or("truncated offset table")? as usize
    } else {
        u32_at(b, b.len() - 4 * (count - index + 1)).ok_or("truncated offset table")? as usize
    };
    if off >= b.len() {
        return Err(format!(
            "mesh {index} starts at {off}, past the end of the file ({} bytes)",
            b.len()
        ));
    }
    Ok(off)
}

struct Reader<R: Read> {
    r: R,
}

impl<R: Read> Reader<R> {
    fn bytes<const N: usize>(&mut self, what: &str) -> std::result::Result<[u8; N], String> {
        let mut buf = [0u8; N];
        self.r
            .read_exact(&mut buf)
            .map_err(|e| format!("truncated or corrupt data reading {what}: {e}"))?;
        Ok(buf)
    }
    fn u32(&mut self, what: &str) -> std::result::Result<u32, String> {
        Ok(u32::from_le_bytes(self.bytes(what)?))
    }
    fn u64(&mut self, what: &str) -> std::result::Result<u64, String> {
        Ok(u64::from_le_bytes(self.bytes(what)?))
    }
    fn floats(
        &mut self,
        n: usize,
        double: bool,
        what: &str,
    ) -> std::result::Result<Vec<f64>, String> {
        let size = if double { 8 } else { 4 };
        let mut buf = Vec::new();
        let want = (n as u64) * size;
        (&mut self.r)
            .take(want)
            .read_to_end(&mut buf)
            .map_err(|e| format!("truncated or corrupt data reading {what}: {e}"))?;
        if (buf.len() as u64) < want {
            return Err(format!(
                "truncated data reading {what}: {} of {want} bytes",
                buf.len()
            ));
        }
        Ok(if double {
            buf.chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
                .collect()
        } else {
            buf.chunks_exact(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()) as f64)
                .collect()
        })
    }
}

/// Parses mesh `index` of a serialized file: the object-space mesh and the face-normals flag.
pub fn parse(b: &[u8], index: usize) -> std::result::Result<(RawMesh, bool), String> {
    let version = header(b, 0)?;
    let off = if index == 0 {
        0
    } else {
        mesh_offset(b, version, index)?
    };
    let version = header(b, off)?;
    let mut r = Reader {
        r: ZlibDecoder::new(&b[off + 4..]),
    };
    let flags = r.u32("the flags")?;
    if version == 4 {
        let mut name = Vec::new();
        loop {
            let [c] = r.bytes::<1>("the mesh name")?;
            if c == 0 {
                break;
            }
            name.push(c);
            if name.len() > 1 << 16 {
                return Err("unterminated mesh name".into());
            }
        }
    }
    let nv = r.u64("the vertex count")?;
    let nt = r.u64("the triangle count")?;
    // Sanity bound before allocating: every vertex takes ≥ 12 bytes, every triangle 12, and zlib
    // cannot expand by more than ~1032×.
    let limit = (b.len() as u64).saturating_mul(1100);
    if nv.saturating_mul(12) > limit || nt.saturating_mul(12) > limit || nv > u32::MAX as u64 {
        return Err(format!("implausible counts: {nv} vertices, {nt} triangles"));
    }
    let double = flags & FLAG_DOUBLE != 0;
    if flags & FLAG_SINGLE == 0 && !double {
        return Err(format!(
            "flags 0x{flags:04X} name neither single (0x1000) nor double (0x2000) precision"
        ));
    }
    let nv = nv as usize;
    let to_vec3 = |v: Vec<f64>| -> Vec<DVec3> {
        v.chunks_exact(3)
            .map(|c| DVec3::new(c[0], c[1], c[2]))
            .collect()
    };
    let mut raw = RawMesh {
        positions: to_vec3(r.floats(3 * nv, double, "the positions")?),
        ..Default::default()
    };
    if flags & FLAG_NORMALS != 0 {
        raw.normals = Some(to_vec3(r.floats(3 * nv, double, "the normals")?));
    }
    if flags & FLAG_TEXCOORDS != 0 {
        let t = r.floats(2 * nv, double, "the texture coordinates")?;
        raw.uvs = Some(
            t.chunks_exact(2)
                .map(|c| Vec2::new(c[0] as f32, c[1] as f32))
                .collect(),
        );
    }
    if flags & FLAG_COLORS != 0 {
        let c = r.floats(3 * nv, double, "the vertex colours")?;
        raw.colors = Some(
            c.chunks_exact(3)
                .map(|c| [c[0] as f32, c[1] as f32, c[2] as f32])
                .collect(),
        );
    }
    let mut idx = Vec::new();
    let want = nt * 12;
    (&mut r.r)
        .take(want)
        .read_to_end(&mut idx)
        .map_err(|e| format!("truncated or corrupt data reading the triangles: {e}"))?;
    if (idx.len() as u64) < want {
        return Err(format!(
            "truncated data reading the triangles: {} of {want} bytes",
            idx.len()
        ));
    }
    raw.indices = idx
        .chunks_exact(12)
        .map(|c| [0, 4, 8].map(|k| u32::from_le_bytes(c[k..k + 4].try_into().unwrap())))
        .collect();
    Ok((raw, flags & FLAG_FACE_NORMALS != 0))
}

/// One mesh for [`write`]: positions, optional normals, optional uvs, triangles.
pub type SerializedMesh = (
    Vec<[f32; 3]>,
    Option<Vec<[f32; 3]>>,
    Option<Vec<[f32; 2]>>,
    Vec<[u32; 3]>,
);

/// Writes meshes in the serialized format (for tests and tools): `(positions, normals, uvs,
/// triangles)` per mesh, single or double precision, version 3 or 4.
pub fn write(meshes: &[SerializedMesh], version: u16, double: bool) -> Vec<u8> {
    write_with_colors(meshes, &[], version, double)
}

/// [`write`] with vertex colours: `colors[i]` (when present) for mesh `i`.
pub fn write_with_colors(
    meshes: &[SerializedMesh],
    colors: &[Option<Vec<[f32; 3]>>],
    version: u16,
    double: bool,
) -> Vec<u8> {
    use flate2::write::ZlibEncoder;
    use std::io::Write;
    let mut out = Vec::new();
    let mut offsets = Vec::new();
    for (i, (p, n, uv, tri)) in meshes.iter().enumerate() {
        let color = colors.get(i).and_then(Option::as_ref);
        offsets.push(out.len() as u64);
        out.extend_from_slice(&HEADER.to_le_bytes());
        out.extend_from_slice(&version.to_le_bytes());
        let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        let mut flags = if double { FLAG_DOUBLE } else { FLAG_SINGLE };
        if n.is_some() {
            flags |= FLAG_NORMALS;
        }
        if uv.is_some() {
            flags |= FLAG_TEXCOORDS;
        }
        if color.is_some() {
            flags |= FLAG_COLORS;
        }
        let mut body = Vec::new();
        body.extend_from_slice(&flags.to_le_bytes());
        if version == 4 {
            body.extend_from_slice(format!("mesh{i}").as_bytes());
            body.push(0);
        }
        body.extend_from_slice(&(p.len() as u64).to_le_bytes());
        body.extend_from_slice(&(tri.len() as u64).to_le_bytes());
        let mut put = |vals: &[f32]| {
            for &v in vals {
                if double {
                    body.extend_from_slice(&(v as f64).to_le_bytes());
                } else {
                    body.extend_from_slice(&v.to_le_bytes());
                }
            }
        };
        put(p.as_flattened());
        if let Some(n) = n {
            put(n.as_flattened());
        }
        if let Some(uv) = uv {
            put(uv.as_flattened());
        }
        if let Some(c) = color {
            put(c.as_flattened());
        }
        for t in tri {
            for &i in t {
                body.extend_from_slice(&i.to_le_bytes());
            }
        }
        z.write_all(&body).unwrap();
        out.extend_from_slice(&z.finish().unwrap());
    }
    for &o in &offsets {
        if version == 4 {
            out.extend_from_slice(&o.to_le_bytes());
        } else {
            out.extend_from_slice(&(o as u32).to_le_bytes());
        }
    }
    out.extend_from_slice(&(meshes.len() as u32).to_le_bytes());
    out
}
