//! `mitchell`: the Mitchell–Netravali cubic of radius 2 pixels.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `B` | float | 1/3 | blur parameter |
//! | `C` | float | 1/3 | ringing parameter |
//!
//! ```xml
//! <rfilter type="mitchell"><float name="B" value="0.333"/><float name="C" value="0.333"/></rfilter>
//! ```

use plt_xml::{Properties, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mitchell {
    pub b: f32,
    pub c: f32,
}

impl Mitchell {
    pub fn from_props(p: &Properties) -> Result<Self> {
        Ok(Mitchell {
            b: p.float("B", 1.0 / 3.0)? as f32,
            c: p.float("C", 1.0 / 3.0)? as f32,
        })
    }

    /// The cubic on |x| ≤ 2 (the profile is scaled from [−1, 1] in Mitchell & Netravali 1988; this is
    /// the usual radius-2 form, which integrates to 1).
    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        let (b, c) = (self.b, self.c);
        let x = x.abs();
        let x2 = x * x;
        let x3 = x2 * x;
        let v = if x < 1.0 {
            (12.0 - 9.0 * b - 6.0 * c) * x3 + (-18.0 + 12.0 * b + 6.0 * c) * x2 + (6.0 - 2.0 * b)
        } else if x < 2.0 {
            (-b - 6.0 * c) * x3
                + (6.0 * b + 30.0 * c) * x2
                + (-12.0 * b - 48.0 * c) * x
                + (8.0 * b + 24.0 * c)
        } else {
            0.0
        };
        v * (1.0 / 6.0)
    }
}
