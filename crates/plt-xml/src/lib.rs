//! Mitsuba 0.5/0.6 XML scene loader.
//!
//! Parses a scene file (with `<include>`, `<default>`, `$param` substitution, `<alias>`, `<ref>`) into a
//! tree of [`Object`]s whose [`Properties`] are typed and carry the file:line of every value. The loader
//! knows nothing of rendering: plugin crates read their parameters through the typed getters, and the
//! builder calls [`Properties::warn_unused`] afterwards so that a misspelt parameter is never silent.

mod error;
mod location;
mod properties;
mod tree;

pub use error::{Error, Result};
pub use location::Location;
pub use properties::{Properties, Property, Value};
pub use tree::{Intent, Object, ObjectKind, SceneTree, SpectrumValue};
