//! Film output through the renderer: alpha (pixel coverage) under `path` and `bdpt`, the EXR
//! channels `pixelFormat`/`channelNames`/`componentFormat` produce, and located errors for bad
//! formats.

use crate::checkpoint::{self, Settings};
use crate::render::{render, RenderOptions, RenderResult};
use crate::scene::Scene;
use std::path::Path;

/// A 16×16 view (fov 90°: the image plane z = 1 spans x, y ∈ [−1, 1], 1/8 per pixel) of a
/// rectangle at z = 2 covering camera x < 2·e with e = 0.3/8: one pixel column is covered by a
/// fraction 0.3, eight columns fully, seven not at all; a constant environment lights it and is
/// the background. Box filter: a pixel's alpha is the fraction of its own samples that hit.
fn half_covered_xml(integrator: &str, film_extra: &str) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="{integrator}"><integer name="maxDepth" value="2"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="90"/>
            <sampler type="independent"><integer name="sampleCount" value="256"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="16"/><integer name="height" value="16"/>
                <rfilter type="box"/>
                {film_extra}
            </film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld"><scale x="5" y="5"/><translate x="-4.925" z="2"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
        </shape>
        <emitter type="constant"><spectrum name="radiance" value="1"/></emitter>
        </scene>"#
    )
}

fn scene(xml: &str) -> Scene {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    Scene::build(&tree).unwrap()
}

fn render_scene(s: &Scene) -> RenderResult {
    render(
        s,
        &RenderOptions {
            seed: Some(3),
            threads: 2,
            wavelengths: 4,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap()
}

/// Alpha is 1 on geometry and 0 on the background exactly, and the edge column's mean alpha is
/// the covered fraction 0.3: each pixel's alpha is a mean of 256 Bernoulli(0.3) samples
/// (σ = √(0.3·0.7/256) ≈ 0.029), the column mean of 16 such pixels has σ ≈ 0.0072, so ±0.04 is
/// over 5σ. Colour is not premultiplied: background pixels keep the environment (radiance 1).
/// Both integrators give the same coverage (it depends only on the camera rays).
#[test]
fn rgba_alpha_is_coverage_under_path_and_bdpt() {
    for integrator in ["path", "bdpt"] {
        let r = render_scene(&scene(&half_covered_xml(integrator, "")));
        let alpha = r.accumulation.develop_alpha();
        let col = |x: usize| (0..16).map(|y| alpha[y * 16 + x]).collect::<Vec<f32>>();
        let (mut full, mut empty, mut edge) = (0, 0, Vec::new());
        for x in 0..16 {
            let c = col(x);
            if c.iter().all(|a| *a == 1.0) {
                full += 1;
            } else if c.iter().all(|a| *a == 0.0) {
                empty += 1;
                for y in 0..16 {
                    let rgb = r.image.rgb(x, y);
                    assert!(
                        (rgb[1] - 1.0).abs() < 0.02,
                        "{integrator}: background {rgb:?}"
                    );
                }
            } else {
                assert!(
                    c.iter().all(|a| *a > 0.0 && *a < 1.0),
                    "{integrator}: {c:?}"
                );
                edge.push(c.iter().sum::<f32>() / 16.0);
            }
        }
        assert_eq!(
            (full, empty, edge.len()),
            (8, 7, 1),
            "{integrator}: {edge:?}"
        );
        assert!(
            (edge[0] - 0.3).abs() < 0.04,
            "{integrator}: edge alpha {}",
            edge[0]
        );
    }
}

/// The EXR holds the channels Mitsuba 0.6 names (prefixed by `channelNames` for a list), in f16
/// for `float16` (within f16 rounding of the f32 values), next to the f32 sums; a file read back
/// keeps its sums exactly and its output format, which is what `plt merge` writes again.
#[test]
fn exr_channels_follow_pixel_and_component_format() {
    let dir = tempfile::tempdir().unwrap();
    let extra = r#"<string name="pixelFormat" value="rgba, luminance"/>
        <string name="channelNames" value="color, lum"/>
        <string name="componentFormat" value="float16"/>"#;
    let s = scene(&half_covered_xml("path", extra));
    let r = render_scene(&s);
    let file = dir.path().join("out.exr");
    checkpoint::write(&file, &r.accumulation, &Settings::default(), &s.film.output).unwrap();
    let c = plt_image::read_exr_channels(&file).unwrap();
    let mut names: Vec<&str> = c.channels.iter().map(|(n, _)| n.as_str()).collect();
    names.sort();
    assert_eq!(
        names,
        [
            "color.A",
            "color.B",
            "color.G",
            "color.R",
            "lum.Y",
            "plt.alpha",
            "plt.sum.X",
            "plt.sum.Y",
            "plt.sum.Z",
            "plt.weight"
        ]
    );
    let mut half = c.half.clone();
    half.sort();
    assert_eq!(half, ["color.A", "color.B", "color.G", "color.R", "lum.Y"]);
    let exact = r.accumulation.develop_xyz(0);
    for (got, want) in c.channel("lum.Y").unwrap().iter().zip(&exact) {
        assert!((got - want[1]).abs() <= want[1].abs() * 2f32.powi(-11) + 1e-7);
    }
    let stored = checkpoint::read_stored(&file, &s.film.filter).unwrap();
    assert_eq!(stored.acc, r.accumulation, "the sums stay exact");
    assert_eq!(stored.output, s.film.output);
    // float32: the same planes, exactly
    let s32 = scene(&half_covered_xml(
        "path",
        r#"<string name="pixelFormat" value="xyz"/><string name="componentFormat" value="float32"/>"#,
    ));
    let f32_file = dir.path().join("xyz.exr");
    checkpoint::write(
        &f32_file,
        &r.accumulation,
        &Settings::default(),
        &s32.film.output,
    )
    .unwrap();
    let c = plt_image::read_exr_channels(&f32_file).unwrap();
    assert!(c.half.is_empty() && c.channel("R").is_none());
    let y: Vec<f32> = exact.iter().map(|v| v[1]).collect();
    assert_eq!(c.channel("Y").unwrap(), y.as_slice());
}

/// Unknown pixel or component formats and mismatched channel names are errors at the
/// parameter's line (line 9 of the scene: the film's extra parameters) naming what was expected.
#[test]
fn bad_formats_are_located_errors() {
    let cases = [
        (
            r#"<string name="pixelFormat" value="rgbx"/>"#,
            "expected one of luminance",
        ),
        (
            r#"<string name="componentFormat" value="uint32"/>"#,
            "float16 or float32",
        ),
        (
            r#"<string name="pixelFormat" value="rgb,xyz"/>"#,
            "one name per format",
        ),
    ];
    for (extra, expect) in cases {
        let xml = half_covered_xml("path", extra);
        let tree = plt_xml::load_str(&xml, Path::new("test.xml"), &Default::default()).unwrap();
        let e = Scene::build(&tree).err().expect("refused").to_string();
        assert!(e.contains("test.xml:9:") && e.contains(expect), "{e}");
    }
    let ldr = half_covered_xml("path", "").replace("hdrfilm", "ldrfilm");
    let ldr = ldr.replace(
        "<rfilter type=\"box\"/>",
        "<rfilter type=\"box\"/><string name=\"pixelFormat\" value=\"xyz\"/>",
    );
    let tree = plt_xml::load_str(&ldr, Path::new("test.xml"), &Default::default()).unwrap();
    let e = Scene::build(&tree).err().expect("refused").to_string();
    assert!(
        e.contains("test.xml:8:") && e.contains("expected one of luminance"),
        "{e}"
    );
}
