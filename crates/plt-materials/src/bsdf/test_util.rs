//! Shared BSDF test checks: white furnace, χ² of sampling against `pdf`, grazing angles. The
//! first two run [`crate::bsdf_test`], the implementation behind `plt chi2`.

use super::{Bsdf, BsdfContext};
use crate::bsdf_test::stats::normal_isf;
use crate::bsdf_test::{test_direction, BsdfSubject, Config, ALBEDO_SLACK};
use glam::{Vec2, Vec3};
use plt_spectrum::SampledWavelengths;
use rand::SeedableRng;
use rand_pcg::Pcg64;

pub fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::sample_uniform(0.37)
}

pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// The configuration of the unit-test checks: the library defaults (2¹⁸ draws, 16 × 32 cells,
/// significance 1e-5 per check, i.e. a family of ~1000 checks across the crate at 0.01).
fn config() -> Config {
    Config::default()
}

fn subject(b: &Bsdf) -> BsdfSubject<'_> {
    BsdfSubject {
        bsdf: b,
        uv: Vec2::new(0.3, 0.4),
        wl: wl(),
    }
}

/// `∫ f(wi, wo) |cos θₒ| dωₒ = albedo` at the hero wavelength, two ways: the mean sample weight
/// `f·|cos|/pdf` of `sample` (delta lobes included), and the quadrature of `eval·|cos|` over the
/// sphere (which does not use `sample`) plus the sampled delta part. Tolerance: `z` standard
/// errors (two-sided at the configured significance) + the quadrature's error estimate +
/// [`ALBEDO_SLACK`]. Importance transport (the albedo is the scattered fraction of the power
/// arriving from `wi`; radiance transport scales refraction by `1/η²`).
pub fn furnace_check(b: &Bsdf, wi: Vec3, albedo: f32) {
    let cfg = config();
    let r = test_direction(&subject(b), wi, &cfg);
    let z = normal_isf(0.5 * cfg.alpha);
    let albedo = albedo as f64;
    let (m, se) = r.albedo[0];
    assert!(
        (m - albedo).abs() <= z * se + ALBEDO_SLACK,
        "sampled furnace: {m} vs {albedo} (se {se}) for wi {wi}"
    );
    let (nd, nd_se) = r.albedo_non_delta[0];
    let (q, qe) = r.albedo_quadrature[0];
    // The delta part's weights are the difference of the two sums: its standard error is at
    // most the sum of theirs.
    let total = q + (m - nd);
    assert!(
        (total - albedo).abs() <= z * (se + nd_se) + qe + ALBEDO_SLACK,
        "eval furnace: quadrature {q} ± {qe} + sampled delta part {} vs {albedo} for wi {wi}",
        m - nd
    );
}

/// Every check of [`crate::bsdf_test`] for one incident direction: χ² of `sample` against
/// `pdf` (adaptive quadrature of each cell, delta samples counted apart), the non-delta
/// fraction against `∫ pdf`, per-sample soundness and `sample` = `eval`/`pdf`, albedo ≤ 1 (= 1
/// when lossless) and sampled = quadrature. Fails with the whole report.
pub fn chi2_check(b: &Bsdf, wi: Vec3) {
    let r = test_direction(&subject(b), wi, &config());
    assert!(r.passed(), "wi {wi}: {:#?}", r);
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
