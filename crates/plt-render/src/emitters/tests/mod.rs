//! Emitter tests: sample_li/pdf_li consistency, Monte Carlo irradiance against closed forms,
//! emission sampling against power, falloff, the envmap mapping, scene assembly; [`emission`]:
//! `sample_le`/`pdf_le` of every emitter against its power; [`daylight`]: `sky`, `sun`,
//! `sunsky` (χ², irradiance, illuminance, parameters).
//!
//! Monte Carlo tolerances are 5 standard errors of the estimator, measured from its samples
//! (fixed seed), plus 1e-4 relative for f32 accumulation. χ² tests reject at p < 1e-4 (fixed
//! seeds, so they are deterministic).

mod chi2;
mod daylight;
mod emission;
mod scene;

use super::*;
use glam::{DMat4, DVec3, Mat3};
use plt_geometry::{Disk, ShapeGeometry, Sphere, TriangleMesh};
use plt_image::Image;
use plt_spectrum::named::d65;
use plt_xml::{Location, Value};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::f32::consts::PI;

fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::sample_uniform(0.21)
}

fn rng() -> Pcg64 {
    Pcg64::seed_from_u64(11)
}

fn u2(r: &mut Pcg64) -> Vec2 {
    Vec2::new(r.random(), r.random())
}

/// Mean and standard error of `f` over `n` draws.
fn mc(n: usize, mut f: impl FnMut() -> f64) -> (f64, f64) {
    let (mut s1, mut s2) = (0.0, 0.0);
    for _ in 0..n {
        let x = f();
        s1 += x;
        s2 += x * x;
    }
    let m = s1 / n as f64;
    (m, ((s2 / n as f64 - m * m).max(0.0) / n as f64).sqrt())
}

fn assert_close_mc(got: (f64, f64), want: f64, what: &str) {
    let (m, se) = got;
    assert!(
        (m - want).abs() <= 5.0 * se + 1e-4 * want.abs(),
        "{what}: {m} ± {se}, want {want}"
    );
}

/// A downward-facing disk light of radius `r` at height `h` above the origin.
fn disk_geometry(r: f64, h: f64) -> Geometry {
    let m = DMat4::from_translation(DVec3::new(0.0, 0.0, h))
        * DMat4::from_scale(DVec3::new(r, r, -1.0));
    Geometry::build(vec![ShapeGeometry::Disk(Disk::new(m).unwrap())])
}

/// The square [−1, 1]² at height `h`, facing down, as three triangles of areas 2, 1, 1.
fn square_geometry(h: f32) -> Geometry {
    let mesh = TriangleMesh {
        name: "square".into(),
        positions: vec![
            Vec3::new(-1.0, -1.0, h),
            Vec3::new(1.0, -1.0, h),
            Vec3::new(1.0, 1.0, h),
            Vec3::new(0.0, 1.0, h),
            Vec3::new(-1.0, 1.0, h),
        ],
        normals: None,
        uvs: None,
        colors: None,
        // clockwise seen from below ⇒ normals (e1 × e2) point down
        indices: vec![[0, 2, 1], [0, 3, 2], [0, 4, 3]],
        warnings: vec![],
    };
    Geometry::build(vec![ShapeGeometry::Mesh(mesh)])
}

/// A sphere of radius `r` centred at height `h` (normals inwards when `flip`).
fn sphere_geometry(r: f32, h: f32, flip: bool) -> Geometry {
    let mut s = Sphere::new(Vec3::new(0.0, 0.0, h), r);
    s.flip_normals = flip;
    Geometry::build(vec![ShapeGeometry::Sphere(s)])
}

fn unit_area_light(geom: &Geometry) -> Emitter {
    Emitter::Area(AreaLight::new(geom, 0, Spectrum::constant(1.0), 1.0))
}

/// Irradiance at the origin (normal +z) by next-event sampling of `e`.
fn irradiance(e: &Emitter, geom: &Geometry, n: usize) -> (f64, f64) {
    let w = wl();
    let mut r = rng();
    mc(n, || match e.sample_li(geom, Vec3::ZERO, u2(&mut r), &w) {
        Some(ls) if ls.pdf > 0.0 => (ls.li[0] * ls.wi.z.max(0.0) / ls.pdf) as f64,
        _ => 0.0,
    })
}

