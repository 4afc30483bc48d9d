//! The BVH against brute force; watertightness; robust spawning.

use super::*;
use crate::mesh::{MeshOptions, RawMesh};
use crate::{Hit, Ray, TriangleMesh};
use glam::{DQuat, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn rng() -> Pcg64 {
    Pcg64::seed_from_u64(0x5eed)
}

fn rand_vec(r: &mut Pcg64, s: f32) -> Vec3 {
    Vec3::new(
        r.random_range(-s..s),
        r.random_range(-s..s),
        r.random_range(-s..s),
    )
}

/// A soup of random triangles plus every analytic shape.
fn random_scene(r: &mut Pcg64) -> Vec<ShapeGeometry> {
    let mut raw = RawMesh::default();
    for i in 0..600u32 {
        let c = rand_vec(r, 4.0);
        for _ in 0..3 {
            raw.positions.push((c + rand_vec(r, 0.6)).as_dvec3());
        }
        raw.indices.push([3 * i, 3 * i + 1, 3 * i + 2]);
    }
    let soup = raw.finish("soup", &MeshOptions::default()).unwrap();
    vec![
        ShapeGeometry::Mesh(soup),
        load(
            "sphere",
            vec![("center", pt(1.0, 1.0, 1.0)), ("radius", Value::Float(0.7))],
        ),
        load(
            "sphere",
            vec![
                ("center", pt(-2.0, 0.5, 0.0)),
                ("radius", Value::Float(1.3)),
            ],
        ),
        load(
            "disk",
            vec![(
                "toWorld",
                tf(DMat4::from_rotation_x(0.7) * DMat4::from_scale(DVec3::splat(1.5))),
            )],
        ),
        load(
            "cylinder",
            vec![
                ("p0", pt(0.0, -2.0, 0.0)),
                ("p1", pt(1.0, 2.0, 0.5)),
                ("radius", Value::Float(0.4)),
            ],
        ),
        load(
            "cube",
            vec![(
                "toWorld",
                tf(DMat4::from_translation(DVec3::new(2.5, -2.5, 0.0))
                    * DMat4::from_scale(DVec3::splat(0.5))),
            )],
        ),
        load(
            "rectangle",
            vec![(
                "toWorld",
                tf(DMat4::from_translation(DVec3::new(0.0, 0.0, -3.0))
                    * DMat4::from_scale(DVec3::splat(5.0))),
            )],
        ),
    ]
}

#[test]
fn bvh_closest_and_any_hit_equal_brute_force() {
    let mut r = rng();
    let g = geom(random_scene(&mut r));
    let (mut hits, mut n) = (0, 0);
    for i in 0..5000 {
        let o = rand_vec(&mut r, 8.0);
        // Most rays aim into the scene; some are axis-aligned, some have a finite t_max, some
        // unnormalised directions.
        let mut d = (rand_vec(&mut r, 4.0) - o).normalize();
        if i % 10 == 0 {
            // Negated axes carry −0 components (obvhs's octant test reads them as positive).
            let axis = [Vec3::X, Vec3::Y, Vec3::Z][i % 3];
            d = if i % 20 == 0 { axis } else { -axis };
        }
        if i % 7 == 0 {
            d *= 13.0;
        }
        let t_max = if i % 3 == 0 {
            r.random_range(0.1..10.0)
        } else {
            f32::INFINITY
        };
        let ray = Ray { o, d, t_max };
        let a = g.intersect(&ray);
        let b = g.intersect_brute_force(&ray);
        n += 1;
        match (a, b) {
            (None, None) => {}
            (Some(a), Some(b)) => {
                hits += 1;
                // Same routines, same inputs: bitwise equal t unless two surfaces tie.
                assert_eq!(
                    (a.t, a.shape, a.prim),
                    (b.t, b.shape, b.prim),
                    "ray {i}: {ray:?}"
                );
            }
            (a, b) => panic!("ray {i} {ray:?}: bvh {a:?} vs brute force {b:?}"),
        }
        assert_eq!(g.occluded(&ray), b.is_some(), "ray {i} {ray:?}");
    }
    assert!(
        hits > n / 3,
        "the test scene is hit by only {hits} of {n} rays"
    );
}

/// The many-ray queries answer each ray as the one-ray queries do, bit for bit (rays of all
/// kinds, some invalid, in batches of every size around the interleaving width).
#[test]
fn many_ray_queries_equal_one_ray_queries() {
    let mut r = rng();
    let g = geom(random_scene(&mut r));
    let mut rays: Vec<Ray> = (0..3000)
        .map(|i| {
            let o = rand_vec(&mut r, 8.0);
            let mut d = (rand_vec(&mut r, 4.0) - o).normalize();
            if i % 10 == 0 {
                d = [Vec3::X, -Vec3::Y, Vec3::Z][i % 3];
            }
            let t_max = if i % 3 == 0 {
                r.random_range(0.1..10.0)
            } else {
                f32::INFINITY
            };
            Ray { o, d, t_max }
        })
        .collect();
    rays[5].d = Vec3::ZERO;
    rays[6].o.x = f32::NAN;
    rays[7].t_max = 0.0;
    let bits = |h: &Option<Hit>| {
        h.map(|h| {
            let f = [h.t, h.p.x, h.p.y, h.p.z, h.ng.x, h.ns.y, h.uv.x, h.dpdu.z];
            (f.map(f32::to_bits), h.shape, h.prim, h.instance)
        })
    };
    let mut blocked_rays = 0;
    for n in [0, 1, 7, 8, 9, 3000] {
        let rays = &rays[..n];
        let mut hits = vec![None; n];
        g.intersect_many(rays, &mut hits);
        let mut blocked = vec![true; n];
        g.occluded_many(rays, &mut blocked);
        for (i, ray) in rays.iter().enumerate() {
            assert_eq!(bits(&hits[i]), bits(&g.intersect(ray)), "ray {i} of {n}");
            assert_eq!(blocked[i], g.occluded(ray), "ray {i} of {n}");
            blocked_rays += blocked[i] as u32;
        }
    }
    assert!(blocked_rays > 1000, "only {blocked_rays} blocked rays");
}

/// The baseline and the AVX2 forms of the queries ([`crate::isa`]) give the same hits bit for
/// bit: on the random scene (rays of all kinds) and on rays exactly through the shared edges
/// and vertices of a closed mesh.
#[test]
fn both_instruction_sets_give_the_same_hits() {
    if !crate::isa::has_avx2() {
        eprintln!("no AVX2 on this CPU: only the baseline form runs");
        return;
    }
    let mut r = rng();
    let scene = geom(random_scene(&mut r));
    let ico = RawMesh::icosphere(3)
        .finish("ico", &MeshOptions::default())
        .unwrap();
    let mut rays = Vec::new();
    for i in 0..20_000 {
        let o = rand_vec(&mut r, 8.0);
        let mut d = (rand_vec(&mut r, 4.0) - o).normalize();
        if i % 10 == 0 {
            let axis = [Vec3::X, Vec3::Y, Vec3::Z][i % 3];
            d = if i % 20 == 0 { axis } else { -axis };
        }
        let t_max = if i % 3 == 0 {
            r.random_range(0.1..10.0)
        } else {
            f32::INFINITY
        };
        rays.push((0, Ray { o, d, t_max }));
    }
    for tri in &ico.indices {
        let v = tri.map(|i| ico.positions[i as usize]);
        for k in 0..3 {
            for target in [v[k], (v[k] + v[(k + 1) % 3]) * 0.5] {
                let o = rand_vec(&mut r, 0.5);
                rays.push((1, Ray::new(o, target - o)));
            }
        }
    }
    let ico = geom(vec![ShapeGeometry::Mesh(ico)]);
    let bits = |h: Option<Hit>| {
        h.map(|h| {
            let f = [h.t, h.p.x, h.p.y, h.p.z, h.ng.x, h.ng.y, h.ng.z, h.uv.x];
            (f.map(f32::to_bits), h.shape, h.prim)
        })
    };
    let (mut hits, mut blocked) = (0, 0);
    for (i, &(scene_index, ray)) in rays.iter().enumerate() {
        let g = [&scene, &ico][scene_index];
        let hit = |found: Option<(f32, crate::geometry::Found, Option<u32>)>| {
            found.map(|(t, f, inst)| g.hit_record(&ray, t, f, inst))
        };
        let base = bits(hit(g.closest_base(&g.top, &ray)));
        // SAFETY: the CPU has AVX2 (checked above).
        let wide = bits(hit(unsafe { g.closest_avx2(&g.top, &ray) }));
        assert_eq!(base, wide, "ray {i}: {ray:?}");
        // The whole query, hit record included.
        assert_eq!(bits(g.intersect_base(&ray)), base, "ray {i}");
        // SAFETY: as above.
        assert_eq!(bits(unsafe { g.intersect_avx2(&ray) }), base, "ray {i}");
        let occluded = g.occluded_base(&g.top, &ray);
        // SAFETY: as above.
        assert_eq!(
            occluded,
            unsafe { g.occluded_avx2(&g.top, &ray) },
            "ray {i}"
        );
        hits += base.is_some() as u32;
        blocked += occluded as u32;
    }
    assert!(
        hits > 8000 && blocked > 8000,
        "{hits} hits, {blocked} blocked"
    );
}

#[test]
fn closed_mesh_is_watertight_at_shared_edges_and_vertices() {
    let mut r = rng();
    let q = DQuat::from_euler(glam::EulerRot::XYZ, 0.3, 1.1, -0.4);
    let to_world =
        DMat4::from_scale_rotation_translation(DVec3::splat(3.0), q, DVec3::new(10.0, -20.0, 5.0));
    let mesh: TriangleMesh = RawMesh::icosphere(3)
        .finish(
            "ico",
            &MeshOptions {
                to_world,
                ..Default::default()
            },
        )
        .unwrap();
    let targets: Vec<Vec3> = {
        let mut t: Vec<Vec3> = mesh.positions.clone();
        for tri in &mesh.indices {
            let v = tri.map(|i| mesh.positions[i as usize]);
            for k in 0..3 {
                t.push((v[k] + v[(k + 1) % 3]) * 0.5); // edge midpoints (in floats: near the edge)
                let s: f32 = r.random();
                t.push(v[k] * s + v[(k + 1) % 3] * (1.0 - s));
            }
        }
        t
    };
    let center = Vec3::new(10.0, -20.0, 5.0);
    let g = geom(vec![ShapeGeometry::Mesh(mesh)]);
    let mut rays = 0;
    for (i, &target) in targets.iter().enumerate() {
        // From the centre and from random interior points, exactly through an edge or vertex.
        for k in 0..3 {
            let o = if k == 0 {
                center
            } else {
                center + rand_vec(&mut r, 1.5)
            };
            let ray = Ray::new(o, target - o);
            let h = g.intersect(&ray);
            assert!(
                h.is_some(),
                "ray {i}/{k} through {target} from inside escaped"
            );
            assert!(
                h.unwrap().ng.dot(ray.d) > 0.0,
                "outward normal seen from inside"
            );
            assert!(g.occluded(&Ray { t_max: 2.0, ..ray }));
            rays += 1;
        }
    }
    assert!(rays > 10_000);
}

fn assert_no_self_hit(g: &Geometry, h: &Hit, d: Vec3) {
    let ray = h.spawn_ray(d);
    if let Some(h2) = g.intersect(&ray) {
        assert!(
            !(h2.shape == h.shape && h2.prim == h.prim && h2.t < 1e-3),
            "self-intersection at t = {} from {} (d {d})",
            h2.t,
            h.p
        );
    }
}

#[test]
fn spawned_rays_do_not_reintersect_far_from_the_origin() {
    let mut r = rng();
    // Convex shapes far from the origin: a ray leaving outwards must not hit them again.
    let shapes = vec![
        load(
            "sphere",
            vec![
                ("center", pt(1e4, -3e3, 2e4)),
                ("radius", Value::Float(7.0)),
            ],
        ),
        load(
            "cube",
            vec![(
                "toWorld",
                tf(DMat4::from_translation(DVec3::new(-5e3, 1e4, 3e3))
                    * DMat4::from_rotation_y(0.4)
                    * DMat4::from_scale(DVec3::splat(3.0))),
            )],
        ),
        load(
            "rectangle",
            vec![(
                "toWorld",
                tf(DMat4::from_translation(DVec3::new(2e4, 2e4, -1e4))
                    * DMat4::from_rotation_x(0.9)
                    * DMat4::from_scale(DVec3::splat(50.0))),
            )],
        ),
        load(
            "disk",
            vec![(
                "toWorld",
                tf(DMat4::from_translation(DVec3::new(-2e4, 3e3, 1e3))
                    * DMat4::from_rotation_z(0.3)
                    * DMat4::from_scale(DVec3::splat(20.0))),
            )],
        ),
    ];
    let g = geom(shapes);
    for s in 0..g.num_shapes() {
        for _ in 0..2000 {
            let u = glam::Vec2::new(r.random(), r.random());
            let smp = g.sample_shape(s, u, r.random());
            // Aim at the sample from outside along its normal, then leave in random directions.
            let o = smp.p + smp.n * 30.0 + rand_vec(&mut r, 1.0);
            let Some(h) = g.intersect(&Ray::new(o, smp.p - o)) else {
                continue;
            };
            for _ in 0..4 {
                let mut d = rand_vec(&mut r, 1.0).normalize();
                if d.dot(h.ng) < 0.0 {
                    d = -d;
                }
                assert_no_self_hit(&g, &h, d);
            }
            // A shadow ray to the point it came from is unoccluded — unless the camera ray grazed
            // the surface at a convex edge, where the neighbouring face lies within the hit
            // point's error bound (ulp(1e4) ≈ 1e-3) and may legitimately be hit.
            if (o - h.p).normalize().dot(h.ng) < 0.2 {
                continue;
            }
            let back = h.spawn_ray_to(o);
            assert!(
                !g.occluded(&back),
                "shape {s}: {h:?} -> {o}: {:?}",
                g.intersect(&back)
            );
        }
    }
}

#[test]
fn degenerate_inputs_do_not_panic() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Geometry>();
    let empty = geom(vec![]);
    assert!(empty.intersect(&Ray::new(Vec3::ZERO, Vec3::X)).is_none());
    assert!(!empty.occluded(&Ray::new(Vec3::ZERO, Vec3::X)));
    let one = geom(vec![load("sphere", vec![])]);
    for ray in [
        Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO),
        Ray::new(Vec3::new(0.0, 0.0, 5.0), Vec3::new(f32::NAN, 0.0, -1.0)),
        Ray {
            t_max: 0.0,
            ..Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)
        },
        Ray {
            t_max: f32::NAN,
            ..Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)
        },
    ] {
        assert!(
            one.intersect(&ray).is_none() && !one.occluded(&ray),
            "{ray:?}"
        );
    }
    assert!(one
        .intersect(&Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z))
        .is_some());
}

