//! The slab applied to one Stokes vector ([`SlabDirection::transmission_stokes`],
//! [`SlabDirection::reflection_stokes`]: the order sum as one linear solve) against its Mueller
//! matrices applied to it, across angles up to grazing, axes, Δn = 0, both sides, the dense medium's
//! total internal reflection, γ from 0 to 1, the extreme wavelengths and wavelengths that transmit
//! nothing.

use super::*;
use crate::stokes::Stokes;

fn down(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, -t.cos())
}

#[test]
fn stokes_forms_are_the_matrices_applied() {
    let axes = [
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.3, -0.2, 0.9),
        DVec3::Z,
    ];
    let inputs = [
        Stokes::new(1.0, 0.0, 0.0, 0.0),
        Stokes::new(1.0, 1.0, 0.0, 0.0),
        Stokes::new(2.0, -0.3, 1.2, 0.5),
        Stokes::new(1.0, 0.0, 0.0, -1.0),
    ];
    let (mut worst, mut n) = (0.0f64, 0);
    for axis in axes {
        for (n_ext, n_o, dn, d) in [
            (1.0, 1.5, 2e-3, 1e-3),
            (1.0, 1.658, -0.172, 2e-5),
            (1.0, 1.5, 0.0, 1e-3),
            (1.8, 1.5, 0.1, 1e-3),
        ] {
            let sl = BirefringentSlab {
                n_ext,
                n_o,
                delta_n: dn,
                d_m: d,
                axis,
            };
            for deg in [0.0, 12.0, 45.0, 70.0, 89.0, 89.999, 90.0] {
                for side in [1.0, -1.0] {
                    let along = sl.direction(down(deg) * side);
                    for lambda in [360e-9, 550e-9, 830e-9, 0.0] {
                        for g in [[1.0, 1.0], [0.3, 0.7], [0.0, 0.0]] {
                            let t = along.transmission_mueller(lambda, g);
                            let r = along.reflection_mueller(lambda, g);
                            for s in inputs {
                                let pairs = [
                                    (along.transmission_stokes(lambda, g, s), t.apply(s)),
                                    (along.reflection_stokes(lambda, g, s), r.apply(s)),
                                ];
                                for (got, want) in pairs {
                                    let err = (got.0 - want.0).abs().max_element() / s.0.x;
                                    assert!(
                                        err <= 1e-14,
                                        "{axis} {n_ext} {dn} {deg}° {side} {lambda} {g:?} {s:?}: \
                                         {got:?} vs {want:?}"
                                    );
                                    worst = worst.max(err);
                                    n += 1;
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    assert_eq!(n, 3 * 4 * 7 * 2 * 4 * 3 * 4 * 2);
    eprintln!("slab Stokes forms vs matrices: {worst:.1e} of S0");
}

/// With the optic axis in the slab's plane the reflected pass is the first one mirrored: the
/// computed pass and [`BulkPass::mirrored`] agree bit for bit, for random in-plane axes and
/// directions from either side (up to grazing), calcite-strong to weak birefringence, and so do
/// their Mueller matrices, by [`mirrored_pass_mueller`], at random retardances and γ.
#[test]
fn in_plane_axis_mirrors_the_first_pass() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(5);
    let bits = |j: &crate::jones::Jones| j.0.map(|r| r.map(|c| (c.re.to_bits(), c.im.to_bits())));
    let mut mirrored = 0;
    for _ in 0..2000 {
        let phi: f64 = rng.random_range(-4.0..4.0);
        let axis = DVec3::new(phi.cos(), phi.sin(), 0.0) * rng.random_range(0.5..2.0);
        let (n_o, dn) = [(1.5, 2e-3), (1.658, -0.172), (1.54, 9e-3)][rng.random_range(0..3)];
        let sl = BirefringentSlab {
            n_ext: 1.0,
            n_o,
            delta_n: dn,
            d_m: 1e-3,
            axis,
        };
        let th: f64 = rng.random_range(0.0..0.9999 * std::f64::consts::FRAC_PI_2);
        let az: f64 = rng.random_range(-3.2..3.2);
        let side = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let d = DVec3::new(th.sin() * az.cos(), th.sin() * az.sin(), -side * th.cos());
        let entry =
            crate::fresnel::Fresnel::new(d.z.abs(), 1.0, num_complex::Complex64::new(n_o, 0.0));
        let kzo = entry.eta_t_cos_t.re;
        let d_r = DVec3::new(d.x, d.y, -d.z);
        let (down, _) = sl.pass(d, &slab_frame(d), kzo, d);
        let (up, phased) = sl.pass(d_r, &slab_frame(d_r), kzo, d);
        let m = down.mirrored();
        assert_eq!(bits(&m.o), bits(&up.o), "{axis} {d}");
        assert_eq!(bits(&m.e), bits(&up.e), "{axis} {d}");
        assert_eq!(
            (m.walk_off, m.opd_m, m.split, m.delta),
            (up.walk_off, up.opd_m, up.split, up.delta)
        );
        assert_eq!(sl.pass(d, &slab_frame(d), kzo, d).1, phased);
        // Its matrix at any retardance and γ is the first pass's with four signs changed.
        if down.e != ZERO_JONES {
            let delta: f64 = rng.random_range(-60.0..60.0);
            let g: f64 = rng.random_range(0.0..1.0);
            let sc = crate::fast_trig::sin_cos(delta);
            let bd = pass_mueller_sc(&down.o, &down.e, sc, down.split, g);
            let bu = pass_mueller_sc(&up.o, &up.e, sc, up.split, g);
            let m = mirrored_pass_mueller(&bd)
                .0
                .to_cols_array()
                .map(f64::to_bits);
            assert_eq!(m, bu.0.to_cols_array().map(f64::to_bits), "{axis} {d}");
            mirrored += 1;
        }
    }
    assert!(mirrored > 1000, "{mirrored}");
}
