//! `gltf`: the triangle meshes of a glTF 2.0 file (`.gltf` + buffers, or `.glb`), read with `gltf`,
//! and their materials. Not a Mitsuba 0.6 plugin; provided for convenience.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `filename` | string | — | path, relative to the XML file that names it |
//! | `toWorld` | transform | identity | applied after the file's node transforms |
//! | `faceNormals` | boolean | false | flat shading |
//! | `flipNormals` | boolean | false | reverse the normals |
//! | `maxSmoothAngle` | float | — | regenerate normals, splitting creases sharper than this (degrees) |
//! | (nested) | bsdf | the file's materials | one BSDF for every primitive, overriding the file's materials |
//!
//! All triangle primitives of the default scene (else the first), with their node transforms, are
//! read; texture coordinates `TEXCOORD_0` are used as they are (glTF's origin is the top-left of
//! the image, as Mitsuba's after its OBJ `flipTexCoords`, and as `bitmap` reads images).
//!
//! **Materials.** With a nested `<bsdf>` (or a reference to one) the primitives are merged into one
//! mesh with that BSDF ([`load`], what a Mitsuba user expects). Without one the shape becomes one
//! mesh per glTF material ([`load_parts`]), each carrying the plain description of its material
//! ([`super::gltf_material::GltfMaterial`]: `pbrMetallicRoughness`, `doubleSided`,
//! `KHR_materials_iridescence`); the renderer turns each into BSDF plugins (`plt-render`'s
//! `gltf_bsdf`, whose module doc gives the mapping and its approximations). Primitives without a
//! material get Mitsuba's default BSDF (diffuse, reflectance 0.5), as any shape without a BSDF.
//! Extensions other than `KHR_materials_iridescence` are ignored with one warning naming them.
//!
//! ```xml
//! <shape type="gltf">
//!     <string name="filename" value="model.glb"/>
//! </shape>
//! ```

use super::gltf_material::{self, GltfImage, GltfMaterial};
use crate::mesh::{RawMesh, TriangleMesh};
use crate::shape::{file_error, mesh_options, read_file, resolve_filename, ShapeGeometry};
use glam::{DMat3, DMat4, DVec3, Mat4, Vec2};
use plt_xml::{Object, Result};
use std::path::{Path, PathBuf};

/// The whole file as one mesh (the shape has its own BSDF).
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

/// A glTF file split by material: what [`load_parts`] returns.
#[derive(Clone, Debug)]
pub struct GltfParts {
    /// The glTF file, resolved against the XML file.
    pub path: PathBuf,
    /// One mesh per material (in the file's material order), then the primitives without a
    /// material (`None`); materials without triangles are left out.
    pub meshes: Vec<(TriangleMesh, Option<usize>)>,
    /// The file's materials, by glTF index.
    pub materials: Vec<GltfMaterial>,
    /// The file's images, by glTF index (not decoded).
    pub images: Vec<GltfImage>,
    /// Non-fatal problems (unsupported extensions), prefixed with the XML location and file.
    pub warnings: Vec<String>,
}

/// The file as one mesh per material, with the materials' descriptions (the shape has no BSDF).
pub fn load_parts(obj: &Object) -> Result<GltfParts> {
    let (path, loc) = resolve_filename(obj)?;
    let opts = mesh_options(obj, false)?;
    let bytes = read_file(&loc, &path)?;
    let base = path.parent().map(|p| p.to_path_buf());
    let err = |e| file_error(&loc, &path, e);
    let doc = Document::parse(&bytes, base.as_deref()).map_err(err)?;
    let name = path.display().to_string();
    let n = doc.gltf.document.materials().len();
    let mut meshes = Vec::new();
    for material in (0..n).map(Some).chain([None]) {
        let prims: Vec<&Primitive> = doc
            .prims
            .iter()
            .filter(|p| p.material == material)
            .collect();
        if prims.is_empty() {
            continue;
        }
        let mesh = merge(prims).and_then(|raw| raw.finish(&name, &opts));
        meshes.push((mesh.map_err(err)?, material));
    }
    if meshes.is_empty() {
        // no triangles at all: the merged mesh reports it as the other loaders do
        RawMesh::default().finish(&name, &opts).map_err(err)?;
    }
    let (materials, images) =
        gltf_material::read(&doc.gltf.document, &doc.buffers, &path).map_err(err)?;
    let warnings = gltf_material::unsupported_extensions(&doc.gltf.document)
        .map(|w| format!("{loc}: {}: {w}", path.display()))
        .into_iter()
        .collect();
    Ok(GltfParts {
        path,
        meshes,
        materials,
        images,
        warnings,
    })
}

