//! Typed property values from attribute strings: numbers, booleans, points/vectors, and the colour
//! tags `<rgb>`, `<srgb>`, `<spectrum>`, `<blackbody>` (Mitsuba 0.6's `SceneHandler` rules).
//!
//! Lists are split on commas and whitespace, as Mitsuba's `tokenize(value, ", ")` does.

use crate::expand::{check_attrs, required};
use crate::raw::Element;
use crate::{Error, Intent, Location, Result, SpectrumValue};
use glam::DVec3;
use std::path::Path;

/// Splits a list value on commas and whitespace.
pub(crate) fn tokens(text: &str) -> Vec<&str> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|t| !t.is_empty())
        .collect()
}

/// "property \"fov\" (<float>)" or "<translate>" — what a value belongs to, for messages.
pub(crate) fn describe(el: &Element) -> String {
    match el.attr("name") {
        Some(n) => format!("property \"{n}\" (<{}>)", el.tag),
        None => format!("<{}>", el.tag),
    }
}

pub(crate) fn parse_f64(text: &str, what: &str, loc: &Location) -> Result<f64> {
    text.trim().parse::<f64>().map_err(|_| {
        Error::at(
            loc,
            format!("{what}: cannot parse \"{text}\" as a floating-point number"),
        )
    })
}

/// A number that must be finite: colours, spectra, points, vectors and transform components
/// (`<float>` itself may be `inf`; its plugin decides). An `inf` or `nan` there is always a mistake
/// that would otherwise surface as black or dropped pixels far from its cause.
pub(crate) fn parse_finite(text: &str, what: &str, loc: &Location) -> Result<f64> {
    let v = parse_f64(text, what, loc)?;
    if !v.is_finite() {
        return Err(Error::at(
            loc,
            format!("{what}: \"{}\" is not a finite number", text.trim()),
        ));
    }
    Ok(v)
}

pub(crate) fn parse_i64(text: &str, what: &str, loc: &Location) -> Result<i64> {
    text.trim().parse::<i64>().map_err(|_| {
        Error::at(
            loc,
            format!("{what}: cannot parse \"{text}\" as an integer"),
        )
    })
}

/// `true` / `false` (Mitsuba 0.6 accepts exactly these; we also accept any letter case).
pub(crate) fn parse_bool(text: &str, what: &str, loc: &Location) -> Result<bool> {
    match text.trim().to_ascii_lowercase().as_str() {
        "true" => Ok(true),
        "false" => Ok(false),
        _ => Err(Error::at(
            loc,
            format!("{what}: cannot parse \"{text}\" as a boolean (expected true or false)"),
        )),
    }
}

/// `n` numbers from a list attribute.
pub(crate) fn parse_list(text: &str, n: usize, what: &str, loc: &Location) -> Result<Vec<f64>> {
    let t = tokens(text);
    if t.len() != n {
        return Err(Error::at(
            loc,
            format!(
                "{what}: expected {n} numbers, found {} in \"{text}\"",
                t.len()
            ),
        ));
    }
    t.iter().map(|s| parse_finite(s, what, loc)).collect()
}

/// Three components from `x`/`y`/`z` attributes (each defaulting to `default`, or required when
/// `default` is `None`) or from `value="x, y, z"` (Mitsuba 3's form).
pub(crate) fn parse_xyz(el: &Element, default: Option<f64>) -> Result<DVec3> {
    let what = describe(el);
    let has_xyz = ["x", "y", "z"].iter().any(|a| el.attr(a).is_some());
    if let Some(v) = el.attr("value") {
        if has_xyz {
            return Err(Error::at(
                &el.location,
                format!("{what}: give either x/y/z or value, not both"),
            ));
        }
        let c = parse_list(v, 3, &what, &el.location)?;
        return Ok(DVec3::new(c[0], c[1], c[2]));
    }
    let mut c = [0.0; 3];
    for (i, a) in ["x", "y", "z"].into_iter().enumerate() {
        c[i] = match (el.attr(a), default) {
            (Some(t), _) => parse_finite(t, &format!("{what} attribute \"{a}\""), &el.location)?,
            (None, Some(d)) => d,
            (None, None) => {
                return Err(Error::at(
                    &el.location,
                    format!("{what}: missing attribute \"{a}\" (or value=\"x, y, z\")"),
                ))
            }
        };
    }
    Ok(DVec3::from_array(c))
}

