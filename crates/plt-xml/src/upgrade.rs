//! Scenes written for older Mitsuba versions, upgraded on load as Mitsuba 0.6 does: it applies
//! the stylesheets `data/schema/upgrade_0.3.0.xsl` (to scenes older than 0.3.0),
//! `upgrade_0.4.0.xsl` (older than 0.4.0) and `upgrade_0.5.0.xsl` (older than 0.5.0) in turn
//! (`upgrade_0.6.0.xsl` only sets the version). Each stage here is one function with the rules
//! of that stylesheet, applied to the raw element tree before `$param` substitution and
//! `<include>`, as Mitsuba transforms each file before parsing it. Element matches see the
//! parent as written (XSLT matches the source tree).
//!
//! * 0.3.0: `<lookAt ox=.. oy=..>` → `<scale x="-1"/><lookat origin= target= up=>`; `obj`
//!   shapes get `flipTexCoords` = false; shapes without `bsdf`/`ref`/`medium`/`subsurface` get
//!   a `diffuse`; `microfacet`/`phong`/`ward` fold `diffuseAmount`/`specularAmount` into their
//!   reflectances (a `scale` texture, or the old default times the amount); renames: `lambertian`
//!   → `diffuse`, `microfacet` → `roughplastic` (`alphaB` → `alpha`), `mirror` → `conductor` with
//!   `material` Cr, `roughmetal` → `roughconductor` (`alphaB` → `alpha`, `ior` → `eta`),
//!   `roughglass` → `roughdielectric` (`alphaB` → `alpha`), `composite` → `mixturebsdf`,
//!   `exrtexture`/`ldrtexture` → `bitmap`; ward `alphaX`/`alphaY` → `alphaU`/`alphaV`; sphere
//!   `inverted` → `flipNormals`; cylinder `p1`/`p2` → `p0`/`p1`; checkerboard/gridtexture
//!   `brightColor`/`darkColor` → `color0`/`color1`; `sizeMultiplier` → `densityMultiplier`.
//! * 0.4.0: `camera` → `sensor` (perspective: `fovAxis` from `mapSmallerSide`), its `toWorld`
//!   gains a leading `<scale x="-1"/>`; `luminaire` → `emitter` (`intensity` → `radiance` for
//!   area/constant, `irradiance` for directional); `luminaireSamples` → `emitterSamples`; sampler
//!   `depth` → `dimension`; `errctrl` → `adaptive`; `exrfilm` → `hdrfilm`, `pngfilm` → `ldrfilm`;
//!   film `alpha` → `pixelFormat` rgba/rgb; `focusDepth` → `focusDistance`; `intensityScale` and
//!   `densityMultiplier` → `scale`; `<blackbody multiplier>` → `scale`.
//! * 0.5.0: `bump` → `bumpmap`.

use crate::raw::Element;

/// A parsed `major.minor.patch` version.
fn parse_version(v: &str) -> Option<(u32, u32, u32)> {
    let mut it = v.trim().split('.').map(|p| p.trim().parse::<u32>().ok());
    let a = it.next()??;
    let b = it.next().unwrap_or(Some(0))?;
    let c = it.next().unwrap_or(Some(0))?;
    Some((a, b, c))
}

/// Upgrades a document's `<scene>` written for a version before 0.5.0 to 0.6.0; returns the
/// warning to give (naming the version), or `None` when nothing was upgraded.
pub(crate) fn upgrade(root: &mut Element) -> Option<String> {
    if root.tag != "scene" {
        return None;
    }
    let written = root.attr("version")?.to_string();
    let v = parse_version(&written)?;
    if v >= (0, 5, 0) {
        return None;
    }
    let mut stages = Vec::new();
    if v < (0, 3, 0) {
        upgrade_0_3(root, None);
        stages.push("0.3.0");
    }
    if v < (0, 4, 0) {
        upgrade_0_4(root, None);
        stages.push("0.4.0");
    }
    upgrade_0_5(root);
    stages.push("0.5.0");
    for (k, val) in &mut root.attrs {
        if k == "version" {
            *val = "0.6.0".into();
        }
    }
    Some(format!(
        "{}: scene version {written} upgraded to 0.6.0 as Mitsuba 0.6 does (rules of upgrade_{}.xsl)",
        root.location,
        stages.join(".xsl, upgrade_")
    ))
}

fn attr_mut<'a>(el: &'a mut Element, name: &str) -> Option<&'a mut String> {
    el.attrs.iter_mut().find(|(k, _)| k == name).map(|(_, v)| v)
}

