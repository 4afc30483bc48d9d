//! Criterion benchmark of the `path` integrator on a small Cornell-box-like scene (32×32, 4 spp,
//! one thread, 4 hero wavelengths): per-sample cost of camera rays, NEE and BSDF sampling.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use plt_render::test_scenes::cornell_xml;
use plt_render::{render, RenderOptions, Scene};
use std::path::Path;

fn bench_path(c: &mut Criterion) {
    let xml = cornell_xml(32, 32, 4, "gaussian");
    let tree = plt_xml::load_str(&xml, Path::new("bench.xml"), &Default::default()).expect("load");
    let scene = Scene::build(&tree).expect("build");
    let opts = RenderOptions {
        threads: 1,
        ..Default::default()
    };
    let mut group = c.benchmark_group("path");
    group.throughput(Throughput::Elements(32 * 32 * 4));
    group.sample_size(20);
    group.bench_function("cornell_32x32_4spp", |b| {
        b.iter(|| render(&scene, &opts, &|_| {}).expect("render"))
    });
    group.finish();
}

criterion_group!(benches, bench_path);
criterion_main!(benches);
