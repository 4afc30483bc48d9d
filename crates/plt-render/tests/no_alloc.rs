//! No allocation per sample (issue 14): a counting global allocator measures the allocations of a
//! render at two sample counts with everything else equal (image, tiles, one pass, one thread). Work
//! per tile, per pass or per render may allocate; a per-sample allocation on any integrator's hot
//! path makes the 256× render allocate more, and this test names the integrator and the counts.
//!
//! This file is its own test binary, so the counting allocator sees only these renders; the tests run
//! one at a time under a lock, since the counter is global. A query that runs on the calling thread
//! is measured by that thread's own count instead.

use plt_render::test_scenes::{
    build_with_integrator, cornell_spheres_xml, cornell_xml, CORNELL_INTEGRATOR,
};
use plt_render::{render, RenderOptions, Scene};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// This thread's allocations alone: a query that runs on the calling thread is measured by it,
    /// so the test harness starting other tests' threads meanwhile does not count. (A `const`
    /// `Cell<usize>` needs no lazy set-up and no destructor: safe to touch inside the allocator.)
    static THREAD_ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    let _ = THREAD_ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

const BOX_INTEGRATOR: &str = CORNELL_INTEGRATOR;

fn build(xml: &str, integrator: &str) -> Scene {
    build_with_integrator(xml, integrator)
}

/// Allocations made by one render of `scene` at `spp`, in one pass on one thread.
fn allocations(scene: &Scene, spp: u32) -> usize {
    let opts = RenderOptions {
        spp_override: Some(spp),
        pass_spp: Some(spp),
        threads: 1,
        seed: Some(7),
        ..Default::default()
    };
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    let image = render(scene, &opts, &|_| {}).expect("render");
    let after = ALLOCATIONS.load(Ordering::Relaxed);
    drop(image);
    after - before
}

/// Slack for allocations that do not come from samples: the count of identical renders jitters by ±2
/// (the worker's start-up), and a tile's splat list grows by doubling its capacity within a pass (one
/// allocation per doubling: +8 from 1 to 256 spp). One allocation per thousand samples would add 65.
const SLACK: usize = 24;

/// The render at 256 spp allocates at most [`SLACK`] more than the one at 1 spp (16×16 pixels: 65 280
/// more samples).
fn assert_no_allocation_per_sample(name: &str, integrator: &str, xml: &str) {
    let _guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let scene = build(xml, integrator);
    // A first render warms lazily built tables (wave-material disk tables, the thread pool).
    allocations(&scene, 1);
    let few = allocations(&scene, 1).min(allocations(&scene, 1));
    let many = allocations(&scene, 256);
    assert!(
        many <= few + SLACK,
        "{name}: {few} allocations at 1 spp but {many} at 256 spp: something allocates per sample"
    );
}

const BDPT: &str = r#"<integrator type="bdpt"><integer name="maxDepth" value="8"/></integrator>"#;
const GLASS: &str = r#"<bsdf type="dielectric"/>"#;
const ROUGH_GOLD: &str = r#"<bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.1"/></bsdf>"#;
const SILVER: &str = r#"<bsdf type="conductor"><string name="material" value="Ag"/></bsdf>"#;

fn plt(model: &str) -> String {
    format!(
        r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="8"/><string name="model" value="{model}"/></integrator>"#
    )
}

#[test]
fn path_allocates_nothing_per_sample() {
    let scene = cornell_spheres_xml(16, 16, 1, ROUGH_GOLD, GLASS);
    assert_no_allocation_per_sample("path", BOX_INTEGRATOR, &scene);
}

#[test]
fn bdpt_allocates_nothing_per_sample() {
    let scene = cornell_spheres_xml(16, 16, 1, ROUGH_GOLD, GLASS);
    assert_no_allocation_per_sample("bdpt", BDPT, &scene);
}

#[test]
fn bdpt_plt_allocates_nothing_per_sample_with_every_model() {
    let diffuse = cornell_xml(16, 16, 1, "gaussian");
    assert_no_allocation_per_sample("bdpt_plt radiometric", &plt("radiometric"), &diffuse);
    let mirror_glass = cornell_spheres_xml(16, 16, 1, SILVER, GLASS);
    assert_no_allocation_per_sample("bdpt_plt polarimetric", &plt("auto"), &mirror_glass);
    let metal_glass = cornell_spheres_xml(16, 16, 1, ROUGH_GOLD, GLASS);
    assert_no_allocation_per_sample("bdpt_plt coherent", &plt("auto"), &metal_glass);
}

/// The batched queries (`intersect_many`, `occluded_many`: 8 traversals interleaved) keep their
/// lanes on the stack: a hundred calls allocate no more than one.
#[test]
fn batched_traversals_allocate_nothing_per_call() {
    use glam::Vec3;
    use plt_geometry::{Hit, Ray};
    let _guard = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let scene = build(&cornell_xml(4, 4, 1, "gaussian"), BOX_INTEGRATOR);
    let geom = &scene.geometry;
    // 11 rays from inside the box (more than one round of lanes), a few of them short
    let rays: Vec<Ray> = (0..11)
        .map(|i| {
            let a = i as f32 * 0.6;
            let mut r = Ray::new(
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(a.cos(), 0.3 - 0.05 * i as f32, a.sin()),
            );
            if i % 4 == 0 {
                r.t_max = 0.05;
            }
            r
        })
        .collect();
    let mut hits: Vec<Option<Hit>> = vec![None; rays.len()];
    let mut blocked = vec![false; rays.len()];
    // Counted on this thread only: the queries run here, and the harness may be starting the
    // other tests' threads (which allocate) meanwhile — that made this test fail now and then.
    let calls = |k: usize, hits: &mut [Option<Hit>], blocked: &mut [bool]| {
        let before = THREAD_ALLOCATIONS.with(Cell::get);
        for _ in 0..k {
            geom.intersect_many(&rays, hits);
            geom.occluded_many(&rays, blocked);
        }
        THREAD_ALLOCATIONS.with(Cell::get) - before
    };
    // The per-thread count does see this thread's allocations.
    let before = THREAD_ALLOCATIONS.with(Cell::get);
    drop(std::hint::black_box(Box::new([0u8; 64])));
    assert!(
        THREAD_ALLOCATIONS.with(Cell::get) > before,
        "the counter counts"
    );
    let one = calls(1, &mut hits, &mut blocked);
    let hundred = calls(100, &mut hits, &mut blocked);
    assert!(
        hundred <= one,
        "{one} allocations for one call, {hundred} for a hundred"
    );
    // the queries did traverse: their answers are the single-ray ones, and not all trivial
    for (i, r) in rays.iter().enumerate() {
        assert_eq!(
            hits[i].map(|h| h.t),
            geom.intersect(r).map(|h| h.t),
            "ray {i}"
        );
        assert_eq!(blocked[i], geom.occluded(r), "ray {i}");
    }
    let n_blocked = blocked.iter().filter(|b| **b).count();
    assert!(
        n_blocked > 2 && n_blocked < rays.len(),
        "{n_blocked} blocked"
    );
}
