//! Every error names file:line and what was expected.

use crate::{assert_error, error, scene};

#[test]
fn malformed_xml() {
    let m = error(&scene("<shape type=\"cube\">\n</bsdf>"));
    assert_error(&m, 3, &["malformed XML"]);
    let m = error(&scene("<shape type=\"cube\" type=\"x\"/>"));
    assert_error(&m, 2, &["malformed"]);
    let m = error("<scene version=\"0.6.0\">\n<shape type=\"cube\">");
    assert!(
        m.contains("not closed") && m.contains("test.xml:2:1"),
        "{m}"
    );
}

#[test]
fn unknown_tag_and_attribute() {
    let m = error(&scene(
        "<shape type=\"cube\">\n  <flaot name=\"x\" value=\"1\"/>\n</shape>",
    ));
    assert_error(&m, 3, &["unknown tag <flaot>", "<float"]);
    let m = error(&scene("<float name=\"x\" value=\"1\" valeu=\"2\"/>"));
    assert_error(&m, 2, &["\"valeu\"", "allowed: name, value"]);
    let m = error(&scene("<shape type=\"cube\" ids=\"a\"/>"));
    assert_error(&m, 2, &["\"ids\""]);
}

#[test]
fn unparsable_numbers_name_property_text_and_place() {
    let m = error(&scene(
        "<sensor type=\"perspective\">\n<float name=\"fov\" value=\"4o\"/>\n</sensor>",
    ));
    assert_error(&m, 3, &["\"fov\"", "\"4o\"", "floating-point"]);
    let m = error(&scene("<integer name=\"n\" value=\"1.5\"/>"));
    assert_error(&m, 2, &["\"n\"", "\"1.5\"", "integer"]);
    let m = error(&scene("<boolean name=\"b\" value=\"yes\"/>"));
    assert_error(&m, 2, &["\"b\"", "\"yes\"", "true or false"]);
    let m = error(&scene("<point name=\"p\" x=\"1\" y=\"2\"/>"));
    assert_error(&m, 2, &["\"p\"", "\"z\""]);
    let m = error(&scene("<rgb name=\"c\" value=\"1 2\"/>"));
    assert_error(&m, 2, &["\"c\"", "1 or 3"]);
    let m = error(&scene("<rgb name=\"c\" value=\"#12345g\"/>"));
    assert_error(&m, 2, &["#rrggbb"]);
}

#[test]
fn non_finite_colours_points_and_transforms_are_errors() {
    for (xml, text) in [
        ("<rgb name=\"c\" value=\"inf, 1, 1\"/>", "\"inf\""),
        ("<spectrum name=\"c\" value=\"nan\"/>", "\"nan\""),
        ("<point name=\"p\" x=\"1\" y=\"inf\" z=\"0\"/>", "\"inf\""),
        ("<vector name=\"v\" value=\"0, NaN, 1\"/>", "\"NaN\""),
        (
            "<transform name=\"t\"><scale value=\"inf\"/></transform>",
            "\"inf\"",
        ),
    ] {
        let m = error(&scene(xml));
        assert_error(&m, 2, &[text, "not a finite number"]);
    }
    // A bare <float> may be infinite (a far clipping plane, say): its plugin decides.
    assert!(plt_xml::load_str(
        &scene("<float name=\"farClip\" value=\"inf\"/>"),
        std::path::Path::new("test.xml"),
        &Default::default()
    )
    .is_ok());
}

#[test]
fn missing_attributes() {
    let m = error(&scene("<shape/>"));
    assert_error(&m, 2, &["<shape>", "\"type\""]);
    let m = error(&scene("<bsdf type=\"\"/>"));
    assert_error(&m, 2, &["empty type"]);
    let m = error(&scene("<float value=\"1\"/>"));
    assert_error(&m, 2, &["<float>", "\"name\""]);
    let m = error(&scene("<float name=\"a\"/>"));
    assert_error(&m, 2, &["<float>", "\"value\""]);
    let m = error(&scene("<ref/>"));
    assert_error(&m, 2, &["<ref>", "\"id\""]);
    let m = error(&scene("<include/>"));
    assert_error(&m, 2, &["<include>", "\"filename\""]);
    let m = error(&scene("<default name=\"a\"/>"));
    assert_error(&m, 2, &["<default>", "\"value\""]);
}

#[test]
fn duplicates() {
    let m = error(&scene("<shape type=\"cube\">\n<float name=\"a\" value=\"1\"/>\n<float name=\"a\" value=\"2\"/>\n</shape>"));
    assert_error(&m, 4, &["\"a\"", "twice", "test.xml:3:"]);
    let m = error(&scene(
        "<bsdf type=\"diffuse\" id=\"x\"/>\n<texture type=\"bitmap\" id=\"x\"/>",
    ));
    assert_error(&m, 3, &["duplicate id \"x\"", "test.xml:2:"]);
    let m = error(&scene(
        "<bsdf type=\"diffuse\" id=\"x\"/>\n<alias id=\"x\" as=\"x\"/>",
    ));
    assert_error(&m, 3, &["duplicate id \"x\""]);
}

