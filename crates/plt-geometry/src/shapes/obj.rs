//! `obj`: a Wavefront OBJ mesh (read with `tobj`).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | — | path, relative to the XML file that names it |
//! | `toWorld` | transform | identity | object-to-world transform |
//! | `faceNormals` | boolean | false | ignore/skip vertex normals: flat shading |
//! | `flipNormals` | boolean | false | reverse the normals (and, with `faceNormals`, the winding) |
//! | `flipTexCoords` | boolean | true | v ← 1 − v (Mitsuba 0.6's default) |
//! | `maxSmoothAngle` | float | — | regenerate normals, splitting creases sharper than this (degrees) |
//! | `shapeIndex` | integer | −1 | load only this group/object (−1: all) |
//!
//! Polygons are triangulated as fans (as Mitsuba does, assuming convexity); all groups are merged
//! into one mesh; `.mtl` materials are ignored (give the shape a `<bsdf>`). Without `vn`, smooth
//! angle-weighted normals are generated, as in Mitsuba.
//!
//! ```xml
//! <shape type="obj">
//!     <string name="filename" value="meshes/bunny.obj"/>
//!     <bsdf type="diffuse"/>
//! </shape>
//! ```

use crate::mesh::RawMesh;
use crate::shape::{file_error, mesh_options, read_file, resolve_filename, ShapeGeometry};
use glam::{DVec3, Vec2};
use plt_xml::{Object, Result};

pub fn load(obj: &Object) -> Result<ShapeGeometry> {
    let (path, loc) = resolve_filename(obj)?;
    let opts = mesh_options(obj, false)?;
    let flip_tex = obj.props.bool("flipTexCoords", true)?;
    let shape_index = obj.props.int("shapeIndex", -1)?;
    let bytes = read_file(&loc, &path)?;
    let load_opts = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, _materials) = tobj::load_obj_buf(&mut bytes.as_slice(), &load_opts, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| file_error(&loc, &path, format!("invalid OBJ file: {e}")))?;
    if shape_index >= models.len() as i64 {
        return Err(file_error(
            &loc,
            &path,
            format!(
                "shapeIndex {shape_index} is out of range: the file has {} groups",
                models.len()
            ),
        ));
    }
    let mut raw = RawMesh::default();
    let any_normals = models.iter().any(|m| !m.mesh.normals.is_empty());
    let any_uvs = models.iter().any(|m| !m.mesh.texcoords.is_empty());
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    for (mi, m) in models.iter().enumerate() {
        if shape_index >= 0 && mi as i64 != shape_index {
            continue;
        }
        let mesh = &m.mesh;
        let base = raw.positions.len() as u32;
        let nv = mesh.positions.len() / 3;
        raw.positions.extend(
            mesh.positions
                .chunks_exact(3)
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
        );
        if any_normals {
            if mesh.normals.len() == 3 * nv {
                normals.extend(
                    mesh.normals
                        .chunks_exact(3)
                        .map(|n| DVec3::new(n[0] as f64, n[1] as f64, n[2] as f64)),
                );
            } else {
                normals.extend(std::iter::repeat_n(DVec3::ZERO, nv));
            }
        }
        if any_uvs {
            if mesh.texcoords.len() == 2 * nv {
                uvs.extend(
                    mesh.texcoords
                        .chunks_exact(2)
                        .map(|t| Vec2::new(t[0], if flip_tex { 1.0 - t[1] } else { t[1] })),
                );
            } else {
                uvs.extend(std::iter::repeat_n(Vec2::ZERO, nv));
            }
        }
        if mesh.indices.len() % 3 != 0 {
            return Err(file_error(
                &loc,
                &path,
                "face index count is not a multiple of 3",
            ));
        }
        raw.indices.extend(
            mesh.indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    if any_normals {
        raw.normals = Some(normals);
    }
    if any_uvs {
        raw.uvs = Some(uvs);
    }
    let name = path.display().to_string();
    raw.finish(&name, &opts)
        .map(ShapeGeometry::Mesh)
        .map_err(|e| file_error(&loc, &path, e))
}
