//! `twosided` under the wave model: light from below sees the back child turned by π about x̂ in every
//! method — the envelope's value, pdf and samples, the scalar, and the beams — so the directions the
//! integrator samples are the ones the beams light. Checked on a radial grating at a uv where ĝ is
//! diagonal, where that turn and Mitsuba's z-mirror put the diffraction orders in different places.

use super::tests::{beam, one_wl, wave};
use super::tests_grating::{oracle_direction, toward_az};
use super::*;
use glam::DVec3;

const GRATING: &str = "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.3\"/>\
    <float name=\"height\" value=\"0.15\"/><string name=\"gratingType\" value=\"radial\"/></bsdf>";

/// At this uv the radial grating's ĝ is (0.3, −0.2)/|·|: neither along x̂ nor along ŷ.
const UV: Vec2 = Vec2::new(0.8, 0.3);

fn turn(v: DVec3) -> DVec3 {
    DVec3::new(v.x, -v.y, -v.z)
}

/// Mitsuba's twosided mirror (x, y, −z).
fn mirror(v: DVec3) -> DVec3 {
    DVec3::new(v.x, v.y, -v.z)
}

/// The wrapper and its child alone.
fn bsdfs() -> (WaveBsdf, WaveBsdf) {
    (
        wave(&format!("<bsdf type=\"twosided\">{GRATING}</bsdf>")),
        wave(GRATING),
    )
}

/// The wrapper with a narrow envelope (σ²_min = (3 µm)²), so that its orders are told apart.
fn narrow_two_sided() -> WaveBsdf {
    let doc = format!("<scene version=\"0.6.0\"><bsdf type=\"twosided\">{GRATING}</bsdf></scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("t.xml"), &Default::default()).unwrap();
    let objs = t.root.props.objects(plt_xml::ObjectKind::Bsdf);
    let settings = WaveSettings {
        sigma2_min_m2: 9e-12,
    };
    build_wave_bsdf(
        objs[0],
        &mut crate::BuildCache::new(),
        &settings,
        &mut Vec::new(),
    )
    .unwrap()
}

/// S0 toward `r` of an unpolarised beam from `s` coherent over ≈ 10 µm (Ω/A = 2000 sr/m², 1 m).
fn coherent_s0(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3) -> f64 {
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(UV, &wl);
    let frame = plt_beam::Frame::from_z(-s);
    let mut beams = [plt_beam::Beam::emitted(
        lambda as f64 * 1e-9,
        1.0,
        frame,
        1e-6,
        2e-3,
    )];
    beams[0].propagate(1.0, 1.0);
    b.scatter_beams(&mut beams, s, r, false, &ctx);
    beams[0].radiance()
}

/// S0 leaving toward `r` for the unpolarised unit beam from `s`, and the scalar returned with it.
fn scatter(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3) -> (f64, f32) {
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(UV, &wl);
    let mut beams = [beam(lambda, s)];
    let f = b.scatter_beams_scalar(&mut beams, s, r, false, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    (beams[0].radiance(), f[0])
}

#[test]
fn the_back_is_its_child_turned_in_every_method() {
    let (two, child) = bsdfs();
    let lambda = 550.0;
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(UV, &wl);
    let bctx = ctx.bsdf();
    for (deg, az) in [(20.0, 30.0), (55.0, 200.0), (80.0, 110.0)] {
        let s = -toward_az(deg, az); // from below
        for (rdeg, raz) in [(10.0, 0.0), (35.0, 250.0), (70.0, 45.0)] {
            let r = -toward_az(rdeg, raz);
            let (s32, r32) = (s.as_vec3(), r.as_vec3());
            let (ts, tr) = (turn(s).as_vec3(), turn(r).as_vec3());
            assert_eq!(two.eval(s32, r32, &bctx), child.eval(ts, tr, &bctx));
            assert_eq!(two.pdf(s32, r32, &bctx), child.pdf(ts, tr, &bctx));
            assert_eq!(
                two.eval_scalar(s32, r32, false, &ctx),
                child.eval_scalar(ts, tr, false, &ctx)
            );
            let (s0, f) = scatter(&two, lambda, s, r);
            let (s0_child, f_child) = scatter(&child, lambda, turn(s), turn(r));
            // The turned beam's frame is a rotation of the child's: same power, same scalar.
            assert!(
                (s0 - s0_child).abs() <= 1e-12 * s0_child.abs().max(1e-300),
                "{deg}° {az}° → {rdeg}° {raz}°: {s0} vs {s0_child}"
            );
            // (The scalar may move in its last bit with the incident beam's transverse axes.)
            let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1e-30);
            assert!(close(f, f_child), "{f} vs {f_child}");
            assert!(close(f, two.eval_scalar(s32, r32, false, &ctx)[0]));
        }
        // Samples: the child's, turned back.
        for (u, u2) in [(0.1, Vec2::new(0.3, 0.7)), (0.95, Vec2::new(0.8, 0.2))] {
            let a = two.sample(s.as_vec3(), u, u2, &bctx);
            let b = child.sample(turn(s).as_vec3(), u, u2, &bctx);
            match (a, b) {
                (Some(a), Some(b)) => {
                    assert_eq!(a.wo, turn(b.wo.as_dvec3()).as_vec3());
                    assert_eq!(a.pdf, b.pdf);
                }
                (a, b) => assert_eq!(a.is_some(), b.is_some()),
            }
        }
    }
}

#[test]
fn sampled_directions_and_beams_see_the_same_diffraction_orders_from_below() {
    let (two, child) = (narrow_two_sided(), bsdfs().1);
    let g = super::grating_orders::grating_axis(
        match &child {
            WaveBsdf::Grating(gr) => gr.params.kind,
            other => panic!("{}", other.model_name()),
        },
        UV,
    );
    assert!(g.x.abs() > 0.1 && g.y.abs() > 0.1, "ĝ {g} is on an axis");
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(UV, &wl);
    let bctx = ctx.bsdf();
    let mut checked = 0;
    for (deg, az) in [(25.0, 70.0), (50.0, 160.0), (40.0, 250.0)] {
        let s = -toward_az(deg, az);
        for n in [-1, 1] {
            // Order n of the back: the grating equation in the back's (turned) frame.
            let Some(d) = oracle_direction(turn(s), g, n, 550e-9 / 1.3e-6) else {
                continue;
            };
            let r = turn(d);
            // Where Mitsuba's mirror would put the order instead (far enough to tell apart).
            let r_mirror = mirror(d);
            if r.angle_between(r_mirror) < 0.2 {
                continue;
            }
            checked += 1;
            let pdf = |w: DVec3| two.pdf(s.as_vec3(), w.as_vec3(), &bctx) as f64;
            let s0 = coherent_s0(&two, 550.0, s, r);
            let s0_mirror = coherent_s0(&two, 550.0, s, r_mirror);
            assert!(
                // (The order's lobe is ≈ 0.03 wide: its pdf peaks at ~30–70 per sr.)
                pdf(r) > 1.0 && pdf(r) > 10.0 * pdf(r_mirror) && s0 > 10.0 * s0_mirror,
                "{deg}° {az}° order {n}: pdf {} vs {} at the mirror, S0 {s0} vs {s0_mirror}",
                pdf(r),
                pdf(r_mirror)
            );
        }
    }
    assert!(checked >= 4, "{checked} orders checked");
}
