//! `bdpt_plt` against `bdpt` and analytic optics: the solve changes nothing where the wave BSDFs equal
//! their envelopes, and applies the polarisation where they do not (Malus's law).

use super::{run, scene};
use crate::test_scenes::cornell_xml;

/// `xml` with its `<integrator>` element replaced by `element`.
fn with_integrator(xml: &str, element: &str) -> String {
    let start = xml.find("<integrator").unwrap();
    let end = xml.find("</integrator>").unwrap() + "</integrator>".len();
    format!("{}{element}{}", &xml[..start], &xml[end..])
}

/// `xml` with its integrator replaced by `bdpt_plt` of the given `model` (and `maxDepth`).
pub(super) fn with_plt(xml: &str, model: &str, max_depth: i32) -> String {
    with_integrator(
        xml,
        &format!(
            "<integrator type=\"bdpt_plt\"><integer name=\"maxDepth\" value=\"{max_depth}\"/><string name=\"model\" value=\"{model}\"/></integrator>"
        ),
    )
}

fn with_bdpt(xml: &str, max_depth: i32) -> String {
    with_integrator(
        xml,
        &format!("<integrator type=\"bdpt\"><integer name=\"maxDepth\" value=\"{max_depth}\"/></integrator>"),
    )
}

#[test]
fn on_a_diffuse_scene_the_coherent_solve_is_bdpt() {
    // The ideal depolariser's full evaluation is its envelope (Lambert), so every strategy's ratio is
    // 1 up to rounding: the same image as bdpt with the same seed, not just within noise.
    let xml = cornell_xml(24, 24, 4, "box");
    let plt = run(&scene(&with_plt(&xml, "coherent", 5)), 4, 7, 2, 0);
    let classical = run(&scene(&with_bdpt(&xml, 5)), 4, 7, 2, 0);
    let (mut sa, mut sb) = (0.0f64, 0.0f64);
    for (a, b) in plt.image.data.iter().zip(&classical.image.data) {
        assert!((a - b).abs() <= 1e-4 * b.abs().max(1e-3), "{a} vs {b}");
        sa += *a as f64;
        sb += *b as f64;
    }
    assert!(sb > 0.0 && (sa / sb - 1.0).abs() < 1e-5, "{sa} vs {sb}");
}

#[test]
fn the_radiometric_model_is_bdpt_exactly() {
    // A rough conductor would make `auto` choose the coherent model; forced radiometric keeps the
    // classical materials and no solve: bdpt's image, bit for bit.
    // Gratings (ceiling and back wall) render as their base surface classically: also exact.
    let xml = cornell_xml(16, 16, 4, "box")
        .replacen(
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>"#,
            r#"<bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>"#,
            1,
        )
        .replacen(
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>"#,
            r#"<bsdf type="grating"><float name="pitch" value="1.5"/><float name="height" value="0.3"/></bsdf>"#,
            2,
        );
    assert!(xml.contains("roughconductor") && xml.contains("grating"));
    let s = scene(&with_plt(&xml, "radiometric", 5));
    assert_eq!(s.wave_model.as_ref().unwrap().model.name(), "radiometric");
    let auto = scene(&with_plt(&xml, "auto", 5));
    assert_eq!(auto.wave_model.as_ref().unwrap().model.name(), "coherent");
    let a = run(&s, 4, 3, 2, 0);
    let b = run(&scene(&with_bdpt(&xml, 5)), 4, 3, 2, 0);
    assert_eq!(a.image.data, b.image.data);
}

