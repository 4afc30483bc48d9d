//! Adaptive cubature of a vector-valued function over a rectangle: the Genz–Malik degree-7 rule
//! with its embedded degree-5 rule as error estimate (17 points in 2-D), global subdivision of the
//! region with the largest error along the axis with the largest fourth difference (the scheme of
//! Genz & Malik 1980 and of `hcubature`), plus **sample guidance**.
//!
//! A lobe much narrower than a region can fall between all 17 nodes: the rule then reports a
//! near-zero integral with a near-zero error and adaptivity never looks there. Guidance points
//! (where a sampler's draws actually landed, each with the integrand's value there) close that
//! hole: a region whose points show more than its estimate accounts for — more points than the
//! estimate predicts, or a point where the integrand far exceeds the region's mean — is split
//! into four until the estimate accounts for them or the region reaches a minimum size. The
//! points only steer refinement; the value is always the cubature of `f`, so guidance cannot
//! make a wrong integrand look right.

/// An axis-aligned rectangle `[lo, hi]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    pub lo: [f64; 2],
    pub hi: [f64; 2],
}

impl Rect {
    pub fn area(&self) -> f64 {
        (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1])
    }

    fn halves(&self, axis: usize) -> (Rect, Rect) {
        let mid = 0.5 * (self.lo[axis] + self.hi[axis]);
        let (mut a, mut b) = (*self, *self);
        a.hi[axis] = mid;
        b.lo[axis] = mid;
        (a, b)
    }
}

/// An integral and its estimated absolute error, per component.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate<const M: usize> {
    pub value: [f64; M],
    pub error: [f64; M],
}

impl<const M: usize> Estimate<M> {
    pub const ZERO: Self = Estimate {
        value: [0.0; M],
        error: [0.0; M],
    };

    fn add(&mut self, o: &Self) {
        for m in 0..M {
            self.value[m] += o.value[m];
            self.error[m] += o.error[m];
        }
    }
}

// Genz–Malik node offsets (in units of the half-widths) and weights for two dimensions.
const L2: f64 = 0.358_568_582_800_318_1; // √(9/70)
const L3: f64 = 0.948_683_298_050_513_8; // √(9/10); λ4 = λ3
const L5: f64 = 0.688_247_201_611_685_3; // √(9/19)
const W7: [f64; 5] = [
    -3816.0 / 19683.0,
    980.0 / 6561.0,
    1020.0 / 19683.0,
    200.0 / 19683.0,
    6859.0 / 19683.0 / 4.0,
];
const W5: [f64; 4] = [-971.0 / 729.0, 245.0 / 486.0, 65.0 / 1458.0, 25.0 / 729.0];

/// One application of the Genz–Malik rule: the estimate, and the axis to split (largest fourth
/// difference, weighted per component by `scale`).
pub fn genz_malik<const M: usize>(
    f: &impl Fn([f64; 2]) -> [f64; M],
    r: &Rect,
    scale: &[f64; M],
) -> (Estimate<M>, usize) {
    let c = [0.5 * (r.lo[0] + r.hi[0]), 0.5 * (r.lo[1] + r.hi[1])];
    let h = [0.5 * (r.hi[0] - r.lo[0]), 0.5 * (r.hi[1] - r.lo[1])];
    let at = |dx: f64, dy: f64| f([c[0] + dx * h[0], c[1] + dy * h[1]]);
    let f1 = f(c);
    let mut s = [[0.0f64; M]; 5];
    let mut d4 = [0.0f64; 2];
    for (axis, d4_axis) in d4.iter_mut().enumerate() {
        let e = |l: f64| if axis == 0 { (l, 0.0) } else { (0.0, l) };
        let (a2, b2) = (at(e(L2).0, e(L2).1), at(-e(L2).0, -e(L2).1));
        let (a3, b3) = (at(e(L3).0, e(L3).1), at(-e(L3).0, -e(L3).1));
        for m in 0..M {
            s[1][m] += a2[m] + b2[m];
            s[2][m] += a3[m] + b3[m];
            // Second differences at the two radii; their difference cancels curvature and leaves
            // the fourth-order term (λ2²/λ3² = 1/7).
            let dd = (a2[m] + b2[m] - 2.0 * f1[m]) - (a3[m] + b3[m] - 2.0 * f1[m]) / 7.0;
            *d4_axis += dd.abs() * scale[m];
        }
    }
    for (sx, sy) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        let a4 = at(sx * L3, sy * L3);
        let a5 = at(sx * L5, sy * L5);
        for m in 0..M {
            s[3][m] += a4[m];
            s[4][m] += a5[m];
        }
    }
    let vol = r.area();
    let mut est = Estimate::ZERO;
    for m in 0..M {
        let i7 =
            W7[0] * f1[m] + W7[1] * s[1][m] + W7[2] * s[2][m] + W7[3] * s[3][m] + W7[4] * s[4][m];
        let i5 = W5[0] * f1[m] + W5[1] * s[1][m] + W5[2] * s[2][m] + W5[3] * s[3][m];
        est.value[m] = vol * i7;
        est.error[m] = vol * (i7 - i5).abs();
    }
    // Equal differences (a flat or missed integrand): split the longer side.
    let axis = if (d4[0] - d4[1]).abs() <= 1e-14 * (d4[0] + d4[1]) {
        usize::from(h[1] > h[0])
    } else {
        usize::from(d4[1] > d4[0])
    };
    (est, axis)
}

