//! `grating` over rough bases (the comb of orders convolved with a Gaussian surface's spectrum)
//! against independent oracles: the smooth-base grating as q → 0, the rough base's own wave BSDF as
//! the height → 0 (with Davies' α written out), the hemispherical albedo (Σ J_n² from a power series
//! over the oracle's propagating orders on a lossless base; the base's own albedo on aluminium), the
//! peak of each order's rough lobe on the vector grating equation, the diffuse base, and finiteness.

use super::tests::{beam, disk_quad, model_reflectance, one_wl, toward, up, wave};
use super::tests_grating::{
    angle, assert_finite_everywhere, bessel_series, build_grating, coherent_beam, grating,
    oracle_direction, toward_az, window,
};
use super::*;
use glam::{DVec2, DVec3};
use plt_beam::fresnel_real::conductor_reflectance;
use plt_beam::{Beam, Stokes};
use std::f64::consts::TAU;

/// The full evaluation of `b` on `beam` from ŝ into r̂ (non-delta lobes), at uv (0.3, 0.6).
fn full(b: &WaveBsdf, lambda_nm: f32, beam: &Beam, s: DVec3, r: DVec3) -> Stokes {
    let wl = one_wl(lambda_nm);
    let ctx = WaveContext::new(Vec2::new(0.3, 0.6), &wl);
    let mut beams = [*beam];
    b.scatter_beams(&mut beams, s, r, false, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].stokes()
}

/// The scalar envelope f(ŝ → r̂) (radiance mode: wi = r̂, wo = ŝ) at uv (0.3, 0.6).
fn envelope(b: &WaveBsdf, lambda_nm: f32, s: DVec3, r: DVec3) -> f64 {
    let wl = one_wl(lambda_nm);
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &wl);
    b.eval(r.as_vec3(), s.as_vec3(), &ctx)[0] as f64
}

fn max_abs(s: Stokes) -> f64 {
    s.0.abs().max_element()
}

/// A copper-like conductor in vacuum (so that k = k0 exactly in the α oracle), with `extra` surface
/// parameters.
fn copper(extra: &str) -> String {
    format!(
        "<bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.27\"/><spectrum name=\"k\" value=\"3.4\"/>\
         <string name=\"extEta\" value=\"vacuum\"/>{extra}</bsdf>"
    )
}

fn grating_over(pitch_um: f64, height_um: f64, base: &str) -> String {
    format!(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"{pitch_um}\"/><float name=\"height\" value=\"{height_um}\"/>{base}</bsdf>"
    )
}

/// Directions of ŝ and r̂ covering normal, oblique (off-plane) and grazing light.
fn directions() -> [DVec3; 4] {
    [
        DVec3::Z,
        toward_az(35.0, 20.0),
        toward_az(60.0, 250.0),
        toward_az(85.0, 100.0),
    ]
}

#[test]
fn q_to_zero_on_a_nested_gaussian_conductor_is_the_smooth_base_grating() {
    let smooth = wave(&grating_over(1.3, 0.2, &copper("")));
    let rough = wave(&grating_over(
        1.3,
        0.2,
        &copper("<float name=\"q\" value=\"1e-7\"/><float name=\"sigma2\" value=\"1\"/>"),
    ));
    let WaveBsdf::Grating(g) = &rough else {
        panic!("{}", rough.model_name())
    };
    assert!(g.base.surface.q_m() > 0.0);
    for lambda in [360.0f32, 550.0, 830.0] {
        for s in directions() {
            let b = beam(lambda, s).with_stokes(Stokes::new(1.0, 0.2, -0.5, 0.6));
            for r in directions() {
                let (a, c) = (
                    full(&smooth, lambda, &b, s, r),
                    full(&rough, lambda, &b, s, r),
                );
                // 1 − α = 1 − exp(−(2kq cos ϑi)²) ≤ 2e−11 here, times lobe values of O(1) (both lobes
                // are ≈ 0.4 wide in r̂⊥ for this weakly coherent beam): the models differ by that.
                assert!(
                    max_abs(Stokes(a.0 - c.0)) <= 1e-9 * max_abs(a).max(1.0),
                    "{lambda} nm {s} → {r}: {a:?} vs {c:?}"
                );
                let (ea, ec) = (
                    envelope(&smooth, lambda, s, r),
                    envelope(&rough, lambda, s, r),
                );
                // f32 values: rounding 6e−8 relative.
                assert!(
                    (ea - ec).abs() <= 1e-6 * ea.abs().max(1e-30),
                    "{ea} vs {ec}"
                );
                let wl = one_wl(lambda);
                let ctx = BsdfContext::new(Vec2::new(0.3, 0.6), &wl);
                let (pa, pc) = (
                    smooth.pdf(s.as_vec3(), r.as_vec3(), &ctx) as f64,
                    rough.pdf(s.as_vec3(), r.as_vec3(), &ctx) as f64,
                );
                assert!((pa - pc).abs() <= 1e-6 * pa.max(1e-30), "{pa} vs {pc}");
            }
        }
    }
}

