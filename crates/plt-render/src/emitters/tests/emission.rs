//! `sample_le` / `pdf_le` of every emitter: the densities a sample reports are those `pdf_le`
//! gives for its ray, infinite lights start their rays on the disk upstream of the bounding
//! sphere, and the mean of `le · cos / (pdf_pos · pdf_dir)` is the emitted power (at one
//! wavelength), computed independently: in closed form, or by quadrature over the sphere.

use super::*;
use crate::emitters::daylight::{solar_spectrum, sun_half_angle_rad, SunCoordinates};
use crate::emitters::sky::SkyParams;
use plt_materials::texture::{Checkerboard, Texture, UvTransform};
use std::f64::consts::PI as PI64;

/// `∫ f dω` over the sphere, midpoint rule in (cos θ, φ) about +z.
fn sphere_integral(f: impl Fn(Vec3) -> f64, n_cos: usize, n_phi: usize) -> f64 {
    let (dc, dp) = (2.0 / n_cos as f64, 2.0 * PI64 / n_phi as f64);
    let mut sum = 0.0;
    for a in 0..n_cos {
        let c = -1.0 + (a as f64 + 0.5) * dc;
        let s = (1.0 - c * c).sqrt();
        for b in 0..n_phi {
            let phi = (b as f64 + 0.5) * dp;
            let d = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, c as f32);
            sum += f(d.normalize());
        }
    }
    sum * dc * dp
}

/// Estimates the power of `e` at `wl().lambda(0)` from `n` emission samples, checking each
/// sample's densities against `pdf_le` (a sampled ray's density may change across a pixel
/// border of an importance-sampling grid: < 0.5 % of the samples) and, for infinite lights,
/// where its ray starts.
fn emitted_power(e: &Emitter, geom: &Geometry, n: usize) -> (f64, f64) {
    let w = wl();
    let mut r = rng();
    let sphere = BoundingSphere::of_geometry(geom);
    let mut mismatches = 0usize;
    let est = mc(n, || {
        let Some(s) = e.sample_le(geom, u2(&mut r), u2(&mut r), &w) else {
            return 0.0;
        };
        assert!(s.le.is_finite() && s.pdf_pos > 0.0 && s.pdf_dir > 0.0 && s.ray.d.is_finite());
        let (pp, pd) = e.pdf_le(s.ray.o, s.n, s.ray.d);
        if s.delta_pos {
            assert_eq!(pp, 0.0);
        } else {
            assert!(
                (pp - s.pdf_pos).abs() <= 1e-5 * s.pdf_pos,
                "{pp} vs {}",
                s.pdf_pos
            );
        }
        if !s.delta_dir && (pd - s.pdf_dir).abs() > 1e-3 * s.pdf_dir {
            mismatches += 1;
        }
        if e.is_infinite() || matches!(e, Emitter::Directional(_)) {
            let o = s.ray.o - sphere.center;
            let along = o.dot(s.ray.d);
            let across = (o - along * s.ray.d).length();
            assert!((along + sphere.radius).abs() < 1e-3 * sphere.radius);
            assert!(across <= sphere.radius * (1.0 + 1e-4));
        }
        let cos = if s.n == Vec3::ZERO {
            1.0
        } else {
            s.n.dot(s.ray.d)
        };
        (s.le[0] * cos / (s.pdf_pos * s.pdf_dir)) as f64
    });
    assert!(
        mismatches * 200 < n,
        "{mismatches} pdf_le mismatches in {n}"
    );
    est
}

fn check(what: &str, e: &Emitter, geom: &Geometry, want: f64, n: usize) {
    let est = emitted_power(e, geom, n);
    eprintln!(
        "power {what}: sampled {:.6} ± {:.6}, expected {want:.6} (relative {:+.2e})",
        est.0,
        est.1,
        est.0 / want - 1.0
    );
    assert_close_mc(est, want, what);
}

