//! A procedural ~1 M-triangle scene and incoherent rays for the traversal bench and the build
//! example (shared with `#[path]`): a displaced terrain grid under a displaced icosphere, so that
//! rays see open and closed geometry, long and short hits, and misses.

#![allow(dead_code)]

use glam::{DVec3, Vec3};
use plt_geometry::{Geometry, MeshOptions, RawMesh, Ray};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Grid cells per side of the terrain: 2·600² = 720 000 triangles.
pub const GRID: u32 = 600;
/// Icosphere subdivision level: 20·4⁷ = 327 680 triangles.
pub const ICO_LEVEL: u32 = 7;

/// The terrain (x, z ∈ [−10, 10], bumpy height around 0) and a bumpy sphere of radius 3 above it,
/// as raw meshes (1 047 680 triangles together).
pub fn raw_meshes() -> Vec<RawMesh> {
    let n = GRID + 1;
    let mut terrain = RawMesh::default();
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (
                -10.0 + 20.0 * i as f64 / GRID as f64,
                -10.0 + 20.0 * j as f64 / GRID as f64,
            );
            let y = 0.6 * (0.7 * x).sin() * (0.5 * z).cos() + 0.15 * (3.1 * x + 2.3 * z).sin();
            terrain.positions.push(DVec3::new(x, y, z));
        }
    }
    for j in 0..GRID {
        for i in 0..GRID {
            let a = j * n + i;
            terrain.indices.push([a, a + n, a + 1]);
            terrain.indices.push([a + 1, a + n, a + n + 1]);
        }
    }
    let mut ico = RawMesh::icosphere(ICO_LEVEL);
    for p in ico.positions.iter_mut() {
        let bump = 1.0 + 0.04 * (13.0 * p.x).sin() * (11.0 * p.y).cos() * (7.0 * p.z).sin();
        *p = *p * 3.0 * bump + DVec3::new(1.0, 4.0, -1.0);
    }
    vec![terrain, ico]
}

/// The finished meshes (what a loader hands to `Geometry::build`).
pub fn meshes() -> Vec<plt_geometry::ShapeGeometry> {
    raw_meshes()
        .into_iter()
        .enumerate()
        .map(|(i, m)| {
            plt_geometry::ShapeGeometry::Mesh(
                m.finish(&format!("mesh{i}"), &MeshOptions::default())
                    .unwrap(),
            )
        })
        .collect()
}

/// `n` incoherent rays: origins uniform in `(lo, hi)`, directions uniform on the sphere, fixed seed.
pub fn rays(lo: Vec3, hi: Vec3, n: usize) -> Vec<Ray> {
    let mut r = Pcg64::seed_from_u64(0x7a3_5eed);
    (0..n)
        .map(|_| {
            let o = Vec3::new(
                r.random_range(lo.x..hi.x),
                r.random_range(lo.y..hi.y),
                r.random_range(lo.z..hi.z),
            );
            let z: f32 = r.random_range(-1.0..1.0);
            let phi: f32 = r.random_range(0.0..std::f32::consts::TAU);
            let s = (1.0 - z * z).sqrt();
            Ray::new(o, Vec3::new(s * phi.cos(), s * phi.sin(), z))
        })
        .collect()
}

/// `n` shadow segments between two random points in `(lo, hi)` (`t_max = 1 − SHADOW_EPSILON`, as
/// `spawn_ray_to` makes them).
pub fn segments(lo: Vec3, hi: Vec3, n: usize) -> Vec<Ray> {
    let mut r = Pcg64::seed_from_u64(0x5ad0_5eed);
    let mut p = || {
        Vec3::new(
            r.random_range(lo.x..hi.x),
            r.random_range(lo.y..hi.y),
            r.random_range(lo.z..hi.z),
        )
    };
    (0..n)
        .map(|_| {
            let (a, b) = (p(), p());
            Ray {
                o: a,
                d: b - a,
                t_max: 1.0 - plt_geometry::SHADOW_EPSILON,
            }
        })
        .collect()
}

/// A hash of everything the queries return for a million rays and segments (hit records bit for
/// bit, occlusion), to check that a layout, traversal or build change returns the same hits.
pub fn digest(g: &Geometry) -> u64 {
    let (lo, hi) = g.bounds();
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    let mut eat = |x: u32| h = (h ^ x as u64).wrapping_mul(0x100_0000_01b3);
    for r in rays(lo, hi, 1_000_000) {
        match g.intersect(&r) {
            Some(hit) => {
                for x in [
                    hit.t, hit.p.x, hit.p.y, hit.p.z, hit.ng.x, hit.ng.y, hit.ng.z,
                ] {
                    eat(x.to_bits());
                }
                for x in [
                    hit.ns.x,
                    hit.ns.y,
                    hit.ns.z,
                    hit.p_error.x,
                    hit.uv.x,
                    hit.dpdu.x,
                ] {
                    eat(x.to_bits());
                }
                eat(hit.shape);
                eat(hit.prim);
            }
            None => eat(u32::MAX),
        }
        eat(g.occluded(&r) as u32);
    }
    for r in segments(lo, hi, 1_000_000) {
        eat(g.occluded(&r) as u32);
    }
    h
}
