//! Third stage of loading: the expanded element tree → [`Object`]s with typed [`Properties`],
//! resolving `<ref>`, `<alias>` and `<null>` in document order.
//!
//! Mitsuba 0.6 registers an object's id when its element *ends*, so a reference must come after
//! the definition; we say so when a reference is written before its target. A `<null id="x"/>`
//! defines `x` as nothing: a `<ref id="x"/>` to it adds nothing (handy with `$param` ids).

use crate::expand::{check_attrs, required};
use crate::raw::Element;
use crate::transform::parse_transform;
use crate::values::{
    describe, parse_blackbody, parse_bool, parse_f64, parse_i64, parse_rgb, parse_spectrum,
    parse_xyz,
};
use crate::{Error, Location, Object, ObjectKind, Properties, Property, Result, Value};
use std::collections::HashMap;
use std::sync::Arc;

enum Named {
    Object(Arc<Object>),
    Null,
}

pub(crate) struct Builder {
    pub warnings: Vec<String>,
    named: HashMap<String, (Named, Location)>,
    /// Every id defined anywhere (first definition), to tell forward references from typos.
    defined: HashMap<String, Location>,
    /// Ids of the objects whose elements are open (a reference to one of them is a cycle).
    open: Vec<String>,
}

const OBJECT_ATTRS: &[&str] = &["type", "id", "name"];

fn collect_ids(el: &Element, out: &mut HashMap<String, Location>) {
    let id = match el.tag.as_str() {
        "ref" => None,
        "alias" => el.attr("as"),
        _ => el.attr("id"),
    };
    if let Some(id) = id {
        out.entry(id.to_string())
            .or_insert_with(|| el.location.clone());
    }
    for c in &el.children {
        collect_ids(c, out);
    }
}

impl Builder {
    pub fn new(root: &Element) -> Self {
        let mut defined = HashMap::new();
        collect_ids(root, &mut defined);
        Builder {
            warnings: Vec::new(),
            named: HashMap::new(),
            defined,
            open: Vec::new(),
        }
    }

    /// Builds the `<scene>` object.
    pub fn build_scene(mut self, root: Element) -> Result<(Arc<Object>, Vec<String>)> {
        let mut props = Properties::new("scene", root.location.clone());
        for child in root.children {
            self.child(child, &mut props, ObjectKind::Scene)?;
        }
        // Media nothing referenced: dropped with a warning (a reference was already an error).
        let mut dropped = Vec::new();
        props.retain(|p| match &p.value {
            Value::Object(o) if o.kind == ObjectKind::Medium => {
                dropped.push(format!(
                    "{}: medium{} is declared but never referenced: ignored (media are not \
                     supported yet)",
                    o.location,
                    o.id.as_ref()
                        .map(|i| format!(" \"{i}\""))
                        .unwrap_or_default()
                ));
                false
            }
            _ => true,
        });
        self.warnings.extend(dropped);
        // Top-level objects that something references are used through those references.
        self.named.clear();
        for p in props.iter() {
            if let Value::Object(o) = &p.value {
                if o.id.is_some() && Arc::strong_count(o) > 1 {
                    p.mark_used();
                }
            }
        }
        let id = root
            .attrs
            .iter()
            .find(|(k, _)| k == "id")
            .map(|(_, v)| v.clone());
        let scene = Arc::new(Object {
            kind: ObjectKind::Scene,
            plugin_type: String::new(),
            id,
            props,
            location: root.location,
        });
        Ok((scene, self.warnings))
    }

    fn lookup(&self, id: &str, el: &Element) -> Result<&Named> {
        if let Some((n, _)) = self.named.get(id) {
            return Ok(n);
        }
        let msg = if self.open.iter().any(|o| o == id) {
            format!(
                "<{}> refers to \"{id}\", an object that encloses it",
                el.tag
            )
        } else if let Some(def) = self.defined.get(id) {
            format!(
                "<{}> refers to \"{id}\" before its definition at {def} (objects must be \
                 defined before they are referenced)",
                el.tag
            )
        } else {
            format!("<{}> refers to unknown id \"{id}\"", el.tag)
        };
        Err(Error::at(&el.location, msg))
    }

    fn register(&mut self, id: &str, what: Named, location: &Location) -> Result<()> {
        if let Some((_, first)) = self.named.get(id) {
            return Err(Error::at(
                location,
                format!("duplicate id \"{id}\" (first defined at {first})"),
            ));
        }
        self.named.insert(id.to_string(), (what, location.clone()));
        Ok(())
    }

    fn child(
        &mut self,
        el: Element,
        parent: &mut Properties,
        parent_kind: ObjectKind,
    ) -> Result<()> {
        match el.included_at.clone() {
            None => self.child_here(el, parent, parent_kind),
            Some(suffix) => self.child_here(el, parent, parent_kind).map_err(|mut e| {
                e.message.push_str(&suffix);
                e
            }),
        }
    }

