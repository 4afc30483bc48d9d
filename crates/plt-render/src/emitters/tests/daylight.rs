//! `sky`, `sun` and `sunsky` as emitters: the model along world directions, `stretch` and
//! `extend`, χ² of `sample_li` against `pdf_li`, irradiance and illuminance against direct
//! quadrature, and their XML parameters.

use super::chi2::{chi2_p_value, Grid};
use super::*;
use crate::emitters::daylight::hosek_wilkie::{SkyDirection, SkyModel, CHANNELS};
use crate::emitters::daylight::solar_position::{solar_position, DateTime, Location};
use crate::emitters::daylight::{solar_spectrum, sun_half_angle_rad, SunCoordinates};
use crate::emitters::sky::SkyParams;
use plt_spectrum::cie::y_bar;
use plt_xml::{Intent, SpectrumValue};
use std::f64::consts::PI as PI64;

fn unit_sphere() -> BoundingSphere {
    BoundingSphere {
        center: Vec3::ZERO,
        radius: 1.0,
    }
}

/// Mitsuba's `<rotate x="1" angle="90"/>`: the daylight frame's up (+y) becomes world +z.
fn z_up() -> Mat3 {
    Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2)
}

fn coords(zenith_deg: f64, azimuth_deg: f64) -> SunCoordinates {
    SunCoordinates {
        zenith_rad: zenith_deg.to_radians(),
        azimuth_rad: azimuth_deg.to_radians(),
    }
}

fn sky_params(sun: SunCoordinates) -> SkyParams {
    SkyParams {
        turbidity: 3.0,
        albedo: [0.2; CHANNELS],
        sun,
        stretch: 1.0,
        extend: false,
        resolution: 128,
        scale: 1.0,
        polarization: 1.0,
    }
}

fn sky(p: &SkyParams, rot: Mat3) -> SkyLight {
    SkyLight::new(p, rot, unit_sphere(), 1.0, Source::DISTANT_DEFAULT)
}

/// The sun for `sun` (zenith angle unstretched), turbidity 3, drawn `radius_scale` times its size.
fn sun(sun: SunCoordinates, rot: Mat3, radius_scale: f64) -> SunLight {
    let radiance = solar_spectrum::sun_radiance_spectrum(sun.zenith_rad, 3.0, 1.0);
    let to_sun = (rot * sun.direction().as_vec3()).normalize();
    SunLight::new(
        to_sun,
        &radiance,
        sun_half_angle_rad() * radius_scale,
        unit_sphere(),
        1.0,
        Source::DISTANT_DEFAULT,
    )
}

fn sunsky(s: SunCoordinates, rot: Mat3, radius_scale: f64) -> SunSkyLight {
    SunSkyLight::new(
        sky(&sky_params(s), rot),
        sun(s, rot, radius_scale),
        1.0,
        Source::DISTANT_DEFAULT,
    )
}

#[test]
fn sky_evaluates_the_model_along_world_directions() {
    let s = coords(50.0, 120.0);
    let e = Emitter::Sky(sky(&sky_params(s), z_up()));
    let model = SkyModel::new(3.0, &[0.2; CHANNELS], 40f64.to_radians());
    let w = wl();
    for (theta, phi) in [
        (0.0, 0.0),
        (30.0, 100.0),
        (60.0, 300.0),
        (85.0, 120.0),
        (89.5, 10.0),
    ] {
        let local = coords(theta, phi).direction().as_vec3();
        let world = z_up() * local;
        // γ by the spherical law of cosines, in f64
        let (t, p, ts, ps) = (
            theta.to_radians(),
            phi.to_radians(),
            s.zenith_rad,
            s.azimuth_rad,
        );
        let gamma = (t.cos() * ts.cos() + t.sin() * ts.sin() * (p - ps).cos()).acos();
        let d = SkyDirection {
            cos_theta: t.cos() as f32,
            gamma: gamma as f32,
        };
        let le = e.le_escaped(world, &w);
        for i in 0..4 {
            let want = model.radiance(w.lambda(i), &d);
            assert!(
                (le[i] - want).abs() <= 1e-4 * want,
                "θ={theta} φ={phi} λ={}: {} vs {want}",
                w.lambda(i),
                le[i]
            );
        }
    }
    // below the horizon: black
    assert!(e
        .le_escaped(z_up() * coords(95.0, 0.0).direction().as_vec3(), &w)
        .is_black());
    assert!(e.le_escaped(-Vec3::Z, &w).is_black());
}

