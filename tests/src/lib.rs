//! Helpers for the regression image tests: render a bundled scene in-process and compare it with a
//! reference image committed under `tests/references/`.

use plt_render::{RenderOptions, Scene};
use std::path::{Path, PathBuf};

/// The workspace root (this crate lives in `<root>/tests`).
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ has a parent")
        .to_path_buf()
}

/// A bundled scene, by path relative to `mitsuba_scenes/`.
pub fn scene_path(rel: &str) -> PathBuf {
    root().join("mitsuba_scenes").join(rel)
}

/// A committed reference image, by file name.
pub fn reference_path(name: &str) -> PathBuf {
    root().join("tests").join("references").join(name)
}

/// Loads and builds a scene with `-D` style parameters and an optional integrator override.
pub fn load(
    rel: &str,
    defines: &[(&str, &str)],
    integrator: Option<&str>,
) -> anyhow::Result<Scene> {
    let options = plt_xml::LoadOptions {
        defines: defines
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        integrator_override: integrator.map(str::to_string),
    };
    let tree = plt_xml::load_file(&scene_path(rel), &options)?;
    Ok(Scene::build(&tree)?)
}

/// Renders a built scene with the given spp and seed on all cores.
pub fn render(scene: &Scene, spp: u32, seed: u64) -> anyhow::Result<plt_image::Image> {
    let opts = RenderOptions {
        spp_override: Some(spp),
        seed: Some(seed),
        ..RenderOptions::default()
    };
    Ok(plt_render::render(scene, &opts, &|_| {})?.image)
}
