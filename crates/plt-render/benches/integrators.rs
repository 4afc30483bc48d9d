//! Criterion benchmark of the integrators on a small Cornell-box-like scene (32×32, 4 spp, one
//! thread, 4 hero wavelengths): the per-sample cost of `path` (camera ray, NEE, BSDF sampling) and,
//! side by side, of `bdpt` (both subpaths and all their connections, light-image splats).
//! `bdpt` costs more per sample by design; the ratio of the two throughputs is the number to watch.
//! `bdpt_plt` (coherent model forced: wave envelopes, every strategy solved with beams) runs the same
//! box beside them: its ratio to `bdpt` is the cost of the solve (issue 13's goal: ≤ 1.5×).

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
    let plt_xml_text = xml.replace(
        r#"<integrator type="path"><integer name="maxDepth" value="8"/></integrator>"#,
        r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="8"/><string name="model" value="coherent"/></integrator>"#,
    );
    assert_ne!(plt_xml_text, xml, "the box's integrator line changed");
    let plt_tree = plt_xml::load_str(&plt_xml_text, Path::new("bench.xml"), &Default::default())
        .expect("load");
    let plt = Scene::build(&plt_tree).expect("build");
    let opts = RenderOptions {
        threads: 1,
        ..Default::default()
    };
    for (name, scene) in [
        ("path", &path),
        ("bdpt", &bdpt),
        ("bdpt_plt_coherent", &plt),
    ] {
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
