//! Oracles that do not call the code under test: the crossed-polariser law of plt-spec §6 with δ
//! and the walk-off from textbook uniaxial optics (the e index n(ψ), Snell by bisection, the ray
//! angle tan θ_S = (n_o/n_e)² tan ψ), the plain sheet from the real Fresnel formulas.

use super::*;
use crate::stokes::Stokes;
use rand::{Rng, SeedableRng};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

fn slab(n_o: f64, dn: f64, d: f64, axis: DVec3) -> BirefringentSlab {
    BirefringentSlab {
        n_ext: 1.0,
        n_o,
        delta_n: dn,
        d_m: d,
        axis,
    }
}

/// Incidence at `deg` from the normal, in the xz plane, travelling down.
fn down(deg: f64) -> DVec3 {
    let t = deg.to_radians();
    DVec3::new(t.sin(), 0.0, -t.cos())
}

/// Textbook real Fresnel power reflectances (R_s, R_p) from n1 onto n2 at cos θ1.
fn fresnel_rs_rp(n1: f64, n2: f64, c1: f64) -> (f64, f64) {
    let s1 = (1.0 - c1 * c1).sqrt();
    let c2 = (1.0 - (n1 * s1 / n2).powi(2)).sqrt();
    let rs = (n1 * c1 - n2 * c2) / (n1 * c1 + n2 * c2);
    let rp = (n2 * c1 - n1 * c2) / (n2 * c1 + n1 * c2);
    (rs * rs, rp * rp)
}

/// I/I0 between crossed ideal polarisers (first at `pol` in the slab frame, analyser at pol + 90°).
fn crossed(m: &Mueller, pol: f64) -> f64 {
    let p1 = Mueller::linear_polariser(pol);
    let p2 = Mueller::linear_polariser(pol + FRAC_PI_2);
    let out = p2.mul(m).mul(&p1).apply(Stokes::S0);
    out.0.x / 0.5
}

#[test]
fn normal_incidence_retardance_is_exactly_2_pi_dn_d_over_lambda() {
    for dn in [1e-6, 0.009, 0.172, -0.172] {
        for d in [1e-6, 1e-3, 1e-2] {
            for lambda in [360e-9, 550e-9, 830e-9] {
                for phi in [0.0f64, 0.3, 1.0, 2.5] {
                    let a = DVec3::new(phi.cos(), phi.sin(), 0.0);
                    let o = slab(1.55, dn, d, a).optics(-DVec3::Z, lambda);
                    let want = TAU * dn * d / lambda;
                    for p in [o.down, o.up] {
                        assert!(
                            (p.delta - want).abs() <= 1e-12 * want.abs(),
                            "Δn {dn} d {d} λ {lambda}: {} vs {want}",
                            p.delta
                        );
                        assert_eq!(p.walk_off, DVec3::ZERO, "no shear at normal incidence");
                        assert_eq!(p.gamma(1e-12, f64::INFINITY), 1.0);
                    }
                }
            }
        }
    }
}

#[test]
fn crossed_polarisers_follow_sin2_2phi_half_one_minus_gamma_cos_delta() {
    // Normal incidence, axis in the plane at φ to the polariser. The faces are a scalar factor here:
    // (1 − R)² for the direct routes, divided out ("Fresnel losses ignored"); with all internal
    // reflections T′ = (1 − R)/(1 + R) and the orders (weight R²) add their own retardances 3δ, 5δ, ….
    let n_o: f64 = 1.544;
    let r = ((n_o - 1.0) / (n_o + 1.0)).powi(2);
    let t_sheet = (1.0 - r) / (1.0 + r);
    for dn in [0.0, 0.009, 0.05, -0.17] {
        for d in [0.0, 1e-5, 3.3e-5, 1e-3] {
            for lambda in [360e-9, 589e-9, 830e-9] {
                let delta = TAU * dn * d / lambda;
                for k in 0..=12 {
                    let phi = k as f64 * FRAC_PI_2 / 12.0;
                    let a = DVec3::new(phi.cos(), phi.sin(), 0.0);
                    let o = slab(n_o, dn, d, a).optics(-DVec3::Z, lambda);
                    let split = dn != 0.0 && d > 0.0;
                    let g_slab = o.down.gamma(1e-9, f64::INFINITY);
                    for g in [g_slab, 0.3, 0.0] {
                        let g_eff = if split { g } else { 1.0 };
                        let want = (2.0 * phi).sin().powi(2) * 0.5 * (1.0 - g_eff * delta.cos());
                        let direct = crossed(&o.direct_mueller(g), 0.0) / (1.0 - r).powi(2);
                        let bulk = crossed(&o.down.mueller(g), 0.0);
                        let full = crossed(&o.transmission_mueller([g, g]), 0.0) / t_sheet;
                        assert!(
                            (direct - want).abs() < 1e-12 && (bulk - want).abs() < 1e-12,
                            "Δn {dn} d {d} λ {lambda} φ {phi} γ {g}: {direct} {bulk} vs {want}"
                        );
                        assert!((full - want).abs() < 2.0 * r * r, "{full} vs {want}");
                    }
                }
            }
        }
    }
}

