//! `<include>`: paths relative to the including file, parameters, ids, cycles, depth.

use crate::defines;
use plt_xml::{load_file, LoadOptions, ObjectKind};
use std::fs;
use std::path::Path;

fn write(dir: &Path, name: &str, text: &str) {
    let p = dir.join(name);
    fs::create_dir_all(p.parent().unwrap()).unwrap();
    fs::write(p, text).unwrap();
}

#[test]
fn includes_resolve_relative_to_the_including_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "scenes/main.xml",
        r#"<scene version="0.6.0">
  <default name="part" value="materials"/>
  <include filename="../lib/$part.xml"/>
  <shape type="cube"><ref id="white"/></shape>
  <include filename="../lib/single.xml"/>
</scene>"#,
    );
    // lib/materials.xml includes lib/sub/textures.xml relative to itself.
    write(
        d,
        "lib/materials.xml",
        r#"<scene version="0.6.0">
  <include filename="sub/textures.xml"/>
  <bsdf type="diffuse" id="white"><ref name="reflectance" id="checks"/></bsdf>
</scene>"#,
    );
    write(
        d,
        "lib/sub/textures.xml",
        r#"<scene version="0.6.0"><texture type="checkerboard" id="checks"/></scene>"#,
    );
    // A file whose document element is an object, not a scene.
    write(d, "lib/single.xml", r#"<emitter type="constant"/>"#);
    let tree = load_file(&d.join("scenes/main.xml"), &LoadOptions::default()).unwrap();
    let shape = &tree.find(ObjectKind::Shape)[0];
    let bsdf = shape.props.objects(ObjectKind::Bsdf)[0];
    let tex = bsdf.props.object("reflectance").unwrap();
    assert_eq!(tex.plugin_type, "checkerboard");
    assert!(
        tex.location.file.ends_with("lib/sub/textures.xml"),
        "{}",
        tex.location
    );
    assert_eq!(tree.find(ObjectKind::Emitter).len(), 1);
    // Top-level order: included objects take the place of the <include>.
    let kinds: Vec<_> = tree
        .root
        .props
        .iter()
        .map(|p| p.value.type_name())
        .collect();
    assert_eq!(kinds, ["texture", "bsdf", "shape", "emitter"]);
}

#[test]
fn included_files_see_the_includers_parameters_but_their_defaults_stay_inside() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "main.xml",
        r#"<scene version="0.6.0">
  <default name="depth" value="3"/>
  <include filename="inc.xml"/>
  <sampler type="independent"><integer name="n" value="$inner"/></sampler>
</scene>"#,
    );
    write(
        d,
        "inc.xml",
        r#"<scene version="0.6.0">
  <default name="inner" value="7"/>
  <integrator type="path"><integer name="maxDepth" value="$depth"/></integrator>
</scene>"#,
    );
    let main = d.join("main.xml");
    // Mitsuba 0.6 parses an include with a copy of the parameters: "$inner" is undefined after it.
    let e = load_file(&main, &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("main.xml:4:") && e.contains("\"$inner\""), "{e}");
    let tree = load_file(&main, &defines(&[("inner", "1"), ("depth", "9")])).unwrap();
    let int = &tree.find(ObjectKind::Integrator)[0];
    assert_eq!(int.props.int("maxDepth", 0).unwrap(), 9);
    let s = &tree.find(ObjectKind::Sampler)[0];
    assert_eq!(s.props.int("n", 0).unwrap(), 1);
}

