use super::*;
use crate::fresnel::{sp_mueller, Fresnel};

fn scarab() -> ThinFilm {
    ThinFilm {
        n0: 1.0,
        n_f: 1.5,
        d_m: 3e-6,
        eta_s: C::new(0.2, 3.0),
    }
}

/// Airy's closed form (r01 + r12 e^(iδ))/(1 + r01 r12 e^(iδ)) with textbook Fresnel amplitudes
/// written out here (not the crate's), s or p.
fn airy(f: &ThinFilm, cos0: f64, lambda: f64, p: bool) -> f64 {
    let n0 = C::new(f.n0, 0.0);
    let nf = C::new(f.n_f, 0.0);
    let sin0 = (1.0 - cos0 * cos0).sqrt();
    let cf = (C::new(1.0, 0.0) - (n0 * sin0 / nf).powi(2)).sqrt();
    let mut cs = (C::new(1.0, 0.0) - (n0 * sin0 / f.eta_s).powi(2)).sqrt();
    if (f.eta_s * cs).im < 0.0 {
        cs = -cs;
    }
    let r = |a: C, ca: C, b: C, cb: C| {
        if p {
            (b * ca - a * cb) / (b * ca + a * cb)
        } else {
            (a * ca - b * cb) / (a * ca + b * cb)
        }
    };
    let r01 = r(n0, C::new(cos0, 0.0), nf, cf);
    let r12 = r(nf, cf, f.eta_s, cs);
    let e = C::from_polar(1.0, 2.0 * TAU / lambda * f.n_f * f.d_m * cf.re);
    ((r01 + r12 * e) / (C::new(1.0, 0.0) + r01 * r12 * e)).norm_sqr()
}

#[test]
fn coherent_limit_is_airy_with_the_spec_figures() {
    let f = scarab();
    for (lambda, want) in [(550e-9, 0.853), (650e-9, 0.932)] {
        let (rs, rp) = f
            .reflection(1.0, lambda, f64::INFINITY, f64::INFINITY)
            .powers();
        let r = 0.5 * (rs + rp);
        assert!((r - want).abs() < 5e-4, "{lambda}: {r} vs {want}");
    }
    for cos0 in [1.0, 45f64.to_radians().cos(), 0.2, 0.0] {
        for lambda in [360e-9, 550e-9, 650e-9, 830e-9] {
            let (rs, rp) = f
                .reflection(cos0, lambda, f64::INFINITY, f64::INFINITY)
                .powers();
            let (ws, wp) = (airy(&f, cos0, lambda, false), airy(&f, cos0, lambda, true));
            assert!(
                (rs - ws).abs() < 1e-6 && (rp - wp).abs() < 1e-6,
                "cos {cos0} {lambda}: ({rs}, {rp}) vs ({ws}, {wp})"
            );
        }
    }
}

#[test]
fn incoherent_limit_is_the_multiple_reflection_sum() {
    // σ → 0: the intensities of all beams add: R = R01 + T01² R12 /(1 − R10 R12) at normal incidence.
    let f = scarab();
    for lambda in [550e-9, 650e-9] {
        let fr = f.reflection(1.0, lambda, 1e-12, 1e-12);
        let (rs, rp) = fr.powers();
        let r01 = ((1.0 - 1.5) / 2.5f64).powi(2);
        let eta = f.eta_s;
        let r12 = ((C::new(1.5, 0.0) - eta) / (C::new(1.5, 0.0) + eta)).norm_sqr();
        let want = r01 + (1.0 - r01).powi(2) * r12 / (1.0 - r01 * r12);
        assert!((0.5 * (rs + rp) - want).abs() < 1e-9, "{rs} {rp} vs {want}");
        assert!((want - 0.90).abs() < 5e-3, "the spec's 0.90: {want}");
    }
}