#[test]
fn geometric_normal_follows_the_vertex_normals() {
    // Winding says +z, the vertex normals say −z: the hit reports −z for both (the orientation
    // Mitsuba's emitters and BSDFs use is the shading normal's).
    let raw = RawMesh {
        positions: vec![DVec3::ZERO, DVec3::X, DVec3::Y],
        normals: Some(vec![-DVec3::Z; 3]),
        uvs: None,
        colors: None,
        indices: vec![[0, 1, 2]],
    };
    let m = raw.finish("t", &MeshOptions::default()).unwrap();
    let g = geom(vec![ShapeGeometry::Mesh(m)]);
    let h = g
        .intersect(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z))
        .unwrap();
    assert_eq!((h.ng, h.ns), (-Vec3::Z, -Vec3::Z));
    assert!(h.ng.dot(h.dpdu).abs() < 1e-6, "dpdu is tangent");
}

#[test]
fn many_coincident_triangles_build_and_traverse() {
    // 3000 copies of one triangle (a pathological but legal input, e.g. duplicated geometry) and
    // a long thin fan: the BVH must stay within obvhs's traversal stack and find every hit.
    let mut raw = RawMesh::default();
    for i in 0..3000u32 {
        raw.positions.extend([DVec3::ZERO, DVec3::X, DVec3::Y]);
        raw.indices.push([3 * i, 3 * i + 1, 3 * i + 2]);
    }
    for i in 0..2000u32 {
        let a = i as f64 * 1e-4;
        let base = raw.positions.len() as u32;
        raw.positions.extend([
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(a.cos(), a.sin(), 1.0),
            DVec3::new((a + 1e-4).cos(), (a + 1e-4).sin(), 1.0),
        ]);
        raw.indices.push([base, base + 1, base + 2]);
    }
    let g = geom(vec![ShapeGeometry::Mesh(
        raw.finish("dup", &MeshOptions::default()).unwrap(),
    )]);
    let mut r = rng();
    for _ in 0..2000 {
        let p = Vec3::new(r.random_range(0.0..0.5), r.random_range(0.0..0.5), 0.0);
        let ray = Ray::new(p + Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        let a = g.intersect(&ray).expect("missed the coincident triangles");
        let b = g.intersect_brute_force(&ray).unwrap();
        assert_eq!(a.t, b.t);
    }
}
