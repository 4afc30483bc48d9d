//! `plastic`/`roughplastic` as a dielectric coat over an ideal depolariser: the base is the classical
//! plugin's diffuse term exactly, a black base leaves the coat's Fresnel reflection (s-polarised at
//! Brewster's angle, total within 1 % of the Gaussian-surface oracle), and a white base conserves
//! energy.

use super::tests::{
    beam, model_reflectance, one_wl, oracle_reflectance, scattered_s0, toward, up, wave,
};
use super::*;
use glam::{DVec2, DVec3};
use plt_beam::fresnel_real::dielectric_reflectance;
use std::f64::consts::TAU;

fn rough_plastic(alpha: f64, rho: f64) -> WaveBsdf {
    wave(&format!(
        "<bsdf type=\"roughplastic\"><float name=\"intIOR\" value=\"1.5\"/><float name=\"extIOR\" value=\"1\"/>\
         <float name=\"alpha\" value=\"{alpha}\"/><spectrum name=\"diffuseReflectance\" value=\"{rho}\"/></bsdf>"
    ))
}

/// The coarse disk quadrature (48 radii × 96 angles): smooth integrands only.
fn disk(f: impl Fn(DVec2) -> f64) -> f64 {
    super::tests::disk_quad(48, 96, f)
}

#[test]
fn the_base_is_the_classical_diffuse_term() {
    // The smooth coat has no smooth lobe: the wave envelope is the base alone, and equals the classical
    // term to 2e−4 (ours takes F_dr from the Stokes relation with ∫(1 − F) cos/π by quadrature, the
    // classical plugin from Mitsuba's fitted F_dr,int; the two differ by ≈ 7e−5).
    let classical = |xml: &str| {
        let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("p.xml"), &Default::default()).unwrap();
        crate::build_bsdf(
            t.root.props.objects(plt_xml::ObjectKind::Bsdf)[0],
            &mut crate::BuildCache::new(),
        )
        .unwrap()
    };
    let xml = "<bsdf type=\"plastic\"><spectrum name=\"diffuseReflectance\" value=\"0.7\"/></bsdf>";
    let (w, c) = (wave(xml), classical(xml));
    let wl = SampledWavelengths::<4>::sample_uniform(0.4);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    for (a, b) in [(0.0, 10.0), (40.0, -70.0), (85.0, 30.0)] {
        let (wi, wo) = (toward(a).as_vec3(), toward(b).as_vec3());
        let (x, y) = (w.eval(wi, wo, &ctx), c.eval(wi, wo, &ctx));
        for i in 0..4 {
            assert!((x[i] - y[i]).abs() <= 2e-4 * y[i], "{x:?} {y:?}");
        }
    }
}

#[test]
fn a_black_rough_plastic_reflects_like_its_gaussian_coat() {
    // Black base: the reflectance is the coat's, α F(ϑi) + (1 − α)∫ lobe F(ĥ) (the Gaussian-surface
    // oracle with the microfacet-matched q, σs of the mapping).
    let alpha = 0.2;
    let b = rough_plastic(alpha, 0.0);
    let g = build::gaussian_for_microfacet(alpha);
    for lambda in [400.0f32, 700.0] {
        let k = TAU / (lambda as f64 * 1e-9);
        let width = (1.0 / g.sigma_s2_m2 + k * k / TAU).sqrt() / k;
        for deg in [0.0, 45.0, 70.0] {
            let want = oracle_reflectance(g.q_m, g.sigma_s2_m2, lambda as f64, deg, |c| {
                dielectric_reflectance(c, 1.5).0
            });
            let got = model_reflectance(&b, lambda, deg, 8.0 * width);
            assert!(
                (got - want).abs() <= 0.01 * want,
                "{lambda} nm {deg}°: {got} vs {want}"
            );
        }
    }
}