#[test]
fn finite_lights_emit_their_power() {
    let geom = square_geometry(1.0);
    // point: 4π I
    let p = Emitter::Point(PointLight::new(Vec3::ZERO, Spectrum::constant(8.0), 1.0));
    check("point", &p, &geom, 4.0 * PI64 * 8.0, 10_000);
    // area (Lambertian): π L A
    let a = unit_area_light(&geom);
    check("area", &a, &geom, PI64 * 4.0, 100_000);
    // spot: 2π I [(1 − cos β) + ((c − β) cos β + sin β − sin c) / (c − β)]
    let (c, b) = (20f64.to_radians(), 10f64.to_radians());
    let want = 2.0 * PI64 * ((1.0 - b.cos()) + ((c - b) * b.cos() + b.sin() - c.sin()) / (c - b));
    let down = Mat3::from_cols(Vec3::X, -Vec3::Y, -Vec3::Z);
    let spot = SpotLight::new(Vec3::Z, down, Spectrum::constant(1.0), 20.0, 10.0, 1.0);
    assert!((spot.power as f64 / want - 1.0).abs() < 1e-4);
    check("spot", &Emitter::Spot(spot.clone()), &geom, want, 200_000);
    // collimated: Φ along one ray, delta in position and direction
    let beam = Emitter::Collimated(CollimatedBeam::new(
        Vec3::ZERO,
        Vec3::Y,
        Spectrum::constant(5.0),
        1.0,
    ));
    assert!(beam.is_delta() && !beam.is_infinite());
    assert!(beam.sample_li(&geom, Vec3::Y, Vec2::ZERO, &wl()).is_none());
    assert_eq!(beam.pdf_le(Vec3::ZERO, Vec3::Y, Vec3::Y), (0.0, 0.0));
    let s = beam
        .sample_le(&geom, Vec2::ZERO, Vec2::ZERO, &wl())
        .unwrap();
    assert!(s.delta_pos && s.delta_dir && s.ray.d == Vec3::Y);
    check("collimated", &beam, &geom, 5.0, 10);
}

#[test]
fn spot_projects_its_texture() {
    let geom = square_geometry(1.0);
    // a checkerboard of 1 and 0 in 4 × 4 patches over the image square
    let board = Texture::Checkerboard(Arc::new(Checkerboard {
        color0: Spectrum::constant(1.0),
        color1: Spectrum::constant(0.0),
        uv: UvTransform {
            scale: Vec2::splat(2.0),
            offset: Vec2::ZERO,
        },
    }));
    let cutoff = 30.0f32;
    let spot = SpotLight::new(
        Vec3::ZERO,
        Mat3::IDENTITY,
        Spectrum::constant(2.0),
        cutoff,
        15.0,
        1.0,
    )
    .with_texture(board.clone());
    let Texture::Checkerboard(cb) = &board else {
        unreachable!()
    };
    // the projection: local (x, y, 1) looks up uv = ½ + ½ (x, y) / tan(cutoff)
    let t = (cutoff as f64).to_radians().tan();
    let w = wl();
    let e = Emitter::Spot(spot.clone());
    for (x, y) in [(0.1, 0.2), (-0.3, 0.05), (0.2, -0.25)] {
        let d = Vec3::new(x as f32, y as f32, 1.0).normalize();
        let ls = e.sample_li(&geom, d * 2.0, Vec2::ZERO, &w);
        let uv = Vec2::new((0.5 + 0.5 * x / t) as f32, (0.5 + 0.5 * y / t) as f32);
        match ls {
            Some(ls) => assert!(cb.is_color0(uv) && ls.li[0] > 0.0, "({x}, {y})"),
            None => assert!(!cb.is_color0(uv), "({x}, {y})"),
        }
    }
    // power: quadrature on the image plane z = 1 (dω = dx dy / (1 + x² + y²)^{3/2})
    let n = 1024;
    let h = 2.0 * t / n as f64;
    let mut want = 0.0;
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (-t + (i as f64 + 0.5) * h, -t + (j as f64 + 0.5) * h);
            let uv = Vec2::new((0.5 + 0.5 * x / t) as f32, (0.5 + 0.5 * y / t) as f32);
            let r2 = 1.0 + x * x + y * y;
            let falloff = spot.falloff((1.0 / r2.sqrt()) as f32) as f64;
            if cb.is_color0(uv) {
                want += 2.0 * falloff * h * h / r2.powf(1.5);
            }
        }
    }
    assert!(
        (spot.power as f64 / want - 1.0).abs() < 0.02,
        "{} vs {want}",
        spot.power
    );
    check("textured spot", &e, &geom, want, 400_000);
}