#[test]
fn height_to_zero_over_a_rough_base_is_the_base_itself() {
    // All power in order 0: the grating is α × (its order-0 coherence lobe, the smooth grating's)
    // + the base's own scattered lobe (which carries its 1 − α). The base's delta lobe is the one
    // part that differs: the grating broadens it by the coherence, so it is subtracted through the
    // smooth grating, with α from Davies' formula written out here.
    let bases = [
        (
            copper("<float name=\"q\" value=\"0.04\"/><float name=\"sigma2\" value=\"0.3\"/>"),
            0.04e-6,
        ),
        (
            copper(
                "<float name=\"q\" value=\"0.03\"/><string name=\"psd\" value=\"kcorrelation\"/>\
                 <float name=\"B\" value=\"0.5\"/><float name=\"C\" value=\"2\"/>",
            ),
            0.03e-6,
        ),
    ];
    let smooth = wave(&grating_over(1.3, 0.0, &copper("")));
    for (base_xml, q_m) in bases {
        let base = wave(&base_xml);
        let g0 = wave(&grating_over(1.3, 0.0, &base_xml));
        for lambda in [360.0f32, 550.0, 830.0] {
            let k = TAU / (lambda as f64 * 1e-9);
            for s in directions() {
                let alpha = (-(2.0 * k * q_m * s.z).powi(2)).exp();
                let b = beam(lambda, s).with_stokes(Stokes::new(1.0, -0.3, 0.4, -0.7));
                for r in directions() {
                    let got = full(&g0, lambda, &b, s, r);
                    let want = Stokes(
                        full(&smooth, lambda, &b, s, r).0 * alpha + full(&base, lambda, &b, s, r).0,
                    );
                    // The same lobes, Fresnel matrix and frames: rounding only.
                    assert!(
                        max_abs(Stokes(got.0 - want.0)) <= 1e-12 * max_abs(want).max(1e-300),
                        "{base_xml} {lambda} nm {s} → {r}: {got:?} vs {want:?}"
                    );
                    let e = envelope(&g0, lambda, s, r);
                    let e_want =
                        alpha * envelope(&smooth, lambda, s, r) + envelope(&base, lambda, s, r);
                    // f32 values: rounding 6e−8 relative on each term.
                    assert!(
                        (e - e_want).abs() <= 1e-6 * e_want.max(1e-30),
                        "{e} vs {e_want}"
                    );
                }
            }
        }
    }
}

/// ∫ S0 d²r̂⊥ of the full evaluation of the default (weakly coherent, unpolarised) beam: every lobe
/// here is ≥ 0.3 wide in r̂⊥, smooth on the 64 × 128 grid.
fn albedo(b: &WaveBsdf, lambda: f32, s: DVec3) -> f64 {
    let bm = beam(lambda, s);
    disk_quad(64, 128, |p| full(b, lambda, &bm, s, up(p)).0.x)
}