#[test]
fn sky_stretch_and_extend_follow_mitsuba() {
    let s = coords(40.0, 0.0);
    let w = wl();
    let radiance = |sky: &SkyLight, theta: f64, phi: f64| {
        sky.le_escaped(coords(theta, phi).direction().as_vec3(), &w)
    };
    // stretch 2: the polar angle 120° shows the model at 60°, with γ to the sun from there
    let mut p = sky_params(s);
    p.stretch = 2.0;
    let stretched = sky(&p, Mat3::IDENTITY);
    let plain = sky(&sky_params(s), Mat3::IDENTITY);
    let (a, b) = (
        radiance(&stretched, 120.0, 70.0),
        radiance(&plain, 60.0, 70.0),
    );
    assert!(!a.is_black());
    for i in 0..4 {
        assert!((a[i] - b[i]).abs() <= 1e-4 * b[i]);
    }
    assert!(
        radiance(&stretched, 179.0, 0.0)[0] > 0.0,
        "stretch 2 covers the whole sphere"
    );
    // extend: the horizon's radiance below it, × smoothstep(2 − 2θ/π), black at the nadir
    let mut p = sky_params(s);
    p.extend = true;
    let extended = sky(&p, Mat3::IDENTITY);
    let horizon = radiance(&plain, 90.0 - 1e-4f64.to_degrees(), 70.0);
    let below = radiance(&extended, 100.0, 70.0);
    let x = 2.0 - 2.0 * 100.0 / 180.0;
    let fade = (x * x * (3.0 - 2.0 * x)) as f32;
    for i in 0..4 {
        assert!(
            (below[i] - fade * horizon[i]).abs() <= 2e-3 * horizon[i],
            "{i}"
        );
    }
    assert!(radiance(&extended, 180.0, 0.0)[0] < 1e-6 * horizon[0]);
    assert!(radiance(&plain, 100.0, 70.0).is_black());
    // above the horizon `extend` changes nothing
    assert_eq!(
        radiance(&extended, 45.0, 10.0).0,
        radiance(&plain, 45.0, 10.0).0
    );
}

#[test]
fn sky_sampling_matches_its_density() {
    let e = Emitter::Sky(sky(&sky_params(coords(55.0, 200.0)), z_up()));
    let geom = square_geometry(1.0);
    let w = wl();
    let mut r = rng();
    let mut mismatches = 0;
    for _ in 0..5000 {
        let ls = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        assert!(ls.pdf > 0.0 && ls.li.is_finite() && !ls.delta);
        let p = e.pdf_li(&geom, Vec3::ZERO, ls.wi, None);
        if (p - ls.pdf).abs() > 1e-3 * ls.pdf {
            mismatches += 1; // a pixel border crossed by the uv round trip
        }
        // li is evaluated at the sampled local direction, le_escaped at the rotated one
        let le = e.le_escaped(ls.wi, &w);
        for i in 0..4 {
            assert!((le[i] - ls.li[i]).abs() <= 1e-4 * ls.li[i].max(1e-6));
        }
    }
    assert!(mismatches < 25, "{mismatches} pdf mismatches");
    // a grid tilted against the sky's own lat-long grid
    let grid = Grid::uniform(Vec3::new(0.3, 0.2, 1.0).normalize(), 24, 48);
    let expected = grid.integrate(|d| e.pdf_li(&geom, Vec3::ZERO, d, None), 40);
    let p = chi2_p_value(&grid, &expected, 1_000_000, || {
        e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).map(|s| s.wi)
    });
    eprintln!("χ² sky sample_li vs pdf_li: p = {p:.4}");
    assert!(p > 1e-4, "p = {p}");
}