/// Number of integrand evaluations per application of [`genz_malik`].
pub const NODES: usize = 17;

/// Controls of [`integrate`].
pub struct Options<const M: usize> {
    /// Weight of each component's error when choosing the region to split (`1 / tolerance`).
    pub scale: [f64; M],
    /// Stop when the region count reaches this (the result is then marked unconverged).
    pub max_regions: usize,
    /// Guided splits stop at regions this small along either axis.
    pub min_size: [f64; 2],
}

/// The result of [`integrate`].
#[derive(Clone, Copy, Debug)]
pub struct Integral<const M: usize> {
    pub estimate: Estimate<M>,
    pub regions: usize,
    pub evaluations: usize,
    /// `done` was satisfied (false: stopped at `max_regions`).
    pub converged: bool,
}

/// A guidance point: coordinates and the value of the integrand's first component there.
pub type Point = [f64; 3];

/// What guidance sees of a region.
pub struct RegionView<'a, const M: usize> {
    pub estimate: &'a Estimate<M>,
    pub area: f64,
    /// Guidance points inside.
    pub count: usize,
    /// The largest first-component value at those points (0 without points).
    pub peak: f64,
}

struct Region<const M: usize> {
    rect: Rect,
    est: Estimate<M>,
    axis: usize,
    /// Range of the guidance points inside this region.
    pts: (usize, usize),
    peak: f64,
    priority: f64,
}

/// Reorders `pts` so that those with `p[axis] < mid` come first; returns their number.
fn partition(pts: &mut [Point], axis: usize, mid: f64) -> usize {
    let mut k = 0;
    for i in 0..pts.len() {
        if pts[i][axis] < mid {
            pts.swap(i, k);
            k += 1;
        }
    }
    k
}

/// Integrates `f` over `rect` adaptively until `done(total)` holds.
///
/// * `points`: guidance points inside `rect` (reordered in place).
/// * `underestimated(region)`: whether a region's estimate is too small to explain its points;
///   such regions are split into four first.
pub fn integrate<const M: usize>(
    f: &impl Fn([f64; 2]) -> [f64; M],
    rect: Rect,
    points: &mut [Point],
    opts: &Options<M>,
    done: &impl Fn(&Estimate<M>) -> bool,
    underestimated: &impl Fn(&RegionView<M>) -> bool,
) -> Integral<M> {
    integrate_from(f, rect, 1, points, opts, done, underestimated)
}