/// The e wave of a slab whose axis (sin β, 0, cos β) lies in the plane of incidence: (δ, exit-point
/// offset of e minus o along x), from n(ψ), Snell by bisection and tan θ_S = (n_o/n_e)² tan ψ.
fn textbook_e(s: &BirefringentSlab, beta: f64, deg: f64, lambda: f64) -> (f64, f64) {
    let (n_o, n_e) = (s.n_o, s.n_o + s.delta_n);
    let st = s.n_ext * deg.to_radians().sin();
    let theta_o = (st / n_o).asin();
    // Directions v(α) = (sin α, 0, −cos α); the axis line is v(−β).
    let n_of = |psi: f64| 1.0 / ((psi.cos() / n_o).powi(2) + (psi.sin() / n_e).powi(2)).sqrt();
    let g = |th: f64| n_of(th + beta) * th.sin() - st;
    let (mut lo, mut hi) = (0.0f64, 1.5f64);
    assert!(g(lo) <= 0.0 && g(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let th_e = 0.5 * (lo + hi);
    let psi = th_e + beta;
    let k0 = TAU / lambda;
    let delta = k0 * s.d_m * (n_of(psi) * th_e.cos() - n_o * theta_o.cos());
    let ray = -beta + (n_o * n_o * psi.sin()).atan2(n_e * n_e * psi.cos());
    (delta, s.d_m * (ray.tan() - theta_o.tan()))
}

#[test]
fn oblique_incidence_with_a_tilted_axis_walks_off_and_loses_coherence() {
    let lambda = 589e-9;
    for (n_o, dn, d) in [(1.658, -0.172, 1e-4), (1.544, 0.009, 2e-3)] {
        for beta_deg in [25.0f64, 40.0, 70.0] {
            for deg in [0.0f64, 30.0, 60.0] {
                let beta = beta_deg.to_radians();
                let s = slab(n_o, dn, d, DVec3::new(beta.sin(), 0.0, beta.cos()));
                let o = s.optics(down(deg), lambda);
                // The reflected pass sees the axis mirrored in the slab plane: β → −β.
                for (p, b) in [(o.down, beta), (o.up, -beta)] {
                    let (delta, dx) = textbook_e(&s, b, deg, lambda);
                    assert!(
                        (p.delta - delta).abs() < 1e-9 * delta.abs().max(1.0),
                        "{n_o} β {b} ϑ {deg}: δ {} vs {delta}",
                        p.delta
                    );
                    // The exit points are dx apart along x; across the beam that is dx cos ϑ.
                    let shear = dx.abs() * deg.to_radians().cos();
                    assert!(
                        (p.walk_off.length() - shear).abs() < 1e-9 * shear,
                        "walk-off {} vs {shear}",
                        p.walk_off.length()
                    );
                    assert!(p.walk_off.y.abs() < 1e-15 && shear > 1e-7);
                    // The o polarisation is ⊥ the plane holding k_o and â: s (or p at normal
                    // incidence, where the frame's x̂ is the local x̂): polarisers at 45°.
                    assert!((2.0 * p.o_angle()).sin().abs() < 1e-12, "{}", p.o_angle());
                    for (sigma, g) in [
                        (1e-3 * shear, 0.0),
                        (shear, (-0.5f64).exp()),
                        (1e4 * shear, 1.0),
                    ] {
                        let got_g = p.gamma(sigma, f64::INFINITY);
                        assert!((got_g - g).abs() < 1e-8, "γ {got_g} vs {g}");
                        let got = crossed(&p.mueller(got_g), FRAC_PI_4);
                        let want = 0.5 * (1.0 - g * delta.cos());
                        assert!((got - want).abs() < 1e-8, "σ {sigma}: {got} vs {want}");
                    }
                }
            }
        }
    }
}

#[test]
fn longitudinal_coherence_weighs_the_path_difference() {
    let t = slab(1.544, 0.009, 1e-3, DVec3::X)
        .optics(-DVec3::Z, 550e-9)
        .down;
    assert!((t.opd_m - 9e-6).abs() < 1e-15);
    let g = t.gamma(f64::INFINITY, 9e-6);
    assert!((g - (-0.5f64).exp()).abs() < 1e-12);
}

#[test]
fn bulk_at_normal_incidence_is_a_linear_retarder_with_the_fast_axis_ordinary() {
    for (dn, phi) in [(0.01, 0.4), (0.2, -1.1), (0.05, 2.0)] {
        let a = DVec3::new(f64::cos(phi), f64::sin(phi), 0.0);
        let t = slab(1.5, dn, 7e-6, a).optics(-DVec3::Z, 500e-9).down;
        let want = Mueller::retarder(t.o_angle(), TAU * dn * 7e-6 / 500e-9);
        let got = t.mueller(1.0);
        for i in 0..4 {
            for j in 0..4 {
                assert!((got.m(i, j) - want.m(i, j)).abs() < 1e-12, "{i}{j}");
            }
        }
        // The o polarisation is ⊥ the axis: in the slab frame (x̂, −ŷ) the axis is at −φ.
        let off = (t.o_angle() + phi - FRAC_PI_2).rem_euclid(std::f64::consts::PI);
        assert!(off.min(std::f64::consts::PI - off) < 1e-12, "{off}");
    }
}

/// The plain sheet's s/p transmission: T′ = (1 − R)/(1 + R) per component, m22 = T_s T_p/(1 − R_s R_p).
fn plain_sheet(n_o: f64, c1: f64) -> Mueller {
    let (rs, rp) = fresnel_rs_rp(1.0, n_o, c1);
    let (ts, tp) = ((1.0 - rs) / (1.0 + rs), (1.0 - rp) / (1.0 + rp));
    let x = (1.0 - rs) * (1.0 - rp) / (1.0 - rs * rp);
    Mueller::from_rows([
        [0.5 * (ts + tp), 0.5 * (ts - tp), 0.0, 0.0],
        [0.5 * (ts - tp), 0.5 * (ts + tp), 0.0, 0.0],
        [0.0, 0.0, x, 0.0],
        [0.0, 0.0, 0.0, x],
    ])
}

/// The plain sheet's s/p reflection: R′ = 2R/(1 + R), f_s f_p* → r_s r_p (1 + T_s T_p/(1 − R_s R_p)).
fn plain_sheet_reflection(n_o: f64, c1: f64) -> Mueller {
    let s1 = (1.0 - c1 * c1).sqrt();
    let c2 = (1.0 - (s1 / n_o).powi(2)).sqrt();
    let rs = (c1 - n_o * c2) / (c1 + n_o * c2);
    let rp = (n_o * c1 - c2) / (n_o * c1 + c2);
    let (ps, pp) = (rs * rs, rp * rp);
    let sum = |r: f64| 2.0 * r / (1.0 + r);
    let x = rs * rp * (1.0 + (1.0 - ps) * (1.0 - pp) / (1.0 - ps * pp));
    let (a, b) = (0.5 * (sum(ps) + sum(pp)), 0.5 * (sum(ps) - sum(pp)));
    Mueller::from_rows([
        [a, b, 0.0, 0.0],
        [b, a, 0.0, 0.0],
        [0.0, 0.0, x, 0.0],
        [0.0, 0.0, 0.0, x],
    ])
}

fn assert_close(got: &Mueller, want: &Mueller, tol: f64, what: &str) {
    for i in 0..4 {
        for j in 0..4 {
            assert!(
                (got.m(i, j) - want.m(i, j)).abs() < tol,
                "{what} m{i}{j}: {} vs {}",
                got.m(i, j),
                want.m(i, j)
            );
        }
    }
}

#[test]
fn zero_birefringence_or_zero_thickness_is_the_plain_sheet() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(12);
    for _ in 0..200 {
        let axis = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let deg: f64 = rng.random_range(0.0..89.0);
        let az = rng.random_range(0.0..TAU);
        let (dn, d) = if rng.random_bool(0.5) {
            (0.0, 1e-3)
        } else {
            (0.1, 0.0)
        };
        let s = slab(1.6, dn, d, axis);
        let t = deg.to_radians();
        let dir = DVec3::new(t.sin() * az.cos(), t.sin() * az.sin(), -t.cos());
        let o = s.optics(dir, 500e-9);
        let (tw, rw) = (
            plain_sheet(1.6, t.cos()),
            plain_sheet_reflection(1.6, t.cos()),
        );
        for g in [0.0, 0.4, 1.0] {
            let what = format!("Δn {dn} d {d} {deg}° γ {g}");
            assert_close(&o.transmission_mueller([g, g]), &tw, 1e-12, &what);
            assert_close(&o.reflection_mueller([g, g]), &rw, 1e-12, &what);
        }
    }
}

#[test]
fn mueller_matrices_are_physical_and_conserve_energy() {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(7);
    for _ in 0..2000 {
        let axis = DVec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        // n_e ≥ 1.2 ≥ n_ext: the e wave always propagates, so the slab is lossless.
        let s = BirefringentSlab {
            n_ext: rng.random_range(1.0..1.2),
            n_o: rng.random_range(1.5..2.5),
            delta_n: rng.random_range(-0.3..0.3),
            d_m: rng.random_range(0.0..1e-3),
            axis,
        };
        let (th, az): (f64, f64) = (rng.random_range(0.0..1.55), rng.random_range(0.0..TAU));
        let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
        let dir = DVec3::new(th.sin() * az.cos(), th.sin() * az.sin(), sign * th.cos());
        let o = s.optics(dir, rng.random_range(360e-9..830e-9));
        let g = [rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)];
        let (m, r) = (o.transmission_mueller(g), o.reflection_mueller(g));
        // Lossless: the first row of M_T + M_R is (1, 0, 0, 0) (intensity out = in, any input).
        for j in 0..4 {
            let want = if j == 0 { 1.0 } else { 0.0 };
            assert!(
                (m.m(0, j) + r.m(0, j) - want).abs() < 1e-9,
                "{s:?} {dir} m0{j}: {} + {}",
                m.m(0, j),
                r.m(0, j)
            );
        }
        for _ in 0..4 {
            let (z, a, p) = (
                rng.random_range(-1.0..1.0f64),
                rng.random_range(0.0..TAU),
                rng.random_range(0.0..1.0),
            );
            let q = (1.0 - z * z).sqrt();
            let inp = Stokes::new(1.0, p * q * a.cos(), p * q * a.sin(), p * z);
            for (out, what) in [
                (m.apply(inp), "T"),
                (r.apply(inp), "R"),
                (o.direct_mueller(g[0]).apply(inp), "direct"),
            ] {
                assert!(out.is_physical(1e-9), "{what} {s:?} {dir}: {out:?}");
            }
        }
    }
}