#[test]
fn normal_incidence_does_not_depend_on_the_transverse_coherence() {
    let f = scarab();
    let coherent = f
        .reflection(1.0, 550e-9, f64::INFINITY, f64::INFINITY)
        .powers();
    for sigma in [1e-9, 1e-7, 1e-5] {
        let r = f.reflection(1.0, 550e-9, sigma, f64::INFINITY).powers();
        assert!((r.0 - coherent.0).abs() < 1e-12 && (r.1 - coherent.1).abs() < 1e-12);
    }
    // …but oblique light loses the fringes as σ⊥ falls, toward the incoherent sum.
    let c45 = 45f64.to_radians().cos();
    let inc = f.reflection(c45, 550e-9, 1e-12, f64::INFINITY).powers();
    let coh = f
        .reflection(c45, 550e-9, f64::INFINITY, f64::INFINITY)
        .powers();
    let mid = f.reflection(c45, 550e-9, 3e-6, f64::INFINITY).powers();
    let (a, b, c) = (inc.0 + inc.1, coh.0 + coh.1, mid.0 + mid.1);
    assert!((c - a).abs() < (b - a).abs(), "{a} {c} {b}");
}

#[test]
fn mueller_is_the_sp_form_and_physical() {
    let f = scarab();
    // Fully coherent: the Mueller of the Airy Jones matrix.
    let fr = f.reflection(0.6, 500e-9, f64::INFINITY, f64::INFINITY);
    let sum = |c: usize| {
        let mut out = [C::new(0.0, 0.0); MAX_BEAMS];
        let n = fr.amplitudes(c, &mut out);
        out[..n].iter().sum::<C>()
    };
    let want = sp_mueller(sum(0), sum(1));
    let got = fr.mueller();
    for i in 0..4 {
        for j in 0..4 {
            assert!((got.m(i, j) - want.m(i, j)).abs() < 1e-9, "{i}{j}");
        }
    }
    // Partially coherent: a passive, physical Mueller matrix (output DoP ≤ 1 for pure inputs).
    for sigma in [1e-8, 1e-6, 1e-5] {
        let m = f.reflection(0.5, 600e-9, sigma, 1e-4).mueller();
        for st in [
            [1.0, 1.0, 0.0, 0.0],
            [1.0, 0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0, 1.0],
        ] {
            let o = m.apply(crate::stokes::Stokes::new(st[0], st[1], st[2], st[3]));
            assert!(
                o.is_physical(1e-9) && o.0.x <= 1.0 + 1e-12,
                "{sigma}: {o:?}"
            );
        }
    }
}

#[test]
fn finite_at_the_extremes() {
    for d in [0.0, 1e-12, 3e-6, 1e-3] {
        for cos0 in [0.0, 1e-9, 1.0] {
            for lambda in [360e-9, 830e-9] {
                for eta_s in [C::new(0.2, 3.0), C::new(1.5, 0.0), C::new(1.0, 1e9)] {
                    let f = ThinFilm {
                        n0: 1.0,
                        n_f: 1.33,
                        d_m: d,
                        eta_s,
                    };
                    for sigma in [0.0, 1e-9, f64::INFINITY] {
                        let (rs, rp) = f.reflection(cos0, lambda, sigma, sigma).powers();
                        assert!(
                            rs.is_finite()
                                && rp.is_finite()
                                && rs <= 1.0 + 1e-8
                                && rp <= 1.0 + 1e-8,
                            "d {d} cos {cos0} {lambda} {eta_s} σ {sigma}: {rs} {rp}"
                        );
                    }
                }
            }
        }
    }
    // d → 0: the bare substrate.
    let f = ThinFilm {
        n0: 1.0,
        n_f: 1.5,
        d_m: 0.0,
        eta_s: C::new(0.2, 3.0),
    };
    let (rs, _) = f
        .reflection(1.0, 550e-9, f64::INFINITY, f64::INFINITY)
        .powers();
    let bare = Fresnel::new(1.0, 1.0, C::new(0.2, 3.0)).reflectance().0;
    assert!((rs - bare).abs() < 1e-9, "{rs} vs {bare}");
}

fn glass_film(n_f: f64, d_m: f64) -> ThinFilm {
    ThinFilm {
        n0: 1.0,
        n_f,
        d_m,
        eta_s: C::new(1.5, 0.0),
    }
}

