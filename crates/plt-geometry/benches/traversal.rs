//! Incoherent rays per second, single-threaded (so per core), on a ~1 M-triangle mesh
//! ([`big_scene`]): our closest hit, our shadow (any-hit, early exit) queries, one ray at a time
//! and many at once (`intersect_many`, `occluded_many`: interleaved traversals), and obvhs's own
//! CWBVH traversal with its own (non-watertight Möller–Trumbore) triangle test on the same rays,
//! over a CWBVH obvhs builds itself with the same parameters, triangles in its leaf order. Times
//! are the thread's CPU time, not wall time (the machine is shared).
//!
//! `cargo bench -p plt-geometry --bench traversal`

#[path = "big_scene/mod.rs"]
mod big_scene;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec3A;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::RayHit;
use obvhs::triangle::Triangle;
use obvhs::BvhBuildParams;
use plt_geometry::{Geometry, ShapeGeometry};
use std::hint::black_box;
use std::time::Duration;

const RAYS: usize = 100_000;

fn bench(c: &mut Criterion) {
    let shapes = big_scene::meshes();
    let mut tris = Vec::new();
    for s in &shapes {
        let ShapeGeometry::Mesh(m) = s else { continue };
        for t in 0..m.num_triangles() {
            let v = m.vertices(t).map(Vec3A::from);
            tris.push(Triangle {
                v0: v[0],
                v1: v[1],
                v2: v[2],
            });
        }
    }
    let g = Geometry::build(shapes);
    let (lo, hi) = g.bounds();
    let rays = big_scene::rays(lo, hi, RAYS);
    let segments = big_scene::segments(lo, hi, RAYS);

    let ob = build_cwbvh_from_tris(
        &tris,
        BvhBuildParams::medium_build(),
        &mut Default::default(),
    );
    let leaf_tris: Vec<Triangle> = ob
        .primitive_indices
        .iter()
        .map(|&i| tris[i as usize])
        .collect();
    let oray = |r: &plt_geometry::Ray| obvhs::ray::Ray::new(r.o.into(), r.d.into(), 0.0, r.t_max);

    let ours = rays.iter().filter(|r| g.intersect(r).is_some()).count();
    let theirs = rays
        .iter()
        .filter(|r| {
            let mut h = RayHit::none();
            ob.ray_traverse(oray(r), &mut h, |r, i| leaf_tris[i].intersect(r))
        })
        .count();
    let blocked = segments.iter().filter(|r| g.occluded(r)).count();
    eprintln!("hit digest of 1M rays: {:016x}", big_scene::digest(&g));
    eprintln!(
        "{} triangles; closest hits: ours {ours}, obvhs {theirs} of {RAYS}; \
         occluded segments {blocked}",
        tris.len()
    );

    let mut group = c.benchmark_group("traversal_1m");
    group.throughput(Throughput::Elements(RAYS as u64));
    group.sample_size(20);
    group.bench_function("ours_closest", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                rays.iter()
                    .filter(|r| black_box(g.intersect(r)).is_some())
                    .count()
            })
        })
    });
    group.bench_function("ours_occluded_same_rays", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                rays.iter().filter(|r| black_box(g.occluded(r))).count()
            })
        })
    });
    group.bench_function("ours_shadow_segments", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                segments.iter().filter(|r| black_box(g.occluded(r))).count()
            })
        })
    });
    // The many-ray queries (interleaved traversals), into buffers allocated once.
    let mut hits = vec![None; RAYS];
    group.bench_function("ours_closest_many", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                g.intersect_many(&rays, &mut hits);
                hits.iter().filter(|h| h.is_some()).count()
            })
        })
    });
    let mut blocked = vec![false; RAYS];
    group.bench_function("ours_occluded_many_same_rays", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                g.occluded_many(&rays, &mut blocked);
                blocked.iter().filter(|&&b| b).count()
            })
        })
    });
    group.bench_function("ours_shadow_segments_many", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                g.occluded_many(&segments, &mut blocked);
                blocked.iter().filter(|&&b| b).count()
            })
        })
    });
    group.bench_function("obvhs_closest", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                rays.iter()
                    .filter(|r| {
                        let mut h = RayHit::none();
                        ob.ray_traverse(oray(r), &mut h, |r, i| leaf_tris[i].intersect(r))
                    })
                    .count()
            })
        })
    });
    group.bench_function("obvhs_occluded_same_rays", |b| {
        b.iter_custom(|n| {
            on_cpu(n, || {
                rays.iter()
                    .filter(|r| !ob.ray_traverse_miss(oray(r), |r, i| leaf_tris[i].intersect(r)))
                    .count()
            })
        })
    });
    group.finish();
}

/// Thread CPU time (`/proc/thread-self/schedstat`, ns on the CPU) of `n` runs of `f`: rays per
/// CPU-second are rays per core however busy the shared machine is (wall time is not).
fn on_cpu<T>(n: u64, mut f: impl FnMut() -> T) -> Duration {
    let now = || -> u64 {
        std::fs::read_to_string("/proc/thread-self/schedstat")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse().ok())
            .expect("no /proc/thread-self/schedstat")
    };
    let t0 = now();
    for _ in 0..n {
        black_box(f());
    }
    Duration::from_nanos(now() - t0)
}

criterion_group!(benches, bench);
criterion_main!(benches);