#[test]
fn sun_samples_its_cone() {
    let geom = square_geometry(1.0);
    let w = wl();
    let mut r = rng();
    // the true disk: samples inside, pdf_li consistent, radiance constant, power-preserving
    let true_sun = sun(coords(35.0, 80.0), z_up(), 1.0);
    let omega = 4.0 * PI64 * (0.5 * sun_half_angle_rad()).sin().powi(2);
    assert!((true_sun.solid_angle() as f64 / omega - 1.0).abs() < 1e-4);
    let e = Emitter::Sun(true_sun.clone());
    assert!(e.is_infinite() && !e.is_delta());
    for _ in 0..2000 {
        let ls = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        assert!(true_sun.contains(ls.wi) && ls.wi.dot(true_sun.to_sun) > 0.9999);
        assert_eq!(e.pdf_li(&geom, Vec3::ZERO, ls.wi, None), ls.pdf);
        assert_eq!(e.le_escaped(ls.wi, &w).0, ls.li.0);
    }
    let outside = (true_sun.to_sun + 0.01 * Vec3::X).normalize();
    assert!(
        e.le_escaped(outside, &w).is_black() && e.pdf_li(&geom, Vec3::ZERO, outside, None) == 0.0
    );
    // a sun 10× larger has 1/100 of the radiance: the same irradiance
    let big = sun(coords(35.0, 80.0), z_up(), 10.0);
    let ratio = big.emission.eval(550.0) / true_sun.emission.eval(550.0);
    assert!((ratio - 0.01).abs() < 1e-4, "{ratio}");
    // χ² in the cone of a 30× sun (8°: f32 resolves its cos θ bins)
    let s30 = sun(coords(35.0, 80.0), z_up(), 30.0);
    let cos_a = 1.0 - s30.solid_angle() / (2.0 * PI);
    let mut grid = Grid::uniform(s30.to_sun, 1, 16);
    grid.cos_edges = (0..=8)
        .map(|i| 1.0 - (1.0 - cos_a) * i as f32 / 8.0)
        .collect();
    grid.cos_edges.push(-1.0);
    let e30 = Emitter::Sun(s30);
    let expected = grid.integrate(|d| e30.pdf_li(&geom, Vec3::ZERO, d, None), 8);
    let p = chi2_p_value(&grid, &expected, 200_000, || {
        e30.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w)
            .map(|s| s.wi)
    });
    eprintln!("χ² sun (30× disk) sample_li vs pdf_li: p = {p:.4}");
    assert!(p > 1e-4, "p = {p}");
    // the delta sun (sunRadiusScale 0): irradiance L Ω towards the sun, not seen by escaping rays
    let delta = sun(coords(35.0, 80.0), z_up(), 0.0);
    let e0 = Emitter::Sun(delta.clone());
    assert!(e0.is_delta() && !e0.is_infinite());
    let ls = e0.sample_li(&geom, Vec3::ZERO, Vec2::ZERO, &w).unwrap();
    assert!(ls.delta && ls.pdf == 1.0 && ls.wi == delta.to_sun);
    let want = true_sun.emission.eval(w.lambda(0)) as f64 * omega;
    assert!((ls.li[0] as f64 / want - 1.0).abs() < 1e-4);
    assert!(e0.le_escaped(delta.to_sun, &w).is_black());
}

