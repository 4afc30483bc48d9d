//! Plugin tables: one per object kind, XML `type` → constructor (pbrt-v4's `Create`, Mitsuba's
//! plugin registry). The loader does not know the tables' contents; it only gives the lookup and
//! its error message one shape everywhere.

use crate::{Error, Object, Result};

/// A plugin table: `(XML type, constructor)` pairs.
pub type PluginTable<C> = [(&'static str, C)];

/// Whether `plugin_type` has an entry in `table`.
pub fn is_registered<C>(table: &PluginTable<C>, plugin_type: &str) -> bool {
    table.iter().any(|(name, _)| *name == plugin_type)
}

/// The constructor for `obj`'s type, or an error at `obj`'s location naming the type and listing
/// what plt implements for that kind of object.
pub fn constructor<C: Copy>(table: &PluginTable<C>, obj: &Object) -> Result<C> {
    match table.iter().find(|(name, _)| *name == obj.plugin_type) {
        Some((_, make)) => Ok(*make),
        None => Err(Error::at(
            &obj.location,
            format!(
                "unsupported {} type \"{}\" (plt implements: {})",
                obj.kind.tag(),
                obj.plugin_type,
                table.iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Location, ObjectKind, Properties};

    fn object(plugin_type: &str) -> Object {
        let location = Location {
            file: std::sync::Arc::new("scene.xml".into()),
            line: 7,
            column: 3,
        };
        Object {
            kind: ObjectKind::Bsdf,
            plugin_type: plugin_type.to_string(),
            id: None,
            props: Properties::new(plugin_type, location.clone()),
            location,
        }
    }

    const TABLE: &PluginTable<fn() -> u32> = &[("diffuse", || 1), ("twosided", || 2)];

    #[test]
    fn finds_registered_types() {
        assert!(is_registered(TABLE, "twosided"));
        assert!(!is_registered(TABLE, "Diffuse"));
        assert_eq!(constructor(TABLE, &object("twosided")).unwrap()(), 2);
    }

    #[test]
    fn unknown_type_names_kind_type_location_and_alternatives() {
        let msg = constructor(TABLE, &object("roughconductor"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            msg,
            "scene.xml:7:3: unsupported bsdf type \"roughconductor\" (plt implements: diffuse, twosided)"
        );
    }
}
