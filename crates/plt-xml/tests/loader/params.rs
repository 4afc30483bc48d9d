//! `$param` substitution, `<default>` and `-D` precedence.

use crate::{assert_error, defines, error, error_with, first, load, scene, try_load};
use plt_xml::{LoadOptions, ObjectKind};

const BODY: &str = r#"<default name="spp" value="16"/>
<default name="spp" value="99"/>
<sampler type="$sampler">
  <integer name="sampleCount" value="$spp"/>
  <string name="label" value="$sampler-$spp-$sppx"/>
</sampler>"#;

fn sampler(options: &LoadOptions, sppx: Option<&str>) -> (String, i64, String) {
    let mut options = options.clone();
    if !options.defines.iter().any(|(k, _)| k == "sampler") {
        options
            .defines
            .push(("sampler".into(), "independent".into()));
    }
    options
        .defines
        .push(("sppx".into(), sppx.unwrap_or("x").into()));
    let tree = try_load(&scene(BODY), &options).unwrap_or_else(|e| panic!("{e}"));
    let s = first(&tree, ObjectKind::Sampler);
    (
        s.plugin_type.clone(),
        s.props.int("sampleCount", 0).unwrap(),
        s.props.string("label", "").unwrap(),
    )
}

#[test]
fn default_applies_and_the_first_default_wins() {
    let (t, spp, label) = sampler(&LoadOptions::default(), None);
    assert_eq!((t.as_str(), spp), ("independent", 16));
    // "$sppx" is its own (longer) name, not "$spp" followed by "x".
    assert_eq!(label, "independent-16-x");
}

#[test]
fn command_line_beats_default_and_the_last_define_wins() {
    let o = defines(&[("spp", "4"), ("sampler", "ldsampler"), ("spp", "8")]);
    let (t, spp, label) = sampler(&o, Some("y"));
    assert_eq!((t.as_str(), spp), ("ldsampler", 8));
    assert_eq!(label, "ldsampler-8-y");
}

#[test]
fn a_default_applies_only_after_it_in_document_order() {
    let m = error(&scene(
        r#"<integer name="a" value="$late"/>
<default name="late" value="1"/>"#,
    ));
    assert_error(
        &m,
        2,
        &[
            "undefined parameter \"$late\"",
            "value=\"$late\"",
            "-D late=",
        ],
    );
}

#[test]
fn parameters_work_in_every_attribute_including_ids_and_refs() {
    let xml = scene(
        r#"<default name="mat" value="red"/>
<default name="prop" value="reflectance"/>
<bsdf type="diffuse" id="red"><rgb name="$prop" value="1 0 0"/></bsdf>
<bsdf type="diffuse" id="blue"/>
<null id="none"/>
<shape type="cube" id="box_$mat"><ref id="$mat"/></shape>"#,
    );
    let tree = load(&xml);
    let shape = first(&tree, ObjectKind::Shape);
    assert_eq!(shape.id.as_deref(), Some("box_red"));
    let bsdf = shape.props.objects(ObjectKind::Bsdf)[0];
    assert_eq!(bsdf.id.as_deref(), Some("red"));
    assert!(bsdf.props.has("reflectance"));
    let tree = try_load(&xml, &defines(&[("mat", "none")])).unwrap();
    let shape = first(&tree, ObjectKind::Shape);
    assert!(
        shape.props.objects(ObjectKind::Bsdf).is_empty(),
        "a ref to <null> adds nothing"
    );
}

#[test]
fn undefined_parameter_in_a_type_is_an_error_naming_it() {
    let m = error_with(
        &scene("<shape type=\"$shape\"/>"),
        &defines(&[("shapes", "cube")]),
    );
    assert_error(&m, 2, &["\"$shape\"", "<shape>", "type="]);
}

#[test]
fn add_define_parses_name_equals_value() {
    let mut o = LoadOptions::default();
    o.add_define("spp=32").unwrap();
    o.add_define("empty=").unwrap();
    o.add_define("eq=a=b").unwrap();
    assert!(o.add_define("novalue").is_err());
    assert!(o.add_define("=5").is_err());
    let tree = try_load(
        &scene(r#"<sampler type="independent"><integer name="n" value="$spp"/><string name="s" value="[$empty|$eq]"/></sampler>"#),
        &o,
    )
    .unwrap();
    let s = first(&tree, ObjectKind::Sampler);
    assert_eq!(s.props.int("n", 0).unwrap(), 32);
    assert_eq!(s.props.string("s", "").unwrap(), "[|a=b]");
}