/// The intent of an `<rgb>`, `<srgb>` or single-valued `<spectrum>`: the `intent` attribute, else
/// Illuminant directly inside an `<emitter>`, else Reflectance (Mitsuba 0.6: `context.parent->tag
/// == EEmitter`). `unbounded` is our addition.
fn intent(el: &Element, in_emitter: bool) -> Result<Intent> {
    match el.attr("intent").map(|s| s.trim().to_ascii_lowercase()) {
        None => Ok(if in_emitter {
            Intent::Illuminant
        } else {
            Intent::Reflectance
        }),
        Some(s) => match s.as_str() {
            "reflectance" => Ok(Intent::Reflectance),
            "illuminant" => Ok(Intent::Illuminant),
            "unbounded" => Ok(Intent::Unbounded),
            _ => Err(Error::at(
                &el.location,
                format!(
                    "{}: invalid intent \"{s}\" (expected reflectance, illuminant or unbounded)",
                    describe(el)
                ),
            )),
        },
    }
}

/// `<rgb value="r, g, b">`, `value="v"` (grey) or `value="#rrggbb"`; `<srgb>` likewise but
/// sRGB-encoded. As in Mitsuba 0.6 the *tag* decides the encoding: `<rgb value="#rrggbb">` is
/// linear (hex / 255), `<srgb value="#rrggbb">` is sRGB-encoded.
pub(crate) fn parse_rgb(el: &Element, in_emitter: bool) -> Result<SpectrumValue> {
    check_attrs(el, &["name", "value", "intent"])?;
    let what = describe(el);
    let text = required(el, "value")?;
    let t = tokens(text);
    let rgb = match t.as_slice() {
        [hex] if hex.starts_with('#') => {
            let digits = &hex[1..];
            let n = (digits.len() == 6)
                .then(|| u32::from_str_radix(digits, 16).ok())
                .flatten()
                .ok_or_else(|| {
                    Error::at(
                        &el.location,
                        format!("{what}: cannot parse \"{text}\" as a #rrggbb colour"),
                    )
                })?;
            [(n >> 16) & 0xff, (n >> 8) & 0xff, n & 0xff].map(|c| c as f64 / 255.0)
        }
        [v] => [parse_finite(v, &what, &el.location)?; 3],
        [r, g, b] => [
            parse_finite(r, &what, &el.location)?,
            parse_finite(g, &what, &el.location)?,
            parse_finite(b, &what, &el.location)?,
        ],
        _ => {
            return Err(Error::at(
                &el.location,
                format!(
                    "{what}: expected 1 or 3 numbers or #rrggbb, found {} values in \"{text}\"",
                    t.len()
                ),
            ))
        }
    };
    Ok(SpectrumValue::Rgb {
        rgb,
        srgb: el.tag == "srgb",
        intent: intent(el, in_emitter)?,
    })
}

/// `<spectrum value="v">` (constant, D65 × v with the Illuminant intent), `value="λ:v, λ:v, ..."`
/// (piecewise linear, zero outside), or `filename="x.spd"` (lines of "λ v", `#` comments),
/// resolved relative to the XML file's directory.
pub(crate) fn parse_spectrum(el: &Element, in_emitter: bool) -> Result<SpectrumValue> {
    check_attrs(el, &["name", "value", "filename", "intent"])?;
    let what = describe(el);
    let loc = &el.location;
    match (el.attr("value"), el.attr("filename")) {
        (Some(_), Some(_)) | (None, None) => Err(Error::at(
            loc,
            format!("{what}: give exactly one of value and filename"),
        )),
        (None, Some(f)) => {
            if el.attr("intent").is_some() {
                return Err(Error::at(
                    loc,
                    format!("{what}: intent applies to single values only, not to a file"),
                ));
            }
            let base = loc.file.parent().unwrap_or(Path::new(""));
            let (wavelengths_nm, values) = read_spd(&base.join(f), loc)?;
            Ok(SpectrumValue::Sampled {
                wavelengths_nm,
                values,
            })
        }
        (Some(text), None) => {
            let t = tokens(text);
            if let [v] = t.as_slice() {
                if !v.contains(':') {
                    return Ok(SpectrumValue::Constant {
                        value: parse_finite(v, &what, loc)?,
                        intent: intent(el, in_emitter)?,
                    });
                }
            }
            if el.attr("intent").is_some() {
                return Err(Error::at(
                    loc,
                    format!("{what}: intent applies to single values only"),
                ));
            }
            if t.is_empty() {
                return Err(Error::at(loc, format!("{what}: empty value")));
            }
            let mut pairs = Vec::with_capacity(t.len());
            for tok in t {
                let (l, v) = tok.split_once(':').ok_or_else(|| {
                    Error::at(
                        loc,
                        format!(
                            "{what}: \"{tok}\" is not a wavelength:value pair (a list of bare \
                             values is not supported; write λ:v pairs in nm)"
                        ),
                    )
                })?;
                pairs.push((parse_f64(l, &what, loc)?, parse_f64(v, &what, loc)?));
            }
            let (wavelengths_nm, values) = sorted_samples(pairs, &what, loc)?;
            Ok(SpectrumValue::Sampled {
                wavelengths_nm,
                values,
            })
        }
    }
}

