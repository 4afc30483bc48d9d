//! `twosided` under the wave model: light from below sees the back child mirrored z → −z (Mitsuba's
//! twosided) in every method — the envelope's value, pdf and samples, the scalar, and the beams — so
//! the directions the integrator samples are the ones the beams light. Checked on a radial grating at
//! a uv where ĝ is diagonal, where that mirror and a rotation by π about x̂ put the diffraction orders
//! in different places; and the beams' handedness against that rotation on an achiral child, where
//! the two must agree.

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
fn flip(v: DVec3) -> DVec3 {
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
fn the_back_is_its_child_mirrored_in_every_method() {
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
            let (ts, tr) = (flip(s).as_vec3(), flip(r).as_vec3());
            assert_eq!(two.eval(s32, r32, &bctx), child.eval(ts, tr, &bctx));
            assert_eq!(two.pdf(s32, r32, &bctx), child.pdf(ts, tr, &bctx));
            assert_eq!(
                two.eval_scalar(s32, r32, false, &ctx),
                child.eval_scalar(ts, tr, false, &ctx)
            );
            let (s0, f) = scatter(&two, lambda, s, r);
            let (s0_child, f_child) = scatter(&child, lambda, flip(s), flip(r));
            // Unpolarised light: the same power whatever the beam's transverse axes.
            assert!(
                (s0 - s0_child).abs() <= 1e-12 * s0_child.abs().max(1e-300),
                "{deg}° {az}° → {rdeg}° {raz}°: {s0} vs {s0_child}"
            );
            // (The scalar may move in its last bit with the incident beam's transverse axes.)
            let close = |a: f32, b: f32| (a - b).abs() <= 1e-6 * b.abs().max(1e-30);
            assert!(close(f, f_child), "{f} vs {f_child}");
            assert!(close(f, two.eval_scalar(s32, r32, false, &ctx)[0]));
        }
        // Samples: the child's, mirrored back.
        for (u, u2) in [(0.1, Vec2::new(0.3, 0.7)), (0.95, Vec2::new(0.8, 0.2))] {
            let a = two.sample(s.as_vec3(), u, u2, &bctx);
            let b = child.sample(flip(s).as_vec3(), u, u2, &bctx);
            match (a, b) {
                (Some(a), Some(b)) => {
                    assert_eq!(a.wo, flip(b.wo.as_dvec3()).as_vec3());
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
            // Order n of the back: the grating equation in the back's (mirrored) frame.
            let Some(d) = oracle_direction(flip(s), g, n, 550e-9 / 1.3e-6) else {
                continue;
            };
            let r = flip(d);
            // Where a rotation by π about x̂ would put the order instead (far enough to tell apart).
            let r_mirror = turn(d);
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

/// The world-frame Stokes vector of `b` expressed in `frame` (same propagation direction).
fn stokes_in(b: &plt_beam::Beam, frame: &plt_beam::Frame) -> glam::DVec4 {
    assert!(b.frame.z.dot(frame.z) > 1.0 - 1e-12);
    b.stokes().rotated(b.frame.rotation_angle_to(frame)).0
}

#[test]
fn a_mirrored_achiral_back_polarises_as_the_rotated_one() {
    // A smooth gold mirror has no handedness: seen from below through the mirror (with the beam's
    // handedness corrected) it must reflect polarised light exactly as the same mirror rotated by π
    // about x̂ does. A sign slip in χ or ς (diagonal, circular) under the mirror shows here.
    let two = wave("<bsdf type=\"twosided\"><bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf></bsdf>");
    let child = wave("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>");
    let wl = one_wl(600.0);
    let ctx = WaveContext::new(UV, &wl);
    for (deg, az) in [(30.0, 20.0), (70.0, 135.0)] {
        let s = -toward_az(deg, az);
        let r = DVec3::new(-s.x, -s.y, s.z); // the mirror direction, below
        let mut incident = beam(600.0, s);
        // Elliptical light with a diagonal part: S = (1, 0.2, 0.5, 0.6).
        incident.set_stokes(plt_beam::Stokes(glam::DVec4::new(1.0, 0.2, 0.5, 0.6)));
        let mut mirrored = [incident];
        two.scatter_beams(&mut mirrored, s, r, true, &ctx);
        let turn_frame =
            |f: &plt_beam::Frame| plt_beam::Frame::new(turn(f.x), turn(f.y), turn(f.z));
        let mut rotated = [incident];
        rotated[0].frame = turn_frame(&rotated[0].frame);
        child.scatter_beams(&mut rotated, turn(s), turn(r), true, &ctx);
        rotated[0].frame = turn_frame(&rotated[0].frame);
        let (a, b) = (
            stokes_in(&mirrored[0], &rotated[0].frame),
            rotated[0].stokes().0,
        );
        // Gold at 600 nm turns the light elliptical: all four components are far from 0.
        assert!(
            b.y.abs() > 0.01 && b.z.abs() > 0.01 && b.w.abs() > 0.01,
            "{b}"
        );
        assert!(
            (a - b).abs().max_element() < 1e-12,
            "{deg}° {az}°: {a} vs {b}"
        );
    }
}

#[test]
fn a_mirrored_rough_back_sees_the_incident_coherence_as_the_rotated_one() {
    // The coherent lobe of a rough gold surface follows the incident shape matrices; with sheared
    // shapes (off-diagonals) the lobe is skewed, and the mirror must skew it as the rotation does.
    let xml = "<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/>\
               <float name=\"q\" value=\"0.05\"/><float name=\"sigma2\" value=\"4\"/></bsdf>";
    let two = wave(&format!("<bsdf type=\"twosided\">{xml}</bsdf>"));
    let child = wave(xml);
    let wl = one_wl(600.0);
    let ctx = WaveContext::new(UV, &wl);
    let s = -toward_az(35.0, 20.0);
    let mut incident = beam(600.0, s);
    let shear = |m: glam::DMat2| {
        let d = m.x_axis.x;
        glam::DMat2::from_cols(
            glam::DVec2::new(d, 0.6 * d),
            glam::DVec2::new(0.6 * d, 0.5 * d),
        )
    };
    incident.theta_x = shear(incident.theta_x);
    incident.theta_y = shear(incident.theta_y);
    let turn_frame = |f: &plt_beam::Frame| plt_beam::Frame::new(turn(f.x), turn(f.y), turn(f.z));
    for (dx, dy) in [(0.05, 0.04), (-0.04, 0.05), (0.03, -0.06)] {
        let r = DVec3::new(-s.x + dx, -s.y + dy, 0.0);
        let r = DVec3::new(r.x, r.y, -(1.0 - r.truncate().length_squared()).sqrt());
        let mut mirrored = [incident];
        two.scatter_beams(&mut mirrored, s, r, false, &ctx);
        let mut rotated = [incident];
        rotated[0].frame = turn_frame(&rotated[0].frame);
        child.scatter_beams(&mut rotated, turn(s), turn(r), false, &ctx);
        let (a, b) = (mirrored[0].radiance(), rotated[0].radiance());
        assert!(
            b > 0.0 && (a - b).abs() <= 1e-9 * b,
            "{dx} {dy}: {a} vs {b}"
        );
    }
}
