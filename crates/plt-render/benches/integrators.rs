//! Criterion benchmark of the integrators on a small Cornell-box-like scene (32×32, 4 spp, one
//! thread, 4 hero wavelengths): the per-sample cost of `path` (camera ray, NEE, BSDF sampling) and,
//! side by side, of `bdpt` (both subpaths and all their connections, light-image splats).
//! `bdpt` costs more per sample by design; the ratio of the two throughputs is the number to watch.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use plt_render::integrators::{BdptSettings, IntegratorSettings};
use plt_render::test_scenes::cornell_xml;
use plt_render::{render, RenderOptions, Scene};
use std::path::Path;

fn bench_integrators(c: &mut Criterion) {
    let xml = cornell_xml(32, 32, 4, "gaussian");
    let tree = plt_xml::load_str(&xml, Path::new("bench.xml"), &Default::default()).expect("load");
    let path = Scene::build(&tree).expect("build");
    let mut bdpt = Scene::build(&tree).expect("build");
    bdpt.integrator = IntegratorSettings::Bdpt(BdptSettings {
        max_depth: 8,
        ..Default::default()
    });
    let opts = RenderOptions {
        threads: 1,
        ..Default::default()
    };
    for (name, scene) in [("path", &path), ("bdpt", &bdpt)] {
        let mut group = c.benchmark_group(name);
        group.throughput(Throughput::Elements(32 * 32 * 4));
        group.sample_size(20);
        group.bench_function("cornell_32x32_4spp", |b| {
            b.iter(|| render(scene, &opts, &|_| {}).expect("render"))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_integrators);
criterion_main!(benches);
