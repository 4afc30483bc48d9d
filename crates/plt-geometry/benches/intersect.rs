//! Rays per second of closest-hit and shadow queries on a few-thousand-triangle mesh.
//!
//! `cargo bench -p plt-geometry --bench intersect`

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::{DMat4, DVec3, Vec3};
use plt_geometry::{Geometry, MeshOptions, RawMesh, Ray, ShapeGeometry, Sphere};
use std::hint::black_box;

fn scene() -> Geometry {
    // An icosphere of 5120 triangles (level 4) with a bumpy surface, a ground quad and a sphere.
    let mut ico = RawMesh::icosphere(4);
    for (i, p) in ico.positions.iter_mut().enumerate() {
        *p *= 1.0 + 0.05 * ((i * 7919 % 17) as f64 / 17.0);
    }
    let ico = ico.finish("ico", &MeshOptions::default()).unwrap();
    let ground = RawMesh {
        positions: vec![
            DVec3::new(-5.0, -1.2, -5.0),
            DVec3::new(5.0, -1.2, -5.0),
            DVec3::new(5.0, -1.2, 5.0),
            DVec3::new(-5.0, -1.2, 5.0),
        ],
        indices: vec![[0, 2, 1], [0, 3, 2]],
        ..Default::default()
    }
    .finish(
        "ground",
        &MeshOptions {
            to_world: DMat4::IDENTITY,
            ..Default::default()
        },
    )
    .unwrap();
    Geometry::build(vec![
        ShapeGeometry::Mesh(ico),
        ShapeGeometry::Mesh(ground),
        ShapeGeometry::Sphere(Sphere::new(Vec3::new(2.0, 0.0, 0.0), 0.5)),
    ])
}

/// Camera-like rays from a ring of origins towards the mesh (a deterministic LCG).
fn rays(n: usize) -> Vec<Ray> {
    let mut s = 0x2545F4914F6CDD1Du64;
    let mut next = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| {
            let a = next() * std::f32::consts::TAU;
            let o = Vec3::new(4.0 * a.cos(), 1.0 + next(), 4.0 * a.sin());
            let target = Vec3::new(next() * 3.0 - 1.5, next() * 3.0 - 1.5, next() * 3.0 - 1.5);
            Ray::new(o, (target - o).normalize())
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let g = scene();
    let rays = rays(10_000);
    let hits: Vec<_> = rays.iter().filter_map(|r| g.intersect(r)).collect();
    let light = Vec3::new(0.0, 6.0, 0.0);
    let mut group = c.benchmark_group("intersect");
    group.throughput(Throughput::Elements(rays.len() as u64));
    group.bench_function("closest_hit", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| black_box(g.intersect(r)).is_some())
                .count()
        })
    });
    group.bench_function("occluded", |b| {
        b.iter(|| rays.iter().filter(|r| black_box(g.occluded(r))).count())
    });
    group.throughput(Throughput::Elements(hits.len() as u64));
    group.bench_function("shadow_rays_from_hits", |b| {
        b.iter(|| {
            hits.iter()
                .filter(|h| g.occluded(&h.spawn_ray_to(light)))
                .count()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
