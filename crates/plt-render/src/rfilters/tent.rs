//! `tent`: the tent (triangle) filter of radius 1 pixel, `max(0, 1 − |x|)`.
//!
//! No parameters (Mitsuba 0.6 fixes the radius at 1).
//!
//! ```xml
//! <rfilter type="tent"/>
//! ```

use plt_xml::{Properties, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tent;

impl Tent {
    pub fn from_props(_p: &Properties) -> Result<Self> {
        Ok(Tent)
    }

    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        (1.0 - x.abs()).max(0.0)
    }
}
