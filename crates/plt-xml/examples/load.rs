//! Loads scene files and prints what the loader saw: `cargo run -p plt-xml --example load --
//! scene.xml [-D name=value]... [--integrator TYPE]`.

use plt_xml::{load_file, LoadOptions, ObjectKind};
use std::path::PathBuf;

fn main() {
    let mut options = LoadOptions::default();
    let mut files = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-D" => {
                let d = args.next().unwrap_or_default();
                let (k, v) = d.split_once('=').unwrap_or((&d, ""));
                options.defines.push((k.to_string(), v.to_string()));
            }
            "--integrator" => options.integrator_override = args.next(),
            _ => files.push(PathBuf::from(a)),
        }
    }
    let mut failed = false;
    for f in files {
        match load_file(&f, &options) {
            Ok(tree) => {
                let count = |k| tree.find(k).len();
                let integrators: Vec<String> = tree
                    .find(ObjectKind::Integrator)
                    .iter()
                    .map(|i| {
                        let props: Vec<String> = i
                            .props
                            .iter()
                            .map(|p| format!("{}={:?}", p.name, p.value))
                            .collect();
                        format!("{} {}", i.plugin_type, props.join(" "))
                    })
                    .collect();
                println!(
                    "{}: version {}, integrators {integrators:?}, {} shapes, {} bsdfs, {} emitters, {} textures",
                    f.display(),
                    tree.version,
                    count(ObjectKind::Shape),
                    count(ObjectKind::Bsdf),
                    count(ObjectKind::Emitter),
                    count(ObjectKind::Texture)
                );
                for w in &tree.warnings {
                    println!("  warning: {w}");
                }
            }
            Err(e) => {
                println!("{}: ERROR {e}", f.display());
                failed = true;
            }
        }
    }
    std::process::exit(failed as i32);
}
