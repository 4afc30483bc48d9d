//! `bdpt_plt`'s scene materials (issue 13): the model a scene needs (`model = auto`,
//! [`plt_materials::wave::model`]) and, unless that is the radiometric one, every shape's wave BSDF
//! in place of its classical one ([`Bsdf::Wave`]): subpaths are sampled with the envelopes, and the
//! integrator solves each strategy with the full wave BSDFs.
//!
//! The radiometric model keeps the classical materials, so it renders exactly `bdpt`'s image.

use crate::emitters::Source;
use crate::integrators::PltSettings;
use plt_materials::wave::model::{self, Choice, Model, SceneFacts};
use plt_materials::wave::{build_wave_bsdf, WaveSettings};
use plt_materials::{Bsdf, BuildCache};
use plt_xml::{Object, ObjectKind, Result};
use std::collections::HashMap;
use std::sync::Arc;

/// The facts besides the materials that decide the model: `maxDepth`, a polarised emitter (a `sky`
/// or `sunsky` whose `polarization` is not 0), a sensor analyser (`polarizer` on the sensor).
pub fn scene_facts(root: &Object, max_depth: i32) -> SceneFacts {
    let analyser = root
        .props
        .objects(ObjectKind::Sensor)
        .iter()
        .any(|s| s.props.has("polarizer") && s.props.bool("isPolarizer", true).unwrap_or(true));
    let polarised_emitter = root.props.objects(ObjectKind::Emitter).iter().any(|e| {
        matches!(e.plugin_type.as_str(), "sky" | "sunsky")
            && e.props.float("polarization", 1.0).unwrap_or(1.0) != 0.0
    });
    SceneFacts {
        max_depth,
        polarised_emitter,
        analyser,
    }
}

/// The envelopes' settings: σ²_min is `sigma2_min_um` (µm²) when given, else derived from the
/// scene's emitters ([`sigma2_min_from_emitters`]).
pub fn wave_settings(root: &Object, sigma2_min_um2: Option<f64>) -> WaveSettings {
    WaveSettings {
        sigma2_min_m2: match sigma2_min_um2 {
            Some(s) => s * 1e-12,
            None => sigma2_min_from_emitters(root),
        },
    }
}

/// Distance (m) and wavelength (m) of plt-spec §3's lower bound: r = 10 cm, the shortest rendered λ.
const SIGMA_MIN_R_M: f64 = 0.1;
const SIGMA_MIN_LAMBDA_M: f64 = 360e-9;

/// σ²_min (m²) from the emitters of the scene (plt-spec §3): the transverse coherence variance of the
/// least coherent of their beams at r = 10 cm and λ = 360 nm — r²λ²Ω/(2πA) for area, point and spot
/// lights, distance²λ²/source_area for distant ones (whose light arrives with its coherence); ideal
/// collimated beams bound nothing. The envelopes, which must be at least as wide as any lobe the
/// scene's light makes, use it; without emitters, the default radiator's (≈ (14 nm)²).
pub fn sigma2_min_from_emitters(root: &Object) -> f64 {
    let mut emitters: Vec<&Arc<Object>> = root.props.objects(ObjectKind::Emitter);
    for shape in root.props.objects(ObjectKind::Shape) {
        emitters.extend(shape.props.objects(ObjectKind::Emitter));
    }
    let (r2, l2) = (
        SIGMA_MIN_R_M * SIGMA_MIN_R_M,
        SIGMA_MIN_LAMBDA_M * SIGMA_MIN_LAMBDA_M,
    );
    let variance = |e: &Object| -> Option<f64> {
        match e.plugin_type.as_str() {
            "area" | "point" | "spot" => match Source::local(&e.props).ok()? {
                Source::Local {
                    area_m2,
                    solid_angle_sr,
                } => Some(r2 * l2 * solid_angle_sr / (std::f64::consts::TAU * area_m2)),
                _ => None,
            },
            "collimated" => None,
            _ => match Source::distant(&e.props).ok()? {
                Source::Distant {
                    distance_m,
                    source_area_m2,
                } => Some(distance_m * distance_m * l2 / source_area_m2),
                _ => None,
            },
        }
    };
    emitters
        .iter()
        .filter_map(|e| variance(e))
        .filter(|v| *v > 0.0 && v.is_finite())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.min(v))))
        .unwrap_or_else(|| WaveSettings::default().sigma2_min_m2)
}