#[test]
fn disk_area_light_irradiance_matches_closed_form() {
    let (rad, h) = (1.0f64, 2.0f64);
    let geom = disk_geometry(rad, h);
    let e = unit_area_light(&geom);
    // E = π L r² / (h² + r²) on the axis of a disk
    let want = PI as f64 * rad * rad / (h * h + rad * rad);
    assert_close_mc(irradiance(&e, &geom, 200_000), want, "disk irradiance");
}

#[test]
fn sphere_light_irradiance_by_cone_and_by_area_sampling() {
    // outside: E = π L sin²θ_max = π L (r/h)² for a sphere above the horizon (cone sampling)
    let geom = sphere_geometry(0.5, 2.0, false);
    let e = unit_area_light(&geom);
    assert_close_mc(
        irradiance(&e, &geom, 100_000),
        PI as f64 * 0.0625,
        "sphere (cone)",
    );
    // a distant, tiny sphere (Taylor branch of 1 − cos θ_max)
    let geom = sphere_geometry(0.01, 20.0, false);
    let e = unit_area_light(&geom);
    assert_close_mc(
        irradiance(&e, &geom, 100_000),
        PI as f64 * 0.25e-6,
        "tiny sphere",
    );
    // inside an inward-facing sphere (area sampling): the whole hemisphere, E = π L
    let geom = sphere_geometry(3.0, 0.5, true);
    let e = unit_area_light(&geom);
    assert_close_mc(irradiance(&e, &geom, 200_000), PI as f64, "inside sphere");
    // an inward-facing sphere seen from outside emits nothing towards the point
    let geom = sphere_geometry(0.5, 2.0, true);
    let e = unit_area_light(&geom);
    assert!(e
        .sample_li(&geom, Vec3::ZERO, Vec2::new(0.3, 0.3), &wl())
        .is_none());
}

#[test]
fn mesh_area_light_irradiance_matches_closed_form() {
    let geom = square_geometry(1.0);
    let e = unit_area_light(&geom);
    assert!((geom.shape_area(0) - 4.0).abs() < 1e-5);
    // four quadrants of a 1×1 rectangle with a corner above the point at height 1:
    // E = 4 · (L/2)[A/√(1+A²) atan(B/√(1+A²)) + B/√(1+B²) atan(A/√(1+B²))], A = B = 1
    let s = 1.0f64 / 2.0f64.sqrt();
    let want = 4.0 * 0.5 * (2.0 * s * s.atan());
    assert_close_mc(irradiance(&e, &geom, 200_000), want, "square irradiance");
}

#[test]
fn area_sample_li_pdf_equals_pdf_li_and_le() {
    let w = wl();
    let cases = [
        (disk_geometry(0.7, 1.5), true),
        (square_geometry(1.0), true),
        (sphere_geometry(0.5, 2.0, false), false),
    ];
    for (geom, facing_down) in cases {
        let e = unit_area_light(&geom);
        let mut r = rng();
        let ref_p = Vec3::new(0.3, -0.2, 0.1);
        let mut n_ok = 0;
        for _ in 0..2000 {
            let Some(ls) = e.sample_li(&geom, ref_p, u2(&mut r), &w) else {
                continue;
            };
            let hit = geom
                .intersect(&Ray::new(ref_p, ls.wi))
                .expect("a light sample is visible");
            assert_eq!(hit.shape, 0);
            // f32 hit distance vs sampled distance: relative 1e-4
            assert!(
                (hit.t - ls.dist).abs() < 1e-4 * ls.dist,
                "{} vs {}",
                hit.t,
                ls.dist
            );
            let p1 = e.pdf_li(&geom, ref_p, ls.wi, Some(&hit));
            let p2 = e.pdf_li(&geom, ref_p, ls.wi, None);
            assert!((p1 - ls.pdf).abs() < 1e-3 * ls.pdf, "{p1} vs {}", ls.pdf);
            assert_eq!(p1, p2);
            assert_eq!(e.le(&hit, -ls.wi, &w).0, ls.li.0);
            n_ok += 1;
        }
        assert!(n_ok > 1900);
        if !facing_down {
            continue;
        }
        // from above (behind the light) nothing is emitted towards the point
        let above = Vec3::new(0.0, 0.0, 5.0);
        assert!(e.sample_li(&geom, above, Vec2::new(0.3, 0.6), &w).is_none());
        let hit = geom.intersect(&Ray::new(above, -Vec3::Z)).unwrap();
        assert!(e.le(&hit, Vec3::Z, &w).is_black());
        assert_eq!(e.pdf_li(&geom, above, -Vec3::Z, Some(&hit)), 0.0);
    }
}

