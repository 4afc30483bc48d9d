//! Whole-scene checks before and after construction: every plugin type plt does not implement
//! (reported together, each with its file:line), and every property no plugin read.

use crate::films::FILMS;
use crate::integrators::is_known_integrator;
use crate::rfilters::RFILTERS;
use crate::sampler::SAMPLER_TYPES;
use crate::sensors::SENSORS;
use plt_xml::plugins::is_registered;
use plt_xml::{Object, ObjectKind, Value};
use std::collections::HashSet;
use std::sync::Arc;

/// Whether plt implements `<kind type="plugin_type">`.
pub fn is_known_plugin(kind: ObjectKind, plugin_type: &str) -> bool {
    match kind {
        ObjectKind::Scene => true,
        ObjectKind::Integrator => is_known_integrator(plugin_type),
        ObjectKind::Sensor => is_registered(SENSORS, plugin_type),
        ObjectKind::Film => is_registered(FILMS, plugin_type),
        ObjectKind::Sampler => SAMPLER_TYPES.contains(&plugin_type),
        ObjectKind::RFilter => is_registered(RFILTERS, plugin_type),
        ObjectKind::Shape => {
            is_registered(plt_geometry::SHAPE_TYPES, plugin_type)
                || plt_geometry::INSTANCING_TYPES.contains(&plugin_type)
        }
        ObjectKind::Bsdf => plt_materials::is_known_bsdf(plugin_type),
        ObjectKind::Texture => plt_materials::is_known_texture(plugin_type),
        ObjectKind::Emitter => crate::emitters::is_known_emitter(plugin_type),
        ObjectKind::Medium | ObjectKind::Phase | ObjectKind::Subsurface => false,
    }
}

/// Every object reachable from `root` exactly once (references share their target), depth first in
/// file order.
pub fn all_objects(root: &Arc<Object>) -> Vec<Arc<Object>> {
    let mut seen = HashSet::new();
    let mut out = Vec::new();
    visit(root, &mut seen, &mut out);
    out
}

fn visit(obj: &Arc<Object>, seen: &mut HashSet<usize>, out: &mut Vec<Arc<Object>>) {
    if !seen.insert(Arc::as_ptr(obj) as usize) {
        return;
    }
    out.push(obj.clone());
    for p in obj.props.iter() {
        if let Value::Object(child) = &p.value {
            visit(child, seen, out);
        }
    }
}

/// One line per unimplemented plugin ("file:line:col: unsupported bsdf type \"plastic\""), in file
/// order. Media, phase functions and subsurface models declared at the top level but never
/// referenced are not errors (they cannot change the image); `ignored` receives a warning for each.
pub fn unsupported_plugins(root: &Arc<Object>, ignored: &mut Vec<String>) -> Vec<String> {
    let mut referenced = HashSet::new();
    for p in root.props.iter() {
        if let Value::Object(o) = &p.value {
            if !matches!(
                o.kind,
                ObjectKind::Medium | ObjectKind::Phase | ObjectKind::Subsurface
            ) {
                for child in all_objects(o) {
                    referenced.insert(Arc::as_ptr(&child) as usize);
                }
            }
        }
    }
    let mut out = Vec::new();
    for obj in all_objects(root) {
        if is_known_plugin(obj.kind, &obj.plugin_type) {
            continue;
        }
        let standalone = matches!(
            obj.kind,
            ObjectKind::Medium | ObjectKind::Phase | ObjectKind::Subsurface
        ) && !referenced.contains(&(Arc::as_ptr(&obj) as usize));
        let line = format!(
            "{}: unsupported {} type \"{}\"",
            obj.location,
            obj.kind.tag(),
            obj.plugin_type
        );
        if standalone {
            ignored.push(format!("{line} (declared but never used; ignored)"));
        } else {
            out.push(line);
        }
    }
    out
}

/// Unused-property warnings of every object reachable from `root`.
pub fn unused_properties(root: &Arc<Object>) -> Vec<String> {
    all_objects(root)
        .iter()
        .flat_map(|o| o.props.unused())
        .collect()
}
