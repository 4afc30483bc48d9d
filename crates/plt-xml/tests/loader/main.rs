//! Loader tests on XML strings and on files written to a temporary directory.

mod constructs;
mod errors;
mod fuzz;
mod include;
mod integrator_override;
mod params;
mod spectra;
mod transforms;

use plt_xml::{load_str, LoadOptions, Object, ObjectKind, SceneTree};
use std::path::Path;
use std::sync::Arc;

/// A scene whose body starts on line 2.
pub fn scene(body: &str) -> String {
    format!("<scene version=\"0.6.0\">\n{body}\n</scene>\n")
}

pub fn try_load(xml: &str, options: &LoadOptions) -> plt_xml::Result<SceneTree> {
    load_str(xml, Path::new("test.xml"), options)
}

pub fn load(xml: &str) -> SceneTree {
    try_load(xml, &LoadOptions::default()).unwrap_or_else(|e| panic!("load failed: {e}"))
}

/// The error message of a scene that must not load.
pub fn error(xml: &str) -> String {
    error_with(xml, &LoadOptions::default())
}

pub fn error_with(xml: &str, options: &LoadOptions) -> String {
    match try_load(xml, options) {
        Ok(_) => panic!("loaded, but an error was expected:\n{xml}"),
        Err(e) => e.to_string(),
    }
}

/// Asserts the message starts with `test.xml:LINE:` and mentions every one of `words`.
pub fn assert_error(msg: &str, line: u32, words: &[&str]) {
    let prefix = format!("test.xml:{line}:");
    assert!(msg.starts_with(&prefix), "expected {prefix} in: {msg}");
    for w in words {
        assert!(msg.contains(w), "expected \"{w}\" in: {msg}");
    }
}

pub fn first(tree: &SceneTree, kind: ObjectKind) -> Arc<Object> {
    tree.find(kind)
        .first()
        .map(|o| Arc::clone(o))
        .unwrap_or_else(|| panic!("no {kind:?} in the scene"))
}

pub fn defines(pairs: &[(&str, &str)]) -> LoadOptions {
    LoadOptions {
        defines: pairs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        integrator_override: None,
    }
}