#[test]
fn a_black_rough_plastic_polarises_at_brewster() {
    let b = rough_plastic(0.05, 0.0);
    let s = toward(1.5f64.atan().to_degrees());
    let wl = one_wl(550.0);
    let ctx = WaveContext::new(Vec2::ZERO, &wl);
    let mut beams = [beam(550.0, s)];
    b.scatter_beams(&mut beams, s, DVec3::new(-s.x, 0.0, s.z), false, &ctx);
    let st = beams[0].stokes().0;
    assert!(st.x > 0.0 && st.y / st.x > 0.9, "mostly s-polarised: {st}");
}

#[test]
fn a_white_rough_plastic_conserves_energy() {
    // Under maximally incoherent light (the envelope, `eval_scalar`) and under the test beam (the full
    // evaluation): coat + base = 1 within 2 % (the base's internal diffuse reflectance is the
    // classical plugin's, tabulated for the microfacet interface, not for this coat).
    for alpha in [0.01, 0.3, 1.0] {
        let (white, black) = (rough_plastic(alpha, 1.0), rough_plastic(alpha, 0.0));
        let g = build::gaussian_for_microfacet(alpha);
        let wl = one_wl(550.0);
        let ctx = WaveContext::new(Vec2::ZERO, &wl);
        let k = TAU / 550e-9;
        let width = (1.0 / g.sigma_s2_m2 + k * k / TAU).sqrt() / k;
        for deg in [0.0, 60.0, 85.0] {
            let s = toward(deg);
            let sf = s.as_vec3();
            let mirror = Vec3::new(-sf.x, -sf.y, sf.z);
            let envelope = |b: &WaveBsdf| {
                b.eval_scalar(sf, mirror, true, &ctx)[0] as f64 * s.z
                    + disk(|p| b.eval_scalar(sf, up(p).as_vec3(), false, &ctx)[0] as f64)
            };
            let incoherent = envelope(&white);
            // The coat (possibly a narrow lobe) on its own fine grid; the base (smooth) as the
            // difference of the two, in which the coat cancels point by point.
            let coat = model_reflectance(&black, 550.0, deg, 8.0 * width);
            let base = disk(|p| {
                scattered_s0(&white, 550.0, s, up(p), false)
                    - scattered_s0(&black, 550.0, s, up(p), false)
            });
            for (what, total) in [("envelope", incoherent), ("full", coat + base)] {
                assert!(
                    (total - 1.0).abs() < 0.02,
                    "α {alpha} {deg}° {what}: {total} (coat {coat}, base {base})"
                );
            }
        }
    }
}

/// The coat's ∫T 2μ dμ from the table's precomputed nodes is the node-by-node rule to 4e−15 (its α
/// at the nodes from the fast exponential, 1e−15 relative of libm's, each moving T by at most
/// 1e−15·α|F − ρ| ≤ 1e−15), for lobes from needle-thin to wider than the disk and across the
/// visible range (and the kcorrelation mixture, which keeps the node-by-node rule, is unchanged by
/// construction).
#[test]
fn coat_mean_from_the_table_nodes_is_the_node_by_node_rule() {
    for alpha in [0.05, 0.16, 0.5] {
        let WaveBsdf::Coated(c) = rough_plastic(alpha, 0.5) else {
            panic!("roughplastic builds a coat")
        };
        let wl = plt_spectrum::SampledWavelengths::<4>::sample_visible(0.37);
        for o in c.coat.optics(&wl, true) {
            for std in [1e-4, 1e-3, 0.02, 0.3, 1.0, 7.0, 2e3] {
                let parts = [(1.0, std)];
                let (fast, slow) = (
                    c.coat.coat_mean(&o, &parts),
                    c.coat.coat_mean_by_nodes(&o, &parts),
                );
                assert!(
                    (fast - slow).abs() <= 4e-15,
                    "α {alpha} std {std}: {fast} vs {slow}"
                );
            }
        }
    }
}

