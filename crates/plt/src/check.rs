//! `plt check`: load and build everything a render would, then print a short summary.

use crate::SceneArgs;
use std::process::ExitCode;

/// Loads the scene tree and builds the render-time scene (files, meshes, plugins, properties),
/// printing the loader's and builder's warnings to stderr.
pub fn load(args: &SceneArgs) -> anyhow::Result<plt_render::Scene> {
    Ok(load_with_tree(args)?.0)
}

/// [`load`], also returning the loaded tree (what a render's settings fingerprint hashes).
pub fn load_with_tree(args: &SceneArgs) -> anyhow::Result<(plt_render::Scene, plt_xml::SceneTree)> {
    let options = plt_xml::LoadOptions {
        defines: args.defines.clone(),
        integrator_override: args.integrator.clone(),
    };
    let tree = plt_xml::load_file(&args.scene, &options)?;
    for w in &tree.warnings {
        eprintln!("warning: {w}");
    }
    let scene = plt_render::Scene::build(&tree)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    Ok((scene, tree))
}

pub fn run(args: &SceneArgs) -> anyhow::Result<ExitCode> {
    let scene = load(args)?;
    println!(
        "{}: ok — {} shapes, {} BSDFs, {} emitters, {}x{} film, {} spp, integrator {:?}",
        args.scene.display(),
        scene.geometry.num_shapes(),
        scene.bsdfs.len(),
        scene.emitters.len(),
        scene.film.crop.width,
        scene.film.crop.height,
        scene.sampler.sample_count,
        scene.integrator
    );
    Ok(ExitCode::SUCCESS)
}
