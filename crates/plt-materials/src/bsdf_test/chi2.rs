//! One BSDF test for one incident direction: the passes of [`tally`](super::tally), the
//! quadrature of [`reference`](super::reference), and the verdicts.
//!
//! 1. A pilot pass (`n/8` draws, own seed) chooses the grid ([`SphereGrid::from_pilot`]).
//! 2. The main pass (`n` draws, importance transport, as Mitsuba's test) bins the non-delta
//!    samples and sums the weights; a radiance pass (`n/8`) repeats the per-sample checks in
//!    the other transport mode.
//! 3. Pearson's χ² over the cells plus one cell for "delta or no sample", whose expected
//!    probability is `1 − ∫pdf` (the pdf is the density of the non-delta part only); the
//!    non-delta count is also tested on its own against `n·∫pdf` (binomial), which names a
//!    mis-normalised pdf directly.
//! 4. Albedo: the mean weight over all draws (delta included, failures as 0) must be ≤ 1, or
//!    = 1 for a lossless BSDF, within `z·SE + ALBEDO_SLACK`; the non-delta part of that mean
//!    must match `∫ f |cos θₒ| dω` by quadrature within `z·SE + quadrature error + slack`.

use super::grid::SphereGrid;
use super::reference::integrate_cells;
use super::stats::{count_pvalue, normal_isf, pearson, within, Pearson};
use super::tally::{self, mix, Record};
use super::{Check, Config, DirectionReport, Failure, Subject, NW};
use crate::bsdf::TransportMode;
use glam::Vec3;

/// Allowance for f32 arithmetic in the albedo comparisons: each weight `f·|cos|/pdf` carries a
/// relative rounding error of a few ulps (~1e-6), and models may compute the weight and `eval`
/// through different f32 expressions; 1e-4 covers that with room, and is below the standard
/// error of any of the tests at the sample counts used.
pub const ALBEDO_SLACK: f64 = 1e-4;

/// Slack on ∫pdf for the f32 arithmetic of the BSDFs' pdfs (a few ulp per evaluation, systematic
/// over a lobe): 1e-5, far below the 1e-3..1e-2 mass errors of a wrong sampler.
pub const PDF_MASS_SLACK: f64 = 1e-5;

/// Mean and standard error of the mean from Σw, Σw² over `n` draws.
fn mean_se(s1: f64, s2: f64, n: usize) -> (f64, f64) {
    let n = n.max(1) as f64;
    let mean = s1 / n;
    let var = (s2 / n - mean * mean).max(0.0);
    (mean, (var / n).sqrt())
}

