//! Which light model a scene needs under `bdpt_plt` (`model = auto`, issue 13): the cheapest of
//! radiometric, polarimetric and coherent that gives the same image.
//!
//! - **coherent** if some material's evaluation depends on the incident coherence: rough surfaces
//!   with q > 0 and the rough microfacet plugins mapped to them, `grating` (unless on a `diffuse`
//!   base, where it is its base), `thinfilm` (and `steinberg2021coating`), a birefringent or rough
//!   (q > 0) `thindielectric`;
//! - otherwise **polarimetric** if some path can hold two or more diattenuating events: a
//!   diattenuating material (`dielectric`, `conductor` with a finite index, `plastic`, `coating`,
//!   `thindielectric`, `polarizer`, `retarder`) can be met at every scattering vertex of a path
//!   (`maxDepth` − 1 of them), a polarised emitter (the sky) and the analyser or Stokes output count
//!   one each — intensity then depends on polarisation even without an analyser (light inside a
//!   glass sphere);
//! - otherwise **radiometric**.
//!
//! The analysis reads the `<bsdf>` elements (so the reason names the element: `coherent: grating at
//! scene.xml:120:5`); wrappers are looked through.

use plt_xml::{Object, ObjectKind, Value};
use std::fmt;

/// The light models, cheapest first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Model {
    Radiometric,
    Polarimetric,
    Coherent,
}

impl Model {
    pub fn name(self) -> &'static str {
        match self {
            Model::Radiometric => "radiometric",
            Model::Polarimetric => "polarimetric",
            Model::Coherent => "coherent",
        }
    }

    /// `model` as an integrator parameter writes it (`auto` is `None`).
    pub fn parse(s: &str) -> Option<Option<Model>> {
        match s {
            "auto" => Some(None),
            "radiometric" => Some(Some(Model::Radiometric)),
            "polarimetric" => Some(Some(Model::Polarimetric)),
            "coherent" => Some(Some(Model::Coherent)),
            _ => None,
        }
    }
}

/// What one material element asks of the light.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Need {
    /// Its evaluation depends on the incident coherence.
    Coherence,
    /// It diattenuates (its Mueller matrix mixes S0 with S1/S2).
    Diattenuation,
}

/// The first material that makes a model necessary, for the reason line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Culprit {
    pub plugin: String,
    pub location: String,
}

/// The scene-level facts besides the materials.
#[derive(Clone, Copy, Debug, Default)]
pub struct SceneFacts {
    /// `maxDepth` (segments; −1 unlimited).
    pub max_depth: i32,
    /// A polarised emitter (sky, sunsky with a nonzero `polarization`).
    pub polarised_emitter: bool,
    /// A sensor analyser or Stokes output.
    pub analyser: bool,
}

/// The chosen model and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Choice {
    pub model: Model,
    pub reason: String,
}

impl fmt::Display for Choice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.model.name(), self.reason)
    }
}

fn float_or(obj: &Object, name: &str, default: f64) -> f64 {
    obj.props.float(name, default).unwrap_or(default)
}

/// A property that is present and not the float 0 (a texture counts as nonzero).
fn nonzero(obj: &Object, name: &str) -> bool {
    match obj.props.get(name).map(|p| &p.value) {
        None => false,
        Some(Value::Float(v)) => *v != 0.0,
        Some(Value::Integer(v)) => *v != 0,
        Some(_) => true,
    }
}

/// What the element `obj` itself needs (its children are visited by [`material_needs`]).
pub fn own_need(obj: &Object) -> Option<Need> {
    let q = float_or(obj, "q", 0.0);
    match obj.plugin_type.as_str() {
        // On a diffuse base a grating shows no orders and renders as the base ([`super::grating`]).
        "grating" if on_diffuse(obj) => None,
        "grating" | "thinfilm" | "steinberg2021coating" => Some(Need::Coherence),
        "roughconductor" | "roughdielectric" | "roughplastic" => Some(Need::Coherence),
        "conductor" | "dielectric" if q > 0.0 => Some(Need::Coherence),
        "thindielectric" if q > 0.0 || nonzero(obj, "birefringence") => Some(Need::Coherence),
        "conductor" => {
            let none = obj
                .props
                .string("material", "Cu")
                .is_ok_and(|m| m.eq_ignore_ascii_case("none"));
            (!none).then_some(Need::Diattenuation)
        }
        "dielectric" | "plastic" | "coating" | "roughcoating" | "thindielectric" | "polarizer"
        | "retarder" => Some(Need::Diattenuation),
        _ => None,
    }
}

