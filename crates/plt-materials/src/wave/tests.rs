//! Wave BSDFs against analytic optics (oracles that do not call the code under test): Gaussian-surface
//! reflectance, energy, the smooth limit, Malus, a quarter-wave plate, Brewster, shape-matrix invariants
//! and finiteness at the extremes.

use super::apply::Event;
use super::*;
use crate::BuildCache;
use glam::{DVec2, DVec3};
use plt_beam::disk::gauss_legendre;
use plt_beam::fresnel_real::{conductor_reflectance, dielectric_reflectance};
use plt_beam::{Beam, Frame};
use plt_spectrum::SampledWavelengths;
use plt_xml::{LoadOptions, ObjectKind};
use std::f64::consts::TAU;
use std::path::Path;

pub(super) fn wave(xml: &str) -> WaveBsdf {
    let doc = format!("<scene version=\"0.6.0\">\n{xml}\n</scene>");
    let t = plt_xml::load_str(&doc, Path::new("wave.xml"), &LoadOptions::default()).unwrap();
    let objs = t.root.props.objects(ObjectKind::Bsdf);
    let mut log = Vec::new();
    let b = build_wave_bsdf(
        objs[0],
        &mut BuildCache::new(),
        &WaveSettings::default(),
        &mut log,
    )
    .unwrap();
    assert!(t.unused_warnings().is_empty(), "{:?}", t.unused_warnings());
    assert!(!log.is_empty());
    b
}

pub(super) fn one_wl(lambda_nm: f32) -> SampledWavelengths<1> {
    SampledWavelengths::from_parts([lambda_nm], [1.0])
}

/// ŝ at polar angle `deg` in the xz plane.
pub(super) fn toward(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, t.cos())
}

