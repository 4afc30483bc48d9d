//! Second stage of loading: on the raw element tree, in document order, apply `<default>`,
//! `$param` substitution, `<include>` and the `--integrator` override, giving one tree with
//! final attribute strings. Nothing is typed yet, so a replaced integrator's `$params` are never
//! looked at.
//!
//! Mitsuba 0.6 semantics (`SceneHandler`): parameters are substituted when an element starts, so
//! a `<default>` applies to what follows it; an included file is parsed with a *copy* of the
//! includer's parameters (its `<default>`s do not leak back) and shares its object ids. The
//! filename of an `<include>` is resolved relative to the directory of the including file.

use crate::raw::{decode_utf8, parse_document, Element};
use crate::subst::Params;
use crate::{Error, LoadOptions, Location, Result};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Includes nested deeper than this are an error.
pub(crate) const MAX_INCLUDE_DEPTH: usize = 32;

pub(crate) struct Expander<'o> {
    options: &'o LoadOptions,
    pub warnings: Vec<String>,
    /// The chain of files being read: the main file, then each open include.
    stack: Vec<PathBuf>,
    /// Whether an integrator was found at scene level (for `--integrator` without one).
    integrator_seen: bool,
    /// Directory of the main scene file: the fallback for include names (see [`Expander::include`]).
    main_dir: PathBuf,
}

fn include_key(path: &Path) -> PathBuf {
    std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf())
}

