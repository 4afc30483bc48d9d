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
