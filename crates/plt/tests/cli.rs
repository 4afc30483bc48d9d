//! End-to-end behaviour of the `plt` binary: exit codes, error messages with file:line, no partial
//! images, the default output name, determinism across thread counts and `compare`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn plt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_plt"))
        .args(args)
        .output()
        .expect("run plt")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A tiny closed scene: a diffuse box lit by an area light, 16×16 pixels.
const SCENE: &str = r#"<?xml version="1.0"?>
<scene version="0.6.0">
    <default name="spp" value="4"/>
    <integrator type="path"><integer name="maxDepth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="toWorld"><lookat origin="0, 0, 1.5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/><integer name="height" value="16"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <shape type="cube">
        <transform name="toWorld"><scale value="2"/></transform>
        <boolean name="flipNormals" value="true"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.5"/>
        <emitter type="area"><rgb name="radiance" value="4"/></emitter>
    </shape>
</scene>
"#;

fn write_scene(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn renders_to_exr_and_png_and_reports_throughput() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    for out in ["out.exr", "out.png"] {
        let out = dir.path().join(out);
        let o = plt(&[
            "render",
            scene.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(out.is_file());
        let text = stderr(&o);
        assert!(
            text.contains("samples/s") && text.contains("rays/s"),
            "no statistics line: {text}"
        );
        // ... which ends with the peak resident memory (known on Linux, `unknown` elsewhere).
        let peak = text
            .lines()
            .find_map(|l| l.split_once(", peak RSS ").map(|(_, p)| p))
            .unwrap_or_else(|| panic!("no peak RSS in the statistics line: {text}"));
        if cfg!(target_os = "linux") {
            let mib: f64 = peak
                .strip_suffix(" MiB")
                .and_then(|m| m.parse().ok())
                .unwrap();
            assert!(
                mib > 1.0 && mib < 4096.0,
                "peak RSS {mib} MiB of a 16x16 render"
            );
        } else {
            assert!(
                peak.starts_with("unknown") || peak.ends_with("MiB"),
                "{peak}"
            );
        }
        let img = plt_image::read_image(&out).unwrap();
        assert_eq!((img.width, img.height), (16, 16));
        assert!(img.data.iter().all(|v| v.is_finite()));
        assert!(
            img.data.iter().any(|&v| v > 0.0),
            "the lit box renders black"
        );
    }
    // No temporary files are left beside the outputs.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 3, "unexpected files: {names:?}");
}

#[test]
fn default_output_is_next_to_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let o = plt(&["render", scene.to_str().unwrap(), "--spp", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("box.exr").is_file());
}

#[test]
fn image_is_identical_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let mut images = Vec::new();
    for threads in ["1", "2", "3"] {
        let out = dir.path().join(format!("t{threads}.exr"));
        let o = plt(&[
            "render",
            scene.to_str().unwrap(),
            "--threads",
            threads,
            "--seed",
            "7",
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        images.push(plt_image::read_image(&out).unwrap().data);
    }
    assert_eq!(images[0], images[1]);
    assert_eq!(images[0], images[2]);
}

#[test]
fn defines_and_spp_override_change_the_render() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let a = dir.path().join("a.exr");
    let b = dir.path().join("b.exr");
    let oa = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-D",
        "spp=1",
        "-o",
        a.to_str().unwrap(),
    ]);
    let ob = plt(&[
        "render",
        scene.to_str().unwrap(),
        "--spp",
        "2",
        "-o",
        b.to_str().unwrap(),
    ]);
    assert!(oa.status.success() && ob.status.success());
    assert!(stderr(&oa).contains(" 1 spp"), "{}", stderr(&oa));
    assert!(stderr(&ob).contains(" 2 spp"), "{}", stderr(&ob));
}