#[test]
fn lossless_films_conserve_energy_in_s_and_p_at_every_coherence() {
    for f in [glass_film(1.33, 450e-9), glass_film(2.2, 3e-6)] {
        for cos0 in [1.0, 0.8, 0.4, 0.05] {
            for lambda in [360e-9, 550e-9, 830e-9] {
                for sigma in [f64::INFINITY, 2e-6, 1e-9] {
                    let (rs, rp) = f.reflection(cos0, lambda, sigma, sigma).powers();
                    let (ts, tp) = f.transmission(cos0, lambda, sigma, sigma).powers();
                    assert!(
                        (rs + ts - 1.0).abs() < 1e-9 && (rp + tp - 1.0).abs() < 1e-9,
                        "n_f {} cos {cos0} λ {lambda} σ {sigma}: R ({rs}, {rp}) T ({ts}, {tp})",
                        f.n_f
                    );
                }
            }
        }
    }
}

/// Airy's transmission t = t01 t12 e^(iδ/2)/(1 + r01 r12 e^(iδ)) with textbook real-angle Fresnel
/// coefficients written out here, T = (n_s cos ϑ_s)/(n0 cos ϑ0)|t|².
fn airy_transmittance(f: &ThinFilm, cos0: f64, lambda: f64, p: bool) -> f64 {
    let (n0, nf, ns) = (f.n0, f.n_f, f.eta_s.re);
    let sin0 = (1.0 - cos0 * cos0).sqrt();
    let cf = (1.0 - (n0 * sin0 / nf).powi(2)).sqrt();
    let cs = (1.0 - (n0 * sin0 / ns).powi(2)).sqrt();
    let coeff = |a: f64, ca: f64, b: f64, cb: f64| -> (f64, f64) {
        if p {
            (
                (b * ca - a * cb) / (b * ca + a * cb),
                2.0 * a * ca / (b * ca + a * cb),
            )
        } else {
            (
                (a * ca - b * cb) / (a * ca + b * cb),
                2.0 * a * ca / (a * ca + b * cb),
            )
        }
    };
    let (r01, t01) = coeff(n0, cos0, nf, cf);
    let (r12, t12) = coeff(nf, cf, ns, cs);
    let delta = 2.0 * TAU / lambda * nf * f.d_m * cf;
    let t = C::new(t01 * t12, 0.0) * C::from_polar(1.0, 0.5 * delta)
        / (C::new(1.0, 0.0) + r01 * r12 * C::from_polar(1.0, delta));
    ns * cs / (n0 * cos0) * t.norm_sqr()
}

#[test]
fn coherent_transmission_is_airy_and_a_quarter_wave_coat_reflects_nothing() {
    let f = glass_film(1.33, 800e-9);
    for cos0 in [1.0, 0.7, 0.3] {
        for lambda in [400e-9, 550e-9, 700e-9] {
            let (ts, tp) = f
                .transmission(cos0, lambda, f64::INFINITY, f64::INFINITY)
                .powers();
            let (ws, wp) = (
                airy_transmittance(&f, cos0, lambda, false),
                airy_transmittance(&f, cos0, lambda, true),
            );
            assert!(
                (ts - ws).abs() < 1e-9 && (tp - wp).abs() < 1e-9,
                "cos {cos0} λ {lambda}: ({ts}, {tp}) vs ({ws}, {wp})"
            );
        }
    }
    // n_f = √n_s, d = λ/(4 n_f): the classic anti-reflection coating, R = 0 at normal incidence
    // (and R > 0 off its design wavelength).
    let n_f = 1.5f64.sqrt();
    let lambda = 550e-9;
    let coat = glass_film(n_f, lambda / (4.0 * n_f));
    let r = coat
        .reflection(1.0, lambda, f64::INFINITY, f64::INFINITY)
        .unpolarised();
    let off = coat
        .reflection(1.0, 400e-9, f64::INFINITY, f64::INFINITY)
        .unpolarised();
    assert!(r < 1e-12 && off > 1e-3, "{r} {off}");
}

