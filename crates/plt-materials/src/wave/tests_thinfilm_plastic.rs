//! `thinfilm` over `plastic` / `roughplastic` under `bdpt_plt`: the coat's mirror carries the Airy film
//! for coherent light (= the classical Airy-film plastic's specular value), the incoherent sum for weakly
//! coherent light; the diffuse base leaves unpolarised with what the beam's film let in. Oracles:
//! plt-beam's film at σ = ∞ / σ = 0 (tested against the closed Airy form) and the classical plugin.

use super::tests::{one_wl, toward, wave};
use super::*;
use crate::{Bsdf, BuildCache};
use glam::DVec3;
use num_complex::Complex64;
use plt_beam::thin_film::ThinFilm as Film;
use plt_beam::{Beam, Frame};
use plt_xml::ObjectKind;

/// A 2 µm n = 1.33 film on an n = 1.49 plastic in vacuum: at 45° its fringes fade with coherence.
const ON_PLASTIC: &str = "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"2000\"/><float name=\"filmIOR\" value=\"1.33\"/>\
    <bsdf type=\"plastic\"><float name=\"intIOR\" value=\"1.49\"/><string name=\"extIOR\" value=\"vacuum\"/>\
    <spectrum name=\"diffuseReflectance\" value=\"0.8\"/></bsdf></bsdf>";

const FILM: Film = Film {
    n0: 1.0,
    n_f: 1.33,
    d_m: 2e-6,
    eta_s: Complex64::new(1.49, 0.0),
};

fn classical(xml: &str) -> Bsdf {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
    crate::build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap()
}

/// The scattered beam for light from `s` into `r`, `r_m` from its source.
fn scatter(b: &WaveBsdf, lambda: f32, s: DVec3, r: DVec3, r_m: f64, delta: bool) -> Beam {
    let mut beam = Beam::emitted(lambda as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    beam.propagate(r_m, 1.0);
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam];
    b.scatter_beams(&mut beams, s, r, delta, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0]
}

#[test]
fn the_coat_s_mirror_follows_the_coherence_of_the_light() {
    let b = wave(ON_PLASTIC);
    let c = classical(ON_PLASTIC);
    for lambda in [450.0f32, 600.0] {
        let l = lambda as f64 * 1e-9;
        for deg in [0.0, 45.0] {
            let s = toward(deg);
            let mirror = DVec3::new(-s.x, -s.y, s.z);
            // The classical Airy-film plastic's specular value: its delta branch's weight × probability.
            let wl = one_wl(lambda);
            let ctx = BsdfContext::new(Vec2::ZERO, &wl);
            let cs = c.sample(s.as_vec3(), 0.0, Vec2::splat(0.5), &ctx).unwrap();
            assert!(cs.delta);
            let airy_classical = (cs.weight()[0] * cs.pdf) as f64;
            // 10 km from its source (coherence ≈ 0.3 mm ≫ the film's micrometre shear): Airy.
            let coherent = scatter(&b, lambda, s, mirror, 1e4, true).radiance() * mirror.z;
            assert!(
                (coherent - airy_classical).abs() < 1e-3,
                "{lambda} nm {deg}°: {coherent} vs classical {airy_classical}"
            );
            // 1 m away (≈ 35 nm): the incoherent sum at 45°; at normal incidence no shear, Airy still
            // up to the beam's finite σzz.
            let weak = scatter(&b, lambda, s, mirror, 1.0, true).radiance() * mirror.z;
            let inc = FILM.reflection(s.z, l, 0.0, 0.0).unpolarised();
            let airy = FILM
                .reflection(s.z, l, f64::INFINITY, f64::INFINITY)
                .unpolarised();
            if deg > 0.0 {
                assert!(
                    (weak - inc).abs() < 1e-3,
                    "{lambda}: {weak} vs incoherent {inc}"
                );
                assert!(
                    (airy - inc).abs() > 0.01,
                    "the test must tell them apart: {airy} {inc}"
                );
            } else {
                assert!(
                    (weak - coherent).abs() < 1e-3,
                    "{lambda}: {weak} vs {coherent}"
                );
            }
            assert!(
                (airy - airy_classical).abs() < 1e-5,
                "{airy} {airy_classical}"
            );
        }
    }
}