#[test]
fn area_light_grazing_reference_gives_no_nan() {
    let geom = square_geometry(1.0);
    let e = unit_area_light(&geom);
    let w = wl();
    let mut r = rng();
    // reference points in the light's plane and on its edge
    for ref_p in [
        Vec3::new(3.0, 0.0, 1.0),
        Vec3::new(1.0, 1.0, 1.0),
        Vec3::new(0.0, 0.0, 1.0),
    ] {
        for _ in 0..200 {
            if let Some(ls) = e.sample_li(&geom, ref_p, u2(&mut r), &w) {
                assert!(
                    ls.pdf.is_finite() && ls.pdf > 0.0 && ls.li.is_finite() && ls.wi.is_finite()
                );
            }
            let d = Vec3::new(
                r.random::<f32>() - 0.5,
                r.random::<f32>() - 0.5,
                r.random::<f32>() - 0.5,
            );
            assert!(e.pdf_li(&geom, ref_p, d.normalize(), None).is_finite());
        }
    }
}

#[test]
fn area_emission_sampling_reproduces_power() {
    let geom = square_geometry(1.0);
    let e = unit_area_light(&geom);
    assert!((e.power() - PI * 4.0).abs() < 1e-4);
    let w = wl();
    let mut r = rng();
    let est = mc(20_000, || {
        let s = e.sample_le(&geom, u2(&mut r), u2(&mut r), &w).unwrap();
        let cos = s.n.dot(s.ray.d);
        assert!(cos > 0.0 && s.n.z < 0.0, "emits downwards");
        let (pp, pd) = e.pdf_le(s.ray.o, s.n, s.ray.d);
        assert!((pp - s.pdf_pos).abs() < 1e-6 && (pd - s.pdf_dir).abs() < 1e-4 * pd);
        (s.le[0] * cos / (s.pdf_pos * s.pdf_dir)) as f64
    });
    assert_close_mc(est, (PI * 4.0) as f64, "area power");
}

#[test]
fn point_light_is_inverse_square() {
    let geom = square_geometry(10.0);
    let e = Emitter::Point(PointLight::new(
        Vec3::new(0.0, 0.0, 2.0),
        Spectrum::constant(8.0),
        1.0,
    ));
    let w = wl();
    let ls = e.sample_li(&geom, Vec3::ZERO, Vec2::ZERO, &w).unwrap();
    assert!(ls.delta && ls.pdf == 1.0 && (ls.dist - 2.0).abs() < 1e-6);
    assert!((ls.wi - Vec3::Z).length() < 1e-6);
    assert!((ls.li[0] - 2.0).abs() < 1e-6); // 8 / 2²
    assert_eq!(e.pdf_li(&geom, Vec3::ZERO, Vec3::Z, None), 0.0);
    assert!((e.power() - 4.0 * PI * 8.0).abs() < 1e-3);
    let mut r = rng();
    let est = mc(1000, || {
        let s = e.sample_le(&geom, u2(&mut r), u2(&mut r), &w).unwrap();
        (s.le[0] / (s.pdf_pos * s.pdf_dir)) as f64
    });
    assert!((est.0 - (4.0 * PI * 8.0) as f64).abs() < 1e-3 * est.0);
}

#[test]
fn spot_falloff_on_axis_in_transition_and_beyond_cutoff() {
    let geom = square_geometry(10.0);
    // pointing down (−z): local z ↦ world −z
    let down = Mat3::from_cols(Vec3::X, -Vec3::Y, -Vec3::Z);
    let s = SpotLight::new(
        Vec3::new(0.0, 0.0, 1.0),
        down,
        Spectrum::constant(1.0),
        20.0,
        10.0,
        1.0,
    );
    assert_eq!(s.falloff(1.0), 1.0);
    assert_eq!(s.falloff(10f32.to_radians().cos() + 1e-6), 1.0);
    assert!((s.falloff(15f32.to_radians().cos()) - 0.5).abs() < 1e-3);
    assert_eq!(s.falloff(20.5f32.to_radians().cos()), 0.0);
    assert_eq!(s.falloff(-1.0), 0.0);
    let e = Emitter::Spot(s);
    let w = wl();
    // straight below at distance 1: full intensity
    let ls = e.sample_li(&geom, Vec3::ZERO, Vec2::ZERO, &w).unwrap();
    assert!((ls.li[0] - 1.0).abs() < 1e-5 && ls.delta);
    // 30° off axis: outside the cutoff
    let off = Vec3::new(30f32.to_radians().tan(), 0.0, 0.0);
    assert!(e.sample_li(&geom, off, Vec2::ZERO, &w).is_none());
    // beamWidth default ¾ cutoff when built; power between the cone's bounds
    let p = e.power();
    let full = 2.0 * PI * (1.0 - 20f32.to_radians().cos());
    let inner = 2.0 * PI * (1.0 - 10f32.to_radians().cos());
    assert!(p > inner && p < full, "{inner} < {p} < {full}");
}

