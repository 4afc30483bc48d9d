//! Mitsuba 0.6's shape conventions: position, orientation (incl. flipNormals), uv, area.

use super::*;
use crate::Ray;
use glam::{DQuat, Vec2, Vec3};
use std::f32::consts::PI;

/// Single-precision hit points and normals: agreement to 1e-5 (a few ulps at |p| ≤ 10).
const EPS: f32 = 1e-5;

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < EPS * (1.0 + b.length())
}

fn hit(shape: ShapeGeometry, o: Vec3, d: Vec3) -> Option<crate::Hit> {
    geom(vec![shape]).intersect(&Ray::new(o, d))
}

#[test]
fn rectangle_is_the_unit_square_facing_z_with_mitsuba_uv() {
    let r = load("rectangle", vec![]);
    assert!((r.area() - 4.0).abs() < EPS);
    let h = hit(r, Vec3::new(0.2, -0.3, 5.0), -Vec3::Z).unwrap();
    assert!(close(h.p, Vec3::new(0.2, -0.3, 0.0)) && (h.t - 5.0).abs() < EPS);
    assert!(close(h.ng, Vec3::Z) && close(h.ns, Vec3::Z));
    // uv = ((x + 1) / 2, (y + 1) / 2), dpdu along +x.
    assert!((h.uv - Vec2::new(0.6, 0.35)).length() < EPS, "{}", h.uv);
    assert!(h.dpdu.normalize().dot(Vec3::X) > 1.0 - EPS);
    // Both sides are hit; outside [-1,1]² is not.
    assert!(hit(
        load("rectangle", vec![]),
        Vec3::new(0.2, 0.3, -5.0),
        Vec3::Z
    )
    .is_some());
    assert!(hit(
        load("rectangle", vec![]),
        Vec3::new(1.01, 0.3, 5.0),
        -Vec3::Z
    )
    .is_none());
    let f = load("rectangle", vec![("flipNormals", Value::Boolean(true))]);
    assert!(close(
        hit(f, Vec3::new(0.0, 0.0, 1.0), -Vec3::Z).unwrap().ng,
        -Vec3::Z
    ));
}

#[test]
fn rectangle_transform_and_mirror_follow_the_normal_transform() {
    let m = DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2)
        * DMat4::from_scale(DVec3::new(2.0, 3.0, 1.0));
    let r = load("rectangle", vec![("toWorld", tf(m))]);
    assert!((r.area() - 24.0).abs() < 1e-4);
    // Rotating +z by 90° about x gives −y.
    let h = hit(r, Vec3::new(0.5, -4.0, 0.5), Vec3::Y).unwrap();
    assert!(close(h.ng, -Vec3::Y), "{}", h.ng);
    // A mirror in x keeps M⁻ᵀ z = +z (Mitsuba's normal ignores the winding); a mirror in z flips it.
    let mx = load(
        "rectangle",
        vec![("toWorld", tf(DMat4::from_scale(DVec3::new(-1.0, 1.0, 1.0))))],
    );
    assert!(close(hit(mx, Vec3::Z, -Vec3::Z).unwrap().ng, Vec3::Z));
    let mz = load(
        "rectangle",
        vec![("toWorld", tf(DMat4::from_scale(DVec3::new(1.0, 1.0, -1.0))))],
    );
    assert!(close(hit(mz, Vec3::Z, -Vec3::Z).unwrap().ng, -Vec3::Z));
}

#[test]
fn cube_spans_minus_one_to_one_with_outward_normals() {
    let c = load("cube", vec![]);
    assert!((c.area() - 24.0).abs() < 1e-4);
    let g = geom(vec![c]);
    for axis in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
        let side = Vec3::new(0.13, -0.21, 0.37) * (Vec3::ONE - axis.abs());
        let h = g.intersect(&Ray::new(axis * 5.0 + side, -axis)).unwrap();
        assert!(close(h.p, axis + side), "{} vs {}", h.p, axis + side);
        assert!(
            close(h.ng, axis) && close(h.ns, axis),
            "{axis}: {} {}",
            h.ng,
            h.ns
        );
        assert!(h.uv.min_element() >= 0.0 && h.uv.max_element() <= 1.0);
        // From inside, the same outward normal.
        let hi = g.intersect(&Ray::new(side, axis)).unwrap();
        assert!(close(hi.ng, axis));
    }
    let f = geom(vec![load(
        "cube",
        vec![("flipNormals", Value::Boolean(true))],
    )]);
    let h = f
        .intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z))
        .unwrap();
    assert!(close(h.ng, -Vec3::Z) && close(h.ns, -Vec3::Z));
}

