//! `box`: the box filter, 1 within `radius` pixels of the pixel centre.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `radius` | float | 0.5 | half width in pixels (0.5: each sample lands in exactly one pixel) |
//!
//! ```xml
//! <rfilter type="box"/>
//! ```

use plt_xml::{Error, Properties, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoxFilter {
    pub radius: f32,
}

impl BoxFilter {
    pub fn from_props(p: &Properties) -> Result<Self> {
        let radius = p.float("radius", 0.5)? as f32;
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(Error::at(
                &p.location,
                format!("box: radius must be positive, got {radius}"),
            ));
        }
        Ok(BoxFilter { radius })
    }
}