#[test]
fn finite_at_the_extremes() {
    let axes = [
        DVec3::X,
        DVec3::Z,
        DVec3::new(1.0, 1.0, 1.0),
        DVec3::new(1.0, 0.0, 1e-12),
        DVec3::ZERO,
    ];
    for n_ext in [1.0, 1.8] {
        for dn in [0.0, 1e-12, 0.2, -0.3] {
            for d in [0.0, 1e-12, 1e-3, 1e-2] {
                for axis in axes {
                    for cos in [0.0, 1e-9, 0.3, 1.0] {
                        for lambda in [360e-9, 830e-9] {
                            let s = BirefringentSlab {
                                n_ext,
                                n_o: 1.5,
                                delta_n: dn,
                                d_m: d,
                                axis,
                            };
                            let sin = (1.0f64 - cos * cos).sqrt();
                            let o = s.optics(DVec3::new(sin, 0.0, -cos), lambda);
                            for sigma in [0.0, 1e-9, f64::INFINITY] {
                                let g = [o.down.gamma(sigma, sigma), o.up.gamma(sigma, sigma)];
                                let m = o.transmission_mueller(g);
                                let r = o.reflection_mueller(g);
                                assert!(
                                    m.0.is_finite()
                                        && r.0.is_finite()
                                        && g.iter().all(|g| (0.0..=1.0).contains(g)),
                                    "{s:?} cos {cos} λ {lambda} σ {sigma}: {m:?} {r:?}"
                                );
                                assert!(m.m(0, 0) <= 1.0 + 1e-12 && r.m(0, 0) <= 1.0 + 1e-12);
                            }
                        }
                    }
                }
            }
        }
    }
    // Grazing light passes nothing; total internal reflection at the entrance reflects everything.
    let s = slab(1.5, 0.1, 1e-3, DVec3::X);
    assert_eq!(
        s.optics(DVec3::X, 500e-9)
            .transmission_mueller([1.0; 2])
            .m(0, 0),
        0.0
    );
    let dense = BirefringentSlab { n_ext: 1.8, ..s };
    let tir = dense.optics(down(70.0), 500e-9);
    assert_eq!(tir.transmission_mueller([1.0; 2]).m(0, 0), 0.0);
    assert!((tir.reflection_mueller([1.0; 2]).m(0, 0) - 1.0).abs() < 1e-12);
}

