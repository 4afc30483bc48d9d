//! `psd = kcorrelation` surfaces against analytic optics at the two coherence extremes (oracles built
//! from the closed-form ABC PSD and the beam's coherence, not from the mixture under test), energy
//! conservation of the dielectric, the `plt check` line and located parameter errors.

use super::tests::{
    dielectric_total, envelope_value, one_wl, oracle_reflectance, toward, up, wave,
};
use super::*;
use glam::{DVec2, DVec3};
use plt_beam::fresnel_real::conductor_reflectance;
use plt_beam::{Beam, Frame};
use std::f64::consts::TAU;

fn kc_conductor(q_um: f64, b_um: f64, c: f64) -> WaveBsdf {
    wave(&format!(
        "<bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.2\"/><spectrum name=\"k\" value=\"3\"/>\
         <string name=\"extEta\" value=\"vacuum\"/><float name=\"q\" value=\"{q_um}\"/>\
         <string name=\"psd\" value=\"kcorrelation\"/><float name=\"B\" value=\"{b_um}\"/><float name=\"C\" value=\"{c}\"/></bsdf>"
    ))
}

/// The unpolarised unit beam of default A = Ω = 1e−6 after `r_m` metres along −ŝ.
fn beam_at(lambda_nm: f32, s: DVec3, r_m: f64) -> Beam {
    let mut b = Beam::emitted(lambda_nm as f64 * 1e-9, 1.0, Frame::from_z(-s), 0.0, 0.0);
    b.propagate(r_m, 1.0);
    b
}

fn s0(b: &WaveBsdf, beam: Beam, s: DVec3, r: DVec3, delta: bool) -> f64 {
    let lambda = (beam.lambda_m * 1e9) as f32;
    let wl = one_wl(lambda);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam];
    b.scatter_beams(&mut beams, s, r, delta, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance()
}

/// The coarse disk quadrature (48 radii × 64 angles): the lobes of these tests are smooth on the
/// scale of the disk (widths ≥ 0.4), where it is accurate to < 1e−4.
fn disk_quad(f: impl Fn(DVec2) -> f64) -> f64 {
    super::tests::disk_quad(48, 64, f)
}

/// Direct + scattered hemispherical reflectance of the model for a beam that has travelled `r_m`.
fn model(b: &WaveBsdf, lambda: f32, deg: f64, r_m: f64) -> f64 {
    let s = toward(deg);
    let mirror = DVec3::new(-s.x, -s.y, s.z);
    let direct = s0(b, beam_at(lambda, s, r_m), s, mirror, true) * mirror.z;
    let scat = disk_quad(|p| s0(b, beam_at(lambda, s, r_m), s, up(p), false));
    direct + scat
}

#[test]
fn k_correlation_conductor_reflectance_at_both_coherence_extremes() {
    let (eta, kappa) = (0.2, 3.0);
    let fresnel = |c: f64| conductor_reflectance(c, eta, kappa);
    let q = 0.03e-6;
    for lambda in [360.0f32, 550.0, 830.0] {
        let k = TAU / (lambda as f64 * 1e-9);
        for deg in [0.0, 30.0, 60.0, 80.0] {
            let s = toward(deg);
            let alpha = (-(2.0 * k * q * s.z).powi(2)).exp();
            // Weakly coherent light (1 m from the emitter, coherence ≈ λ/√(2π)) on a surface whose PSD
            // is far narrower (B = 20 µm, C = 3): the lobe is the beam's coherence Gaussian alone.
            let smooth = kc_conductor(q * 1e6, 20.0, 3.0);
            let want = oracle_reflectance(q, 1e300, lambda as f64, deg, fresnel);
            let got = model(&smooth, lambda, deg, 1.0);
            assert!(
                (got - want).abs() <= 0.01 * want,
                "incoherent limit {lambda} nm {deg}°: {got} vs {want}"
            );
            // Nearly coherent light (100 m away) on a surface with a wide PSD (B = 0.05 µm): the lobe
            // is the PSD itself, p(h) ∝ (1 + B²|h|²)^(−2), h = k(ŝ⊥ + r̂⊥), renormalised over the disk.
            let fractal = kc_conductor(q * 1e6, 0.05, 3.0);
            let bb = 0.05e-6;
            let lobe =
                |p: DVec2| (1.0 + bb * bb * (k * k) * (p + s.truncate()).length_squared()).powi(-2);
            let mass = disk_quad(lobe);
            let scat = disk_quad(|p| {
                let h = (s + up(p)).normalize();
                lobe(p) * fresnel(s.dot(h))
            }) / mass;
            let want = alpha * fresnel(s.z) + (1.0 - alpha) * scat;
            let got = model(&fractal, lambda, deg, 100.0);
            assert!(
                (got - want).abs() <= 0.01 * want,
                "coherent limit {lambda} nm {deg}°: {got} vs {want}"
            );
        }
    }
}

#[test]
fn k_correlation_dielectric_conserves_energy() {
    for (q, b_um, c) in [(0.05, 0.3, 2.0), (0.2, 2.0, 1.2), (0.02, 0.05, 4.0)] {
        let b = wave(&format!(
            "<bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/>\
             <float name=\"q\" value=\"{q}\"/><string name=\"psd\" value=\"kcorrelation\"/>\
             <float name=\"B\" value=\"{b_um}\"/><float name=\"C\" value=\"{c}\"/></bsdf>"
        ));
        for lambda in [360.0f32, 830.0] {
            for (deg, n_s, n_t) in [
                (0.0, 1.0, 1.5),
                (60.0, 1.0, 1.5),
                (30.0, 1.5, 1.0),
                (60.0, 1.5, 1.0),
            ] {
                let total =
                    dielectric_total(deg, n_s, n_t, envelope_value(&b, lambda), |f| disk_quad(f));
                assert!(
                    (total - 1.0).abs() < 0.01,
                    "q {q} B {b_um} C {c} {lambda} nm {deg}° from n={n_s}: {total}"
                );
            }
        }
    }
}

#[test]
fn k_correlation_check_line_and_parameter_errors() {
    let doc = |extra: &str| {
        format!(
            "<scene version=\"0.6.0\">\n<bsdf type=\"conductor\"><float name=\"q\" value=\"0.1\"/>\
             <string name=\"psd\" value=\"kcorrelation\"/>{extra}</bsdf>\n</scene>"
        )
    };
    let build = |xml: String| {
        let t =
            plt_xml::load_str(&xml, std::path::Path::new("kc.xml"), &Default::default()).unwrap();
        let objs = t.root.props.objects(plt_xml::ObjectKind::Bsdf);
        let mut log = Vec::new();
        build_wave_bsdf(
            objs[0],
            &mut crate::BuildCache::new(),
            &WaveSettings::default(),
            &mut log,
        )
        .map(|_| log)
    };
    let log = build(doc("<float name=\"B\" value=\"0.5\"/>")).unwrap();
    assert!(
        log[0].contains("k-correlation conductor") && log[0].contains("B = 0.5000 µm"),
        "{log:?}"
    );
    for (bad, what) in [
        ("<float name=\"C\" value=\"0.9\"/>", "C must be > 1"),
        ("<float name=\"B\" value=\"-1\"/>", "B must be > 0"),
    ] {
        let e = build(doc(bad)).unwrap_err().to_string();
        assert!(e.contains("kc.xml:2") && e.contains(what), "{e}");
    }
    let xml = doc("").replace("kcorrelation", "fractal");
    let e = build(xml).unwrap_err().to_string();
    assert!(e.contains("unknown psd \"fractal\""), "{e}");
}
