//! Random and mutated XML never makes the loader panic: it returns a scene or an error.

use plt_xml::{load_str, LoadOptions};
use proptest::prelude::*;
use std::path::Path;

const VALID: &str = r##"<?xml version="1.0"?>
<scene version="0.6.0">
  <default name="spp" value="4"/>
  <integrator type="path"><integer name="maxDepth" value="$spp"/></integrator>
  <sensor type="perspective">
    <transform name="toWorld"><lookat origin="0 0 5" target="0 0 0" up="0 1 0"/>
      <rotate y="1" angle="30"/><scale value="2"/><matrix value="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1"/></transform>
    <sampler type="independent"><integer name="sampleCount" value="$spp"/></sampler>
    <film type="hdrfilm"><rfilter type="box"/></film>
  </sensor>
  <bsdf type="diffuse" id="w"><srgb name="reflectance" value="#808080"/></bsdf>
  <alias id="w" as="v"/>
  <null id="n"/>
  <medium type="homogeneous" id="m"/>
  <shape type="sphere"><point name="center" x="0" y="0" z="0"/><ref id="v"/><ref id="n"/>
    <emitter type="area"><spectrum name="radiance" value="400:1, 500:2"/>
      <blackbody name="b" temperature="5000K"/><rgb name="c" value="1, 2, 3"/></emitter>
  </shape>
  <include filename="nowhere/$spp.xml"/>
</scene>
"##;

fn try_it(text: &str) {
    let options = LoadOptions {
        defines: vec![("x".into(), "1".into())],
        integrator_override: None,
    };
    let _ = load_str(text, Path::new("fuzz.xml"), &options);
    let options = LoadOptions {
        integrator_override: Some("bdpt".into()),
        ..options
    };
    let _ = load_str(text, Path::new("fuzz.xml"), &options);
}

#[derive(Debug, Clone)]
enum Mutation {
    Flip(usize, u8),
    Truncate(usize),
    Duplicate(usize, usize),
    Delete(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Flip(i, b)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 0usize..120).prop_map(|(i, n)| Mutation::Duplicate(i, n)),
        (any::<usize>(), 0usize..40).prop_map(|(i, n)| Mutation::Delete(i, n)),
    ]
}

fn apply(bytes: &mut Vec<u8>, m: &Mutation) {
    if bytes.is_empty() {
        return;
    }
    let len = bytes.len();
    match *m {
        Mutation::Flip(i, b) => bytes[i % len] = b,
        Mutation::Truncate(i) => bytes.truncate(i % len),
        Mutation::Duplicate(i, n) => {
            let start = i % len;
            let end = (start + n).min(len);
            let piece = bytes[start..end].to_vec();
            bytes.splice(end..end, piece);
        }
        Mutation::Delete(i, n) => {
            let start = i % len;
            let end = (start + n).min(len);
            bytes.drain(start..end);
        }
    }
}

/// Fragments that form plausible but often wrong scenes.
fn fragment() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "<scene version=\"0.6.0\">",
        "</scene>",
        "<shape type=\"cube\">",
        "</shape>",
        "<bsdf type=\"diffuse\" id=\"a\"/>",
        "<ref id=\"a\"/>",
        "<ref id=\"$a\"/>",
        "<default name=\"a\" value=\"b\"/>",
        "<float name=\"f\" value=\"1e400\"/>",
        "<integer name=\"i\" value=\"99999999999999999999\"/>",
        "<transform name=\"t\">",
        "</transform>",
        "<lookat origin=\"0 0 0\" target=\"0 0 0\"/>",
        "<rotate angle=\"nan\" x=\"inf\"/>",
        "<matrix value=\"1 2 3\"/>",
        "<spectrum name=\"s\" value=\":,:\"/>",
        "<rgb name=\"c\" value=\"#\"/>",
        "<alias id=\"a\" as=\"a\"/>",
        "<null/>",
        "<include filename=\"\"/>",
        "<emitter type=\"area\">",
        "</emitter>",
        "<integrator type=\"x\">",
        "</integrator>",
        "<medium type=\"m\" id=\"m\"/>",
        "<ref id=\"m\"/>",
        "&amp;",
        "<![CDATA[x]]>",
        "<!-- c -->",
        "<?pi?>",
        "$",
        "é",
        "\u{0}",
        "<blackbody name=\"b\" temperature=\"K\"/>",
        "<scale value=\"\"/>",
        "<point name=\"p\" value=\"1\"/>",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_valid_scene_never_panics(ms in prop::collection::vec(mutation(), 1..6)) {
        let mut bytes = VALID.as_bytes().to_vec();
        for m in &ms {
            apply(&mut bytes, m);
        }
        try_it(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_fragments_never_panic(parts in prop::collection::vec(fragment(), 0..30)) {
        try_it(&parts.concat());
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        try_it(&text);
        try_it(&format!("<scene version=\"0.6.0\">{text}</scene>"));
    }
}

#[test]
fn the_unmutated_scene_loads() {
    // Its include points nowhere, so the intact file is an error, but a clean one.
    let e = load_str(VALID, Path::new("fuzz.xml"), &LoadOptions::default()).unwrap_err();
    assert!(e.to_string().starts_with("fuzz.xml:19:3:"), "{e}");
    let without_include = VALID.replace("<include filename=\"nowhere/$spp.xml\"/>", "");
    let tree = load_str(
        &without_include,
        Path::new("fuzz.xml"),
        &LoadOptions::default(),
    )
    .unwrap();
    assert_eq!(tree.warnings.len(), 1, "{:?}", tree.warnings); // the unreferenced medium
}

#[test]
fn deep_but_allowed_nesting_loads_without_overflowing_the_stack() {
    // 255 nested bsdfs (the parser refuses more than 256 levels).
    let n = 254;
    let text = format!(
        "<scene version=\"0.6.0\">{}{}</scene>",
        "<bsdf type=\"twosided\">".repeat(n),
        "</bsdf>".repeat(n)
    );
    let tree = load_str(&text, Path::new("deep.xml"), &LoadOptions::default()).unwrap();
    assert_eq!(tree.find(plt_xml::ObjectKind::Bsdf).len(), n);
}
