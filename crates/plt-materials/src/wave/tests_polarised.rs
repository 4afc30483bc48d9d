//! The polarimetric model's direct scattering ([`WaveBsdf::scatter_polarised`]) against the full
//! evaluation on coherence-blind beams ([`Polarised::through_beams`]), which is what the model was
//! before it had its own light: per material, from both sides, for polarised input (linear,
//! diagonal and circular parts, so that every Mueller element and both frame rotations matter).

use super::polarised::Polarised;
use super::tests::{toward, wave};
use super::*;
use glam::{DVec3, DVec4};
use plt_beam::{Frame, Stokes};
use plt_spectrum::SampledWavelengths;

/// Partially polarised light in a frame turned by 0.7 rad from `from_z(−ŝ)` (so that the rotation
/// into the s/p frame is not trivial), different per wavelength.
fn light<const N: usize>(s: DVec3) -> Polarised<N> {
    let mut l = Polarised::dark();
    l.frame = Frame::from_z(-s).rotated(0.7);
    for (i, st) in l.stokes.iter_mut().enumerate() {
        let k = i as f64;
        *st = Stokes::new(1.0 + 0.1 * k, 0.3 - 0.1 * k, -0.4 + 0.05 * k, 0.5 - 0.2 * k);
    }
    l
}

/// Scatters `light(ŝ)` both ways; asserts equal scalars, frames with the same ẑ, and Stokes vectors
/// equal in one frame to 1e−12 of S0; returns the outgoing S0 of the first wavelength. The
/// directions are rounded to f32 first, as the integrator's are, so that `eval_scalar` (which takes
/// them as f32) and the delta lobes' m00 (f64) see the same numbers: they then agree to rounding
/// (1e−10, amplified up to 1/cos θo at grazing), the other materials bit for bit.
fn agree(b: &WaveBsdf, s: DVec3, r: DVec3, delta: bool) -> f64 {
    agree_for(b, s, r, delta, light::<4>)
}

/// Unpolarised light (a different S0 per wavelength, one dark) in the frame of [`light`].
fn unpolarised_light(s: DVec3) -> Polarised<4> {
    let mut l = light::<4>(s);
    for (i, st) in l.stokes.iter_mut().enumerate() {
        *st = Stokes::unpolarised([1.0, 0.0, 0.7, 2.5][i]);
    }
    l
}

/// [`agree`] for the incident light `light(ŝ)`.
fn agree_for(
    b: &WaveBsdf,
    s: DVec3,
    r: DVec3,
    delta: bool,
    light: fn(DVec3) -> Polarised<4>,
) -> f64 {
    let (s, r) = (s.as_vec3().as_dvec3(), r.as_vec3().as_dvec3());
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let ctx = WaveContext::new(glam::Vec2::new(0.25, 0.5), &wl);
    let mut direct = light(s);
    let f = b.scatter_polarised(&mut direct, s, r, delta, &ctx);
    let mut beams = light(s);
    let g = beams.through_beams(&wl, |bs| b.scatter_beams_scalar(bs, s, r, delta, &ctx));
    for (f, g) in f.0.iter().zip(g.0) {
        assert!(
            (f - g).abs() <= 1e-10 * g.abs(),
            "{}: scalar {f} vs {g}",
            b.model_name()
        );
    }
    let lit = beams.stokes.iter().any(|st| st.0.x > 0.0);
    if lit {
        assert!(
            (direct.frame.z - beams.frame.z).length() < 1e-12,
            "{}: frames {:?} vs {:?}",
            b.model_name(),
            direct.frame,
            beams.frame
        );
    }
    let to_beams = direct.frame.double_angle_to(&beams.frame);
    for (d, w) in direct.stokes.iter().zip(&beams.stokes) {
        let d = d.rotated_by(to_beams).0;
        let tol = 1e-12 * w.0.x.abs().max(1e-300);
        assert!(
            (d - w.0).abs().max_element() <= tol,
            "{} ŝ {s:?} r̂ {r:?}: {d:?} vs {:?}",
            b.model_name(),
            w.0
        );
    }
    direct.stokes[0].0.x
}

fn mirror_of(s: DVec3) -> DVec3 {
    DVec3::new(-s.x, -s.y, s.z)
}

