//! The per-ray constants of the queries, vectorised, against their scalar definitions.

use crate::geometry::Geometry;
use crate::Ray;
use glam::{Vec3, Vec3A};

/// obvhs's ray as `Geometry::obvhs_ray` made it one axis at a time (the reference).
fn obvhs_ray_scalar(ray: &Ray) -> Option<obvhs::ray::Ray> {
    if !(ray.o.is_finite() && ray.d.is_finite())
        || ray.d == Vec3::ZERO
        || ray.t_max.is_nan()
        || ray.t_max <= 0.0
    {
        return None;
    }
    let inv = |x: f32| {
        if x.abs() < 1e-30 {
            if x < 0.0 {
                -1e30
            } else {
                1e30
            }
        } else {
            1.0 / x
        }
    };
    Some(obvhs::ray::Ray {
        origin: Vec3A::from(ray.o),
        direction: Vec3A::from(ray.d),
        inv_direction: Vec3A::new(inv(ray.d.x), inv(ray.d.y), inv(ray.d.z)),
        tmin: 0.0,
        tmax: ray.t_max,
    })
}

/// The vectorised checks and inverse direction equal the scalar ones bit for bit, for
/// components of both zero signs, tiny, huge, infinite and NaN, and `t_max` of every kind.
#[test]
fn obvhs_ray_equals_the_scalar_form() {
    let bits = |r: Option<obvhs::ray::Ray>| {
        r.map(|r| {
            let b = |v: Vec3A| v.to_array().map(f32::to_bits);
            (
                b(r.origin),
                b(r.direction),
                b(r.inv_direction),
                r.tmin,
                r.tmax.to_bits(),
            )
        })
    };
    let values = [
        0.0,
        -0.0,
        1.0,
        -0.75,
        1e-30,
        -1e-30,
        9.9e-31,
        -1e-31,
        1e-45,
        3e38,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::NAN,
    ];
    let (mut n, mut some) = (0, 0);
    for &x in &values {
        for &y in &values {
            for &z in &values {
                for (o, t_max) in [
                    (Vec3::new(0.5, -2.0, 3.0), f32::INFINITY),
                    (Vec3::new(x, 1.0, 2.0), 0.5),
                    (Vec3::ONE, 0.0),
                    (Vec3::ONE, -1.0),
                    (Vec3::ONE, f32::NAN),
                    (Vec3::new(1.0, z, y), f32::MIN_POSITIVE),
                ] {
                    let ray = Ray {
                        o,
                        d: Vec3::new(x, y, z),
                        t_max,
                    };
                    let want = bits(obvhs_ray_scalar(&ray));
                    assert_eq!(bits(Geometry::obvhs_ray(&ray)), want, "{ray:?}");
                    n += 1;
                    some += want.is_some() as u32;
                }
            }
        }
    }
    assert!(n > 10_000 && some > 1000, "{n} rays, {some} traced");
}
