//! Typed plugin parameters that remember which were read (pbrt's `ReportUnused`, Mitsuba's
//! queried flags).

use crate::{Error, Location, Object, ObjectKind, Result, SpectrumValue};
use glam::{DMat4, DVec3};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A property value as written in the XML.
#[derive(Clone, Debug)]
pub enum Value {
    Integer(i64),
    Float(f64),
    Boolean(bool),
    String(String),
    Point(DVec3),
    Vector(DVec3),
    Spectrum(SpectrumValue),
    Transform(DMat4),
    Object(Arc<Object>),
}

impl Value {
    /// The XML tag this value came from, for messages ("float", "rgb", "bsdf", ...).
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Integer(_) => "integer",
            Value::Float(_) => "float",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Point(_) => "point",
            Value::Vector(_) => "vector",
            Value::Spectrum(_) => "spectrum",
            Value::Transform(_) => "transform",
            Value::Object(o) => o.kind.tag(),
        }
    }
}

#[derive(Debug)]
pub struct Property {
    /// The `name` attribute; empty for unnamed nested objects.
    pub name: String,
    pub value: Value,
    pub location: Location,
    used: AtomicBool,
}

impl Property {
    pub fn new(name: impl Into<String>, value: Value, location: Location) -> Self {
        Property {
            name: name.into(),
            value,
            location,
            used: AtomicBool::new(false),
        }
    }
    pub fn was_used(&self) -> bool {
        self.used.load(Ordering::Relaxed)
    }
    pub fn mark_used(&self) {
        self.used.store(true, Ordering::Relaxed)
    }
}

/// The parameters of one plugin, in file order, with the plugin's type and location for messages.
///
/// `Sync` (the used flags are relaxed atomics, which only ever go from false to true), so a tree may
/// be shared between threads; plugins are still built on one thread, and the render-time
/// structures they produce are shared.
#[derive(Debug)]
pub struct Properties {
    pub plugin: String,
    pub location: Location,
    entries: Vec<Property>,
}

impl Properties {
    pub fn new(plugin: impl Into<String>, location: Location) -> Self {
        Properties {
            plugin: plugin.into(),
            location,
            entries: Vec::new(),
        }
    }

    /// Adds a property; a second property with the same non-empty name is an error naming both places.
    pub fn insert(&mut self, p: Property) -> Result<()> {
        if !p.name.is_empty() {
            if let Some(old) = self.entries.iter().find(|e| e.name == p.name) {
                return Err(Error::at(
                    &p.location,
                    format!(
                        "property \"{}\" of {} is specified twice (first at {})",
                        p.name, self.plugin, old.location
                    ),
                ));
            }
        }
        self.entries.push(p);
        Ok(())
    }

    /// Replaces or adds a property (used by the command line's overrides such as `--spp`).
    pub fn set(&mut self, p: Property) {
        self.entries
            .retain(|e| e.name != p.name || p.name.is_empty());
        self.entries.push(p);
    }

    pub fn remove(&mut self, name: &str) -> Option<Property> {
        let i = self.entries.iter().position(|e| e.name == name)?;
        Some(self.entries.remove(i))
    }

    /// Keeps only the properties for which `keep` is true.
    pub fn retain(&mut self, keep: impl FnMut(&Property) -> bool) {
        self.entries.retain(keep);
    }

    pub fn iter(&self) -> impl Iterator<Item = &Property> {
        self.entries.iter()
    }

    pub fn has(&self, name: &str) -> bool {
        self.entries.iter().any(|e| e.name == name)
    }

    /// The raw property, marked as used.
    pub fn get(&self, name: &str) -> Option<&Property> {
        let p = self.entries.iter().find(|e| e.name == name)?;
        p.mark_used();
        Some(p)
    }

    fn wrong_type(&self, p: &Property, expected: &str) -> Error {
        Error::at(
            &p.location,
            format!(
                "property \"{}\" of {} (at {}) has type {}, expected {expected}",
                p.name,
                self.plugin,
                self.location,
                p.value.type_name()
            ),
        )
    }

    fn missing(&self, name: &str, expected: &str) -> Error {
        Error::at(
            &self.location,
            format!(
                "{} requires the {expected} property \"{name}\"",
                self.plugin
            ),
        )
    }