#[test]
fn the_base_leaves_unpolarised_with_what_the_beam_s_film_let_in() {
    let b = wave(ON_PLASTIC);
    let s = toward(45.0);
    let r = DVec3::new(-0.2, 0.3, 0.93).normalize();
    for lambda in [450.0f32, 600.0] {
        let l = lambda as f64 * 1e-9;
        let wl = one_wl(lambda);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        let envelope = b.eval_scalar(s.as_vec3(), r.as_vec3(), false, &ctx)[0] as f64 * r.z;
        let weak = scatter(&b, lambda, s, r, 1.0, false);
        let coherent = scatter(&b, lambda, s, r, 1e4, false);
        for beam in [weak, coherent] {
            assert!(beam.degree_of_polarisation() < 1e-9, "{beam:?}");
        }
        // Weakly coherent light: the envelope. Coherent: scaled by (1 − R_Airy)/(1 − R_inc) at 45°.
        let (rw, rc) = (weak.radiance() * r.z, coherent.radiance() * r.z);
        assert!(
            (rw - envelope).abs() < 1e-4 * envelope,
            "{rw} vs {envelope}"
        );
        let k = (1.0
            - FILM
                .reflection(s.z, l, f64::INFINITY, f64::INFINITY)
                .unpolarised())
            / (1.0 - FILM.reflection(s.z, l, 0.0, 0.0).unpolarised());
        assert!(
            (rc - envelope * k).abs() < 2e-3 * envelope,
            "{rc} vs {}",
            envelope * k
        );
        assert!((k - 1.0).abs() > 0.01, "the test must tell them apart: {k}");
    }
}

#[test]
fn a_rough_plastic_film_is_its_envelope_for_weakly_coherent_light() {
    let b = wave(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"1500\"/>\
        <bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.2\"/></bsdf></bsdf>",
    );
    let s = toward(40.0);
    let r = DVec3::new(-0.4, 0.1, 0.91).normalize();
    for lambda in [450.0f32, 600.0] {
        let wl = one_wl(lambda);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        let scalar = b.eval_scalar(s.as_vec3(), r.as_vec3(), false, &ctx)[0] as f64 * r.z;
        assert!(scalar > 0.0);
        let weak = scatter(&b, lambda, s, r, 1.0, false).radiance() * r.z;
        // The glossy lobe and the base are summed incoherently; 1e−4: f32 envelope values.
        assert!(
            (weak - scalar).abs() < 1e-4 * scalar,
            "{lambda}: {weak} vs {scalar}"
        );
        let coherent = scatter(&b, lambda, s, r, 1e4, false).radiance() * r.z;
        assert!(
            (coherent - scalar).abs() > 1e-3 * scalar,
            "{lambda}: {coherent} vs {scalar}"
        );
        assert_eq!(b.eval_scalar(s.as_vec3(), r.as_vec3(), true, &ctx)[0], 0.0);
    }
}

#[test]
fn plastic_films_are_finite_at_grazing_and_normal_incidence_and_the_spectrum_ends() {
    for xml in [
        ON_PLASTIC.to_string(),
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"800\"/><bsdf type=\"roughplastic\"/></bsdf>".into(),
    ] {
        let b = wave(&xml);
        for lambda in [360.0f32, 830.0] {
            for deg in [0.0, 60.0, 89.99, 90.0] {
                let s = toward(deg);
                for (r, delta) in [
                    (DVec3::new(-s.x, -s.y, s.z), true),
                    (DVec3::Z, false),
                    (DVec3::new(0.0, 1.0, 1e-7).normalize(), false),
                ] {
                    for r_m in [1.0, 1e4] {
                        let beam = scatter(&b, lambda, s, r, r_m, delta);
                        assert!(beam.radiance().is_finite() && beam.radiance() >= 0.0, "{beam:?}");
                    }
                }
            }
        }
    }
}