#[test]
fn directional_light_gives_its_irradiance() {
    let geom = square_geometry(1.0);
    let sphere = BoundingSphere::of_geometry(&geom);
    let d = Vec3::new(0.0, -1.0, -1.0).normalize();
    let e = Emitter::Directional(DirectionalLight::new(
        d,
        Spectrum::constant(3.0),
        sphere,
        1.0,
    ));
    let w = wl();
    let ls = e.sample_li(&geom, Vec3::ZERO, Vec2::ZERO, &w).unwrap();
    assert!((ls.wi + d).length() < 1e-6 && ls.dist.is_infinite() && ls.delta);
    assert_eq!(ls.li[0], 3.0);
    let s = e
        .sample_le(&geom, Vec2::new(0.5, 0.5), Vec2::ZERO, &w)
        .unwrap();
    assert!((s.ray.d - d).length() < 1e-6);
    // the ray starts outside the bounding sphere, upstream
    assert!((s.ray.o - sphere.center).dot(d) < -0.99 * sphere.radius);
    // on the disk of the sphere's radius (the rim at u = (1, ½)), not of radius²
    let rim = e
        .sample_le(&geom, Vec2::new(1.0, 0.5), Vec2::ZERO, &w)
        .unwrap();
    let o = rim.ray.o - sphere.center;
    let across = (o - o.dot(d) * d).length();
    assert!(
        (across - sphere.radius).abs() < 1e-4 * sphere.radius,
        "{across}"
    );
}

#[test]
fn constant_light_irradiance_is_pi_l() {
    let geom = square_geometry(1.0);
    let sphere = BoundingSphere::of_geometry(&geom);
    let e = Emitter::Constant(ConstantLight::new(Spectrum::constant(2.0), sphere, 1.0));
    assert_close_mc(
        irradiance(&e, &geom, 100_000),
        2.0 * PI as f64,
        "constant irradiance",
    );
    let w = wl();
    assert_eq!(e.pdf_li(&geom, Vec3::ZERO, Vec3::X, None), 1.0 / (4.0 * PI));
    assert_eq!(e.le_escaped(Vec3::Y, &w)[0], 2.0);
}

fn image(w: usize, h: usize, f: impl Fn(usize, usize) -> [f32; 3]) -> Image {
    let mut img = Image::new(w, h, 3);
    for y in 0..h {
        for x in 0..w {
            img.pixel_mut(x, y).copy_from_slice(&f(x, y));
        }
    }
    img
}

#[test]
fn envmap_mapping_follows_mitsuba() {
    use envmap::{direction_to_uv, uv_to_direction};
    let close = |a: Vec2, b: Vec2| (a - b).length() < 1e-6;
    assert!(close(direction_to_uv(-Vec3::Z), Vec2::new(0.0, 0.5)));
    assert!(close(direction_to_uv(Vec3::X), Vec2::new(0.25, 0.5)));
    assert!(close(direction_to_uv(Vec3::Z), Vec2::new(0.5, 0.5)));
    assert!(
        close(direction_to_uv(Vec3::Y), Vec2::new(0.0, 0.0)) || direction_to_uv(Vec3::Y).y == 0.0
    );
    assert!((direction_to_uv(-Vec3::Y).y - 1.0).abs() < 1e-6);
    for uv in [
        Vec2::new(0.1, 0.3),
        Vec2::new(0.4, 0.8),
        Vec2::new(0.3, 0.5),
    ] {
        let (d, _) = uv_to_direction(uv);
        assert!(close(direction_to_uv(d), uv), "{uv}");
    }
    // a bright texel at column 1 of 4 (u ∈ [¼, ½)) on the equator lights +x…+z, not −x
    let img = image(4, 2, |x, y| {
        if (x, y) == (1, 1) || (x, y) == (1, 0) {
            [10.0; 3]
        } else {
            [0.0; 3]
        }
    });
    let sphere = BoundingSphere {
        center: Vec3::ZERO,
        radius: 1.0,
    };
    let env = EnvMap::new(&img, 1.0, Mat3::IDENTITY, sphere, 1.0);
    let w = wl();
    let (centre, _) = uv_to_direction(Vec2::new(0.375, 0.5));
    assert!(env.le_escaped(centre, &w)[0] > 1.0);
    assert!(env.le_escaped(-centre, &w).is_black());
}