/// An unpolarised emitted beam (default A, Ω) of unit radiance that has travelled 1 m along −ŝ.
pub(super) fn beam(lambda_nm: f32, s: DVec3) -> Beam {
    let mut b = Beam::emitted(lambda_nm as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    b.propagate(1.0, 1.0);
    b
}

/// ∫ f(r⊥) d²r⊥ over the unit disk, by Gauss–Legendre × trapezoid in polar coordinates about
/// `centre` (radius `radius`, points outside the disk skipped).
pub(super) fn disk_integral(centre: DVec2, radius: f64, f: impl Fn(DVec2) -> f64) -> f64 {
    const ANGLES: usize = 256;
    gauss_legendre(0.0, radius, 256, |rad| {
        let mut sum = 0.0;
        for a in 0..ANGLES {
            let (sn, cs) = (TAU * (a as f64 + 0.5) / ANGLES as f64).sin_cos();
            let p = centre + DVec2::new(cs, sn) * rad;
            if p.length_squared() < 1.0 {
                sum += f(p);
            }
        }
        sum * rad * TAU / ANGLES as f64
    })
}

/// ∫ f d²r⊥ over the unit disk on a coarse polar grid (`radii` Gauss–Legendre radii × `angles`
/// midpoint angles about the origin): for lobes smooth on the scale of the grid.
pub(super) fn disk_quad(radii: usize, angles: usize, f: impl Fn(DVec2) -> f64) -> f64 {
    gauss_legendre(0.0, 1.0, radii, |rad| {
        let ring: f64 = (0..angles)
            .map(|a| {
                let (sn, cs) = (TAU * (a as f64 + 0.5) / angles as f64).sin_cos();
                f(DVec2::new(cs, sn) * rad)
            })
            .sum();
        ring * rad * TAU / angles as f64
    })
}

pub(super) fn up(p: DVec2) -> DVec3 {
    DVec3::new(p.x, p.y, (1.0 - p.length_squared()).max(0.0).sqrt())
}

/// S0 leaving toward `r` (flux per unit projected solid angle) for the unpolarised unit beam.
pub(super) fn scattered_s0(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3, delta: bool) -> f64 {
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam(lambda, s)];
    b.scatter_beams(&mut beams, s, r, delta, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance()
}

/// The oracle of the Gaussian-surface reflectance: α F(ϑi) + (1 − α) ∫ lobe F(ĥ), the lobe the
/// coherence Gaussian of the beam of [`beam`] (θ = (2πΩ/A) I, r = 1 m, σzz = 1 mm) computed from its
/// definition: S = σs⁻² I + tangent block of Ξ⁻¹, Ξ⁻¹ = Q diag(k²A/(2πΩr²), k²A/(2πΩr²), σzz⁻²) Qᵀ.
pub(super) fn oracle_reflectance(
    q_m: f64,
    sigma_s2: f64,
    lambda_nm: f64,
    deg: f64,
    fresnel: impl Fn(f64) -> f64,
) -> f64 {
    let k = TAU / (lambda_nm * 1e-9);
    let a = k * k * 1e-6 / (TAU * 1e-6);
    let b = 1.0 / 1e-6;
    let t = deg.to_radians();
    let sxx = 1.0 / sigma_s2 + a * t.cos().powi(2) + b * t.sin().powi(2);
    let syy = 1.0 / sigma_s2 + a;
    let alpha = (-(2.0 * k * q_m * t.cos()).powi(2)).exp();
    let s = toward(deg);
    // Density over r⊥: N(r⊥ − c; S/k²), c = −ŝ⊥.
    let (vx, vy) = (sxx / (k * k), syy / (k * k));
    let g = |p: DVec2| {
        let d = p + s.truncate();
        (-0.5 * (d.x * d.x / vx + d.y * d.y / vy)).exp() / (TAU * (vx * vy).sqrt())
    };
    let c = -s.truncate();
    let rad = (8.0 * vx.max(vy).sqrt()).min(2.0);
    let mass = disk_integral(c, rad, g);
    let lobe = disk_integral(c, rad, |p| {
        let r = up(p);
        let h = (s + r).normalize();
        g(p) * fresnel(s.dot(h))
    });
    alpha * fresnel(t.cos()) + (1.0 - alpha) * lobe / mass
}

pub(super) fn model_reflectance(b: &WaveBsdf, lambda: f32, deg: f64, lobe_radius: f64) -> f64 {
    let s = toward(deg);
    let mirror = DVec3::new(-s.x, -s.y, s.z);
    let direct = scattered_s0(b, lambda, s, mirror, true) * mirror.z;
    let c = -s.truncate();
    let scat = disk_integral(c, lobe_radius.min(2.0), |p| {
        scattered_s0(b, lambda, s, up(p), false)
    });
    direct + scat
}

#[test]
fn gaussian_conductor_reflectance_equals_the_oracle_over_six_decades_of_sigma() {
    let (eta, kappa) = (0.2, 3.0);
    for sigma2_um2 in [1e-6, 1e-2, 1.0, 1e2, 1e4] {
        let q_um = 0.03;
        let b = wave(&format!(
            "<bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"{eta}\"/><spectrum name=\"k\" value=\"{kappa}\"/>\
             <string name=\"extEta\" value=\"vacuum\"/><float name=\"q\" value=\"{q_um}\"/><float name=\"sigma2\" value=\"{sigma2_um2}\"/></bsdf>"
        ));
        for lambda in [360.0f32, 550.0, 830.0] {
            let k = TAU / (lambda as f64 * 1e-9);
            let width = (1.0 / (sigma2_um2 * 1e-12) + k * k / TAU).sqrt() / k;
            for deg in [0.0, 30.0, 60.0, 80.0] {
                let want =
                    oracle_reflectance(q_um * 1e-6, sigma2_um2 * 1e-12, lambda as f64, deg, |c| {
                        conductor_reflectance(c, eta, kappa)
                    });
                let got = model_reflectance(&b, lambda, deg, 8.0 * width);
                assert!(
                    (got - want).abs() <= 0.01 * want,
                    "σs² {sigma2_um2} µm², {lambda} nm, {deg}°: {got} vs {want}"
                );
            }
        }
    }
}

/// Direct + scattered reflection + transmission of a dielectric for light from ŝ at `deg` on the side
/// of index `n_s` (`n_t` beyond), where `value(ŝ, r̂, delta)` is the scattered flux per unit projected
/// solid angle (`eval_scalar` or a beam's S0) and `disk` integrates over r̂⊥. The delta transmission's
/// radiance factor (n_t/n_s)² is removed to count flux.
pub(super) fn dielectric_total(
    deg: f64,
    n_s: f64,
    n_t: f64,
    value: impl Fn(DVec3, DVec3, bool) -> f64,
    disk: impl Fn(&dyn Fn(DVec2) -> f64) -> f64,
) -> f64 {
    let s = if n_s > 1.0 { -toward(deg) } else { toward(deg) };
    let sgn = s.z.signum();
    let (f, ct) = dielectric_reflectance(s.z.abs(), n_t / n_s);
    let direct_r = value(s, DVec3::new(-s.x, -s.y, s.z), true) * s.z.abs();
    let refr = DVec3::new(-s.x * n_s / n_t, -s.y * n_s / n_t, -sgn * ct.abs());
    let direct_t = if f < 1.0 {
        value(s, refr, true) * refr.z.abs() * (n_s / n_t).powi(2)
    } else {
        0.0
    };
    let side = |p: DVec2, below: bool| {
        let mut r = up(p);
        if below == (sgn > 0.0) {
            r.z = -r.z;
        }
        value(s, r, false)
    };
    let refl = disk(&|p| side(p, false));
    let tran = disk(&|p| side(p, true));
    direct_r + direct_t + refl + tran
}

/// The envelope's value (`eval_scalar`) as [`dielectric_total`] takes it.
pub(super) fn envelope_value(b: &WaveBsdf, lambda: f32) -> impl Fn(DVec3, DVec3, bool) -> f64 + '_ {
    move |s, r, delta| {
        let wl = one_wl(lambda);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        b.eval_scalar(s.as_vec3(), r.as_vec3(), delta, &ctx)[0] as f64
    }
}

