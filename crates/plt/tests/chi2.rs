//! `plt chi2`: the line format, exit codes 0/1/2, located errors. The statistics themselves are
//! tested in `plt_materials::bsdf_test` (including samplers that must fail).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn plt(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_plt"))
        .args(args)
        .output()
        .expect("run plt")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// 2¹⁵ draws per direction: the CLI's plumbing, not the statistics' power, is under test.
const FEW: &[&str] = &["--samples", "32768"];

const GOOD: &str = r#"<?xml version="1.0"?>
<scene version="0.6.0">
    <default name="rho" value="0.4"/>
    <bsdf type="diffuse">
        <float name="reflectance" value="$rho"/>
    </bsdf>
    <bsdf type="twosided">
        <bsdf type="diffuse"/>
    </bsdf>
</scene>
"#;

#[test]
fn a_file_of_good_bsdfs_passes_with_one_line_each() {
    let dir = tempfile::tempdir().unwrap();
    let file = write(dir.path(), "good.xml", GOOD);
    let path = file.to_str().unwrap();
    let o = plt(&[&["chi2", path], FEW].concat());
    assert_eq!(o.status.code(), Some(0), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(
        lines[0].starts_with(&format!("{path}:4 diffuse ok")),
        "{}",
        lines[0]
    );
    assert!(
        lines[0].contains("albedo 0.400–0.400 (loss up to 0.600)"),
        "{}",
        lines[0]
    );
    assert!(
        lines[1].starts_with(&format!("{path}:7 twosided ok")),
        "{}",
        lines[1]
    );
    assert!(lines[2].starts_with("2 of 2 passed"), "{}", lines[2]);
    // -D beats <default>; the file needs no sensor.
    let o = plt(&[&["chi2", path, "-D", "rho=0.9"], FEW].concat());
    assert!(stdout(&o).contains("albedo 0.900–0.900"), "{}", stdout(&o));
}

#[test]
fn a_bsdf_that_creates_energy_fails_with_exit_1() {
    // No plugin can be written broken in XML, but a reflectance above 1 is an albedo above 1
    // (once the BSDF is told not to scale it down, as 0.6's ensureEnergyConservation would).
    let dir = tempfile::tempdir().unwrap();
    let text = GOOD.replace(
        "<float name=\"reflectance\" value=\"$rho\"/>",
        "<float name=\"reflectance\" value=\"1.5\"/><boolean name=\"ensureEnergyConservation\" value=\"false\"/>",
    );
    let file = write(dir.path(), "hot.xml", &text);
    let path = file.to_str().unwrap();
    let o = plt(&[&["chi2", path], FEW].concat());
    assert_eq!(o.status.code(), Some(1), "{}{}", stdout(&o), stderr(&o));
    let out = stdout(&o);
    assert!(
        out.lines().next().unwrap().starts_with(&format!(
            "{path}:4 diffuse FAIL albedo>1 albedo=1.50000 at θ=0°"
        )),
        "{out}"
    );
    assert!(out.contains(&format!("{path}:7 twosided ok")), "{out}");
    assert!(out.contains("1 of 2 passed"), "{out}");
}

#[test]
fn bad_input_exits_2_with_a_location() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            "malformed.xml",
            GOOD.replace("<bsdf type=\"twosided\">", "<bsdf type=\"twosided\""),
            "malformed.xml:7:",
        ),
        (
            "unknown.xml",
            GOOD.replace("\"twosided\"", "\"nosuchbsdf\""),
            "unknown.xml:7:",
        ),
        (
            "nested.xml",
            GOOD.replace(
                "<bsdf type=\"twosided\">",
                "<bsdf type=\"twosided\">\n<bsdf type=\"diffuse\"/><bsdf type=\"diffuse\"/>",
            ),
            "nested.xml:7:",
        ),
        (
            "empty.xml",
            "<scene version=\"0.6.0\">\n</scene>\n".to_string(),
            "empty.xml:1:",
        ),
    ];
    for (name, text, want) in cases {
        let file = write(dir.path(), name, &text);
        let o = plt(&["chi2", file.to_str().unwrap()]);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(want), "{name}: {err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
    let o = plt(&["chi2", dir.path().join("missing.xml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("missing.xml"), "{}", stderr(&o));
}

#[test]
fn help_describes_the_command() {
    let o = plt(&["chi2", "--help"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("Usage: plt chi2"), "{}", stdout(&o));
    let o = plt(&["--help"]);
    assert!(stdout(&o).contains("chi2"), "{}", stdout(&o));
}
