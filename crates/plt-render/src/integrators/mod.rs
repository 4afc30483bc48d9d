//! Integrators (`<integrator>`): the plugin table and their settings.
//!
//! | type | what |
//! |---|---|
//! | [`path`] | unidirectional path tracing with next-event estimation and MIS |
//! | `direct` | Mitsuba 0.6's direct-illumination integrator, rendered as `path` with `maxDepth` = 2 (the same expectation: emission + direct lighting) |

pub mod path;

pub use path::PathSettings;

use plt_xml::{Object, Result};

/// The integrator of a scene and its settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegratorSettings {
    Path(PathSettings),
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        IntegratorSettings::Path(PathSettings::default())
    }
}

type Constructor = fn(&Object) -> Result<IntegratorSettings>;

/// The plugin table: XML `type` → constructor.
pub const INTEGRATORS: &[(&str, Constructor)] = &[
    ("path", |o| {
        Ok(IntegratorSettings::Path(PathSettings::from_object(o)?))
    }),
    ("direct", |o| {
        Ok(IntegratorSettings::Path(PathSettings::direct_from_object(
            o,
        )?))
    }),
];

/// True when plt implements `<integrator type="...">`.
pub fn is_known_integrator(plugin_type: &str) -> bool {
    plt_xml::plugins::is_registered(INTEGRATORS, plugin_type)
}

impl IntegratorSettings {
    pub fn from_object(obj: &Object) -> Result<Self> {
        plt_xml::plugins::constructor(INTEGRATORS, obj)?(obj)
    }
}
