//! `gaussian`: a truncated gaussian, `max(0, exp(−x²/2σ²) − exp(−r²/2σ²))` with r = 4σ
//! (Mitsuba 0.6's default film filter).
//!
//! | parameter | type | default | meaning |
//! |---|---|---|---|
//! | `stddev` | float | 0.5 | standard deviation σ in pixels; the radius is 4σ |
//!
//! ```xml
//! <rfilter type="gaussian"><float name="stddev" value="0.5"/></rfilter>
//! ```

use plt_xml::{Error, Properties, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gaussian {
    pub stddev: f32,
    alpha: f32,
    offset: f32,
}

impl Gaussian {
    pub fn new(stddev: f32) -> Self {
        let alpha = -1.0 / (2.0 * stddev * stddev);
        let r = 4.0 * stddev;
        Gaussian {
            stddev,
            alpha,
            offset: (alpha * r * r).exp(),
        }
    }

    pub fn from_props(p: &Properties) -> Result<Self> {
        let stddev = p.float("stddev", 0.5)? as f32;
        if !(stddev > 0.0 && stddev.is_finite()) {
            return Err(Error::at(
                &p.location,
                format!("gaussian: stddev must be positive, got {stddev}"),
            ));
        }
        Ok(Gaussian::new(stddev))
    }

    pub fn radius(&self) -> f32 {
        4.0 * self.stddev
    }

    #[inline]
    pub fn eval(&self, x: f32) -> f32 {
        ((self.alpha * x * x).exp() - self.offset).max(0.0)
    }
}
