//! The sampling passes of a BSDF test: draw `wo` from `sample`, check each draw (finite, unit,
//! `pdf > 0`, `f ≥ 0`, and `f`, `pdf` equal to `eval`, `pdf` at `wo` for non-delta lobes), bin the
//! non-delta directions into the grid and accumulate the sample weights `f·|cos θₒ|/pdf`.
//!
//! Draws are split into fixed chunks, each with its own generator seeded from (seed, pass, chunk),
//! and merged in chunk order: the result is the same on any number of threads.

use super::grid::SphereGrid;
use super::{Subject, NW};
use crate::bsdf::{BsdfSample, TransportMode};
use glam::{Vec2, Vec3};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use rayon::prelude::*;

/// Relative tolerance between `sample`'s `f`/`pdf` and `eval`/`pdf` at the sampled `wo`. Both
/// are computed in f32 from the same direction, often by different but equivalent formulas (the
/// half vector sampled vs. recomputed from `wi + wo`, a Fresnel term along a different path); such
/// differences are a few hundred ulps (≲ 1e-4) even where a narrow lobe (α = 0.01) amplifies the
/// angle's rounding, while a real mistake (a missing factor, a wrong Jacobian) is O(1).
pub const REL_TOL: f32 = 1e-3;
/// Absolute floor of that comparison: values that should be 0 but come out as rounding residue.
pub const ABS_TOL: f32 = 1e-6;
/// How far `|wo|` may be from 1: warps built from `sqrt(1 − r²)` and normalisations in f32 are
/// within ~1e-6.
pub const UNIT_TOL: f32 = 1e-4;

const CHUNK: usize = 4096;

/// What one pass gathered.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    pub samples: usize,
    pub non_delta: usize,
    pub delta: usize,
    /// `sample` returned `None`.
    pub failed: usize,
    /// NaN/Inf, `pdf ≤ 0`, `f < 0` or `|wo| ≠ 1`: not binned, weight 0.
    pub invalid: usize,
    pub first_invalid: Option<String>,
    /// Non-delta samples whose `f` or `pdf` disagree with `eval`/`pdf`.
    pub mismatched: usize,
    pub first_mismatch: Option<String>,
    /// Counts per grid cell (non-delta, valid samples).
    pub counts: Vec<f64>,
    /// `(cell, [θ, φ, pdf·sin θ])` of each binned sample (grid coordinates and the density in
    /// them), in draw order.
    pub points: Vec<(u32, [f64; 3])>,
    /// Directions of the non-delta samples (pilot pass only).
    pub directions: Vec<Vec3>,
    /// Σ w and Σ w² per wavelength, over all samples (`all`) and over non-delta ones only
    /// (`nd`; delta and failed samples contribute 0).
    pub w_all: [f64; NW],
    pub w2_all: [f64; NW],
    pub w_nd: [f64; NW],
    pub w2_nd: [f64; NW],
}

impl Tally {
    fn merge(&mut self, o: Tally) {
        self.samples += o.samples;
        self.non_delta += o.non_delta;
        self.delta += o.delta;
        self.failed += o.failed;
        self.invalid += o.invalid;
        self.mismatched += o.mismatched;
        if self.first_invalid.is_none() {
            self.first_invalid = o.first_invalid;
        }
        if self.first_mismatch.is_none() {
            self.first_mismatch = o.first_mismatch;
        }
        if self.counts.len() < o.counts.len() {
            self.counts.resize(o.counts.len(), 0.0);
        }
        for (a, b) in self.counts.iter_mut().zip(&o.counts) {
            *a += b;
        }
        self.points.extend(o.points);
        self.directions.extend(o.directions);
        for k in 0..NW {
            self.w_all[k] += o.w_all[k];
            self.w2_all[k] += o.w2_all[k];
            self.w_nd[k] += o.w_nd[k];
            self.w2_nd[k] += o.w2_nd[k];
        }
    }
}

/// What a pass records besides the counters.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Record {
    /// Keep the non-delta directions (for choosing the grid).
    Directions,
    /// Bin into the grid and keep the points (the main pass).
    Grid,
    /// Counters and checks only.
    Nothing,
}

