//! `grating` against analytic optics: the vector grating equation (directions from hand-computed
//! direction cosines and, in the plane of incidence, from sin ϑo = nλ/Λ − sin ϑi), efficiencies from an
//! independent power series of J_n, the lobe width 1/(kσ), Brewster's angle on a dielectric base, and
//! finiteness at the extremes. The oracles never call the grating code.

use super::grating::WaveGrating;
use super::grating_orders::{grating_axis, Orders};
use super::tests::{disk_quad, one_wl, up, wave};
use super::*;
use glam::{DMat2, DVec2, DVec3};
use plt_beam::disk::gauss_legendre;
use plt_beam::fresnel_real::conductor_reflectance;
use plt_beam::{Beam, Frame, Stokes};
use std::f64::consts::TAU;

pub(super) fn grating(xml: &str) -> WaveGrating {
    match wave(xml) {
        WaveBsdf::Grating(g) => *g,
        other => panic!("{}", other.model_name()),
    }
}

/// J_n(x) by its power series Σ_m (−1)^m (x/2)^(2m+n) / (m! (m+n)!) (accurate to ~1e−13 for x ≤ 6).
pub(super) fn bessel_series(n: i32, x: f64) -> f64 {
    let n_abs = n.unsigned_abs() as i32;
    let mut term = (x / 2.0).powi(n_abs) / (1..=n_abs).map(|i| i as f64).product::<f64>();
    let mut sum = 0.0;
    for m in 0..80 {
        sum += term;
        term *= -(x / 2.0).powi(2) / ((m + 1) as f64 * (m + 1 + n_abs) as f64);
    }
    if n < 0 && n_abs % 2 == 1 {
        -sum
    } else {
        sum
    }
}

/// ŝ at polar angle `deg`, azimuth `az` (degrees).
pub(super) fn toward_az(deg: f64, az: f64) -> DVec3 {
    let (t, p) = (deg.to_radians(), az.to_radians());
    DVec3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos())
}

/// The oracle direction of order n: along ĝ the in-plane grating equation on direction cosines,
/// r̂·ĝ = nλ/Λ − ŝ·ĝ; across ĝ (along the grooves) the tangential momentum is conserved,
/// r̂·t̂ = −ŝ·t̂; `None` when evanescent.
pub(super) fn oracle_direction(
    s: DVec3,
    g: DVec2,
    n: i32,
    lambda_over_pitch: f64,
) -> Option<DVec3> {
    let t = DVec2::new(-g.y, g.x);
    let rg = n as f64 * lambda_over_pitch - s.truncate().dot(g);
    let rt = -s.truncate().dot(t);
    let z2 = 1.0 - rg * rg - rt * rt;
    (z2 >= 0.0).then(|| {
        let p = g * rg + t * rt;
        DVec3::new(p.x, p.y, z2.sqrt())
    })
}

pub(super) fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