#[test]
fn orders_over_a_lossless_rough_base_carry_the_propagating_bessel_powers() {
    // η = i: |r_s| = |r_p| = 1 at every angle, so the base's albedo is 1 and the grating's is
    // Σ J_n(υ_n)² over the oracle's propagating orders (each order's two lobes renormalised over the
    // disk): evanescent orders lose their power, nothing else does.
    let gr = wave(&grating_over(
        1.2,
        0.25,
        "<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/><string name=\"extEta\" value=\"vacuum\"/>\
         <float name=\"q\" value=\"0.05\"/><float name=\"sigma2\" value=\"1\"/></bsdf>",
    ));
    for lambda in [360.0f32, 550.0, 830.0] {
        let lp = lambda as f64 * 1e-9 / 1.2e-6;
        let k = TAU / (lambda as f64 * 1e-9);
        for (deg, az) in [(0.0, 0.0), (40.0, 90.0), (70.0, 30.0)] {
            let s = toward_az(deg, az);
            let mut want = 0.0;
            let mut lost = 0.0;
            for n in -3..=3 {
                match oracle_direction(s, DVec2::Y, n, lp) {
                    Some(d) => want += bessel_series(n, k * 0.5 * 0.25e-6 * (s.z + d.z)).powi(2),
                    None => lost += bessel_series(n, k * 0.5 * 0.25e-6 * s.z).powi(2),
                }
            }
            let want = want.min(1.0);
            let got = albedo(&gr, lambda, s);
            // Lobes ≥ 0.3 wide: the test's quadrature and the disk masses both converge
            // geometrically (measured agreement 1e−15); 1e−6 leaves room for other platforms while a
            // dropped shift, efficiency or renormalisation shows at ≥ 1e−2.
            assert!(
                (got / want - 1.0).abs() < 1e-6,
                "{lambda} nm {deg}°: {got} vs {want} (evanescent ≈ {lost})"
            );
            let wl = one_wl(lambda);
            let ctx = WaveContext::new(Vec2::new(0.4, 0.4), &wl);
            let env = disk_quad(24, 64, |p| {
                gr.eval_scalar(s.as_vec3(), up(p).as_vec3(), false, &ctx)[0] as f64
            });
            // The envelope's lobes are 4–9 wide; the disk-mass table is good to 3e−4.
            assert!((env / want - 1.0).abs() < 1e-3, "envelope {env} vs {want}");
        }
    }
}

#[test]
fn albedo_over_rough_aluminium_is_the_base_albedo() {
    // A shallow coarse grating (Λ = 3 µm, b = 0.05 µm) over rough aluminium, the orders fanning out
    // across the plane of incidence (ĝ = ŷ, ŝ in xz): orders |n| ≤ 2 propagate and carry all but
    // ~1e−4 of the power. The orders only redistribute, so the albedo is the base's own (its delta
    // and scattered lobes, [`model_reflectance`]) up to (i) aluminium's Fresnel reflectance at the
    // orders' half-vectors, ≤ 0.2 in r̂⊥ from the specular one, where it changes by < 0.5 %, (ii) the
    // spread of υ_n over the orders (Σ J_n(υ_n)² < 1 by ≤ 0.5 %), (iii) the base's delta lobe
    // being broadened by the coherence in the grating (Fresnel over a 0.4-wide lobe, < 0.5 %):
    // 1 % in all (measured: the grating is 0.1–0.3 % darker).
    let al = "<bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.96\"/><spectrum name=\"k\" value=\"6.69\"/>\
              <string name=\"extEta\" value=\"vacuum\"/><float name=\"q\" value=\"0.05\"/><float name=\"sigma2\" value=\"1\"/></bsdf>";
    let base = wave(al);
    let gr = wave(&grating_over(3.0, 0.05, al));
    for lambda in [450.0f32, 650.0] {
        for deg in [0.0, 30.0, 60.0] {
            let s = toward(deg);
            let want = model_reflectance(&base, lambda, deg, 2.0);
            let got = albedo(&gr, lambda, s);
            assert!(
                (got / want - 1.0).abs() < 0.01,
                "{lambda} nm {deg}°: {got} vs {want}"
            );
            assert!(want > 0.8 && want < 1.0, "{want}");
        }
    }
}