fn set_attr(el: &mut Element, name: &str, value: &str) {
    match attr_mut(el, name) {
        Some(v) => *v = value.to_string(),
        None => el.attrs.push((name.to_string(), value.to_string())),
    }
}

fn new_element(like: &Element, tag: &str, attrs: &[(&str, &str)]) -> Element {
    Element {
        tag: tag.to_string(),
        attrs: attrs
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect(),
        children: Vec::new(),
        location: like.location.clone(),
        included_at: like.included_at.clone(),
    }
}

/// Renames the `name` attribute `from` → `to` of a child element with tag in `tags` (any tag
/// when empty).
fn rename_param(el: &mut Element, tags: &[&str], from: &str, to: &str) {
    if (tags.is_empty() || tags.contains(&el.tag.as_str())) && el.attr("name") == Some(from) {
        set_attr(el, "name", to);
    }
}

type Parent<'a> = Option<(&'a str, Option<&'a str>)>;

/// `upgrade_0.3.0.xsl`.
fn upgrade_0_3(el: &mut Element, parent: Parent) {
    let tag = el.tag.clone();
    let ty = el.attr("type").map(str::to_string);
    let ty = ty.as_deref();
    // parameter renames that depend on the (source) parent
    if let Some((ptag, pty)) = parent {
        match (ptag, pty) {
            ("shape", Some("sphere")) => rename_param(el, &["boolean"], "inverted", "flipNormals"),
            ("shape", Some("cylinder")) => {
                if el.tag == "point" && el.attr("name") == Some("p1") {
                    set_attr(el, "name", "p0");
                } else if el.tag == "point" && el.attr("name") == Some("p2") {
                    set_attr(el, "name", "p1");
                }
            }
            ("texture", Some("checkerboard" | "gridtexture")) => {
                rename_param(el, &["spectrum"], "brightColor", "color0");
                rename_param(el, &["spectrum"], "darkColor", "color1");
            }
            ("bsdf", Some("ward")) => {
                rename_param(el, &["float"], "alphaX", "alphaU");
                rename_param(el, &["float"], "alphaY", "alphaV");
            }
            ("bsdf", Some("microfacet" | "roughglass")) => {
                rename_param(el, &["float"], "alphaB", "alpha")
            }
            ("bsdf", Some("roughmetal")) => {
                rename_param(el, &["float"], "alphaB", "alpha");
                rename_param(el, &["float"], "ior", "eta");
            }
            _ => {}
        }
    }
    rename_param(el, &["float"], "sizeMultiplier", "densityMultiplier");

    // children first (they match against this element as written)
    let children = std::mem::take(&mut el.children);
    let mut out = Vec::with_capacity(children.len());
    for mut c in children {
        if c.tag == "lookAt" && c.attr("ox").is_some() {
            out.push(new_element(&c, "scale", &[("x", "-1")]));
            let triple = |c: &Element, p: &str| {
                ["x", "y", "z"]
                    .map(|a| c.attr(&format!("{p}{a}")).unwrap_or("").to_string())
                    .join(", ")
            };
            let mut attrs = vec![
                ("origin".to_string(), triple(&c, "o")),
                ("target".to_string(), triple(&c, "t")),
            ];
            if c.attr("ux").is_some() {
                attrs.push(("up".to_string(), triple(&c, "u")));
            }
            c.tag = "lookat".into();
            c.attrs = attrs;
            out.push(c);
            continue;
        }
        upgrade_0_3(&mut c, Some((&tag, ty)));
        out.push(c);
    }
    el.children = out;

    match (tag.as_str(), ty) {
        ("shape", _) => {
            if ty == Some("obj") {
                let b = new_element(
                    el,
                    "boolean",
                    &[("name", "flipTexCoords"), ("value", "false")],
                );
                el.children.push(b);
            }
            let has = |t: &str| el.children.iter().any(|c| c.tag == t);
            if !has("bsdf") && !has("ref") && !has("medium") && !has("subsurface") {
                let b = new_element(el, "bsdf", &[("type", "diffuse")]);
                el.children.push(b);
            }
        }
        ("bsdf", Some(t @ ("microfacet" | "phong" | "ward"))) => {
            fold_amounts(el, t);
            if t == "microfacet" {
                set_attr(el, "type", "roughplastic");
            }
        }
        ("bsdf", Some("lambertian")) => set_attr(el, "type", "diffuse"),
        ("bsdf", Some("mirror")) => {
            set_attr(el, "type", "conductor");
            let m = new_element(el, "string", &[("name", "material"), ("value", "Cr")]);
            el.children.push(m);
        }
        ("bsdf", Some("roughmetal")) => set_attr(el, "type", "roughconductor"),
        ("bsdf", Some("roughglass")) => set_attr(el, "type", "roughdielectric"),
        ("bsdf", Some("composite")) => set_attr(el, "type", "mixturebsdf"),
        ("texture", Some("exrtexture" | "ldrtexture")) => set_attr(el, "type", "bitmap"),
        _ => {}
    }
}

