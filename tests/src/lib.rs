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

/// The wavelengths per path `plt render` gives the scene without `--wavelengths`: a `bdpt_plt`
/// scene's `spectralSamples`, else the default.
pub fn scene_wavelengths(scene: &Scene) -> usize {
    match &scene.integrator {
        plt_render::integrators::IntegratorSettings::BdptPlt(p) => p.spectral_samples as usize,
        _ => RenderOptions::default().wavelengths,
    }
}

/// Builds a scene from XML text (relative file names resolve against `mitsuba_scenes/`).
pub fn load_xml(xml: &str) -> anyhow::Result<Scene> {
    let tree = plt_xml::load_str(
        xml,
        &root().join("mitsuba_scenes").join("inline.xml"),
        &plt_xml::LoadOptions::default(),
    )?;
    Ok(Scene::build(&tree)?)
}

/// Rec. 709 luminance of linear RGB.
pub fn luminance(px: &[f32]) -> f64 {
    0.2126 * px[0] as f64 + 0.7152 * px[1] as f64 + 0.0722 * px[2] as f64
}

/// Renders a built scene with the given spp and seed on all cores, with the wavelengths per path
/// `plt render` would use ([`scene_wavelengths`]).
pub fn render(scene: &Scene, spp: u32, seed: u64) -> anyhow::Result<plt_image::Image> {
    Ok(render_full(scene, spp, seed, scene_wavelengths(scene))?.image)
}

/// Renders a built scene with the given spp, seed and wavelengths per path on all cores: the image
/// and its layers.
pub fn render_full(
    scene: &Scene,
    spp: u32,
    seed: u64,
    wavelengths: usize,
) -> anyhow::Result<plt_render::RenderResult> {
    let opts = RenderOptions {
        spp_override: Some(spp),
        seed: Some(seed),
        wavelengths,
        ..RenderOptions::default()
    };
    plt_render::render(scene, &opts, &|_| {})
}