/// One triangle primitive, in world space of the file (its node transform `m`).
struct Primitive {
    m: DMat4,
    pos: Vec<[f32; 3]>,
    nrm: Option<Vec<[f32; 3]>>,
    uvs: Option<Vec<[f32; 2]>>,
    idx: Vec<u32>,
    material: Option<usize>,
}

/// A parsed file: the document and its triangle primitives.
struct Document {
    gltf: gltf::Gltf,
    buffers: Vec<gltf::buffer::Data>,
    prims: Vec<Primitive>,
}

impl Document {
    fn parse(bytes: &[u8], base: Option<&Path>) -> std::result::Result<Document, String> {
        let g = gltf::Gltf::from_slice(bytes).map_err(|e| format!("invalid glTF file: {e}"))?;
        let buffers = gltf::import_buffers(&g.document, base, g.blob.clone())
            .map_err(|e| format!("cannot load the glTF buffers: {e}"))?;
        let scene = g
            .document
            .default_scene()
            .or_else(|| g.document.scenes().next())
            .ok_or("the glTF file has no scene")?;
        let mut prims = Vec::new();
        let mut stack: Vec<(gltf::Node, DMat4)> =
            scene.nodes().map(|n| (n, DMat4::IDENTITY)).collect();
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
                    let idx: Vec<u32> = match reader.read_indices() {
                        Some(i) => i.into_u32().collect(),
                        None => (0..pos.len() as u32).collect(),
                    };
                    prims.push(Primitive {
                        m,
                        nrm: reader.read_normals().map(|n| n.collect()),
                        uvs: reader.read_tex_coords(0).map(|t| t.into_f32().collect()),
                        pos,
                        idx,
                        material: prim.material().index(),
                    });
                }
            }
            stack.extend(node.children().map(|c| (c, m)));
        }
        Ok(Document {
            gltf: g,
            buffers,
            prims,
        })
    }
}

/// All triangle primitives of the file merged into one mesh.
pub fn parse(bytes: &[u8], base: Option<&std::path::Path>) -> std::result::Result<RawMesh, String> {
    let doc = Document::parse(bytes, base)?;
    merge(doc.prims.iter().collect())
}

/// Merges primitives into one mesh: normals (texture coordinates) where any has them, zero for the
/// others.
fn merge(prims: Vec<&Primitive>) -> std::result::Result<RawMesh, String> {
    let mut raw = RawMesh::default();
    let any_normals = prims.iter().any(|p| p.nrm.is_some());
    let any_uvs = prims.iter().any(|p| p.uvs.is_some());
    let (mut normals, mut uvs) = (Vec::new(), Vec::new());
    for p in prims {
        let (m, idx) = (p.m, &p.idx);
        let base = raw.positions.len() as u32;
        let nm = DMat3::from_mat4(m).inverse().transpose();
        let nv = p.pos.len();
        raw.positions.extend(
            p.pos
                .iter()
                .map(|p| m.transform_point3(DVec3::from_array(p.map(|x| x as f64)))),
        );
        if any_normals {
            match &p.nrm {
                Some(n) if n.len() == nv => normals
                    .extend(n.iter().map(|v| {
                        (nm * DVec3::from_array(v.map(|x| x as f64))).normalize_or_zero()
                    })),
                _ => normals.extend(std::iter::repeat_n(DVec3::ZERO, nv)),
            }
        }
        if any_uvs {
            match &p.uvs {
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
