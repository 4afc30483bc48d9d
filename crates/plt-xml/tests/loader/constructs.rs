//! Every construct of the format loads into the expected tree.

use crate::{first, load, scene};
use glam::DVec3;
use plt_xml::{ObjectKind, Value};
use std::sync::Arc;

#[test]
fn every_object_kind_with_type_id_and_name() {
    let tree = load(&scene(
        r#"<integrator type="path" id="int"/>
<sensor type="perspective">
  <film type="hdrfilm"><rfilter type="gaussian"/></film>
  <sampler type="independent"/>
</sensor>
<texture type="checkerboard" id="tex"/>
<shape type="Sphere" id="ball">
  <bsdf type="diffuse" name="bsdf"><texture type="bitmap" name="reflectance"/></bsdf>
  <emitter type="area"/>
  <subsurface type="dipole"/>
</shape>
<phase type="hg"/>"#,
    ));
    assert_eq!(tree.version, "0.6.0");
    assert_eq!(tree.root.kind, ObjectKind::Scene);
    let kinds = [
        (ObjectKind::Integrator, "path"),
        (ObjectKind::Sensor, "perspective"),
        (ObjectKind::Film, "hdrfilm"),
        (ObjectKind::RFilter, "gaussian"),
        (ObjectKind::Sampler, "independent"),
        (ObjectKind::Emitter, "area"),
        (ObjectKind::Subsurface, "dipole"),
        (ObjectKind::Phase, "hg"),
        (ObjectKind::Bsdf, "diffuse"),
        // Mitsuba 0.6 lower-cases plugin types.
        (ObjectKind::Shape, "sphere"),
    ];
    for (kind, t) in kinds {
        let all = tree.find(kind);
        assert_eq!(all.len(), 1, "{kind:?}");
        assert_eq!(all[0].plugin_type, t);
    }
    assert_eq!(tree.find(ObjectKind::Texture).len(), 2);
    assert_eq!(tree.find(ObjectKind::Scene).len(), 1);
    let shape = first(&tree, ObjectKind::Shape);
    assert_eq!(shape.id.as_deref(), Some("ball"));
    assert_eq!(shape.location.line, 8);
    let bsdf = shape.props.object("bsdf").expect("named nested bsdf");
    assert_eq!(bsdf.kind, ObjectKind::Bsdf);
    assert_eq!(
        bsdf.props.object("reflectance").unwrap().plugin_type,
        "bitmap"
    );
    assert_eq!(shape.props.objects(ObjectKind::Emitter).len(), 1);
    assert!(tree.warnings.is_empty(), "{:?}", tree.warnings);
}

#[test]
fn scalar_vector_and_string_properties() {
    let tree = load(&scene(
        r#"<shape type="x">
  <integer name="i" value="-42"/>
  <float name="f" value="1.5e-3"/>
  <boolean name="b" value="true"/>
  <string name="s" value="a &amp; b"/>
  <point name="p" x="1" y="2" z="3"/>
  <point name="q" value="4, 5 6"/>
  <vector name="v" x="0" y="-1" z="0.5"/>
</shape>"#,
    ));
    let p = &first(&tree, ObjectKind::Shape).props;
    assert_eq!(p.int("i", 0).unwrap(), -42);
    assert_eq!(p.float("f", 0.0).unwrap(), 1.5e-3);
    assert!(p.bool("b", false).unwrap());
    assert_eq!(p.string("s", "").unwrap(), "a & b");
    assert_eq!(
        p.point("p", DVec3::ZERO).unwrap(),
        DVec3::new(1.0, 2.0, 3.0)
    );
    assert_eq!(
        p.point("q", DVec3::ZERO).unwrap(),
        DVec3::new(4.0, 5.0, 6.0)
    );
    assert!(
        matches!(p.get("v").unwrap().value, Value::Vector(v) if v == DVec3::new(0.0, -1.0, 0.5))
    );
    assert_eq!(p.get("i").unwrap().location.line, 3);
    assert!(p.unused().is_empty());
}

#[test]
fn ref_resolves_to_the_same_object_with_or_without_a_name() {
    let tree = load(&scene(
        r#"<bsdf type="diffuse" id="white"/>
<texture type="checkerboard" id="checks"/>
<bsdf type="diffuse" id="floor"><ref name="reflectance" id="checks"/></bsdf>
<shape type="cube"><ref id="white"/></shape>
<shape type="cube"><ref name="bsdf" id="white"/></shape>
<shape type="cube"><ref id="floor"/></shape>"#,
    ));
    let shapes = tree.find(ObjectKind::Shape);
    assert_eq!(shapes.len(), 3);
    let a = shapes[0].props.objects(ObjectKind::Bsdf)[0];
    let b = shapes[1].props.object("bsdf").unwrap();
    assert!(Arc::ptr_eq(a, b));
    assert_eq!(a.id.as_deref(), Some("white"));
    let floor = shapes[2].props.objects(ObjectKind::Bsdf)[0];
    assert_eq!(
        floor.props.object("reflectance").unwrap().plugin_type,
        "checkerboard"
    );
    // Referenced objects are listed once by find.
    assert_eq!(tree.find(ObjectKind::Bsdf).len(), 2);
    assert_eq!(tree.find(ObjectKind::Texture).len(), 1);
}

