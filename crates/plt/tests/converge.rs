//! `plt converge --own-reference`: each setting is measured against its own converged image.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"<?xml version="1.0"?>
<scene version="0.6.0">
    <integrator type="bdpt"><integer name="maxDepth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="60"/>
        <transform name="toWorld"><lookat origin="0, 0, 1.5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <sampler type="independent"><integer name="sampleCount" value="4"/></sampler>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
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

/// A temporary directory with [`SCENE`] written in it: (the directory, the scene, the study's output).
fn study() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("box.xml");
    std::fs::write(&scene, SCENE).unwrap();
    let out = dir.path().join("study");
    (dir, scene, out)
}

/// `plt converge` on `scene` with `args`.
fn converge(scene: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_plt"))
        .arg("converge")
        .arg(scene)
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn own_reference_renders_one_reference_per_setting() {
    let (_dir, scene, out) = study();
    let o = converge(
        &scene,
        &[
            "--own-reference",
            "--set",
            "integrator=bdpt,bdpt_plt",
            "--budgets",
            "0.1,0.2",
            "--reference-time",
            "0.3",
            "--threads",
            "2",
            "-o",
            out.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    for f in [
        "reference-0.exr",
        "reference-1.exr",
        "converge.csv",
        "converge.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing: {err}");
    }
    assert!(!out.join("reference.exr").exists(), "no shared reference");
    let csv = std::fs::read_to_string(out.join("converge.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 2, "{csv}");
    // A given reference and --own-reference contradict each other.
    let o = converge(&scene, &["--own-reference", "--reference", "r.exr"]);
    assert!(!o.status.success());
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("--reference"),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `--spp-budgets` renders exactly the given sample counts (and the reference `--reference-spp`),
/// and `--clock cpu` times each render by the process's CPU time: the CSV says so, and every time
/// is positive. Contradictory budget options are refused.
#[test]
fn sample_count_budgets_timed_by_cpu() {
    let (_dir, scene, out) = study();
    let o = converge(
        &scene,
        &[
            "--own-reference",
            "--set",
            "integrator=path,bdpt",
            "--spp-budgets",
            "2,8",
            "--reference-spp",
            "32",
            "--clock",
            "cpu",
            "--threads",
            "2",
            "-o",
            out.to_str().unwrap(),
        ],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("reference: rendering 32 spp"), "{err}");
    let csv = std::fs::read_to_string(out.join("converge.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next(),
        Some("setting,budget_spp,time_s,spp,samples,rmse,relmse,clock")
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 4, "{csv}");
    for (i, r) in rows.iter().enumerate() {
        let budget = ["2", "8"][i % 2];
        assert_eq!((r[1], r[3]), (budget, budget), "{csv}");
        assert_eq!(r[4], (8 * 8 * budget.parse::<u64>().unwrap()).to_string());
        assert!(r[2].parse::<f64>().unwrap() > 0.0, "{csv}");
        assert_eq!(r[7], "cpu");
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("CPU s/spp"), "{stdout}");
    for bad in [
        &["--spp-budgets", "2,8", "--budgets", "1,2"][..],
        &["--spp-budgets", "2,8", "--reference-time", "3"][..],
        &["--reference-spp", "8"][..],
        &["--spp-budgets", "0,8"][..],
    ] {
        let o = converge(&scene, bad);
        assert!(!o.status.success(), "{bad:?} accepted");
    }
}
