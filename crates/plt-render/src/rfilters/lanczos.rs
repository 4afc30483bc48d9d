//! `lanczos`: the Lanczos-windowed sinc, `sinc(x) · sinc(x / lobes)` on |x| ≤ lobes.
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `lobes` | integer | 3 | number of lobes; also the radius in pixels |
//!
//! ```xml
//! <rfilter type="lanczos"><integer name="lobes" value="3"/></rfilter>
//! ```

use plt_xml::{Error, Properties, Result};
use std::f32::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanczos {
    pub lobes: f32,
}

impl Lanczos {
    pub fn from_props(p: &Properties) -> Result<Self> {
        let lobes = p.int("lobes", 3)?;
        if !(1..=16).contains(&lobes) {
            return Err(Error::at(
                &p.location,
                format!("lanczos: lobes must be in 1..=16, got {lobes}"),
            ));
        }
        Ok(Lanczos {
            lobes: lobes as f32,
        })
    }

    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        let x = x.abs();
        if x < 1e-5 {
            return 1.0;
        }
        if x > self.lobes {
            return 0.0;
        }
        let x1 = PI * x;
        let x2 = x1 / self.lobes;
        (x1.sin() * x2.sin()) / (x1 * x2)
    }
}