#[test]
fn alias_and_null() {
    let tree = load(&scene(
        r#"<bsdf type="diffuse" id="a"/>
<alias id="a" as="b"/>
<null id="nothing"/>
<alias id="nothing" as="nothing2"/>
<shape type="cube"><ref id="b"/><ref id="nothing"/><ref id="nothing2"/></shape>"#,
    ));
    let shape = first(&tree, ObjectKind::Shape);
    let bsdfs = shape.props.objects(ObjectKind::Bsdf);
    assert_eq!(bsdfs.len(), 1, "the null refs add nothing");
    assert_eq!(bsdfs[0].id.as_deref(), Some("a"));
    assert_eq!(shape.props.iter().count(), 1);
}

#[test]
fn bare_scene_properties_are_kept_with_a_warning() {
    let tree = load(&scene(r#"<integer name="maxDepth" value="10"/>"#));
    assert_eq!(tree.warnings.len(), 1);
    let w = &tree.warnings[0];
    assert!(
        w.starts_with("test.xml:2:1:") && w.contains("maxDepth") && w.contains("<scene>"),
        "{w}"
    );
    assert_eq!(tree.root.props.int("maxDepth", 0).unwrap(), 10);
    assert!(tree.unused_warnings().is_empty(), "already warned about");
}

#[test]
fn unreferenced_medium_is_a_warning_and_dropped() {
    let tree = load(&scene(
        r#"<medium type="homogeneous" id="fog"><float name="scale" value="0.01"/></medium>
<shape type="cube"/>"#,
    ));
    assert!(tree.find(ObjectKind::Medium).is_empty());
    assert_eq!(tree.warnings.len(), 1);
    let w = &tree.warnings[0];
    assert!(
        w.starts_with("test.xml:2:1:") && w.contains("\"fog\"") && w.contains("never referenced"),
        "{w}"
    );
}

#[test]
fn unused_warnings_cover_the_whole_tree() {
    let tree = load(&scene(
        r#"<bsdf type="diffuse" id="white"><float name="alpah" value="1"/></bsdf>
<bsdf type="diffuse" id="lonely"/>
<shape type="cube">
  <ref id="white"/>
  <float name="radius" value="2"/>
  <bsdf type="dielectric" name="unread"><float name="intIOR" value="1.5"/></bsdf>
</shape>"#,
    ));
    let shape = first(&tree, ObjectKind::Shape);
    assert_eq!(shape.props.float("radius", 1.0).unwrap(), 2.0);
    let _ = tree.root.props.objects(ObjectKind::Shape);
    let _ = shape.props.object(""); // the unnamed ref
    let w = tree.unused_warnings();
    // The referenced bsdf's unread "alpah", the unreferenced top-level bsdf, and the unread nested
    // bsdf (once, not its contents).
    assert_eq!(w.len(), 3, "{w:#?}");
    assert!(
        w.iter()
            .any(|m| m.starts_with("test.xml:2:") && m.contains("\"alpah\"")),
        "{w:#?}"
    );
    assert!(
        w.iter()
            .any(|m| m.starts_with("test.xml:3:1:") && m.contains("bsdf")),
        "{w:#?}"
    );
    assert!(
        w.iter()
            .any(|m| m.starts_with("test.xml:7:") && m.contains("\"unread\"")),
        "{w:#?}"
    );
}

#[test]
fn version_is_kept_and_new_versions_warn() {
    assert_eq!(load("<scene version=\"0.5.0\"/>").version, "0.5.0");
    let tree = load("<scene version=\"3.0.0\"/>");
    assert!(
        tree.warnings.iter().any(|w| w.contains("3.0.0")),
        "{:?}",
        tree.warnings
    );
}

#[test]
fn stray_text_is_a_warning() {
    let tree = load(&scene("hello <shape type=\"cube\"/>"));
    assert!(tree
        .warnings
        .iter()
        .any(|w| w.starts_with("test.xml:2:1:") && w.contains("hello")));
}

#[test]
fn xml_namespace_attributes_are_allowed_on_scene() {
    let tree = load(
        r#"<scene version="0.6.0" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="scene.xsd"/>"#,
    );
    assert_eq!(tree.version, "0.6.0");
}