fn snell(s: DVec3, eta: f64) -> DVec3 {
    let t = s.truncate() / eta;
    let z = (1.0 - t.length_squared()).sqrt();
    DVec3::new(-t.x, -t.y, -z.copysign(s.z))
}

#[test]
fn smooth_interfaces_reflect_and_refract_as_their_beams_do_from_both_sides() {
    let glass = wave("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf>");
    let gold = wave("<bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf>");
    let mut lit = 0;
    for deg in [0.0, 30.0, 56.3, 80.0, 89.9] {
        let above = DVec3::new(0.3, 0.2, 0.0) + toward(deg);
        let s = above.normalize();
        lit += (agree(&glass, s, mirror_of(s), true) > 0.0) as i32;
        lit += (agree(&glass, s, snell(s, 1.5), true) > 0.0) as i32;
        lit += (agree(&gold, s, mirror_of(s), true) > 0.0) as i32;
        // From inside the glass, including total internal reflection past 41.8°.
        let below = DVec3::new(s.x, s.y, -s.z);
        lit += (agree(&glass, below, mirror_of(below), true) > 0.0) as i32;
        if deg < 41.0 {
            lit += (agree(&glass, below, snell(below, 1.0 / 1.5), true) > 0.0) as i32;
        }
        // Scattered directions of a smooth surface (nothing) and of light from below a conductor.
        agree(&glass, s, DVec3::new(0.1, -0.2, 0.97).normalize(), false);
        agree(&gold, below, mirror_of(below), true);
    }
    assert!(lit >= 20, "most of these directions carry light: {lit}");
}

/// Unpolarised light takes the smooth interfaces' shortcut (no rotation into the s/p frame, the
/// Fresnel matrix's first column): the same light as its beams', from both sides, at normal
/// incidence (the s/p frames from the light's own) and past total internal reflection.
#[test]
fn unpolarised_light_through_smooth_interfaces_is_what_its_beams_carry() {
    let glass = wave("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf>");
    let mut polarised = 0;
    for deg in [0.0, 30.0, 56.3, 80.0] {
        let s = (DVec3::new(0.3, 0.2, 0.0) * (deg > 0.0) as i32 as f64 + toward(deg)).normalize();
        let below = DVec3::new(s.x, s.y, -s.z);
        for (s, r) in [
            (s, mirror_of(s)),
            (s, snell(s, 1.5)),
            (below, mirror_of(below)),
        ] {
            assert!(unpolarised_light(s).is_unpolarised());
            assert!(agree_for(&glass, s, r, true, unpolarised_light) > 0.0);
            // (Fresnel polarises light away from normal incidence: the shortcut's output is.)
            let wl = SampledWavelengths::<4>::sample_uniform(0.3);
            let ctx = WaveContext::new(glam::Vec2::new(0.25, 0.5), &wl);
            let mut out = unpolarised_light(s);
            glass.scatter_polarised(&mut out, s, r, true, &ctx);
            polarised += !out.is_unpolarised() as i32;
        }
    }
    assert!(polarised >= 7, "{polarised}");
}

/// `apply_unpolarised` against the rotation into the incident s/p frame and the full Mueller
/// product it stands for: equal (==, which takes −0 for +0) for Fresnel matrices at several angles
/// and light in frames turned every way about its direction, and the same outgoing frame.
#[test]
fn unpolarised_light_through_a_matrix_is_the_rotated_full_product() {
    use plt_beam::fresnel_real::dielectric_fresnel;
    let mut compared = 0;
    for deg in [0.0, 20.0, 56.3, 85.0] {
        let s = toward(deg);
        for eta in [1.5, 1.0 / 1.5] {
            let fr = dielectric_fresnel(s.z, 1.0, eta);
            let (tr, cos_t) = (
                fr.transmission_mueller(),
                -(1.0 - (1.0 - s.z * s.z) / (eta * eta)).max(0.0).sqrt(),
            );
            let refracted = DVec3::new(-s.x / eta, -s.y / eta, cos_t);
            for (m, r) in [(fr.reflection_mueller(), mirror_of(s)), (tr, refracted)] {
                for turn in [0.0, 0.4, 1.9, -2.6, 3.1] {
                    let mut light = unpolarised_light(s);
                    light.frame = Frame::from_z(-s).rotated(turn);
                    let k = [0.8, 1.3, 0.0, 2.0];
                    let ev = super::apply::Event::of_frame(&light.frame, s, r);
                    let mut full = light;
                    full.apply_with(&ev, |i, st| Stokes(m.apply(st).0 * k[i]));
                    let mut short = light;
                    short.apply_unpolarised(ev.fo, &m, |i| k[i]);
                    assert_eq!(short.frame, full.frame);
                    assert_eq!(short.stokes, full.stokes, "{deg}° η {eta} turn {turn}");
                    assert!(full.stokes[0].0.x > 0.0 || m.m(0, 0) == 0.0);
                    compared += 1;
                }
            }
        }
    }
    assert_eq!(compared, 80);
}