/// An area light seen through two ideal polariser sheets at `theta1`, `theta2` (degrees).
fn malus_xml(theta1: f64, theta2: f64) -> String {
    let sheet = |z: f64, theta: f64| {
        format!(
            r#"<shape type="rectangle">
                <transform name="toWorld"><scale value="3"/><translate z="{z}"/></transform>
                <bsdf type="polarizer"><float name="theta" value="{theta}"/></bsdf>
            </shape>"#
        )
    };
    format!(
        r#"<scene version="0.6.0">
        <integrator type="bdpt"><integer name="maxDepth" value="4"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="2"/>
            <transform name="toWorld"><lookat origin="0, 0, 0" target="0, 0, -1" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="2"/></sampler>
            <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        </sensor>
        {s1}{s2}
        <shape type="rectangle">
            <transform name="toWorld"><scale value="5"/><translate z="-3"/></transform>
            <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter>
        </shape>
        </scene>"#,
        s1 = sheet(-1.0, theta1),
        s2 = sheet(-2.0, theta2),
    )
}

#[test]
fn two_polarisers_follow_malus_s_law() {
    // Classically each sheet passes half of the (unpolarised) light: ¼. The solve polarises: the
    // first sheet passes ½, the second cos²(Δθ) of that. (A narrow view: off-axis rays see the
    // sheets' axes projected, a real second-order effect of ideal sheets at oblique incidence.)
    for (t1, t2) in [(0.0f64, 0.0f64), (10.0, 70.0), (30.0, 75.0), (-20.0, 70.0)] {
        let xml = malus_xml(t1, t2);
        let plt = run(&scene(&with_plt(&xml, "coherent", 4)), 2, 1, 1, 0);
        let classical = run(&scene(&xml), 2, 1, 1, 0);
        let (a, b): (f64, f64) = (
            plt.image.data.iter().map(|v| *v as f64).sum(),
            classical.image.data.iter().map(|v| *v as f64).sum(),
        );
        let want = 2.0 * (t2 - t1).to_radians().cos().powi(2);
        assert!(b > 0.0, "the light is seen");
        if want < 1e-9 {
            assert!(a < 1e-6 * b, "crossed: {a} vs {b}");
        } else {
            assert!(
                (a / b - want).abs() < 1e-4 * want.max(1.0),
                "Δθ {}: {} vs {want}",
                t2 - t1,
                a / b
            );
        }
    }
}

#[test]
fn coherent_renders_are_finite_and_the_same_for_any_thread_count() {
    let xml = cornell_xml(12, 12, 2, "box").replacen(
        r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>"#,
        r#"<bsdf type="roughconductor"><float name="alpha" value="0.05"/></bsdf>"#,
        1,
    );
    let s = scene(&with_plt(&xml, "auto", 6));
    assert_eq!(s.wave_model.as_ref().unwrap().model.name(), "coherent");
    // `run` asserts that no sample was non-finite.
    let one = run(&s, 2, 5, 1, 0);
    for threads in [2, 3] {
        assert_eq!(
            run(&s, 2, 5, threads, 0).image.data,
            one.image.data,
            "{threads} threads"
        );
    }
}

/// Smooth glass (n = 1.5 in vacuum) seen at Brewster's angle reflecting an area light, through the
/// sensor analyser `analyser` (XML properties of the sensor).
fn brewster_xml(analyser: &str) -> String {
    let tb = 1.5f64.atan();
    let (c, s) = (5.0 * tb.cos(), 5.0 * tb.sin());
    format!(
        r#"<scene version="0.6.0">
        <integrator type="bdpt_plt"><integer name="maxDepth" value="3"/><string name="model" value="coherent"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="2"/>{analyser}
            <transform name="toWorld"><lookat origin="0, {c}, {s}" target="0, 0, 0" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
            <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="10"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="dielectric"><float name="intIOR" value="1.5"/><float name="extIOR" value="1"/></bsdf>
        </shape>
        <shape type="rectangle">
            <transform name="toWorld"><lookat origin="0, {c}, -{s}" target="0, 0, 0" up="0, 1, 0"/></transform>
            <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter>
        </shape>
        </scene>"#
    )
}