#[test]
fn gaussian_dielectric_conserves_energy() {
    for (q, sigma2) in [(0.05, 1e-4), (0.05, 0.01), (0.2, 1.0), (0.02, 100.0)] {
        let b = wave(&format!(
            "<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/>\
             <float name=\"q\" value=\"{q}\"/><float name=\"sigma2\" value=\"{sigma2}\"/></bsdf>"
        ));
        for lambda in [360.0f32, 550.0, 830.0] {
            // Light from outside and from inside (total internal reflection beyond 41.8°).
            for (deg, n_s, n_t) in [
                (0.0, 1.0, 1.5),
                (45.0, 1.0, 1.5),
                (75.0, 1.0, 1.5),
                (30.0, 1.5, 1.0),
                (60.0, 1.5, 1.0),
            ] {
                let total = dielectric_total(deg, n_s, n_t, envelope_value(&b, lambda), |f| {
                    disk_integral(DVec2::ZERO, 1.0, f)
                });
                assert!(
                    (total - 1.0).abs() < 0.01,
                    "q {q} σ² {sigma2} {lambda} nm {deg}° from n={n_s}: {total}"
                );
            }
        }
    }
}

#[test]
fn smooth_limit_is_the_fresnel_mirror() {
    let b = wave(
        "<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/>\
         <float name=\"q\" value=\"1e-9\"/></bsdf>",
    );
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    for deg in [0.0, 40.0, 89.0] {
        let wi = toward(deg).as_vec3();
        for i in 0..32 {
            let u = (i as f32 + 0.5) / 32.0;
            let s = b.sample(wi, u, Vec2::new(0.3, 0.7), &ctx).unwrap();
            assert!(s.delta, "q → 0 scatters nothing diffusely");
        }
        let s = toward(deg);
        let (f, _) = dielectric_reflectance(s.z, 1.5);
        let r = scattered_s0(&b, 550.0, s, DVec3::new(-s.x, 0.0, s.z), true) * s.z;
        assert!((r - f).abs() < 1e-9, "{deg}°: {r} vs Fresnel {f}");
        assert!(scattered_s0(&b, 550.0, s, up(DVec2::new(0.1, 0.2)), false) < 1e-12);
    }
}

