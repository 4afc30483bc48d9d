//! `bdpt_plt` against `bdpt` and analytic optics: the solve changes nothing where the wave BSDFs equal
//! their envelopes, and applies the polarisation where they do not (Malus's law).

use super::{run, scene};
use crate::test_scenes::cornell_xml;

/// `xml` with its integrator replaced by `bdpt_plt` of the given `model` (and `maxDepth`).
fn with_plt(xml: &str, model: &str, max_depth: i32) -> String {
    let start = xml.find("<integrator").unwrap();
    let end = xml.find("</integrator>").unwrap() + "</integrator>".len();
    format!(
        "{}<integrator type=\"bdpt_plt\"><integer name=\"maxDepth\" value=\"{max_depth}\"/><string name=\"model\" value=\"{model}\"/></integrator>{}",
        &xml[..start],
        &xml[end..]
    )
}

fn with_bdpt(xml: &str, max_depth: i32) -> String {
    let start = xml.find("<integrator").unwrap();
    let end = xml.find("</integrator>").unwrap() + "</integrator>".len();
    format!(
        "{}<integrator type=\"bdpt\"><integer name=\"maxDepth\" value=\"{max_depth}\"/></integrator>{}",
        &xml[..start],
        &xml[end..]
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
    let xml = cornell_xml(16, 16, 4, "box").replacen(
        r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.725, 0.71, 0.68"/></bsdf>"#,
        r#"<bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>"#,
        1,
    );
    assert!(xml.contains("roughconductor"));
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
