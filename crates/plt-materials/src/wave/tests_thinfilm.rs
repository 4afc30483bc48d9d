//! `thinfilm` under `bdpt_plt`: the mirror carries the Airy reflectance for coherent light, the
//! incoherent multiple-reflection sum for weakly coherent light at oblique incidence, and at normal
//! incidence the same for both (no shear). Oracles: plt-beam's film at σ = ∞ / σ = 0 (itself tested
//! against the closed Airy form and the spec's figures).

use super::tests::{one_wl, toward, wave};
use super::*;
use glam::DVec3;
use num_complex::Complex64;
use plt_beam::thin_film::ThinFilm as Film;
use plt_beam::{Beam, Frame};

const SCARAB: &str = "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"3000\"/><float name=\"filmIOR\" value=\"1.5\"/>\
    <string name=\"extIOR\" value=\"vacuum\"/><bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.2\"/>\
    <spectrum name=\"k\" value=\"3\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf></bsdf>";

fn reflected(b: &WaveBsdf, lambda: f32, deg: f64, r_m: f64) -> f64 {
    let s = toward(deg);
    let mut beam = Beam::emitted(lambda as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    beam.propagate(r_m, 1.0);
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam];
    let r = DVec3::new(-s.x, -s.y, s.z);
    b.scatter_beams(&mut beams, s, r, true, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance() * r.z
}

/// The film's s/p-averaged reflectance for transverse coherence `sigma` and longitudinal `sigma_zz`.
fn oracle2(lambda: f32, deg: f64, sigma: f64, sigma_zz: f64) -> f64 {
    let f = Film {
        n0: 1.0,
        n_f: 1.5,
        d_m: 3e-6,
        eta_s: Complex64::new(0.2, 3.0),
    };
    let (rs, rp) = f
        .reflection(
            deg.to_radians().cos(),
            lambda as f64 * 1e-9,
            sigma,
            sigma_zz,
        )
        .powers();
    0.5 * (rs + rp)
}

fn oracle(lambda: f32, deg: f64, sigma: f64) -> f64 {
    oracle2(lambda, deg, sigma, sigma)
}

#[test]
fn thin_film_fringes_follow_the_coherence_of_the_light() {
    let b = wave(SCARAB);
    for lambda in [550.0f32, 650.0] {
        // Normal incidence: the same whatever the transverse coherence — Airy with the beam's
        // longitudinal σzz = 1 mm (a 4e−5 effect on the fringe contrast), ≈ the spec's 0.853 / 0.932.
        let want = oracle2(lambda, 0.0, f64::INFINITY, 1e-3);
        for r_m in [1.0, 1e4] {
            let got = reflected(&b, lambda, 0.0, r_m);
            assert!(
                (got - want).abs() < 1e-7,
                "{lambda} nm, {r_m} m: {got} vs {want}"
            );
        }
        assert!((want - oracle(lambda, 0.0, f64::INFINITY)).abs() < 1e-4);
        // 45°: 10 km away (coherence ≈ 0.3 mm ≫ the 2 µm shear) → Airy; 1 m away (≈ 35 nm) →
        // the incoherent sum.
        let coherent = reflected(&b, lambda, 45.0, 1e4);
        let weak = reflected(&b, lambda, 45.0, 1.0);
        let (airy, inc) = (
            oracle(lambda, 45.0, f64::INFINITY),
            oracle(lambda, 45.0, 0.0),
        );
        assert!(
            (coherent - airy).abs() < 1e-3,
            "{lambda}: {coherent} vs Airy {airy}"
        );
        assert!(
            (weak - inc).abs() < 1e-3,
            "{lambda}: {weak} vs incoherent {inc}"
        );
        assert!(
            (airy - inc).abs() > 0.01,
            "the test must tell them apart: {airy} {inc}"
        );
    }
}

#[test]
fn thin_film_envelope_is_the_incoherent_sum_and_classical_is_airy() {
    let b = wave(SCARAB);
    let wl = one_wl(550.0);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let wi = toward(30.0).as_vec3();
    let s = b.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
    let r = (s.f[0] * s.wo.z / s.pdf) as f64;
    assert!((r - oracle(550.0, 30.0, 0.0)).abs() < 1e-5, "{r}");
}

const ON_GLASS: &str = "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"2000\"/><float name=\"filmIOR\" value=\"1.33\"/>\
    <string name=\"extIOR\" value=\"vacuum\"/><bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/>\
    <string name=\"extIOR\" value=\"vacuum\"/></bsdf></bsdf>";

/// The scattered beam's S0 · |cos θo| for light from `s` into `r` (delta lobes), `r_m` from its source.
fn scattered(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3, r_m: f64, delta: bool) -> f64 {
    let mut beam = Beam::emitted(lambda as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    beam.propagate(r_m, 1.0);
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam];
    b.scatter_beams(&mut beams, s, r, delta, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance() * r.z.abs()
}

#[test]
fn a_film_on_glass_reflects_and_transmits_with_the_light_s_coherence() {
    let b = wave(ON_GLASS);
    let glass = Film {
        n0: 1.0,
        n_f: 1.33,
        d_m: 2e-6,
        eta_s: Complex64::new(1.5, 0.0),
    };
    let s = toward(45.0);
    let reflected_dir = DVec3::new(-s.x, -s.y, s.z);
    // Snell into n = 1.5: the tangential part shrinks by 1/1.5.
    let t = DVec3::new(-s.x / 1.5, -s.y / 1.5, 0.0);
    let refracted_dir = DVec3::new(t.x, t.y, -(1.0 - t.length_squared()).sqrt());
    let cos = s.z;
    for lambda in [450.0f32, 600.0] {
        let l = lambda as f64 * 1e-9;
        let mut seen = Vec::new();
        for (r_m, sigma) in [(1e4, f64::INFINITY), (1.0, 0.0)] {
            let r = scattered(&b, lambda, s, reflected_dir, r_m, true);
            // Radiance entering glass grows by n² (L/n² is invariant).
            let t = scattered(&b, lambda, s, refracted_dir, r_m, true) / (1.5 * 1.5);
            let want_r = glass.reflection(cos, l, sigma, sigma).unpolarised();
            let want_t = glass.transmission(cos, l, sigma, sigma).unpolarised();
            assert!(
                (r - want_r).abs() < 2e-3 && (t - want_t).abs() < 2e-3,
                "{lambda} nm, {r_m} m: R {r} vs {want_r}, T {t} vs {want_t}"
            );
            assert!(
                (r + t - 1.0).abs() < 1e-6,
                "{lambda} nm, {r_m} m: {r} + {t}"
            );
            seen.push(r);
        }
        assert!(
            (seen[0] - seen[1]).abs() > 5e-3,
            "coherent and incoherent differ: {seen:?}"
        );
    }
}

#[test]
fn a_rough_film_s_full_evaluation_is_its_envelope_for_weakly_coherent_light() {
    let b = wave("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"1500\"/>\
        <bsdf type=\"roughconductor\"><string name=\"material\" value=\"Ag\"/><float name=\"alpha\" value=\"0.2\"/></bsdf></bsdf>");
    let s = toward(40.0);
    let r = DVec3::new(-0.4, 0.1, 0.91).normalize();
    for lambda in [450.0f32, 600.0] {
        let wl = one_wl(lambda);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        let scalar = b.eval_scalar(s.as_vec3(), r.as_vec3(), false, &ctx)[0] as f64 * r.z;
        assert!(scalar > 0.0);
        // 1 m from its source the beam's coherence (≈ 35 nm) ≪ the film's micrometre shear.
        let weak = scattered(&b, lambda, s, r, 1.0, false);
        assert!(
            (weak - scalar).abs() < 1e-4 * scalar,
            "{lambda}: {weak} vs {scalar}"
        );
        // 10 km away the fringes return: a different value.
        let coherent = scattered(&b, lambda, s, r, 1e4, false);
        assert!(
            (coherent - scalar).abs() > 1e-3 * scalar,
            "{lambda}: {coherent} vs {scalar}"
        );
        // The delta part of a rough film is empty.
        assert_eq!(b.eval_scalar(s.as_vec3(), r.as_vec3(), true, &ctx)[0], 0.0);
    }
}
