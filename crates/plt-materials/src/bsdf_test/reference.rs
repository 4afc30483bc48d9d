//! The reference side of a BSDF test, by quadrature and without `sample`: the probability of each
//! grid cell, `∫ pdf dω`, and the non-delta albedo per wavelength, `∫ f |cos θₒ| dω`, integrated
//! together (one evaluation of `pdf` and `eval` per node) by adaptive Genz–Malik cubature in
//! (θ, φ) with the Jacobian `sin θ`, each cell on its own and guided by the cell's samples.
//!
//! Tolerances, per cell with expected count `e = n·∫pdf`:
//! * the count to `min(0.1·√max(e, 1), 0.05)` (but no less than `1e-5·e`): an error δ adds
//!   about δ²/e to that cell's χ² term, so over all cells less than 1 % of the statistic's own
//!   standard deviation `√(2·dof)`, and the errors of all cells sum to a few counts;
//! * each albedo to `1e-4·(A_cell + Ω_cell/4π)`: at most `2e-4` over the sphere, well below
//!   the sampled albedo's standard error at the sample counts used.
//!
//! A cell that does not converge within [`MAX_REGIONS`] keeps its error estimate, which the χ²
//! test adds to the cell's variance (the test gets weaker there, never falsely strict).

use super::grid::SphereGrid;
use super::quadrature::{integrate_from, Estimate, Options, Point, RegionView};
use super::{Subject, NW};
use crate::bsdf::TransportMode;
use glam::Vec3;
use rayon::prelude::*;

/// Components integrated per node: the pdf, then `f·|cos θₒ|` per wavelength.
pub const M: usize = 1 + NW;

/// Regions per cell before giving up (17 evaluations each; 1024 regions ≈ 35 000 evaluations).
pub const MAX_REGIONS: usize = 1024;

/// The smallest region a guided split makes (radians in θ and φ): about the angular resolution
/// of an f32 direction.
pub const MIN_SIZE: f64 = 1e-7;

/// Allowed quadrature error of a cell's expected count `e`: `0.1·√e` for the χ² test, but at
/// most 0.05 counts (so that 500 cells add up to a few counts, which the test of the non-delta
/// fraction needs when `∫pdf` is 1 and no count is expected outside the cells), and at least
/// `1e-5·e` (a lobe holding every sample need not be integrated to better than that).
fn count_tolerance(e: f64) -> f64 {
    (0.1 * e.max(1.0).sqrt()).min(0.05).max(1e-5 * e)
}

/// Per-cell integrals and their error estimates.
#[derive(Clone, Debug)]
pub struct Reference {
    pub cells: Vec<Estimate<M>>,
    /// Over the sphere.
    pub total: Estimate<M>,
    pub unconverged: usize,
    pub evaluations: usize,
    /// A cell whose integral is not finite (pdf or eval gave NaN/Inf somewhere in it).
    pub nonfinite_cell: Option<[f64; 2]>,
}

/// Integrates every cell of `grid`; `points` are the main pass's `(cell, coords)`, `n` its
/// sample count (which turns probabilities into expected counts).
pub fn integrate_cells<S: Subject + ?Sized>(
    s: &S,
    wi: Vec3,
    grid: &SphereGrid,
    points: &[(u32, [f64; 3])],
    n: usize,
) -> Reference {
    let n = n as f64;
    // Counting sort by cell (stable: draw order within a cell).
    let mut starts = vec![0usize; grid.cells() + 1];
    for p in points {
        starts[p.0 as usize + 1] += 1;
    }
    for i in 0..grid.cells() {
        starts[i + 1] += starts[i];
    }
    let mut sorted: Vec<Point> = vec![[0.0; 3]; points.len()];
    let mut next = starts.clone();
    for p in points {
        sorted[next[p.0 as usize]] = p.1;
        next[p.0 as usize] += 1;
    }
    let f = |c: [f64; 2]| -> [f64; M] {
        let d = grid.direction(c).as_vec3();
        let jac = c[0].sin();
        let mode = TransportMode::Importance;
        let mut out = [0.0; M];
        out[0] = s.pdf(wi, d, mode) as f64 * jac;
        let e = s.eval(wi, d, mode);
        let cos = d.z.abs() as f64;
        for k in 0..NW {
            out[1 + k] = e[k] as f64 * cos * jac;
        }
        out
    };
    let results: Vec<_> = (0..grid.cells())
        .into_par_iter()
        .map(|i| {
            let rect = grid.cell_rect(i);
            let mut pts: Vec<Point> = sorted[starts[i]..starts[i + 1]].to_vec();
            let count = pts.len() as f64;
            let omega = (rect.lo[0].cos() - rect.hi[0].cos()) * (rect.hi[1] - rect.lo[1]);
            let share = omega / (4.0 * std::f64::consts::PI);
            let mut scale = [0.0; M];
            scale[0] = n / count_tolerance(count);
            for s in &mut scale[1..] {
                *s = 1.0 / (1e-4 * (share + count / n));
            }
            let opts = Options {
                scale,
                max_regions: MAX_REGIONS,
                min_size: [MIN_SIZE, MIN_SIZE],
            };
            let done = |e: &Estimate<M>| {
                let exp = n * e.value[0];
                n * e.error[0] <= count_tolerance(exp)
                    && (1..M).all(|k| e.error[k] <= 1e-4 * (e.value[k].abs() + share))
            };
            let under = |r: &RegionView<M>| {
                let exp = n * r.estimate.value[0].max(0.0);
                let mean = r.estimate.value[0] / r.area;
                // Points but nothing expected; clearly more points than expected; or a point
                // where the density is 4× the region's mean while that density over the region
                // would amount to half a count (a lobe's tail spilling into a cell with a broad
                // background, too few points to show in the count).
                (r.count >= 1 && exp == 0.0)
                    || (r.count >= 2 && r.count as f64 > exp + 3.0 * exp.sqrt() + 1.0)
                    || (r.peak > 4.0 * mean && n * r.peak * r.area > 0.5)
            };
            // Start from 2 × 2 regions: a feature is then missed only if it hides from 68 nodes.
            integrate_from(&f, rect, 2, &mut pts, &opts, &done, &under)
        })
        .collect();
    let mut total = Estimate::ZERO;
    let mut unconverged = 0;
    let mut evaluations = 0;
    let mut nonfinite_cell = None;
    let mut cells = Vec::with_capacity(results.len());
    for (i, r) in results.into_iter().enumerate() {
        let e = r.estimate;
        if nonfinite_cell.is_none() && !e.value.iter().chain(&e.error).all(|v| v.is_finite()) {
            let rect = grid.cell_rect(i);
            nonfinite_cell = Some([
                0.5 * (rect.lo[0] + rect.hi[0]),
                0.5 * (rect.lo[1] + rect.hi[1]),
            ]);
        }
        for m in 0..M {
            total.value[m] += e.value[m];
            total.error[m] += e.error[m];
        }
        unconverged += usize::from(!r.converged);
        evaluations += r.evaluations;
        cells.push(e);
    }
    Reference {
        cells,
        total,
        unconverged,
        evaluations,
        nonfinite_cell,
    }
}