#[test]
fn a_brewster_reflection_is_s_polarised_in_the_image_frame() {
    // The plane of incidence is the image's vertical plane, so s is along the image's x̂ (0°): the
    // analyser at 0° passes all of the reflection, at 90° none, at 45° half; a half-strength
    // analyser at 90° passes (1 − ½)·1 + ½·0.
    let sum = |analyser: &str| -> f64 {
        let r = run(&scene(&brewster_xml(analyser)), 4, 9, 2, 0);
        r.image.data.iter().map(|v| *v as f64).sum()
    };
    let open = sum("");
    assert!(open > 0.0, "the reflection is seen");
    // The view spans ±1° about Brewster's angle, where R_p/R_s stays below 2e−4 (tolerance 1e−3);
    // across it the s axis turns by up to ±1° about x̂, so S2/S0 varies by ±0.035 and, sampled by
    // 256 jittered rays, averages to 0 within ~1.5e−3 (tolerance 5e−3 for the 45° analyser).
    for (xml, want, tol) in [
        (r#"<float name="polarizer" value="0"/>"#, 1.0, 1e-3),
        (r#"<float name="polarizer" value="90"/>"#, 0.0, 1e-3),
        (r#"<float name="polarizer" value="45"/>"#, 0.5, 5e-3),
        (
            r#"<float name="polarizer" value="90"/><float name="polarizerIntensity" value="0.5"/>"#,
            0.5,
            1e-3,
        ),
        (
            r#"<float name="polarizer" value="90"/><boolean name="isPolarizer" value="false"/>"#,
            1.0,
            1e-9,
        ),
    ] {
        let r = sum(xml) / open;
        assert!((r - want).abs() < tol, "{xml}: {r} vs {want}");
    }
}

/// A 300 nm film of n = 1.5 on η = 0.2 + 3i (the spec's scarab materials, thin enough for one broad
/// fringe across the visible, so that its colour survives the RGB average) seen at `deg` from its normal in the mirror
/// reflection of an area light whose radiators have area `a` (m²) and solid angle `omega` (sr).
fn film_xml(integrator: &str, deg: f64, a: f64, omega: f64) -> String {
    let t = deg.to_radians();
    let (c, s) = (5.0 * t.cos(), 5.0 * t.sin());
    let up = if deg == 0.0 { "0, 0, 1" } else { "0, 1, 0" };
    format!(
        r#"<scene version="0.6.0">
        {integrator}
        <sensor type="perspective">
            <float name="fov" value="1"/>
            <transform name="toWorld"><lookat origin="0, {c}, {s}" target="0, 0, 0" up="{up}"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
            <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/><rfilter type="box"/></film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="10"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="thinfilm"><float name="thickness" value="300"/><float name="filmIOR" value="1.5"/>
                <string name="extIOR" value="vacuum"/>
                <bsdf type="conductor"><spectrum name="eta" value="0.2"/><spectrum name="k" value="3"/><string name="extEta" value="vacuum"/></bsdf>
            </bsdf>
        </shape>
        <shape type="{light_shape}">
            <transform name="toWorld"><lookat origin="0, {c}, -{s}" target="0, 0, 0" up="{up}"/></transform>
            <emitter type="area"><rgb name="radiance" value="1, 1, 1"/>
                <float name="A" value="{a}"/><float name="Omega" value="{omega}"/></emitter>
        </shape>
        </scene>"#,
        light_shape = "rectangle",
    )
}

#[test]
fn a_thin_film_shows_its_fringes_only_to_coherent_light_at_oblique_incidence() {
    let plt = r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="3"/><string name="model" value="coherent"/></integrator>"#;
    let bdpt = r#"<integrator type="bdpt"><integer name="maxDepth" value="3"/></integrator>"#;
    let mean = |xml: &str| -> f64 {
        let r = run(&scene(xml), 4, 11, 1, 0);
        r.image.data.iter().map(|v| *v as f64).sum()
    };
    // σ² = r²λ²Ω/(2πA) at r = 5 m: Ω/A = 1e6 gives σ ≈ 1 mm ≫ the film's 0.23 µm shear at 45°;
    // Ω/A = 1e−12 gives σ ≈ 1 nm ≪ it.
    let (coherent, weak) = ((1e-12, 1e-6), (1.0, 1e-12));
    let airy = mean(&film_xml(bdpt, 45.0, 1e-6, 1e-6));
    let c45 = mean(&film_xml(plt, 45.0, coherent.0, coherent.1));
    let w45 = mean(&film_xml(plt, 45.0, weak.0, weak.1));
    // Coherent light: the classical (Airy) film along the same paths (σzz = 1 mm: a 1e−4 effect).
    assert!((c45 / airy - 1.0).abs() < 1e-3, "{c45} vs Airy {airy}");
    // Weakly coherent light: the incoherent sum, visibly another colour.
    assert!((w45 / airy - 1.0).abs() > 1e-2, "{w45} vs Airy {airy}");
    // In between (Ω/A = 1e−2: σ ≈ 0.1 µm, under half the shear, γ ≈ 0.07) the film is partially
    // coherent: closer to the incoherent sum than to Airy, but not equal to it.
    let m45 = mean(&film_xml(plt, 45.0, 1e-4, 1e-6));
    assert!(
        (m45 - w45).abs() < (m45 - airy).abs() && (m45 - w45).abs() > 1e-4 * w45,
        "{m45}: Airy {airy}, incoherent {w45}"
    );
    // (At normal incidence the film does not depend on the transverse coherence: the beam-level
    // tests of plt-materials show it; a render's rays are never exactly normal.)
}

/// The sums of the Stokes layers S0…S3 of a `bdpt_plt` render of `xml`.
pub(super) fn stokes_sums(xml: &str, spp: u32) -> [f64; 4] {
    let mut s = scene(xml);
    match &mut s.integrator {
        crate::integrators::IntegratorSettings::BdptPlt(p) => p.stokes = true,
        _ => panic!("not bdpt_plt"),
    }
    let r = run(&s, spp, 4, 2, 0);
    let layer = |name: &str| -> f64 {
        let (_, img) = r.layers.iter().find(|(n, _)| n == name).expect(name);
        img.data.iter().map(|v| *v as f64).sum()
    };
    let out = [layer("S0"), layer("S1"), layer("S2"), layer("S3")];
    let beauty: f64 = r.image.data.iter().map(|v| *v as f64).sum();
    assert!(
        (out[0] / beauty - 1.0).abs() < 1e-5,
        "S0 is the image: {} vs {beauty}",
        out[0]
    );
    out
}

#[test]
fn stokes_layers_are_in_the_image_frame() {
    // Light crosses the sheet at 40° (z = −2), then the one at 10° (z = −1, next to the camera); their
    // x̂ is the world +x, the image's right, and both frames have ẑ toward the camera: linear
    // polarisation at 10°, S1/S0 = cos 20°, S2/S0 = +sin 20° (turning from x̂ toward ŷ), S3 = 0.
    let s = stokes_sums(&with_plt(&malus_xml(10.0, 40.0), "coherent", 4), 2);
    let (c, n) = (20f64.to_radians().cos(), 20f64.to_radians().sin());
    assert!(
        (s[1] / s[0] - c).abs() < 1e-3
            && (s[2] / s[0] - n).abs() < 1e-3
            && (s[3] / s[0]).abs() < 1e-6,
        "{s:?}"
    );
    // Brewster: s-polarised along the image x̂ (the 1e−3 spread of S2 averages out).
    let s = stokes_sums(&brewster_xml(""), 4);
    assert!(
        (s[1] / s[0] - 1.0).abs() < 1e-3 && (s[2] / s[0]).abs() < 5e-3,
        "{s:?}"
    );
    // …and after an analyser at 90° nothing is left.
    let s = stokes_sums(&brewster_xml(r#"<float name="polarizer" value="90"/>"#), 4);
    let open = stokes_sums(&brewster_xml(""), 4)[0];
    assert!(s.iter().all(|v| v.abs() < 1e-3 * open), "{s:?}");
}

/// [`film_xml`] (45°) with its light replaced by `light` (shapes: the emitter and any mirror).
fn film_lit_by(integrator: &str, light: &str) -> String {
    let xml = film_xml(integrator, 45.0, 1e-6, 1e-6);
    let start = xml.rfind("<shape type=\"rectangle\">").unwrap();
    let end = xml.rfind("</scene>").unwrap();
    format!("{}{light}{}", &xml[..start], &xml[end..])
}

/// An area light of radiators A = 4e−6 m², Ω = 1e−6 sr (σ ≈ 0.5 µm at 5 m, 0.25 µm at 2.5 m,
/// against the film's 0.23 µm shear) at `origin`, facing `target`.
fn radiator(origin: &str, target: &str) -> String {
    format!(
        r#"<shape type="rectangle">
            <transform name="toWorld"><lookat origin="{origin}" target="{target}" up="1, 0, 0"/></transform>
            <emitter type="area"><rgb name="radiance" value="1, 1, 1"/>
                <float name="A" value="4e-6"/><float name="Omega" value="1e-6"/></emitter>
        </shape>"#
    )
}

#[test]
fn light_reaching_a_film_via_a_mirror_is_as_coherent_as_its_whole_path_is_long() {
    // r is the total path since emission (plt-spec §2): the same light folded by a mirror 2.5 m before
    // the film (2.5 + 2.5 m) shows the film as a light 5 m away does, with more fringe contrast (closer
    // to the coherent Airy colour) than a light 2.5 m away.
    let plt = r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="4"/><string name="model" value="coherent"/></integrator>"#;
    let bdpt = r#"<integrator type="bdpt"><integer name="maxDepth" value="4"/></integrator>"#;
    let h = 2.5 * std::f64::consts::FRAC_1_SQRT_2;
    let (far, near, mirror_at) = (
        format!("0, {}, {}", 2.0 * h, -2.0 * h),
        format!("0, {h}, {}", -h),
        (h, -h),
    );
    // The mirror at 2.5 m on the film's incoming ray folds it by 90°: the plane z = −h facing +z,
    // lit from (0, 2h, 0).
    let folded = format!(
        r#"<shape type="rectangle">
            <transform name="toWorld"><scale value="0.5"/><translate x="0" y="{}" z="{}"/></transform>
            <bsdf type="conductor"><string name="material" value="none"/></bsdf>
        </shape>{}"#,
        mirror_at.0,
        mirror_at.1,
        radiator(
            &format!("0, {}, 0", 2.0 * h),
            &format!("0, {}, {}", mirror_at.0, mirror_at.1)
        )
    );
    let sum = |xml: &str| -> f64 {
        let r = run(&scene(xml), 4, 5, 1, 0);
        r.image.data.iter().map(|v| *v as f64).sum()
    };
    let airy = sum(&film_lit_by(bdpt, &radiator(&far, "0, 0, 0")));
    let direct_far = sum(&film_lit_by(plt, &radiator(&far, "0, 0, 0")));
    let direct_near = sum(&film_lit_by(plt, &radiator(&near, "0, 0, 0")));
    let via_mirror = sum(&film_lit_by(plt, &folded));
    eprintln!("Airy {airy}, 5 m {direct_far}, 2.5 m {direct_near}, 2.5 + 2.5 m {via_mirror}");
    assert!(airy > 0.0 && via_mirror > 0.0);
    assert!(
        (via_mirror / direct_far - 1.0).abs() < 2e-3,
        "via the mirror {via_mirror} vs direct at 5 m {direct_far}"
    );
    let (d_near, d_mirror) = ((direct_near - airy).abs(), (via_mirror - airy).abs());
    assert!(
        d_mirror < 0.5 * d_near,
        "fringe contrast: |mirror − Airy| {d_mirror} vs |2.5 m − Airy| {d_near}"
    );
}