#[test]
fn orders_satisfy_the_grating_equation_and_evanescent_orders_are_absent() {
    // (XML, uv, the expected ĝ at uv written down by hand).
    let radial_g = DVec2::new(0.3, -0.2).normalize();
    let cases = [
        ("", Vec2::new(0.2, 0.7), DVec2::Y),
        (
            "<boolean name=\"gratingInDirectionU\" value=\"false\"/>",
            Vec2::new(0.2, 0.7),
            DVec2::X,
        ),
        (
            "<string name=\"gratingType\" value=\"radial\"/>",
            Vec2::new(0.8, 0.3),
            radial_g,
        ),
    ];
    let pitch_um = 1.3;
    for (extra, uv, g_hand) in cases {
        let gr = grating(&format!(
            "<bsdf type=\"grating\"><float name=\"pitch\" value=\"{pitch_um}\"/><integer name=\"lobeCount\" value=\"4\"/>{extra}</bsdf>"
        ));
        let g = grating_axis(gr.params.kind, uv);
        // uv is f32 (rounding ~3e−8).
        assert!((g - g_hand).length() < 1e-6, "{extra}: ĝ = {g}");
        for lambda in [360e-9, 550e-9, 830e-9] {
            let lp = lambda / (pitch_um * 1e-6);
            for deg in [0.0, 25.0, 60.0, 85.0] {
                for az in [0.0, 40.0, 90.0, 200.0] {
                    let s = toward_az(deg, az);
                    let orders = Orders::new(&gr.params, s, g, lambda, 1.0);
                    let want: Vec<(i32, DVec3)> = (-4..=4)
                        .filter_map(|n| oracle_direction(s, g, n, lp).map(|d| (n, d)))
                        .collect();
                    let got: Vec<_> = orders.iter().collect();
                    assert_eq!(
                        got.iter().map(|o| o.n).collect::<Vec<_>>(),
                        want.iter().map(|w| w.0).collect::<Vec<_>>(),
                        "{extra} λ {lambda} {deg}° az {az}°"
                    );
                    for (o, (_, d)) in got.iter().zip(&want) {
                        let err = angle(up(o.centre), *d);
                        assert!(err < 1e-6, "order {}: {err} rad", o.n);
                    }
                }
            }
        }
    }
    // In the plane of incidence, by angles: ŝ at −ϑi (light from −x̂), ĝ = x̂: sin ϑo = sin ϑi + nλ/Λ
    // with ϑo toward +x̂ — the spec's sin ϑo + sin ϑi = nλ/Λ with ϑi counted toward +x̂.
    let gr = grating(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.3\"/><boolean name=\"gratingInDirectionU\" value=\"false\"/></bsdf>",
    );
    for (lambda, deg) in [(400e-9, 10.0f64), (700e-9, 50.0)] {
        let s = DVec3::new(-deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        for o in Orders::new(&gr.params, s, DVec2::X, lambda, 1.0).iter() {
            let theta_o = (deg.to_radians().sin() + o.n as f64 * lambda / 1.3e-6).asin();
            let want = DVec3::new(theta_o.sin(), 0.0, theta_o.cos());
            assert!(
                angle(up(o.centre), want) < 1e-6,
                "{lambda} {deg}° n {}",
                o.n
            );
        }
    }
}

#[test]
fn efficiencies_are_bessel_squares_summing_to_one_over_all_orders() {
    // A coarse grating at normal incidence: every order |n| ≤ 32 leaves within 0.6° of the normal, so
    // υ is one value, kb, to 3e−5 relative, and Σ J_n² over the orders = 1 (J_n(5)² < 1e−17 for n > 32).
    let gr = grating(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"2000\"/><float name=\"height\" value=\"0.4377\"/>\
         <integer name=\"lobeCount\" value=\"32\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf>",
    );
    let lambda = 550e-9;
    let orders = Orders::new(&gr.params, DVec3::Z, DVec2::Y, lambda, 1.0);
    assert_eq!(orders.len(), 65);
    assert!((orders.total() - 1.0).abs() < 1e-6, "{}", orders.total());
    // Each order against the series with its own υ_n = k (b/2)(1 + cos ϑo,n).
    let k = TAU / lambda;
    for o in orders.iter() {
        let cos_o = (1.0 - o.centre.length_squared()).sqrt();
        let ups = k * 0.5 * 0.4377e-6 * (1.0 + cos_o);
        let want = bessel_series(o.n, ups).powi(2);
        assert!(
            (o.efficiency - want).abs() < 1e-12,
            "n {}: {} vs {want}",
            o.n,
            o.efficiency
        );
    }
    assert!((k * 0.4377e-6 - 5.0).abs() < 1e-3);
}

/// An unpolarised beam of unit radiance from ŝ with transverse coherence σ (m) and σzz = 1 m.
pub(super) fn coherent_beam(lambda: f64, s: DVec3, sigma: f64) -> Beam {
    let mut b = Beam::emitted(lambda, 1.0, Frame::from_z(-s), 0.0, 0.0);
    b.r = 1.0;
    b.theta_x = DMat2::IDENTITY * (sigma * sigma * b.k() * b.k());
    b.theta_y = b.theta_x;
    b.sigma_zz = 1.0;
    b
}

fn s0(g: &WaveGrating, lambda: f64, b: &Beam, s: DVec3, r_perp: DVec2, uv: Vec2) -> f64 {
    let wl = one_wl((lambda * 1e9) as f32);
    let ctx = WaveContext::new(uv, &wl);
    let mut beams = [*b];
    g.scatter_beams(&mut beams, s, up(r_perp), false, &ctx);
    assert!(beams[0].is_valid(), "{beams:?}");
    beams[0].radiance()
}

/// ∫ f over the square of half-width `h` about `c` (Gauss–Legendre 48²): [∫f, ∫f·x, ∫f·y, ∫f·x², ∫f·y²].
pub(super) fn window(c: DVec2, h: f64, f: impl Fn(DVec2) -> f64) -> [f64; 5] {
    let mut m = [0.0; 5];
    for (i, mi) in m.iter_mut().enumerate() {
        *mi = gauss_legendre(-h, h, 48, |x| {
            gauss_legendre(-h, h, 48, |y| {
                let v = f(c + DVec2::new(x, y));
                v * [1.0, x, y, x * x, y * y][i]
            })
        });
    }
    m
}

#[test]
fn coherent_lobes_sit_on_the_orders_with_bessel_powers_and_width_one_over_k_sigma() {
    // Copper, ζ-tested in full evaluation: a 1 mm-coherent beam makes lobes of width ~1e−4 about each
    // order; their centroid is the oracle direction (the Fresnel slope shifts it by ~w² ≈ 1e−8), their
    // power J_n(υ_n)² × the unpolarised Fresnel reflectance at the order's half-vector (varying by
    // ~w² over the lobe), their variance along the groove axis (ŷ here) 1/(kσ)² at normal incidence.
    let (eta, kappa) = (0.27, 3.4);
    let gr = grating(&format!(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.5\"/><float name=\"height\" value=\"0.2\"/>\
         <spectrum name=\"eta\" value=\"{eta}\"/><spectrum name=\"k\" value=\"{kappa}\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf>"
    ));
    let sigma = 1e-3;
    let uv = Vec2::new(0.3, 0.6);
    for (lambda, deg, az) in [
        (450e-9, 0.0, 0.0),
        (600e-9, 30.0, 20.0),
        (800e-9, 50.0, 250.0),
    ] {
        let s = toward_az(deg, az);
        let b = coherent_beam(lambda, s, sigma);
        let k = TAU / lambda;
        let w = 1.0 / (k * sigma);
        let mut seen = 0;
        for n in -3..=3 {
            let Some(d) = oracle_direction(s, DVec2::Y, n, lambda / 1.5e-6) else {
                continue;
            };
            let c = d.truncate();
            if c.length() > 0.95 {
                continue;
            }
            seen += 1;
            let m = window(c, 9.0 * w, |p| s0(&gr, lambda, &b, s, p, uv));
            let centroid = c + DVec2::new(m[1], m[2]) / m[0];
            let err = angle(up(centroid), d);
            assert!(
                err < 1e-6,
                "λ {lambda} {deg}° n {n}: centroid off by {err} rad"
            );
            let ups = k * 0.5 * 0.2e-6 * (s.z + d.z);
            let h = (s + d).normalize();
            let want = bessel_series(n, ups).powi(2) * conductor_reflectance(s.dot(h), eta, kappa);
            assert!(
                (m[0] / want - 1.0).abs() < 1e-4,
                "λ {lambda} {deg}° n {n}: power {} vs {want}",
                m[0]
            );
            if deg == 0.0 {
                let var_g = m[4] / m[0] - (m[2] / m[0]).powi(2);
                assert!(
                    (var_g / (w * w) - 1.0).abs() < 0.01,
                    "variance {var_g} vs {}",
                    w * w
                );
            }
        }
        assert!(seen >= 3, "{seen}");
    }
}

#[test]
fn weakly_coherent_light_smears_the_orders_into_one_broad_lobe() {
    let gr = grating(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.2\"/><float name=\"height\" value=\"0.15\"/></bsdf>",
    );
    let lambda = 550e-9;
    let uv = Vec2::new(0.5, 0.5);
    let c1 = DVec2::new(0.0, lambda / 1.2e-6);
    let mid = c1 * 0.5;
    let coherent = coherent_beam(lambda, DVec3::Z, 100e-6);
    let peak = s0(&gr, lambda, &coherent, DVec3::Z, c1, uv);
    let between = s0(&gr, lambda, &coherent, DVec3::Z, mid, uv);
    assert!(peak > 1e3 && between < 1e-30 * peak, "{peak} {between}");
    // σ = 10 nm ≪ λ: lobe width 1/(kσ) ≈ 8.8 ≫ the order spacing 0.46: nearly flat over the orders.
    let weak = coherent_beam(lambda, DVec3::Z, 10e-9);
    let at_c1 = s0(&gr, lambda, &weak, DVec3::Z, c1, uv);
    let at_mid = s0(&gr, lambda, &weak, DVec3::Z, mid, uv);
    let at_0 = s0(&gr, lambda, &weak, DVec3::Z, DVec2::ZERO, uv);
    assert!(at_c1 > 0.0 && at_c1 < 1.0, "{at_c1}");
    assert!((at_mid / at_c1 - 1.0).abs() < 0.01 && (at_0 / at_c1 - 1.0).abs() < 0.01);
}

#[test]
fn envelope_albedo_is_the_sum_of_the_propagating_efficiencies() {
    // A lossless base (η = i: |r_s| = |r_p| = 1 at every angle): ∫ f cos dω = Σ_n J_n(υ_n)² over the
    // propagating orders |n| ≤ N (the table of disk masses is good to 3e−4).
    assert!((conductor_reflectance(0.3, 0.0, 1.0) - 1.0).abs() < 1e-12);
    let gr = wave(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.2\"/><float name=\"height\" value=\"0.25\"/>\
         <string name=\"material\" value=\"none\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf>",
    );
    for lambda in [360.0f32, 550.0, 830.0] {
        let lp = lambda as f64 * 1e-9 / 1.2e-6;
        let k = TAU / (lambda as f64 * 1e-9);
        for (deg, az) in [(0.0, 0.0), (40.0, 90.0), (70.0, 30.0)] {
            let s = toward_az(deg, az);
            let mut want = 0.0;
            for n in -3..=3 {
                if let Some(d) = oracle_direction(s, DVec2::Y, n, lp) {
                    want += bessel_series(n, k * 0.5 * 0.25e-6 * (s.z + d.z)).powi(2);
                }
            }
            let want = want.min(1.0);
            let wl = one_wl(lambda);
            let ctx = WaveContext::new(Vec2::new(0.4, 0.4), &wl);
            let got = disk_quad(24, 64, |p| {
                gr.eval_scalar(s.as_vec3(), up(p).as_vec3(), false, &ctx)[0] as f64
            });
            assert!(
                (got / want - 1.0).abs() < 1e-3,
                "{lambda} nm {deg}°: {got} vs {want}"
            );
        }
    }
}

#[test]
fn a_dielectric_base_reflects_s_polarised_light_at_brewster() {
    let gr = grating(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"1.5\"/><float name=\"height\" value=\"0.1\"/>\
         <bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/></bsdf></bsdf>",
    );
    let brewster = 1.5f64.atan().to_degrees();
    let s = toward_az(brewster, 0.0);
    let lambda = 550e-9;
    let b = coherent_beam(lambda, s, 1e-3);
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [b];
    gr.scatter_beams(&mut beams, s, DVec3::new(-s.x, -s.y, s.z), false, &ctx);
    let st = beams[0].stokes();
    // x̂ = s in the outgoing frame: fully s-polarised is S1 = +S0.
    assert!(st.0.x > 0.0 && st.0.y / st.0.x > 0.9999, "{st:?}");
}

#[test]
fn finite_at_grazing_angles_the_evanescent_boundary_and_the_spectrum_ends() {
    // Pitch 0.72 µm at 360 nm: order ±2 at normal incidence lies exactly on the rim (|r̂⊥| = 1).
    let gr = grating(
        "<bsdf type=\"grating\"><float name=\"pitch\" value=\"0.72\"/><float name=\"height\" value=\"0.3\"/>\
         <string name=\"gratingType\" value=\"radial\"/></bsdf>",
    );
    assert_finite_everywhere(&gr);
    // The rim order is kept (|r̂⊥| = 1 to rounding) or dropped, but nothing beyond it exists.
    let o = Orders::new(&gr.params, DVec3::Z, DVec2::X, 360e-9, 1.0);
    assert!(o.iter().all(|o| o.centre.length() <= 1.0 && o.n.abs() <= 2));
}

/// Envelope, pdf, samples and full evaluations are finite and physical at grazing angles, at 360 and
/// 830 nm, at several uv of a radial grating and coherences from 1 nm to 1 mm.
pub(super) fn assert_finite_everywhere(gr: &WaveGrating) {
    let w = WaveBsdf::Grating(Box::new(gr.clone()));
    let dirs = [
        DVec3::Z,
        toward_az(89.99, 10.0),
        toward_az(60.0, 90.0),
        DVec3::new(1.0, 0.0, 1e-9).normalize(),
    ];
    for lambda in [360.0f32, 830.0] {
        let wl = one_wl(lambda);
        for uv in [
            Vec2::new(0.5, 0.5),
            Vec2::new(0.5, 0.9),
            Vec2::new(0.1, 0.5),
        ] {
            let bctx = BsdfContext::new(uv, &wl);
            let ctx = WaveContext::new(uv, &wl);
            for &s in &dirs {
                for &r in &dirs {
                    let (si, ri) = (s.as_vec3(), r.as_vec3());
                    let f = w.eval(si, ri, &bctx)[0];
                    let p = w.pdf(si, ri, &bctx);
                    let e = w.eval_scalar(si, ri, false, &ctx)[0];
                    assert!(
                        f.is_finite() && f >= 0.0 && p.is_finite() && p >= 0.0 && e.is_finite()
                    );
                    for sigma in [1e-9, 1e-6, 1e-3] {
                        let mut beams = [coherent_beam(lambda as f64 * 1e-9, s, sigma)
                            .with_stokes(Stokes::new(1.0, 0.2, -0.5, 0.6))];
                        w.scatter_beams(&mut beams, s, r, false, &ctx);
                        let b = &beams[0];
                        assert!(b.is_valid() && b.radiance().is_finite(), "{b:?}");
                        assert!(b.stokes().is_physical(1e-9), "{:?}", b.stokes());
                    }
                }
                for i in 0..16 {
                    let u = (i as f32 + 0.5) / 16.0;
                    if let Some(smp) = w.sample(s.as_vec3(), u, Vec2::new(u, 1.0 - u), &bctx) {
                        assert!(smp.f[0].is_finite() && smp.pdf.is_finite() && smp.pdf > 0.0);
                        assert!(!smp.delta && smp.wo.z > 0.0);
                    }
                }
            }
        }
    }
}

/// Builds the wave model of `<bsdf type="grating">` around `base` (the base on line 3 of g.xml):
/// the model or the error message, and the build warnings.
pub(super) fn build_grating(base: &str) -> (std::result::Result<WaveBsdf, String>, Vec<String>) {
    let doc = format!("<scene version=\"0.6.0\">\n<bsdf type=\"grating\">\n{base}</bsdf></scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("g.xml"), &Default::default()).unwrap();
    let objs = t.root.props.objects(plt_xml::ObjectKind::Bsdf);
    let mut log = Vec::new();
    let mut cache = crate::BuildCache::new();
    let b = build_wave_bsdf(objs[0], &mut cache, &WaveSettings::default(), &mut log);
    (b.map_err(|e| e.to_string()), cache.take_warnings())
}

#[test]
fn bases_without_a_known_fresnel_matrix_are_refused_under_bdpt_plt() {
    for base in [
        "<bsdf type=\"plastic\"/>",
        "<bsdf type=\"roughplastic\"/>",
        "<bsdf type=\"phong\"/>",
        "<bsdf type=\"twosided\"><bsdf type=\"conductor\"/></bsdf>",
    ] {
        let e = match build_grating(base).0 {
            Ok(b) => panic!("{base}: built {}", b.model_name()),
            Err(e) => e,
        };
        // Located, and saying what is accepted.
        assert!(
            e.contains("g.xml:3")
                && e.contains("conductor or dielectric")
                && e.contains("roughconductor, roughdielectric")
                && e.contains("diffuse"),
            "{e}"
        );
    }
    // The accepted ones map to a grating, with its line before its base's.
    for (base, model) in [
        (
            "<bsdf type=\"conductor\"/>",
            "sinusoidal phase grating on a smooth conductor",
        ),
        (
            "<bsdf type=\"conductor\"><float name=\"q\" value=\"0.1\"/></bsdf>",
            "sinusoidal phase grating on a rough conductor",
        ),
        (
            "<bsdf type=\"roughconductor\"/>",
            "sinusoidal phase grating on a rough conductor",
        ),
        (
            "<bsdf type=\"roughdielectric\"/>",
            "sinusoidal phase grating on a rough dielectric",
        ),
    ] {
        let doc = format!("<scene version=\"0.6.0\"><bsdf type=\"grating\">{base}</bsdf></scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("g.xml"), &Default::default()).unwrap();
        let log = describe(
            &[t.root.props.objects(plt_xml::ObjectKind::Bsdf)[0]],
            &WaveSettings::default(),
        )
        .unwrap();
        assert!(
            log.len() == 2 && log[0].contains(&format!("grating → {model}")),
            "{log:?}"
        );
    }
}

#[test]
fn one_pass_scatter_and_envelope_equal_the_two_evaluations() {
    // scatter_beams_scalar builds each wavelength's orders once for the beams and the envelope: its
    // beams are scatter_beams' bit for bit; its scalar is eval_scalar's bit for bit at directions
    // exact in f32 and, at f64 directions, eval_scalar's at their f32 rounding (≤ 6e−8) within
    // that rounding times the envelope's log-gradient — O(1) for these lobes 4–9 wide in r̂⊥
    // (σ²_min's) and the Fresnel factor: 1e−5 relative.
    let g = grating(
        r#"<bsdf type="grating"><float name="pitch" value="4"/><float name="height" value="0.25"/>
           <string name="gratingType" value="radial"/><string name="material" value="Al"/></bsdf>"#,
    );
    let wl = SampledWavelengths::<4>::sample_visible(0.37);
    let ctx = WaveContext::new(Vec2::new(0.3, 0.6), &wl);
    let beams: [Beam; 4] = std::array::from_fn(|i| {
        let mut b = Beam::emitted(wl.lambda(i) as f64 * 1e-9, 1.0, Frame::IDENTITY, 1e-6, 1e-6);
        b.propagate(1.0, 1.0);
        b
    });
    let mut checked = 0;
    for (th_s, az_s, th_r, az_r) in [
        (20.0, 30.0, 25.0, 200.0),
        (55.0, 200.0, 50.0, 20.0),
        (70.0, 10.0, 5.0, 120.0),
        (35.0, 90.0, 80.0, 270.0),
    ] {
        let exact = (
            toward_az(th_s, az_s).as_vec3().as_dvec3(),
            toward_az(th_r, az_r).as_vec3().as_dvec3(),
        );
        let nudged = (
            (exact.0 + DVec3::new(3e-9, -2e-9, 1e-9)).normalize(),
            (exact.1 + DVec3::new(-1e-9, 4e-9, 2e-9)).normalize(),
        );
        // (The nudged directions are not f32 numbers: they take the rounding path.)
        assert_ne!(nudged.0, nudged.0.as_vec3().as_dvec3());
        assert_ne!(nudged.1, nudged.1.as_vec3().as_dvec3());
        for (s, r) in [exact, nudged] {
            let frame = Frame::from_z(-s);
            let mut apart = beams.map(|mut b| {
                b.frame = frame;
                b
            });
            let mut once = apart;
            g.scatter_beams(&mut apart, s, r, false, &ctx);
            let f = g.scatter_beams_scalar(&mut once, s, r, false, &ctx);
            assert_eq!(once, apart, "beams at {s} → {r}");
            let want = g.eval_scalar(s.as_vec3(), r.as_vec3(), false, &ctx);
            for i in 0..4 {
                assert!(want[i] > 0.0, "a lit configuration: {want:?}");
                if (s, r) == exact {
                    assert_eq!(f[i].to_bits(), want[i].to_bits(), "{s} → {r}");
                } else {
                    let rel = (f[i] / want[i] - 1.0).abs();
                    assert!(rel < 1e-5, "{s} → {r}: {} vs {} ({rel:e})", f[i], want[i]);
                }
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 8);
}