#[test]
fn malformed_xml_names_file_and_line_and_leaves_no_image() {
    let dir = tempfile::tempdir().unwrap();
    let broken = SCENE.replace("<shape type=\"sphere\">", "<shape type=\"sphere\"");
    let scene = write_scene(dir.path(), "broken.xml", &broken);
    let out = dir.path().join("out.exr");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let text = stderr(&o);
    assert!(text.contains("broken.xml:"), "no file:line in {text}");
    assert!(!text.contains("panicked"), "{text}");
    assert!(!out.exists());
}

#[test]
fn unknown_plugins_are_all_reported_with_locations() {
    let dir = tempfile::tempdir().unwrap();
    let text = SCENE
        .replace(
            "<rfilter type=\"box\"/>",
            "<rfilter type=\"nosuchfilter\"/>",
        )
        .replace("<bsdf type=\"diffuse\">", "<bsdf type=\"nosuchbsdf\">");
    let scene = write_scene(dir.path(), "unknown.xml", &text);
    let o = plt(&["check", scene.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("nosuchfilter") && err.contains("nosuchbsdf"),
        "{err}"
    );
    assert!(
        err.contains("unknown.xml:11:") && err.contains("unknown.xml:17:"),
        "{err}"
    );
}

#[test]
fn missing_mesh_file_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = SCENE.replace(
        "<shape type=\"sphere\">",
        "<shape type=\"obj\"><string name=\"filename\" value=\"missing.obj\"/></shape>\n    <shape type=\"sphere\">",
    );
    let scene = write_scene(dir.path(), "mesh.xml", &text);
    let o = plt(&["check", scene.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains("missing.obj") && err.contains("mesh.xml:"),
        "{err}"
    );
}

#[test]
fn misspelt_property_is_a_warning_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let text = SCENE.replace("name=\"fov\"", "name=\"fvo\"");
    let scene = write_scene(dir.path(), "typo.xml", &text);
    let o = plt(&["check", scene.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains("fvo") && err.contains("typo.xml:6:"), "{err}");
}

#[test]
fn check_prints_a_summary() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let o = plt(&["check", scene.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("ok") && out.contains("2 shapes"), "{out}");
}

#[test]
fn check_for_bdpt_plt_prints_one_mapping_line_per_material() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(
        dir.path(),
        "box.xml",
        &SCENE.replace(
            r#"<bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf>"#,
            r#"<bsdf type="roughconductor"><float name="alpha" value="0.1"/></bsdf>"#,
        ),
    );
    let o = plt(&["check", "--integrator", "bdpt_plt", scene.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let line = out
        .lines()
        .find(|l| l.contains("roughconductor → gaussian conductor"))
        .unwrap_or_else(|| panic!("no mapping line: {out}"));
    assert!(line.starts_with(&format!("{}:", scene.display())), "{line}");
    assert!(
        line.contains("q = ") && line.contains("α = 0.1000"),
        "{line}"
    );
    // A mapped rough BSDF depends on the coherence: the chosen model says so and where.
    let model = out
        .lines()
        .find(|l| l.starts_with("model (auto) "))
        .unwrap_or_else(|| panic!("no model line: {out}"));
    assert!(
        model.contains("coherent: roughconductor at") && model.contains("box.xml:"),
        "{model}"
    );
}

#[test]
fn unwritable_output_fails_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let out = dir.path().join("no/such/dir/out.exr");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("does not exist"), "{}", stderr(&o));
    let bad_ext = dir.path().join("out.tiff");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        bad_ext.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains(".exr or .png"), "{}", stderr(&o));
}

