//! `plt chi2 FILE.xml`: the BSDF sampling test of Mitsuba 0.6's `test_chisquare`, as a command.
//!
//! Every top-level `<bsdf>` of the file (a scene holding only BSDFs, like Mitsuba's
//! `data/tests/test_bsdf.xml`; no sensor needed) is tested by [`plt_materials::bsdf_test`] for
//! each incident direction of [`bsdf_test::plan`]: χ² of `sample` against `pdf`, the non-delta
//! fraction against `∫pdf`, per-sample soundness and `sample` = `eval`/`pdf`, albedo ≤ 1 (= 1
//! when lossless) and its agreement with the quadrature of `eval`. The family of all these
//! checks in the file has significance 0.01 (Šidák). One line per BSDF:
//!
//! ```text
//! bsdfs.xml:3 diffuse ok  albedo 0.500–0.500 (loss up to 0.500), worst p 1.2e-1
//! bsdfs.xml:7 roughconductor FAIL chi2 p=3.10e-09 at θ=45° φ=30°
//!     chi2 at θ=45° φ=30°: p = 3.10e-09 (χ² = 612.0, 401 dof, 16×32 cells)
//! 1 of 2 passed
//! ```
//! With `--wave` the scalar envelopes of the wave BSDFs built from the same elements (what
//! `bdpt_plt` samples) are tested instead.
//!
//! Exit status 0 when every BSDF passes, 1 when one fails, 2 for unusable input.

use anyhow::{bail, Context};
use plt_materials::bsdf_test::{self, stats::sidak, BsdfReport, Config, CHECKS_PER_DIRECTION};
use plt_xml::ObjectKind;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Family-wise significance of all checks of one file.
const FAMILY_ALPHA: f64 = 0.01;

#[derive(clap::Args)]
pub struct Chi2Args {
    /// An XML file whose top-level `<bsdf>` elements are tested (Mitsuba 0.6 format).
    pub file: PathBuf,
    /// Set a scene parameter `$name` (beats the file's `<default>`); may be repeated.
    #[arg(short = 'D', value_name = "NAME=VALUE", value_parser = crate::parse_define)]
    pub defines: Vec<(String, String)>,
    /// Draws per BSDF and incident direction.
    #[arg(long, value_name = "N", default_value_t = Config::default().samples)]
    pub samples: usize,
    /// Random seed (the test is deterministic for a given seed).
    #[arg(long, value_name = "N", default_value_t = Config::default().seed)]
    pub seed: u64,
    /// Test the scalar envelopes of the wave BSDFs (`bdpt_plt`) built from the same elements.
    #[arg(long)]
    pub wave: bool,
    /// Print one line per incident direction as well.
    #[arg(short, long)]
    pub verbose: bool,
}

