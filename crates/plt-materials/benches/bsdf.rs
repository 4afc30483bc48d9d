//! Cost per call of `sample` and `eval` of every BSDF plugin, as configured in the CI's χ² file
//! `mitsuba_scenes/bsdf-tests/bsdfs.xml` (the first instance of each plugin type; 4 wavelengths).
//!
//! `cargo bench -p plt-materials --bench bsdf` (add a filter, e.g. `-- roughconductor`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use glam::{Vec2, Vec3};
use plt_materials::{build_bsdf, Bsdf, BsdfContext, BuildCache};
use plt_spectrum::SampledWavelengths;
use std::hint::black_box;
use std::path::Path;

const N: usize = 4;
const CALLS: usize = 256;

fn bsdfs() -> Vec<Bsdf> {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../mitsuba_scenes/bsdf-tests/bsdfs.xml");
    let tree = plt_xml::load_file(&file, &Default::default()).expect("bsdfs.xml loads");
    let mut cache = BuildCache::new();
    let mut seen = std::collections::HashSet::new();
    tree.root
        .props
        .objects(plt_xml::ObjectKind::Bsdf)
        .iter()
        .map(|o| build_bsdf(o, &mut cache).expect("bsdf builds"))
        .filter(|b| seen.insert(b.type_name()))
        .collect()
}

/// Deterministic directions on the upper hemisphere and uniform numbers (an LCG).
fn inputs() -> Vec<(Vec3, Vec3, f32, Vec2)> {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut u = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    let dir = |u1: f32, u2: f32| {
        let (r, phi) = (u1.sqrt(), std::f32::consts::TAU * u2);
        Vec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u1).max(0.0).sqrt())
    };
    (0..CALLS)
        .map(|_| {
            let (a, b, c, d) = (u(), u(), u(), u());
            (dir(a, b), dir(c, d), u(), Vec2::new(u(), u()))
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let wl = SampledWavelengths::<N>::sample_visible(0.37);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &wl);
    let inputs = inputs();
    let mut g = c.benchmark_group("bsdf");
    g.throughput(Throughput::Elements(CALLS as u64));
    for b in bsdfs() {
        g.bench_function(BenchmarkId::new("sample", b.type_name()), |bench| {
            bench.iter(|| {
                for (wi, _, u, u2) in &inputs {
                    black_box(b.sample(black_box(*wi), *u, *u2, &ctx));
                }
            })
        });
        g.bench_function(BenchmarkId::new("eval", b.type_name()), |bench| {
            bench.iter(|| {
                for (wi, wo, _, _) in &inputs {
                    black_box(b.eval(black_box(*wi), *wo, &ctx));
                }
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
