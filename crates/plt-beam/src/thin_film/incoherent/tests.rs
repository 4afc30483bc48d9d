use super::super::ThinFilm;
use num_complex::Complex64 as C;

fn film(n0: f64, n_f: f64, d_m: f64, eta_s: f64) -> ThinFilm {
    ThinFilm {
        n0,
        n_f,
        d_m,
        eta_s: C::new(eta_s, 0.0),
    }
}

/// The general form (the complex faces and the beam series at σ⊥ = σzz = 0): the reference.
fn reference(f: &ThinFilm, cos0: f64, lambda: f64) -> f64 {
    f.reflection(cos0, lambda, 0.0, 0.0).unpolarised()
}

const COS: [f64; 12] = [
    0.0, 1e-12, 1e-9, 1e-6, 1e-3, 0.05, 0.2, 0.5, 0.7, 0.9, 0.999_999, 1.0,
];

#[test]
fn closed_form_is_the_series_across_the_range() {
    let mut checked = 0;
    for n0 in [1.0, 1.333, 1.5] {
        for n_f in [1.0, 1.000_001, 1.2, 1.5, 2.4, 4.0] {
            for eta in [1.0, 1.2, 1.5, 1.8, 3.0, 10.0, 40.0] {
                for d in [1e-15, 1e-9, 420e-9, 1e-5, 1e-3] {
                    for lambda in [360e-9, 550e-9, 830e-9] {
                        for cos0 in COS {
                            let f = film(n0, n_f, d, eta);
                            let want = reference(&f, cos0, lambda);
                            let Some(got) = f.incoherent_reflectance_real(cos0) else {
                                continue;
                            };
                            assert!(got.is_finite() && (0.0..=1.0).contains(&got));
                            let tol = 1e-12 * want.abs() + 1e-15;
                            assert!(
                                (got - want).abs() <= tol,
                                "n0 {n0} nf {n_f} eta {eta} d {d} λ {lambda} cos {cos0}: {got} vs {want}"
                            );
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    // Most of the grid is covered (the rest is total internal reflection, which returns None).
    assert!(checked > 15_000, "{checked}");
}

#[test]
fn only_real_propagating_incoherent_films_take_the_closed_form() {
    // A complex substrate, a zero thickness (no film: the coherent bare substrate), total internal
    // reflection at the substrate and an evanescent wave in the film all take the series.
    let mut absorbing = film(1.0, 1.5, 420e-9, 1.5);
    absorbing.eta_s = C::new(0.2, 3.0);
    assert_eq!(absorbing.incoherent_reflectance_real(0.5), None);
    assert_eq!(
        film(1.0, 1.5, 0.0, 1.5).incoherent_reflectance_real(0.5),
        None
    );
    assert_eq!(
        film(1.5, 1.6, 1e-6, 1.0).incoherent_reflectance_real(0.3),
        None
    );
    assert_eq!(
        film(1.5, 1.2, 1e-6, 1.6).incoherent_reflectance_real(0.1),
        None
    );
    // ... and the dispatcher gives the series' value there, and for partially coherent light.
    for (f, cos) in [
        (absorbing, 0.5),
        (film(1.0, 1.5, 0.0, 1.5), 0.5),
        (film(1.5, 1.6, 1e-6, 1.0), 0.3),
    ] {
        let want = reference(&f, cos, 550e-9);
        assert_eq!(f.unpolarised_reflectance(cos, 550e-9, 0.0, 0.0), want);
    }
    let f = film(1.0, 1.5, 420e-9, 3.0);
    let want = f.reflection(0.6, 550e-9, 1e-6, 1e-3).unpolarised();
    assert_eq!(f.unpolarised_reflectance(0.6, 550e-9, 1e-6, 1e-3), want);
    assert_eq!(
        f.unpolarised_reflectance(0.6, 550e-9, 0.0, 0.0),
        f.incoherent_reflectance_real(0.6).unwrap()
    );
}

#[test]
fn incoherent_film_obeys_the_physics() {
    // Normal incidence, film index-matched to the substrate: only the top face reflects, r01².
    let r = film(1.0, 1.5, 1e-6, 1.5)
        .incoherent_reflectance_real(1.0)
        .unwrap();
    assert!((r - 0.04).abs() < 1e-15, "{r}");
    // A film index-matched to the exterior is invisible: the bare substrate's Fresnel reflectance
    // (at normal incidence ((n − 1)/(n + 1))²).
    let r = film(1.0, 1.0, 1e-6, 3.0)
        .incoherent_reflectance_real(1.0)
        .unwrap();
    assert!((r - 0.25).abs() < 1e-15, "{r}");
    // Lossless film on a transparent substrate: R + T = 1 at every angle (T by the series).
    for cos0 in COS {
        let f = film(1.0, 2.4, 420e-9, 1.5);
        let r = f.incoherent_reflectance_real(cos0).unwrap();
        let t = f.transmission(cos0, 550e-9, 0.0, 0.0).unpolarised();
        assert!((r + t - 1.0).abs() < 1e-12, "cos {cos0}: {r} + {t}");
    }
    // Grazing incidence reflects everything; no dependence on thickness or wavelength.
    assert_eq!(
        film(1.0, 1.5, 1e-6, 3.0).incoherent_reflectance_real(0.0),
        Some(1.0)
    );
    let a = film(1.0, 1.5, 1e-7, 3.0).incoherent_reflectance_real(0.4);
    let b = film(1.0, 1.5, 5e-6, 3.0).incoherent_reflectance_real(0.4);
    assert_eq!(a, b);
}

#[test]
fn the_pair_is_the_shared_evaluation() {
    let mut absorbing = film(1.0, 1.5, 420e-9, 1.0);
    absorbing.eta_s = C::new(0.2, 3.0);
    for f in [
        film(1.0, 1.3, 420e-9, 2.9),
        film(1.5, 1.6, 1e-6, 1.0),
        absorbing,
    ] {
        for cos0 in COS {
            for (sp, sz) in [(0.0, 0.0), (3e-7, 1e-3), (6e-5, 1e-3), (f64::INFINITY, 1.0)] {
                let (c, r) = f.reflection_and_incoherent_reflectance(cos0, 450e-9, sp, sz);
                let (wc, wi) = f.reflection_and_incoherent(cos0, 450e-9, sp, sz);
                assert_eq!(c, wc);
                let want = wi.unpolarised();
                assert!(
                    (r - want).abs() <= 1e-12 * want + 1e-15,
                    "{cos0}: {r} vs {want}"
                );
            }
        }
    }
}
