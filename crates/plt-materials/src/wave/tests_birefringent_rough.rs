//! `thindielectric` with Gaussian-rough faces under `bdpt_plt`, against oracles that do not call the
//! code under test: q = 0 is the smooth slab bit for bit; energy conservation of a lossless slab
//! (the lobes carry 1 − α of every beam, any polarisation and coherence); narrow lobes split as the
//! smooth slab at ϑi (textbook R′ = ½Σ 2R/(1 + R)); the lobes' peaks at the mirror and
//! straight-through directions (geometry); crossed polarisers scaled by Davies' α; finiteness at the
//! extremes.

use super::tests::{dielectric_total, disk_integral, envelope_value, one_wl, toward, up, wave};
use super::tests_birefringent::{analysed, beam_at, scatter, slab_xml};
use super::*;
use glam::{DVec2, DVec3};
use plt_beam::Beam;
use std::f64::consts::{FRAC_PI_2, TAU};

/// [`slab_xml`] with faces of rms height `q` µm and σs² `sigma2` µm².
fn rough_xml(n: f64, dn: f64, d: f64, axis: DVec3, q: f64, sigma2: f64) -> String {
    slab_xml(n, dn, d, axis).replace(
        "</bsdf>",
        &format!(
            "<float name=\"q\" value=\"{q}\"/><float name=\"sigma2\" value=\"{sigma2}\"/></bsdf>"
        ),
    )
}

/// Davies' α = exp(−(2 k q cos ϑi)²) in vacuum, from its definition.
fn davies(q_um: f64, lambda_nm: f64, cos: f64) -> f64 {
    let k = TAU / (lambda_nm * 1e-9);
    (-(2.0 * k * q_um * 1e-6 * cos).powi(2)).exp()
}

/// The scattered (non-delta) beam for `beam` from `s` into `r`.
fn scattered(b: &WaveBsdf, beam: Beam, s: DVec3, r: DVec3, lambda_nm: f32) -> Beam {
    let wl = one_wl(lambda_nm);
    let ctx = WaveContext::new(glam::Vec2::ZERO, &wl);
    let mut beams = [beam];
    b.scatter_beams(&mut beams, s, r, false, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0]
}

fn mirror(s: DVec3) -> DVec3 {
    DVec3::new(-s.x, -s.y, s.z)
}

/// r̂ with tangent part `p` on the side of ŝ (`through` = false) or beyond the slab.
fn side(s: DVec3, p: DVec2, through: bool) -> DVec3 {
    let r = up(p);
    if through == (s.z > 0.0) {
        DVec3::new(r.x, r.y, -r.z)
    } else {
        r
    }
}

/// (specular R + T, lobe R, lobe T) of one beam: deltas × |cos|, lobes integrated over r̂⊥
/// (Gauss–Legendre × trapezoid) about the lobe centre −ŝ⊥ out to `radius`, or over the whole disk
/// about its centre for `radius` = None (no cut by the rim inside the rule).
fn budget(b: &WaveBsdf, beam: Beam, s: DVec3, lambda: f32, radius: Option<f64>) -> (f64, f64, f64) {
    let c = s.z.abs();
    let spec = (scatter(b, beam, s, mirror(s), lambda).radiance()
        + scatter(b, beam, s, -s, lambda).radiance())
        * c;
    let (centre, radius) = radius.map_or((DVec2::ZERO, 1.0), |r| (-s.truncate(), r));
    let lobe = |through: bool| {
        disk_integral(centre, radius, |p| {
            scattered(b, beam, s, side(s, p, through), lambda).radiance()
        })
    };
    (spec, lobe(false), lobe(true))
}

#[test]
fn q_zero_is_the_smooth_slab_bit_for_bit() {
    let axis = DVec3::new(0.3, -0.8, 0.5);
    for (dn, d) in [(0.0, 1e-3), (0.009, 3e-4)] {
        let smooth = wave(&slab_xml(1.544, dn, d, axis));
        let zero = wave(&rough_xml(1.544, dn, d, axis, 0.0, 0.5));
        assert_eq!(smooth.flags(), zero.flags());
        assert!(!zero.flags().contains(BsdfFlags::GLOSSY));
        // 1e−7 µm: (2kq)² < 1.2e−11, α = 1 − 1e−11.
        let tiny = wave(&rough_xml(1.544, dn, d, axis, 1e-7, 0.5));
        let wl = one_wl(550.0);
        let ctx = WaveContext::new(glam::Vec2::ZERO, &wl);
        for deg in [0.0, 35.0, 80.0] {
            let s = toward(deg);
            for r in [mirror(s), -s] {
                for pol in [None, Some(DVec3::Y)] {
                    let b0 = beam_at(550.0, s, 1.0, pol);
                    let (a, z) = (
                        scatter(&smooth, b0, s, r, 550.0),
                        scatter(&zero, b0, s, r, 550.0),
                    );
                    assert_eq!(a.stokes().0, z.stokes().0);
                    assert_eq!(
                        (a.frame, a.theta_x, a.theta_y),
                        (z.frame, z.theta_x, z.theta_y)
                    );
                    let t = scatter(&tiny, b0, s, r, 550.0).stokes().0;
                    assert!((t - a.stokes().0).abs().max_element() < 1e-10, "{t} {a:?}");
                    // No lobes for smooth faces.
                    assert_eq!(
                        scattered(&zero, b0, s, toward(deg + 3.0), 550.0).radiance(),
                        0.0
                    );
                }
                let (sv, rv) = (s.as_vec3(), r.as_vec3());
                assert_eq!(
                    smooth.eval_scalar(sv, rv, true, &ctx)[0],
                    zero.eval_scalar(sv, rv, true, &ctx)[0]
                );
            }
        }
    }
}