/// The 0.3.0 rule for `microfacet`/`phong`/`ward`: the reflectances times the old
/// `diffuseAmount`/`specularAmount` (default 1), with the old defaults (diffuse 0 / 0.5 / 0.5,
/// specular 1 / 0.2 / 0.2) where a reflectance is not given; the amounts are dropped.
fn fold_amounts(el: &mut Element, ty: &str) {
    let amount = |el: &Element, name: &str| -> String {
        el.children
            .iter()
            .find(|c| c.tag == "float" && c.attr("name") == Some(name))
            .and_then(|c| c.attr("value"))
            .unwrap_or("1.0")
            .to_string()
    };
    let diffuse_amount = amount(el, "diffuseAmount");
    let specular_amount = amount(el, "specularAmount");
    let (spec_default, diff_default) = match ty {
        "microfacet" => (1.0, 0.0),
        _ => (0.2, 0.5),
    };
    let children = std::mem::take(&mut el.children);
    let mut kept = Vec::new();
    let mut diffuse = None;
    let mut specular = None;
    for c in children {
        match c.attr("name") {
            Some("diffuseAmount" | "specularAmount") => {}
            Some("diffuseReflectance") => diffuse = Some(c),
            Some("specularReflectance") => specular = Some(c),
            _ => kept.push(c),
        }
    }
    let scaled = |el: &Element, given: Option<Element>, name: &str, amount: &str, default: f64| {
        let k: f64 = amount.trim().parse().unwrap_or(1.0);
        match given {
            Some(c) if k == 1.0 => c,
            Some(mut c) => {
                let mut t = new_element(&c, "texture", &[("type", "scale"), ("name", name)]);
                t.children.push(new_element(
                    &c,
                    "float",
                    &[("name", "scale"), ("value", amount)],
                ));
                set_attr(&mut c, "name", "value");
                t.children.push(c);
                t
            }
            None => new_element(
                el,
                "spectrum",
                &[("name", name), ("value", &format!("{}", k * default))],
            ),
        }
    };
    let d = scaled(
        el,
        diffuse,
        "diffuseReflectance",
        &diffuse_amount,
        diff_default,
    );
    let s = scaled(
        el,
        specular,
        "specularReflectance",
        &specular_amount,
        spec_default,
    );
    el.children = vec![d, s];
    el.children.extend(kept);
}

/// `upgrade_0.4.0.xsl`.
fn upgrade_0_4(el: &mut Element, parent: Parent) {
    let tag = el.tag.clone();
    let ty = el.attr("type").map(str::to_string);
    let ty = ty.as_deref();
    if let Some((ptag, pty)) = parent {
        match (ptag, pty) {
            ("luminaire", Some("area" | "constant")) => {
                rename_param(el, &[], "intensity", "radiance")
            }
            ("luminaire", Some("directional")) => rename_param(el, &[], "intensity", "irradiance"),
            ("integrator", _) => rename_param(el, &[], "luminaireSamples", "emitterSamples"),
            ("sampler", _) => rename_param(el, &[], "depth", "dimension"),
            _ => {}
        }
        if ptag == "camera" && el.tag == "transform" && el.attr("name") == Some("toWorld") {
            let s = new_element(el, "scale", &[("x", "-1")]);
            el.children.insert(0, s);
        }
    }
    rename_param(el, &["float"], "focusDepth", "focusDistance");
    rename_param(el, &["float"], "intensityScale", "scale");
    rename_param(el, &["float"], "densityMultiplier", "scale");
    if el.tag == "blackbody" {
        for (k, _) in &mut el.attrs {
            if k == "multiplier" {
                *k = "scale".into();
            }
        }
    }
    let children = std::mem::take(&mut el.children);
    let mut out = Vec::with_capacity(children.len() + 1);
    if tag == "camera" && ty == Some("perspective") {
        let larger = children.iter().any(|c| {
            c.tag == "boolean"
                && c.attr("name") == Some("mapSmallerSide")
                && c.attr("value").map(str::trim) == Some("false")
        });
        let axis = if larger { "larger" } else { "smaller" };
        out.push(new_element(
            el,
            "string",
            &[("name", "fovAxis"), ("value", axis)],
        ));
    }
    for mut c in children {
        if tag == "film" && c.tag == "boolean" && c.attr("name") == Some("alpha") {
            let rgba = c.attr("value").map(str::trim) == Some("true");
            let fmt = if rgba { "rgba" } else { "rgb" };
            out.push(new_element(
                &c,
                "string",
                &[("name", "pixelFormat"), ("value", fmt)],
            ));
            continue;
        }
        if tag == "camera" && c.attr("name") == Some("mapSmallerSide") {
            continue;
        }
        upgrade_0_4(&mut c, Some((&tag, ty)));
        out.push(c);
    }
    el.children = out;
    match (tag.as_str(), ty) {
        ("camera", _) => el.tag = "sensor".into(),
        ("luminaire", _) => el.tag = "emitter".into(),
        ("integrator", Some("errctrl")) => set_attr(el, "type", "adaptive"),
        ("film", Some("exrfilm")) => set_attr(el, "type", "hdrfilm"),
        ("film", Some("pngfilm")) => set_attr(el, "type", "ldrfilm"),
        _ => {}
    }
}