#[test]
fn incoherent_transmission_is_the_multiple_reflection_sum() {
    // T = T01 T12/(1 − R10 R12) at normal incidence.
    let f = glass_film(2.2, 3e-6);
    let t = f.transmission(1.0, 600e-9, 1e-12, 1e-12).unpolarised();
    let r = |a: f64, b: f64| ((a - b) / (a + b)).powi(2);
    let (r01, r12) = (r(1.0, 2.2), r(2.2, 1.5));
    let want = (1.0 - r01) * (1.0 - r12) / (1.0 - r01 * r12);
    assert!((t - want).abs() < 1e-9, "{t} vs {want}");
}

#[test]
fn an_air_gap_between_glass_frustrates_total_internal_reflection() {
    // Glass | air gap of width d | glass at 60° (beyond the 41.8° critical angle): the wave in the
    // gap is evanescent. d = 0 is no gap (everything passes); the transmittance falls monotonically
    // with d and vanishes for d ≫ λ, with R + T = 1 throughout (a lossless system).
    let cos0 = 60f64.to_radians().cos();
    let lambda = 550e-9;
    let mut last = f64::INFINITY;
    for d in [0.0, 10e-9, 50e-9, 100e-9, 200e-9, 400e-9, 1.1e-6] {
        let gap = ThinFilm {
            n0: 1.5,
            n_f: 1.0,
            d_m: d,
            eta_s: C::new(1.5, 0.0),
        };
        for sigma in [f64::INFINITY, 1e-9] {
            let (ts, tp) = gap.transmission(cos0, lambda, sigma, sigma).powers();
            let (rs, rp) = gap.reflection(cos0, lambda, sigma, sigma).powers();
            assert!(
                (rs + ts - 1.0).abs() < 1e-9 && (rp + tp - 1.0).abs() < 1e-9,
                "d {d}: R ({rs}, {rp}) T ({ts}, {tp})"
            );
        }
        let t = gap
            .transmission(cos0, lambda, f64::INFINITY, f64::INFINITY)
            .unpolarised();
        if d == 0.0 {
            assert!((t - 1.0).abs() < 1e-12, "{t}");
        }
        assert!(t < last, "d {d}: {t} after {last}");
        last = t;
    }
    assert!(last < 1e-6, "{last}");
    // A thick gap is plain TIR at the first face: R = 1 for both polarisations.
    let thick = ThinFilm {
        n0: 1.5,
        n_f: 1.0,
        d_m: 1e-3,
        eta_s: C::new(1.5, 0.0),
    };
    let (rs, rp) = thick
        .reflection(cos0, lambda, f64::INFINITY, f64::INFINITY)
        .powers();
    assert!((rs - 1.0).abs() < 1e-12 && (rp - 1.0).abs() < 1e-12);
}

#[test]
fn transmission_is_finite_at_the_extremes() {
    for d in [0.0, 1e-12, 3e-6, 1e-3] {
        for cos0 in [0.0, 1e-9, 1.0] {
            for lambda in [360e-9, 830e-9] {
                for (n0, eta_s) in [(1.0, 1.5), (1.5, 1.0), (1.33, 1.33)] {
                    let f = ThinFilm {
                        n0,
                        n_f: 1.2,
                        d_m: d,
                        eta_s: C::new(eta_s, 0.0),
                    };
                    for sigma in [0.0, 1e-9, f64::INFINITY] {
                        let t = f.transmission(cos0, lambda, sigma, sigma);
                        let (ts, tp) = t.powers();
                        let m = t.mueller();
                        assert!(
                            ts.is_finite() && tp.is_finite() && ts <= 1.0 && tp <= 1.0,
                            "d {d} cos {cos0} {lambda} {n0}/{eta_s} σ {sigma}: {ts} {tp}"
                        );
                        assert!((0..4).all(|i| (0..4).all(|j| m.m(i, j).is_finite())));
                    }
                }
            }
        }
    }
}