    pub fn float_opt(&self, name: &str) -> Result<Option<f64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Float(v) => Ok(Some(*v)),
                Value::Integer(v) => Ok(Some(*v as f64)),
                _ => Err(self.wrong_type(p, "float")),
            },
        }
    }
    pub fn float(&self, name: &str, default: f64) -> Result<f64> {
        Ok(self.float_opt(name)?.unwrap_or(default))
    }
    pub fn float_required(&self, name: &str) -> Result<f64> {
        self.float_opt(name)?
            .ok_or_else(|| self.missing(name, "float"))
    }

    pub fn int_opt(&self, name: &str) -> Result<Option<i64>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Integer(v) => Ok(Some(*v)),
                Value::Float(v) if v.fract() == 0.0 => Ok(Some(*v as i64)),
                _ => Err(self.wrong_type(p, "integer")),
            },
        }
    }
    pub fn int(&self, name: &str, default: i64) -> Result<i64> {
        Ok(self.int_opt(name)?.unwrap_or(default))
    }

    pub fn bool_opt(&self, name: &str) -> Result<Option<bool>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Boolean(v) => Ok(Some(*v)),
                _ => Err(self.wrong_type(p, "boolean")),
            },
        }
    }
    pub fn bool(&self, name: &str, default: bool) -> Result<bool> {
        Ok(self.bool_opt(name)?.unwrap_or(default))
    }

    pub fn string_opt(&self, name: &str) -> Result<Option<String>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::String(v) => Ok(Some(v.clone())),
                _ => Err(self.wrong_type(p, "string")),
            },
        }
    }
    pub fn string(&self, name: &str, default: &str) -> Result<String> {
        Ok(self
            .string_opt(name)?
            .unwrap_or_else(|| default.to_string()))
    }
    pub fn string_required(&self, name: &str) -> Result<String> {
        self.string_opt(name)?
            .ok_or_else(|| self.missing(name, "string"))
    }

    /// A `<point>` (a `<vector>` is accepted too, as Mitsuba 0.6 does).
    pub fn point_opt(&self, name: &str) -> Result<Option<DVec3>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Point(v) | Value::Vector(v) => Ok(Some(*v)),
                _ => Err(self.wrong_type(p, "point")),
            },
        }
    }
    pub fn point(&self, name: &str, default: DVec3) -> Result<DVec3> {
        Ok(self.point_opt(name)?.unwrap_or(default))
    }
    pub fn vector(&self, name: &str, default: DVec3) -> Result<DVec3> {
        self.point(name, default)
    }

    pub fn transform_opt(&self, name: &str) -> Result<Option<DMat4>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Transform(m) => Ok(Some(*m)),
                _ => Err(self.wrong_type(p, "transform")),
            },
        }
    }
    /// A transform, identity when absent.
    pub fn transform(&self, name: &str) -> Result<DMat4> {
        Ok(self.transform_opt(name)?.unwrap_or(DMat4::IDENTITY))
    }

    /// A spectrum-valued property; a `<float>` or `<integer>` is a constant spectrum (with the
    /// Reflectance intent). Nested textures are not spectra: see [`Properties::object`].
    pub fn spectrum_opt(&self, name: &str) -> Result<Option<SpectrumValue>> {
        match self.get(name) {
            None => Ok(None),
            Some(p) => match &p.value {
                Value::Spectrum(s) => Ok(Some(s.clone())),
                Value::Float(v) => Ok(Some(SpectrumValue::Constant {
                    value: *v,
                    intent: crate::Intent::Reflectance,
                })),
                Value::Integer(v) => Ok(Some(SpectrumValue::Constant {
                    value: *v as f64,
                    intent: crate::Intent::Reflectance,
                })),
                _ => Err(self.wrong_type(p, "spectrum")),
            },
        }
    }

    /// A nested object of the given kind under `name` (a `<texture name="reflectance">`, a `<ref
    /// name="bsdf" id="..."/>`), if the property under that name is an object.
    pub fn object(&self, name: &str) -> Option<&Arc<Object>> {
        let p = self.entries.iter().find(|e| e.name == name)?;
        match &p.value {
            Value::Object(o) => {
                p.mark_used();
                Some(o)
            }
            _ => None,
        }
    }

    /// All nested objects of a kind, named or not, in file order, marked as used.
    pub fn objects(&self, kind: ObjectKind) -> Vec<&Arc<Object>> {
        self.entries
            .iter()
            .filter_map(|e| match &e.value {
                Value::Object(o) if o.kind == kind => {
                    e.mark_used();
                    Some(o)
                }
                _ => None,
            })
            .collect()
    }

    /// Properties nobody read, as warnings with file:line ("file:3:5: unused property \"alpah\" of
    /// roughconductor"). Nested objects are included.
    pub fn unused(&self) -> Vec<String> {
        self.entries
            .iter()
            .filter(|e| !e.was_used())
            .map(|e| {
                let what = if e.name.is_empty() {
                    e.value.type_name().to_string()
                } else {
                    format!("\"{}\"", e.name)
                };
                format!(
                    "{}: unused {} {what} of {}",
                    e.location,
                    if matches!(e.value, Value::Object(_)) {
                        "object"
                    } else {
                        "property"
                    },
                    self.plugin
                )
            })
            .collect()
    }
}
