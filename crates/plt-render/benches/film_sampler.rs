//! Criterion benchmark of the two per-sample costs outside the integrator (issue 14):
//! - `sampler`: the Sobol' stream of a path-like sample (camera 2D + 2D + 1D, then 8 bounces of
//!   2D + 1D + 2D + 1D) for 16 spp of 64 pixels, with one sampler restarted per sample (what the
//!   renderer does) and with a fresh sampler per sample;
//! - `splat`: 4096 samples splatted into a padded 64×64 image block with the exact filter and with
//!   its table, for the film's default gaussian, mitchell and the Cornell box's tent;
//! - `splat_film`: bdpt's light-tracing splats (16 tiles of 4096, uniformly over a 256² film, the
//!   default gaussian's table) applied to the splat film, the pass that sorts them into row bands.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec2;
use plt_render::films::{ImageBlock, Splat, SplatFilm};
use plt_render::rfilters::{FilterTable, Gaussian, Mitchell, RFilter, Tent};
use plt_render::sampler::PixelSampler;
use std::hint::black_box;

const SPP: u32 = 16;
const PIXELS: u32 = 64;

fn path_like(s: &mut PixelSampler) -> f32 {
    let mut acc = s.next_2d().x + s.next_2d().y + s.next_1d();
    for _ in 0..8 {
        acc += s.next_2d().x + s.next_1d() + s.next_2d().y + s.next_1d();
    }
    acc
}

fn bench_sampler(c: &mut Criterion) {
    let mut group = c.benchmark_group("sampler");
    group.throughput(Throughput::Elements((SPP * PIXELS) as u64));
    group.bench_function("per_pixel_restart", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for p in 0..PIXELS {
                let mut s = PixelSampler::for_pixel(p, 7, SPP, 0);
                for i in 0..SPP {
                    s.start(i);
                    acc += path_like(&mut s);
                }
            }
            black_box(acc)
        })
    });
    group.bench_function("fresh_per_sample", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for p in 0..PIXELS {
                for i in 0..SPP {
                    acc += path_like(&mut PixelSampler::new(p, 7, i, SPP, 0));
                }
            }
            black_box(acc)
        })
    });
    group.finish();
}

fn bench_splat(c: &mut Criterion) {
    let positions: Vec<Vec2> = (0..4096u32)
        .map(|k| {
            let mut s = PixelSampler::new(k % 64, k / 64, 0, 1, 1);
            Vec2::new((k % 64) as f32, (k / 64) as f32) + s.next_2d()
        })
        .collect();
    let filters = [
        ("gaussian", RFilter::Gaussian(Gaussian::new(0.5))),
        (
            "mitchell",
            RFilter::Mitchell(Mitchell {
                b: 1.0 / 3.0,
                c: 1.0 / 3.0,
            }),
        ),
        ("tent", RFilter::Tent(Tent)),
    ];
    let mut group = c.benchmark_group("splat");
    group.throughput(Throughput::Elements(positions.len() as u64));
    for (name, f) in &filters {
        let table = FilterTable::new(f);
        let mut block = ImageBlock::padded(0, 0, 64, 64, f, 0);
        group.bench_function(format!("{name}/exact"), |b| {
            b.iter(|| {
                for p in &positions {
                    block.splat(f, *p, &[[1.0, 0.5, 0.25]], 1.0);
                }
            })
        });
        group.bench_function(format!("{name}/table"), |b| {
            b.iter(|| {
                for p in &positions {
                    block.splat(&table, *p, &[[1.0, 0.5, 0.25]], 1.0);
                }
            })
        });
        black_box(block.data()[0]);
    }
    group.finish();
}

fn bench_splat_film(c: &mut Criterion) {
    const SIDE: u32 = 256;
    let tiles: Vec<Vec<Splat>> = (0..16u32)
        .map(|t| {
            (0..4096u32)
                .map(|k| {
                    let mut s = PixelSampler::new(k, t, 0, 1, 3);
                    Splat {
                        pos: s.next_2d() * SIDE as f32,
                        xyz: [1.0, 0.5, 0.25],
                        layer: 0,
                    }
                })
                .collect()
        })
        .collect();
    let f = RFilter::Gaussian(Gaussian::new(0.5));
    let table = FilterTable::new(&f);
    let mut film = SplatFilm::new(SIDE, SIDE, 0, &f);
    let mut group = c.benchmark_group("splat_film");
    group.throughput(Throughput::Elements(16 * 4096));
    group.bench_function("apply_gaussian_256", |b| {
        b.iter(|| film.apply(&table, black_box(&tiles)))
    });
    group.finish();
    black_box(film.data()[0]);
}

criterion_group!(benches, bench_sampler, bench_splat, bench_splat_film);
criterion_main!(benches);
