//! Criterion benchmark of the filtered bitmap lookups (issue 14: EWA was 43 % of a sponza render
//! before its row spans): 1024 lookups into a 512² pyramid with footprints from isotropic to 40:1,
//! at every angle and over three orders of size, filtered trilinearly and with EWA.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::Vec2;
use plt_materials::texture::mipmap::{Level, MipMap};
use plt_materials::texture::WrapMode;
use std::hint::black_box;

const SIZE: usize = 512;
const LOOKUPS: usize = 1024;

fn pyramid() -> MipMap {
    let texels = (0..SIZE * SIZE)
        .map(|i| {
            let (x, y) = ((i % SIZE) as f32, (i / SIZE) as f32);
            [
                0.5 + 0.5 * (x / 7.0).sin(),
                0.5 + 0.5 * (y / 11.0).cos(),
                ((x + y) / 64.0).fract(),
            ]
        })
        .collect();
    let base = Level {
        width: SIZE,
        height: SIZE,
        texels,
    };
    MipMap::new(base, WrapMode::Repeat, WrapMode::Repeat, true)
}

/// (uv, ∂uv/∂x, ∂uv/∂y): a major axis of 1/4096 to 1/16 of the texture, eccentricity 1 to 40, any angle.
fn footprints() -> Vec<(Vec2, Vec2, Vec2)> {
    (0..LOOKUPS)
        .map(|i| {
            let t = i as f32 / LOOKUPS as f32;
            let uv = Vec2::new((t * 97.0).fract(), (t * 61.0).fract());
            let major = 2f32.powf(-12.0 + 8.0 * (t * 13.0).fract());
            let ecc = 1.0 + 39.0 * (t * 7.0).fract();
            let (s, c) = (std::f32::consts::PI * (t * 5.0).fract()).sin_cos();
            (
                uv,
                Vec2::new(c, s) * major,
                Vec2::new(-s, c) * (major / ecc),
            )
        })
        .collect()
}

fn bench_filtered(c: &mut Criterion) {
    let map = pyramid();
    let fp = footprints();
    let mut group = c.benchmark_group("texture_filtered");
    group.throughput(Throughput::Elements(LOOKUPS as u64));
    for (name, ewa) in [("trilinear", false), ("ewa", true)] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for &(uv, d0, d1) in &fp {
                    acc += map.eval_filtered(black_box(uv), d0, d1, ewa, 20.0)[0];
                }
                black_box(acc)
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_filtered);
criterion_main!(benches);