/// The two-product form of [`two_route_mueller`] against the rule written out: four sandwiches
/// J C K† per basis coherency, for random complex A, B and γ from 0 to 1.
#[test]
fn two_route_mueller_matches_the_four_sandwiches() {
    use crate::stokes::Coherency;
    let reference = |a: &Jones, b: &Jones, g: f64| {
        let sandwich = |j: &Jones, c: &Coherency, k: &Jones| j.mul(&Jones(c.0)).mul(&k.adjoint()).0;
        let cols: [DVec4; 4] = std::array::from_fn(|j| {
            let mut e = [0.0; 4];
            e[j] = 1.0;
            let c = Coherency::from_stokes(Stokes(DVec4::from_array(e)));
            let (aa, bb, ab, ba) = (
                sandwich(a, &c, a),
                sandwich(b, &c, b),
                sandwich(a, &c, b),
                sandwich(b, &c, a),
            );
            let m = std::array::from_fn(|i| {
                std::array::from_fn(|k| aa[i][k] + bb[i][k] + (ab[i][k] + ba[i][k]) * g)
            });
            Coherency(m).to_stokes().0
        });
        Mueller(DMat4::from_cols(cols[0], cols[1], cols[2], cols[3]))
    };
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let mut c = || C::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    for trial in 0..200 {
        let a = Jones([[c(), c()], [c(), c()]]);
        let b = Jones([[c(), c()], [c(), c()]]);
        let g = [0.0, 1.0, 0.37, 1e-9][trial % 4];
        let (got, want) = (two_route_mueller(&a, &b, g), reference(&a, &b, g));
        let scale = want
            .0
            .to_cols_array()
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        for (x, y) in got.0.to_cols_array().iter().zip(want.0.to_cols_array()) {
            assert!((x - y).abs() <= 1e-14 * scale, "{got:?} vs {want:?}");
        }
    }
    // The rule's special cases: γ = 1 is the Mueller matrix of A + B, B = 0 that of A.
    let a = Jones([[c(), c()], [c(), c()]]);
    let b = Jones([[c(), c()], [c(), c()]]);
    let sum = Jones(std::array::from_fn(|i| {
        std::array::from_fn(|k| a.0[i][k] + b.0[i][k])
    }));
    let (x, y) = (two_route_mueller(&a, &b, 1.0), sum.to_mueller());
    assert!((x.0 - y.0).to_cols_array().iter().all(|d| d.abs() < 1e-13));
    let zero = Jones([[C::new(0.0, 0.0); 2]; 2]);
    let (x, y) = (two_route_mueller(&a, &zero, 0.5), a.to_mueller());
    assert!((x.0 - y.0).to_cols_array().iter().all(|d| d.abs() < 1e-14));
}

