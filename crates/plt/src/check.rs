//! `plt check`: load and build everything a render would, then print a short summary.

use crate::SceneArgs;
use std::process::ExitCode;

/// Loads the scene tree and builds the render-time scene (files, meshes, plugins, properties),
/// printing the loader's and builder's warnings to stderr.
pub fn load(args: &SceneArgs) -> anyhow::Result<plt_render::Scene> {
    Ok(load_with_tree(args, plt_render::BuildOptions::default())?.0)
}

/// [`load`], also returning the loaded tree (what a render's settings fingerprint hashes).
pub fn load_with_tree(
    args: &SceneArgs,
    build: plt_render::BuildOptions,
) -> anyhow::Result<(plt_render::Scene, plt_xml::SceneTree)> {
    let options = plt_xml::LoadOptions {
        defines: args.defines.clone(),
        integrator_override: args.integrator.clone(),
    };
    let tree = plt_xml::load_file(&args.scene, &options)?;
    for w in &tree.warnings {
        eprintln!("warning: {w}");
    }
    let scene = plt_render::Scene::build_with(&tree, build)?;
    for w in &scene.warnings {
        eprintln!("warning: {w}");
    }
    Ok((scene, tree))
}

/// True when the scene file itself asks for `bdpt_plt` (or `plt`) and no other integrator is forced.
fn scene_names_wave_integrator(args: &SceneArgs) -> bool {
    if args.integrator.is_some() {
        return false;
    }
    let options = plt_xml::LoadOptions {
        defines: args.defines.clone(),
        integrator_override: None,
    };
    plt_xml::load_file(&args.scene, &options).is_ok_and(|t| {
        t.root
            .props
            .objects(plt_xml::ObjectKind::Integrator)
            .first()
            .is_some_and(|i| is_wave_integrator(Some(i.plugin_type.as_str())))
    })
}

/// True for the names of the coherence-aware integrator (`plt` is the paper's renderer's name).
fn is_wave_integrator(name: Option<&str>) -> bool {
    matches!(name, Some("bdpt_plt") | Some("plt"))
}

/// The `<bsdf>` elements a scene uses as materials (top level or inside shapes), each once; wrappers
/// report their own children.
fn materials(
    obj: &plt_xml::Object,
    seen: &mut Vec<usize>,
    out: &mut Vec<std::sync::Arc<plt_xml::Object>>,
) {
    for p in obj.props.iter() {
        if let plt_xml::Value::Object(o) = &p.value {
            if o.kind == plt_xml::ObjectKind::Bsdf {
                let key = std::sync::Arc::as_ptr(o) as usize;
                if !seen.contains(&key) {
                    seen.push(key);
                    out.push(o.clone());
                }
            } else {
                materials(o, seen, out);
            }
        }
    }
}

/// The materials built from glTF files' own materials (they are not in the XML tree), each once.
fn gltf_materials(
    root: &plt_xml::Object,
    seen: &mut Vec<usize>,
    out: &mut Vec<std::sync::Arc<plt_xml::Object>>,
) -> anyhow::Result<()> {
    let top = root.props.objects(plt_xml::ObjectKind::Shape);
    let mut cache = plt_materials::BuildCache::new();
    let loaded = plt_render::scene_shapes::SceneShapes::load(&top, &mut cache)?;
    for (shape, bsdf) in loaded.objects.iter().zip(&loaded.bsdf_objects) {
        let key = std::sync::Arc::as_ptr(bsdf) as usize;
        if shape.plugin_type == "gltf" && !seen.contains(&key) {
            seen.push(key);
            out.push(bsdf.clone());
        }
    }
    Ok(())
}

/// The facts besides the materials that decide `model = auto` (as the render takes them).
fn scene_facts(root: &plt_xml::Object) -> plt_materials::wave::model::SceneFacts {
    let max_depth = root
        .props
        .objects(plt_xml::ObjectKind::Integrator)
        .first()
        .and_then(|i| i.props.int("maxDepth", -1).ok())
        .unwrap_or(-1) as i32;
    plt_render::scene_wave::scene_facts(root, max_depth)
}

/// `plt check --integrator bdpt_plt`: the scene is checked as it is, then every material's wave BSDF
/// is built and one line per mapped plugin printed (`scene.xml:12:5 roughconductor → gaussian
/// conductor, q = …`).
fn run_wave(args: &SceneArgs) -> anyhow::Result<ExitCode> {
    let classical = SceneArgs {
        integrator: None,
        ..args.clone()
    };
    load(&classical)?;
    let options = plt_xml::LoadOptions {
        defines: args.defines.clone(),
        integrator_override: None,
    };
    let tree = plt_xml::load_file(&args.scene, &options)?;
    let mut found = Vec::new();
    let mut seen = Vec::new();
    materials(&tree.root, &mut seen, &mut found);
    gltf_materials(&tree.root, &mut seen, &mut found)?;
    let refs: Vec<&plt_xml::Object> = found.iter().map(|o| o.as_ref()).collect();
    let sigma2_min_um2 = tree
        .root
        .props
        .objects(plt_xml::ObjectKind::Integrator)
        .first()
        .filter(|i| i.props.has("sigma2_min_um"))
        .and_then(|i| i.props.float("sigma2_min_um", 0.0).ok());
    let settings = plt_render::scene_wave::wave_settings(&tree.root, sigma2_min_um2);
    for line in plt_materials::wave::describe(&refs, &settings)? {
        println!("{line}");
    }
    let choice = plt_materials::wave::model::choose(&refs, scene_facts(&tree.root));
    let forced = tree
        .root
        .props
        .objects(plt_xml::ObjectKind::Integrator)
        .first()
        .filter(|i| is_wave_integrator(Some(i.plugin_type.as_str())))
        .and_then(|i| i.props.string("model", "auto").ok())
        .filter(|m| m != "auto");
    match forced {
        Some(m) => println!("model {m} (forced by the integrator; auto would choose {choice})"),
        None => println!("model (auto) {choice}"),
    }
    println!(
        "{}: ok under bdpt_plt's materials — {} materials (σ²_min = {:.3e} m²)",
        args.scene.display(),
        found.len(),
        settings.sigma2_min_m2
    );
    Ok(ExitCode::SUCCESS)
}

pub fn run(args: &SceneArgs) -> anyhow::Result<ExitCode> {
    if is_wave_integrator(args.integrator.as_deref()) || scene_names_wave_integrator(args) {
        return run_wave(args);
    }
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