fn sorted_samples(
    mut pairs: Vec<(f64, f64)>,
    what: &str,
    loc: &Location,
) -> Result<(Vec<f64>, Vec<f64>)> {
    if let Some((l, v)) = pairs
        .iter()
        .find(|(l, v)| !l.is_finite() || *l <= 0.0 || !v.is_finite())
    {
        return Err(Error::at(
            loc,
            format!("{what}: invalid sample {l}:{v} (wavelengths in nm must be positive, values finite)"),
        ));
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(w) = pairs.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(Error::at(
            loc,
            format!("{what}: wavelength {} nm is given twice", w[0].0),
        ));
    }
    Ok(pairs.into_iter().unzip())
}

/// Reads a `.spd` file: one "wavelength value" pair per line (space, tab or comma separated),
/// blank lines and lines starting with `#` ignored.
pub(crate) fn read_spd(path: &Path, loc: &Location) -> Result<(Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        Error::at(
            loc,
            format!("cannot read spectrum file \"{}\": {e}", path.display()),
        )
    })?;
    let file = std::sync::Arc::new(path.to_path_buf());
    let mut pairs = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let here = Location {
            file: file.clone(),
            line: i as u32 + 1,
            column: 1,
        };
        let t = tokens(line);
        if t.len() != 2 {
            return Err(Error::at(
                &here,
                format!("expected \"wavelength value\", found \"{line}\""),
            ));
        }
        let what = "spectrum file sample";
        pairs.push((parse_f64(t[0], what, &here)?, parse_f64(t[1], what, &here)?));
    }
    if pairs.is_empty() {
        return Err(Error::at(
            loc,
            format!("spectrum file \"{}\" has no samples", path.display()),
        ));
    }
    sorted_samples(pairs, &format!("spectrum file \"{}\"", path.display()), loc)
}

/// `<blackbody temperature="6500K" scale="1">`: the temperature may end in K (Mitsuba 0.6).
pub(crate) fn parse_blackbody(el: &Element) -> Result<SpectrumValue> {
    check_attrs(el, &["name", "temperature", "scale"])?;
    let what = describe(el);
    let t = required(el, "temperature")?.trim();
    let t = t
        .strip_suffix('K')
        .or_else(|| t.strip_suffix('k'))
        .unwrap_or(t);
    let temperature_k = parse_f64(t, &format!("{what} temperature"), &el.location)?;
    if !(temperature_k > 0.0 && temperature_k.is_finite()) {
        return Err(Error::at(
            &el.location,
            format!("{what}: the temperature must be positive, found {temperature_k}"),
        ));
    }
    let scale = match el.attr("scale") {
        Some(s) => parse_f64(s, &format!("{what} scale"), &el.location)?,
        None => 1.0,
    };
    Ok(SpectrumValue::Blackbody {
        temperature_k,
        scale,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_split_on_commas_and_whitespace() {
        assert_eq!(tokens(" 1, 2\t3 ,,4\n"), vec!["1", "2", "3", "4"]);
        assert!(tokens("  ").is_empty());
    }

    #[test]
    fn numbers_accept_what_strtod_accepts_for_real_scenes() {
        let l = Location::synthetic("t");
        assert_eq!(parse_f64(" 4.37114e-008 ", "x", &l).unwrap(), 4.37114e-8);
        assert_eq!(parse_f64("-1.", "x", &l).unwrap(), -1.0);
        assert_eq!(parse_i64(" -1 ", "x", &l).unwrap(), -1);
        assert!(parse_i64("5.0", "x", &l).is_err());
        assert!(parse_bool("yes", "x", &l).is_err());
        assert!(parse_bool("TRUE", "x", &l).unwrap());
    }
}