/// [`integrate`], starting from `k × k` equal regions instead of one.
pub fn integrate_from<const M: usize>(
    f: &impl Fn([f64; 2]) -> [f64; M],
    rect: Rect,
    k: usize,
    points: &mut [Point],
    opts: &Options<M>,
    done: &impl Fn(&Estimate<M>) -> bool,
    underestimated: &impl Fn(&RegionView<M>) -> bool,
) -> Integral<M> {
    let make = |r: Rect, pts: (usize, usize), points: &[Point]| {
        let (est, axis) = genz_malik(f, &r, &opts.scale);
        let priority = (0..M).map(|m| est.error[m] * opts.scale[m]).sum();
        let peak = points[pts.0..pts.1]
            .iter()
            .map(|p| p[2])
            .fold(0.0, f64::max);
        Region {
            rect: r,
            est,
            axis,
            pts,
            peak,
            priority,
        }
    };
    let k = k.max(1);
    let mut regions = Vec::with_capacity(opts.max_regions.max(k * k) + 4);
    // Columns along x, each partitioned along y; points keep matching their regions' ranges.
    let w = [
        (rect.hi[0] - rect.lo[0]) / k as f64,
        (rect.hi[1] - rect.lo[1]) / k as f64,
    ];
    let edge = |axis: usize, i: usize| {
        if i == k {
            rect.hi[axis]
        } else {
            rect.lo[axis] + i as f64 * w[axis]
        }
    };
    let mut start = 0;
    for i in 0..k {
        let end = if i + 1 == k {
            points.len()
        } else {
            start + partition(&mut points[start..], 0, edge(0, i + 1))
        };
        let mut s = start;
        for j in 0..k {
            let e = if j + 1 == k {
                end
            } else {
                s + partition(&mut points[s..end], 1, edge(1, j + 1))
            };
            let r = Rect {
                lo: [edge(0, i), edge(1, j)],
                hi: [edge(0, i + 1), edge(1, j + 1)],
            };
            regions.push(make(r, (s, e), points));
            s = e;
        }
        start = end;
    }
    let mut evaluations = k * k * NODES;
    let converged = loop {
        let guided = regions.iter().position(|r| {
            let w = [r.rect.hi[0] - r.rect.lo[0], r.rect.hi[1] - r.rect.lo[1]];
            w[0] > opts.min_size[0]
                && w[1] > opts.min_size[1]
                && underestimated(&RegionView {
                    estimate: &r.est,
                    area: r.rect.area(),
                    count: r.pts.1 - r.pts.0,
                    peak: r.peak,
                })
        });
        let mut total = Estimate::ZERO;
        for r in &regions {
            total.add(&r.est);
        }
        if guided.is_none() && done(&total) {
            break true;
        }
        if regions.len() >= opts.max_regions {
            break false;
        }
        match guided {
            Some(i) => {
                // Four quarters, the points partitioned along x, then each half along y.
                let r = regions.swap_remove(i);
                let (s, e) = r.pts;
                let (left, right) = r.rect.halves(0);
                let kx = s + partition(&mut points[s..e], 0, left.hi[0]);
                for (half, (a, b)) in [(left, (s, kx)), (right, (kx, e))] {
                    let (lo, hi) = half.halves(1);
                    let ky = a + partition(&mut points[a..b], 1, lo.hi[1]);
                    regions.push(make(lo, (a, ky), points));
                    regions.push(make(hi, (ky, b), points));
                }
                evaluations += 4 * NODES;
            }
            None => {
                let i = (0..regions.len())
                    .max_by(|&a, &b| regions[a].priority.total_cmp(&regions[b].priority))
                    .expect("at least one region");
                let r = regions.swap_remove(i);
                let (s, e) = r.pts;
                let (a, b) = r.rect.halves(r.axis);
                let k = s + partition(&mut points[s..e], r.axis, a.hi[r.axis]);
                regions.push(make(a, (s, k), points));
                regions.push(make(b, (k, e), points));
                evaluations += 2 * NODES;
            }
        }
    };
    let mut estimate = Estimate::ZERO;
    for r in &regions {
        estimate.add(&r.est);
    }
    Integral {
        estimate,
        regions: regions.len(),
        evaluations,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn genz_malik_is_exact_for_degree_7_and_its_estimate_for_degree_5() {
        let r = Rect {
            lo: [-0.3, 1.0],
            hi: [0.9, 1.7],
        };
        // ∫ x^a y^b over the rectangle, in closed form.
        let exact = |a: i32, b: i32| {
            let ix = (r.hi[0].powi(a + 1) - r.lo[0].powi(a + 1)) / (a + 1) as f64;
            let iy = (r.hi[1].powi(b + 1) - r.lo[1].powi(b + 1)) / (b + 1) as f64;
            ix * iy
        };
        for a in 0..=7 {
            for b in 0..=(7 - a) {
                let f = |p: [f64; 2]| [p[0].powi(a) * p[1].powi(b)];
                let (e, _) = genz_malik(&f, &r, &[1.0]);
                let want = exact(a, b);
                assert!(
                    (e.value[0] - want).abs() < 1e-13 * want.abs().max(1.0),
                    "{a} {b}"
                );
                if a + b <= 5 {
                    // Both rules exact: the error estimate vanishes.
                    assert!(e.error[0] < 1e-13, "{a} {b}: {}", e.error[0]);
                }
            }
        }
        // Not exact at degree 8, and the estimate says so.
        let (e, _) = genz_malik(&|p: [f64; 2]| [p[0].powi(8)], &r, &[1.0]);
        assert!(e.error[0] > 1e-6);
    }

    #[test]
    fn splits_along_the_axis_that_varies() {
        let r = Rect {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
        };
        let (_, ax) = genz_malik(&|p: [f64; 2]| [(8.0 * p[1]).sin()], &r, &[1.0]);
        assert_eq!(ax, 1);
        let (_, ax) = genz_malik(&|p: [f64; 2]| [(8.0 * p[0]).exp()], &r, &[1.0]);
        assert_eq!(ax, 0);
    }

    /// A narrow 2-D Gaussian bump (σ = 1e-3 in a unit square): the plain adaptive rule never
    /// sees it; guidance points drawn from it make the integral exact.
    #[test]
    fn guidance_finds_a_lobe_between_the_nodes() {
        let (cx, cy, s) = (0.123_4, 0.811_1, 1e-3);
        let f = |p: [f64; 2]| {
            let r2 = (p[0] - cx).powi(2) + (p[1] - cy).powi(2);
            [(-0.5 * r2 / (s * s)).exp() / (2.0 * std::f64::consts::PI * s * s)]
        };
        let rect = Rect {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
        };
        let opts = Options {
            scale: [1e6],
            max_regions: 4000,
            min_size: [1e-9, 1e-9],
        };
        let n = 1e6;
        let done = |e: &Estimate<1>| n * e.error[0] <= 0.1 * (n * e.value[0]).max(1.0).sqrt();
        let under = |r: &RegionView<1>| {
            let exp = n * r.estimate.value[0];
            r.count >= 3 && r.count as f64 > exp + 3.0 * exp.sqrt() + 3.0
        };
        let blind = integrate(&f, rect, &mut [], &opts, &done, &under);
        assert!(
            blind.converged && blind.estimate.value[0] < 1e-3,
            "{blind:?}"
        );
        // Deterministic "samples" of the bump: a small grid at ±2σ.
        let mut pts: Vec<Point> = (0..100)
            .map(|i| {
                let (a, b) = ((i % 10) as f64 / 9.0 - 0.5, (i / 10) as f64 / 9.0 - 0.5);
                let (x, y) = (cx + 4.0 * s * a, cy + 4.0 * s * b);
                [x, y, f([x, y])[0]]
            })
            .collect();
        let guided = integrate(&f, rect, &mut pts, &opts, &done, &under);
        assert!(guided.converged, "{guided:?}");
        assert!((guided.estimate.value[0] - 1.0).abs() < 1e-4, "{guided:?}");
        // The points were only reordered.
        assert_eq!(pts.len(), 100);
    }

    #[test]
    fn stops_at_the_region_limit() {
        // A discontinuity along a diagonal never meets a tight tolerance.
        let f = |p: [f64; 2]| [if p[0] + 0.37 * p[1] > 0.5 { 1.0 } else { 0.0 }];
        let rect = Rect {
            lo: [0.0, 0.0],
            hi: [1.0, 1.0],
        };
        let opts = Options {
            scale: [1.0],
            max_regions: 200,
            min_size: [0.0, 0.0],
        };
        let r = integrate(&f, rect, &mut [], &opts, &|e| e.error[0] < 1e-12, &|_| {
            false
        });
        assert!(!r.converged && r.regions == 200);
        // Still close, and the error estimate covers the true error.
        let exact = 0.5 + 0.5 * 0.37; // area right of x = 0.5 − 0.37 y
        assert!(
            (r.estimate.value[0] - exact).abs() <= r.estimate.error[0],
            "{r:?}"
        );
    }
}