#[test]
fn ideal_diffuse_is_a_white_furnace_and_depolarises() {
    let b = wave("<bsdf type=\"diffuse\"><spectrum name=\"reflectance\" value=\"1\"/></bsdf>");
    for deg in [0.0, 60.0, 89.9] {
        let s = toward(deg);
        let wl = one_wl(500.0);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        let albedo = disk_integral(DVec2::ZERO, 1.0, |p| {
            let mut beams = [beam(500.0, s).with_stokes(plt_beam::Stokes::new(1.0, 0.8, 0.0, 0.6))];
            b.scatter_beams(&mut beams, s, up(p), false, &ctx);
            assert!(beams[0].degree_of_polarisation() < 1e-12);
            beams[0].radiance()
        });
        assert!((albedo - 1.0).abs() < 1e-6, "{deg}°: {albedo}");
    }
}

fn sheet(kind: &str, theta: f64) -> WaveBsdf {
    wave(&format!(
        "<bsdf type=\"{kind}\"><float name=\"theta\" value=\"{theta}\"/></bsdf>"
    ))
}

/// Sends `beams` straight through `b` along `d` (local), returning the transmitted S0 × |cos|.
fn through(b: &WaveBsdf, beams: &mut [Beam; 1], d: DVec3) -> f64 {
    let wl = one_wl(beams[0].lambda_m as f32 * 1e9);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    b.scatter_beams(beams, -d, d, true, &ctx);
    // The integrator's |cos θo|/pdf (pdf 1 for the only lobe) turns the delta's value into its weight.
    super::scale_beam(&mut beams[0], d.z.abs());
    beams[0].radiance()
}

#[test]
fn malus_law_through_two_polarisers_from_either_side() {
    for d in [
        -DVec3::Z,
        DVec3::Z,
        DVec3::new(0.3, -0.2, -0.93).normalize(),
    ] {
        for step in 0..=12 {
            let theta = 15.0 * step as f64;
            let mut beams = [beam(550.0, -d)];
            let t1 = through(&sheet("polarizer", 0.0), &mut beams, d);
            assert!((t1 - 0.5).abs() < 1e-12, "unpolarised light is halved");
            let t2 = through(&sheet("polarizer", theta), &mut beams, d);
            // The sheets' axes as the beam sees them: projected onto the plane across d.
            let axis = |deg: f64| {
                let a = DVec3::new(deg.to_radians().cos(), deg.to_radians().sin(), 0.0);
                (a - d * d.dot(a)).normalize()
            };
            let want = 0.5 * axis(0.0).dot(axis(theta)).powi(2);
            assert!(
                (t2 - want).abs() < 1e-9,
                "{theta}° along {d}: {t2} vs {want}"
            );
        }
    }
}

#[test]
fn quarter_wave_plate_at_45_degrees_makes_circular_light() {
    let d = -DVec3::Z;
    let mut beams = [beam(550.0, -d)];
    through(&sheet("polarizer", 0.0), &mut beams, d);
    let plate = wave("<bsdf type=\"retarder\"><float name=\"theta\" value=\"45\"/><float name=\"delta\" value=\"90\"/></bsdf>");
    let t = through(&plate, &mut beams, d);
    let s = beams[0].stokes().0;
    assert!((t - 0.5).abs() < 1e-12, "a retarder is lossless: {t}");
    assert!((s.w.abs() - s.x).abs() < 1e-9 * s.x, "|S3| = S0: {s}");
}

#[test]
fn brewster_reflection_is_s_polarised() {
    let b = wave("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf>");
    let s = toward(1.5f64.atan().to_degrees());
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam(550.0, s)];
    b.scatter_beams(&mut beams, s, DVec3::new(-s.x, 0.0, s.z), true, &ctx);
    let st = beams[0].stokes().0;
    assert!(beams[0].degree_of_polarisation() > 0.999, "{st}");
    assert!(st.y / st.x > 0.999, "x̂ = s: s-polarised is S1 = +S0: {st}");
    // The outgoing frame's x̂ is perpendicular to the plane of incidence (the y axis here).
    assert!(beams[0].frame.x.y.abs() > 1.0 - 1e-12);
}

