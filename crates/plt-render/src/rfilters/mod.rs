//! Reconstruction filters (`<rfilter>`), with Mitsuba 0.6's radii and definitions.
//!
//! Filters are separable: the weight of a sample at offset (dx, dy) pixels from a pixel centre is
//! `eval(dx) · eval(dy)`. The film splats every sample into all pixels within the radius and divides
//! by the sum of weights at the end (Mitsuba 0.6's weighted splatting), so a filter's overall scale
//! does not matter and negative lobes (mitchell, catmullrom, lanczos) are handled exactly.
//!
//! | type | radius (pixels) | definition |
//! |---|---|---|
//! | `box` | `radius`, default 0.5 | 1 inside the radius |
//! | `tent` | 1 | 1 − \|x\| |
//! | `gaussian` | 4 `stddev` (default σ = 0.5, so 2) | exp(−x²/2σ²) − exp(−r²/2σ²), clamped at 0 |
//! | `mitchell` | 2 | Mitchell–Netravali cubic, `B` = `C` = 1/3 by default |
//! | `catmullrom` | 2 | the same cubic with B = 0, C = 1/2 |
//! | `lanczos` | `lobes`, default 3 | sinc(x) · sinc(x / lobes) |
//!
//! ```xml
//! <film type="hdrfilm">
//!     <rfilter type="gaussian"><float name="stddev" value="0.5"/></rfilter>
//! </film>
//! ```

mod r#box;
mod catmullrom;
mod gaussian;
mod lanczos;
mod mitchell;
mod table;
mod tent;

pub use catmullrom::catmullrom;
pub use gaussian::Gaussian;
pub use lanczos::Lanczos;
pub use mitchell::Mitchell;
pub use r#box::BoxFilter;
pub use table::{FilterProfile, FilterTable, TABLE_RESOLUTION};
pub use tent::Tent;

use plt_xml::{Object, Properties, Result};

/// A reconstruction filter (closed set; `match` dispatch on the hot path).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RFilter {
    Box(BoxFilter),
    Tent(Tent),
    Gaussian(Gaussian),
    /// Mitchell–Netravali; also `catmullrom` (B = 0, C = 1/2).
    Mitchell(Mitchell),
    Lanczos(Lanczos),
}

impl Default for RFilter {
    /// Mitsuba 0.6's default film filter is the gaussian with σ = 0.5.
    fn default() -> Self {
        RFilter::Gaussian(Gaussian::new(0.5))
    }
}

type Constructor = fn(&Properties) -> Result<RFilter>;

/// The plugin table: XML `type` → constructor.
pub const RFILTERS: &[(&str, Constructor)] = &[
    ("box", |p| Ok(RFilter::Box(BoxFilter::from_props(p)?))),
    ("tent", |p| Ok(RFilter::Tent(Tent::from_props(p)?))),
    ("gaussian", |p| {
        Ok(RFilter::Gaussian(Gaussian::from_props(p)?))
    }),
    ("mitchell", |p| {
        Ok(RFilter::Mitchell(Mitchell::from_props(p)?))
    }),
    ("catmullrom", |p| Ok(RFilter::Mitchell(catmullrom(p)?))),
    ("lanczos", |p| Ok(RFilter::Lanczos(Lanczos::from_props(p)?))),
];

impl RFilter {
    /// Builds a filter from an `<rfilter>` object.
    pub fn from_object(obj: &Object) -> Result<Self> {
        plt_xml::plugins::constructor(RFILTERS, obj)?(&obj.props)
    }

    /// The radius in pixels beyond which the filter is zero.
    pub fn radius(&self) -> f32 {
        match self {
            RFilter::Box(f) => f.radius,
            RFilter::Tent(_) => 1.0,
            RFilter::Gaussian(f) => f.radius(),
            RFilter::Mitchell(_) => 2.0,
            RFilter::Lanczos(f) => f.lobes,
        }
    }