/// `upgrade_0.5.0.xsl`.
fn upgrade_0_5(el: &mut Element) {
    if el.tag == "bsdf" && el.attr("type") == Some("bump") {
        set_attr(el, "type", "bumpmap");
    }
    for c in &mut el.children {
        upgrade_0_5(c);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raw::parse_document;
    use std::path::PathBuf;
    use std::sync::Arc;

    fn parse(xml: &str) -> Element {
        let mut w = Vec::new();
        parse_document(xml, &Arc::new(PathBuf::from("t.xml")), &mut w).unwrap()
    }

    /// The element tree without locations: tag, attributes in order, children.
    fn canon(e: &Element) -> String {
        let attrs: Vec<String> = e.attrs.iter().map(|(k, v)| format!("{k}={v:?}")).collect();
        let kids: Vec<String> = e.children.iter().map(canon).collect();
        format!("<{} {}>[{}]", e.tag, attrs.join(" "), kids.join(", "))
    }

    /// Upgrades `old` and checks it equals `new` (a scene written for 0.6), that the warning names
    /// the old version, and that both load.
    fn check(old: &str, new: &str, version: &str) {
        let mut o = parse(old);
        let warning = upgrade(&mut o).expect("an old scene is upgraded");
        assert!(
            warning.contains(version) && warning.contains("t.xml"),
            "{warning}"
        );
        let mut n = parse(new);
        assert!(upgrade(&mut n).is_none(), "a 0.6 scene is left alone");
        assert_eq!(canon(&o), canon(&n));
        let opts = Default::default();
        let a = crate::load_str(old, std::path::Path::new("t.xml"), &opts).unwrap();
        let b = crate::load_str(new, std::path::Path::new("t.xml"), &opts).unwrap();
        assert_eq!(a.version, "0.6.0");
        assert!(a.warnings.iter().any(|w| w.contains("upgraded")));
        assert_eq!(
            format!("{:?}", a.root.props.objects(crate::ObjectKind::Shape).len()),
            format!("{:?}", b.root.props.objects(crate::ObjectKind::Shape).len())
        );
    }

    #[test]
    fn scene_for_0_2_gets_all_rules() {
        let old = r#"<scene version="0.2.0">
            <camera type="perspective">
                <transform name="toWorld"><lookAt ox="0" oy="1" oz="5" tx="0" ty="1" tz="0" ux="0" uy="1" uz="0"/></transform>
                <float name="fov" value="40"/>
                <film type="exrfilm"><boolean name="alpha" value="true"/></film>
            </camera>
            <shape type="sphere"><boolean name="inverted" value="true"/><bsdf type="lambertian"/></shape>
            <shape type="cylinder"><point name="p1" x="0" y="0" z="0"/><point name="p2" x="0" y="1" z="0"/><bsdf type="mirror"/></shape>
            <shape type="sphere"><bsdf type="phong"><float name="diffuseAmount" value="0.5"/><float name="exponent" value="20"/></bsdf></shape>
            <shape type="sphere"><bsdf type="microfacet"><float name="alphaB" value="0.1"/><rgb name="diffuseReflectance" value="0.5"/><float name="diffuseAmount" value="0.8"/></bsdf></shape>
            <shape type="sphere"/>
            <texture type="checkerboard" id="c"><spectrum name="brightColor" value="0.8"/><spectrum name="darkColor" value="0.1"/></texture>
            <luminaire type="constant"><spectrum name="intensity" value="1"/></luminaire>
        </scene>"#;
        let new = r#"<scene version="0.6.0">
            <sensor type="perspective">
                <string name="fovAxis" value="smaller"/>
                <transform name="toWorld"><scale x="-1"/><scale x="-1"/><lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/></transform>
                <float name="fov" value="40"/>
                <film type="hdrfilm"><string name="pixelFormat" value="rgba"/></film>
            </sensor>
            <shape type="sphere"><boolean name="flipNormals" value="true"/><bsdf type="diffuse"/></shape>
            <shape type="cylinder"><point name="p0" x="0" y="0" z="0"/><point name="p1" x="0" y="1" z="0"/><bsdf type="conductor"><string name="material" value="Cr"/></bsdf></shape>
            <shape type="sphere"><bsdf type="phong"><spectrum name="diffuseReflectance" value="0.25"/><spectrum name="specularReflectance" value="0.2"/><float name="exponent" value="20"/></bsdf></shape>
            <shape type="sphere"><bsdf type="roughplastic"><texture type="scale" name="diffuseReflectance"><float name="scale" value="0.8"/><rgb name="value" value="0.5"/></texture><spectrum name="specularReflectance" value="1"/><float name="alpha" value="0.1"/></bsdf></shape>
            <shape type="sphere"><bsdf type="diffuse"/></shape>
            <texture type="checkerboard" id="c"><spectrum name="color0" value="0.8"/><spectrum name="color1" value="0.1"/></texture>
            <emitter type="constant"><spectrum name="radiance" value="1"/></emitter>
        </scene>"#;
        check(old, new, "0.2.0");
    }

    #[test]
    fn scene_for_0_3_gets_the_0_4_and_0_5_rules() {
        let old = r#"<scene version="0.3.0">
            <camera type="perspective">
                <transform name="toWorld"><lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/></transform>
                <boolean name="mapSmallerSide" value="false"/>
                <float name="fov" value="40"/>
                <film type="pngfilm"><boolean name="alpha" value="false"/></film>
            </camera>
            <shape type="sphere">
                <bsdf type="bump"><texture type="bitmap" name="bump"><string name="filename" value="h.png"/></texture><bsdf type="diffuse"/></bsdf>
                <luminaire type="area"><blackbody name="intensity" temperature="3000" multiplier="2"/></luminaire>
            </shape>
            <luminaire type="directional"><vector name="direction" x="0" y="-1" z="0"/><spectrum name="intensity" value="3"/><float name="intensityScale" value="2"/></luminaire>
        </scene>"#;
        let new = r#"<scene version="0.6.0">
            <sensor type="perspective">
                <string name="fovAxis" value="larger"/>
                <transform name="toWorld"><scale x="-1"/><lookat origin="0, 1, 5" target="0, 1, 0" up="0, 1, 0"/></transform>
                <float name="fov" value="40"/>
                <film type="ldrfilm"><string name="pixelFormat" value="rgb"/></film>
            </sensor>
            <shape type="sphere">
                <bsdf type="bumpmap"><texture type="bitmap" name="bump"><string name="filename" value="h.png"/></texture><bsdf type="diffuse"/></bsdf>
                <emitter type="area"><blackbody name="radiance" temperature="3000" scale="2"/></emitter>
            </shape>
            <emitter type="directional"><vector name="direction" x="0" y="-1" z="0"/><spectrum name="irradiance" value="3"/><float name="scale" value="2"/></emitter>
        </scene>"#;
        let mut o = parse(old);
        assert!(upgrade(&mut o).unwrap().contains("0.3.0"));
        let n = parse(new);
        assert_eq!(canon(&o), canon(&n));
    }

    #[test]
    fn scene_for_0_4_gets_the_0_5_rule_and_0_5_is_untouched() {
        let old = r#"<scene version="0.4.4"><shape type="sphere"><bsdf type="bump"><bsdf type="diffuse"/><float name="scale" value="2"/></bsdf></shape></scene>"#;
        let new = r#"<scene version="0.6.0"><shape type="sphere"><bsdf type="bumpmap"><bsdf type="diffuse"/><float name="scale" value="2"/></bsdf></shape></scene>"#;
        let mut o = parse(old);
        assert!(upgrade(&mut o).unwrap().contains("0.4.4"));
        assert_eq!(canon(&o), canon(&parse(new)));
        let mut five = parse(r#"<scene version="0.5.0"><bsdf type="bump"/></scene>"#);
        assert!(upgrade(&mut five).is_none());
        assert_eq!(five.children[0].attr("type"), Some("bump"));
    }
}
