//! `thindielectric` under `bdpt_plt`: crossed polarisers through the plugin (an index-matched slab, so
//! the faces vanish and the oracle is exact: I = I0 sin²(2φ)·½(1 − cos δ), δ = 2πΔn d/λ), the
//! light's own coherence at an oblique walk-off (oracles: plt-beam's slab at σ = ∞ / σ = 0, itself
//! tested against textbook uniaxial optics), Brewster, energy, the envelope, and the extremes.

use super::tests::{one_wl, toward, wave};
use super::*;
use glam::DVec3;
use plt_beam::birefringent_slab::BirefringentSlab;
use plt_beam::{Beam, Frame, Mueller, Stokes};
use std::f64::consts::{FRAC_PI_2, TAU};

pub(super) fn slab_xml(n: f64, dn: f64, d: f64, axis: DVec3) -> String {
    format!(
        "<bsdf type=\"thindielectric\"><float name=\"intIOR\" value=\"{n}\"/><string name=\"extIOR\" value=\"vacuum\"/>\
         <float name=\"birefringence\" value=\"{dn}\"/><float name=\"thickness\" value=\"{d}\"/>\
         <vector name=\"opticAxis\" x=\"{}\" y=\"{}\" z=\"{}\"/></bsdf>",
        axis.x, axis.y, axis.z
    )
}

