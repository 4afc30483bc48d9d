//! The tabulated reconstruction filter the film's splats use (Mitsuba 0.6 tabulates its filters
//! too, `ReconstructionFilter::evalDiscretized`).
//!
//! Mitsuba 0.6 stores 32 values over the radius and takes the nearest lower one: a staircase that
//! differs from the filter by up to 1/32 of its peak. Here the table has [`TABLE_RESOLUTION`]
//! nodes per pixel and is interpolated linearly, so it is as fast and within
//! `h²/8 · max|h''|` of the exact profile (node spacing 1/256 px: below 1e-5 of the peak for the
//! default gaussian, mitchell, catmullrom and lanczos; see the tests): the images differ from the
//! exact filter's by far less than one sample's noise. Integer offsets are nodes, so mitchell's and
//! catmullrom's knot at 1 px is reproduced exactly. `box` and `tent` keep their closed forms,
//! which are exact and cheaper than a lookup.

use super::RFilter;

/// Table nodes per pixel of offset (a power of two: `|x| · resolution` is exact).
pub const TABLE_RESOLUTION: f32 = 256.0;

/// The most nodes a table holds; wide filters (a gaussian of σ > 4 px) get a coarser spacing,
/// whose error relative to their smoother profile is the same.
const MAX_NODES: f32 = 8192.0;

/// The 1D profile of a filter, as the film evaluates it: the radius and the weight at an offset.
pub trait FilterProfile {
    /// The radius in pixels beyond which the weight is zero.
    fn radius(&self) -> f32;
    /// The weight at offset `x` pixels from a pixel centre.
    fn eval_1d(&self, x: f32) -> f32;
}

impl FilterProfile for RFilter {
    #[inline]
    fn radius(&self) -> f32 {
        RFilter::radius(self)
    }
    #[inline]
    fn eval_1d(&self, x: f32) -> f32 {
        RFilter::eval_1d(self, x)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Kind {
    Box,
    Tent,
    /// Linearly interpolated nodes at `k / scale`, k = 0, 1, …
    Table {
        scale: f32,
        values: Vec<f32>,
    },
}

/// A reconstruction filter prepared for splatting: built once per render from an [`RFilter`].
#[derive(Clone, Debug, PartialEq)]
pub struct FilterTable {
    radius: f32,
    kind: Kind,
}

impl FilterTable {
    pub fn new(filter: &RFilter) -> Self {
        let radius = filter.radius();
        let kind = match filter {
            RFilter::Box(_) => Kind::Box,
            RFilter::Tent(_) => Kind::Tent,
            _ => {
                let mut scale = TABLE_RESOLUTION;
                while radius * scale > MAX_NODES {
                    scale *= 0.5;
                }
                // nodes up to the first at or past the radius, plus one so that the lookup of any
                // |x| < radius reads two nodes; nodes at or past the radius are 0 (every tabulated
                // filter is continuous and 0 at its radius)
                let n = (radius * scale).ceil() as usize + 2;
                let values = (0..n).map(|k| filter.eval_1d(k as f32 / scale)).collect();
                Kind::Table { scale, values }
            }
        };
        FilterTable { radius, kind }
    }
}

impl FilterProfile for FilterTable {
    #[inline]
    fn radius(&self) -> f32 {
        self.radius
    }

    #[inline]
    fn eval_1d(&self, x: f32) -> f32 {
        let a = x.abs();
        if a >= self.radius {
            return 0.0;
        }
        match &self.kind {
            Kind::Box => 1.0,
            Kind::Tent => 1.0 - a,
            Kind::Table { scale, values } => {
                let t = a * scale;
                let k = t as usize;
                let f = t - k as f32;
                match (values.get(k), values.get(k + 1)) {
                    (Some(&v0), Some(&v1)) => v0 + f * (v1 - v0),
                    _ => 0.0,
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rfilters::RFILTERS;
    use plt_xml::{Location, Properties};

    fn filters() -> Vec<(String, RFilter)> {
        let mut all: Vec<(String, RFilter)> = RFILTERS
            .iter()
            .map(|(name, build)| {
                let props = Properties::new(*name, Location::synthetic("test"));
                (name.to_string(), build(&props).unwrap())
            })
            .collect();
        all.push((
            "gaussian σ=0.3".into(),
            RFilter::Gaussian(crate::rfilters::Gaussian::new(0.3)),
        ));
        all.push((
            "gaussian σ=6".into(),
            RFilter::Gaussian(crate::rfilters::Gaussian::new(6.0)),
        ));
        all.push((
            "lanczos 16".into(),
            RFilter::Lanczos(crate::rfilters::Lanczos { lobes: 16.0 }),
        ));
        all.push((
            "box 1.3".into(),
            RFilter::Box(crate::rfilters::BoxFilter { radius: 1.3 }),
        ));
        all
    }

    /// Box and tent are their closed forms bit for bit; the tabulated filters are within the
    /// linear interpolation's bound h²/8 · max|h''| of the exact profile. With h = 1/256 px that is
    /// 1.9e-6 · max|h''|: max|h''| is 1/σ² = 4 for the default gaussian (11 for σ = 0.3: the table
    /// test's 2.1e-5), 4 for mitchell (at 0), 6 for catmullrom and ≈ 3.7 for lanczos, all with a
    /// peak of about 1; the bound asserted, 2.5e-5 of the peak, covers them with float rounding.
    /// Offsets at or beyond the radius weigh 0 exactly.
    #[test]
    fn table_is_within_the_interpolation_bound() {
        for (name, f) in filters() {
            let t = FilterTable::new(&f);
            let r = f.radius();
            assert_eq!(FilterProfile::radius(&t), r, "{name}");
            let peak = f.eval_1d(0.0);
            let mut worst = 0.0f32;
            let n = 200_000;
            for i in 0..=n {
                let x = -1.05 * r + 2.1 * r * i as f32 / n as f32;
                let (exact, tab) = (f.eval_1d(x), t.eval_1d(x));
                if matches!(f, RFilter::Box(_) | RFilter::Tent(_)) {
                    assert_eq!(exact.to_bits(), tab.to_bits(), "{name} at {x}");
                }
                if x.abs() >= r {
                    assert_eq!(tab, 0.0, "{name} at {x}");
                }
                worst = worst.max((exact - tab).abs());
            }
            assert!(worst <= 2.5e-5 * peak, "{name}: {worst} (peak {peak})");
            // nodes are exact, integer offsets are nodes
            for x in [0.0f32, 1.0, -1.0] {
                assert_eq!(t.eval_1d(x), f.eval_1d(x), "{name} at node {x}");
            }
        }
    }
}