#[test]
fn lobes_carry_the_slabs_energy_when_alpha_vanishes() {
    // A lossless slab (R + T = 1: tests_birefringent) with q = 1 µm: α ≤ 1e−3 at every angle up
    // to 80° (the largest at 80°, 830 nm), so nearly all light is in the lobes. Each lobe pair shares its power between
    // the tilted slab's M_R and M_T, whose first rows sum to (1, 0, 0, 0), and the bracket is
    // renormalised over the disk by the exact disk mass: total = 1 up to the quadrature of the
    // lobes (256 × 256 nodes over the disk, for lobes ≥ 0.05 wide: ≤ 1e−4 measured).
    let axis = DVec3::new(0.4, 0.2, 0.9);
    for dn in [0.0, 0.009] {
        let b = wave(&rough_xml(1.544, dn, 1e-4, axis, 1.0, 1.0));
        for lambda in [360.0f32, 830.0] {
            for deg in [0.0, 30.0, 60.0, 80.0] {
                let s = toward(deg);
                let alpha = davies(1.0, lambda as f64, s.z);
                assert!(alpha < 2e-3, "{lambda} nm {deg}°: α {alpha}");
                for (r_m, pol) in [(1.0, None), (1.0, Some(DVec3::X)), (1e4, Some(DVec3::Y))] {
                    let beam = beam_at(lambda, s, r_m, pol);
                    let (spec, lr, lt) = budget(&b, beam, s, lambda, None);
                    let total = spec + lr + lt;
                    assert!(
                        (total - 1.0).abs() < 1e-4 && spec <= alpha * (1.0 + 1e-9),
                        "Δn {dn}, {lambda} nm, {deg}°, {r_m} m, {pol:?}: {spec} + {lr} + {lt} = {total}"
                    );
                    // Both lobes carry light (at 80° the tilted slab reflects more than half).
                    assert!(lr > 0.0 && lt > 0.0, "{lr} {lt}");
                }
            }
        }
    }
}

#[test]
fn narrow_lobes_split_as_the_smooth_slab_and_alpha_as_davies() {
    // Coherent light (1e4 m from a default emitter) and σs² = 100 µm²: the lobes are 1/(kσs) ≈ 0.009
    // wide at 550 nm, over which R′ changes by < 1e−3 relative up to 60°: the reflected lobe holds
    // (1 − α) R′(ϑi) within 1 % (textbook Fresnel, incoherent internal reflections per s, p).
    let q = 0.04;
    let b = wave(&rough_xml(1.5, 0.0, 1e-3, DVec3::X, q, 100.0));
    for deg in [0.0, 30.0, 60.0] {
        let s = toward(deg);
        let c1 = s.z;
        let c2 = (1.0 - (1.0 - c1 * c1) / 2.25).sqrt();
        let rs = ((c1 - 1.5 * c2) / (c1 + 1.5 * c2)).powi(2);
        let rp = ((1.5 * c1 - c2) / (1.5 * c1 + c2)).powi(2);
        let r_sheet = 0.5 * (2.0 * rs / (1.0 + rs) + 2.0 * rp / (1.0 + rp));
        let alpha = davies(q, 550.0, c1);
        assert!(alpha > 0.1 && alpha < 0.9, "both parts matter: {alpha}");
        let beam = beam_at(550.0, s, 1e4, None);
        let (spec, lr, lt) = budget(&b, beam, s, 550.0, Some(0.1));
        let spec_r = scatter(&b, beam, s, mirror(s), 550.0).radiance() * c1;
        assert!(
            (spec - alpha).abs() < 1e-9,
            "{deg}°: specular {spec} vs α {alpha}"
        );
        assert!((spec_r - alpha * r_sheet).abs() < 1e-9, "{deg}°: {spec_r}");
        let want = (1.0 - alpha) * r_sheet;
        assert!(
            (lr - want).abs() < 0.01 * want,
            "{deg}°: lobe R {lr} vs {want}"
        );
        assert!(
            (spec + lr + lt - 1.0).abs() < 1e-4,
            "{deg}°: {spec} {lr} {lt}"
        );
    }
}

