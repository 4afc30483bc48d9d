//! `$name` substitution in attribute values (Mitsuba's scene parameters).
//!
//! Parameters come from the command line (`-D name=value`) and from `<default name value>`; a
//! `<default>` only sets a name that is not yet defined, so `-D` wins. At each `$` the longest
//! defined name that follows is replaced (so `$maxDepth` is not read as `$max` + `Depth`); a `$`
//! followed by a name that is not defined is an error naming it. Replacement text is not scanned
//! again.

use crate::{Error, Location, Result};

#[derive(Clone, Debug, Default)]
pub(crate) struct Params {
    entries: Vec<(String, String)>,
}

impl Params {
    /// Sets a value, replacing an earlier one (command-line definitions; the last `-D` wins).
    pub fn set(&mut self, name: &str, value: &str) {
        match self.entries.iter_mut().find(|(n, _)| n == name) {
            Some((_, v)) => *v = value.to_string(),
            None => self.entries.push((name.to_string(), value.to_string())),
        }
    }

    /// `<default>`: sets the value only if the name is not defined yet.
    pub fn set_default(&mut self, name: &str, value: &str) {
        if !self.entries.iter().any(|(n, _)| n == name) {
            self.entries.push((name.to_string(), value.to_string()));
        }
    }

    /// The longest defined name that `text` starts with, and its value.
    fn longest_prefix(&self, text: &str) -> Option<(&str, &str)> {
        self.entries
            .iter()
            .filter(|(n, _)| !n.is_empty() && text.starts_with(n.as_str()))
            .max_by_key(|(n, _)| n.len())
            .map(|(n, v)| (n.as_str(), v.as_str()))
    }

    /// Substitutes every `$name` in `value`. `attr`, `tag` and `location` are for the message.
    pub fn substitute(
        &self,
        value: &str,
        attr: &str,
        tag: &str,
        location: &Location,
    ) -> Result<String> {
        if !value.contains('$') {
            return Ok(value.to_string());
        }
        let mut out = String::with_capacity(value.len());
        let mut rest = value;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            if let Some((name, v)) = self.longest_prefix(after) {
                out.push_str(v);
                rest = &after[name.len()..];
                continue;
            }
            let ident: String = after
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if ident.is_empty() {
                out.push('$');
                rest = after;
                continue;
            }
            return Err(Error::at(
                location,
                format!(
                    "undefined parameter \"${ident}\" in {attr}=\"{value}\" of <{tag}> \
                     (define it with -D {ident}=VALUE or <default name=\"{ident}\" value=\"...\"/>)"
                ),
            ));
        }
        out.push_str(rest);
        Ok(out)
    }

    /// Substitutes all attribute values of an element in place.
    pub fn substitute_attrs(
        &self,
        attrs: &mut [(String, String)],
        tag: &str,
        location: &Location,
    ) -> Result<()> {
        for (k, v) in attrs.iter_mut() {
            if v.contains('$') {
                *v = self.substitute(v, k, tag, location)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn loc() -> Location {
        Location::synthetic("test")
    }

    #[test]
    fn longest_name_wins_and_text_around_is_kept() {
        let mut p = Params::default();
        p.set("max", "1");
        p.set("maxDepth", "7");
        let s = p.substitute("a$maxDepth-$max$", "value", "integer", &loc());
        assert_eq!(s.unwrap(), "a7-1$");
    }

    #[test]
    fn replacement_text_is_not_rescanned() {
        let mut p = Params::default();
        p.set("a", "$b");
        assert_eq!(p.substitute("$a", "v", "t", &loc()).unwrap(), "$b");
    }

    #[test]
    fn defaults_do_not_override_and_set_does() {
        let mut p = Params::default();
        p.set("x", "cli");
        p.set_default("x", "default");
        p.set_default("y", "first");
        p.set_default("y", "second");
        assert_eq!(
            p.substitute("$x $y", "v", "t", &loc()).unwrap(),
            "cli first"
        );
        p.set("x", "later");
        assert_eq!(p.substitute("$x", "v", "t", &loc()).unwrap(), "later");
    }

    #[test]
    fn undefined_parameter_is_named() {
        let p = Params::default();
        let e = p
            .substitute("../$integrator.xml", "filename", "include", &loc())
            .unwrap_err();
        let m = e.to_string();
        assert!(m.contains("\"$integrator\""), "{m}");
        assert!(m.contains("<include>") && m.contains("filename"), "{m}");
        // A lone '$' or one followed by punctuation is kept.
        assert_eq!(p.substitute("5$ $.", "v", "t", &loc()).unwrap(), "5$ $.");
    }
}