#[test]
fn errors_inside_an_include_name_that_file_and_the_include() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "main.xml",
        "<scene version=\"0.6.0\">\n  <include filename=\"bad.xml\"/>\n</scene>",
    );
    write(
        d,
        "bad.xml",
        "<scene version=\"0.6.0\">\n\n  <float name=\"x\" value=\"nope\"/>\n</scene>",
    );
    let e = load_file(&d.join("main.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("bad.xml:3:3:") && e.contains("\"nope\""), "{e}");
    assert!(
        e.contains("included at") && e.contains("main.xml:2:3"),
        "{e}"
    );

    write(
        d,
        "missing.xml",
        "<scene version=\"0.6.0\">\n<include filename=\"nowhere.xml\"/>\n</scene>",
    );
    let e = load_file(&d.join("missing.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("missing.xml:2:1:") && e.contains("nowhere.xml"),
        "{e}"
    );

    write(
        d,
        "noversion.xml",
        "<scene version=\"0.6.0\"><include filename=\"nv.xml\"/></scene>",
    );
    write(d, "nv.xml", "<scene/>");
    let e = load_file(&d.join("noversion.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("nv.xml:1:1:") && e.contains("version"), "{e}");

    let e = load_file(&d.join("absent.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("absent.xml") && e.contains("cannot read"), "{e}");
}

#[test]
fn include_cycles_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "a.xml",
        "<scene version=\"0.6.0\">\n<include filename=\"sub/b.xml\"/>\n</scene>",
    );
    write(
        d,
        "sub/b.xml",
        "<scene version=\"0.6.0\">\n\n<include filename=\"../a.xml\"/>\n</scene>",
    );
    let e = load_file(&d.join("a.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("b.xml:3:1:") && e.contains("include cycle"),
        "{e}"
    );
    assert!(
        e.contains("a.xml includes") && e.contains("b.xml includes"),
        "{e}"
    );

    write(
        d,
        "self.xml",
        "<scene version=\"0.6.0\"><include filename=\"self.xml\"/></scene>",
    );
    let e = load_file(&d.join("self.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("self.xml:1:24:") && e.contains("include cycle"),
        "{e}"
    );
}

#[test]
fn includes_nest_up_to_32_deep() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // f0 includes f1 includes ... f40; fN is at include depth N.
    for i in 0..40 {
        write(
            d,
            &format!("f{i}.xml"),
            &format!(
                "<scene version=\"0.6.0\"><include filename=\"f{}.xml\"/></scene>",
                i + 1
            ),
        );
    }
    write(
        d,
        "f40.xml",
        "<scene version=\"0.6.0\"><shape type=\"cube\"/></scene>",
    );
    // Starting at f8, the deepest file f40 is at depth 32: fine.
    let tree = load_file(&d.join("f8.xml"), &LoadOptions::default()).unwrap();
    assert_eq!(tree.find(ObjectKind::Shape).len(), 1);
    // From f7 it would be at depth 33.
    let e = load_file(&d.join("f7.xml"), &LoadOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("f39.xml:1:24:") && e.contains("deeper than 32"),
        "{e}"
    );
}

#[test]
fn load_str_resolves_includes_against_its_virtual_path() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "parts/p.xml",
        "<scene version=\"0.6.0\"><shape type=\"cube\"/></scene>",
    );
    let xml = "<scene version=\"0.6.0\"><include filename=\"parts/p.xml\"/></scene>";
    let tree = plt_xml::load_str(
        xml,
        &dir.path().join("virtual.xml"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(tree.find(ObjectKind::Shape).len(), 1);
}

#[test]
fn nested_include_falls_back_to_the_main_scene_directory() {
    // Mitsuba 0.6 resolved every include against the main file's directory.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write(
        d,
        "main.xml",
        r#"<scene version="0.6.0"><include filename="inc/a.xml"/></scene>"#,
    );
    write(
        d,
        "inc/a.xml",
        r#"<scene version="0.6.0"><include filename="inc/b.xml"/></scene>"#,
    );
    write(
        d,
        "inc/b.xml",
        r#"<scene version="0.6.0"><shape type="cube"/></scene>"#,
    );
    let tree = load_file(&d.join("main.xml"), &LoadOptions::default()).unwrap();
    assert_eq!(tree.find(ObjectKind::Shape).len(), 1);
}