/// SplitMix64: decorrelates (seed, pass, chunk) into one generator seed.
pub fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    x = (x ^ (x >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    x ^ (x >> 31)
}

fn differs(a: f32, b: f32) -> bool {
    let d = (a - b).abs();
    // NaN counts as a difference.
    let same = d <= REL_TOL * a.abs().max(b.abs()) + ABS_TOL;
    !same
}

fn why_invalid(s: &BsdfSample<NW>) -> Option<&'static str> {
    if !(s.wo.is_finite() && s.pdf.is_finite() && s.f.is_finite()) {
        Some("NaN/Inf")
    } else if s.pdf <= 0.0 {
        Some("pdf ≤ 0")
    } else if s.f.min_component() < 0.0 {
        Some("f < 0")
    } else if (s.wo.length() - 1.0).abs() > UNIT_TOL {
        Some("|wo| ≠ 1")
    } else {
        None
    }
}

/// Draws `n` samples for `wi` in `mode`.
pub fn run<S: Subject + ?Sized>(
    s: &S,
    wi: Vec3,
    mode: TransportMode,
    n: usize,
    seed: u64,
    grid: Option<&SphereGrid>,
    record: Record,
) -> Tally {
    let chunks = n.div_ceil(CHUNK);
    let parts: Vec<Tally> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let mut rng = Pcg64::seed_from_u64(mix(seed ^ mix(c as u64)));
            let m = CHUNK.min(n - c * CHUNK);
            let mut t = Tally {
                counts: vec![0.0; grid.map_or(0, |g| g.cells())],
                ..Tally::default()
            };
            for _ in 0..m {
                let u: f32 = rng.random();
                let u2 = Vec2::new(rng.random(), rng.random());
                draw(s, wi, mode, u, u2, grid, record, &mut t);
            }
            t
        })
        .collect();
    let mut total = Tally::default();
    for p in parts {
        total.merge(p);
    }
    total
}

#[allow(clippy::too_many_arguments)]
fn draw<S: Subject + ?Sized>(
    s: &S,
    wi: Vec3,
    mode: TransportMode,
    u: f32,
    u2: Vec2,
    grid: Option<&SphereGrid>,
    record: Record,
    t: &mut Tally,
) {
    t.samples += 1;
    let Some(bs) = s.sample(wi, u, u2, mode) else {
        t.failed += 1;
        return;
    };
    if let Some(why) = why_invalid(&bs) {
        t.invalid += 1;
        if t.first_invalid.is_none() {
            t.first_invalid = Some(format!(
                "{why}: wo {:?} f {:?} pdf {:e} delta {} (u {u}, u2 {u2:?})",
                bs.wo.to_array(),
                bs.f.0,
                bs.pdf,
                bs.delta
            ));
        }
        return;
    }
    let cos = bs.wo.z.abs() as f64;
    let pdf = bs.pdf as f64;
    for k in 0..NW {
        let w = bs.f[k] as f64 * cos / pdf;
        t.w_all[k] += w;
        t.w2_all[k] += w * w;
        if !bs.delta {
            t.w_nd[k] += w;
            t.w2_nd[k] += w * w;
        }
    }
    if bs.delta {
        t.delta += 1;
        return;
    }
    t.non_delta += 1;
    let f = s.eval(wi, bs.wo, mode);
    let p = s.pdf(wi, bs.wo, mode);
    if differs(bs.pdf, p) || (0..NW).any(|k| differs(bs.f[k], f[k])) {
        t.mismatched += 1;
        if t.first_mismatch.is_none() {
            t.first_mismatch = Some(format!(
                "wo {:?}: sample gives f {:?} pdf {:e}, eval/pdf give f {:?} pdf {:e} ({mode:?})",
                bs.wo.to_array(),
                bs.f.0,
                bs.pdf,
                f.0,
                p
            ));
        }
    }
    match (record, grid) {
        (Record::Grid, Some(g)) => {
            let c = g.coords(bs.wo);
            let cell = g.cell_of(c);
            t.counts[cell] += 1.0;
            t.points
                .push((cell as u32, [c[0], c[1], bs.pdf as f64 * c[0].sin()]));
        }
        (Record::Directions, _) => t.directions.push(bs.wo),
        _ => {}
    }
}
