//! Criterion benchmark of the integrators on small Cornell-box-like scenes (32×32, 4 spp, one
//! thread, 4 hero wavelengths), side by side in one run:
//! - `box` (diffuse walls): `path`, `bdpt`, and `bdpt_plt` with each model forced — on a diffuse
//!   scene every path is depolarised at its first bounce, so this measures the solve's overhead
//!   where it has nothing to do;
//! - `metal_glass` (a rough gold sphere and a glass sphere): `bdpt` on the classical materials and
//!   `bdpt_plt` with `model=auto` (coherent: the rough metal's lobe depends on the light's coherence);
//! - `mirror_glass` (a smooth silver sphere and a glass sphere): `bdpt` and `bdpt_plt` auto
//!   (polarimetric: paths through two Fresnel events are polarisation-dependent, nothing is
//!   coherence-dependent).
//!
//! Issue 13's goal: `bdpt_plt` ≤ 1.3× `bdpt` per sample with the radiometric and polarimetric models,
//! ≤ 1.5× with the coherent one. The ratios of the throughputs in one run are the numbers to watch.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use plt_render::test_scenes::{
    build_with_integrator, cornell_spheres_xml, cornell_xml, CORNELL_INTEGRATOR,
};
use plt_render::{render, RenderOptions, Scene};

const BOX_INTEGRATOR: &str = CORNELL_INTEGRATOR;

fn build(xml: &str, integrator: &str) -> Scene {
    build_with_integrator(xml, integrator)
}

fn plt(model: &str) -> String {
    format!(
        r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="8"/><string name="model" value="{model}"/></integrator>"#
    )
}

fn bench_integrators(c: &mut Criterion) {
    let bdpt = r#"<integrator type="bdpt"><integer name="maxDepth" value="8"/></integrator>"#;
    let diffuse = cornell_xml(32, 32, 4, "gaussian");
    let glass = r#"<bsdf type="dielectric"/>"#;
    let rough = r#"<bsdf type="roughconductor"><string name="material" value="Au"/><float name="alpha" value="0.1"/></bsdf>"#;
    let mirror = r#"<bsdf type="conductor"><string name="material" value="Ag"/></bsdf>"#;
    let metal_glass = cornell_spheres_xml(32, 32, 4, rough, glass);
    let mirror_glass = cornell_spheres_xml(32, 32, 4, mirror, glass);
    let cases = [
        ("box/path", build(&diffuse, BOX_INTEGRATOR), None),
        ("box/bdpt", build(&diffuse, bdpt), None),
        (
            "box/bdpt_plt_radiometric",
            build(&diffuse, &plt("radiometric")),
            Some("radiometric"),
        ),
        (
            "box/bdpt_plt_polarimetric",
            build(&diffuse, &plt("polarimetric")),
            Some("polarimetric"),
        ),
        (
            "box/bdpt_plt_coherent",
            build(&diffuse, &plt("coherent")),
            Some("coherent"),
        ),
        ("metal_glass/bdpt", build(&metal_glass, bdpt), None),
        (
            "metal_glass/bdpt_plt_auto",
            build(&metal_glass, &plt("auto")),
            Some("coherent"),
        ),
        ("mirror_glass/bdpt", build(&mirror_glass, bdpt), None),
        (
            "mirror_glass/bdpt_plt_auto",
            build(&mirror_glass, &plt("auto")),
            Some("polarimetric"),
        ),
    ];
    let opts = RenderOptions {
        threads: 1,
        ..Default::default()
    };
    for (name, scene, model) in &cases {
        if let Some(m) = model {
            let chosen = scene.wave_model.as_ref().map(|w| w.model.name());
            assert_eq!(chosen, Some(*m), "{name}: the model");
        }
        let mut group = c.benchmark_group(*name);
        group.throughput(Throughput::Elements(32 * 32 * 4));
        group.sample_size(15);
        group.bench_function("32x32_4spp", |b| {
            b.iter(|| render(scene, &opts, &|_| {}).expect("render"))
        });
        group.finish();
    }
}

criterion_group!(benches, bench_integrators);
criterion_main!(benches);