#[test]
fn sunsky_samples_the_mixture() {
    let geom = square_geometry(1.0);
    let w = wl();
    let mut r = rng();
    let s = coords(55.0, 250.0);
    let e = Emitter::SunSky(sunsky(s, z_up(), 20.0));
    let Emitter::SunSky(l) = &e else {
        unreachable!()
    };
    assert!(l.p_sun > 0.1 && l.p_sun < 0.9, "p_sun = {}", l.p_sun);
    eprintln!("sunsky: p_sun = {:.3}", l.p_sun);
    let mut mismatches = 0;
    for _ in 0..5000 {
        let ls = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        let p = e.pdf_li(&geom, Vec3::ZERO, ls.wi, None);
        if (p - ls.pdf).abs() > 1e-3 * ls.pdf {
            mismatches += 1; // the sky's pixel borders, as in `sky_sampling_matches_its_density`
        }
        let le = e.le_escaped(ls.wi, &w);
        for i in 0..4 {
            assert!((le[i] - ls.li[i]).abs() <= 1e-4 * ls.li[i].max(1e-6));
        }
    }
    assert!(mismatches < 25, "{mismatches} pdf mismatches");
    // χ² on a grid around the (20×) sun: 6 rings inside the disk, 30 outside
    let cos_a = 1.0 - l.sun.solid_angle() / (2.0 * PI);
    let mut grid = Grid::uniform(l.sun.to_sun, 1, 32);
    grid.cos_edges = (0..=6)
        .map(|i| 1.0 - (1.0 - cos_a) * i as f32 / 6.0)
        .collect();
    grid.cos_edges
        .extend((1..=30).map(|i| cos_a - (1.0 + cos_a) * i as f32 / 30.0));
    let expected = grid.integrate(|d| e.pdf_li(&geom, Vec3::ZERO, d, None), 40);
    let p = chi2_p_value(&grid, &expected, 1_000_000, || {
        e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).map(|s| s.wi)
    });
    eprintln!("χ² sunsky (20× sun) sample_li vs pdf_li: p = {p:.4}");
    assert!(p > 1e-4, "p = {p}");
    // with a delta sun: a discrete choice of probability p_sun
    let e0 = Emitter::SunSky(sunsky(s, z_up(), 0.0));
    let Emitter::SunSky(l0) = &e0 else {
        unreachable!()
    };
    assert!(!e0.is_delta() && e0.is_infinite());
    let (mut n_delta, n) = (0, 20_000);
    for _ in 0..n {
        let ls = e0.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        if ls.delta {
            n_delta += 1;
            assert_eq!(ls.pdf, l0.p_sun);
            assert_eq!(ls.wi, l0.sun.to_sun);
        } else {
            let want = (1.0 - l0.p_sun) * l0.sky.pdf_li(ls.wi);
            assert!((ls.pdf - want).abs() <= 1e-5 * want);
        }
    }
    let frac = n_delta as f64 / n as f64;
    let se = (l0.p_sun as f64 * (1.0 - l0.p_sun as f64) / n as f64).sqrt();
    assert!(
        (frac - l0.p_sun as f64).abs() < 5.0 * se,
        "{frac} vs {}",
        l0.p_sun
    );
}

/// `∫ f cos θ dω` over the upper hemisphere of world +z, midpoint rule in (cos θ, φ).
fn hemisphere<const N: usize>(
    f: impl Fn(Vec3) -> SampledSpectrum<N>,
    n_cos: usize,
    n_phi: usize,
) -> [f64; N] {
    let mut out = [0.0; N];
    let (dc, dp) = (1.0 / n_cos as f64, 2.0 * PI64 / n_phi as f64);
    for a in 0..n_cos {
        let c = (a as f64 + 0.5) * dc;
        let s = (1.0 - c * c).sqrt();
        for b in 0..n_phi {
            let phi = (b as f64 + 0.5) * dp;
            let d = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, c as f32);
            let v = f(d.normalize());
            for i in 0..N {
                out[i] += v[i] as f64 * c * dc * dp;
            }
        }
    }
    out
}

/// Irradiance on a horizontal plane (normal world +z) at the 4 wavelengths of `w`: by light
/// sampling, and by quadrature of the sky's radiance plus the sun's disk in closed form
/// (`∫_disk L cos θ dω = L π sin²α cos θ☉` for a disk above the horizon).
#[test]
fn irradiance_from_sampling_equals_quadrature() {
    let geom = square_geometry(1.0);
    let w = wl();
    let s = coords(48.0, 230.0);
    let l = sunsky(s, z_up(), 1.0);
    let e = Emitter::SunSky(l.clone());
    let alpha = sun_half_angle_rad();
    let sun_cos = (PI64 * alpha.sin().powi(2)) * s.zenith_rad.cos();
    let sky_q = hemisphere(|d| l.sky.le_escaped(d, &w), 400, 800);
    for (i, sky_irradiance) in sky_q.iter().enumerate() {
        let mut r = rng();
        let est = mc(400_000, || {
            match e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w) {
                Some(ls) => (ls.li[i] * ls.wi.z.max(0.0) / ls.pdf) as f64,
                None => 0.0,
            }
        });
        let want = sky_irradiance + l.sun.emission.eval(w.lambda(i)) as f64 * sun_cos;
        eprintln!(
            "irradiance at {:.1} nm: sampled {:.5} ± {:.5}, quadrature {want:.5} W/m²/nm",
            w.lambda(i),
            est.0,
            est.1
        );
        // + 1e-3 relative for the quadrature (its 400 × 800 grid against 200 × 400: 3e-4)
        assert!((est.0 - want).abs() <= 5.0 * est.1 + 1e-3 * want);
    }
}

