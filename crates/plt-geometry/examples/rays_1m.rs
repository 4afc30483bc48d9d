//! Incoherent closest-hit rays and shadow segments on the ~1 M-triangle bench mesh, in functions
//! of their own, for callgrind (deterministic instruction and simulated cache-miss counts per
//! ray, where the traversal bench's times are noisy on a shared machine):
//!
//! `valgrind --tool=callgrind --toggle-collect='*rays_1m::closest*' target/release/examples/rays_1m`
//!
//! With `time N`: instead, N passes over 100 k rays of each kind, and the best and the median
//! pass in rays per CPU-second (the best is the one least disturbed by a shared machine).

#[path = "../benches/big_scene/mod.rs"]
mod big_scene;

use plt_geometry::{Geometry, Ray};
use std::hint::black_box;

/// How many rays of each kind.
const RAYS: usize = 20_000;

#[inline(never)]
fn closest(g: &Geometry, rays: &[Ray]) -> usize {
    rays.iter()
        .filter(|r| black_box(g.intersect(r)).is_some())
        .count()
}

#[inline(never)]
fn warm_up(g: &Geometry, rays: &[Ray]) -> usize {
    rays.iter()
        .filter(|r| black_box(g.intersect(r)).is_some())
        .count()
}

#[inline(never)]
fn occluded(g: &Geometry, rays: &[Ray]) -> usize {
    rays.iter().filter(|r| black_box(g.occluded(r))).count()
}

/// The thread's CPU time in seconds (`/proc/thread-self/schedstat`, as the traversal bench).
fn cpu_s() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("schedstat");
    let ns: u64 = s.split_whitespace().next().unwrap().parse().unwrap();
    ns as f64 * 1e-9
}

/// `passes` timed passes of `f` over `rays`: (best, median) in M rays per CPU-second.
fn time(passes: usize, rays: &[Ray], f: impl Fn(&[Ray]) -> usize) -> (f64, f64) {
    let mut rates: Vec<f64> = (0..passes)
        .map(|_| {
            let t0 = cpu_s();
            black_box(f(rays));
            rays.len() as f64 / (cpu_s() - t0) * 1e-6
        })
        .collect();
    rates.sort_by(f64::total_cmp);
    (rates[passes - 1], rates[passes / 2])
}

fn main() {
    let g = Geometry::build(big_scene::meshes());
    let (lo, hi) = g.bounds();
    let args: Vec<String> = std::env::args().collect();
    if let [_, mode, passes] = &args[..] {
        assert_eq!(mode, "time", "usage: rays_1m [time PASSES]");
        let passes = passes.parse().expect("a number of passes");
        let rays = big_scene::rays(lo, hi, 100_000);
        let segments = big_scene::segments(lo, hi, 100_000);
        let c = time(passes, &rays, |r| closest(&g, r));
        let o = time(passes, &segments, |r| occluded(&g, r));
        println!(
            "M rays/CPU-s, best/median of {passes}: closest {:.3}/{:.3}, segments {:.3}/{:.3}",
            c.0, c.1, o.0, o.1
        );
        return;
    }
    // Warm the caches as a long run would have them (the first pass is not counted).
    let warm = big_scene::rays(lo, hi, 2 * RAYS);
    let (warm, rays) = warm.split_at(RAYS);
    warm_up(&g, warm);
    let segments = big_scene::segments(lo, hi, RAYS);
    println!(
        "{RAYS} rays: {} closest hits, {} segments blocked",
        closest(&g, rays),
        occluded(&g, &segments)
    );
}