#[test]
fn depolarisers_incoherent_lobes_coats_and_plastics_agree_with_their_beams() {
    let bsdfs = [
        "<bsdf type=\"diffuse\"><rgb name=\"reflectance\" value=\"0.8, 0.5, 0.2\"/></bsdf>",
        "<bsdf type=\"roughdiffuse\"><float name=\"alpha\" value=\"0.4\"/></bsdf>",
        "<bsdf type=\"coating\"><float name=\"intIOR\" value=\"1.6\"/><bsdf type=\"diffuse\"/></bsdf>",
        "<bsdf type=\"plastic\"><float name=\"intIOR\" value=\"1.5\"/></bsdf>",
    ];
    for xml in bsdfs {
        let b = wave(xml);
        for deg in [0.0, 45.0, 56.3, 85.0] {
            let s = (toward(deg) + DVec3::new(0.0, 0.15, 0.0)).normalize();
            // The coat's mirror (delta) and a diffuse direction.
            agree(&b, s, mirror_of(s), true);
            assert!(
                agree(&b, s, DVec3::new(-0.2, 0.4, 0.89).normalize(), false) > 0.0,
                "{xml}"
            );
            // Light from below a one-sided material: dark.
            let below = DVec3::new(s.x, s.y, -s.z);
            assert_eq!(
                agree(&b, below, DVec3::new(0.1, 0.0, 0.99).normalize(), false),
                0.0
            );
        }
    }
}

#[test]
fn sheets_and_null_pass_straight_through_as_their_beams_do() {
    for xml in [
        "<bsdf type=\"polarizer\"><float name=\"theta\" value=\"30\"/></bsdf>",
        "<bsdf type=\"retarder\"><float name=\"theta\" value=\"-20\"/><float name=\"delta\" value=\"90\"/></bsdf>",
        "<bsdf type=\"null\"/>",
    ] {
        let b = wave(xml);
        for d in [
            -DVec3::Z,
            DVec3::Z,
            DVec3::new(0.3, -0.2, -0.93).normalize(),
        ] {
            assert!(agree(&b, -d, d, true) > 0.0, "{xml} along {d:?}");
            // Not straight through, or not the delta: dark.
            assert_eq!(agree(&b, -d, (d + DVec3::X * 0.3).normalize(), true), 0.0);
            assert_eq!(agree(&b, -d, d, false), 0.0);
        }
    }
}

#[test]
fn a_two_sided_back_is_its_child_mirrored_as_for_beams() {
    // A conductor's Fresnel matrix has retardance: circular light matters, so S3's sign does.
    let b = wave(
        "<bsdf type=\"twosided\"><bsdf type=\"conductor\"><string name=\"material\" value=\"Cu\"/></bsdf>\
         <bsdf type=\"conductor\"><string name=\"material\" value=\"Au\"/></bsdf></bsdf>",
    );
    for deg in [20.0, 60.0] {
        let s = (toward(deg) + DVec3::new(0.0, 0.3, 0.0)).normalize();
        let below = DVec3::new(s.x, s.y, -s.z);
        assert!(agree(&b, s, mirror_of(s), true) > 0.0);
        assert!(agree(&b, below, mirror_of(below), true) > 0.0);
    }
}

#[test]
fn films_slabs_and_gratings_take_the_beams_way_and_agree() {
    for xml in [
        "<bsdf type=\"thindielectric\"><float name=\"intIOR\" value=\"1.5\"/></bsdf>",
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"400\"/><bsdf type=\"conductor\"/></bsdf>",
    ] {
        let b = wave(xml);
        let s = toward(40.0);
        assert!(agree(&b, s, mirror_of(s), true) > 0.0, "{xml}");
    }
}

