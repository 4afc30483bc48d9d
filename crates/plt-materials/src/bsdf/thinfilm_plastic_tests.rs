//! `thinfilm` over `plastic` and `roughplastic`: energy balance of the lossless film on a white base,
//! the quarter-wave anti-reflection coat, a zero-thickness film against the bare plastic, and the
//! shared sampling checks. Oracles: energy conservation (white furnace), the closed-form AR condition
//! (n_f = √(n₀ n_s), d = λ/4n_f ⇒ R = 0), and the bare plugins.

use super::super::test_extra::*;
use super::super::test_util::*;
use super::*;
use plt_spectrum::SampledWavelengths;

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

fn film_over(thickness: f32, film_ior: f32, substrate: &str) -> Bsdf {
    any(&format!(
        "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"{thickness}\"/>\
         <float name=\"filmIOR\" value=\"{film_ior}\"/>{substrate}</bsdf>"
    ))
}

const WHITE: &str =
    "<bsdf type=\"plastic\"><spectrum name=\"diffuseReflectance\" value=\"1\"/></bsdf>";

fn wl4() -> SampledWavelengths<4> {
    SampledWavelengths::from_parts([400.0, 480.0, 560.0, 690.0], [1.0; 4])
}

/// Per wavelength: the specular albedo (the delta sample's weight × its probability) plus the
/// diffuse albedo by a 256 × 256 midpoint grid of cosine-distributed directions, ∫ f cos dω =
/// π · mean f. Uses `eval` and the delta branch only, not the diffuse sampler.
fn albedo_grid(b: &Bsdf, wi: Vec3, ctx: &BsdfContext<4>) -> [f64; 4] {
    let mut a = [0.0f64; 4];
    if let Some(s) = b.sample(wi, 0.0, Vec2::splat(0.5), ctx).filter(|s| s.delta) {
        let r = s.weight() * s.pdf;
        for (i, v) in a.iter_mut().enumerate() {
            *v += r[i] as f64;
        }
    }
    let n = 256;
    for k in 0..n * n {
        let u2 = Vec2::new(
            ((k % n) as f32 + 0.5) / n as f32,
            ((k / n) as f32 + 0.5) / n as f32,
        );
        let wo = crate::sampling::square_to_cosine_hemisphere(u2);
        let f = b.eval(wi, wo, ctx);
        for (i, v) in a.iter_mut().enumerate() {
            *v += f[i] as f64 * std::f64::consts::PI / (n * n) as f64;
        }
    }
    a
}

/// The mean sample weight over golden-ratio-stratified lobe choices `u` and a 256 × 256 grid of `u2`.
fn albedo_sampled(b: &Bsdf, wi: Vec3, ctx: &BsdfContext<4>) -> [f64; 4] {
    let n = 256;
    let mut a = [0.0f64; 4];
    let phi = 0.618_033_988_749_894_8f64;
    for k in 0..n * n {
        let u = ((k as f64 * phi).fract()) as f32;
        let u2 = Vec2::new(
            ((k % n) as f32 + 0.5) / n as f32,
            ((k / n) as f32 + 0.5) / n as f32,
        );
        if let Some(s) = b.sample(wi, u, u2, ctx) {
            let w = s.weight();
            for (i, v) in a.iter_mut().enumerate() {
                *v += w[i] as f64 / (n * n) as f64;
            }
        }
    }
    a
}

#[test]
fn a_film_on_white_plastic_conserves_energy() {
    // A strongly interfering film (n_f = 2.2 over n = 1.49, 480 nm): its reflectance swings by
    // tens of per cent across the wavelengths, so a wrong inner diffuse reflectance would show.
    let b = film_over(480.0, 2.2, WHITE);
    let bare = any(WHITE);
    let wl = wl4();
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    for deg in [0.0f32, 30.0, 60.0, 80.0] {
        let wi = Vec3::new(deg.to_radians().sin(), 0.0, deg.to_radians().cos());
        let a = albedo_grid(&b, wi, &ctx);
        let s = albedo_sampled(&b, wi, &ctx);
        let a0 = albedo_grid(&bare, wi, &ctx);
        for i in 0..4 {
            // White furnace: the grid's error on the smooth cosine-weighted integrand is ~1e−5,
            // the table's interpolation in λ ~1e−5; 1e−3 leaves room for neither to hide a bug
            // (a bare-interface inner reflectance is off by several per cent here).
            assert!(
                (a[i] - 1.0).abs() < 1e-3,
                "{deg}°: grid {a:?} (bare {a0:?})"
            );
            assert!((s[i] - 1.0).abs() < 1e-3, "{deg}°: sampled {s:?}");
        }
    }
    // A grey nonlinear base: below 1, and the sampler agrees with eval.
    let grey = film_over(
        480.0,
        2.2,
        "<bsdf type=\"plastic\"><float name=\"diffuseReflectance\" value=\"0.7\"/><boolean name=\"nonlinear\" value=\"true\"/></bsdf>",
    );
    let wi = Vec3::new(0.5, 0.0, 0.866);
    let (a, s) = (
        albedo_grid(&grey, wi, &ctx),
        albedo_sampled(&grey, wi, &ctx),
    );
    for i in 0..4 {
        assert!(a[i] < 1.0 && (a[i] - s[i]).abs() < 1e-3, "{a:?} {s:?}");
    }
}