/// The chosen model and the scene's materials under it: the classical `bsdfs` for the radiometric
/// model, else the wave BSDF of each shape's `<bsdf>` (one per element, shared by its shapes).
pub fn materials(
    root: &Object,
    bsdf_objects: &[Arc<Object>],
    bsdfs: Vec<Bsdf>,
    settings: &PltSettings,
    cache: &mut BuildCache,
) -> Result<(Vec<Bsdf>, Choice)> {
    let refs: Vec<&Object> = bsdf_objects.iter().map(|o| o.as_ref()).collect();
    let choice = match settings.model {
        None => {
            // The Stokes output, like the analyser, makes a single diattenuating event matter.
            let mut facts = scene_facts(root, settings.bdpt.max_depth);
            facts.analyser |= settings.stokes;
            model::choose(&refs, facts)
        }
        Some(m) => Choice {
            model: m,
            reason: "forced by the integrator's model".into(),
        },
    };
    if choice.model == Model::Radiometric {
        return Ok((bsdfs, choice));
    }
    let wave = wave_settings(root, settings.sigma2_min_um2);
    let mut built: HashMap<usize, Bsdf> = HashMap::new();
    let mut log = Vec::new();
    let mut out = Vec::with_capacity(bsdf_objects.len());
    for o in bsdf_objects {
        let key = Arc::as_ptr(o) as usize;
        let b = match built.get(&key) {
            Some(b) => b.clone(),
            None => {
                let b = Bsdf::Wave(Box::new(build_wave_bsdf(o, cache, &wave, &mut log)?));
                built.insert(key, b.clone());
                b
            }
        };
        out.push(b);
    }
    Ok((out, choice))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn sigma2(emitters: &str) -> f64 {
        let xml = format!(r#"<scene version="0.6.0">{emitters}</scene>"#);
        let tree = plt_xml::load_str(&xml, Path::new("t.xml"), &Default::default()).unwrap();
        sigma2_min_from_emitters(&tree.root)
    }

    #[test]
    fn sigma2_min_is_the_least_coherent_emitter_s_variance_at_ten_centimetres() {
        // r²λ²Ω/(2πA) at r = 0.1 m, λ = 360 nm.
        let local =
            |a: f64, omega: f64| 0.01 * 360e-9f64.powi(2) * omega / (std::f64::consts::TAU * a);
        let rel = |a: f64, b: f64| (a / b - 1.0).abs();
        // No emitter: the default radiator (A = Ω = 1e−6).
        assert!(rel(sigma2(""), local(1e-6, 1e-6)) < 1e-12);
        let area = |a: &str| {
            format!(
                r#"<shape type="sphere"><emitter type="area"><spectrum name="radiance" value="1"/><float name="A" value="{a}"/></emitter></shape>"#
            )
        };
        // A large radiator is less coherent: its σ² is the bound, also beside a point light and the sun.
        let mixed = format!(
            r#"{}{}<emitter type="point"/><emitter type="sun"/>"#,
            area("1e-2"),
            area("1e-6")
        );
        assert!(rel(sigma2(&mixed), local(1e-2, 1e-6)) < 1e-12);
        // The sun alone: distance²λ²/source_area, far more coherent than any default radiator.
        let sun = 1.496e11f64.powi(2) * 360e-9f64.powi(2) / 1.52e18;
        assert!(rel(sigma2(r#"<emitter type="sun"/>"#), sun) < 1e-12);
        assert!(sun > 1e4 * local(1e-6, 1e-6));
        // A collimated beam bounds nothing: the default remains.
        assert!(rel(sigma2(r#"<emitter type="collimated"/>"#), local(1e-6, 1e-6)) < 1e-12);
    }
}