#[test]
fn disk_has_unit_radius_faces_z_and_uses_polar_uv() {
    let d = load("disk", vec![]);
    assert!((d.area() - PI).abs() < EPS);
    let h = hit(d, Vec3::new(0.3, 0.4, 2.0), -Vec3::Z).unwrap();
    assert!(close(h.p, Vec3::new(0.3, 0.4, 0.0)) && close(h.ng, Vec3::Z));
    let uv = Vec2::new(0.5, 0.4f32.atan2(0.3) / (2.0 * PI));
    assert!((h.uv - uv).length() < EPS, "{} vs {uv}", h.uv);
    assert!(hit(load("disk", vec![]), Vec3::new(0.72, 0.72, 2.0), -Vec3::Z).is_none());
    let f = load("disk", vec![("flipNormals", Value::Boolean(true))]);
    assert!(close(
        hit(f, Vec3::new(0.0, 0.0, 1.0), -Vec3::Z).unwrap().ng,
        -Vec3::Z
    ));
    let s = load(
        "disk",
        vec![("toWorld", tf(DMat4::from_scale(DVec3::splat(2.0))))],
    );
    assert!((s.area() - 4.0 * PI).abs() < 1e-4);
    assert!(hit(s, Vec3::new(1.9, 0.0, 1.0), -Vec3::Z).is_some());
}

#[test]
fn sphere_center_radius_and_to_world_agree_with_mitsuba() {
    let s = load(
        "sphere",
        vec![("center", pt(1.0, 2.0, 3.0)), ("radius", Value::Float(2.0))],
    );
    assert!((s.area() - 16.0 * PI).abs() < 1e-3);
    let h = hit(s, Vec3::new(10.0, 2.0, 3.0), -Vec3::X).unwrap();
    assert!(close(h.p, Vec3::new(3.0, 2.0, 3.0)) && close(h.ng, Vec3::X));
    // φ = 0, θ = π/2: uv = (0, 0.5); dpdu along +y (increasing φ).
    assert!((h.uv - Vec2::new(0.0, 0.5)).length() < EPS, "{}", h.uv);
    assert!(h.dpdu.normalize().dot(Vec3::Y) > 1.0 - EPS);
    // From inside, the normal still points outwards; flipNormals turns it.
    let hi = hit(load("sphere", vec![]), Vec3::ZERO, Vec3::Z).unwrap();
    assert!(close(hi.ng, Vec3::Z) && (hi.uv.y).abs() < 1e-3);
    let f = load("sphere", vec![("flipNormals", Value::Boolean(true))]);
    assert!(close(
        hit(f, Vec3::new(0.0, 0.0, 5.0), -Vec3::Z).unwrap().ng,
        -Vec3::Z
    ));
    // The two equivalent declarations of Mitsuba's documentation.
    let a = load(
        "sphere",
        vec![(
            "toWorld",
            tf(DMat4::from_translation(DVec3::X) * DMat4::from_scale(DVec3::splat(2.0))),
        )],
    );
    let b = load(
        "sphere",
        vec![("center", pt(1.0, 0.0, 0.0)), ("radius", Value::Float(2.0))],
    );
    let (ShapeGeometry::Sphere(a), ShapeGeometry::Sphere(b)) = (a, b) else {
        panic!()
    };
    assert!(close(a.center, b.center) && (a.radius - b.radius).abs() < EPS);
    // With both, Mitsuba removes toWorld's scale before applying center: M(center / s).
    let c = load(
        "sphere",
        vec![
            ("center", pt(1.0, 0.0, 0.0)),
            ("toWorld", tf(DMat4::from_scale(DVec3::splat(2.0)))),
        ],
    );
    let ShapeGeometry::Sphere(c) = c else {
        panic!()
    };
    assert!(close(c.center, Vec3::X) && (c.radius - 2.0).abs() < EPS);
}

