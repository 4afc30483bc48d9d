use crate::{Location, Properties, Property, Result, Value};
use glam::DMat4;
use std::collections::HashSet;
use std::sync::Arc;

/// The object kinds of Mitsuba 0.6's scene format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ObjectKind {
    Scene,
    Integrator,
    Sensor,
    Film,
    Sampler,
    RFilter,
    Shape,
    Bsdf,
    Texture,
    Emitter,
    Medium,
    Phase,
    Subsurface,
}

impl ObjectKind {
    /// The XML tag of this kind (`"bsdf"`, `"rfilter"`, ...).
    pub fn tag(self) -> &'static str {
        match self {
            ObjectKind::Scene => "scene",
            ObjectKind::Integrator => "integrator",
            ObjectKind::Sensor => "sensor",
            ObjectKind::Film => "film",
            ObjectKind::Sampler => "sampler",
            ObjectKind::RFilter => "rfilter",
            ObjectKind::Shape => "shape",
            ObjectKind::Bsdf => "bsdf",
            ObjectKind::Texture => "texture",
            ObjectKind::Emitter => "emitter",
            ObjectKind::Medium => "medium",
            ObjectKind::Phase => "phase",
            ObjectKind::Subsurface => "subsurface",
        }
    }

    pub fn from_tag(tag: &str) -> Option<Self> {
        use ObjectKind::*;
        [
            Scene, Integrator, Sensor, Film, Sampler, RFilter, Shape, Bsdf, Texture, Emitter,
            Medium, Phase, Subsurface,
        ]
        .into_iter()
        .find(|k| k.tag() == tag)
    }
}

/// One plugin instance of the scene: `<bsdf type="diffuse" id="white"> ... </bsdf>`.
///
/// Nested objects (a nested `<bsdf>`, a `<texture name="reflectance">`, an `<emitter>` inside a
/// `<shape>`, a `<ref>`) are entries of `props` with [`Value::Object`](crate::Value::Object); unnamed
/// ones have an empty name. A `<ref>` resolves to the same `Arc<Object>` as its target.
#[derive(Debug)]
pub struct Object {
    pub kind: ObjectKind,
    /// The `type` attribute (`"diffuse"`); empty for the scene.
    pub plugin_type: String,
    pub id: Option<String>,
    pub props: Properties,
    pub location: Location,
}

impl Object {
    /// An object made in code rather than parsed (tests, scenes built programmatically): the object
    /// and each of its properties at `location`. A repeated property name is an error, as in a file.
    pub fn build<'a>(
        kind: ObjectKind,
        plugin_type: &str,
        location: Location,
        props: impl IntoIterator<Item = (&'a str, Value)>,
    ) -> Result<Arc<Object>> {
        let mut p = Properties::new(plugin_type, location.clone());
        for (name, value) in props {
            p.insert(Property::new(name, value, location.clone()))?;
        }
        Ok(Arc::new(Object {
            kind,
            plugin_type: plugin_type.to_string(),
            id: None,
            props: p,
            location,
        }))
    }
}

/// How an RGB or single-valued spectrum is to be upsampled (pbrt's spectrum intents).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Intent {
    /// Reflectance-like, bounded to [0, 1] when it comes from RGB.
    Reflectance,
    /// An emission spectrum: RGB and single values are multiplied by D65 (Mitsuba 0.6's rule for
    /// values inside an `<emitter>`).
    Illuminant,
    /// Unbounded (an index of refraction, a scale).
    Unbounded,
}

/// A spectrum as written in the scene, not yet turned into a sampled spectrum (that is
/// `plt-spectrum`'s job). The intent is decided by the loader (the `intent` attribute, else
/// Illuminant inside an `<emitter>`, else Reflectance).
#[derive(Clone, Debug, PartialEq)]
pub enum SpectrumValue {
    /// A single value: constant (or D65 × value when the intent is Illuminant).
    Constant { value: f64, intent: Intent },
    /// `<rgb>` or `<srgb>` as written: `srgb` is true when the three values are sRGB-encoded (the
    /// `<srgb>` tag) and must be decoded to linear by the consumer. As in Mitsuba 0.6 the tag
    /// decides: `<rgb value="#rrggbb">` is linear (hex / 255), `<srgb value="#rrggbb">` is encoded.
    Rgb {
        rgb: [f64; 3],
        srgb: bool,
        intent: Intent,
    },
    /// `λ:v` pairs in nm, sorted by wavelength; zero outside their range. Also what a `.spd` file becomes.
    Sampled {
        wavelengths_nm: Vec<f64>,
        values: Vec<f64>,
    },
    /// `scale` × Planck's law at `temperature_k`, in W·m⁻²·sr⁻¹·nm⁻¹.
    Blackbody { temperature_k: f64, scale: f64 },
}

/// A loaded scene: the root `<scene>` object with every include, default, alias and reference resolved,
/// plus loader warnings (unused properties are reported later, by [`SceneTree::unused_warnings`],
/// which the builder calls once every plugin has read its parameters).
#[derive(Debug)]
pub struct SceneTree {
    pub root: Arc<Object>,
    /// The `version` attribute of `<scene>`.
    pub version: String,
    pub warnings: Vec<String>,
}

/// Re-exported so plugin code can name the transform type without depending on glam directly.
pub type Transform = DMat4;

impl SceneTree {
    /// Every object of `kind` reachable from the root (the root itself for `Scene`), depth first in
    /// file order, each once (an object referenced from several places is listed once). Does not
    /// mark anything as used.
    pub fn find(&self, kind: ObjectKind) -> Vec<&Arc<Object>> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        if self.root.kind == kind {
            out.push(&self.root);
        }
        seen.insert(Arc::as_ptr(&self.root));
        find_in(&self.root, kind, &mut seen, &mut out);
        out
    }

    /// "file:line:col: unused property ..." for every property (and nested object) that no plugin
    /// read, over the whole tree. Call it after the scene has been built. Objects that nobody read
    /// are reported once, not their contents.
    pub fn unused_warnings(&self) -> Vec<String> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        unused_in(&self.root, &mut seen, &mut out);
        out
    }
}

fn find_in<'a>(
    obj: &'a Object,
    kind: ObjectKind,
    seen: &mut HashSet<*const Object>,
    out: &mut Vec<&'a Arc<Object>>,
) {
    for p in obj.props.iter() {
        if let Value::Object(o) = &p.value {
            if seen.insert(Arc::as_ptr(o)) {
                if o.kind == kind {
                    out.push(o);
                }
                find_in(o, kind, seen, out);
            }
        }
    }
}

fn unused_in(obj: &Object, seen: &mut HashSet<*const Object>, out: &mut Vec<String>) {
    if !seen.insert(obj as *const Object) {
        return;
    }
    out.extend(obj.props.unused());
    for p in obj.props.iter() {
        if let Value::Object(o) = &p.value {
            if p.was_used() {
                unused_in(o, seen, out);
            }
        }
    }
}