/// Checks the element's attributes against the allowed ones.
pub(crate) fn check_attrs(el: &Element, allowed: &[&str]) -> Result<()> {
    for (k, _) in &el.attrs {
        // Namespace declarations and schema hints (xmlns, xsi:...) are XML's, not Mitsuba's.
        let xml_own = k.starts_with("xmlns") || k.starts_with("xsi:");
        if !allowed.contains(&k.as_str()) && !xml_own {
            return Err(Error::at(
                &el.location,
                format!(
                    "unexpected attribute \"{k}\" on <{}> (allowed: {})",
                    el.tag,
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

pub(crate) fn required<'e>(el: &'e Element, attr: &str) -> Result<&'e str> {
    el.attr(attr).ok_or_else(|| {
        Error::at(
            &el.location,
            format!("<{}> requires the attribute \"{attr}\"", el.tag),
        )
    })
}

/// Checks `<scene version="...">`, mandatory since Mitsuba 0.3.
pub(crate) fn check_version(scene: &Element) -> Result<String> {
    let v = scene.attr("version").unwrap_or("").trim();
    if v.is_empty() {
        return Err(Error::at(
            &scene.location,
            "<scene> requires a version attribute, e.g. <scene version=\"0.6.0\">",
        ));
    }
    Ok(v.to_string())
}

impl<'o> Expander<'o> {
    pub fn new(options: &'o LoadOptions, main_file: &Path) -> Self {
        Expander {
            options,
            warnings: Vec::new(),
            stack: vec![include_key(main_file)],
            integrator_seen: false,
            main_dir: main_file.parent().unwrap_or(Path::new("")).to_path_buf(),
        }
    }

    /// Expands the document element (which must be `<scene>`); returns it with its version.
    pub fn expand_scene(&mut self, mut root: Element) -> Result<Element> {
        if root.tag != "scene" {
            return Err(Error::at(
                &root.location,
                format!(
                    "the document element must be <scene version=\"...\">, found <{}>",
                    root.tag
                ),
            ));
        }
        let mut params = Params::default();
        for (k, v) in &self.options.defines {
            params.set(k, v);
        }
        params.substitute_attrs(&mut root.attrs, "scene", &root.location)?;
        check_version(&root)?;
        check_attrs(&root, &["version", "id"])?;
        let children = std::mem::take(&mut root.children);
        self.expand_children(children, &mut params, true, &mut root.children)?;
        if let (Some(t), false) = (&self.options.integrator_override, self.integrator_seen) {
            let loc = Location::synthetic("--integrator");
            root.children
                .insert(0, integrator_element(t, Vec::new(), loc));
        }
        Ok(root)
    }

    fn expand_children(
        &mut self,
        children: Vec<Element>,
        params: &mut Params,
        at_scene_level: bool,
        out: &mut Vec<Element>,
    ) -> Result<()> {
        for mut el in children {
            match el.tag.as_str() {
                "default" => {
                    params.substitute_attrs(&mut el.attrs, "default", &el.location)?;
                    check_attrs(&el, &["name", "value"])?;
                    let name = required(&el, "name")?;
                    let value = required(&el, "value")?;
                    if name.is_empty() {
                        return Err(Error::at(&el.location, "<default> with an empty name"));
                    }
                    params.set_default(name, value);
                }
                "include" => {
                    params.substitute_attrs(&mut el.attrs, "include", &el.location)?;
                    check_attrs(&el, &["filename"])?;
                    self.include(&el, params, at_scene_level, out)?;
                }
                "integrator"
                    if at_scene_level
                        && self.options.integrator_override.is_some()
                        && !self.overrides_with_its_own_type(&el, params) =>
                {
                    self.integrator_seen = true;
                    out.push(self.replacement(&el, params)?);
                }
                _ => {
                    if at_scene_level && el.tag == "integrator" {
                        self.integrator_seen = true;
                    }
                    params.substitute_attrs(&mut el.attrs, &el.tag, &el.location)?;
                    let kids = std::mem::take(&mut el.children);
                    self.expand_children(kids, params, false, &mut el.children)?;
                    out.push(el);
                }
            }
        }
        Ok(())
    }

    fn include(
        &mut self,
        el: &Element,
        params: &Params,
        at_scene_level: bool,
        out: &mut Vec<Element>,
    ) -> Result<()> {
        let filename = required(el, "filename")?;
        let base = el.location.file.parent().unwrap_or(Path::new(""));
        let mut path = base.join(filename);
        // Mitsuba 0.6 resolves every include against the main scene's directory; Mitsuba 3 and the
        // issue against the including file. The including file wins; the main directory is the
        // fallback for 0.6 scenes whose nested includes rely on it.
        if !path.exists() && self.main_dir.join(filename).exists() {
            path = self.main_dir.join(filename);
        }
        if self.stack.len() > MAX_INCLUDE_DEPTH {
            return Err(Error::at(
                &el.location,
                format!(
                    "includes are nested deeper than {MAX_INCLUDE_DEPTH} levels (at \"{}\")",
                    path.display()
                ),
            ));
        }
        let key = include_key(&path);
        if let Some(i) = self.stack.iter().position(|p| *p == key) {
            let chain: Vec<String> = self.stack[i..]
                .iter()
                .chain(std::iter::once(&key))
                .map(|p| p.display().to_string())
                .collect();
            return Err(Error::at(
                &el.location,
                format!("include cycle: {}", chain.join(" includes ")),
            ));
        }
        let bytes = std::fs::read(&path).map_err(|e| {
            Error::at(
                &el.location,
                format!("cannot read included file \"{}\": {e}", path.display()),
            )
        })?;
        let file = Arc::new(path);
        let first_new = out.len();
        let result = (|| {
            let text = decode_utf8(&bytes, &file)?;
            let mut root = parse_document(&text, &file, &mut self.warnings)?;
            self.warnings.extend(crate::upgrade::upgrade(&mut root));
            self.stack.push(key);
            // Mitsuba 0.6 gives an included file a copy of the parameters.
            let mut local = params.clone();
            let r = if root.tag == "scene" {
                let mut root = root;
                local.substitute_attrs(&mut root.attrs, "scene", &root.location)?;
                check_version(&root)?;
                check_attrs(&root, &["version", "id"])?;
                self.expand_children(root.children, &mut local, at_scene_level, out)
            } else {
                self.expand_children(vec![root], &mut local, at_scene_level, out)
            };
            self.stack.pop();
            r
        })();
        let suffix = format!("\n  (in the file included at {})", el.location);
        result.map_err(|mut e| {
            e.message.push_str(&suffix);
            e
        })?;
        for spliced in &mut out[first_new..] {
            let chain = spliced
                .included_at
                .as_deref()
                .map(String::as_str)
                .unwrap_or("");
            spliced.included_at = Some(Arc::new(format!("{chain}{suffix}")));
        }
        Ok(())
    }

    /// Whether `--integrator` names the type `old` already has (`plt` is `bdpt_plt`): then the
    /// scene's element stays as it is, with all its settings (`spectralSamples`, `sceneUnit`, …).
    fn overrides_with_its_own_type(&self, old: &Element, params: &Params) -> bool {
        let canonical = |t: &str| match t.to_lowercase().as_str() {
            "plt" => "bdpt_plt".to_string(),
            other => other.to_string(),
        };
        let Some(new_type) = &self.options.integrator_override else {
            return false;
        };
        old.attr("type")
            .and_then(|t| {
                params
                    .substitute(t, "type", "integrator", &old.location)
                    .ok()
            })
            .is_some_and(|t| canonical(&t) == canonical(new_type))
    }

    /// The `--integrator TYPE` replacement for a scene's integrator element: keeps maxDepth and
    /// rrDepth (from the element, else from its first nested integrator, as in irrcache →
    /// photonmapper); a `direct` integrator (emission + direct light) becomes maxDepth 2.
    fn replacement(&mut self, old: &Element, params: &Params) -> Result<Element> {
        let new_type = self.options.integrator_override.clone().unwrap_or_default();
        let old_type = old
            .attr("type")
            .and_then(|t| {
                params
                    .substitute(t, "type", "integrator", &old.location)
                    .ok()
            })
            .unwrap_or_default()
            .to_lowercase();
        let mut kids = Vec::new();
        if old_type == "direct" {
            kids.push(Element {
                tag: "integer".into(),
                attrs: vec![
                    ("name".into(), "maxDepth".into()),
                    ("value".into(), "2".into()),
                ],
                children: Vec::new(),
                location: old.location.clone(),
                included_at: None,
            });
        } else {
            let nested = old.children.iter().find(|c| c.tag == "integrator");
            for name in ["maxDepth", "rrDepth"] {
                let found = depth_property(old, name)
                    .or_else(|| nested.and_then(|n| depth_property(n, name)));
                if let Some(p) = found {
                    let mut p = p.clone();
                    p.children.clear();
                    params.substitute_attrs(&mut p.attrs, &p.tag, &p.location)?;
                    kids.push(p);
                }
            }
        }
        let mut new = integrator_element(&new_type, kids, old.location.clone());
        if let Some(id) = old.attr("id") {
            // Kept so that a <ref> to the replaced integrator still resolves.
            let id = params.substitute(id, "id", "integrator", &old.location)?;
            new.attrs.push(("id".into(), id));
        }
        Ok(new)
    }
}

fn depth_property<'e>(el: &'e Element, name: &str) -> Option<&'e Element> {
    el.children
        .iter()
        .find(|c| matches!(c.tag.as_str(), "integer" | "float") && c.attr("name") == Some(name))
}

fn integrator_element(t: &str, children: Vec<Element>, location: Location) -> Element {
    Element {
        tag: "integrator".into(),
        attrs: vec![("type".into(), t.to_string())],
        children,
        location,
        included_at: None,
    }
}