#[test]
fn plastic_varnish_polarises_its_mirror_reflection_at_brewster() {
    let b = wave("<bsdf type=\"plastic\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf>");
    let s = toward(1.5f64.atan().to_degrees());
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam(550.0, s)];
    let r = DVec3::new(-s.x, 0.0, s.z);
    b.scatter_beams(&mut beams, s, r, true, &ctx);
    assert!(beams[0].degree_of_polarisation() > 0.999);
    // The magnitude is the classical plastic's: F(ϑB) (unit specularReflectance) over cos.
    let (f, _) = dielectric_reflectance(s.z, 1.5);
    assert!(
        (beams[0].radiance() * r.z - f).abs() < 1e-5 * f.max(1e-3),
        "{} vs {f}",
        beams[0].radiance() * r.z
    );
    // The diffuse part leaves unpolarised.
    let mut beams = [beam(550.0, s)];
    b.scatter_beams(&mut beams, s, up(DVec2::new(0.2, -0.3)), false, &ctx);
    assert!(beams[0].radiance() > 0.0 && beams[0].degree_of_polarisation() < 1e-12);
}

#[test]
fn frame_relation_of_the_f32_shading_frame() {
    let n = glam::Vec3::new(0.3, -0.2, 0.9).normalize();
    let dpdu = glam::Vec3::new(1.0, 0.5, 0.1);
    let f = crate::Frame::from_normal_tangent(n, dpdu);
    let b = f.to_beam();
    assert!(b.is_orthonormal(1e-12));
    assert!(
        (b.z - n.as_dvec3()).length() < 1e-6,
        "ẑ = the shading normal"
    );
    let t = (dpdu - n * n.dot(dpdu)).normalize();
    assert!(
        (b.x - t.as_dvec3()).length() < 1e-6,
        "x̂ = the normalised ∂p/∂u in the tangent plane"
    );
    assert!((b.y - b.z.cross(b.x)).length() < 1e-12, "ŷ = ẑ × x̂");
    // A polariser at θ in the shading frame has its axis at cos θ x̂ + sin θ ŷ: aligned light (from the
    // front, along −ẑ) passes unchanged.
    let theta: f64 = 35.0;
    let axis_world = b.x * theta.to_radians().cos() + b.y * theta.to_radians().sin();
    let sheet_b = sheet("polarizer", theta);
    let d_world = -b.z;
    let bf = Frame::from_z_x(d_world, axis_world);
    let mut beams = [Beam::emitted(550e-9, 1.0, bf, 0.0, 0.0)
        .with_stokes(plt_beam::Stokes::new(1.0, 1.0, 0.0, 0.0))];
    beams[0].propagate(1.0, 1.0);
    // Into the local frame, as the light state does.
    beams[0].frame = super::state::frame_to_local(&b, &beams[0].frame);
    let t = through(&sheet_b, &mut beams, b.to_local(d_world));
    assert!((t - 1.0).abs() < 1e-9, "aligned light passes: {t}");
}

fn random_dir(u: f64, v: f64, upper: bool) -> DVec3 {
    let z = (1.0 - u).clamp(1e-3, 1.0);
    let p = TAU * v;
    let r = (1.0 - z * z).sqrt();
    DVec3::new(r * p.cos(), r * p.sin(), if upper { z } else { -z })
}

