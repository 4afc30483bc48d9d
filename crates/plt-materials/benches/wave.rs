//! Per-call cost of the wave BSDFs (`cargo bench -p plt-materials --bench wave`): the envelope's
//! sample and pdf (4 hero wavelengths, as the subpath sampling of `bdpt_plt` calls them), the full
//! evaluation of 16 beams (the forward walk, `spectralSamples` = 16) and the polarimetric model's
//! scattering of 16 Stokes vectors in one frame (`scatter_polarised`), per material; for the rough
//! conductor and the grating also with the weakly coherent light of an LED (A = 1 mm², Ω = 1e−6 sr at
//! 1 m, `grating-disc-led.xml`), whose broad lobes take the disk-mass quadrature instead of its
//! narrow-lobe shortcut.

use criterion::{criterion_group, criterion_main, Criterion};
use glam::{DVec3, Vec2, Vec3};
use plt_beam::{Beam, Frame, Stokes};
use plt_materials::wave::polarised::Polarised;
use plt_materials::wave::{build_wave_bsdf, WaveBsdf, WaveContext, WaveSettings};
use plt_materials::{BsdfContext, BuildCache};
use plt_spectrum::SampledWavelengths;
use plt_xml::{LoadOptions, ObjectKind};
use std::hint::black_box;
use std::path::Path;

const MATERIALS: &[(&str, &str)] = &[
    ("diffuse", r#"<bsdf type="diffuse"/>"#),
    (
        "gaussian conductor",
        r#"<bsdf type="conductor"><float name="q" value="0.05"/><float name="sigma2" value="0.5"/></bsdf>"#,
    ),
    (
        "gaussian dielectric",
        r#"<bsdf type="dielectric"><float name="q" value="0.05"/><float name="sigma2" value="1"/></bsdf>"#,
    ),
    ("smooth dielectric", r#"<bsdf type="dielectric"/>"#),
    (
        "k-correlation conductor",
        r#"<bsdf type="conductor"><float name="q" value="0.05"/><string name="psd" value="kcorrelation"/><float name="B" value="1"/><float name="C" value="2"/></bsdf>"#,
    ),
    (
        "k-correlation dielectric",
        r#"<bsdf type="dielectric"><float name="q" value="0.05"/><string name="psd" value="kcorrelation"/><float name="B" value="1"/><float name="C" value="2"/></bsdf>"#,
    ),
    (
        "polarizer",
        r#"<bsdf type="polarizer"><float name="theta" value="30"/></bsdf>"#,
    ),
    (
        "roughconductor (mapped)",
        r#"<bsdf type="roughconductor"/>"#,
    ),
    ("roughplastic (coated)", r#"<bsdf type="roughplastic"/>"#),
    ("plastic (coated)", r#"<bsdf type="plastic"/>"#),
    ("phong (incoherent)", r#"<bsdf type="phong"/>"#),
    (
        "birefringent thindielectric",
        r#"<bsdf type="thindielectric"><float name="birefringence" value="0.002"/><vector name="opticAxis" x="1" y="1" z="0"/></bsdf>"#,
    ),
    (
        "grating (Al, 4 µm)",
        r#"<bsdf type="grating"><float name="pitch" value="4"/><float name="height" value="0.25"/><string name="material" value="Al"/></bsdf>"#,
    ),
];

fn build(xml: &str) -> WaveBsdf {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, Path::new("bench.xml"), &LoadOptions::default()).unwrap();
    let objs = t.root.props.objects(ObjectKind::Bsdf);
    build_wave_bsdf(
        objs[0],
        &mut BuildCache::new(),
        &WaveSettings::default(),
        &mut Vec::new(),
    )
    .unwrap()
}

fn wave(c: &mut Criterion) {
    let wl4 = SampledWavelengths::<4>::sample_visible(0.37);
    let wl16 = SampledWavelengths::<16>::sample_visible(0.37);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &wl4);
    let wctx = WaveContext::new(Vec2::new(0.3, 0.6), &wl16);
    let wi = Vec3::new(0.3, 0.2, 0.93).normalize();
    let s = DVec3::new(0.3, 0.2, 0.93).normalize();
    let r = DVec3::new(-0.2, -0.35, 0.91).normalize();
    let beams: [Beam; 16] = std::array::from_fn(|i| {
        let mut b = Beam::emitted(
            wl16.lambda(i) as f64 * 1e-9,
            1.0,
            Frame::from_z(-s),
            0.0,
            0.0,
        );
        b.propagate(1.0, 1.0);
        b
    });
    for (name, xml) in MATERIALS {
        let m = build(xml);
        let mut g = c.benchmark_group(*name);
        g.bench_function("envelope sample (4 λ)", |b| {
            b.iter(|| {
                m.sample(
                    black_box(wi),
                    black_box(0.6),
                    black_box(Vec2::new(0.3, 0.7)),
                    &ctx,
                )
            })
        });
        let wo = Vec3::new(-0.2, -0.35, 0.91).normalize();
        g.bench_function("envelope pdf (4 λ)", |b| {
            b.iter(|| m.pdf(black_box(wi), black_box(wo), &ctx))
        });
        g.bench_function("envelope eval (4 λ)", |b| {
            b.iter(|| m.eval(black_box(wi), black_box(wo), &ctx))
        });
        let delta = matches!(
            name,
            &"smooth dielectric"
                | &"polarizer"
                | &"plastic (coated)"
                | &"birefringent thindielectric"
        );
        let rr = if *name == "polarizer" {
            -s
        } else if delta {
            DVec3::new(-s.x, -s.y, s.z)
        } else {
            r
        };
        g.bench_function("full evaluation (16 beams)", |b| {
            b.iter(|| {
                let mut bs = beams;
                m.scatter_beams(&mut bs, black_box(s), black_box(rr), delta, &wctx);
                bs
            })
        });
        let mut light = Polarised::<16>::dark();
        light.frame = Frame::from_z(-s);
        light.stokes = [Stokes::new(1.0, 0.3, -0.2, 0.1); 16];
        g.bench_function("polarised (16 λ)", |b| {
            b.iter(|| {
                let mut l = light;
                let f = m.scatter_polarised(&mut l, black_box(s), black_box(rr), delta, &wctx);
                (l, f)
            })
        });
        if matches!(name, &"gaussian conductor" | &"grating (Al, 4 µm)") {
            let led: [Beam; 16] = std::array::from_fn(|i| {
                let mut b = Beam::emitted(
                    wl16.lambda(i) as f64 * 1e-9,
                    1.0,
                    Frame::from_z(-s),
                    1e-6,
                    1e-6,
                );
                b.propagate(1.0, 1.0);
                b
            });
            g.bench_function("full evaluation (16 beams, LED coherence)", |b| {
                b.iter(|| {
                    let mut bs = led;
                    m.scatter_beams(&mut bs, black_box(s), black_box(rr), delta, &wctx);
                    bs
                })
            });
        }
        g.finish();
    }
}

criterion_group!(benches, wave);
criterion_main!(benches);
