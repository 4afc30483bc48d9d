//! `thinlens`: a perspective camera with a thin lens (depth of field).
//!
//! Takes every parameter of [`perspective`](super::perspective) plus:
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `apertureRadius` | float | required | radius of the aperture in scene units |
//! | `focusDistance` | float | required | distance from the aperture to the plane in focus |
//!
//! ```xml
//! <sensor type="thinlens">
//!     <float name="apertureRadius" value="0.05"/>
//!     <float name="focusDistance" value="4"/>
//!     <float name="fov" value="40"/>
//! </sensor>
//! ```

use super::{perspective::common, Camera, Lens};
use glam::Vec2;
use plt_xml::{Error, Object, Result};

pub fn build(obj: &Object, resolution: Vec2) -> Result<Camera> {
    let p = &obj.props;
    let aperture_radius = p.float_required("apertureRadius")?;
    let focus_distance = p.float_required("focusDistance")?;
    if !(aperture_radius >= 0.0 && focus_distance > 0.0) {
        return Err(Error::at(
            &obj.location,
            format!(
                "thinlens needs apertureRadius ≥ 0 and focusDistance > 0, got {aperture_radius} and {focus_distance}"
            ),
        ));
    }
    common(
        obj,
        resolution,
        Lens::ThinLens {
            aperture_radius: aperture_radius as f32,
            focus_distance: focus_distance as f32,
        },
    )
}