#[test]
fn shape_matrices_stay_spd_and_obey_minkowski_after_any_sequence() {
    let materials = [
        wave("<bsdf type=\"conductor\"><float name=\"q\" value=\"0.05\"/><float name=\"sigma2\" value=\"0.5\"/></bsdf>"),
        wave("<bsdf type=\"dielectric\"><float name=\"q\" value=\"0.05\"/><float name=\"sigma2\" value=\"2\"/></bsdf>"),
        wave("<bsdf type=\"diffuse\"/>"),
        wave("<bsdf type=\"roughconductor\"><float name=\"alpha\" value=\"0.2\"/></bsdf>"),
    ];
    let mut seed = 0x1234_5678u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let wl = one_wl(480.0);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    for _path in 0..40 {
        let mut b = beam(480.0, DVec3::Z);
        for _vertex in 0..6 {
            // A vertex in a random matter frame: express the beam there.
            let m = &materials[(rnd() * 4.0) as usize % 4];
            let s = random_dir(rnd(), rnd(), true);
            // The beam arrives along −ŝ; its own frame turns with it (Stokes and θ are frame-relative).
            b.frame = Frame::from_z(-s);
            let r = random_dir(
                rnd(),
                rnd(),
                !matches!(m, WaveBsdf::Gaussian(g) if g.flags().contains(crate::BsdfFlags::TRANSMISSION))
                    || rnd() < 0.5,
            );
            let before = b;
            let ev = Event::new(&before, s, r);
            let mut beams = [b];
            m.scatter_beams(&mut beams, s, r, false, &ctx);
            let after = beams[0];
            if after.radiance() == 0.0 {
                continue;
            }
            for t in [after.theta_x, after.theta_y] {
                assert!(plt_beam::shape_matrix::is_spd(t), "{t:?}");
            }
            let (c2, s2) = (ev.phi().cos().powi(2), ev.phi().sin().powi(2));
            let dx = before.theta_x.determinant().sqrt();
            let dy = before.theta_y.determinant().sqrt();
            let ox = after.theta_x.determinant().sqrt();
            assert!(
                ox >= (c2 * dx + s2 * dy) * (1.0 - 1e-9),
                "Minkowski: {ox} < {c2}·{dx} + {s2}·{dy}"
            );
            b = after;
            b.propagate(0.5, 1.0);
        }
    }
    // The deformation alone conserves |θ| exactly (isotropic incidence: θx = θy, no mixing change).
    let b0 = beam(550.0, toward(30.0));
    let mut beams = [b0];
    materials[0].scatter_beams(
        &mut beams,
        toward(30.0),
        up(DVec2::new(-0.3, 0.1)),
        false,
        &ctx,
    );
    let (d0, d1) = (b0.theta_x.determinant(), beams[0].theta_x.determinant());
    assert!((d1 - d0).abs() < 1e-9 * d0, "{d0} → {d1}");
}

