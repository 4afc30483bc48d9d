//! `gltf`: the triangle meshes of a glTF 2.0 file (`.gltf` + buffers, or `.glb`), read with `gltf`.
//! Not a Mitsuba 0.6 plugin; provided for convenience.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | — | path, relative to the XML file that names it |
//! | `toWorld` | transform | identity | applied after the file's node transforms |
//! | `faceNormals` | boolean | false | flat shading |
//! | `flipNormals` | boolean | false | reverse the normals |
//! | `maxSmoothAngle` | float | — | regenerate normals, splitting creases sharper than this (degrees) |
//!
//! All triangle primitives of the default scene (else the first), with their node transforms, are
//! merged into one mesh; texture coordinates `TEXCOORD_0` are used as they are (glTF's origin is
//! the top-left of the image, as Mitsuba's after its OBJ `flipTexCoords`). Materials are ignored.
//!
//! ```xml
//! <shape type="gltf">
//!     <string name="filename" value="model.glb"/>
//! </shape>
//! ```

use crate::mesh::RawMesh;
use crate::shape::{file_error, mesh_options, read_file, resolve_filename, ShapeGeometry};
use glam::{DMat3, DMat4, DVec3, Mat4, Vec2};
use plt_xml::{Object, Result};

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let (path, loc) = resolve_filename(obj)?;
    let opts = mesh_options(obj, false)?;
    let bytes = read_file(&loc, &path)?;
    let base = path.parent().map(|p| p.to_path_buf());
    let raw = parse(&bytes, base.as_deref()).map_err(|e| file_error(&loc, &path, e))?;
    let name = path.display().to_string();
    raw.finish(&name, &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| file_error(&loc, &path, e))
}

pub fn parse(bytes: &[u8], base: Option<&std::path::Path>) -> std::result::Result<RawMesh, String> {
    let g = gltf::Gltf::from_slice(bytes).map_err(|e| format!("invalid glTF file: {e}"))?;
    let buffers = gltf::import_buffers(&g.document, base, g.blob.clone())
        .map_err(|e| format!("cannot load the glTF buffers: {e}"))?;
    let scene = g
        .document
        .default_scene()
        .or_else(|| g.document.scenes().next())
        .ok_or("the glTF file has no scene")?;
    let mut raw = RawMesh::default();
    let mut any_normals = false;
    let mut any_uvs = false;
    let mut parts = Vec::new();
    let mut stack: Vec<(gltf::Node, DMat4)> = scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
    let mut visited = 0usize;
    while let Some((node, parent)) = stack.pop() {
        visited += 1;
        if visited > 1_000_000 {
            return Err("the glTF node hierarchy is cyclic or too deep".into());
        }
        let m = parent * Mat4::from_cols_array_2d(&node.transform().matrix()).as_dmat4();
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let pos: Vec<[f32; 3]> = reader
                    .read_positions()
                    .ok_or("a primitive has no POSITION")?
                    .collect();
                let nrm: Option<Vec<[f32; 3]>> = reader.read_normals().map(|n| n.collect());
                let uvs: Option<Vec<[f32; 2]>> =
                    reader.read_tex_coords(0).map(|t| t.into_f32().collect());
                let idx: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..pos.len() as u32).collect(),
                };
                any_normals |= nrm.is_some();
                any_uvs |= uvs.is_some();
                parts.push((m, pos, nrm, uvs, idx));
            }
        }
        stack.extend(node.children().map(|c| (c, m)));
    }
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for (m, pos, nrm, uv, idx) in parts {
        let base = raw.positions.len() as u32;
        let nm = DMat3::from_mat4(m).inverse().transpose();
        let nv = pos.len();
        raw.positions.extend(
            pos.iter()
                .map(|p| m.transform_point3(DVec3::from_array(p.map(|x| x as f64)))),
        );
        if any_normals {
            match nrm {
                Some(n) if n.len() == nv => normals
                    .extend(n.iter().map(|v| {
                        (nm * DVec3::from_array(v.map(|x| x as f64))).normalize_or_zero()
                    })),
                _ => normals.extend(std::iter::repeat_n(DVec3::ZERO, nv)),
            }
        }
        if any_uvs {
            match uv {
                Some(t) if t.len() == nv => uvs.extend(t.iter().map(|t| Vec2::from_array(*t))),
                _ => uvs.extend(std::iter::repeat_n(Vec2::ZERO, nv)),
            }
        }
        if idx.len() % 3 != 0 {
            return Err("a primitive's index count is not a multiple of 3".into());
        }
        if let Some(&bad) = idx.iter().find(|&&i| i as usize >= nv) {
            return Err(format!(
                "a primitive references vertex {bad}, but has only {nv} vertices"
            ));
        }
        raw.indices.extend(
            idx.chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    if any_normals {
        raw.normals = Some(normals);
    }
    if any_uvs {
        raw.uvs = Some(uvs);
    }
    Ok(raw)
}
