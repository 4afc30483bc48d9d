//! Load + BVH build time and peak memory for the ~1 M-triangle bench scene (`benches/big_scene`).
//!
//! The meshes are written to binary PLY in memory first (not timed), then parsed by our PLY
//! loader, finished (validation, normals) and built into a `Geometry`, each step timed; peak RSS
//! is the process's `VmHWM` from /proc/self/status.
//!
//! `cargo run --release -p plt-geometry --example build_1m`

#[path = "../benches/big_scene/mod.rs"]
mod big_scene;

use plt_geometry::{Geometry, MeshOptions, RawMesh, ShapeGeometry};
use std::io::Write;
use std::time::Instant;

fn ply_bytes(m: &RawMesh) -> Vec<u8> {
    let mut b = Vec::new();
    write!(
        b,
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\n\
         property float y\nproperty float z\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        m.positions.len(),
        m.indices.len()
    )
    .unwrap();
    for p in &m.positions {
        for c in p.as_vec3().to_array() {
            b.extend(c.to_le_bytes());
        }
    }
    for t in &m.indices {
        b.push(3);
        for i in t {
            b.extend((*i as i32).to_le_bytes());
        }
    }
    b
}

fn vm_hwm_mib() -> f64 {
    let s = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    s.lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// CPU seconds of the whole process so far (all threads; `/proc/self/stat` utime + stime, in
/// clock ticks of 1/100 s): the machine is shared, so wall time alone overstates the cost.
fn cpu_s() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = s
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let tick = |i: usize| {
        f.get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

fn main() {
    let files: Vec<Vec<u8>> = big_scene::raw_meshes().iter().map(ply_bytes).collect();
    println!(
        "PLY bytes in memory: {:.1} MiB; peak RSS before loading {:.1} MiB",
        files.iter().map(Vec::len).sum::<usize>() as f64 / (1 << 20) as f64,
        vm_hwm_mib()
    );
    let (t0, c0) = (Instant::now(), cpu_s());
    let raws: Vec<RawMesh> = files
        .iter()
        .map(|b| plt_geometry::shapes::ply::parse(b).unwrap())
        .collect();
    drop(files);
    let (t1, c1) = (Instant::now(), cpu_s());
    let shapes: Vec<ShapeGeometry> = raws
        .into_iter()
        .map(|r| ShapeGeometry::Mesh(r.finish("m", &MeshOptions::default()).unwrap()))
        .collect();
    let (t2, c2) = (Instant::now(), cpu_s());
    let tris: usize = shapes
        .iter()
        .map(|s| match s {
            ShapeGeometry::Mesh(m) => m.num_triangles(),
            _ => 0,
        })
        .sum();
    let g = Geometry::build(shapes);
    let (t3, c3) = (Instant::now(), cpu_s());
    let w = |a: Instant, b: Instant| (b - a).as_secs_f64();
    println!(
        "{tris} triangles, wall (CPU) seconds: PLY parse {:.3} ({:.2}), finish {:.3} ({:.2}), \
         Geometry::build (BVH) {:.3} ({:.2}), total load + build {:.3} ({:.2})",
        w(t0, t1),
        c1 - c0,
        w(t1, t2),
        c2 - c1,
        w(t2, t3),
        c3 - c2,
        w(t0, t3),
        c3 - c0
    );
    println!(
        "Geometry::memory_bytes {:.1} MiB; peak RSS (VmHWM) {:.1} MiB",
        g.memory_bytes() as f64 / (1 << 20) as f64,
        vm_hwm_mib()
    );
}
