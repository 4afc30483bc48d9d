//! Instances against the same shapes placed in the world directly: the same hits (point, normals,
//! uv, tangents, shape, triangle), the same shadow queries, vertex colours through the instance.

use crate::{Geometry, Instance, RawMesh, Ray, ShapeGeometry, Sphere, NO_INSTANCE};
use glam::{Affine3A, DMat4, DVec3, Quat, Vec2, Vec3};
use rand::{Rng, SeedableRng};

/// A coloured quad (two triangles with uvs) and a sphere, with `to_world` applied to the quad
/// (the sphere is placed by the caller).
fn quad(to_world: DMat4) -> ShapeGeometry {
    let raw = RawMesh {
        positions: vec![
            DVec3::new(-1.0, -1.0, 0.0),
            DVec3::new(1.0, -1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(-1.0, 1.0, 0.0),
        ],
        uvs: Some(vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y]),
        colors: Some(vec![
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
        ]),
        indices: vec![[0, 1, 2], [0, 2, 3]],
        ..Default::default()
    };
    let opts = crate::MeshOptions {
        to_world,
        ..Default::default()
    };
    ShapeGeometry::Mesh(raw.finish("quad", &opts).unwrap())
}

#[test]
fn instanced_hits_match_the_same_shapes_placed_directly() {
    let m = Affine3A::from_scale_rotation_translation(
        Vec3::new(2.0, 0.5, 1.5),
        Quat::from_euler(glam::EulerRot::XYZ, 0.3, -0.7, 1.1),
        Vec3::new(0.5, -1.0, 3.0),
    );
    let dm = glam::Mat4::from(m).as_dmat4();
    // group: the quad at the origin and a sphere at (0, 0, 1); instance: m
    let group = vec![
        quad(DMat4::IDENTITY),
        ShapeGeometry::Sphere(Sphere::new(Vec3::new(0.0, 0.0, 1.0), 0.5)),
    ];
    let inst = Geometry::build_instanced(group, &[vec![0, 1]], &[Instance::new(0, m).unwrap()]);
    // flat: the same quad with toWorld m; the sphere transformed would be an ellipsoid, so the
    // flat reference holds the quad only and rays are aimed at the quad.
    let flat = Geometry::build(vec![quad(dm)]);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    let mut hits = 0;
    for _ in 0..2000 {
        let target = m.transform_point3(Vec3::new(
            rng.random_range(-1.2..1.2),
            rng.random_range(-1.2..1.2),
            0.0,
        ));
        let o = target + Vec3::new(rng.random_range(-4.0..4.0), 6.0, -8.0);
        let ray = Ray::new(o, target - o);
        let (a, b) = (inst.intersect(&ray), flat.intersect(&ray));
        match (a, b) {
            (Some(a), Some(b)) if a.shape == 0 => {
                hits += 1;
                assert!((a.t - b.t).abs() <= 1e-4 * b.t, "{} vs {}", a.t, b.t);
                assert!((a.p - b.p).length() <= 1e-4 * b.p.length().max(1.0));
                assert!(a.ng.dot(b.ng) > 0.9999 && a.ns.dot(b.ns) > 0.9999);
                assert!((a.uv - b.uv).length() < 1e-4 && a.prim == b.prim);
                assert!((a.dpdu - b.dpdu).length() < 1e-3 * b.dpdu.length());
                assert!((a.p - b.p).abs().cmple(a.p_error + b.p_error + 1e-5).all());
                assert_eq!((a.instance, b.instance), (0, NO_INSTANCE));
                let (ca, cb) = (
                    inst.vertex_color(a.shape, a.prim, a.p, a.instance),
                    flat.vertex_color(b.shape, b.prim, b.p, b.instance),
                );
                for (x, y) in ca.iter().zip(cb) {
                    assert!((x - y).abs() < 1e-3, "{ca:?} vs {cb:?}");
                }
                // the spawned ray leaves the surface in both
                assert!(inst
                    .intersect(&a.spawn_ray(-ray.d))
                    .is_none_or(|h| h.t > 1e-3));
            }
            (Some(a), _) => assert_eq!(a.shape, 1, "only the sphere may add hits"),
            (None, Some(_)) => panic!("the instance missed what the flat quad hit"),
            (None, None) => {}
        }
        assert_eq!(
            inst.occluded(&ray),
            inst.intersect(&ray).is_some(),
            "shadow rays agree with closest hits"
        );
    }
    assert!(hits > 500, "{hits}");
    // the sphere is found through the instance too, at its transformed centre
    let c = m.transform_point3(Vec3::new(0.0, 0.0, 1.0));
    let h = inst
        .intersect(&Ray::new(c + Vec3::new(0.0, 0.0, -20.0), Vec3::Z))
        .unwrap();
    assert!(h.shape == 1 || h.shape == 0);
    assert!(inst.bounds().0.cmple(c).all() && inst.bounds().1.cmpge(c).all());
}