/// The envelope's memo of the coat's ∫T 2μ dμ returns exactly `coat_mean`'s numbers, for repeated
/// and interleaved calls of coats that differ only in roughness (same index, same table widths at
/// the same wavelength) or in index, at the same wavelengths, more keys than the memo has entries.
#[test]
fn coat_mean_memo_is_coat_mean() {
    let coats: Vec<_> = [(0.05, 1.5), (0.3, 1.5), (0.3, 1.33), (0.16, 2.0)]
        .iter()
        .map(|&(alpha, ior)| {
            let xml = format!(
                "<bsdf type=\"roughplastic\"><float name=\"intIOR\" value=\"{ior}\"/>\
                 <float name=\"alpha\" value=\"{alpha}\"/></bsdf>"
            );
            match wave(&xml) {
                WaveBsdf::Coated(c) => c,
                _ => panic!("roughplastic builds a coat"),
            }
        })
        .collect();
    let mut n = 0;
    for round in 0..3 {
        for u in [0.37, 0.81, 0.37] {
            let wl = plt_spectrum::SampledWavelengths::<4>::sample_visible(u);
            for c in &coats {
                for o in c.coat.optics(&wl, true) {
                    for std in [0.02, 7.0, 0.3] {
                        let parts = [(1.0, std)];
                        let (memo, direct) = (
                            c.coat.coat_mean_memo(&o, &parts, None),
                            c.coat.coat_mean(&o, &parts),
                        );
                        assert_eq!(memo.to_bits(), direct.to_bits(), "round {round} std {std}");
                        n += 1;
                    }
                }
            }
        }
    }
    // 96 keys (4 coats, 2 wavelength sets, 4 lanes, 3 widths): more than the memo's 64 entries.
    assert_eq!(n, 3 * 3 * 4 * 4 * 3);
}

/// The coat's transmittances and ∫T 2μ dμ with a single lobe's width axis found once
/// (`coat_transmittance`'s form) are the per-call lookups' numbers, bit for bit, at every angle
/// (grazing and normal included), lobe width (beyond the table at both ends) and wavelength.
#[test]
fn width_axis_found_once_is_the_per_call_lookup() {
    for (alpha, ior) in [(0.05, 1.5), (0.3, 1.33), (0.6, 2.0)] {
        let xml = format!(
            "<bsdf type=\"roughplastic\"><float name=\"intIOR\" value=\"{ior}\"/>\
             <float name=\"alpha\" value=\"{alpha}\"/></bsdf>"
        );
        let WaveBsdf::Coated(c) = wave(&xml) else {
            panic!("roughplastic builds a coat");
        };
        for u in [0.0, 0.37, 0.999] {
            let wl = plt_spectrum::SampledWavelengths::<4>::sample_visible(u);
            for o in c.coat.optics(&wl, true) {
                for std in [1e-5, 1e-3, 0.02, 0.4, 7.0, 1e4] {
                    let parts = [(1.0, std)];
                    let w = super::gaussian::GaussianInterface::single_lobe_axis(&parts);
                    assert!(w.is_some());
                    for cos in [0.0, 1e-7, 0.1, 0.5, 0.93, 1.0] {
                        let (a, b) = (
                            c.coat
                                .transmittance_at(&o, cos, &parts, w, &mut Default::default()),
                            c.coat.transmittance(&o, cos, &parts),
                        );
                        assert_eq!(a.to_bits(), b.to_bits(), "α {alpha} std {std} cos {cos}");
                    }
                    let (a, b) = (
                        c.coat.coat_mean_at(&o, &parts, w),
                        c.coat.coat_mean(&o, &parts),
                    );
                    assert_eq!(a.to_bits(), b.to_bits(), "α {alpha} std {std}");
                    let m = c.coat.coat_mean_memo(&o, &parts, w);
                    assert_eq!(m.to_bits(), b.to_bits(), "α {alpha} std {std}");
                }
            }
        }
    }
    // Two lobes have no single width: the mixture's own lookups.
    assert!(
        super::gaussian::GaussianInterface::single_lobe_axis(&[(0.5, 0.1), (0.5, 0.2)]).is_none()
    );
}