/// Sun and sky illuminance (lux) on a horizontal plane for Mitsuba's default day (Tokyo,
/// 2010-07-10 15:00 JST, turbidity 3, albedo 0.2): Monte Carlo over wavelengths and
/// directions through `sample_li`, against a quadrature over 360–830 nm (5 nm trapezoid for
/// the sky, 1 nm for the sun) and the hemisphere.
#[test]
fn sun_and_sky_illuminance_on_a_horizontal_plane() {
    let pos = solar_position(
        &DateTime {
            year: 2010,
            month: 7,
            day: 10,
            hour: 15.0,
            minute: 0.0,
            second: 0.0,
        },
        &Location {
            latitude_deg: 35.6894,
            longitude_deg: 139.6917,
            timezone_h: 9.0,
        },
    );
    let s = SunCoordinates {
        zenith_rad: pos.zenith_rad,
        azimuth_rad: pos.azimuth_rad,
    };
    let l = sunsky(s, z_up(), 1.0);
    let geom = square_geometry(1.0);
    const K_M: f64 = 683.0;
    // quadrature: the sky at 95 wavelengths at once
    let lambdas: [f32; 95] = std::array::from_fn(|i| 360.0 + 5.0 * i as f32);
    let wl95 = SampledWavelengths::from_parts(lambdas, [1.0; 95]);
    let sky_e = hemisphere(|d| l.sky.le_escaped(d, &wl95), 200, 400);
    let trapezoid = |f: &dyn Fn(usize) -> f64, n: usize, h: f64| {
        (0..n)
            .map(|i| f(i) * if i == 0 || i == n - 1 { 0.5 } else { 1.0 })
            .sum::<f64>()
            * h
    };
    let ev_sky = K_M * trapezoid(&|i| sky_e[i] * y_bar(lambdas[i]) as f64, 95, 5.0);
    let alpha = sun_half_angle_rad();
    let sun_cos = PI64 * alpha.sin().powi(2) * s.zenith_rad.cos();
    let ev_sun = K_M
        * trapezoid(
            &|i| {
                let lambda = 360.0 + i as f64;
                l.sun.emission.eval(lambda as f32) as f64 * sun_cos * y_bar(lambda as f32) as f64
            },
            471,
            1.0,
        );
    // Monte Carlo: a wavelength offset and a direction per sample
    let e = Emitter::SunSky(l);
    let mut r = rng();
    let est = mc(400_000, || {
        let w = SampledWavelengths::<4>::sample_uniform(r.random());
        let Some(ls) = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w) else {
            return 0.0;
        };
        let cos = ls.wi.z.max(0.0) as f64 / ls.pdf as f64;
        (0..4)
            .map(|i| ls.li[i] as f64 * cos * y_bar(w.lambda(i)) as f64 / w.pdf()[i] as f64)
            .sum::<f64>()
            * K_M
            / 4.0
    });
    let want = ev_sky + ev_sun;
    eprintln!(
        "illuminance, Tokyo 2010-07-10 15:00 (sun elevation {:.2}°): sky {:.0} lx, sun {:.0} lx \
         (normal {:.0} lx), total {want:.0} lx; sampled {:.0} ± {:.0} lx",
        90.0 - pos.zenith_rad.to_degrees(),
        ev_sky,
        ev_sun,
        ev_sun / s.zenith_rad.cos(),
        est.0,
        est.1
    );
    // 5 standard errors + 2e-3 for the spectral trapezoid (5 nm against the sky's 40 nm
    // linear segments × the CIE curve, and the sun's 1 nm table)
    assert!((est.0 - want).abs() <= 5.0 * est.1 + 2e-3 * want);
}

