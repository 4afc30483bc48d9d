//! Load + BVH build time and peak memory for the ~1 M-triangle bench scene (`benches/big_scene`).
//!
//! The meshes are written to binary PLY in memory first (not timed), then parsed by our PLY
//! loader, finished (validation, normals) and built into a `Geometry`, each step timed; peak RSS
//! is the process's `VmHWM` from /proc/self/status, read right after the build. Then, for where
//! `Geometry::build`'s time goes, the BVH stages run once more one by one on the same boxes
//! ([`plt_geometry::bvh`]), and the hit digest of 1 M rays is printed (the same as the traversal
//! bench's), which must not depend on the thread count (`RAYON_NUM_THREADS=1` and `=2`).
//!
//! `cargo run --release -p plt-geometry --example build_1m`

#[path = "../benches/big_scene/mod.rs"]
mod big_scene;

use obvhs::aabb::Aabb;
use plt_geometry::{bvh, Geometry, MeshOptions, RawMesh, ShapeGeometry};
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

/// Wall and CPU time of consecutive steps, printed as `name wall (CPU)`.
struct Steps {
    last: (Instant, f64),
    done: Vec<String>,
}

impl Steps {
    fn start() -> Steps {
        Steps {
            last: (Instant::now(), cpu_s()),
            done: Vec::new(),
        }
    }

    /// Ends the step `name`; returns its wall seconds.
    fn end(&mut self, name: &str) -> f64 {
        let now = (Instant::now(), cpu_s());
        let wall = (now.0 - self.last.0).as_secs_f64();
        self.done
            .push(format!("{name} {wall:.3} ({:.2})", now.1 - self.last.1));
        self.last = now;
        wall
    }

    fn print(&self, title: &str) {
        println!("{title}, wall (CPU) seconds: {}", self.done.join(", "));
    }
}

fn main() {
    let files: Vec<Vec<u8>> = big_scene::raw_meshes().iter().map(ply_bytes).collect();
    println!(
        "{} rayon threads; PLY bytes in memory: {:.1} MiB; peak RSS before loading {:.1} MiB",
        rayon::current_num_threads(),
        files.iter().map(Vec::len).sum::<usize>() as f64 / (1 << 20) as f64,
        vm_hwm_mib()
    );
    let (t0, c0) = (Instant::now(), cpu_s());
    let mut steps = Steps::start();
    let raws: Vec<RawMesh> = files
        .iter()
        .map(|b| plt_geometry::shapes::ply::parse(b).unwrap())
        .collect();
    drop(files);
    steps.end("PLY parse");
    let shapes: Vec<ShapeGeometry> = raws
        .into_iter()
        .map(|r| ShapeGeometry::Mesh(r.finish("m", &MeshOptions::default()).unwrap()))
        .collect();
    steps.end("finish");
    let tris: usize = shapes
        .iter()
        .map(|s| match s {
            ShapeGeometry::Mesh(m) => m.num_triangles(),
            _ => 0,
        })
        .sum();
    let g = Geometry::build(shapes);
    let build = steps.end("Geometry::build (BVH)");
    let total = format!(
        "total load + build {:.3} ({:.2})",
        t0.elapsed().as_secs_f64(),
        cpu_s() - c0
    );
    steps.done.push(total);
    steps.print(&format!("{tris} triangles"));
    println!(
        "Geometry::memory_bytes {:.1} MiB; peak RSS (VmHWM) {:.1} MiB",
        g.memory_bytes() as f64 / (1 << 20) as f64,
        vm_hwm_mib()
    );

    // Geometry::build again, stage by stage (obvhs's passes on our boxes; the rest is ours).
    let mut steps = Steps::start();
    let boxes: Vec<Aabb> = (0..g.num_shapes())
        .filter_map(|i| match g.shape(i) {
            ShapeGeometry::Mesh(m) => Some(m),
            _ => None,
        })
        .flat_map(|m| {
            (0..m.num_triangles()).map(|t| {
                let [a, b, c] = m.vertices(t);
                Aabb::new(a.min(b).min(c).into(), a.max(b).max(c).into())
            })
        })
        .collect();
    steps.end("triangle boxes");
    let mut bvh2 = bvh::ploc(&boxes);
    let mut bvh_wall = steps.end("PLOC");
    bvh::reinsert(&mut bvh2);
    bvh_wall += steps.end("reinsertion");
    let cwbvh = bvh::collapse(&bvh2);
    bvh_wall += steps.end("collapse");
    steps.done.push(format!(
        "the rest of Geometry::build (leaf layout, area tables) ≈ {:.3} wall",
        build - bvh_wall
    ));
    steps.print(&format!("stages ({} CWBVH nodes)", cwbvh.nodes.len()));

    let t = Instant::now();
    let digest = big_scene::digest(&g);
    println!(
        "hit digest of 1M rays: {digest:016x} ({:.1} s)",
        t.elapsed().as_secs_f64()
    );
}