#[test]
fn the_closed_form_sums_equal_the_explicit_double_sum_over_beams() {
    // Σ_{m,n} γ(m − n) a_m a_n* written out over the listed beams, for partial coherence.
    for f in [scarab(), glass_film(2.2, 3e-6)] {
        for sigma in [3e-7, 2e-6, 1e-5] {
            let fr = f.reflection(0.6, 500e-9, sigma, 1e-3);
            assert!(fr.g > 0.0 && fr.g < 1.0, "{}", fr.g);
            let (mut s, mut p) = ([C::new(0.0, 0.0); MAX_BEAMS], [C::new(0.0, 0.0); MAX_BEAMS]);
            let (ns, np) = (fr.amplitudes(0, &mut s), fr.amplitudes(1, &mut p));
            let double = |x: &[C], y: &[C]| {
                let mut sum = C::new(0.0, 0.0);
                for (m, xm) in x.iter().enumerate() {
                    for (n, yn) in y.iter().enumerate() {
                        let d = m.abs_diff(n) as i32;
                        sum += xm * yn.conj() * fr.g.powi(d * d);
                    }
                }
                sum
            };
            let (rs, rp) = fr.powers();
            let (ws, wp) = (double(&s[..ns], &s[..ns]).re, double(&p[..np], &p[..np]).re);
            let m = fr.mueller();
            let sp = double(&s[..ns], &p[..np]);
            assert!(
                (rs - ws).abs() < 1e-10 && (rp - wp).abs() < 1e-10,
                "σ {sigma}: ({rs}, {rp}) vs ({ws}, {wp})"
            );
            assert!(
                (m.m(2, 2) - sp.re).abs() < 1e-10 && (m.m(2, 3) - sp.im).abs() < 1e-10,
                "σ {sigma}: {m:?} vs {sp}"
            );
        }
    }
}

/// Σ over the lags of the moduli of [`FilmSeries::cross`]'s terms for the pair (`cx`, `cy`): the scale
/// of the rounding of any order of summing them.
fn cross_moduli(fr: &FilmSeries, cx: usize, cy: usize) -> f64 {
    let (x0, x1, rx) = (fr.a0[cx].norm(), fr.a1[cx].norm(), fr.ratio[cx].norm());
    let (y0, y1, ry) = (fr.a0[cy].norm(), fr.a1[cy].norm(), fr.ratio[cy].norm());
    let den = (C::new(1.0, 0.0) - fr.ratio[cx] * fr.ratio[cy].conj()).norm();
    let p = if den > 0.0 { x1 * y1 / den } else { 0.0 };
    let mut sum = x0 * y0 + p;
    for lag in 1..100_000 {
        let g = fr.g.powi(lag * lag);
        let (px, py) = (rx.powi(lag - 1), ry.powi(lag - 1));
        sum += g * (x1 * px * y0 + x0 * y1 * py + p * (px * rx + py * ry));
        if !(g > 1e-300) || (px < 1e-18 && py < 1e-18) {
            break;
        }
    }
    sum
}

/// The three pairs from the two lag series are the pair-by-pair series re-associated: within 1e−14
/// of them relative to the sum of their terms' moduli (a few ε per term, and the running products
/// of γ lose ≤ 2ε a lag over the ≲ 100 lags that matter here), from incoherent to coherent light,
/// at normal to grazing incidence, in reflection and transmission, on a conductor and a dielectric
/// substrate (the pairs then stop at different lags); bit for bit where nothing is re-associated
/// (γ(1) = 0: beam 0 and the pairs P only).
#[test]
fn the_two_lag_series_give_the_pairwise_sums() {
    let mut worst = 0.0f64;
    for f in [scarab(), glass_film(2.2, 3e-6), glass_film(1.38, 1e-7)] {
        for cos0 in [1.0, 0.8, 0.3, 0.02] {
            for sigma in [0.0, 3e-7, 2e-6, 1e-5, 1e-3, f64::INFINITY] {
                for fr in [
                    f.reflection(cos0, 500e-9, sigma, 3e-6),
                    f.transmission(cos0, 610e-9, sigma, 3e-6),
                    f.reflection(cos0, 400e-9, sigma, 1e-3),
                    f.reflection(cos0, 700e-9, sigma, 0.0),
                ] {
                    let got = fr.crosses(true);
                    let diag = fr.crosses(false);
                    assert_eq!(format!("{:?}", &diag[..2]), format!("{:?}", &got[..2]));
                    for (g, (cx, cy)) in got.iter().zip([(0, 0), (1, 1), (0, 1)]) {
                        let w = fr.cross(cx, cy);
                        let scale = cross_moduli(&fr, cx, cy);
                        let err = (g - w).norm() / scale;
                        assert!(
                            err <= 1e-14,
                            "cos {cos0} σ {sigma} ({cx}, {cy}): {g} vs {w} (scale {scale})"
                        );
                        worst = worst.max(err);
                        if fr.g == 0.0 {
                            assert_eq!(g.re.to_bits(), w.re.to_bits(), "{g} vs {w}");
                            assert_eq!(g.im.to_bits(), w.im.to_bits(), "{g} vs {w}");
                        }
                    }
                }
            }
        }
    }
    assert!(
        worst > 0.0,
        "re-associated, so not every sum is bit for bit"
    );
}

