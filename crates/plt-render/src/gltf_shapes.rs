//! A `<shape type="gltf">` without a `<bsdf>`: one shape per glTF material, each with the BSDF
//! built from its material ([`crate::gltf_bsdf`]); primitives without a material get Mitsuba's
//! default BSDF. With a `<bsdf>` the file is one shape with that BSDF ([`crate::scene_shapes`]).

use crate::gltf_images::GltfImages;
use plt_geometry::shapes::gltf::load_parts;
use plt_geometry::ShapeGeometry;
use plt_materials::{build_bsdf, Bsdf, BuildCache};
use plt_xml::{Object, Result};
use std::sync::Arc;

/// The shapes of the glTF file of `obj`, each with its `<bsdf>` object and that built.
pub fn load(
    obj: &Object,
    cache: &mut BuildCache,
) -> Result<Vec<(ShapeGeometry, Arc<Object>, Bsdf)>> {
    let parts = load_parts(obj)?;
    for w in &parts.warnings {
        cache.warn(w.clone());
    }
    let location = obj
        .props
        .get("filename")
        .map_or(obj.location.clone(), |p| p.location.clone());
    let mut images = GltfImages::new(&parts, location);
    let mut out = Vec::with_capacity(parts.meshes.len());
    for (mesh, material) in &parts.meshes {
        let (o, bsdf) = match material {
            Some(i) => {
                let m = &parts.materials[*i];
                let o = crate::gltf_bsdf::material_bsdf(m, &mut images, cache)?;
                // an error of a plugin is still one naming the file and the material
                let b = build_bsdf(&o, cache).map_err(|e| images.error(&m.name, e.message))?;
                (o, b)
            }
            None => {
                let o = crate::scene_shapes::shape_bsdf_object(obj)?;
                let b = build_bsdf(&o, cache)?;
                (o, b)
            }
        };
        out.push((ShapeGeometry::Mesh(mesh.clone()), o, bsdf));
    }
    Ok(out)
}