#[test]
fn lobes_peak_at_the_mirror_and_straight_through() {
    let b = wave(&rough_xml(
        1.5,
        0.009,
        1e-4,
        DVec3::new(1.0, 1.0, 0.0),
        0.5,
        100.0,
    ));
    for deg in [20.0, 50.0] {
        let s = toward(deg);
        let beam = beam_at(550.0, s, 1e4, None);
        for through in [false, true] {
            // Scan r̂⊥ on a 0.002 grid about −ŝ⊥ (lobe width ≈ 0.009): the peak must be its centre.
            let mut best = (0.0f64, DVec2::ZERO);
            for i in -10..=10 {
                for j in -10..=10 {
                    let p = -s.truncate() + DVec2::new(i as f64, j as f64) * 0.002;
                    let r = side(s, p, through);
                    let v = scattered(&b, beam, s, r, 550.0).radiance();
                    if v > best.0 {
                        best = (v, p);
                    }
                }
            }
            let d = best.1 + s.truncate();
            assert!(
                d.length() < 1e-12,
                "{deg}° through {through}: peak off by {d}"
            );
        }
    }
}

#[test]
fn crossed_polarisers_see_the_retarder_scaled_by_alpha() {
    // Index-matched (the faces reflect 2.5e−11): the specular part is α times the pure retarder,
    // I = α I0 sin²(2φ)·½(1 − cos δ) at normal incidence (γ = 1).
    let (n, dn, lambda, q) = (1.00001, 0.01, 550.0f32, 0.03);
    let alpha = davies(q, lambda as f64, 1.0);
    assert!(alpha > 0.3 && alpha < 0.9, "{alpha}");
    for delta in [FRAC_PI_2, 2.0, std::f64::consts::PI] {
        let d = delta * lambda as f64 * 1e-9 / (TAU * dn);
        for k in 0..8 {
            let phi = k as f64 * std::f64::consts::PI / 16.0;
            let axis = DVec3::new(phi.cos(), phi.sin(), 0.0);
            let b = wave(&rough_xml(n, dn, d, axis, q, 1.0));
            for s in [DVec3::Z, -DVec3::Z] {
                let out = scatter(&b, beam_at(lambda, s, 1.0, Some(DVec3::X)), s, -s, lambda);
                let got = analysed(&out, DVec3::Y, 1.0);
                let want = alpha * (2.0 * phi).sin().powi(2) * 0.5 * (1.0 - delta.cos());
                // Δn is an f32 texture value (relative 3e−8).
                assert!(
                    (got - want).abs() < 1e-7,
                    "δ {delta} φ {phi}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn envelope_conserves_energy_and_everything_is_finite_at_the_extremes() {
    for dn in [0.0, 0.009] {
        for q in [0.02, 1.0] {
            let b = wave(&rough_xml(1.5, dn, 1e-4, DVec3::new(0.0, 1.0, 1.0), q, 1.0));
            for lambda in [360.0f32, 830.0] {
                // Envelope: direct + both lobes = 1 (lossless); its disk mass is tabulated to 3e−4.
                for deg in [0.0, 40.0, 75.0, 89.0] {
                    let total = dielectric_total(deg, 1.0, 1.0, envelope_value(&b, lambda), |f| {
                        disk_integral(DVec2::ZERO, 1.0, f)
                    });
                    assert!(
                        (total - 1.0).abs() < 5e-4,
                        "Δn {dn} q {q} {lambda} nm {deg}°: {total}"
                    );
                }
                let wl = one_wl(lambda);
                let bctx = BsdfContext::new(glam::Vec2::ZERO, &wl);
                for deg in [0.0, 89.9, 89.999999, 90.0] {
                    let s = toward(deg);
                    for r in [
                        mirror(s),
                        -s,
                        toward(-89.9999),
                        -toward(89.99),
                        toward(deg - 1.0),
                    ] {
                        for r_m in [1e-6, 1.0, 1e6] {
                            let beam = beam_at(lambda, s, r_m, Some(DVec3::Y));
                            let v = scattered(&b, beam, s, r, lambda).radiance();
                            assert!(v.is_finite() && v >= 0.0, "{deg}° {r}: {v}");
                        }
                        let (sv, rv) = (s.as_vec3(), r.as_vec3());
                        let ctx = WaveContext::new(glam::Vec2::ZERO, &wl);
                        assert!(b.eval_scalar(sv, rv, false, &ctx).is_finite());
                        assert!(
                            b.eval(sv, rv, &bctx).is_finite() && b.pdf(sv, rv, &bctx).is_finite()
                        );
                    }
                    for u in [0.0, 0.5, 0.999_999] {
                        if let Some(x) = b.sample(s.as_vec3(), u, glam::Vec2::splat(0.7), &bctx) {
                            assert!(x.f.is_finite() && x.pdf.is_finite() && x.pdf > 0.0, "{x:?}");
                        }
                    }
                }
            }
        }
    }
}
