//! The integrators' settings as read from `<integrator>`: load-time code only (the scene checker
//! and builder use it; the render-time integrators are in [`super::path`] and [`super::bdpt`]).
//!
//! `maxDepth` counts path segments as Mitsuba 0.6 does: the camera ray is segment 1, so 1 shows the
//! directly visible emitters, 2 adds direct illumination; −1 is unlimited.

use plt_xml::{Error, Object, Result};

/// Reads and checks `maxDepth` (−1 or positive) and `rrDepth` (positive).
fn depths(obj: &Object) -> Result<(i32, i32)> {
    let p = &obj.props;
    let max_depth = p.int("maxDepth", -1)?;
    let rr_depth = p.int("rrDepth", 5)?;
    if max_depth < -1 || max_depth == 0 || max_depth > i32::MAX as i64 {
        return Err(Error::at(
            &obj.location,
            format!("maxDepth must be −1 (unlimited) or positive, got {max_depth}"),
        ));
    }
    if !(1..=i32::MAX as i64).contains(&rr_depth) {
        return Err(Error::at(
            &obj.location,
            format!("rrDepth must be positive, got {rr_depth}"),
        ));
    }
    Ok((max_depth as i32, rr_depth as i32))
}

/// The settings of the `path` integrator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathSettings {
    /// Longest path in segments; negative = unlimited.
    pub max_depth: i32,
    pub rr_depth: i32,
    pub strict_normals: bool,
    pub hide_emitters: bool,
}

impl Default for PathSettings {
    fn default() -> Self {
        PathSettings {
            max_depth: -1,
            rr_depth: 5,
            strict_normals: false,
            hide_emitters: false,
        }
    }
}

impl PathSettings {
    pub fn from_object(obj: &Object) -> Result<Self> {
        let (max_depth, rr_depth) = depths(obj)?;
        let p = &obj.props;
        Ok(PathSettings {
            max_depth,
            rr_depth,
            strict_normals: p.bool("strictNormals", false)?,
            hide_emitters: p.bool("hideEmitters", false)?,
        })
    }

    /// Mitsuba 0.6's `direct`: emission + direct illumination = `path` with `maxDepth` 2. Its sample
    /// counts (`emitterSamples`, `bsdfSamples`, `shadingSamples`) change only the noise and are
    /// accepted and ignored.
    pub fn direct_from_object(obj: &Object) -> Result<Self> {
        let p = &obj.props;
        for ignored in ["emitterSamples", "bsdfSamples", "shadingSamples"] {
            let _ = p.get(ignored);
        }
        Ok(PathSettings {
            max_depth: 2,
            rr_depth: 5,
            strict_normals: p.bool("strictNormals", false)?,
            hide_emitters: p.bool("hideEmitters", false)?,
        })
    }
}

/// The settings of the `bdpt` integrator (Mitsuba 0.6's parameters).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BdptSettings {
    /// Longest path in segments; negative = unlimited.
    pub max_depth: i32,
    pub rr_depth: i32,
    /// Connect light subpaths to the camera (t = 1) and splat them to the film.
    pub light_image: bool,
    /// Sample emitters (s = 1) and the sensor (t = 1) directly, rather than connecting to the
    /// subpaths' own endpoints.
    pub sample_direct: bool,
    /// Debug layers: one weighted and one unweighted image per strategy (s, t) with
    /// s + t − 1 ≤ this many segments (0 = none). plt's extension (`--strategies`).
    pub strategy_layers: i32,
}

impl Default for BdptSettings {
    fn default() -> Self {
        BdptSettings {
            max_depth: -1,
            rr_depth: 5,
            light_image: true,
            sample_direct: true,
            strategy_layers: 0,
        }
    }
}

impl BdptSettings {
    pub fn from_object(obj: &Object) -> Result<Self> {
        let (max_depth, rr_depth) = depths(obj)?;
        let p = &obj.props;
        Ok(BdptSettings {
            max_depth,
            rr_depth,
            light_image: p.bool("lightImage", true)?,
            sample_direct: p.bool("sampleDirect", true)?,
            strategy_layers: 0,
        })
    }
}

/// The settings of `bdpt_plt` (alias `plt`, the paper's renderer's name): `bdpt`'s, plus the
/// coherence-aware solve's (issue 13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PltSettings {
    pub bdpt: BdptSettings,
    /// The beams' initial longitudinal coherence σzz (m).
    pub sigma_zz_m: f64,
    /// σ²_min (µm²) of the envelopes; `None`: derived from the emitters ([`crate::scene_wave::sigma2_min_from_emitters`]).
    pub sigma2_min_um2: Option<f64>,
    /// Wavelengths per path the scene asks for (`spectralSamples`).
    pub spectral_samples: i64,
    /// Metres per scene unit.
    pub scene_unit_m: f64,
    /// `model`: `None` is `auto`.
    pub model: Option<plt_materials::wave::model::Model>,
    /// Write the image-frame Stokes layers `S0`…`S3` (`plt render --stokes`).
    pub stokes: bool,
}

impl PltSettings {
    pub fn from_object(obj: &Object) -> Result<Self> {
        let p = &obj.props;
        let positive = |name: &str, default: f64| -> Result<f64> {
            let v = p.float(name, default)?;
            if v > 0.0 && v.is_finite() {
                Ok(v)
            } else {
                let loc = p.get(name).map(|q| q.location.clone());
                Err(Error::at(
                    loc.as_ref().unwrap_or(&obj.location),
                    format!("{}: {name} must be positive, got {v}", obj.plugin_type),
                ))
            }
        };
        let model_name = p.string("model", "auto")?;
        let model = plt_materials::wave::model::Model::parse(&model_name).ok_or_else(|| {
            let loc = p.get("model").map(|q| q.location.clone());
            Error::at(
                loc.as_ref().unwrap_or(&obj.location),
                format!(
                    "{}: unknown model \"{model_name}\"; expected auto, radiometric, polarimetric or coherent",
                    obj.plugin_type
                ),
            )
        })?;
        let spectral_samples = p.int("spectralSamples", 16)?;
        if spectral_samples < 1 {
            return Err(Error::at(
                &obj.location,
                format!("{}: spectralSamples must be positive", obj.plugin_type),
            ));
        }
        Ok(PltSettings {
            bdpt: BdptSettings::from_object(obj)?,
            sigma_zz_m: positive("sigma_zz", 1e-3)?,
            sigma2_min_um2: match p.get("sigma2_min_um") {
                Some(_) => Some(positive("sigma2_min_um", 1.0)?),
                None => None,
            },
            spectral_samples,
            scene_unit_m: positive("sceneUnit", 1.0)?,
            model,
            stokes: false,
        })
    }
}
