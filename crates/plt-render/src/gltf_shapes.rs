//! A `<shape type="gltf">` without a `<bsdf>`: one shape per glTF material, each with the BSDF
//! built from its material ([`crate::gltf_bsdf`]); primitives without a material get Mitsuba's
//! default BSDF. With a `<bsdf>` the file is one shape with that BSDF ([`crate::scene_shapes`]).
//!
//! Emission: an `<emitter>` nested in the XML shape makes every part emit (as for any shape).
//! Without one, a material's `emissiveFactor` × `KHR_materials_emissive_strength` becomes an
//! `area` emitter of that radiance (linear RGB, an illuminant as `<rgb>` inside an `<emitter>`);
//! an emissive texture, or a glTF shape inside a `shapegroup` (whose shapes may not emit), is
//! not imported, with a warning.

use crate::gltf_images::GltfImages;
use plt_geometry::shapes::gltf::load_parts;
use plt_geometry::shapes::gltf_material::GltfMaterial;
use plt_geometry::ShapeGeometry;
use plt_materials::{build_bsdf, Bsdf, BuildCache};
use plt_xml::{Intent, Object, ObjectKind, Result, SpectrumValue, Value};
use std::sync::Arc;

/// One shape of a glTF file.
pub struct GltfShape {
    pub geometry: ShapeGeometry,
    /// What emitters are read from: the XML shape, or one holding the material's `area` emitter.
    pub shape_object: Arc<Object>,
    pub bsdf_object: Arc<Object>,
    pub bsdf: Bsdf,
}

/// The shapes of the glTF file of `obj` (`in_group`: inside a `shapegroup`).
pub fn load(obj: &Arc<Object>, in_group: bool, cache: &mut BuildCache) -> Result<Vec<GltfShape>> {
    let parts = load_parts(obj)?;
    for w in &parts.warnings {
        cache.warn(w.clone());
    }
    let location = obj
        .props
        .get("filename")
        .map_or(obj.location.clone(), |p| p.location.clone());
    let own_emitter = !obj.props.objects(ObjectKind::Emitter).is_empty();
    let mut images = GltfImages::new(&parts, location);
    let mut out = Vec::with_capacity(parts.meshes.len());
    for (mesh, material) in &parts.meshes {
        let (bsdf_object, bsdf, shape_object) = match material {
            Some(i) => {
                let m = &parts.materials[*i];
                let o = crate::gltf_bsdf::material_bsdf(m, &mut images, cache)?;
                // an error of a plugin is still one naming the file and the material
                let b = build_bsdf(&o, cache).map_err(|e| images.error(&m.name, e.message))?;
                let shape = match own_emitter {
                    true => obj.clone(),
                    false => emitting_shape(m, obj, in_group, &images, cache)?,
                };
                (o, b, shape)
            }
            None => {
                let o = crate::scene_shapes::shape_bsdf_object(obj)?;
                let b = build_bsdf(&o, cache)?;
                (o, b, obj.clone())
            }
        };
        out.push(GltfShape {
            geometry: ShapeGeometry::Mesh(mesh.clone()),
            shape_object,
            bsdf_object,
            bsdf,
        });
    }
    Ok(out)
}

/// The shape object of a part of material `m`: `obj`, or a shape holding its `area` emitter.
fn emitting_shape(
    m: &GltfMaterial,
    obj: &Arc<Object>,
    in_group: bool,
    images: &GltfImages,
    cache: &mut BuildCache,
) -> Result<Arc<Object>> {
    if !m.emissive.iter().any(|&c| c > 0.0) {
        return Ok(obj.clone());
    }
    let skip = if m.emissive_texture.is_some() {
        Some("an emissive texture is not imported (give the shape an <emitter> instead)")
    } else if in_group {
        Some("its emission is not imported: shapes inside a shapegroup may not be emitters")
    } else {
        None
    };
    if let Some(why) = skip {
        cache.warn(format!(
            "{}: {}: {}: {why}",
            images.location,
            images.parts.path.display(),
            m.name
        ));
        return Ok(obj.clone());
    }
    let loc = images.location.clone();
    let radiance = Value::Spectrum(SpectrumValue::Rgb {
        rgb: m.emissive.map(|c| c as f64),
        srgb: false,
        intent: Intent::Illuminant,
    });
    let emitter = Object::build(
        ObjectKind::Emitter,
        "area",
        loc.clone(),
        [("radiance", radiance)],
    )?;
    Object::build(
        ObjectKind::Shape,
        &obj.plugin_type,
        loc,
        [("", Value::Object(emitter))],
    )
}