/// A beam along −`s` that has travelled `r_m` from a default emitter, with Stokes `st` given as a
/// linear polarisation at local-frame direction `pol` (or unpolarised if `None`).
pub(super) fn beam_at(lambda_nm: f32, s: DVec3, r_m: f64, pol: Option<DVec3>) -> Beam {
    let mut b = Beam::emitted(lambda_nm as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    b.propagate(r_m, 1.0);
    if let Some(p) = pol {
        let a = p.dot(b.frame.y).atan2(p.dot(b.frame.x));
        b.set_stokes(Stokes::linear(1.0, a));
    }
    b
}

/// Scatters one beam; returns it (value includes 1/|cos θo|).
pub(super) fn scatter(b: &WaveBsdf, beam: Beam, s: DVec3, r: DVec3, lambda_nm: f32) -> Beam {
    let wl = one_wl(lambda_nm);
    let ctx = WaveContext::new(glam::Vec2::ZERO, &wl);
    let mut beams = [beam];
    b.scatter_beams(&mut beams, s, r, true, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0]
}

/// The intensity behind an ideal analyser along local-frame direction `a` (× |cos θo|).
pub(super) fn analysed(b: &Beam, a: DVec3, cos_o: f64) -> f64 {
    let ang = a.dot(b.frame.y).atan2(a.dot(b.frame.x));
    Mueller::linear_polariser(ang).apply(b.stokes()).0.x * cos_o
}

#[test]
fn crossed_polarisers_through_the_plugin() {
    // intIOR 1 + 1e−5 in vacuum: R ≈ 2.5e−11, the faces vanish; the slab is a pure retarder.
    let (n, dn, lambda) = (1.00001, 0.01, 550.0f32);
    for delta in [FRAC_PI_2, 2.0, std::f64::consts::PI, 4.5] {
        let d = delta * lambda as f64 * 1e-9 / (TAU * dn);
        for k in 0..8 {
            let phi = k as f64 * std::f64::consts::PI / 16.0;
            let b = wave(&slab_xml(n, dn, d, DVec3::new(phi.cos(), phi.sin(), 0.0)));
            for s in [DVec3::Z, -DVec3::Z] {
                let beam = beam_at(lambda, s, 1.0, Some(DVec3::X));
                let out = scatter(&b, beam, s, -s, lambda);
                let got = analysed(&out, DVec3::Y, 1.0);
                let want = (2.0 * phi).sin().powi(2) * 0.5 * (1.0 - delta.cos());
                // Δn is an f32 texture value (relative 3e−8).
                assert!(
                    (got - want).abs() < 1e-7,
                    "δ {delta} φ {phi} side {}: {got} vs {want}",
                    s.z
                );
            }
        }
    }
}

#[test]
fn oblique_walk_off_uses_the_beams_own_coherence() {
    // Calcite, 100 µm, axis tilted 40° in the plane of incidence, 30°: the routes exit ≈ 10 µm apart.
    let (beta, lambda) = (40f64.to_radians(), 589.0f32);
    let axis = DVec3::new(beta.sin(), 0.0, beta.cos());
    let b = wave(&slab_xml(1.658, -0.172, 1e-4, axis));
    let slab = BirefringentSlab {
        n_ext: 1.0,
        n_o: 1.658,
        delta_n: -0.172,
        d_m: 1e-4,
        axis,
    };
    let s = toward(30.0);
    let o = slab.optics(-s, lambda as f64 * 1e-9);
    let oracle = |sigma: f64| {
        let g = [o.down.gamma(sigma, 1e-3), o.up.gamma(sigma, 1e-3)];
        let m = o.transmission_mueller(g);
        // Polariser at 45° between s and p in the slab frame, analyser crossed.
        let p = |a: f64| Mueller::linear_polariser(a);
        let q = std::f64::consts::FRAC_PI_4;
        p(-q).mul(&m).mul(&p(q)).apply(Stokes::S0).0.x / 0.5
    };
    let (coh, inc) = (oracle(f64::INFINITY), oracle(0.0));
    assert!(
        (coh - inc).abs() > 0.05,
        "the test must tell them apart: {coh} {inc}"
    );
    let f = o.frame;
    let diag = (f.x + f.y).normalize();
    let anti = (f.y - f.x).normalize();
    for (r_m, want) in [(1e4, coh), (1.0, inc)] {
        let beam = beam_at(lambda, s, r_m, Some(diag));
        let out = scatter(&b, beam, s, -s, lambda);
        let got = analysed(&out, anti, s.z);
        assert!((got - want).abs() < 2e-3, "{r_m} m: {got} vs {want}");
    }
}

#[test]
fn plain_sheet_polarises_at_brewster_and_matches_its_envelope() {
    let b = wave("<bsdf type=\"thindielectric\"><float name=\"intIOR\" value=\"1.5\"/><string name=\"extIOR\" value=\"vacuum\"/></bsdf>");
    let WaveBsdf::ThinDielectric(t) = &b else {
        panic!("{}", b.model_name())
    };
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(glam::Vec2::ZERO, &wl);
    for deg in [0.0, 30.0, 1.5f64.atan().to_degrees(), 75.0, 89.0] {
        let s = toward(deg);
        let mirror = DVec3::new(-s.x, -s.y, s.z);
        let refl = scatter(&b, beam_at(550.0, s, 1.0, None), s, mirror, 550.0);
        let tran = scatter(&b, beam_at(550.0, s, 1.0, None), s, -s, 550.0);
        let (r, tr) = (refl.radiance() * s.z, tran.radiance() * s.z);
        // Textbook R′ = ½ Σ 2R/(1 + R) over s and p.
        let c1 = s.z;
        let c2 = (1.0 - (1.0 - c1 * c1) / 2.25).sqrt();
        let rs = ((c1 - 1.5 * c2) / (c1 + 1.5 * c2)).powi(2);
        let rp = ((1.5 * c1 - c2) / (1.5 * c1 + c2)).powi(2);
        let want = 0.5 * (2.0 * rs / (1.0 + rs) + 2.0 * rp / (1.0 + rp));
        assert!(
            (r - want).abs() < 1e-12 && (r + tr - 1.0).abs() < 1e-12,
            "{deg}°: {r} {tr}"
        );
        let env = b.eval_scalar(s.as_vec3(), mirror.as_vec3(), true, &ctx)[0] as f64 * s.z;
        let env_t = b.eval_scalar(s.as_vec3(), (-s).as_vec3(), true, &ctx)[0] as f64 * s.z;
        assert!(
            (env - r).abs() < 1e-6 && (env_t - tr).abs() < 1e-6,
            "{deg}°: {env} {env_t}"
        );
        assert!((t.reflectance(s.z as f32) as f64 - want).abs() < 1e-6);
        if (deg - 56.31).abs() < 0.01 {
            // Brewster: the reflected light is fully s-polarised (x̂ = s of the outgoing frame).
            let st = refl.stokes().0;
            assert!((st.y / st.x - 1.0).abs() < 1e-9, "{st:?}");
            let s_axis = DVec3::Z.cross(-s).normalize();
            assert!(refl.frame.x.cross(s_axis).length() < 1e-12);
        }
    }
    // The envelope samples the same lobes with the same weights.
    let bctx = BsdfContext::new(glam::Vec2::ZERO, &wl);
    let wi = toward(60.0).as_vec3();
    let rs = b.sample(wi, 0.0, glam::Vec2::ZERO, &bctx).unwrap();
    let ts = b.sample(wi, 0.999, glam::Vec2::ZERO, &bctx).unwrap();
    assert!(rs.wo.z > 0.0 && (rs.pdf - t.reflectance(wi.z)).abs() < 1e-7);
    assert!(ts.wo == -wi && (ts.weight()[0] - 1.0).abs() < 1e-6);
}

#[test]
fn birefringent_slab_is_lossless_for_any_polarisation() {
    let axis = DVec3::new(0.3, -0.8, 0.5);
    let b = wave(&slab_xml(1.544, 0.009, 3e-4, axis));
    for deg in [0.0f64, 20.0, 50.0, 80.0] {
        for az in [0.0f64, 1.0, 2.5] {
            let t = deg.to_radians();
            let s = DVec3::new(t.sin() * az.cos(), t.sin() * az.sin(), t.cos());
            let mirror = DVec3::new(-s.x, -s.y, s.z);
            for pol in [None, Some(DVec3::X), Some(DVec3::Y)] {
                for r_m in [1.0, 1e4] {
                    let b0 = beam_at(700.0, s, r_m, pol);
                    let refl = scatter(&b, b0, s, mirror, 700.0).radiance();
                    let tran = scatter(&b, b0, s, -s, 700.0).radiance();
                    let sum = (refl + tran) * s.z;
                    assert!((sum - 1.0).abs() < 1e-9, "{deg}° {az} {pol:?} {r_m}: {sum}");
                }
            }
        }
    }
}

#[test]
fn finite_at_the_extremes() {
    for (n, dn, d) in [
        (1.5, 0.0, 1e-3),
        (1.5, 1e-12, 1e-3),
        (1.5, 0.2, 0.0),
        (1.5, -0.3, 1e-2),
        (1.2, 0.2, 1e-12),
    ] {
        for axis in [DVec3::X, DVec3::Z, DVec3::new(1.0, 1.0, 1.0)] {
            let b = wave(&slab_xml(n, dn, d, axis));
            for deg in [0.0, 45.0, 89.9, 89.999999] {
                for lambda in [360.0f32, 830.0] {
                    let s = toward(deg);
                    for r in [-s, DVec3::new(-s.x, -s.y, s.z)] {
                        for r_m in [1e-6, 1.0, 1e6] {
                            let out = scatter(&b, beam_at(lambda, s, r_m, None), s, r, lambda);
                            assert!(out.radiance() * r.z.abs() <= 1.0 + 1e-9);
                        }
                    }
                }
            }
        }
    }
    // Off the delta directions, or asked for the smooth part: dark.
    let b = wave(&slab_xml(1.5, 0.1, 1e-3, DVec3::X));
    let s = toward(30.0);
    let out = scatter(&b, beam_at(550.0, s, 1.0, None), s, toward(10.0), 550.0);
    assert_eq!(out.radiance(), 0.0);
}
