//! `thinfilm` over conductors and dielectrics, and `steinberg2021coating`.

use super::*;
use plt_spectrum::SampledWavelengths;

fn film(xml: &str) -> ThinFilm {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
    let b = crate::build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap();
    assert!(t.unused_warnings().is_empty(), "{:?}", t.unused_warnings());
    match b {
        Bsdf::ThinFilm(f) => f,
        other => panic!("{}", other.type_name()),
    }
}

#[test]
fn classical_thin_film_reflects_the_airy_figures() {
    // The spec's scarab: 3 µm, n = 1.5 on η = 0.2 + 3i, normal incidence.
    let f = film(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"3000\"/><float name=\"filmIOR\" value=\"1.5\"/>\
         <string name=\"extIOR\" value=\"vacuum\"/>\
         <bsdf type=\"conductor\"><spectrum name=\"eta\" value=\"0.2\"/><spectrum name=\"k\" value=\"3\"/><string name=\"extEta\" value=\"vacuum\"/></bsdf></bsdf>",
    );
    let wl = SampledWavelengths::<2>::from_parts([550.0, 650.0], [1.0, 1.0]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let s = f.sample(Vec3::Z, 0.5, Vec2::splat(0.5), &ctx).unwrap();
    let r = s.f * s.wo.z / s.pdf;
    assert!(
        (r[0] - 0.853).abs() < 5e-4 && (r[1] - 0.932).abs() < 5e-4,
        "{r:?}"
    );
}

#[test]
fn bad_substrates_and_thickness_are_located_errors() {
    let err = |xml: &str| {
        let doc = format!("<scene version=\"0.6.0\">\n{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
        crate::build_bsdf(
            t.root.props.objects(ObjectKind::Bsdf)[0],
            &mut BuildCache::new(),
        )
        .unwrap_err()
        .to_string()
    };
    let e = err("<bsdf type=\"thinfilm\"><bsdf type=\"diffuse\"/></bsdf>");
    assert!(
        e.contains("f.xml:2") && e.contains("must be a conductor, dielectric, roughconductor, roughdielectric, plastic or roughplastic, got diffuse"),
        "{e}"
    );
    let e = err("<bsdf type=\"thinfilm\"/>");
    assert!(e.contains("exactly one nested bsdf"), "{e}");
    let e = err("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"-3\"/><bsdf type=\"conductor\"/></bsdf>");
    assert!(e.contains("thickness must be ≥ 0"), "{e}");
}

fn any(xml: &str) -> Bsdf {
    let doc = format!("<scene version=\"0.6.0\">{xml}</scene>");
    let t = plt_xml::load_str(&doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
    let b = crate::build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap();
    assert!(t.unused_warnings().is_empty(), "{:?}", t.unused_warnings());
    b
}

/// The mean sample weight per wavelength over stratified `u` (the albedo of a delta BSDF).
fn delta_albedo(b: &Bsdf, wi: Vec3, ctx: &BsdfContext<4>) -> [f32; 4] {
    let n = 4000;
    let mut sum = [0.0f64; 4];
    for k in 0..n {
        let u = (k as f32 + 0.5) / n as f32;
        if let Some(s) = b.sample(wi, u, Vec2::splat(0.5), ctx) {
            let w = s.weight();
            for (i, v) in sum.iter_mut().enumerate() {
                *v += w[i] as f64;
            }
        }
    }
    sum.map(|v| (v / n as f64) as f32)
}

#[test]
fn a_film_on_glass_conserves_energy_from_both_sides() {
    // Lossless film and substrate: R + T = 1 per wavelength from outside, from inside, and beyond
    // the critical angle inside (importance mode: no radiance scaling).
    let b = any("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"700\"/><float name=\"filmIOR\" value=\"1.33\"/>\
         <bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/></bsdf></bsdf>");
    let wl = SampledWavelengths::<4>::from_parts([400.0, 500.0, 600.0, 700.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl).with_mode(crate::TransportMode::Importance);
    for wi in [
        Vec3::Z,
        Vec3::new(0.7, 0.0, 0.714),
        Vec3::new(0.3, 0.2, -0.93),
        Vec3::new(0.9, 0.0, -0.436),
    ] {
        let a = delta_albedo(&b, wi.normalize(), &ctx);
        for v in a {
            // Stratified u: the branch choice is exact to 1/4000.
            assert!((v - 1.0).abs() < 1e-3, "{wi}: {a:?}");
        }
    }
}

#[test]
fn a_quarter_wave_coat_on_glass_reflects_nothing_at_its_design_wavelength() {
    // n_f = √1.5, d = 550 nm/(4 n_f) on n = 1.5 glass, all in vacuum: the classic AR coat.
    let d = 550.0 / (4.0 * 1.5f32.sqrt());
    let b = any(&format!(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"{d}\"/><float name=\"filmIOR\" value=\"{}\"/>\
         <bsdf type=\"dielectric\"><float name=\"intIOR\" value=\"1.5\"/><string name=\"extIOR\" value=\"vacuum\"/></bsdf></bsdf>",
        1.5f32.sqrt()
    ));
    let wl = SampledWavelengths::<4>::from_parts([550.0, 400.0, 700.0, 830.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    // The reflection branch's weight times its probability is the reflectance per wavelength.
    let s = b.sample(Vec3::Z, 0.0, Vec2::splat(0.5), &ctx).unwrap();
    let r = s.weight() * s.pdf;
    // Uncoated glass reflects 4 %; the coat ≈ 0 at 550 nm and less than bare glass elsewhere.
    assert!(r[0] < 1e-6, "{r:?}");
    for i in 1..4 {
        assert!(r[i] > 1e-3 && r[i] < 0.04, "{r:?}");
    }
}

#[test]
fn a_film_on_a_nearly_smooth_rough_metal_reflects_like_the_smooth_film() {
    let smooth = any(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"400\"/>\
         <bsdf type=\"conductor\"><string name=\"material\" value=\"Al\"/></bsdf></bsdf>",
    );
    let rough = any("<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"400\"/>\
         <bsdf type=\"roughconductor\"><string name=\"material\" value=\"Al\"/><float name=\"alpha\" value=\"0.002\"/></bsdf></bsdf>");
    let wl = SampledWavelengths::<4>::from_parts([420.0, 510.0, 590.0, 680.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let wi = Vec3::new(0.5, 0.0, 0.866);
    let s = smooth.sample(wi, 0.5, Vec2::splat(0.5), &ctx).unwrap();
    let want = s.weight();
    let n = 400;
    let mut sum = [0.0f32; 4];
    for k in 0..n {
        let u2 = Vec2::new(
            (k % 20) as f32 / 20.0 + 0.025,
            (k / 20) as f32 / 20.0 + 0.025,
        );
        if let Some(s) = rough.sample(wi, 0.5, u2, &ctx) {
            let w = s.weight();
            for (i, v) in sum.iter_mut().enumerate() {
                *v += w[i] / n as f32;
            }
        }
    }
    // α = 0.002: the facets tilt by ~0.1°, and masking is ~1e−5: the same reflectance to 1e−3.
    for i in 0..4 {
        assert!((sum[i] - want[i]).abs() < 1e-3, "{sum:?} vs {want:?}");
    }
    // …and the film makes a difference (the test could tell a missing film).
    let al = plt_spectrum::ior::conductor("Al").unwrap();
    let air = 1.0 / 1.000277;
    let bare = crate::fresnel::fresnel_conductor_spectral(
        wi.z,
        &(al.eta.sample(&wl) * air),
        &(al.k.sample(&wl) * air),
    );
    assert!(
        (0..4).any(|i| (bare[i] - want[i]).abs() > 0.02),
        "{bare:?} {want:?}"
    );
}

#[test]
fn steinberg2021coating_is_a_film_in_micrometres_over_a_beckmann_metal() {
    let a = any("<bsdf type=\"steinberg2021coating\"><float name=\"thickness\" value=\"0.5\"/>\
         <float name=\"sigma\" value=\"0.1\"/><string name=\"material\" value=\"Au\"/><float name=\"coatingIOR\" value=\"1.4\"/></bsdf>");
    let b = any(&format!(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"500\"/><float name=\"filmIOR\" value=\"1.4\"/>\
         <string name=\"extIOR\" value=\"vacuum\"/><bsdf type=\"roughconductor\"><string name=\"distribution\" value=\"beckmann\"/>\
         <float name=\"alpha\" value=\"{}\"/><string name=\"material\" value=\"Au\"/></bsdf></bsdf>",
        0.1f32 * std::f32::consts::SQRT_2
    ));
    let wl = SampledWavelengths::<4>::from_parts([420.0, 510.0, 590.0, 680.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let wi = Vec3::new(0.3, 0.1, 0.95).normalize();
    for wo in [Vec3::new(-0.3, -0.1, 0.95), Vec3::new(-0.5, 0.2, 0.84)] {
        let wo = wo.normalize();
        let (fa, fb) = (a.eval(wi, wo, &ctx), b.eval(wi, wo, &ctx));
        for i in 0..4 {
            assert!(
                fa[i] > 0.0 && (fa[i] - fb[i]).abs() < 1e-5 * fb[i],
                "{fa:?} {fb:?}"
            );
        }
    }
    let err = {
        let doc = "<scene version=\"0.6.0\">\n<bsdf type=\"steinberg2021coating\"/></scene>";
        let t = plt_xml::load_str(doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
        crate::build_bsdf(
            t.root.props.objects(ObjectKind::Bsdf)[0],
            &mut BuildCache::new(),
        )
        .unwrap_err()
        .to_string()
    };
    assert!(
        err.contains("f.xml:2") && err.contains("thickness (µm) is required"),
        "{err}"
    );
}
