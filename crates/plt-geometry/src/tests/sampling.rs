//! Area sampling: samples lie on the surface, with the hit's normal, uniformly by area.

use super::*;
use crate::Ray;
use glam::{Vec2, Vec3};
use rand::{Rng, SeedableRng};

fn check_uniform(g: &Geometry, s: usize, bin_of: impl Fn(Vec3) -> usize, bins: usize) {
    let mut r = rand_pcg::Pcg64::seed_from_u64(7);
    let n = 40_000;
    let mut count = vec![0usize; bins];
    let area = g.shape_area(s);
    for _ in 0..n {
        let smp = g.sample_shape(s, Vec2::new(r.random(), r.random()), r.random());
        assert!(
            (smp.pdf_area * area - 1.0).abs() < 1e-5,
            "pdf·area = {}",
            smp.pdf_area * area
        );
        // The point is on the surface: a ray from just above it along −n hits it, with that normal.
        let o = smp.p + smp.n * 1e-2;
        let h = g
            .intersect(&Ray::new(o, -smp.n))
            .expect("sample not on the surface");
        assert!(
            (h.p - smp.p).length() < 1e-4 * (1.0 + smp.p.length()),
            "{} vs {}",
            h.p,
            smp.p
        );
        assert!(h.ng.dot(smp.n) > 0.999 && h.shape == s as u32);
        count[bin_of(smp.p)] += 1;
    }
    // Equal-area bins: each count is binomial(n, 1/bins); allow 5σ.
    let p = 1.0 / bins as f64;
    let sigma = (n as f64 * p * (1.0 - p)).sqrt();
    for (i, &c) in count.iter().enumerate() {
        assert!(
            (c as f64 - n as f64 * p).abs() < 5.0 * sigma,
            "bin {i}: {c} of {n} ({count:?})"
        );
    }
}

#[test]
fn sphere_samples_are_uniform() {
    let g = geom(vec![load(
        "sphere",
        vec![("center", pt(0.0, 1.0, 0.0)), ("radius", Value::Float(2.0))],
    )]);
    // Archimedes: z is uniform on a sphere, so equal z slabs have equal area.
    check_uniform(&g, 0, |p| (((p.z + 2.0) / 4.0 * 8.0) as usize).min(7), 8);
}

#[test]
fn mesh_samples_are_uniform_over_unequal_triangles() {
    // A rectangle stretched 3× in x: equal x slabs have equal area; its two triangles cover the
    // slabs unequally, so a per-triangle bias would show.
    let m = DMat4::from_scale(DVec3::new(3.0, 1.0, 1.0));
    let g = geom(vec![load("rectangle", vec![("toWorld", tf(m))])]);
    check_uniform(&g, 0, |p| (((p.x + 3.0) / 6.0 * 6.0) as usize).min(5), 6);
    // Along y too (the diagonal split makes y-slabs per triangle unequal).
    check_uniform(&g, 0, |p| (((p.y + 1.0) / 2.0 * 5.0) as usize).min(4), 5);
}

#[test]
fn disk_and_cylinder_samples_are_uniform() {
    let g = geom(vec![
        load(
            "disk",
            vec![("toWorld", tf(DMat4::from_scale(DVec3::splat(2.0))))],
        ),
        load(
            "cylinder",
            vec![("radius", Value::Float(0.5)), ("p1", pt(0.0, 0.0, 3.0))],
        ),
    ]);
    // Disk: r² is uniform; cylinder: z and φ are uniform.
    check_uniform(
        &g,
        0,
        |p| ((p.truncate().length_squared() / 4.0 * 6.0) as usize).min(5),
        6,
    );
    check_uniform(&g, 1, |p| ((p.z / 3.0 * 6.0) as usize).min(5), 6);
    check_uniform(
        &g,
        1,
        |p| {
            let phi = p.y.atan2(p.x) + std::f32::consts::PI;
            ((phi / (2.0 * std::f32::consts::PI) * 6.0) as usize).min(5)
        },
        6,
    );
}