#[test]
fn cylinder_is_open_with_outward_normals_and_mitsuba_uv() {
    let c = load("cylinder", vec![]);
    assert!((c.area() - 2.0 * PI).abs() < 1e-4);
    let g = geom(vec![c]);
    let h = g
        .intersect(&Ray::new(Vec3::new(5.0, 0.0, 0.25), -Vec3::X))
        .unwrap();
    assert!(
        close(h.p, Vec3::new(1.0, 0.0, 0.25)) && close(h.ng, Vec3::X),
        "{} {}",
        h.p,
        h.ng
    );
    assert!((h.uv - Vec2::new(0.0, 0.25)).length() < EPS, "{}", h.uv);
    // No end caps: a ray along the axis passes; beyond the ends it misses.
    assert!(g
        .intersect(&Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z))
        .is_none());
    assert!(g
        .intersect(&Ray::new(Vec3::new(5.0, 0.0, 1.01), -Vec3::X))
        .is_none());
    // From inside the normal points outwards (towards the ray direction).
    let hi = g
        .intersect(&Ray::new(Vec3::new(0.0, 0.0, 0.5), Vec3::Y))
        .unwrap();
    assert!(close(hi.ng, Vec3::Y));
    // p0/p1/radius and toWorld.
    let q = DQuat::from_rotation_z(0.3);
    let c = load(
        "cylinder",
        vec![
            ("p0", pt(0.0, 0.0, 0.0)),
            ("p1", pt(0.0, 2.0, 0.0)),
            ("radius", Value::Float(0.5)),
            ("toWorld", tf(DMat4::from_quat(q))),
            ("flipNormals", Value::Boolean(true)),
        ],
    );
    assert!((c.area() - 2.0 * PI).abs() < 1e-4);
    let axis = (q * DVec3::Y).as_vec3();
    let side = (q * DVec3::X).as_vec3();
    let h = hit(c, axis + side * 5.0, -side).unwrap();
    assert!(
        close(h.p, axis + side * 0.5) && close(h.ng, -side),
        "{} {}",
        h.p,
        h.ng
    );
    assert!((h.uv.y - 0.5).abs() < EPS);
}

#[test]
fn load_shape_reads_geometry_only() {
    // The nested <bsdf> stays unread (the renderer takes it); a misspelt parameter stays unused.
    let bsdf = Object {
        kind: ObjectKind::Bsdf,
        plugin_type: "diffuse".into(),
        id: None,
        props: Properties::new("diffuse", Location::synthetic("test")),
        location: Location::synthetic("test"),
    };
    let o = obj_at(
        "sphere",
        vec![
            ("radius", Value::Float(2.0)),
            ("", Value::Object(Arc::new(bsdf))),
            ("flipNormal", Value::Boolean(true)),
        ],
    );
    load_shape(&o).unwrap();
    let unused = o.props.unused();
    assert_eq!(unused.len(), 2, "{unused:?}");
    assert!(
        unused.iter().any(|u| u.contains("bsdf"))
            && unused.iter().any(|u| u.contains("flipNormal"))
    );
}

/// ∂p/∂v by finite differences of the hit point along a small change of the ray: for two rays
/// whose hits differ by (Δu, Δv), Δp ≈ dpdu Δu + dpdv Δv.
fn check_tangents(shape: impl Fn() -> ShapeGeometry, o: Vec3, d: Vec3, offset: Vec3) {
    let a = hit(shape(), o, d).unwrap();
    let b = hit(shape(), o + offset, d).unwrap();
    let (du, dv) = (b.uv.x - a.uv.x, b.uv.y - a.uv.y);
    let predicted = a.dpdu * du + a.dpdv * dv;
    let actual = b.p - a.p;
    assert!(
        (predicted - actual).length() < 0.02 * actual.length(),
        "predicted {predicted} vs actual {actual} (Δuv {du}, {dv})"
    );
    assert!(a.dpdu.dot(a.ng).abs() < 1e-4 * a.dpdu.length());
    assert!(a.dpdv.dot(a.ng).abs() < 1e-4 * a.dpdv.length());
}

#[test]
fn dpdu_and_dpdv_are_the_derivatives_of_the_parameterisation() {
    let off = Vec3::new(0.003, 0.002, 0.0);
    check_tangents(
        || load("rectangle", vec![]),
        Vec3::new(0.2, -0.3, 5.0),
        -Vec3::Z,
        off,
    );
    check_tangents(
        || load("disk", vec![]),
        Vec3::new(0.4, 0.3, 5.0),
        -Vec3::Z,
        off,
    );
    check_tangents(
        || load("sphere", vec![]),
        Vec3::new(0.3, 0.2, 5.0),
        -Vec3::Z,
        off,
    );
    let side = Vec3::new(0.0, 0.002, 0.003);
    check_tangents(
        || load("cylinder", vec![]),
        Vec3::new(5.0, 0.2, 0.5),
        -Vec3::X,
        side,
    );
    // cube faces are meshes with per-face uv
    check_tangents(
        || load("cube", vec![]),
        Vec3::new(0.2, 0.3, 5.0),
        -Vec3::Z,
        off,
    );
}
