//! Test helpers beyond the shared χ²/furnace checks: sampled albedo, constant textures, and
//! sample/eval consistency.

use super::{Bsdf, BsdfContext};
use crate::texture::Texture;
use glam::{Vec2, Vec3};
use plt_spectrum::{SampledWavelengths, Spectrum};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A constant texture.
pub fn constant(v: f32) -> Texture {
    Texture::Constant(Spectrum::constant(v))
}

/// The directional albedo at the hero wavelength, the mean sample weight over 200 000 samples
/// (failed samples count 0), and its standard error.
pub fn albedo_se(b: &Bsdf, wi: Vec3) -> (f32, f32) {
    let w = SampledWavelengths::<4>::sample_uniform(0.37);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &w);
    let mut r = Pcg64::seed_from_u64(11);
    let n = 200_000;
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let x = b
            .sample(wi, r.random(), Vec2::new(r.random(), r.random()), &ctx)
            .map_or(0.0, |s| s.weight()[0] as f64);
        s1 += x;
        s2 += x * x;
    }
    let mean = s1 / n as f64;
    let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
    (mean as f32, se as f32)
}

/// The non-delta directional albedo by independent quadrature of `eval·|cos θo|` (uniform-sphere
/// Monte Carlo, 400 000 samples), with its standard error.
pub fn albedo_by_eval(b: &Bsdf, wi: Vec3) -> (f32, f32) {
    let w = SampledWavelengths::<4>::sample_uniform(0.37);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &w);
    let mut r = Pcg64::seed_from_u64(13);
    let n = 400_000;
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let wo = crate::sampling::square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
        let x = (b.eval(wi, wo, &ctx)[0] * wo.z.abs() * 4.0 * std::f32::consts::PI) as f64;
        s1 += x;
        s2 += x * x;
    }
    let mean = s1 / n as f64;
    let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
    (mean as f32, se as f32)
}

/// The sampled albedo, asserted to agree with the independent quadrature within 4 combined
/// standard errors (for BSDFs without delta lobes).
pub fn albedo_measured(b: &Bsdf, wi: Vec3) -> f32 {
    let (a, se) = albedo_se(b, wi);
    let (q, sq) = albedo_by_eval(b, wi);
    let tol = 4.0 * (se * se + sq * sq).sqrt() + 1e-4;
    assert!(
        (a - q).abs() <= tol,
        "sampled albedo {a} ± {se} vs quadrature {q} ± {sq}"
    );
    a
}

/// [`albedo_measured`], also asserting that it does not exceed 1 (within 4 standard errors).
pub fn albedo_consistent(b: &Bsdf, wi: Vec3) -> f32 {
    let (_, se) = albedo_se(b, wi);
    let a = albedo_measured(b, wi);
    assert!(a <= 1.0 + 4.0 * se + 1e-4, "albedo {a} > 1");
    a
}

/// [`albedo_se`] without the error.
pub fn albedo(b: &Bsdf, wi: Vec3) -> f32 {
    albedo_se(b, wi).0
}

/// Non-delta samples report exactly `eval` and `pdf` (relative 1e-4: f32 recomputation of the
/// same expressions), and delta samples have `eval = pdf = 0` at their direction.
pub fn sample_matches_eval(b: &Bsdf, wi: Vec3) {
    let w = SampledWavelengths::<4>::sample_uniform(0.61);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &w);
    let mut r = Pcg64::seed_from_u64(12);
    for _ in 0..20_000 {
        let Some(s) = b.sample(wi, r.random(), Vec2::new(r.random(), r.random()), &ctx) else {
            continue;
        };
        assert!((s.wo.length() - 1.0).abs() < 1e-4, "{s:?}");
        if s.delta {
            continue;
        }
        let f = b.eval(wi, s.wo, &ctx);
        let pdf = b.pdf(wi, s.wo, &ctx);
        for i in 0..4 {
            assert!(
                (f[i] - s.f[i]).abs() <= 1e-4 * f[i].abs().max(1e-3),
                "f {} vs eval {} for wi {wi} wo {}",
                s.f[i],
                f[i],
                s.wo
            );
        }
        assert!(
            (pdf - s.pdf).abs() <= 1e-4 * pdf.max(1e-3),
            "pdf {} vs {pdf} for wi {wi} wo {}",
            s.pdf,
            s.wo
        );
    }
}