#[test]
fn cube_area_pdf_integrates_to_one() {
    let m = DMat4::from_scale(DVec3::new(1.0, 2.0, 0.5));
    let g = geom(vec![load("cube", vec![("toWorld", tf(m))])]);
    // Faces: 2·(2·4 + 2·1 + 4·1)·… = 2(ab + bc + ca) with a, b, c = 2, 4, 1.
    assert!((g.shape_area(0) - 2.0 * (8.0 + 4.0 + 2.0)).abs() < 1e-4);
    // Fraction of samples on the ±y faces (area 2·2·1 = 4 of 28).
    let mut r = rand_pcg::Pcg64::seed_from_u64(3);
    let n = 40_000;
    let on_y = (0..n)
        .filter(|_| {
            g.sample_shape(0, Vec2::new(r.random(), r.random()), r.random())
                .n
                .y
                .abs()
                > 0.5
        })
        .count();
    let p = 4.0 / 28.0;
    let sigma = (n as f64 * p * (1.0 - p)).sqrt();
    assert!((on_y as f64 - n as f64 * p).abs() < 5.0 * sigma, "{on_y}");
}

#[test]
fn sphere_cone_sampling_sees_the_visible_cap_with_the_right_density() {
    let s = crate::Sphere::new(Vec3::new(0.5, -1.0, 4.0), 1.5);
    let g = geom(vec![ShapeGeometry::Sphere(s.clone())]);
    let mut r = rand_pcg::Pcg64::seed_from_u64(11);
    for p in [Vec3::ZERO, Vec3::new(30.0, 20.0, -40.0)] {
        let n = 20_000;
        let mut inv_pdf_sum = 0.0f64;
        let pdf = s.cone_pdf(p).unwrap();
        let wc = (s.center - p).normalize();
        let cos_max = (1.0 - (s.radius / (s.center - p).length()).powi(2)).sqrt();
        let mut bins = [0usize; 5];
        for _ in 0..n {
            let (smp, pdf_sa) = s.sample_cone(p, Vec2::new(r.random(), r.random())).unwrap();
            assert!((pdf_sa / pdf - 1.0).abs() < 1e-5);
            // The sampled point is the first visible one along its direction.
            let h = g
                .intersect(&Ray::new(p, smp.p - p))
                .expect("cone direction misses the sphere");
            assert!(
                (h.p - smp.p).length() < 1e-3 * (1.0 + (smp.p - p).length()),
                "{} vs {}",
                h.p,
                smp.p
            );
            assert!(
                smp.n.dot(p - smp.p) > -1e-4,
                "sampled point faces away from p"
            );
            inv_pdf_sum += 1.0 / pdf_sa as f64;
            // Uniform in solid angle ⇔ cos θ (from the cone axis) uniform in [cos θmax, 1].
            let x = (1.0 - (smp.p - p).normalize().dot(wc)) / (1.0 - cos_max);
            bins[((x * 5.0) as usize).min(4)] += 1;
        }
        // Binomial(n, 1/5) per bin, 5σ. (The far point's cone is tiny: f32 rounding of cos θ near
        // 1 blurs the bins there, so only the near point is binned.)
        let sigma = (n as f64 * 0.2 * 0.8).sqrt();
        if p == Vec3::ZERO {
            for c in bins {
                assert!((c as f64 - 0.2 * n as f64).abs() < 5.0 * sigma, "{bins:?}");
            }
        }
        // E[1/pdf] = the subtended solid angle 2π(1 − cos θmax) (exactly, as pdf is constant).
        let d = (s.center - p).length() as f64;
        let omega = 2.0 * std::f64::consts::PI * (1.0 - (1.0 - (1.5 / d).powi(2)).sqrt());
        assert!(
            (inv_pdf_sum / n as f64 / omega - 1.0).abs() < 1e-3,
            "{} vs {omega}",
            inv_pdf_sum / n as f64
        );
    }
    assert!(s.sample_cone(s.center, Vec2::splat(0.5)).is_none() && s.cone_pdf(s.center).is_none());
}