/// The direction's transmission and reflection matrices at a wavelength (faces' Mueller matrices
/// once per direction, no copy of the optics) are `direction(d).at(λ)`'s, bit for bit, across
/// angles, axes (in the plane, tilted, along the normal), Δn = 0, both sides, γ from 0 to 1 and
/// wavelengths that transmit nothing; the passes' walk-offs, path differences and splits (what γ
/// reads) are every positive wavelength's.
#[test]
fn direction_matrices_are_the_optics_at_the_wavelength() {
    let axes = [
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(0.3, -0.2, 0.9),
        DVec3::Z,
    ];
    let bits = |m: &Mueller| m.0.to_cols_array().map(f64::to_bits);
    let mut n = 0;
    for axis in axes {
        for (n_o, dn, d) in [(1.5, 2e-3, 1e-3), (1.658, -0.172, 2e-5), (1.5, 0.0, 1e-3)] {
            let sl = slab(n_o, dn, d, axis);
            for deg in [0.0, 12.0, 45.0, 70.0, 89.0] {
                for side in [1.0, -1.0] {
                    let dir = down(deg) * side;
                    let along = sl.direction(dir);
                    for lambda in [380e-9, 550e-9, 829e-9, 0.0, -1.0] {
                        for g in [[1.0, 1.0], [0.3, 0.7], [0.0, 0.0]] {
                            let o = along.at(lambda);
                            assert_eq!(
                                bits(&along.transmission_mueller(lambda, g)),
                                bits(&o.transmission_mueller(g)),
                                "T {axis} {dn} {deg}° {side} {lambda} {g:?}"
                            );
                            assert_eq!(
                                bits(&along.reflection_mueller(lambda, g)),
                                bits(&o.reflection_mueller(g)),
                                "R {axis} {dn} {deg}° {side} {lambda} {g:?}"
                            );
                            let (pd, pu) = along.passes();
                            if !(lambda > 0.0) {
                                // No light: at() drops the passes (γ is then irrelevant).
                                n += 1;
                                continue;
                            }
                            assert_eq!(
                                (pd.walk_off, pd.opd_m, pd.split),
                                (o.down.walk_off, o.down.opd_m, o.down.split)
                            );
                            assert_eq!(
                                (pu.walk_off, pu.opd_m, pu.split),
                                (o.up.walk_off, o.up.opd_m, o.up.split)
                            );
                            assert_eq!(
                                (*along.frame(), *along.frame_reflected()),
                                (o.frame, o.frame_reflected)
                            );
                            n += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(n, 3 * 3 * 5 * 2 * 5 * 3);
}

/// The passes' closed-form retarder is the general two-route rule (its 32 complex products) to
/// rounding: entries ≤ 1 in modulus, a few operations each, so within 1e−15 absolute (observed
/// ≤ 4.5e−16), for random axes, retardances over many turns, γ in [0, 1] (and NaN, out of range),
/// split or not.
#[test]
fn pass_matrix_is_the_two_route_rule() {
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let th: f64 = rng.random_range(-4.0..4.0);
        let u = [th.cos(), th.sin()];
        let v = [-u[1], u[0]];
        let delta: f64 = rng.random_range(-200.0..200.0);
        let split = rng.random_bool(0.8);
        let gamma = match rng.random_range(0..10) {
            0 => f64::NAN,
            1 => 1.7,
            2 => -0.3,
            _ => rng.random_range(0.0..=1.0),
        };
        let (o, e) = (
            super::projector(u),
            super::projector(v).scale(C::from_polar(1.0, delta)),
        );
        let closed = super::pass_mueller(&o, &e, delta, split, gamma);
        let general = two_route_mueller(&o, &e, if split { gamma } else { 1.0 });
        for (a, b) in closed
            .0
            .to_cols_array()
            .iter()
            .zip(general.0.to_cols_array())
        {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst <= 1e-15, "{worst:e}");
    eprintln!("closed-form pass vs two-route rule: {worst:.1e}");
}
