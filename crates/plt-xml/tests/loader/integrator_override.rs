//! `--integrator TYPE` (LoadOptions::integrator_override).

use crate::{error, first, scene, try_load};
use plt_xml::{load_file, LoadOptions, ObjectKind, Value};
use std::fs;

fn with(t: &str) -> LoadOptions {
    LoadOptions {
        defines: Vec::new(),
        integrator_override: Some(t.to_string()),
    }
}

/// (type, maxDepth, rrDepth, number of properties) of the only integrator.
fn integrator(xml: &str, options: &LoadOptions) -> (String, Option<i64>, Option<i64>, usize) {
    let tree = try_load(xml, options).unwrap_or_else(|e| panic!("{e}"));
    let all = tree.find(ObjectKind::Integrator);
    assert_eq!(all.len(), 1, "{all:?}");
    let i = &all[0];
    (
        i.plugin_type.clone(),
        i.props.int_opt("maxDepth").unwrap(),
        i.props.int_opt("rrDepth").unwrap(),
        i.props.iter().count(),
    )
}

#[test]
fn replaces_the_integrator_keeping_its_depths() {
    let xml = scene(
        r#"<integrator type="bdpt">
  <integer name="maxDepth" value="6"/>
  <integer name="rrDepth" value="4"/>
  <boolean name="lightImage" value="true"/>
</integrator>
<shape type="cube"/>"#,
    );
    assert_eq!(
        integrator(&xml, &with("path")),
        ("path".into(), Some(6), Some(4), 2)
    );
    assert_eq!(integrator(&xml, &LoadOptions::default()).0, "bdpt");
}

#[test]
fn depth_comes_from_the_first_nested_integrator() {
    // mitsuba-sponza: irrcache wrapping photonmapper with maxDepth 32.
    let xml = scene(
        r#"<integrator type="irrcache">
  <integer name="resolution" value="6"/>
  <integrator type="photonmapper"><integer name="maxDepth" value="32"/></integrator>
  <integrator type="path"><integer name="maxDepth" value="5"/></integrator>
</integrator>"#,
    );
    assert_eq!(
        integrator(&xml, &with("path")),
        ("path".into(), Some(32), None, 1)
    );
}

#[test]
fn direct_becomes_max_depth_two() {
    let xml = scene(
        r#"<integrator type="direct"><integer name="emitterSamples" value="4"/></integrator>"#,
    );
    assert_eq!(
        integrator(&xml, &with("path")),
        ("path".into(), Some(2), None, 1)
    );
}

#[test]
fn a_scene_without_integrator_gets_one() {
    let xml = scene(r#"<shape type="cube"/>"#);
    assert_eq!(
        integrator(&xml, &with("bdpt")),
        ("bdpt".into(), None, None, 0)
    );
    let tree = try_load(&xml, &LoadOptions::default()).unwrap();
    assert!(tree.find(ObjectKind::Integrator).is_empty());
}

#[test]
fn the_replaced_integrators_params_are_never_substituted() {
    // Undefined "$budget" inside the integrator: an error unless it is replaced.
    let xml = scene(
        r#"<default name="maxDepth" value="3"/>
<integrator type="$kind">
  <integer name="maxDepth" value="$maxDepth"/>
  <integer name="budget" value="$budget"/>
</integrator>"#,
    );
    let m = error(&xml);
    assert!(m.contains("\"$kind\"") || m.contains("\"$budget\""), "{m}");
    assert_eq!(
        integrator(&xml, &with("path")),
        ("path".into(), Some(3), None, 1)
    );
    let mut o = with("path");
    o.defines.push(("maxDepth".into(), "12".into()));
    assert_eq!(integrator(&xml, &o).1, Some(12));
}

#[test]
fn an_included_integrator_is_replaced_too() {
    // The shape of sdmm-cornell-box: the integrator file is chosen by $integrator, has bare
    // scene-level properties and references a parameter nobody defines.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    fs::create_dir_all(d.join("_integrators")).unwrap();
    fs::create_dir_all(d.join("box")).unwrap();
    fs::write(
        d.join("box/scene.xml"),
        r#"<scene version="0.6.0">
  <default name="maxDepth" value="2"/>
  <default name="integrator" value="guided"/>
  <include filename="../_integrators/$integrator.xml"/>
  <shape type="cube"/>
</scene>"#,
    )
    .unwrap();
    fs::write(
        d.join("_integrators/guided.xml"),
        r#"<scene version="0.6.0">
  <integer name="maxDepth" value="10"/>
  <integrator type="guided">
    <integer name="maxDepth" value="$maxDepth"/>
    <integer name="rrDepth" value="$maxDepth"/>
    <integer name="samplesPerIteration" value="$samplesPerIteration"/>
  </integrator>
</scene>"#,
    )
    .unwrap();
    let path = d.join("box/scene.xml");
    let e = load_file(&path, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("guided.xml:6:") && e.contains("$samplesPerIteration"),
        "{e}"
    );

    let tree = load_file(&path, &with("path")).unwrap();
    let i = first(&tree, ObjectKind::Integrator);
    assert_eq!(i.plugin_type, "path");
    assert_eq!(i.props.int_opt("maxDepth").unwrap(), Some(2));
    assert_eq!(i.props.int_opt("rrDepth").unwrap(), Some(2));
    // The replacement points at the replaced element.
    assert!(i.location.file.ends_with("_integrators/guided.xml") && i.location.line == 3);
    // The included file's bare maxDepth stays a warned-about scene property.
    assert!(tree
        .warnings
        .iter()
        .any(|w| w.contains("guided.xml:2:") && w.contains("maxDepth")));
    assert!(matches!(
        tree.root.props.get("maxDepth").unwrap().value,
        Value::Integer(10)
    ));
}

#[test]
fn the_replacement_keeps_the_id() {
    let xml = scene(r#"<integrator type="$t" id="main"/><alias id="main" as="other"/>"#);
    let tree = try_load(&xml, &with("path")).unwrap();
    assert_eq!(
        first(&tree, ObjectKind::Integrator).id.as_deref(),
        Some("main")
    );
}

#[test]
fn the_integrator_s_own_type_keeps_every_setting() {
    // A bdpt_plt scene rendered with `--integrator bdpt_plt` (or its alias `plt`) keeps its
    // spectralSamples and sceneUnit: replacing it would silently render another scene.
    let xml = scene(
        r#"<integrator type="bdpt_plt">
  <integer name="maxDepth" value="6"/>
  <integer name="spectralSamples" value="4"/>
  <float name="sceneUnit" value="0.05"/>
</integrator>
<shape type="cube"/>"#,
    );
    for t in ["bdpt_plt", "plt", "BDPT_PLT"] {
        assert_eq!(
            integrator(&xml, &with(t)),
            ("bdpt_plt".into(), Some(6), None, 3),
            "--integrator {t}"
        );
    }
    // Another type is still a replacement that keeps only the depths.
    assert_eq!(
        integrator(&xml, &with("bdpt")),
        ("bdpt".into(), Some(6), None, 1)
    );
}