#[test]
fn compare_prints_the_statistics_and_honours_the_threshold() {
    let dir = tempfile::tempdir().unwrap();
    let a = dir.path().join("a.exr");
    let b = dir.path().join("b.exr");
    let img = |v: f32| plt_image::Image {
        width: 2,
        height: 1,
        channels: 3,
        data: vec![v; 6],
    };
    plt_image::write_exr(&a, &img(0.5)).unwrap();
    plt_image::write_exr(&b, &img(0.4)).unwrap();
    let o = plt(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(o.status.success());
    let line = String::from_utf8_lossy(&o.stdout);
    // (0.1)² / (0.4² + 0.01) = 0.01 / 0.17
    assert!(
        line.contains("rmse=0.100000") && line.contains("relmse=0.058824"),
        "{line}"
    );
    assert!(line.contains("mean_ratio=1.250000"), "{line}");
    let o = plt(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--max-relmse",
        "0.05",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let o = plt(&[
        "compare",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--max-relmse",
        "0.06",
    ]);
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn undefined_parameter_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = SCENE.replace("<default name=\"spp\" value=\"4\"/>", "");
    let scene = write_scene(dir.path(), "param.xml", &text);
    let o = plt(&["check", scene.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("$spp") || stderr(&o).contains("\"spp\""),
        "{}",
        stderr(&o)
    );
    let o = plt(&["check", scene.to_str().unwrap(), "-D", "spp=2"]);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// `--strategies K` on a bdpt scene writes one weighted and one unweighted EXR layer per strategy
/// of at most K segments; with maxDepth = K the weighted layers sum to the image. It is refused
/// (non-zero exit, nothing written) for other integrators and for PNG output.
#[test]
fn strategies_write_layers_for_bdpt_only() {
    let dir = tempfile::tempdir().unwrap();
    let bdpt = SCENE.replace(
        r#"<integrator type="path"><integer name="maxDepth" value="4"/></integrator>"#,
        r#"<integrator type="bdpt"><integer name="maxDepth" value="2"/></integrator>"#,
    );
    let scene = write_scene(dir.path(), "bdpt.xml", &bdpt);
    let out = dir.path().join("layers.exr");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--strategies",
        "2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let main = plt_image::read_image(&out).unwrap();
    let mut sum = vec![0.0f64; main.data.len()];
    let mut abs_sum = vec![0.0f64; main.data.len()];
    for name in ["s0t2", "s0t3", "s1t2", "s2t1"] {
        let l = plt_image::read_exr_layer(&out, name).unwrap();
        let u = plt_image::read_exr_layer(&out, &format!("{name}.unweighted")).unwrap();
        assert!(l.data.iter().chain(&u.data).all(|v| v.is_finite()));
        for (i, b) in l.data.iter().enumerate() {
            sum[i] += *b as f64;
            abs_sum[i] += b.abs() as f64;
        }
    }
    // The film's default componentFormat is float16: every layer value and the main value are
    // rounded to f16 (relative error ≤ 2⁻¹¹ each), on top of f32 summation (1e-4).
    let half_ulp = 2f64.powi(-11);
    for ((a, b), s) in sum.iter().zip(&main.data).zip(&abs_sum) {
        let b = *b as f64;
        assert!(
            (a - b).abs() <= half_ulp * (s + b.abs()) + 1e-4 * (1.0 + b.abs()),
            "{a} vs {b}"
        );
    }

    let path_scene = write_scene(dir.path(), "path.xml", SCENE);
    let refused = dir.path().join("refused.exr");
    let o = plt(&[
        "render",
        path_scene.to_str().unwrap(),
        "-o",
        refused.to_str().unwrap(),
        "--strategies",
        "1",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("not bdpt"), "{}", stderr(&o));
    let png = dir.path().join("refused.png");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
        "--strategies",
        "1",
    ]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("EXR"), "{}", stderr(&o));
    assert!(!refused.exists() && !png.exists());
}

#[test]
fn stokes_needs_bdpt_plt_and_an_exr() {
    let dir = tempfile::tempdir().unwrap();
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let out = dir.path().join("out.exr");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "--stokes",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("not bdpt_plt"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let png = dir.path().join("out.png");
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "bdpt_plt",
        "--stokes",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("EXR"),
        "{}",
        stderr(&o)
    );
    // An EXR gets the four layers.
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "bdpt_plt",
        "--stokes",
        "--spp",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for layer in ["S0", "S1", "S2", "S3"] {
        assert!(
            plt_image::read_exr_layer(&out, layer).is_ok(),
            "no layer {layer}"
        );
    }
}

/// An area light seen straight through `sheet` (XML of a shape between it and the camera, or
/// nothing), with `integrator`: 8×8 pixels.
fn sheet_scene(integrator: &str, sheet: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<scene version="0.6.0">
    {integrator}
    <sensor type="perspective">
        <float name="fov" value="20"/>
        <transform name="toWorld"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="2"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
    </sensor>
    {sheet}
    <shape type="rectangle">
        <transform name="toWorld"><scale value="4"/><translate z="-1"/></transform>
        <emitter type="area"><rgb name="radiance" value="1, 1, 1"/></emitter>
    </shape>
</scene>
"#
    )
}

const POLARIZER: &str = r#"<shape type="rectangle"><transform name="toWorld"><scale value="4"/></transform>
        <bsdf type="polarizer"><float name="theta" value="30"/></bsdf></shape>"#;

#[test]
fn dop_writes_the_degree_of_polarisation_for_bdpt_plt_only() {
    let dir = tempfile::tempdir().unwrap();
    let plt_integrator =
        r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="3"/></integrator>"#;
    let dop_of = |name: &str, sheet: &str| -> Vec<f32> {
        let scene = write_scene(dir.path(), name, &sheet_scene(plt_integrator, sheet));
        let dop = dir.path().join(format!("{name}.png"));
        let o = plt(&[
            "render",
            scene.to_str().unwrap(),
            "-q",
            "-o",
            dir.path().join(format!("{name}.exr")).to_str().unwrap(),
            "--dop",
            dop.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        plt_image::read_image(&dop).unwrap().data
    };
    // Light through an ideal polariser is fully polarised (DoP 1: white, 8-bit rounding aside) —
    // one diattenuating event alone would let model = auto pick the radiometric model, but the
    // Stokes output counts as a second; the bare unpolarised light has DoP 0 (black).
    let polarised = dop_of("polarised", POLARIZER);
    assert_eq!(polarised.len(), 8 * 8 * 3);
    assert!(polarised.iter().all(|v| *v > 0.99), "{polarised:?}");
    let bare = dop_of("bare", "");
    assert!(bare.iter().all(|v| *v < 0.01), "{bare:?}");

    // A classical integrator has no Stokes vector: a clear error, no files.
    let scene = write_scene(
        dir.path(),
        "path.xml",
        &sheet_scene(r#"<integrator type="path"/>"#, POLARIZER),
    );
    let (out, dop) = (dir.path().join("p.exr"), dir.path().join("p.png"));
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--dop",
        dop.to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains("not bdpt_plt"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists() && !dop.exists());
    // The preview is a PNG.
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "bdpt_plt",
        "-o",
        out.to_str().unwrap(),
        "--dop",
        dir.path().join("p.exr").to_str().unwrap(),
    ]);
    assert!(
        !o.status.success() && stderr(&o).contains(".png"),
        "{}",
        stderr(&o)
    );
}

/// The `wavelengths=` word of `plt info FILE`.
fn info_wavelengths(file: &Path) -> String {
    let o = plt(&["info", file.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout).into_owned();
    line.split_whitespace()
        .find_map(|w| w.strip_prefix("wavelengths="))
        .unwrap_or_else(|| panic!("no wavelengths= in {line}"))
        .to_string()
}

#[test]
fn spectral_samples_set_the_wavelengths_unless_overridden() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.exr");
    let render = |spectral: &str, extra: &[&str]| -> Output {
        let integrator = format!(
            r#"<integrator type="bdpt_plt"><integer name="spectralSamples" value="{spectral}"/></integrator>"#
        );
        let scene = write_scene(dir.path(), "s.xml", &sheet_scene(&integrator, ""));
        let mut args = vec!["render", scene.to_str().unwrap(), "-q", "-o"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        plt(&args)
    };
    // The scene's spectralSamples is rendered, silently.
    let o = render("8", &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!stderr(&o).contains("spectralSamples"), "{}", stderr(&o));
    assert_eq!(info_wavelengths(&out), "8");
    // An explicit --wavelengths wins, and says so once.
    let o = render("8", &["--wavelengths", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stderr(&o).matches("overrides").count(), 1, "{}", stderr(&o));
    assert_eq!(info_wavelengths(&out), "2");
    // ...and says nothing when they agree.
    let o = render("2", &["--wavelengths", "2"]);
    assert!(!stderr(&o).contains("overrides"), "{}", stderr(&o));
    // An unsupported count is an error listing the supported ones, unless overridden.
    std::fs::remove_file(&out).unwrap();
    let o = render("3", &[]);
    assert!(
        !o.status.success()
            && stderr(&o).contains("spectralSamples = 3")
            && stderr(&o).contains("[1, 2, 4, 8, 16]"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let o = render("3", &["--wavelengths", "16"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(info_wavelengths(&out), "16");
    // Classical integrators have no spectralSamples: the default.
    let scene = write_scene(dir.path(), "box.xml", SCENE);
    let o = plt(&[
        "render",
        scene.to_str().unwrap(),
        "-q",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(info_wavelengths(&out), "4");
}

#[test]
fn bdpt_plt_loads_a_grating_over_a_rough_base_and_refuses_one_over_plastic() {
    let dir = tempfile::tempdir().unwrap();
    let integrator = r#"<integrator type="bdpt_plt"/>"#;
    let grating = |base: &str| {
        format!(
            "<shape type=\"rectangle\"><bsdf type=\"grating\"><float name=\"pitch\" value=\"2\"/>\n{base}</bsdf></shape>"
        )
    };
    let rough = write_scene(
        dir.path(),
        "rough.xml",
        &sheet_scene(
            integrator,
            &grating(r#"<bsdf type="roughconductor"><float name="alpha" value="0.2"/></bsdf>"#),
        ),
    );
    let o = plt(&["check", rough.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("grating → sinusoidal phase grating on a rough conductor")
            && out.contains("roughconductor → gaussian conductor"),
        "{out}"
    );
    let text = sheet_scene(integrator, &grating(r#"<bsdf type="plastic"/>"#));
    // The line of the nested plastic, 1-based.
    let line = text
        .lines()
        .position(|l| l.contains(r#"<bsdf type="plastic"/>"#))
        .unwrap()
        + 1;
    let plastic = write_scene(dir.path(), "plastic.xml", &text);
    let o = plt(&["check", plastic.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = stderr(&o);
    assert!(
        err.contains(&format!("plastic.xml:{line}"))
            && err.contains("conductor or dielectric")
            && err.contains("roughconductor, roughdielectric")
            && err.contains("diffuse")
            && err.contains("got plastic"),
        "{err}"
    );
}

#[test]
fn only_classical_renders_warn_that_wave_materials_need_bdpt_plt() {
    let dir = tempfile::tempdir().unwrap();
    let grating = r#"<shape type="rectangle"><bsdf type="grating"><float name="pitch" value="2"/></bsdf></shape>"#;
    let integrator =
        r#"<integrator type="bdpt_plt"><integer name="maxDepth" value="3"/></integrator>"#;
    let scene = write_scene(dir.path(), "g.xml", &sheet_scene(integrator, grating));
    let out = dir.path().join("g.exr");
    let run = |extra: &[&str]| -> String {
        let mut args = vec!["render", scene.to_str().unwrap(), "-q", "-o"];
        args.push(out.to_str().unwrap());
        args.extend_from_slice(extra);
        let o = plt(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        stderr(&o)
    };
    let wave = run(&[]);
    assert!(!wave.contains("need --integrator bdpt_plt"), "{wave}");
    let classical = run(&["--integrator", "bdpt"]);
    assert!(
        classical.contains("g.xml") && classical.contains("need --integrator bdpt_plt"),
        "{classical}"
    );
}
