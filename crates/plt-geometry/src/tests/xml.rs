//! Shapes from real XML through `plt_xml`: Mitsuba's documentation examples, and `filename`
//! resolved against the directory of the (included) file that names it.

use super::*;
use crate::Ray;
use glam::Vec3;
use plt_xml::LoadOptions;

fn shapes_of(tree: &plt_xml::SceneTree) -> Vec<ShapeGeometry> {
    tree.root
        .props
        .objects(ObjectKind::Shape)
        .into_iter()
        .map(|o| load_shape(o).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

#[test]
fn mitsuba_documentation_examples() {
    let xml = r#"<scene version="0.6.0">
        <shape type="rectangle">
            <transform name="toWorld">
                <rotate x="1" angle="90"/>
                <scale x="0.4" y="0.3" z="0.2"/>
                <translate y="1" z="0.2"/>
            </transform>
        </shape>
        <shape type="sphere">
            <transform name="toWorld"><scale value="2"/><translate x="1" y="0" z="0"/></transform>
        </shape>
        <shape type="sphere">
            <point name="center" x="1" y="0" z="0"/>
            <float name="radius" value="2"/>
        </shape>
    </scene>"#;
    let tree = plt_xml::load_str(
        xml,
        Path::new("/virtual/scene.xml"),
        &LoadOptions::default(),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let s = shapes_of(&tree);
    // Rectangle: rotated +z → −y (then scaled 0.4 × 0.2 in x, z), centred at (0, 1, 0.2).
    assert!(
        (s[0].area() - 4.0 * 0.4 * 0.2).abs() < 1e-5,
        "{}",
        s[0].area()
    );
    let mut s = s.into_iter();
    let rect = Geometry::build(vec![s.next().unwrap()]);
    let h = rect
        .intersect(&Ray::new(Vec3::new(0.1, -5.0, 0.25), Vec3::Y))
        .unwrap();
    assert!(
        (h.p - Vec3::new(0.1, 1.0, 0.25)).length() < 1e-5 && (h.ng + Vec3::Y).length() < 1e-5,
        "{h:?}"
    );
    let (Some(ShapeGeometry::Sphere(a)), Some(ShapeGeometry::Sphere(b))) = (s.next(), s.next())
    else {
        panic!()
    };
    assert!((a.center - b.center).length() < 1e-6 && (a.radius - b.radius).abs() < 1e-6);
    assert!((a.center - Vec3::X).length() < 1e-6 && (a.radius - 2.0).abs() < 1e-6);
}

#[test]
fn filename_is_relative_to_the_including_file() {
    let d = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(d.path().join("parts/meshes")).unwrap();
    std::fs::write(
        d.path().join("parts/meshes/tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        d.path().join("parts/inc.xml"),
        r#"<scene version="0.6.0"><shape type="obj"><string name="filename" value="meshes/tri.obj"/></shape></scene>"#,
    )
    .unwrap();
    std::fs::write(
        d.path().join("main.xml"),
        r#"<scene version="0.6.0"><include filename="parts/inc.xml"/></scene>"#,
    )
    .unwrap();
    let tree = plt_xml::load_file(&d.path().join("main.xml"), &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let s = shapes_of(&tree);
    assert_eq!(s.len(), 1);
    let ShapeGeometry::Mesh(m) = &s[0] else {
        panic!()
    };
    assert_eq!(m.indices.len(), 1);
}