#[test]
fn envmap_constant_image_irradiance_is_pi_l() {
    let img = image(16, 8, |_, _| [0.5; 3]);
    let geom = square_geometry(1.0);
    let sphere = BoundingSphere::of_geometry(&geom);
    let e = Emitter::EnvMap(EnvMap::new(&img, 2.0, Mat3::IDENTITY, sphere, 1.0));
    // L(λ) = scale · 0.5 · D65(λ); E = π L
    let want = PI as f64 * 2.0 * 0.5 * d65(wl().lambda(0)) as f64;
    assert_close_mc(irradiance(&e, &geom, 100_000), want, "envmap irradiance");
}

#[test]
fn envmap_sampling_is_consistent_and_importance_sampled() {
    // a sky with a bright patch, rotated by toWorld
    let img = image(32, 16, |x, y| {
        let v = if (10..13).contains(&x) && (4..6).contains(&y) {
            50.0
        } else {
            0.2 + 0.01 * x as f32
        };
        [v, 0.8 * v, 0.5 * v]
    });
    let rot = Mat3::from_rotation_y(0.7) * Mat3::from_rotation_x(-0.4);
    let geom = square_geometry(1.0);
    let sphere = BoundingSphere::of_geometry(&geom);
    let e = Emitter::EnvMap(EnvMap::new(&img, 1.0, rot, sphere, 1.0));
    let w = wl();
    let mut r = rng();
    let mut mismatches = 0;
    for _ in 0..5000 {
        let ls = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        let p = e.pdf_li(&geom, Vec3::ZERO, ls.wi, None);
        // The uv → direction → uv round trip moves by ~1e-7, which can cross a pixel border
        // (another pixel's density): allow that for < 0.5 % of the samples.
        if (p - ls.pdf).abs() > 1e-3 * ls.pdf {
            mismatches += 1;
            assert!(p > 0.0, "pdf_li = 0 for a sampled direction");
        }
        let le = e.le_escaped(ls.wi, &w);
        assert!((le[0] - ls.li[0]).abs() <= 1e-3 * ls.li[0].max(1e-3));
    }
    assert!(mismatches < 25, "{mismatches} pdf mismatches");
    // ∫ pdf dω = 1 (uniform-sphere Monte Carlo)
    let est = mc(200_000, || {
        let d = plt_materials::sampling::square_to_uniform_sphere(u2(&mut r));
        (e.pdf_li(&geom, Vec3::ZERO, d, None) * 4.0 * PI) as f64
    });
    assert_close_mc(est, 1.0, "∫ pdf");
    // ∫ L dω: importance sampling vs uniform sampling agree
    let imp = mc(100_000, || {
        let ls = e.sample_li(&geom, Vec3::ZERO, u2(&mut r), &w).unwrap();
        (ls.li[0] / ls.pdf) as f64
    });
    let uni = mc(400_000, || {
        let d = plt_materials::sampling::square_to_uniform_sphere(u2(&mut r));
        (e.le_escaped(d, &w)[0] * 4.0 * PI) as f64
    });
    let se = (imp.1 * imp.1 + uni.1 * uni.1).sqrt();
    assert!((imp.0 - uni.0).abs() < 5.0 * se, "{imp:?} vs {uni:?}");
    assert!(
        imp.1 < uni.1,
        "importance sampling must reduce the variance: {imp:?} vs {uni:?}"
    );
}

// ---- XML objects ----

fn loc() -> Location {
    Location::synthetic("test")
}

fn object(kind: ObjectKind, ty: &str, props: Vec<(&str, Value)>) -> Arc<Object> {
    Object::build(kind, ty, loc(), props).unwrap()
}
