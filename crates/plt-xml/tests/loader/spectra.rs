//! Colour and spectrum properties, with Mitsuba 0.6's emitter intent rule.

use crate::{first, load, scene};
use plt_xml::{Intent, ObjectKind, SpectrumValue};
use std::fs;

fn spectrum(prop: &str, in_emitter: bool) -> SpectrumValue {
    let body = if in_emitter {
        format!("<emitter type=\"point\">{prop}</emitter>")
    } else {
        format!("<bsdf type=\"diffuse\">{prop}</bsdf>")
    };
    let tree = load(&scene(&body));
    let kind = if in_emitter {
        ObjectKind::Emitter
    } else {
        ObjectKind::Bsdf
    };
    first(&tree, kind)
        .props
        .spectrum_opt("s")
        .unwrap()
        .expect("spectrum")
}

fn rgb(rgb: [f64; 3], srgb: bool, intent: Intent) -> SpectrumValue {
    SpectrumValue::Rgb { rgb, srgb, intent }
}

#[test]
fn rgb_forms() {
    let r = Intent::Reflectance;
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"0.1, 0.2, 0.3\"/>", false),
        rgb([0.1, 0.2, 0.3], false, r)
    );
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"0.1 0.2 0.3\"/>", false),
        rgb([0.1, 0.2, 0.3], false, r)
    );
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"0.4\"/>", false),
        rgb([0.4; 3], false, r)
    );
    // Mitsuba 0.6: the tag decides the encoding; hex digits / 255.
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"#ff0033\"/>", false),
        rgb([1.0, 0.0, 51.0 / 255.0], false, r)
    );
    assert_eq!(
        spectrum("<srgb name=\"s\" value=\"#18455c\"/>", false),
        rgb([24.0 / 255.0, 69.0 / 255.0, 92.0 / 255.0], true, r)
    );
    assert_eq!(
        spectrum("<srgb name=\"s\" value=\"0.5, 0.5, 1\"/>", false),
        rgb([0.5, 0.5, 1.0], true, r)
    );
}

#[test]
fn emitter_intent_rule() {
    let i = Intent::Illuminant;
    let r = Intent::Reflectance;
    let c = |value, intent| SpectrumValue::Constant { value, intent };
    assert_eq!(
        spectrum("<spectrum name=\"s\" value=\"5000\"/>", true),
        c(5000.0, i)
    );
    assert_eq!(
        spectrum("<spectrum name=\"s\" value=\"0.5\"/>", false),
        c(0.5, r)
    );
    assert_eq!(
        spectrum(
            "<spectrum name=\"s\" value=\"2\" intent=\"reflectance\"/>",
            true
        ),
        c(2.0, r)
    );
    assert_eq!(
        spectrum(
            "<spectrum name=\"s\" value=\"2\" intent=\"Illuminant\"/>",
            false
        ),
        c(2.0, i)
    );
    assert_eq!(
        spectrum(
            "<spectrum name=\"s\" value=\"2\" intent=\"unbounded\"/>",
            false
        ),
        c(2.0, Intent::Unbounded)
    );
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"1 2 3\"/>", true),
        rgb([1.0, 2.0, 3.0], false, i)
    );
    assert_eq!(
        spectrum("<srgb name=\"s\" value=\"1\"/>", true),
        rgb([1.0; 3], true, i)
    );
    assert_eq!(
        spectrum("<rgb name=\"s\" value=\"1\" intent=\"reflectance\"/>", true),
        rgb([1.0; 3], false, r)
    );
    // Only the direct parent counts: a texture inside an emitter holds reflectance values.
    let tree = load(&scene(
        "<emitter type=\"area\"><texture type=\"checkerboard\" name=\"radiance\"><rgb name=\"color0\" value=\"0.2\"/></texture></emitter>",
    ));
    let tex = first(&tree, ObjectKind::Texture);
    assert_eq!(
        tex.props.spectrum_opt("color0").unwrap(),
        Some(rgb([0.2; 3], false, r))
    );
    // A float where a spectrum is expected is a constant.
    assert_eq!(
        spectrum("<float name=\"s\" value=\"0.25\"/>", false),
        c(0.25, r)
    );
}

#[test]
fn wavelength_value_pairs_are_sorted() {
    let s = spectrum(
        "<spectrum name=\"s\" value=\"700:3680, 400:0,500:1600 , 600:3180\"/>",
        true,
    );
    assert_eq!(
        s,
        SpectrumValue::Sampled {
            wavelengths_nm: vec![400.0, 500.0, 600.0, 700.0],
            values: vec![0.0, 1600.0, 3180.0, 3680.0],
        }
    );
}

#[test]
fn spd_files_are_read_relative_to_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    fs::create_dir_all(dir.path().join("data")).unwrap();
    fs::write(
        dir.path().join("data/lamp.spd"),
        "# measured lamp\n\n500 2.5\n400\t1\n  600, 0.5  \n",
    )
    .unwrap();
    fs::write(dir.path().join("data/bad.spd"), "400 1\n500\n").unwrap();
    let xml = |f: &str| {
        format!("<scene version=\"0.6.0\"><emitter type=\"point\"><spectrum name=\"s\" filename=\"data/{f}\"/></emitter></scene>")
    };
    let path = dir.path().join("scene.xml");
    fs::write(&path, xml("lamp.spd")).unwrap();
    let tree = plt_xml::load_file(&path, &Default::default()).unwrap();
    let s = first(&tree, ObjectKind::Emitter)
        .props
        .spectrum_opt("s")
        .unwrap();
    assert_eq!(
        s,
        Some(SpectrumValue::Sampled {
            wavelengths_nm: vec![400.0, 500.0, 600.0],
            values: vec![1.0, 2.5, 0.5],
        })
    );
    fs::write(&path, xml("bad.spd")).unwrap();
    let e = plt_xml::load_file(&path, &Default::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.spd:2:") && e.contains("wavelength value"),
        "{e}"
    );
}

#[test]
fn blackbody() {
    let b = |t, s| SpectrumValue::Blackbody {
        temperature_k: t,
        scale: s,
    };
    assert_eq!(
        spectrum("<blackbody name=\"s\" temperature=\"6500K\"/>", true),
        b(6500.0, 1.0)
    );
    assert_eq!(
        spectrum(
            "<blackbody name=\"s\" temperature=\" 3000 \" scale=\"2.5\"/>",
            true
        ),
        b(3000.0, 2.5)
    );
}
