//! `plt render --time / --checkpoint / --resume` and `plt merge`, end to end: merged renders equal
//! one render of all their samples, a killed render continues to the uninterrupted image, bad
//! checkpoints are refused and nothing is overwritten.

use plt_render::checkpoint;
use plt_render::rfilters::{BoxFilter, RFilter};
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

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A diffuse box around a spherical light, 16×16 pixels: `$integrator` (path or bdpt, whose light
/// paths splat onto the film) and a gaussian filter, so weights are not sample counts.
const SCENE: &str = r#"<?xml version="1.0"?>
<scene version="0.6.0">
    <default name="integrator" value="path"/>
    <integrator type="$integrator"><integer name="maxDepth" value="4"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="toWorld"><lookat origin="0, 0, 1.5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
        <film type="hdrfilm">
            <integer name="width" value="16"/><integer name="height" value="16"/>
            <rfilter type="gaussian"/>
        </film>
    </sensor>
    <shape type="cube">
        <transform name="toWorld"><scale value="2"/></transform>
        <boolean name="flipNormals" value="true"/>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.4, 0.3"/></bsdf>
    </shape>
    <shape type="sphere">
        <float name="radius" value="0.3"/>
        <emitter type="area"><rgb name="radiance" value="4"/></emitter>
    </shape>
</scene>
"#;

fn scene(dir: &Path) -> PathBuf {
    let p = dir.join("box.xml");
    std::fs::write(&p, SCENE).unwrap();
    p
}

fn render(scene: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec!["render", s(scene), "-o", s(out)];
    args.extend_from_slice(extra);
    let o = plt(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

fn relmse(a: &Path, b: &Path) -> (f64, f64) {
    let st = plt_image::compare(
        &plt_image::read_image(a).unwrap(),
        &plt_image::read_image(b).unwrap(),
    )
    .unwrap();
    (st.relmse, st.mean_ratio)
}

fn stored_spp(p: &Path) -> (u64, Vec<u64>) {
    let (acc, _) = checkpoint::read(p, &RFilter::Box(BoxFilter { radius: 0.5 })).unwrap();
    (acc.spp(), acc.ranges.iter().map(|r| r.seed).collect())
}

/// Three renders of 8 spp (seeds 1–3) merged hold exactly 24 spp of those seeds, and differ from
/// one 24 spp render (seed 10) no more than noise does: their relMSE is compared with that of two
/// independent 24 spp renders (seeds 10 and 11), the noise level itself. Over 256 pixels that
/// estimate scatters by some 10–20 %, so 2× is loose for noise yet fails a merge that weighs the
/// parts wrongly (a render counted twice, splats divided by one part's spp instead of all 24:
/// a bias of tens of per cent in the bdpt image, whose light paths splat). Path and bdpt.
#[test]
fn merged_renders_equal_one_render_of_all_samples() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scene(dir.path());
    for integrator in ["path", "bdpt"] {
        let d = format!("integrator={integrator}");
        let part = |seed: &str| {
            let p = dir.path().join(format!("{integrator}{seed}.exr"));
            render(&sc, &p, &["-D", &d, "--spp", "8", "--seed", seed]);
            p
        };
        let parts: Vec<PathBuf> = ["1", "2", "3"].iter().map(|x| part(x)).collect();
        let merged = dir.path().join(format!("{integrator}-merged.exr"));
        let o = plt(&[
            "merge",
            s(&parts[0]),
            s(&parts[1]),
            s(&parts[2]),
            "-o",
            s(&merged),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains("24 spp"), "{}", stderr(&o));
        assert_eq!(stored_spp(&merged), (24, vec![1, 2, 3]));
        let one = dir.path().join(format!("{integrator}-one.exr"));
        let other = dir.path().join(format!("{integrator}-other.exr"));
        render(&sc, &one, &["-D", &d, "--spp", "24", "--seed", "10"]);
        render(&sc, &other, &["-D", &d, "--spp", "24", "--seed", "11"]);
        let (noise, _) = relmse(&other, &one);
        let (got, ratio) = relmse(&merged, &one);
        eprintln!("{integrator}: merged vs one render relMSE {got:.5}, noise {noise:.5}, mean ratio {ratio:.4}");
        assert!(
            got < 2.0 * noise,
            "{integrator}: relMSE {got} vs noise {noise}"
        );
        // a merge of a merge with a part already in it is refused (seed 1 twice)
        let again = dir.path().join("again.exr");
        let o = plt(&["merge", s(&merged), s(&parts[0]), "-o", s(&again)]);
        assert!(
            !o.status.success() && stderr(&o).contains("seed 1"),
            "{}",
            stderr(&o)
        );
        assert!(!again.exists());
    }
    // different settings are refused naming the difference
    let p = dir.path().join("path1.exr");
    let b = dir.path().join("bdpt2.exr");
    let x = dir.path().join("x.exr");
    let o = plt(&["merge", s(&p), s(&b), "-o", s(&x)]);
    assert!(!o.status.success(), "merged path with bdpt");
    assert!(stderr(&o).contains("integrator"), "{}", stderr(&o));
    assert!(!x.exists());
}

/// A render killed (SIGKILL) after some checkpoints and continued with `--resume` gives the image
/// of the uninterrupted render, bit for bit: same seed, same passes, and the continuation renders
/// exactly the sample indices the checkpoint lacks (identical sums imply none repeated or left
/// out; "within noise" is then trivially true).
#[test]
fn killed_render_resumes_to_the_uninterrupted_image() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scene(dir.path());
    let out = dir.path().join("killed.exr");
    let ck = dir.path().join("killed.checkpoint.exr");
    // 1 thread and 2048 spp of 1-spp passes: a few seconds, checkpoints after every pass.
    let mut child = Command::new(env!("CARGO_BIN_EXE_plt"))
        .args([
            "render",
            s(&sc),
            "-o",
            s(&out),
            "--spp",
            "2048",
            "--threads",
            "1",
            "--checkpoint",
            "0",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let t0 = std::time::Instant::now();
    while !ck.exists() && t0.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(2));
    }
    let running = child.try_wait().unwrap().is_none();
    child.kill().unwrap();
    child.wait().unwrap();
    assert!(running, "the render finished before it could be killed");
    assert!(!out.exists(), "a killed render left an output");
    let (done, _) = stored_spp(&ck);
    assert!((1..2048).contains(&done), "checkpoint holds {done} spp");
    let resumed = dir.path().join("resumed.exr");
    let o = render(&sc, &resumed, &["--spp", "2048", "--resume", s(&ck)]);
    assert!(stderr(&o).contains("2048 spp"), "{}", stderr(&o));
    let full = dir.path().join("full.exr");
    render(&sc, &full, &["--spp", "2048", "--checkpoint", "1000"]);
    let (a, b) = (
        plt_image::read_image(&resumed).unwrap(),
        plt_image::read_image(&full).unwrap(),
    );
    assert!(a
        .data
        .iter()
        .zip(&b.data)
        .all(|(x, y)| x.to_bits() == y.to_bits()));
}

/// `--time`: whole passes of 1 spp; a zero budget renders exactly the first pass; the spp reported
/// is the spp stored. (That the budget is kept to within one pass is tested on the stopping rule
/// with synthetic pass times in plt-render: no wall-clock assertions here.)
#[test]
fn time_budget_renders_whole_passes_and_reports_them() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scene(dir.path());
    let out = dir.path().join("t.exr");
    let o = render(&sc, &out, &["--time", "0"]);
    assert!(
        stderr(&o).contains(": 16x16, 1 spp (1 this run in 1 pass)"),
        "{}",
        stderr(&o)
    );
    assert_eq!(stored_spp(&out).0, 1);
    let o = render(&sc, &out, &["--time", "0.3", "--spp", "5"]);
    assert!(stderr(&o).contains("spp"), "{}", stderr(&o));
    let (spp, _) = stored_spp(&out);
    assert!((1..=5).contains(&spp), "--spp caps a time budget: {spp}");
    assert!(
        stderr(&o).contains(&format!(" {spp} spp ({spp} this run in {spp} pass")),
        "{}",
        stderr(&o)
    );
}

/// A corrupt file, a foreign EXR and a checkpoint of other settings are refused with a message
/// naming the file and the problem; the output and the checkpoint file are left untouched.
#[test]
fn bad_checkpoints_are_refused_and_nothing_is_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scene(dir.path());
    let out = dir.path().join("out.exr");
    std::fs::write(&out, b"previous output").unwrap();
    let good = dir.path().join("good.exr");
    render(&sc, &good, &["--spp", "2"]);
    let corrupt = dir.path().join("corrupt.exr");
    let mut bytes = std::fs::read(&good).unwrap();
    bytes.truncate(bytes.len() / 2);
    std::fs::write(&corrupt, &bytes).unwrap();
    let foreign = dir.path().join("foreign.exr");
    plt_image::write_exr(&foreign, &plt_image::Image::new(16, 16, 3)).unwrap();
    let other = dir.path().join("other.exr");
    render(&sc, &other, &["--spp", "2", "-D", "integrator=bdpt"]);
    for (file, needle) in [
        (&corrupt, "cannot read OpenEXR"),
        (&foreign, "plt.format"),
        (&other, "integrator"),
        (&good, "already holds 2 spp"),
    ] {
        let before = std::fs::read(file).unwrap();
        let o = plt(&[
            "render",
            s(&sc),
            "-o",
            s(&out),
            "--spp",
            "2",
            "--resume",
            s(file),
            "--checkpoint",
            "0",
            "--checkpoint-file",
            s(file),
        ]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{e}");
        assert!(
            e.contains(s(file)) && e.contains(needle),
            "expected {needle:?}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
        assert_eq!(
            std::fs::read(file).unwrap(),
            before,
            "{} was overwritten",
            file.display()
        );
        assert_eq!(std::fs::read(&out).unwrap(), b"previous output");
    }
}

/// A film's output format survives the command line: `rgba` + `float16` writes R, G, B, A in f16
/// (A = 1 everywhere inside the closed box) beside the f32 sums, `plt merge` writes the merged
/// image in the same format with exactly the summed alpha sums, and an `rgba` ldrfilm's PNG gets
/// an alpha channel.
#[test]
fn output_format_is_kept_by_render_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let rgba = SCENE.replace(
        r#"<rfilter type="gaussian"/>"#,
        r#"<rfilter type="gaussian"/><string name="pixelFormat" value="rgba"/>"#,
    );
    let sc = dir.path().join("rgba.xml");
    std::fs::write(&sc, &rgba).unwrap();
    let parts: Vec<PathBuf> = ["1", "2"]
        .iter()
        .map(|seed| {
            let p = dir.path().join(format!("rgba{seed}.exr"));
            let o = render(&sc, &p, &["--spp", "2", "--seed", seed]);
            assert!(o.status.success(), "{}", stderr(&o));
            p
        })
        .collect();
    let merged = dir.path().join("merged.exr");
    let o = plt(&["merge", s(&parts[0]), s(&parts[1]), "-o", s(&merged)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let a = plt_image::read_exr_channels(&parts[0]).unwrap();
    let b = plt_image::read_exr_channels(&parts[1]).unwrap();
    let m = plt_image::read_exr_channels(&merged).unwrap();
    for c in [&a, &m] {
        let mut half = c.half.clone();
        half.sort();
        assert_eq!(half, ["A", "B", "G", "R"]);
        assert!(c.channel("A").unwrap().iter().all(|v| *v == 1.0));
    }
    let sum: Vec<f32> = a
        .channel("plt.alpha")
        .unwrap()
        .iter()
        .zip(b.channel("plt.alpha").unwrap())
        .map(|(x, y)| x + y)
        .collect();
    assert_eq!(m.channel("plt.alpha").unwrap(), sum.as_slice());

    let ldr = rgba.replace("hdrfilm", "ldrfilm");
    let lsc = dir.path().join("ldr.xml");
    std::fs::write(&lsc, ldr).unwrap();
    let png = dir.path().join("ldr.png");
    let o = render(&lsc, &png, &["--spp", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let img = plt_image::read_image(&png).unwrap();
    assert_eq!(img.channels, 4);
    assert!(img.data.chunks_exact(4).all(|p| p[3] == 1.0));
}

/// What batch tasks rely on: `plt info` names a file's spp and seeds; `plt merge --expect-spp`
/// refuses, naming it, an input of another sample count (an unfinished task) and writes nothing;
/// `plt compare --diff` and `plt convert` write PNGs of the render's size.
#[test]
fn info_expect_spp_diff_and_convert() {
    let dir = tempfile::tempdir().unwrap();
    let sc = scene(dir.path());
    let a = dir.path().join("a.exr");
    let b = dir.path().join("b.exr");
    render(&sc, &a, &["--spp", "4", "--seed", "3"]);
    render(&sc, &b, &["--spp", "2", "--seed", "4"]);
    let o = plt(&["info", s(&a)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.starts_with("spp=4 seeds=3 size=16x16 settings="),
        "{line}"
    );
    let m = dir.path().join("m.exr");
    let o = plt(&["merge", "--expect-spp", "4", s(&a), s(&b), "-o", s(&m)]);
    assert!(!o.status.success(), "merged an input of 2 spp");
    assert!(
        stderr(&o).contains("b.exr holds 2 spp, not the 4"),
        "{}",
        stderr(&o)
    );
    assert!(!m.exists());
    let o = plt(&["merge", "--expect-spp", "4", s(&a), s(&a), "-o", s(&m)]);
    assert!(!o.status.success() && stderr(&o).contains("seed 3"));
    let o = plt(&["info", s(&sc)]);
    assert!(!o.status.success(), "info read an XML file");
    let d = dir.path().join("d.png");
    let o = plt(&["compare", s(&b), s(&a), "--diff", s(&d)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let p = dir.path().join("a.png");
    let o = plt(&["convert", s(&a), "-o", s(&p), "--exposure", "-1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for png in [&d, &p] {
        let img = plt_image::read_image(png).unwrap();
        assert_eq!((img.width, img.height), (16, 16));
    }
}