    /// The 1D filter profile at offset `x` pixels.
    #[inline]
    pub fn eval_1d(&self, x: f32) -> f32 {
        if x.abs() >= self.radius() {
            return 0.0;
        }
        match self {
            RFilter::Box(_) => 1.0,
            RFilter::Tent(f) => f.eval(x),
            RFilter::Gaussian(f) => f.eval(x),
            RFilter::Mitchell(f) => f.eval(x),
            RFilter::Lanczos(f) => f.eval(x),
        }
    }

    /// The separable 2D weight at offset (dx, dy) pixels.
    /// ∫∫ h(x, y) dx dy of the (separable) filter over the plane, in pixels² (midpoint rule on
    /// 4096 intervals per axis: exact to 1e-6 for these smooth or piecewise-polynomial profiles).
    pub fn integral(&self) -> f32 {
        let r = self.radius() as f64;
        let n = 4096;
        let h = 2.0 * r / n as f64;
        let one: f64 = (0..n)
            .map(|i| self.eval_1d((-r + (i as f64 + 0.5) * h) as f32) as f64 * h)
            .sum();
        (one * one) as f32
    }

    #[inline]
    pub fn eval(&self, dx: f32, dy: f32) -> f32 {
        self.eval_1d(dx) * self.eval_1d(dy)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use plt_xml::Location;

    fn build(name: &str) -> RFilter {
        let props = Properties::new(name, Location::synthetic("test"));
        RFILTERS.iter().find(|(n, _)| *n == name).unwrap().1(&props).unwrap()
    }

    #[test]
    fn radii_match_mitsuba() {
        let expect = [
            ("box", 0.5),
            ("tent", 1.0),
            ("gaussian", 2.0),
            ("mitchell", 2.0),
            ("catmullrom", 2.0),
            ("lanczos", 3.0),
        ];
        for (name, r) in expect {
            let f = build(name);
            assert_eq!(f.radius(), r, "{name}");
            assert_eq!(f.eval_1d(r + 1e-3), 0.0, "{name} beyond its radius");
        }
    }

    /// Integrated over the real line (midpoint rule, 4000 steps), each filter has a finite positive
    /// integral, is peaked at 0 and symmetric; the cubics and lanczos are normalised so that their
    /// integral is ≈ 1 (Mitchell–Netravali's cubic integrates to exactly 1; lanczos to ≈ 1 within 1 %).
    #[test]
    fn profiles_are_symmetric_and_normalised() {
        for (name, _) in RFILTERS {
            let f = build(name);
            let r = f.radius();
            let n = 4000;
            let h = 2.0 * r / n as f32;
            let integral: f32 = (0..n)
                .map(|i| f.eval_1d(-r + (i as f32 + 0.5) * h) * h)
                .sum();
            assert!(integral > 0.0, "{name}");
            for x in [0.1f32, 0.3, 0.45, 0.9, 1.7] {
                assert_eq!(f.eval_1d(x), f.eval_1d(-x), "{name} symmetric at {x}");
                assert!(f.eval_1d(x) <= f.eval_1d(0.0), "{name} peaked at 0");
            }
            if matches!(*name, "mitchell" | "catmullrom") {
                assert!((integral - 1.0).abs() < 1e-3, "{name}: {integral}");
            }
            if *name == "lanczos" {
                assert!((integral - 1.0).abs() < 1e-2, "{name}: {integral}");
            }
        }
    }

    #[test]
    fn unknown_type_is_an_error() {
        let obj = Object {
            kind: plt_xml::ObjectKind::RFilter,
            plugin_type: "blackman".into(),
            id: None,
            props: Properties::new("blackman", Location::synthetic("test")),
            location: Location::synthetic("test"),
        };
        let err = RFilter::from_object(&obj).unwrap_err().to_string();
        assert!(
            err.contains("blackman") && err.contains("gaussian"),
            "{err}"
        );
    }
}