    fn child_here(
        &mut self,
        el: Element,
        parent: &mut Properties,
        parent_kind: ObjectKind,
    ) -> Result<()> {
        if let Some(kind) = ObjectKind::from_tag(&el.tag) {
            if kind == ObjectKind::Scene {
                return Err(Error::at(
                    &el.location,
                    "<scene> cannot be nested (use <include>)",
                ));
            }
            if kind == ObjectKind::Medium && parent_kind != ObjectKind::Scene {
                return Err(Error::at(
                    &el.location,
                    format!(
                        "participating media are not supported: medium {}(type \"{}\") inside <{}>",
                        el.attr("id")
                            .map(|i| format!("\"{i}\" "))
                            .unwrap_or_default(),
                        el.attr("type").unwrap_or(""),
                        parent_kind.tag()
                    ),
                ));
            }
            let name = el.attr("name").unwrap_or("").to_string();
            let location = el.location.clone();
            let obj = self.object(el, kind)?;
            if let Some(id) = &obj.id {
                self.register(id, Named::Object(obj.clone()), &location)?;
            }
            return parent.insert(Property::new(name, Value::Object(obj), location));
        }
        match el.tag.as_str() {
            "ref" => {
                check_attrs(&el, &["id", "name"])?;
                no_children(&el)?;
                let id = required(&el, "id")?;
                if let Named::Object(o) = self.lookup(id, &el)? {
                    if o.kind == ObjectKind::Medium {
                        return Err(Error::at(
                            &el.location,
                            format!(
                                "participating media are not supported: reference to medium \"{id}\" \
                                 (type \"{}\", declared at {})",
                                o.plugin_type, o.location
                            ),
                        ));
                    }
                    let name = el.attr("name").unwrap_or("");
                    let p = Property::new(name, Value::Object(o.clone()), el.location.clone());
                    parent.insert(p)?;
                }
                Ok(())
            }
            "null" => {
                check_attrs(&el, &["id", "name"])?;
                no_children(&el)?;
                if let Some(id) = el.attr("id") {
                    self.register(id, Named::Null, &el.location)?;
                }
                Ok(())
            }
            "alias" => {
                check_attrs(&el, &["id", "as"])?;
                no_children(&el)?;
                let id = required(&el, "id")?;
                let alias = required(&el, "as")?;
                let target = match self.lookup(id, &el)? {
                    Named::Object(o) => Named::Object(o.clone()),
                    Named::Null => Named::Null,
                };
                self.register(alias, target, &el.location)
            }
            "translate" | "rotate" | "scale" | "matrix" | "lookat" | "lookAt" => Err(Error::at(
                &el.location,
                format!("<{}> is only allowed inside <transform>", el.tag),
            )),
            _ => {
                let p = property(&el, parent_kind)?;
                if parent_kind == ObjectKind::Scene {
                    self.warnings.push(format!(
                        "{}: {} directly under <scene> is ignored",
                        el.location,
                        describe(&el)
                    ));
                    p.mark_used();
                    // Several included integrator files may each set them: the last one stays.
                    parent.set(p);
                    return Ok(());
                }
                parent.insert(p)
            }
        }
    }

    fn object(&mut self, el: Element, kind: ObjectKind) -> Result<Arc<Object>> {
        check_attrs(&el, OBJECT_ATTRS)?;
        let plugin_type = required(&el, "type")?.trim().to_ascii_lowercase();
        if plugin_type.is_empty() {
            return Err(Error::at(
                &el.location,
                format!("<{}> has an empty type attribute", el.tag),
            ));
        }
        let id = el.attr("id").map(str::to_string);
        let mut props = Properties::new(plugin_type.clone(), el.location.clone());
        let opened = id.is_some();
        if let Some(id) = &id {
            self.open.push(id.clone());
        }
        let result = el
            .children
            .into_iter()
            .try_for_each(|c| self.child(c, &mut props, kind));
        if opened {
            self.open.pop();
        }
        result?;
        Ok(Arc::new(Object {
            kind,
            plugin_type,
            id,
            props,
            location: el.location,
        }))
    }
}

fn no_children(el: &Element) -> Result<()> {
    match el.children.first() {
        Some(c) => Err(Error::at(
            &c.location,
            format!("<{}> takes no child elements, found <{}>", el.tag, c.tag),
        )),
        None => Ok(()),
    }
}

/// A property element (`<float name="fov" value="45"/>`, `<rgb>`, `<transform>`, ...).
fn property(el: &Element, parent_kind: ObjectKind) -> Result<Property> {
    let known = matches!(
        el.tag.as_str(),
        "integer"
            | "float"
            | "boolean"
            | "string"
            | "point"
            | "vector"
            | "rgb"
            | "srgb"
            | "spectrum"
            | "blackbody"
            | "transform"
    );
    if !known {
        return Err(Error::at(
            &el.location,
            format!(
                "unknown tag <{}> (expected an object such as <bsdf type=\"...\">, a property \
                 such as <float name=\"...\" value=\"...\"/>, or one of <ref>, <include>, \
                 <default>, <alias>, <null>)",
                el.tag
            ),
        ));
    }
    let name = required(el, "name")?;
    if name.is_empty() {
        return Err(Error::at(
            &el.location,
            format!("<{}> with an empty name", el.tag),
        ));
    }
    if el.tag != "transform" {
        no_children(el)?;
    }
    let what = describe(el);
    let loc = &el.location;
    let in_emitter = parent_kind == ObjectKind::Emitter;
    let value = match el.tag.as_str() {
        "integer" | "float" | "boolean" | "string" => {
            check_attrs(el, &["name", "value"])?;
            let text = required(el, "value")?;
            match el.tag.as_str() {
                "integer" => Value::Integer(parse_i64(text, &what, loc)?),
                "float" => Value::Float(parse_f64(text, &what, loc)?),
                "boolean" => Value::Boolean(parse_bool(text, &what, loc)?),
                _ => Value::String(text.to_string()),
            }
        }
        "point" | "vector" => {
            check_attrs(el, &["name", "x", "y", "z", "value"])?;
            let v = parse_xyz(el, None)?;
            if el.tag == "point" {
                Value::Point(v)
            } else {
                Value::Vector(v)
            }
        }
        "rgb" | "srgb" => Value::Spectrum(parse_rgb(el, in_emitter)?),
        "spectrum" => Value::Spectrum(parse_spectrum(el, in_emitter)?),
        "blackbody" => Value::Spectrum(parse_blackbody(el)?),
        _ => Value::Transform(parse_transform(el)?),
    };
    Ok(Property::new(name, value, loc.clone()))
}