/// Runs every check for `wi`; `cfg.alpha` is the significance of each of the
/// [`CHECKS_PER_DIRECTION`](super::CHECKS_PER_DIRECTION) statistical checks.
pub fn test_direction<S: Subject + ?Sized>(s: &S, wi: Vec3, cfg: &Config) -> DirectionReport {
    let n = cfg.samples.max(1000);
    let aux = (n / 8).max(1000);
    let pilot = tally::run(
        s,
        wi,
        TransportMode::Importance,
        aux,
        mix(cfg.seed ^ 1),
        None,
        Record::Directions,
    );
    let grid = SphereGrid::from_pilot(&pilot.directions, cfg.theta_bins, cfg.phi_bins);
    let main = tally::run(
        s,
        wi,
        TransportMode::Importance,
        n,
        mix(cfg.seed ^ 2),
        Some(&grid),
        Record::Grid,
    );
    let radiance = tally::run(
        s,
        wi,
        TransportMode::Radiance,
        aux,
        mix(cfg.seed ^ 3),
        None,
        Record::Nothing,
    );
    let reference = integrate_cells(s, wi, &grid, &main.points, n);
    let nf = n as f64;

    let mut failures = Vec::new();
    let mut fail = |check, value: String, detail: String| {
        failures.push(Failure {
            check,
            value,
            detail,
        })
    };

    // Per-sample checks, both transport modes.
    for t in [&main, &radiance] {
        if let Some(e) = &t.first_invalid {
            fail(
                Check::InvalidSample,
                format!("{} of {}", t.invalid, t.samples),
                format!("{} of {} samples, e.g. {e}", t.invalid, t.samples),
            );
        }
        if let Some(e) = &t.first_mismatch {
            fail(
                Check::SampleEval,
                format!("{} of {}", t.mismatched, t.non_delta),
                format!(
                    "{} of {} non-delta samples, e.g. {e}",
                    t.mismatched, t.non_delta
                ),
            );
        }
    }
    if let Some(c) = reference.nonfinite_cell {
        fail(
            Check::NonFinite,
            "NaN".into(),
            format!(
                "pdf or eval is NaN/Inf near grid (θ, φ) = ({:.4}, {:.4})",
                c[0], c[1]
            ),
        );
    }

    // χ² over the cells plus the "delta or nothing" cell.
    let pdf_mass = reference.total.value[0];
    let pdf_err = reference.total.error[0];
    let mut observed = main.counts.clone();
    let mut expected: Vec<f64> = reference.cells.iter().map(|c| nf * c.value[0]).collect();
    let mut delta: Vec<f64> = reference.cells.iter().map(|c| nf * c.error[0]).collect();
    observed.push((main.delta + main.failed + main.invalid) as f64);
    expected.push(nf * (1.0 - pdf_mass).max(0.0));
    delta.push(nf * pdf_err);
    let chi2: Pearson = pearson(&observed, &expected, &delta);
    if !within(cfg.alpha, chi2.p_value) {
        fail(
            Check::Chi2,
            format!("p={:.2e}", chi2.p_value),
            format!(
                "p = {:.2e} (χ² = {:.1}, {} dof, {})",
                chi2.p_value,
                chi2.statistic,
                chi2.dof,
                grid.describe()
            ),
        );
    }
    let mass_p = count_pvalue(
        main.non_delta as f64,
        nf,
        pdf_mass,
        pdf_err + PDF_MASS_SLACK,
    );
    if !within(cfg.alpha, mass_p) {
        fail(
            Check::PdfMass,
            format!("p={mass_p:.2e}"),
            format!(
                "p = {mass_p:.2e}: ∫pdf = {pdf_mass:.6} ± {pdf_err:.1e} but {:.6} of the samples \
                 are non-delta",
                main.non_delta as f64 / nf
            ),
        );
    }

    // Albedo, per wavelength (Bonferroni over the NW wavelengths within each check).
    let z_one = normal_isf(cfg.alpha / NW as f64);
    let z_two = normal_isf(0.5 * cfg.alpha / NW as f64);
    let mut albedo = [(0.0, 0.0); NW];
    let mut albedo_nd = [(0.0, 0.0); NW];
    let mut albedo_quad = [(0.0, 0.0); NW];
    for k in 0..NW {
        albedo[k] = mean_se(main.w_all[k], main.w2_all[k], n);
        albedo_nd[k] = mean_se(main.w_nd[k], main.w2_nd[k], n);
        albedo_quad[k] = (reference.total.value[1 + k], reference.total.error[1 + k]);
    }
    let lossless = s.is_lossless();
    if let Some(k) = (0..NW).find(|&k| {
        let (m, se) = albedo[k];
        let allowed = z_two * se + ALBEDO_SLACK;
        if lossless {
            !within((m - 1.0).abs(), allowed)
        } else {
            !within(m - 1.0, z_one * se + ALBEDO_SLACK)
        }
    }) {
        let (m, se) = albedo[k];
        let (check, what) = if lossless {
            (Check::AlbedoNotOne, "≠ 1 for a lossless BSDF")
        } else {
            (Check::AlbedoAboveOne, "> 1")
        };
        fail(
            check,
            format!("albedo={m:.5}"),
            format!("albedo {m:.5} ± {se:.1e} {what} (wavelength {k})"),
        );
    }
    if let Some(k) = (0..NW).find(|&k| {
        let ((m, se), (q, qe)) = (albedo_nd[k], albedo_quad[k]);
        !within((m - q).abs(), z_two * se + qe + ALBEDO_SLACK)
    }) {
        let ((m, se), (q, qe)) = (albedo_nd[k], albedo_quad[k]);
        fail(
            Check::AlbedoQuadrature,
            format!("sampled={m:.5} quadrature={q:.5}"),
            format!(
                "non-delta albedo {m:.5} ± {se:.1e} by sampling, {q:.5} ± {qe:.1e} by quadrature \
                 of eval (wavelength {k})"
            ),
        );
    }

    DirectionReport {
        wi,
        samples: n,
        non_delta: main.non_delta,
        delta: main.delta,
        failed: main.failed,
        grid: grid.describe(),
        chi2,
        pdf_mass,
        pdf_mass_err: pdf_err,
        mass_p,
        albedo,
        albedo_non_delta: albedo_nd,
        albedo_quadrature: albedo_quad,
        unconverged_cells: reference.unconverged,
        evaluations: reference.evaluations,
        failures,
    }
}