#[test]
fn references_forward_unknown_and_cyclic() {
    let m = error(&scene("<shape type=\"cube\">\n  <ref id=\"later\"/>\n</shape>\n<bsdf type=\"diffuse\" id=\"later\"/>"));
    assert_error(
        &m,
        3,
        &["\"later\"", "before its definition at test.xml:5:"],
    );
    let m = error(&scene("<shape type=\"cube\"><ref id=\"nope\"/></shape>"));
    assert_error(&m, 2, &["unknown id \"nope\""]);
    let m = error(&scene(
        "<bsdf type=\"twosided\" id=\"me\">\n<ref id=\"me\"/>\n</bsdf>",
    ));
    assert_error(&m, 3, &["\"me\"", "encloses"]);
    let m = error(&scene("<alias id=\"ghost\" as=\"b\"/>"));
    assert_error(&m, 2, &["unknown id \"ghost\""]);
}

#[test]
fn media_are_not_supported_when_used() {
    let m = error(&scene("<medium type=\"homogeneous\" id=\"fog\"/>\n<shape type=\"cube\">\n<ref name=\"interior\" id=\"fog\"/>\n</shape>"));
    assert_error(&m, 4, &["participating media are not supported", "\"fog\""]);
    let m = error(&scene(
        "<sensor type=\"perspective\">\n<medium type=\"homogeneous\"/>\n</sensor>",
    ));
    assert_error(&m, 3, &["participating media are not supported"]);
}

#[test]
fn scene_structure() {
    let m = error("<scene>\n</scene>");
    assert_error(&m, 1, &["version"]);
    let m = error("<bsdf type=\"diffuse\"/>");
    assert_error(&m, 1, &["must be <scene"]);
    let m = error(&scene("<scene version=\"0.6.0\"/>"));
    assert_error(&m, 2, &["cannot be nested"]);
    let m = error(&scene("<translate x=\"1\"/>"));
    assert_error(&m, 2, &["only allowed inside <transform>"]);
    let m = error(&scene(
        "<float name=\"a\" value=\"1\"><float name=\"b\" value=\"1\"/></float>",
    ));
    assert_error(&m, 2, &["no child elements"]);
}

#[test]
fn spectrum_attribute_rules() {
    let m = error(&scene(
        "<spectrum name=\"s\" value=\"1\" filename=\"a.spd\"/>",
    ));
    assert_error(&m, 2, &["\"s\"", "exactly one of value and filename"]);
    let m = error(&scene(
        "<spectrum name=\"s\" value=\"400:1, 500:2\" intent=\"illuminant\"/>",
    ));
    assert_error(&m, 2, &["intent", "single values"]);
    let m = error(&scene("<spectrum name=\"s\" value=\"1\" intent=\"glow\"/>"));
    assert_error(&m, 2, &["invalid intent \"glow\""]);
    let m = error(&scene("<spectrum name=\"s\" value=\"0.1, 0.2, 0.3\"/>"));
    assert_error(&m, 2, &["wavelength:value"]);
    let m = error(&scene("<spectrum name=\"s\" value=\"400:1, 400:2\"/>"));
    assert_error(&m, 2, &["400 nm is given twice"]);
    let m = error(&scene("<spectrum name=\"s\" filename=\"missing.spd\"/>"));
    assert_error(&m, 2, &["missing.spd"]);
    let m = error(&scene("<blackbody name=\"s\" temperature=\"-5K\"/>"));
    assert_error(&m, 2, &["positive"]);
}

#[test]
fn transform_errors() {
    let t = |op: &str| {
        error(&scene(&format!(
            "<transform name=\"toWorld\">\n{op}\n</transform>"
        )))
    };
    assert_error(
        &t("<matrix value=\"1 0 0\"/>"),
        3,
        &["expected 16 numbers", "toWorld"],
    );
    assert_error(&t("<scale/>"), 3, &["value or x/y/z"]);
    assert_error(&t("<scale value=\"2\" x=\"1\"/>"), 3, &["not both"]);
    assert_error(&t("<rotate x=\"1\"/>"), 3, &["\"angle\""]);
    assert_error(&t("<rotate angle=\"5\"/>"), 3, &["non-zero"]);
    assert_error(
        &t("<lookat origin=\"0 0 0\" target=\"0 0 0\"/>"),
        3,
        &["differ"],
    );
    assert_error(
        &t("<lookat origin=\"0 0 0\" target=\"0 1 0\" up=\"0 2 0\"/>"),
        3,
        &["parallel"],
    );
    assert_error(
        &t("<lookat origin=\"0 0\" target=\"0 1 0\"/>"),
        3,
        &["\"origin\"", "3 numbers"],
    );
    assert_error(
        &t("<skew value=\"1\"/>"),
        3,
        &["unknown transform operation <skew>"],
    );
    assert_error(&t("<translate x=\"a\"/>"), 3, &["\"x\"", "\"a\""]);
}