#[test]
fn polarised_emission_is_the_axis_angle_rule_for_beams_and_for_stokes() {
    // The sky's polarisation: the beams' and the polarimetric state's Stokes vectors against
    // S0 (1, p cos 2ψ, p sin 2ψ, 0) with ψ by atan2, for axes in every quadrant of the frame and along
    // its x̂ and ŷ (where the projections vanish in one component).
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let dir = DVec3::new(0.2, -0.5, 0.8).normalize();
    let le = SampledSpectrum::new([1.0, 2.0, 0.5, 3.0]);
    let degree = SampledSpectrum::new([0.0, 0.4, 1.0, 0.7]);
    let distant = Coherence::Distant {
        distance_m: 1.496e11,
        source_area_m2: 1.52e18,
    };
    let f = Frame::from_z(dir);
    for psi in [0.0, 0.3, 1.2, std::f64::consts::FRAC_PI_2, 2.4, -0.9, -2.8] {
        let axis = f.x * psi.cos() + f.y * psi.sin();
        let mut beams = Coherent::<4>::new(&wl);
        beams.emit(&wl, &le, dir, distant);
        beams.polarise(&degree, axis);
        let mut light = Polarimetric::<4>::new(&wl);
        light.emit(&wl, &le, dir, distant);
        light.polarise(&degree, axis);
        for i in 0..4 {
            let b = &beams.beams[i];
            let psi_b = axis.dot(b.frame.y).atan2(axis.dot(b.frame.x));
            let (p, s0) = (degree[i] as f64, le[i] as f64);
            let want = DVec4::new(
                s0,
                s0 * p * (2.0 * psi_b).cos(),
                s0 * p * (2.0 * psi_b).sin(),
                0.0,
            );
            let got = b.stokes().0;
            assert!(
                (got - want).abs().max_element() < 1e-12 * s0,
                "{psi}: {got} vs {want}"
            );
            let rot = light.0.frame.double_angle_to(&b.frame);
            let st = light.0.stokes[i].rotated_by(rot).0;
            assert!(
                (st - want).abs().max_element() < 1e-12 * s0,
                "{psi}: {st} vs {want}"
            );
        }
    }
}

#[test]
fn beams_of_one_radiance_and_degree_share_their_polarisation_bit_for_bit() {
    // Emitted beams share their frame; where two also share S0 and the degree, the second takes
    // the first's polarisation instead of setting it again: every beam must hold exactly what
    // set_stokes gives it, whichever lanes share (0 = 1, 3 ≠ 2 by S0, 4th by degree).
    use plt_beam::frame::double_angle;
    let wl = SampledWavelengths::<4>::sample_uniform(0.7);
    let dir = DVec3::new(-0.3, 0.1, 0.9).normalize();
    let le = SampledSpectrum::new([1.0, 1.0, 2.0, 1.0]);
    let degree = SampledSpectrum::new([0.6, 0.6, 0.6, 0.2]);
    let distant = Coherence::Distant {
        distance_m: 1.496e11,
        source_area_m2: 1.52e18,
    };
    for axis in [DVec3::X, DVec3::new(0.3, 0.9, 0.1).normalize()] {
        let mut beams = Coherent::<4>::new(&wl);
        beams.emit(&wl, &le, dir, distant);
        let before = beams.clone();
        beams.polarise(&degree, axis);
        for i in 0..4 {
            let mut want = before.beams[i];
            let (cs, sn) = double_angle(axis.dot(want.frame.x), axis.dot(want.frame.y));
            let (p, s0) = (degree[i] as f64, want.radiance());
            want.set_stokes(Stokes::new(s0, s0 * p * cs, s0 * p * sn, 0.0));
            let got = &beams.beams[i];
            assert_eq!(
                [got.lx, got.ly, got.chi, got.varsigma].map(f64::to_bits),
                [want.lx, want.ly, want.chi, want.varsigma].map(f64::to_bits),
                "beam {i}"
            );
        }
        assert_eq!(beams.beams[0].stokes(), beams.beams[1].stokes());
        assert_ne!(beams.beams[2].stokes(), beams.beams[0].stokes());
        assert_ne!(beams.beams[3].stokes(), beams.beams[0].stokes());
    }
}