#[test]
fn no_nan_or_inf_at_the_extremes() {
    let materials = [
        wave("<bsdf type=\"diffuse\"/>"),
        wave("<bsdf type=\"conductor\"/>"),
        wave("<bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.1\"/><spectrum name=\"k\" value=\"1e9\"/><float name=\"q\" value=\"0.1\"/></bsdf>"),
        wave("<bsdf type=\"dielectric\"><float name=\"q\" value=\"0.1\"/><float name=\"sigma2\" value=\"1e-12\"/></bsdf>"),
        wave("<bsdf type=\"dielectric\"><float name=\"q\" value=\"0.1\"/><float name=\"sigma2\" value=\"1e12\"/></bsdf>"),
        wave("<bsdf type=\"dielectric\"/>"),
        wave("<bsdf type=\"dielectric\"><float name=\"q\" value=\"0.1\"/><string name=\"psd\" value=\"kcorrelation\"/><float name=\"B\" value=\"1e-4\"/><float name=\"C\" value=\"1.0001\"/></bsdf>"),
        wave("<bsdf type=\"conductor\"><float name=\"q\" value=\"0.1\"/><string name=\"psd\" value=\"kcorrelation\"/><float name=\"B\" value=\"1e4\"/><float name=\"C\" value=\"40\"/></bsdf>"),
        wave("<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.001\"/></bsdf>"),
        wave("<bsdf type=\"twosided\"><bsdf type=\"roughconductor\"/></bsdf>"),
        wave("<bsdf type=\"mask\"><float name=\"opacity\" value=\"0.3\"/><bsdf type=\"diffuse\"/></bsdf>"),
        wave("<bsdf type=\"mixturebsdf\"><string name=\"weights\" value=\"0.4, 0.6\"/><bsdf type=\"diffuse\"/><bsdf type=\"conductor\"><float name=\"q\" value=\"0.02\"/></bsdf></bsdf>"),
        wave("<bsdf type=\"phong\"/>"),
        wave("<bsdf type=\"plastic\"/>"),
        wave("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"1e6\"/><bsdf type=\"conductor\"><spectrum name=\"k\" value=\"1e9\"/></bsdf></bsdf>"),
        wave("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"0\"/><bsdf type=\"conductor\"/></bsdf>"),
        wave("<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.001\"/></bsdf>"),
        wave("<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"1\"/></bsdf>"),
        sheet("polarizer", 30.0),
    ];
    let dirs = [
        DVec3::Z,
        toward(89.9999),
        toward(-60.0),
        -toward(50.0), // beyond the critical angle from inside glass
        -DVec3::Z,
        DVec3::new(0.6, 0.8, 1e-7).normalize(),
    ];
    for lambda in [360.0f32, 830.0] {
        let wl4 = SampledWavelengths::<4>::from_parts([lambda; 4], [1.0; 4]);
        let wl1 = one_wl(lambda);
        let wctx = WaveContext::new(Vec2::new(0.2, 0.7), &wl1);
        for m in &materials {
            for &s in &dirs {
                for &r in &dirs {
                    for mode in [
                        crate::TransportMode::Radiance,
                        crate::TransportMode::Importance,
                    ] {
                        let ctx = BsdfContext::new(Vec2::new(0.2, 0.7), &wl4).with_mode(mode);
                        let (sf, rf) = (s.as_vec3(), r.as_vec3());
                        assert!(
                            m.eval(sf, rf, &ctx).is_finite() && m.pdf(sf, rf, &ctx).is_finite()
                        );
                        for u in [0.0, 0.5, 0.999] {
                            if let Some(smp) = m.sample(sf, u, Vec2::new(0.999, 0.001), &ctx) {
                                assert!(
                                    smp.f.is_finite() && smp.pdf.is_finite() && smp.wo.is_finite()
                                );
                            }
                        }
                    }
                    for delta in [false, true] {
                        assert!(m
                            .eval_scalar(s.as_vec3(), r.as_vec3(), delta, &wctx)
                            .is_finite());
                        let mut beams = [beam(lambda, s)];
                        m.scatter_beams(&mut beams, s, r, delta, &wctx);
                        assert!(
                            beams[0].is_valid(),
                            "{} {s} → {r}: {:?}",
                            m.model_name(),
                            beams[0]
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn a_normal_map_shows_its_child_the_tilted_frame() {
    use super::wrappers::{PerturbMap, Wrapper};
    use crate::bsdf::normalmap::NormalMap;
    use crate::texture::RgbTexture;
    let mirror = wave("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf>");
    // A constant normal tilted by 20° toward +x (the texture stores n/2 + ½).
    let t = 20f32.to_radians();
    let n = glam::Vec3::new(t.sin(), 0.0, t.cos());
    let classical = crate::build_bsdf(
        plt_xml::load_str(
            "<scene version=\"0.6.0\"><bsdf type=\"dielectric\"/></scene>",
            Path::new("n.xml"),
            &LoadOptions::default(),
        )
        .unwrap()
        .root
        .props
        .objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap();
    let map = PerturbMap::Normal(NormalMap {
        normals: RgbTexture::Constant([0.5 * n.x + 0.5, 0.5 * n.y + 0.5, 0.5 * n.z + 0.5]),
        nested: Box::new(classical),
    });
    let b = WaveBsdf::Wrapper(Box::new(Wrapper::Perturbed {
        map,
        nested: mirror.clone(),
    }));
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    // The envelope's mirror direction is the reflection about the tilted normal.
    let wi = glam::Vec3::Z;
    let smp = (0..16)
        .filter_map(|i| b.sample(wi, i as f32 / 16.0, Vec2::splat(0.5), &ctx))
        .find(|s| s.wo.z > 0.0)
        .unwrap();
    let want = 2.0 * wi.dot(n) * n - wi;
    assert!((smp.wo - want).length() < 1e-5, "{} vs {want}", smp.wo);
    // The full evaluation is the child's in the tilted frame, with the light-side cosine rescaled.
    let (s, r) = (want.as_dvec3(), DVec3::Z);
    let f = Frame::from_z_x(n.as_dvec3(), DVec3::X);
    let wl1 = one_wl(550.0);
    let wctx = WaveContext::new(Vec2::ZERO, &wl1);
    let mut got = [beam(550.0, s)];
    b.scatter_beams(&mut got, s, r, true, &wctx);
    let mut child = [beam(550.0, s)];
    child[0].frame = super::state::frame_to_local(&f, &child[0].frame);
    mirror.scatter_beams(&mut child, f.to_local(s), f.to_local(r), true, &wctx);
    let k = f.to_local(s).z / s.z;
    let (g, c) = (got[0].radiance(), child[0].radiance() * k);
    // The texture stores the normal in f32: agreement to f32 rounding.
    assert!(g > 0.0 && (g - c).abs() < 1e-5 * g, "{g} vs {c}");
    assert!((got[0].degree_of_polarisation() - child[0].degree_of_polarisation()).abs() < 1e-5);
}

/// The dielectric's scattered-reflectance tables of both sides.
fn rho_tables(b: &WaveBsdf) -> std::sync::Arc<[gaussian::ReflectanceTable; 2]> {
    match b {
        WaveBsdf::Gaussian(g) => match &g.interface {
            gaussian::Interface::Dielectric { rho, .. } => rho.clone(),
            gaussian::Interface::Conductor { .. } => panic!("not a dielectric"),
        },
        _ => panic!("not a Gaussian interface"),
    }
}

#[test]
fn smooth_glass_never_tabulates_the_scattered_reflectance_and_rough_glass_does_on_first_use() {
    let smooth = wave("<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/></bsdf>");
    let wl = SampledWavelengths::<4>::sample_uniform(0.3);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let wctx = WaveContext::new(Vec2::ZERO, &wl);
    // Every method, from both sides, reflected and refracted.
    for deg in [0.0, 56.3, 89.0, 120.0, 179.0] {
        let s = toward(deg);
        let wi = s.as_vec3();
        for i in 0..8 {
            let u = (i as f32 + 0.5) / 8.0;
            let _ = smooth.sample(wi, u, Vec2::new(0.3, 0.7), &ctx);
        }
        for r in [
            DVec3::new(-s.x, 0.0, s.z),
            DVec3::new(-s.x, 0.0, -s.z),
            up(DVec2::new(0.1, 0.2)),
        ] {
            let _ = smooth.eval(wi, r.as_vec3(), &ctx) + smooth.pdf(wi, r.as_vec3(), &ctx);
            let mut beams = [beam(550.0, s); 4];
            let _ = smooth.scatter_beams_scalar(&mut beams, s, r, true, &wctx);
        }
    }
    assert!(rho_tables(&smooth).iter().all(|t| !t.is_tabulated()));

    let rough = wave(
        "<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"q\" value=\"0.2\"/></bsdf>",
    );
    let tables = rho_tables(&rough);
    assert!(tables.iter().all(|t| !t.is_tabulated()));
    let s = toward(40.0);
    // Light from ŝ (40°) into the Snell direction, sin θt = sin 40°/1.5.
    let st = 40f64.to_radians().sin() / 1.5;
    let t = DVec3::new(-st, 0.0, -(1.0 - st * st).sqrt());
    let _ = rough.eval(t.as_vec3(), s.as_vec3(), &ctx);
    assert!(tables[0].is_tabulated(), "a refracted lobe reads ρ_R");
    // At a node of the grid the lookup is the integral there (cos = 1/2, std = 1e−3·e^{0.25·12}).
    let std = (-6.907_755_278_982_137f64 + 12.0 * 0.25).exp();
    let want = gaussian::ReflectanceTable::integrate(tables[0].eta, 0.5, std);
    assert!((tables[0].lookup(0.5, std) - want).abs() < 1e-12);
}
