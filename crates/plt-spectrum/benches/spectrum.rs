//! Criterion benchmark of `Spectrum::sample` (issue 14: spectra are ~8 % of a `path` render): 4 hero
//! wavelengths of 1024 stratified visible samples looked up in a piecewise-linear spectrum on evenly
//! spaced knots (the Cornell box's 76 knots every 4 nm, found from the spacing), on uneven knots (a
//! binary search), an RGB albedo sigmoid, an RGB illuminant (sigmoid × D65) and a blackbody.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use plt_spectrum::{RgbIntent, SampledWavelengths, Spectrum};
use std::hint::black_box;

const SAMPLES: usize = 1024;

fn wavelengths() -> Vec<SampledWavelengths<4>> {
    (0..SAMPLES)
        .map(|i| SampledWavelengths::sample_visible((i as f32 + 0.5) / SAMPLES as f32))
        .collect()
}

fn spectra() -> Vec<(&'static str, Spectrum)> {
    let even: Vec<f32> = (0..76).map(|i| 400.0 + 4.0 * i as f32).collect();
    let values: Vec<f32> = even.iter().map(|l| 0.3 + 0.2 * (l / 37.0).sin()).collect();
    // The same count of knots, spaced unevenly (denser toward the blue).
    let uneven: Vec<f32> = (0..76)
        .map(|i| 360.0 + 470.0 * (i as f32 / 75.0).powf(1.3))
        .collect();
    vec![
        (
            "even_76",
            Spectrum::piecewise_linear(&even, &values).unwrap(),
        ),
        (
            "uneven_76",
            Spectrum::piecewise_linear(&uneven, &values).unwrap(),
        ),
        (
            "rgb_albedo",
            Spectrum::from_rgb([0.7, 0.3, 0.1], RgbIntent::Albedo),
        ),
        (
            "rgb_illuminant",
            Spectrum::from_rgb([8.0, 6.0, 3.0], RgbIntent::Illuminant),
        ),
        ("blackbody", Spectrum::blackbody(3000.0, 1.0)),
    ]
}

fn bench_sample(c: &mut Criterion) {
    let wls = wavelengths();
    let mut group = c.benchmark_group("spectrum_sample");
    group.throughput(Throughput::Elements(SAMPLES as u64));
    for (name, s) in spectra() {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for wl in &wls {
                    acc += s.sample(black_box(wl)).average();
                }
                black_box(acc)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_sample);
criterion_main!(benches);
