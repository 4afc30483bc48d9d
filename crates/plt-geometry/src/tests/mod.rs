//! Cross-module tests: Mitsuba conventions of the shapes, loaders on files written here, BVH against
//! brute force, watertightness, area sampling.

mod bvh;
mod conventions;
mod gltf;
mod instances;
mod loaders;
mod ray_setup;
mod sampling;
mod xml;

use crate::{load_shape, Geometry, ShapeGeometry};
use glam::{DMat4, DVec3};
use plt_xml::{Location, Object, ObjectKind, Properties, Property, Value};
use std::path::Path;
use std::sync::Arc;

/// A `<shape type=ty>` whose properties were written in the XML file `xml`.
pub(crate) fn shape_obj(ty: &str, xml: &Path, props: Vec<(&str, Value)>) -> Object {
    let loc = |line| Location {
        file: Arc::new(xml.to_path_buf()),
        line,
        column: 1,
    };
    let mut p = Properties::new(ty, loc(1));
    for (i, (name, value)) in props.into_iter().enumerate() {
        p.insert(Property::new(name, value, loc(i as u32 + 2)))
            .unwrap();
    }
    Object {
        kind: ObjectKind::Shape,
        plugin_type: ty.into(),
        id: None,
        props: p,
        location: loc(1),
    }
}

pub(crate) fn obj_at(ty: &str, props: Vec<(&str, Value)>) -> Object {
    shape_obj(ty, Path::new("/nonexistent/scene.xml"), props)
}

pub(crate) fn load(ty: &str, props: Vec<(&str, Value)>) -> ShapeGeometry {
    let o = obj_at(ty, props);
    let s = load_shape(&o).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        o.props.unused().is_empty(),
        "unused: {:?}",
        o.props.unused()
    );
    s
}

pub(crate) fn geom(shapes: Vec<ShapeGeometry>) -> Geometry {
    Geometry::build(shapes)
}

pub(crate) fn tf(m: DMat4) -> Value {
    Value::Transform(m)
}

pub(crate) fn pt(x: f64, y: f64, z: f64) -> Value {
    Value::Point(DVec3::new(x, y, z))
}