/// Mitsuba 3.9.1's `sunsky` (pip package, variant `scalar_spectral`, `sun_scale` 0, defaults:
/// Tokyo 2010-07-10 15:00, turbidity 3, albedo 0.3), evaluated along directions given here as
/// (elevation °, azimuth ° from north towards east) and mapped to its frame (`+z` up, `+x` south,
/// `+y` west): radiance at 360, 400, 500, 600, 700, 720 nm. It is an independent implementation of
/// the same sky model with its own solar position code, so this checks the whole path from date and
/// place to radiance. (Beyond 720 nm Mitsuba 3 is black; plt extrapolates.)
#[rustfmt::skip]
const MITSUBA3_SKY: [((f64, f64), [f64; 6]); 7] = [
    ((90.0, 0.0), [7.0058763e-02, 9.5224045e-02, 6.4672194e-02, 2.9728053e-02, 1.5476280e-02, 1.3609532e-02]),
    ((60.0, 0.0), [7.3719360e-02, 1.0178167e-01, 7.1390226e-02, 3.2048266e-02, 1.6074995e-02, 1.4053250e-02]),
    ((30.0, 90.0), [8.8957995e-02, 1.3227081e-01, 1.0400461e-01, 4.6633866e-02, 2.1990631e-02, 1.8876441e-02]),
    ((10.0, 180.0), [1.0523568e-01, 1.8920885e-01, 1.9015491e-01, 1.0081664e-01, 5.3269185e-02, 4.6969038e-02]),
    ((45.0, 300.0), [1.0110472e-01, 1.5223536e-01, 1.3465258e-01, 7.7165663e-02, 4.6589259e-02, 4.1775439e-02]),
    ((5.0, 200.0), [1.0196332e-01, 2.0049803e-01, 2.4090271e-01, 1.4311008e-01, 8.1379041e-02, 7.2853602e-02]),
    ((20.0, 295.0), [1.2580359e-01, 2.0722921e-01, 2.0062919e-01, 1.1421589e-01, 6.5673992e-02, 5.8789905e-02]),
];

#[test]
fn sky_matches_mitsuba3_on_the_default_day() {
    let (e, _) = build("sky", vec![("albedo", Value::Float(0.3))]);
    let e = e.unwrap();
    let w = SampledWavelengths::from_parts([360.0, 400.0, 500.0, 600.0, 700.0, 720.0], [1.0; 6]);
    let mut worst = 0.0f64;
    for ((el, az), want) in MITSUBA3_SKY {
        let d = coords(90.0 - el, az).direction().as_vec3();
        let got = e.le_escaped(d, &w);
        for (g, m) in got.0.iter().zip(want) {
            let rel = (*g as f64 - m).abs() / m;
            worst = worst.max(rel);
            // 1e-4: both evaluate in f32; the sun positions differ by ≈ 0.001°
            assert!(rel < 1e-4, "elevation {el}, azimuth {az}: {g} vs {m}");
        }
    }
    eprintln!("sky vs Mitsuba 3 sunsky: worst relative difference {worst:.1e} (42 values)");
}

// ---- XML parameters ----

fn build(ty: &str, props: Vec<(&str, Value)>) -> (plt_xml::Result<Emitter>, Arc<Object>) {
    let geom = square_geometry(1.0);
    let obj = object(ObjectKind::Emitter, ty, props);
    let ctx = EmitterBuildContext {
        geometry: &geom,
        shape: None,
        sphere: BoundingSphere::of_geometry(&geom),
    };
    (build_emitter(&obj, &ctx, &mut BuildCache::new()), obj)
}

