//! `perspective`: the pinhole camera.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `toWorld` | transform | identity | camera-to-world (camera looks down +z, +y up, +x = image left) |
//! | `fov` | float | — | field of view in degrees along `fovAxis` |
//! | `fovAxis` | string | `x` | `x`, `y`, `diagonal`, `smaller` or `larger` |
//! | `focalLength` | string | `50mm` | 35 mm-equivalent focal length, used when `fov` is absent (diagonal) |
//! | `nearClip` | float | 0.01 | near clip distance |
//! | `farClip` | float | 10000 | far clip distance |
//! | `focusDistance` | float | — | accepted and ignored (a pinhole is in focus everywhere) |
//! | `shutterOpen`, `shutterOpenTime` | float | — | accepted and ignored (no motion blur) |
//!
//! ```xml
//! <sensor type="perspective">
//!     <float name="fov" value="39.3"/>
//!     <string name="fovAxis" value="smaller"/>
//!     <transform name="toWorld"><lookAt origin="278, 273, -800" target="278, 273, -799" up="0, 1, 0"/></transform>
//!     <sampler type="ldsampler"><integer name="sampleCount" value="64"/></sampler>
//!     <film type="hdrfilm"><integer name="width" value="512"/><integer name="height" value="512"/></film>
//! </sensor>
//! ```

use super::{Camera, Lens};
use glam::Vec2;
use plt_xml::{Error, Object, Result};

pub fn build(obj: &Object, resolution: Vec2) -> Result<Camera> {
    let _ = obj.props.get("focusDistance");
    common(obj, resolution, Lens::Pinhole)
}

/// The horizontal field of view (degrees) of Mitsuba 0.6's `fov`/`fovAxis` or `focalLength`.
pub fn horizontal_fov_deg(obj: &Object, aspect: f64) -> Result<f64> {
    let p = &obj.props;
    if p.has("fov") && p.has("focalLength") {
        return Err(Error::at(
            &obj.location,
            "specify either a field of view (\"fov\") or a focal length (\"focalLength\"), not both",
        ));
    }
    let (fov, axis) = if let Some(fov) = p.float_opt("fov")? {
        (fov, p.string("fovAxis", "x")?.to_ascii_lowercase())
    } else {
        let f = p.string("focalLength", "50mm")?;
        let mm = f
            .trim()
            .trim_end_matches("mm")
            .trim()
            .parse::<f64>()
            .map_err(|_| {
                Error::at(
                    &obj.location,
                    format!("focalLength \"{f}\": expected a length such as \"50mm\""),
                )
            })?;
        let _ = p.get("fovAxis");
        (
            2.0 * ((36.0f64 * 36.0 + 24.0 * 24.0).sqrt() / (2.0 * mm))
                .atan()
                .to_degrees(),
            "diagonal".to_string(),
        )
    };
    if !(fov > 0.0 && fov < 180.0) {
        return Err(Error::at(
            &obj.location,
            format!("fov must be in (0, 180) degrees, got {fov}"),
        ));
    }
    let from_y = |fov: f64| {
        2.0 * ((fov.to_radians() * 0.5).tan() * aspect)
            .atan()
            .to_degrees()
    };
    let xfov = match axis.as_str() {
        "x" => fov,
        "y" => from_y(fov),
        "diagonal" => {
            let diagonal = 2.0 * (fov.to_radians() * 0.5).tan();
            let width = diagonal / (1.0 + 1.0 / (aspect * aspect)).sqrt();
            2.0 * (width * 0.5).atan().to_degrees()
        }
        "smaller" if aspect > 1.0 => from_y(fov),
        "smaller" => fov,
        "larger" if aspect > 1.0 => fov,
        "larger" => from_y(fov),
        other => {
            return Err(Error::at(
                &obj.location,
                format!("fovAxis \"{other}\": expected x, y, diagonal, smaller or larger"),
            ))
        }
    };
    Ok(xfov)
}

/// Reads the parameters shared by `perspective` and `thinlens`.
pub(super) fn common(obj: &Object, resolution: Vec2, lens: Lens) -> Result<Camera> {
    let p = &obj.props;
    let aspect = resolution.x as f64 / resolution.y as f64;
    let xfov = horizontal_fov_deg(obj, aspect)?;
    let near_clip = p.float("nearClip", 1e-2)?;
    let far_clip = p.float("farClip", 1e4)?;
    if !(near_clip > 0.0 && far_clip > near_clip) {
        return Err(Error::at(
            &obj.location,
            format!(
                "need 0 < nearClip < farClip, got nearClip = {near_clip}, farClip = {far_clip}"
            ),
        ));
    }
    for ignored in ["shutterOpen", "shutterOpenTime"] {
        let _ = p.get(ignored);
    }
    let to_world = p.transform("toWorld")?.as_mat4();
    let world_to_camera = to_world.inverse();
    if !to_world.is_finite() || !world_to_camera.is_finite() || to_world.determinant() == 0.0 {
        return Err(Error::at(
            &obj.location,
            "toWorld of the sensor is not invertible",
        ));
    }
    Ok(Camera {
        to_world,
        world_to_camera,
        resolution,
        tan_half_fov_x: (xfov.to_radians() * 0.5).tan() as f32,
        aspect: aspect as f32,
        near_clip: near_clip as f32,
        far_clip: far_clip as f32,
        lens,
        analyser: super::Analyser::from_object(obj)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_xml::{Location, ObjectKind, Properties, Property, Value};

    fn sensor(fov: f64, axis: &str) -> Object {
        let loc = Location::synthetic("test");
        let mut props = Properties::new("perspective", loc.clone());
        props
            .insert(Property::new("fov", Value::Float(fov), loc.clone()))
            .unwrap();
        props
            .insert(Property::new(
                "fovAxis",
                Value::String(axis.into()),
                loc.clone(),
            ))
            .unwrap();
        Object {
            kind: ObjectKind::Sensor,
            plugin_type: "perspective".into(),
            id: None,
            props,
            location: loc,
        }
    }

    /// Mitsuba 0.6's fovAxis rules on a 2:1 film: `y` and `smaller` give tan(x/2) = 2 tan(fov/2);
    /// `x` and `larger` keep the value; `diagonal` gives tan(x/2) = tan(fov/2) / √(1 + 1/4).
    #[test]
    fn fov_axis_conversions() {
        let t = |deg: f64| (deg.to_radians() * 0.5).tan();
        let x = |axis: &str| horizontal_fov_deg(&sensor(40.0, axis), 2.0).unwrap();
        assert!((x("x") - 40.0).abs() < 1e-9);
        assert!((x("larger") - 40.0).abs() < 1e-9);
        assert!((t(x("y")) - 2.0 * t(40.0)).abs() < 1e-9);
        assert!((t(x("smaller")) - 2.0 * t(40.0)).abs() < 1e-9);
        assert!((t(x("diagonal")) - t(40.0) / 1.25f64.sqrt()).abs() < 1e-9);
        // On a 1:2 (portrait) film `smaller` is x.
        let portrait = horizontal_fov_deg(&sensor(40.0, "smaller"), 0.5).unwrap();
        assert!((portrait - 40.0).abs() < 1e-9);
        let err = horizontal_fov_deg(&sensor(40.0, "z"), 1.0).unwrap_err();
        assert!(err.to_string().contains("fovAxis"), "{err}");
        assert!(horizontal_fov_deg(&sensor(190.0, "x"), 1.0).is_err());
    }
}
