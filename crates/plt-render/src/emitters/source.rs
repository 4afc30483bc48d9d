//! What an emitter tells `bdpt_plt` about the light it emits, so that a beam state (plt-spec §3,
//! Eq. 25) can be attached to an emitted ray: the radiator size and solid angle of a finite
//! source, or the distance and area of a distant one. Classical integrators ignore it; plt does
//! not model coherence yet, it only reads and keeps the parameters.
//!
//! | emitters | parameters | defaults |
//! |---|---|---|
//! | `area`, `point` | `A` (m²), `Omega` (sr; `Sigma` is accepted for it) | 1e−6, 1e−6 |
//! | `spot` | — | as `point` |
//! | `directional`, `constant`, `envmap`, `sun`, `sky`, `sunsky` | `distance` (m), `source_area` (m²) | the sun's: 1.496e11, 1.52e18 |
//! | `collimated` | — | an ideal beam |

use super::param_error;
use plt_xml::{Properties, Result};

/// Mean Earth–sun distance, m (plt-spec §3 default for distant sources).
pub const SUN_DISTANCE_M: f64 = 1.496e11;
/// Cross-section of the sun, π R☉², m² (plt-spec §3 default for distant sources).
pub const SUN_AREA_M2: f64 = 1.52e18;
/// Default radiator area of finite sources (the paper's 1 mm²), m².
pub const DEFAULT_RADIATOR_AREA_M2: f64 = 1e-6;
/// Default radiator solid angle of finite sources, sr.
pub const DEFAULT_RADIATOR_SOLID_ANGLE_SR: f64 = 1e-6;

/// The source geometry that sets the coherence of emitted light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// A finite source: each emitted ray starts as a radiator of projected area `area_m2`
    /// emitting into `solid_angle_sr`; only their ratio matters (σ² = r²λ²Ω / 2πA).
    Local { area_m2: f64, solid_angle_sr: f64 },
    /// A source at (practically) infinite distance: σ²(λ) = distance² λ² / source_area, with
    /// the path length starting at `distance_m`.
    Distant {
        distance_m: f64,
        source_area_m2: f64,
    },
    /// An ideal collimated beam (no width, no divergence).
    Beam,
}

impl Source {
    /// A finite source with the default radiator.
    pub const LOCAL_DEFAULT: Source = Source::Local {
        area_m2: DEFAULT_RADIATOR_AREA_M2,
        solid_angle_sr: DEFAULT_RADIATOR_SOLID_ANGLE_SR,
    };

    /// A distant source with the sun's distance and area.
    pub const DISTANT_DEFAULT: Source = Source::Distant {
        distance_m: SUN_DISTANCE_M,
        source_area_m2: SUN_AREA_M2,
    };

    /// `A` and `Omega` (or `Sigma`) of a finite source.
    pub fn local(props: &Properties) -> Result<Source> {
        let area_m2 = positive(props, "A", DEFAULT_RADIATOR_AREA_M2)?;
        let solid_angle_sr = if props.has("Omega") || !props.has("Sigma") {
            positive(props, "Omega", DEFAULT_RADIATOR_SOLID_ANGLE_SR)?
        } else {
            positive(props, "Sigma", DEFAULT_RADIATOR_SOLID_ANGLE_SR)?
        };
        Ok(Source::Local {
            area_m2,
            solid_angle_sr,
        })
    }

    /// `distance` and `source_area` of a distant source (defaults: the sun).
    pub fn distant(props: &Properties) -> Result<Source> {
        Ok(Source::Distant {
            distance_m: positive(props, "distance", SUN_DISTANCE_M)?,
            source_area_m2: positive(props, "source_area", SUN_AREA_M2)?,
        })
    }
}

fn positive(props: &Properties, name: &str, default: f64) -> Result<f64> {
    let v = props.float(name, default)?;
    if !(v > 0.0 && v.is_finite()) {
        return Err(param_error(
            props,
            name,
            format!("{name} must be positive and finite, got {v}"),
        ));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_xml::{Location, Object, ObjectKind, Value};

    fn props(v: Vec<(&str, Value)>) -> std::sync::Arc<Object> {
        Object::build(ObjectKind::Emitter, "point", Location::synthetic("test"), v).unwrap()
    }

    #[test]
    fn sources_read_their_parameters_with_the_papers_defaults() {
        let o = props(vec![]);
        assert_eq!(Source::local(&o.props).unwrap(), Source::LOCAL_DEFAULT);
        assert_eq!(Source::distant(&o.props).unwrap(), Source::DISTANT_DEFAULT);
        let o = props(vec![
            ("A", Value::Float(2e-6)),
            ("Sigma", Value::Float(3e-6)),
        ]);
        assert_eq!(
            Source::local(&o.props).unwrap(),
            Source::Local {
                area_m2: 2e-6,
                solid_angle_sr: 3e-6
            }
        );
        assert!(o.props.unused().is_empty());
        let o = props(vec![
            ("distance", Value::Float(10.0)),
            ("source_area", Value::Float(0.5)),
        ]);
        assert_eq!(
            Source::distant(&o.props).unwrap(),
            Source::Distant {
                distance_m: 10.0,
                source_area_m2: 0.5
            }
        );
        let o = props(vec![("Omega", Value::Float(-1.0))]);
        let e = Source::local(&o.props).unwrap_err().to_string();
        assert!(e.contains("Omega") && e.contains("<test>"), "{e}");
    }
}
