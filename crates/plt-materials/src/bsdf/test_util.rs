//! Shared BSDF test checks: white furnace, χ² of sampling against `pdf`, grazing angles.

use super::{Bsdf, BsdfContext};
use crate::sampling::square_to_uniform_sphere;
use glam::{Vec2, Vec3};
use plt_spectrum::SampledWavelengths;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f32::consts::PI;

pub fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::sample_uniform(0.37)
}

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// `∫ f(wi, wo) |cos θₒ| dωₒ = albedo` two ways: the mean sample weight `f·cos/pdf` of
/// `sample`, and an independent uniform-sphere Monte Carlo estimate over `eval`. Tolerance: 5
/// standard errors of each estimator (measured from the samples) plus 1e-4 for f32 sums.
pub fn furnace_check(b: &Bsdf, wi: Vec3, albedo: f32) {
    let w = wl();
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &w);
    let mut r = rng(1);
    let n = 200_000;
    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let x = match b.sample(wi, r.random(), Vec2::new(r.random(), r.random()), &ctx) {
            Some(s) if s.pdf > 0.0 => (s.f[0] * s.wo.z.abs() / s.pdf) as f64,
            _ => 0.0,
        };
        s1 += x;
        s2 += x * x;
    }
    let mean = s1 / n as f64;
    let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
    assert!(
        (mean - albedo as f64).abs() <= 5.0 * se + 1e-4,
        "sampled furnace: {mean} vs {albedo} (se {se}) for wi {wi}"
    );

    let (mut s1, mut s2) = (0.0f64, 0.0f64);
    for _ in 0..n {
        let wo = square_to_uniform_sphere(Vec2::new(r.random(), r.random()));
        let x = (b.eval(wi, wo, &ctx)[0] * wo.z.abs() * 4.0 * PI) as f64;
        s1 += x;
        s2 += x * x;
    }
    let mean = s1 / n as f64;
    let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
    assert!(
        (mean - albedo as f64).abs() <= 5.0 * se + 1e-4,
        "eval furnace: {mean} vs {albedo} (se {se}) for wi {wi}"
    );
}

/// Pearson χ² test of `sample`'s directions against `pdf` on a (cos θ, φ) grid over the
/// sphere; expected counts from `pdf` integrated over each cell by a 6×6 midpoint rule.
/// Cells with expected count < 5 are pooled. Rejects at z > 4 of the Wilson–Hilferty normal
/// approximation (significance ≈ 3e-5; the seed is fixed, so the test is deterministic).
pub fn chi2_check(b: &Bsdf, wi: Vec3) {
    let w = wl();
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &w);
    let (nt, np) = (20usize, 40usize);
    let n = 500_000usize;
    let mut obs = vec![0f64; nt * np];
    let mut r = rng(2);
    let cell = |d: Vec3| -> usize {
        let t = (((d.z.clamp(-1.0, 1.0) + 1.0) * 0.5 * nt as f32) as usize).min(nt - 1);
        let phi = d.y.atan2(d.x).rem_euclid(2.0 * PI);
        let p = ((phi / (2.0 * PI) * np as f32) as usize).min(np - 1);
        t * np + p
    };
    for _ in 0..n {
        if let Some(s) = b.sample(wi, r.random(), Vec2::new(r.random(), r.random()), &ctx) {
            if s.pdf > 0.0 && !s.delta {
                obs[cell(s.wo)] += 1.0;
            }
        }
    }
    let mut exp = vec![0f64; nt * np];
    let sub = 24;
    for t in 0..nt {
        for p in 0..np {
            let mut acc = 0.0f64;
            for i in 0..sub {
                for j in 0..sub {
                    let z = -1.0 + 2.0 * (t as f32 + (i as f32 + 0.5) / sub as f32) / nt as f32;
                    let phi = 2.0 * PI * (p as f32 + (j as f32 + 0.5) / sub as f32) / np as f32;
                    let st = (1.0 - z * z).max(0.0).sqrt();
                    let d = Vec3::new(st * phi.cos(), st * phi.sin(), z);
                    acc += b.pdf(wi, d, &ctx) as f64;
                }
            }
            // cell solid angle = (2/nt)·(2π/np); mean pdf over the cell × that
            let area = (2.0 / nt as f64) * (2.0 * std::f64::consts::PI / np as f64);
            exp[t * np + p] = acc / (sub * sub) as f64 * area * n as f64;
        }
    }
    let total_exp: f64 = exp.iter().sum();
    // Delta lobes and failed samples take the rest of the probability: the non-delta pdf
    // integrates to at most 1 (1 % slack for the midpoint rule).
    assert!(
        total_exp / n as f64 <= 1.01,
        "pdf integrates to {}",
        total_exp / n as f64
    );
    // pool small cells
    let (mut chi2, mut dof) = (0.0f64, 0usize);
    let (mut pool_o, mut pool_e) = (0.0, 0.0);
    for (o, e) in obs.iter().zip(&exp) {
        if *e < 5.0 {
            pool_o += o;
            pool_e += e;
            if *e == 0.0 {
                assert!(*o == 0.0, "samples where pdf = 0");
            }
        } else {
            chi2 += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    if pool_e >= 5.0 {
        chi2 += (pool_o - pool_e) * (pool_o - pool_e) / pool_e;
        dof += 1;
    }
    let k = (dof - 1) as f64;
    let z = ((chi2 / k).powf(1.0 / 3.0) - (1.0 - 2.0 / (9.0 * k))) / (2.0 / (9.0 * k)).sqrt();
    assert!(z < 4.0, "χ² = {chi2} with {k} dof (z = {z})");
}

/// No NaN/Inf from `eval`, `pdf`, `sample` at and near grazing angles and at sample corners.
pub fn no_nan_at_grazing(b: &Bsdf) {
    let w = wl();
    let ctx = BsdfContext::new(Vec2::new(0.5, 0.5), &w);
    let dirs = [
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(1.0, 0.0, 1e-7).normalize(),
        Vec3::new(1.0, 0.0, -1e-7).normalize(),
        Vec3::new(0.0, 1.0, -0.0),
        Vec3::Z,
        -Vec3::Z,
    ];
    let us = [0.0, 0.5, 1.0 - f32::EPSILON / 2.0];
    for wi in dirs {
        for wo in dirs {
            assert!(b.eval(wi, wo, &ctx).is_finite(), "{wi} {wo}");
            assert!(b.pdf(wi, wo, &ctx).is_finite(), "{wi} {wo}");
        }
        for &u in &us {
            for &ux in &us {
                for &uy in &us {
                    if let Some(s) = b.sample(wi, u, Vec2::new(ux, uy), &ctx) {
                        assert!(
                            s.f.is_finite() && s.pdf.is_finite() && s.wo.is_finite(),
                            "{wi} {s:?}"
                        );
                        assert!(s.pdf > 0.0);
                    }
                }
            }
        }
    }
}