pub fn run(args: &Chi2Args) -> anyhow::Result<ExitCode> {
    let start = Instant::now();
    let options = plt_xml::LoadOptions {
        defines: args.defines.clone(),
        integrator_override: None,
    };
    let tree = plt_xml::load_file(&args.file, &options)?;
    for w in &tree.warnings {
        eprintln!("warning: {w}");
    }
    let mut ignored = Vec::new();
    let unsupported = plt_render::check::unsupported_plugins(&tree.root, &mut ignored);
    if !unsupported.is_empty() {
        bail!(
            "the file uses {} plugin{} plt does not implement:\n  {}",
            unsupported.len(),
            if unsupported.len() == 1 { "" } else { "s" },
            unsupported.join("\n  ")
        );
    }
    let objects = tree.root.props.objects(ObjectKind::Bsdf);
    if objects.is_empty() {
        bail!("{}: no top-level <bsdf> to test", tree.root.location);
    }
    let mut cache = plt_materials::BuildCache::new();
    let mut bsdfs = Vec::with_capacity(objects.len());
    let mut waves = Vec::new();
    let settings = plt_materials::wave::WaveSettings::default();
    for obj in &objects {
        bsdfs.push(plt_materials::build_bsdf(obj, &mut cache)?);
        if args.wave {
            let mut log = Vec::new();
            waves.push(plt_materials::wave::build_wave_bsdf(
                obj, &mut cache, &settings, &mut log,
            )?);
        }
    }
    for w in ignored.iter().chain(&tree.unused_warnings()) {
        eprintln!("warning: {w}");
    }

    let plans: Vec<_> = if args.wave {
        waves.iter().map(bsdf_test::wave_plan).collect()
    } else {
        bsdfs.iter().map(bsdf_test::plan).collect()
    };
    let checks: usize = plans.iter().map(|p| p.len() * CHECKS_PER_DIRECTION).sum();
    let cfg = Config {
        samples: args.samples,
        alpha: sidak(FAMILY_ALPHA, checks),
        seed: args.seed,
        ..Config::default()
    };
    if args.verbose {
        println!(
            "{} BSDFs, {checks} checks at family-wise significance {FAMILY_ALPHA} \
             (each at {:.2e}), {} draws per direction",
            bsdfs.len(),
            cfg.alpha,
            cfg.samples
        );
    }
    let mut passed = 0;
    let mut out = std::io::stdout().lock();
    for (k, (obj, dirs)) in objects.iter().zip(&plans).enumerate() {
        let report = if args.wave {
            bsdf_test::test_wave_bsdf(&waves[k], dirs, &cfg)
        } else {
            bsdf_test::test_bsdf(&bsdfs[k], dirs, &cfg)
        };
        let place = format!(
            "{}:{} {}{}",
            obj.location.file.display(),
            obj.location.line,
            obj.plugin_type,
            if args.wave { " (wave envelope)" } else { "" }
        );
        write_report(&mut out, &place, &report, args.verbose).context("cannot write to stdout")?;
        passed += usize::from(report.passed());
    }
    writeln!(
        out,
        "{passed} of {} passed ({:.1} s)",
        bsdfs.len(),
        start.elapsed().as_secs_f64()
    )?;
    Ok(if passed == bsdfs.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn write_report(
    out: &mut impl Write,
    place: &str,
    r: &BsdfReport,
    verbose: bool,
) -> std::io::Result<()> {
    let failures: Vec<_> = r
        .directions
        .iter()
        .flat_map(|d| d.failures.iter().map(move |f| (d, f)))
        .collect();
    let (lo, hi) = r.albedo_range();
    match failures.first() {
        // 1 − albedo is absorption plus, for single-scattering microfacet models, the energy
        // lost to the missing multiple scattering: shown, not hidden.
        None => writeln!(
            out,
            "{place} ok  albedo {lo:.3}–{hi:.3} (loss up to {:.3}), worst p {:.2e}",
            (1.0 - lo).max(0.0),
            r.worst_p()
        )?,
        Some((d, f)) => {
            let more = match failures.len() {
                1 => String::new(),
                n => format!(" (+{} more)", n - 1),
            };
            writeln!(
                out,
                "{place} FAIL {} {} at {}{more}",
                f.check,
                f.value,
                d.angles()
            )?;
            for (d, f) in &failures {
                writeln!(out, "    {} at {}: {}", f.check, d.angles(), f.detail)?;
            }
        }
    }
    if verbose {
        for d in &r.directions {
            let albedo = d.mean_albedo();
            let (sampled, quadrature) = d.mean_albedo_non_delta();
            writeln!(
                out,
                "    {}: χ² p {:.2e} ({} dof, {}), ∫pdf {:.6} ± {:.1e} (non-delta {:.6}, p {:.2e}), \
                 albedo {albedo:.4} (loss {:.4}; non-delta {:.4}, quadrature {:.4}), \
                 {} evaluations{}",
                d.angles(),
                d.chi2.p_value,
                d.chi2.dof,
                d.grid,
                d.pdf_mass,
                d.pdf_mass_err,
                d.non_delta as f64 / d.samples as f64,
                d.mass_p,
                1.0 - albedo,
                sampled,
                quadrature,
                d.evaluations,
                match d.unconverged_cells {
                    0 => String::new(),
                    n => format!(", {n} cells at the quadrature limit"),
                }
            )?;
        }
    }
    out.flush()
}