/// The pair of series from one evaluation of the faces is the two separate evaluations, bit for
/// bit: conductor and dielectric substrates, normal to grazing incidence, a film the light reaches
/// evanescently (n0 > n_f past its critical angle), no film, and coherence from none to full.
#[test]
fn coherent_and_incoherent_pair_is_the_two_evaluations() {
    let films = [
        scarab(),
        ThinFilm {
            n0: 1.0,
            n_f: 1.38,
            d_m: 420e-9,
            eta_s: C::new(1.5, 0.0),
        },
        ThinFilm {
            n0: 1.7,
            n_f: 1.2,
            d_m: 200e-9,
            eta_s: C::new(1.5, 0.0),
        },
        ThinFilm {
            n0: 1.0,
            n_f: 1.5,
            d_m: 0.0,
            eta_s: C::new(0.2, 3.0),
        },
    ];
    let same = |a: &FilmSeries, b: &FilmSeries| format!("{a:?}") == format!("{b:?}");
    for f in &films {
        for cos0 in [1.0, 0.8, 0.5, 0.2, 1e-3, 0.0] {
            for lambda in [380e-9, 550e-9, 800e-9] {
                for (sp, sz) in [
                    (0.0, 0.0),
                    (1e-7, 1e-6),
                    (2e-6, 1e-4),
                    (f64::INFINITY, 1e-3),
                    (f64::INFINITY, f64::INFINITY),
                ] {
                    let (r, ri) = f.reflection_and_incoherent(cos0, lambda, sp, sz);
                    assert!(same(&r, &f.reflection(cos0, lambda, sp, sz)));
                    assert!(same(&ri, &f.reflection(cos0, lambda, 0.0, 0.0)));
                    let (t, ti) = f.transmission_and_incoherent(cos0, lambda, sp, sz);
                    assert!(same(&t, &f.transmission(cos0, lambda, sp, sz)));
                    assert!(same(&ti, &f.transmission(cos0, lambda, 0.0, 0.0)));
                }
            }
        }
    }
}

/// The film's phase factors e^(iδ), e^(iδ/2) are the complex exponentials they replace, bit for
/// bit: real δ from thin to thick films (up to 10⁴ rad), either sign, zero, and complex δ (an
/// evanescent wave in the film).
#[test]
fn phase_factors_are_the_complex_exponentials() {
    let i = C::new(0.0, 1.0);
    let bits = |z: C| (z.re.to_bits(), z.im.to_bits());
    for re in [0.0, 1e-9, 0.3, 2.0, -1.7, 40.0, 1234.5, -9876.0] {
        for im in [0.0, 0.4, -2.0] {
            let delta = C::new(re, im);
            assert_eq!(
                bits(super::phase(delta, 1.0)),
                bits((i * delta).exp()),
                "{delta}"
            );
            assert_eq!(
                bits(super::phase(delta, 0.5)),
                bits((i * 0.5 * delta).exp()),
                "{delta}"
            );
        }
    }
}
