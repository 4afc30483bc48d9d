//! `bdpt_plt`'s scene materials (issue 13): the model a scene needs (`model = auto`,
//! [`plt_materials::wave::model`]) and, unless that is the radiometric one, every shape's wave BSDF
//! in place of its classical one ([`Bsdf::Wave`]): subpaths are sampled with the envelopes, and the
//! integrator solves each strategy with the full wave BSDFs.
//!
//! The radiometric model keeps the classical materials, so it renders exactly `bdpt`'s image. The
//! polarimetric model is rendered with the coherent light state for now (a richer model gives the same
//! image, at its cost).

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

/// The envelopes' settings.
pub fn wave_settings(settings: &PltSettings) -> WaveSettings {
    match settings.sigma2_min_um2 {
        Some(s) => WaveSettings {
            sigma2_min_m2: s * 1e-12,
        },
        None => WaveSettings::default(),
    }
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
    let wave = wave_settings(settings);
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