/// A grating whose nested base is `diffuse`.
fn on_diffuse(obj: &Object) -> bool {
    matches!(obj.props.objects(ObjectKind::Bsdf).as_slice(), [b] if b.plugin_type == "diffuse")
}

/// Every need of `obj` and of the BSDFs nested in it, with the element that has it.
pub fn material_needs(obj: &Object, out: &mut Vec<(Need, Culprit)>) {
    if obj.kind == ObjectKind::Bsdf {
        if let Some(n) = own_need(obj) {
            out.push((
                n,
                Culprit {
                    plugin: obj.plugin_type.clone(),
                    location: obj.location.to_string(),
                },
            ));
        }
    }
    // Grating and thinfilm children are their base: already covered by the parent's need.
    if matches!(obj.plugin_type.as_str(), "thinfilm") {
        return;
    }
    for c in obj.props.objects(ObjectKind::Bsdf) {
        material_needs(c, out);
    }
}

/// The model for materials `materials` (each a `<bsdf>` element a shape uses) and `facts`.
pub fn choose(materials: &[&Object], facts: SceneFacts) -> Choice {
    let mut needs = Vec::new();
    for m in materials {
        material_needs(m, &mut needs);
    }
    if let Some((_, c)) = needs.iter().find(|(n, _)| *n == Need::Coherence) {
        return Choice {
            model: Model::Coherent,
            reason: format!("{} at {}", c.plugin, c.location),
        };
    }
    // Scattering vertices on the longest path: maxDepth segments have maxDepth − 1 of them.
    let vertices = if facts.max_depth < 0 {
        u64::MAX
    } else {
        (facts.max_depth as u64).saturating_sub(1)
    };
    let diattenuator = needs.iter().find(|(n, _)| *n == Need::Diattenuation);
    let events = diattenuator
        .map_or(0, |_| vertices)
        .saturating_add(facts.polarised_emitter as u64)
        .saturating_add(facts.analyser as u64);
    if events >= 2 {
        let mut parts = Vec::new();
        if let Some((_, c)) = diattenuator {
            parts.push(format!("{} at {}", c.plugin, c.location));
        }
        if facts.polarised_emitter {
            parts.push("a polarised emitter".into());
        }
        if facts.analyser {
            parts.push("the analyser/Stokes output".into());
        }
        return Choice {
            model: Model::Polarimetric,
            reason: format!(
                "{} (up to {} diattenuating events on a path)",
                parts.join(" + "),
                if events == u64::MAX {
                    "unlimited".to_string()
                } else {
                    events.to_string()
                }
            ),
        };
    }
    Choice {
        model: Model::Radiometric,
        reason: match diattenuator {
            Some((_, c)) => format!(
                "at most one diattenuating event on a path ({} at {})",
                c.plugin, c.location
            ),
            None => "no material depends on coherence or polarisation".into(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn choose_xml(xml: &str, facts: SceneFacts) -> Choice {
        let doc = format!("<scene version=\"0.6.0\">\n{xml}</scene>");
        let t =
            plt_xml::load_str(&doc, std::path::Path::new("s.xml"), &Default::default()).unwrap();
        let objs: Vec<&Object> = t
            .root
            .props
            .objects(ObjectKind::Bsdf)
            .into_iter()
            .map(|o| o.as_ref())
            .collect();
        choose(&objs, facts)
    }

    const DEEP: SceneFacts = SceneFacts {
        max_depth: -1,
        polarised_emitter: false,
        analyser: false,
    };

    #[test]
    fn diffuse_only_scenes_are_radiometric() {
        let c = choose_xml(
            "<bsdf type=\"diffuse\"/><bsdf type=\"twosided\"><bsdf type=\"roughdiffuse\"/></bsdf>",
            DEEP,
        );
        assert_eq!(c.model, Model::Radiometric, "{c}");
        // An ideal mirror (material none) does not diattenuate.
        let c = choose_xml(
            "<bsdf type=\"conductor\"><string name=\"material\" value=\"none\"/></bsdf>",
            DEEP,
        );
        assert_eq!(c.model, Model::Radiometric, "{c}");
        // A grating on a diffuse base shows no orders: it is its base.
        let c = choose_xml(
            "<bsdf type=\"grating\"><bsdf type=\"diffuse\"/></bsdf>",
            DEEP,
        );
        assert_eq!(c.model, Model::Radiometric, "{c}");
        let c = choose_xml(
            "<bsdf type=\"grating\"><bsdf type=\"roughconductor\"/></bsdf>",
            DEEP,
        );
        assert_eq!(c.model, Model::Coherent, "{c}");
    }

    #[test]
    fn coherence_dependent_materials_are_named_with_their_location() {
        for (xml, plugin) in [
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"thinfilm\"><bsdf type=\"conductor\"/></bsdf>", "thinfilm"),
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"thinfilm\"><bsdf type=\"plastic\"/></bsdf>", "thinfilm"),
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"twosided\"><bsdf type=\"roughconductor\"/></bsdf>", "roughconductor"),
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"conductor\"><float name=\"q\" value=\"0.1\"/></bsdf>", "conductor"),
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"thindielectric\"><float name=\"birefringence\" value=\"0.01\"/></bsdf>", "thindielectric"),
            ("<bsdf type=\"diffuse\"/>\n<bsdf type=\"thindielectric\"><float name=\"q\" value=\"0.1\"/></bsdf>", "thindielectric"),
        ] {
            let c = choose_xml(xml, SceneFacts { max_depth: 2, ..DEEP });
            assert_eq!(c.model, Model::Coherent, "{c}");
            assert!(c.reason.starts_with(plugin) && c.reason.contains("s.xml:3"), "{c}");
        }
        // A q = 0 conductor or Δn = 0 slab does not need coherence.
        let c = choose_xml(
            "<bsdf type=\"thindielectric\"><float name=\"birefringence\" value=\"0\"/></bsdf>",
            DEEP,
        );
        assert_eq!(c.model, Model::Polarimetric, "{c}");
    }

    #[test]
    fn polarimetric_needs_two_diattenuating_events_on_one_path() {
        let glass = "<bsdf type=\"dielectric\"/>";
        // A glass sphere: light inside meets the glass twice or more.
        assert_eq!(choose_xml(glass, DEEP).model, Model::Polarimetric);
        assert_eq!(
            choose_xml(
                glass,
                SceneFacts {
                    max_depth: 3,
                    ..DEEP
                }
            )
            .model,
            Model::Polarimetric
        );
        // Direct light only (one scattering vertex): one event, radiometric...
        let direct = SceneFacts {
            max_depth: 2,
            ..DEEP
        };
        assert_eq!(choose_xml(glass, direct).model, Model::Radiometric);
        // ...unless an analyser or a polarised sky adds one.
        for facts in [
            SceneFacts {
                analyser: true,
                ..direct
            },
            SceneFacts {
                polarised_emitter: true,
                ..direct
            },
        ] {
            let c = choose_xml(glass, facts);
            assert_eq!(c.model, Model::Polarimetric, "{c}");
        }
        // A polarised sky seen through an analyser, diffuse materials: two events.
        let c = choose_xml(
            "<bsdf type=\"diffuse\"/>",
            SceneFacts {
                analyser: true,
                polarised_emitter: true,
                max_depth: 5,
            },
        );
        assert_eq!(c.model, Model::Polarimetric, "{c}");
        let c = choose_xml(
            "<bsdf type=\"diffuse\"/>",
            SceneFacts {
                analyser: true,
                ..DEEP
            },
        );
        assert_eq!(c.model, Model::Radiometric, "{c}");
    }

    #[test]
    fn model_names_parse() {
        assert_eq!(Model::parse("auto"), Some(None));
        assert_eq!(Model::parse("coherent"), Some(Some(Model::Coherent)));
        assert_eq!(
            Model::parse("polarimetric"),
            Some(Some(Model::Polarimetric))
        );
        assert_eq!(Model::parse("radiometric"), Some(Some(Model::Radiometric)));
        assert_eq!(Model::parse("wave"), None);
    }
}