#[test]
fn each_order_s_rough_lobe_peaks_on_the_grating_equation() {
    // A nearly fully scattering base (α < 1e−6: 2kq cos ϑi ≥ 5.5) of long correlation (σs = 10 µm,
    // lobes 1/(kσs) ≤ 0.013 wide ≪ the order spacing λ/Λ ≥ 0.3) lit by a 1 mm-coherent beam: each
    // order is the base's scattered lobe about the oracle direction, with power
    // J_n(υ_n)² × (1 − α) × the unpolarised Fresnel reflectance at the order's half-vector. The
    // centroid is the peak of the symmetric lobe, shifted by Fresnel's slope over its width (~w² ·
    // ∂ln F ≲ 1e−5 rad; tolerance 2e−5, measured ≤ 2.4e−6), its power by the Fresnel variation over
    // the lobe (~w² ∂²ln F ≲ 2e−5 relative; tolerance 1e−4, measured ≤ 4e−6). A lobe left on the specular
    // direction would be off by ≥ 0.3 rad.
    let (eta, kappa) = (0.27, 3.4);
    let gr = grating(&grating_over(
        1.5,
        0.2,
        &copper("<float name=\"q\" value=\"0.5\"/><float name=\"sigma2\" value=\"100\"/>"),
    ));
    assert!(gr.base.surface.q_m() > 0.0);
    let uv = Vec2::new(0.3, 0.6);
    for (lambda, deg, az) in [
        (450e-9, 0.0, 0.0),
        (600e-9, 30.0, 20.0),
        (800e-9, 45.0, 250.0),
    ] {
        let s = toward_az(deg, az);
        let b = coherent_beam(lambda, s, 1e-3);
        let k = TAU / lambda;
        let alpha = (-(2.0 * k * 0.5e-6 * s.z).powi(2)).exp();
        assert!(alpha < 1e-6, "{alpha}");
        let w = 1.0 / (k * 10e-6);
        let wl = one_wl((lambda * 1e9) as f32);
        let ctx = WaveContext::new(uv, &wl);
        let s0 = |p: DVec2| {
            let mut beams = [b];
            gr.scatter_beams(&mut beams, s, up(p), false, &ctx);
            beams[0].radiance()
        };
        let mut seen = 0;
        for n in -3..=3 {
            let Some(d) = oracle_direction(s, DVec2::Y, n, lambda / 1.5e-6) else {
                continue;
            };
            let c = d.truncate();
            if c.length() > 1.0 - 8.0 * w {
                continue;
            }
            seen += 1;
            let m = window(c, 7.0 * w, s0);
            let centroid = c + DVec2::new(m[1], m[2]) / m[0];
            let err = angle(up(centroid), d);
            assert!(
                err < 2e-5,
                "λ {lambda} {deg}° n {n}: centroid off by {err} rad"
            );
            let ups = k * 0.5 * 0.2e-6 * (s.z + d.z);
            let h = (s + d).normalize();
            let want = bessel_series(n, ups).powi(2)
                * (1.0 - alpha)
                * conductor_reflectance(s.dot(h), eta, kappa);
            assert!(
                (m[0] / want - 1.0).abs() < 1e-4,
                "λ {lambda} {deg}° n {n}: power {} vs {want}",
                m[0]
            );
        }
        assert!(seen >= 3, "{seen}");
    }
}

#[test]
fn a_diffuse_base_is_rendered_as_itself_with_one_warning() {
    let (b, warnings) =
        build_grating("<bsdf type=\"diffuse\"><float name=\"reflectance\" value=\"0.6\"/></bsdf>");
    let b = b.unwrap();
    assert!(matches!(b, WaveBsdf::Depolariser(_)), "{}", b.model_name());
    let diffuse_warnings: Vec<_> = warnings
        .iter()
        .filter(|w| w.contains("diffuse base"))
        .collect();
    assert!(
        diffuse_warnings.len() == 1 && diffuse_warnings[0].contains("g.xml:2"),
        "{warnings:?}"
    );
    // Lambert: f = ρ/π for every pair of directions.
    for s in directions() {
        for r in directions() {
            let f = envelope(&b, 550.0, s, r);
            assert!((f - 0.6 / std::f64::consts::PI).abs() < 1e-6, "{f}");
        }
    }
}

#[test]
fn finite_over_rough_bases_at_grazing_angles_and_the_spectrum_ends() {
    // Pitch 0.72 µm: at 360 nm order ±2 of normal light is on the rim.
    for base in [
        "<bsdf type=\"roughconductor\"><string name=\"material\" value=\"Al\"/><float name=\"alpha\" value=\"0.2\"/></bsdf>",
        "<bsdf type=\"roughdielectric\"><float name=\"alpha\" value=\"0.3\"/></bsdf>",
        "<bsdf type=\"conductor\"><float name=\"q\" value=\"0.02\"/><string name=\"psd\" value=\"kcorrelation\"/></bsdf>",
        "<bsdf type=\"conductor\"><float name=\"q\" value=\"0.03\"/><float name=\"sigma2\" value=\"1e-4\"/></bsdf>",
    ] {
        let gr = grating(&format!(
            "<bsdf type=\"grating\"><float name=\"pitch\" value=\"0.72\"/><float name=\"height\" value=\"0.3\"/>\
             <string name=\"gratingType\" value=\"radial\"/>{base}</bsdf>"
        ));
        assert!(gr.base.surface.q_m() > 0.0, "{base}");
        assert_finite_everywhere(&gr);
    }
}
