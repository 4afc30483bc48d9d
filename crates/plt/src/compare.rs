//! `plt compare A.exr REF.exr`: the statistics of `../shared/tools/exrdiff.py`, one line; with
//! `--diff OUT.png`, a false-colour image of where and how the two differ.

use anyhow::Context;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct CompareArgs {
    /// The image to judge.
    pub image: PathBuf,
    /// The reference image.
    pub reference: PathBuf,
    /// Exit with status 1 when relmse exceeds this value.
    #[arg(long, value_name = "X")]
    pub max_relmse: Option<f64>,
    /// Also write a false-colour PNG of the signed relative difference (ā − b̄)/√(b̄² + 0.01)
    /// of the RGB means: blue where the image is darker than the reference, red where brighter.
    #[arg(long, value_name = "OUT.png")]
    pub diff: Option<PathBuf>,
    /// The relative difference that saturates the --diff colours.
    #[arg(long, value_name = "S", default_value_t = 0.5)]
    pub diff_scale: f64,
}

pub fn run(args: &CompareArgs) -> anyhow::Result<ExitCode> {
    let a = plt_image::read_image(&args.image)
        .with_context(|| format!("cannot read {}", args.image.display()))?;
    let b = plt_image::read_image(&args.reference)
        .with_context(|| format!("cannot read {}", args.reference.display()))?;
    let s = plt_image::compare(&a, &b)?;
    if let Some(out) = &args.diff {
        crate::render::check_parent(out)?;
        let d = plt_image::false_colour_difference(&a, &b, args.diff_scale)?;
        plt_image::write_png(out, &d).with_context(|| format!("cannot write {}", out.display()))?;
    }
    println!(
        "rmse={:.6} relmse={:.6} max_abs={:.6} mean_ratio={:.6}",
        s.rmse, s.relmse, s.max_abs, s.mean_ratio
    );
    if s.nonfinite_a + s.nonfinite_b > 0 {
        eprintln!(
            "note: {} non-finite values in {}, {} in {} (left out of the statistics)",
            s.nonfinite_a,
            args.image.display(),
            s.nonfinite_b,
            args.reference.display()
        );
    }
    match args.max_relmse {
        // A NaN relmse (no finite pixels) fails the threshold too.
        Some(max) if s.relmse.is_nan() || s.relmse > max => {
            eprintln!("relmse {:.6} exceeds --max-relmse {max}", s.relmse);
            Ok(ExitCode::from(1))
        }
        _ => Ok(ExitCode::SUCCESS),
    }
}