fn err(ty: &str, props: Vec<(&str, Value)>) -> String {
    match build(ty, props).0 {
        Ok(_) => panic!("{ty} should not build"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn daylight_emitters_build_with_mitsubas_defaults() {
    for ty in ["sky", "sun", "sunsky"] {
        let (e, obj) = build(ty, vec![]);
        let e = e.unwrap();
        assert!(
            obj.props.unused().is_empty(),
            "{ty}: {:?}",
            obj.props.unused()
        );
        assert!(e.power() > 0.0 && e.is_infinite(), "{ty}");
        assert_eq!(e.source(), Source::DISTANT_DEFAULT);
    }
    // the default sun: Tokyo, 2010-07-10 15:00 JST, west (PSA: elevation 46.08°, azimuth 265.75°)
    let (e, _) = build("sun", vec![]);
    let Emitter::Sun(s) = e.unwrap() else {
        unreachable!()
    };
    let c = SunCoordinates::from_direction(s.to_sun.as_dvec3());
    let (el, az) = (90.0 - c.zenith_rad.to_degrees(), c.azimuth_rad.to_degrees());
    // (a hand calculation: hour angle 48.4°, declination 22.3° give elevation 46.07°)
    assert!(
        (el - 46.08).abs() < 0.01 && (az - 265.75).abs() < 0.01,
        "elevation {el}, azimuth {az}"
    );
    // sunRadiusScale 0: a delta light (Mitsuba 0.6: a directional emitter)
    let (e, _) = build("sun", vec![("sunRadiusScale", Value::Float(0.0))]);
    assert!(e.unwrap().is_delta());
    // sunDirection with toWorld: the direction is in world space
    let rot = DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2);
    let (e, obj) = build(
        "sunsky",
        vec![
            ("sunDirection", Value::Vector(DVec3::new(0.0, -0.5, 1.0))),
            ("toWorld", Value::Transform(rot)),
            ("hour", Value::Float(10.0)),
            ("skyScale", Value::Float(0.5)),
        ],
    );
    let Emitter::SunSky(l) = e.unwrap() else {
        unreachable!()
    };
    assert!((l.sun.to_sun - Vec3::new(0.0, -0.5, 1.0).normalize()).length() < 1e-5);
    assert_eq!(l.sky.scale, 0.5);
    assert_eq!(
        obj.props.unused().len(),
        1,
        "hour is ignored with sunDirection, and reported"
    );
    // an albedo written inside the emitter is a reflectance (no D65 factor)
    let illum = Value::Spectrum(SpectrumValue::Constant {
        value: 0.5,
        intent: Intent::Illuminant,
    });
    let (a, _) = build("sky", vec![("albedo", illum)]);
    let (b, _) = build("sky", vec![("albedo", Value::Float(0.5))]);
    let d = Vec3::new(0.2, 0.9, 0.1).normalize();
    assert_eq!(
        a.unwrap().le_escaped(d, &wl()).0,
        b.unwrap().le_escaped(d, &wl()).0
    );
}

#[test]
fn daylight_parameter_errors_name_the_parameter() {
    let f = Value::Float;
    type Case<'a> = (&'a str, Vec<(&'a str, Value)>, &'a str);
    let cases: Vec<Case> = vec![
        ("sky", vec![("turbidity", f(0.5))], "turbidity"),
        ("sunsky", vec![("turbidity", f(11.0))], "turbidity"),
        ("sky", vec![("albedo", f(1.5))], "albedo"),
        ("sky", vec![("stretch", f(2.5))], "stretch"),
        ("sky", vec![("resolution", Value::Integer(2))], "resolution"),
        ("sun", vec![("sunRadiusScale", f(-1.0))], "sunRadiusScale"),
        ("sunsky", vec![("sunScale", f(-1.0))], "sunScale"),
        ("sky", vec![("month", Value::Integer(13))], "month"),
        ("sky", vec![("latitude", f(95.0))], "latitude"),
        // 03:00 in Tokyo: night
        ("sky", vec![("hour", f(3.0))], "below the horizon"),
        (
            "sun",
            vec![("sunDirection", Value::Vector(DVec3::new(0.0, -1.0, 0.2)))],
            "below the horizon",
        ),
        (
            "sunsky",
            vec![
                ("sunDirection", Value::Vector(DVec3::Y)),
                ("latitude", f(10.0)),
            ],
            "latitude",
        ),
        ("sun", vec![("distance", f(0.0))], "distance"),
    ];
    for (ty, props, what) in cases {
        let e = err(ty, props);
        assert!(e.contains(what) && e.contains("<test>"), "{ty}: {e}");
    }
}