#[test]
fn infinite_lights_emit_their_power() {
    let geom = square_geometry(1.0);
    let sphere = BoundingSphere::of_geometry(&geom);
    let disk = PI64 * (sphere.radius as f64).powi(2);
    let w = wl();
    // directional: π R² E
    let d = Emitter::Directional(DirectionalLight::new(
        Vec3::new(0.0, -1.0, -1.0).normalize(),
        Spectrum::constant(3.0),
        sphere,
        1.0,
    ));
    check("directional", &d, &geom, disk * 3.0, 1000);
    // constant: π R² · 4π L
    let c = Emitter::Constant(ConstantLight::new(Spectrum::constant(2.0), sphere, 1.0));
    check("constant", &c, &geom, disk * 4.0 * PI64 * 2.0, 1000);
    // envmap: π R² ∫ L dω by quadrature
    let img = image(32, 16, |x, y| {
        let v = if (10..13).contains(&x) && (4..6).contains(&y) {
            40.0
        } else {
            0.3 + 0.02 * x as f32
        };
        [v, 0.7 * v, 0.4 * v]
    });
    let env = Emitter::EnvMap(EnvMap::new(
        &img,
        1.5,
        Mat3::from_rotation_y(0.4),
        sphere,
        1.0,
    ));
    let int = sphere_integral(|d| env.le_escaped(d, &w)[0] as f64, 1024, 2048);
    check("envmap", &env, &geom, disk * int, 200_000);
    // sky, sun (true size, 10×, delta), sunsky
    let sun_at = SunCoordinates {
        zenith_rad: 0.8,
        azimuth_rad: 2.0,
    };
    let rot = Mat3::from_rotation_x(std::f32::consts::FRAC_PI_2);
    let params = SkyParams {
        turbidity: 4.0,
        albedo: [0.3; 11],
        sun: sun_at,
        stretch: 1.0,
        extend: false,
        resolution: 256,
        scale: 1.0,
        polarization: 1.0,
    };
    let sky = SkyLight::new(&params, rot, sphere, 1.0, Source::DISTANT_DEFAULT);
    let sky_int = sphere_integral(|d| sky.le_escaped(d, &w)[0] as f64, 1024, 2048);
    check(
        "sky",
        &Emitter::Sky(sky.clone()),
        &geom,
        disk * sky_int,
        200_000,
    );
    let radiance = solar_spectrum::sun_radiance_spectrum(sun_at.zenith_rad, 4.0, 1.0);
    let omega = 4.0 * PI64 * (0.5 * sun_half_angle_rad()).sin().powi(2);
    let sun_e = radiance.eval(w.lambda(0)) as f64 * omega;
    let to_sun = (rot * sun_at.direction().as_vec3()).normalize();
    for scale in [1.0, 10.0, 0.0] {
        let sun = SunLight::new(
            to_sun,
            &radiance,
            sun_half_angle_rad() * scale,
            sphere,
            1.0,
            Source::DISTANT_DEFAULT,
        );
        check(
            &format!("sun ×{scale}"),
            &Emitter::Sun(sun.clone()),
            &geom,
            disk * sun_e,
            1000,
        );
        let both = SunSkyLight::new(sky.clone(), sun, 1.0, Source::DISTANT_DEFAULT);
        check(
            &format!("sunsky (sun ×{scale})"),
            &Emitter::SunSky(both),
            &geom,
            disk * (sun_e + sky_int),
            400_000,
        );
    }
}