#[test]
fn the_film_changes_the_plastic() {
    // The test above could pass with a film that does nothing: its specular reflection at 45° differs
    // from the bare coat's Fresnel 0.0505 (n = 1.49) by more than 0.05 at some wavelength.
    let b = film_over(480.0, 2.2, WHITE);
    let wl = wl4();
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let c = std::f32::consts::FRAC_1_SQRT_2;
    let wi = Vec3::new(c, 0.0, c);
    let s = b.sample(wi, 0.0, Vec2::splat(0.5), &ctx).unwrap();
    let r = s.weight() * s.pdf;
    let bare = crate::fresnel::fresnel_dielectric(c, 1.49 / 1.000277).0;
    assert!(
        (0..4).any(|i| (r[i] - bare).abs() > 0.05),
        "{r:?} vs {bare}"
    );
}

#[test]
fn a_quarter_wave_coat_on_plastic_cancels_its_mirror_at_the_design_wavelength() {
    let n_f = 1.49f32.sqrt();
    let d = 550.0 / (4.0 * n_f);
    let plastic = "<bsdf type=\"plastic\"><float name=\"intIOR\" value=\"1.49\"/><string name=\"extIOR\" value=\"vacuum\"/>\
                   <spectrum name=\"diffuseReflectance\" value=\"1\"/></bsdf>";
    let b = film_over(d, n_f, plastic);
    let bare = any(plastic);
    let wl = SampledWavelengths::<4>::from_parts([550.0, 400.0, 700.0, 830.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    let s = b.sample(Vec3::Z, 0.0, Vec2::splat(0.5), &ctx).unwrap();
    assert!(s.delta);
    let r = s.weight() * s.pdf;
    // Bare n = 1.49 reflects 3.87 %; the coat ≈ 0 at 550 nm and less than bare elsewhere.
    assert!(r[0] < 1e-6, "{r:?}");
    for i in 1..4 {
        assert!(r[i] > 1e-3 && r[i] < 0.0387, "{r:?}");
    }
    // …and the light it no longer reflects enters the base: more diffuse light at 550 nm.
    let (f, f0) = (
        b.eval(Vec3::Z, Vec3::Z, &ctx)[0],
        bare.eval(Vec3::Z, Vec3::Z, &ctx)[0],
    );
    assert!(f > f0 * 1.01, "{f} vs bare {f0}");
}

fn assert_same(a: &Bsdf, b: &Bsdf, what: &str) {
    let wl = wl4();
    let ctx = BsdfContext::new(Vec2::new(0.3, 0.4), &wl);
    let dirs = [
        Vec3::Z,
        Vec3::new(0.3, 0.1, 0.95).normalize(),
        Vec3::new(-0.8, 0.2, 0.3).normalize(),
        Vec3::new(0.99, 0.0, 0.02).normalize(),
    ];
    let close = |x: f32, y: f32| (x - y).abs() <= 1e-6 * y.abs().max(1e-3);
    for wi in dirs {
        for wo in dirs {
            let (fa, fb) = (a.eval(wi, wo, &ctx), b.eval(wi, wo, &ctx));
            for i in 0..4 {
                assert!(
                    close(fa[i], fb[i]),
                    "{what} eval {wi} {wo}: {fa:?} vs {fb:?}"
                );
            }
            let (pa, pb) = (a.pdf(wi, wo, &ctx), b.pdf(wi, wo, &ctx));
            assert!(close(pa, pb), "{what} pdf {pa} vs {pb}");
        }
        for u in [0.0f32, 0.02, 0.3, 0.9] {
            let u2 = Vec2::new(0.37, 0.71);
            let (sa, sb) = (a.sample(wi, u, u2, &ctx), b.sample(wi, u, u2, &ctx));
            match (sa, sb) {
                (Some(sa), Some(sb)) => {
                    assert!(
                        sa.delta == sb.delta && (sa.wo - sb.wo).length() < 1e-6,
                        "{what}"
                    );
                    let (wa, wb) = (sa.weight(), sb.weight());
                    for i in 0..4 {
                        assert!(
                            close(wa[i], wb[i]),
                            "{what} sample {wi} {u}: {wa:?} vs {wb:?}"
                        );
                    }
                }
                (None, None) => {}
                (x, y) => panic!("{what} {wi} {u}: {x:?} vs {y:?}"),
            }
        }
    }
}

#[test]
fn a_zero_thickness_film_is_the_bare_plastic() {
    // d = 0: the Airy sum is the bare interface's Fresnel coefficient (r01 + r12)/(1 + r01 r12) = r02,
    // and the inner diffuse reflectance's scale is 1 exactly. 1e−6 relative: f64 Airy vs f32 Fresnel.
    for plastic in [
        "<bsdf type=\"plastic\"><float name=\"diffuseReflectance\" value=\"0.6\"/></bsdf>",
        "<bsdf type=\"plastic\"><float name=\"diffuseReflectance\" value=\"0.6\"/><boolean name=\"nonlinear\" value=\"true\"/></bsdf>",
        "<bsdf type=\"roughplastic\"><float name=\"alpha\" value=\"0.2\"/><float name=\"diffuseReflectance\" value=\"0.6\"/></bsdf>",
        "<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"ggx\"/><float name=\"alpha\" value=\"0.05\"/></bsdf>",
    ] {
        assert_same(&film_over(0.0, 2.2, plastic), &any(plastic), plastic);
    }
}

#[test]
fn the_film_s_exterior_sets_the_plastic_s_relative_index() {
    // Under water (thinfilm extIOR 1.33) a zero-thickness film is the plastic written with that
    // exterior: the coat's relative index (and the rough coat's tables) follow the film's exterior.
    for ty in ["plastic", "roughplastic"] {
        let filmed = any(&format!(
            "<bsdf type=\"thinfilm\"><float name=\"thickness\" value=\"0\"/><float name=\"extIOR\" value=\"1.33\"/>\
             <bsdf type=\"{ty}\"><float name=\"intIOR\" value=\"1.6\"/></bsdf></bsdf>"
        ));
        let wet = any(&format!(
            "<bsdf type=\"{ty}\"><float name=\"intIOR\" value=\"1.6\"/><float name=\"extIOR\" value=\"1.33\"/></bsdf>"
        ));
        assert_same(&filmed, &wet, ty);
    }
}

#[test]
fn films_on_plastics_sample_their_own_pdf() {
    let smooth = film_over(
        350.0,
        1.8,
        "<bsdf type=\"plastic\"><float name=\"diffuseReflectance\" value=\"0.6\"/></bsdf>",
    );
    for kind in ["beckmann", "ggx"] {
        let rough = film_over(
            350.0,
            1.8,
            &format!("<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"{kind}\"/><float name=\"alpha\" value=\"0.2\"/>\
                      <float name=\"diffuseReflectance\" value=\"0.6\"/></bsdf>"),
        );
        for wi in [Vec3::new(0.1, 0.2, 0.97), Vec3::new(0.85, 0.0, 0.53)] {
            let wi = wi.normalize();
            chi2_check(&rough, wi);
            sample_matches_eval(&rough, wi);
        }
        no_nan_at_grazing(&rough);
        // A white base under a nearly smooth filmed coat: the loss is the interface's masking only.
        let white = film_over(
            350.0,
            1.8,
            &format!("<bsdf type=\"roughplastic\"><string name=\"distribution\" value=\"{kind}\"/><float name=\"alpha\" value=\"0.05\"/>\
                      <spectrum name=\"diffuseReflectance\" value=\"1\"/></bsdf>"),
        );
        for wi in [Vec3::Z, Vec3::new(0.6, 0.0, 0.8)] {
            let a = albedo_consistent(&white, wi);
            assert!(a > 0.95, "{kind}: {a}");
        }
    }
    for wi in [Vec3::new(0.2, 0.1, 0.97), Vec3::new(0.9, 0.0, 0.43)] {
        let wi = wi.normalize();
        chi2_check(&smooth, wi);
        sample_matches_eval(&smooth, wi);
    }
    no_nan_at_grazing(&smooth);
}

#[test]
fn films_on_plastics_are_finite_at_the_spectrum_ends() {
    let wl = SampledWavelengths::<4>::from_parts([360.0, 361.5, 829.0, 830.0], [1.0; 4]);
    let ctx = BsdfContext::new(Vec2::ZERO, &wl);
    for b in [
        film_over(600.0, 1.6, WHITE),
        film_over(600.0, 1.6, "<bsdf type=\"roughplastic\"/>"),
    ] {
        for wi in [Vec3::Z, Vec3::new(1.0, 0.0, 1e-6).normalize()] {
            for wo in [Vec3::Z, Vec3::new(0.0, 1.0, 1e-6).normalize()] {
                let f = b.eval(wi, wo, &ctx);
                assert!(f.is_finite() && f.min_component() >= 0.0, "{f:?}");
                assert!(b.pdf(wi, wo, &ctx).is_finite());
            }
            for u in [0.0, 0.5, 0.999] {
                if let Some(s) = b.sample(wi, u, Vec2::splat(0.3), &ctx) {
                    assert!(s.weight().is_finite() && s.pdf.is_finite(), "{s:?}");
                }
            }
        }
    }
}

#[test]
fn thinfilm_over_an_unsupported_plastic_like_child_names_it() {
    let doc = "<scene version=\"0.6.0\">\n<bsdf type=\"thinfilm\">\n<bsdf type=\"roughcoating\"><bsdf type=\"diffuse\"/></bsdf></bsdf></scene>";
    let t = plt_xml::load_str(doc, std::path::Path::new("f.xml"), &Default::default()).unwrap();
    let e = crate::build_bsdf(
        t.root.props.objects(ObjectKind::Bsdf)[0],
        &mut BuildCache::new(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("f.xml:3") && e.contains("got roughcoating"),
        "{e}"
    );
}
