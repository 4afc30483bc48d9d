//! `plt converge SCENE.xml [--reference REF.exr] [--set key=v1,v2,…]… [--budgets 5,10,20,40]`:
//! the speed–accuracy trade of a scene. For every combination of the `--set` values it renders
//! with each time budget (seconds; independent seeds), measures the RMSE against the reference,
//! and writes `converge.csv` and `converge.png` (RMSE against time on log-log axes, one line per
//! setting, as Fig. 14 of Steinberg et al. 2022) into the output folder; then prints one line per
//! setting: time per sample, the RMSE reached, and the time it needs to reach the first setting's
//! final RMSE (from a power-law fit of RMSE against time), relative to the first setting's.
//!
//! Keys of `--set`: `integrator` (a plugin type), `wavelengths` (alias `spectralSamples`),
//! `maxDepth`, `rrDepth`; any other key is a scene parameter (`-D key=value`). Without
//! `--reference` the scene as given is rendered for `--reference-time` seconds first (default 4×
//! the longest budget) and kept as `reference.exr` in the output folder. With `--own-reference`
//! every setting is measured against its own converged image (`reference-K.exr`, K the setting's
//! index), rendered for `--reference-time` with that setting: the equal-RMSE time ratio of estimators
//! whose limits differ (`bdpt_plt` against `bdpt` where coherence or polarisation changes the image).
//!
//! `--spp-budgets 16,32,64` renders exactly those samples per pixel instead of filling time budgets
//! (the reference then takes `--reference-spp`, default 4× the largest), so the RMSEs do not depend on
//! the machine. `--clock cpu` measures each render by the CPU time of the process's threads
//! instead of its wall time: on a shared machine a wall time grows with everyone else's load and
//! a CPU time far less, so two settings rendered minutes apart still compare.

use crate::SceneArgs;
use anyhow::{bail, Context};
use plt_render::integrators::IntegratorSettings;
use plt_render::{RenderOptions, Scene};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

#[derive(clap::Args)]
pub struct ConvergeArgs {
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The converged image to measure against (default: render one, see --reference-time).
    #[arg(long, value_name = "REF.exr")]
    pub reference: Option<PathBuf>,
    /// A setting to vary: `key=v1,v2,…` (integrator, wavelengths, maxDepth, rrDepth, or a scene
    /// parameter); may be repeated, every combination is rendered.
    #[arg(long = "set", value_name = "KEY=V1,V2", value_parser = parse_set)]
    pub sets: Vec<(String, Vec<String>)>,
    /// Time budgets in seconds, comma-separated.
    #[arg(long, value_name = "S1,S2", default_value = "5,10,20,40", value_parser = parse_budgets)]
    pub budgets: Budgets,
    /// Seconds for the reference when none is given (default: 4× the longest budget).
    #[arg(long, value_name = "SECONDS")]
    pub reference_time: Option<f64>,
    /// Measure each setting against its own converged image, rendered with that setting.
    #[arg(long, conflicts_with = "reference")]
    pub own_reference: bool,
    /// Output folder for converge.csv, converge.png (and reference.exr).
    #[arg(short = 'o', long = "output", value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Worker threads (default: one per core).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub threads: usize,
    /// Hero wavelengths per sample unless a --set gives them.
    #[arg(long, value_name = "N", default_value_t = plt_spectrum::DEFAULT_N)]
    pub wavelengths: usize,
    /// Samples per pixel instead of time budgets, comma-separated: each render takes exactly
    /// that many, and is timed by --clock.
    #[arg(long, value_name = "N1,N2", value_parser = parse_spp_budgets, conflicts_with_all = ["budgets", "reference_time"])]
    pub spp_budgets: Option<SppBudgets>,
    /// Samples per pixel of the reference with --spp-budgets (default: 4× the largest budget).
    #[arg(long, value_name = "N", requires = "spp_budgets", value_parser = clap::value_parser!(u32).range(1..))]
    pub reference_spp: Option<u32>,
    /// How a render's time is measured: `wall` (its passes' wall time) or `cpu` (the CPU time of
    /// the process's threads during it, which other load on a shared machine changes far less).
    #[arg(long, value_enum, default_value_t = Clock::Wall)]
    pub clock: Clock,
}

/// What a render's time is measured by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Clock {
    Wall,
    Cpu,
}

impl Clock {
    /// The time axis' name.
    fn describe(self) -> &'static str {
        match self {
            Clock::Wall => "render time (s)",
            Clock::Cpu => "render CPU time (s, all threads)",
        }
    }

    /// The unit printed after a time.
    fn unit(self) -> &'static str {
        match self {
            Clock::Wall => "s",
            Clock::Cpu => "CPU s",
        }
    }

    /// Its value on the command line (`wall`, `cpu`), as clap names it.
    fn name(self) -> String {
        use clap::ValueEnum;
        self.to_possible_value()
            .map_or_else(String::new, |v| v.get_name().to_string())
    }
}

#[derive(Clone, Debug)]
pub struct SppBudgets(pub Vec<u32>);

fn parse_spp_budgets(s: &str) -> Result<SppBudgets, String> {
    positive_list(s, "sample counts").map(SppBudgets)
}

/// How long one render of the study runs: a time budget, or a sample count.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Budget {
    Seconds(f64),
    Spp(u32),
}

impl Budget {
    /// `opts` set to render this budget with `seed`.
    fn options(self, opts: &RenderOptions, seed: u64) -> RenderOptions {
        match self {
            Budget::Seconds(s) => RenderOptions {
                time_budget: Some(Duration::from_secs_f64(s)),
                seed: Some(seed),
                ..opts.clone()
            },
            // All samples at once (or the splatting integrators' own passes): no time to check.
            Budget::Spp(n) => RenderOptions {
                spp_override: Some(n),
                time_budget: None,
                pass_spp: None,
                seed: Some(seed),
                ..opts.clone()
            },
        }
    }

    fn label(self) -> String {
        match self {
            Budget::Seconds(s) => format!("{s} s"),
            Budget::Spp(n) => format!("{n} spp"),
        }
    }

    /// The budget's number, for the CSV.
    fn value(self) -> f64 {
        match self {
            Budget::Seconds(s) => s,
            Budget::Spp(n) => n as f64,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Budgets(pub Vec<f64>);

fn parse_budgets(s: &str) -> Result<Budgets, String> {
    positive_list(s, "seconds").map(Budgets)
}

/// Comma-separated positive (finite) numbers; `what` names them in the error.
fn positive_list<T>(s: &str, what: &str) -> Result<Vec<T>, String>
where
    T: std::str::FromStr + PartialOrd + Default + Copy + Into<f64>,
{
    let v: Result<Vec<T>, _> = s.split(',').map(|x| x.trim().parse::<T>()).collect();
    match v {
        Ok(v)
            if !v.is_empty()
                && v.iter()
                    .all(|b| (*b).into().is_finite() && *b > T::default()) =>
        {
            Ok(v)
        }
        _ => Err(format!(
            "expected positive {what} separated by commas, got \"{s}\""
        )),
    }
}

fn parse_set(s: &str) -> Result<(String, Vec<String>), String> {
    match s.split_once('=') {
        Some((k, v)) if !k.is_empty() && !v.is_empty() => Ok((
            k.to_string(),
            v.split(',').map(|x| x.trim().to_string()).collect(),
        )),
        _ => Err(format!("expected KEY=V1,V2,…, got \"{s}\"")),
    }
}

/// One combination of `--set` values.
#[derive(Clone, Debug)]
struct Setting(Vec<(String, String)>);

impl Setting {
    fn label(&self) -> String {
        if self.0.is_empty() {
            return "as given".into();
        }
        let v: Vec<String> = self.0.iter().map(|(k, v)| format!("{k}={v}")).collect();
        v.join(" ")
    }
}

fn combinations(sets: &[(String, Vec<String>)]) -> Vec<Setting> {
    let mut out = vec![Setting(vec![])];
    for (k, values) in sets {
        out = out
            .into_iter()
            .flat_map(|s| {
                values.iter().map(move |v| {
                    let mut s = s.clone();
                    s.0.push((k.clone(), v.clone()));
                    s
                })
            })
            .collect();
    }
    out
}

/// The scene and options of one setting.
fn build(args: &ConvergeArgs, setting: &Setting) -> anyhow::Result<(Scene, RenderOptions)> {
    let mut scene_args = args.scene.clone();
    let mut wavelengths = args.wavelengths;
    let mut depths: Vec<(&str, i32)> = Vec::new();
    for (k, v) in &setting.0 {
        match k.as_str() {
            "integrator" => scene_args.integrator = Some(v.clone()),
            "wavelengths" | "spectralSamples" => {
                wavelengths = v
                    .parse()
                    .with_context(|| format!("--set {k}={v}: expected a number"))?
            }
            "maxDepth" | "rrDepth" => depths.push((
                k.as_str(),
                v.parse()
                    .with_context(|| format!("--set {k}={v}: expected an integer"))?,
            )),
            _ => scene_args.defines.push((k.clone(), v.clone())),
        }
    }
    if !plt_render::SUPPORTED_WAVELENGTHS.contains(&wavelengths) {
        bail!(
            "wavelengths {wavelengths}: expected one of {:?}",
            plt_render::SUPPORTED_WAVELENGTHS
        );
    }
    let mut scene = crate::check::load(&scene_args)?;
    for (k, d) in depths {
        if k == "maxDepth" && (d == 0 || d < -1) {
            bail!("--set maxDepth={d}: expected -1 (unlimited) or a positive depth");
        }
        let (max, rr) = match &mut scene.integrator {
            IntegratorSettings::Path(p) => (&mut p.max_depth, &mut p.rr_depth),
            IntegratorSettings::Bdpt(b) => (&mut b.max_depth, &mut b.rr_depth),
            IntegratorSettings::BdptPlt(p) => (&mut p.bdpt.max_depth, &mut p.bdpt.rr_depth),
        };
        *(if k == "maxDepth" { max } else { rr }) = d;
    }
    let opts = RenderOptions {
        threads: args.threads,
        wavelengths,
        pass_spp: Some(1),
        ..RenderOptions::default()
    };
    Ok((scene, opts))
}

/// One render of the study.
#[derive(Clone, Copy)]
struct Point {
    time_s: f64,
    spp: u32,
    samples: u64,
    rmse: f64,
    relmse: f64,
}

/// Least-squares line through (ln t, ln rmse): (slope, intercept).
fn fit(points: &[Point]) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.rmse > 0.0 && p.time_s > 0.0)
        .map(|p| (p.time_s.ln(), p.rmse.ln()))
        .collect();
    if pts.len() < 2 {
        return None;
    }
    let n = pts.len() as f64;
    let (mx, my) = (
        pts.iter().map(|p| p.0).sum::<f64>() / n,
        pts.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    if sxx <= 0.0 {
        return None;
    }
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let slope = sxy / sxx;
    Some((slope, my - slope * mx))
}

/// Time at which the fitted line reaches `target` (None when it does not fall).
fn time_to(target: f64, line: Option<(f64, f64)>) -> Option<f64> {
    let (k, b) = line?;
    (k < -0.05).then(|| ((target.ln() - b) / k).exp())
}

/// How a time to reach a target RMSE was found.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Reach {
    /// Interpolated (log-log) between the two measured points around the target.
    Measured,
    /// Already below the target at the first budget: at most that time.
    AtMost,
    /// Beyond the measured points, from the power-law fit.
    Extrapolated,
}

impl Reach {
    fn note(self) -> &'static str {
        match self {
            Reach::Measured => "",
            Reach::AtMost => " (or less: below it at the first budget)",
            Reach::Extrapolated => " (extrapolated by the fit)",
        }
    }
}

/// When the RMSE first falls to `target`: interpolated between measured points where it does,
/// else extrapolated along the fitted power law when that falls.
fn time_to_reach(target: f64, pts: &[Point]) -> Option<(f64, Reach)> {
    match pts.iter().position(|p| p.rmse <= target) {
        Some(0) => Some((pts[0].time_s, Reach::AtMost)),
        Some(i) => {
            let (a, b) = (&pts[i - 1], &pts[i]);
            let (la, lb) = (a.rmse.ln(), b.rmse.ln());
            let f = if lb < la {
                (target.ln() - la) / (lb - la)
            } else {
                1.0
            };
            let lt = a.time_s.ln() + f * (b.time_s.ln() - a.time_s.ln());
            Some((lt.exp(), Reach::Measured))
        }
        None => time_to(target, fit(pts)).map(|t| (t, Reach::Extrapolated)),
    }
}

/// Renders the converged image of `scene` with `budget` (seed 0: the budgets use 1, 2, …) and
/// keeps it at `path`.
fn render_reference(
    scene: &Scene,
    opts: &RenderOptions,
    budget: Budget,
    path: &Path,
) -> anyhow::Result<plt_image::Image> {
    let opts = budget.options(opts, 0);
    eprintln!("reference: rendering {}", budget.label());
    let r = plt_render::render(scene, &opts, &|_| {})?;
    plt_image::write_exr(path, &r.image)?;
    eprintln!("reference: {} spp, {}", r.stats.spp, path.display());
    Ok(r.image)
}

pub fn run(args: &ConvergeArgs) -> anyhow::Result<ExitCode> {
    let dir = args.output.clone().unwrap_or_else(|| {
        let stem = args
            .scene
            .scene
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "scene".into());
        args.scene.scene.with_file_name(format!("{stem}-converge"))
    });
    std::fs::create_dir_all(&dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let settings = combinations(&args.sets);
    // Build every setting first: a bad value fails before hours of rendering.
    let built: Vec<(Scene, RenderOptions)> = settings
        .iter()
        .map(|s| build(args, s).with_context(|| format!("setting {}", s.label())))
        .collect::<anyhow::Result<_>>()?;
    let (budgets, reference_budget): (Vec<Budget>, Budget) = match &args.spp_budgets {
        Some(b) => (
            b.0.iter().map(|&n| Budget::Spp(n)).collect(),
            Budget::Spp(
                args.reference_spp
                    .unwrap_or(4 * b.0.iter().copied().max().unwrap_or(1)),
            ),
        ),
        None => (
            args.budgets.0.iter().map(|&s| Budget::Seconds(s)).collect(),
            Budget::Seconds(
                args.reference_time
                    .unwrap_or(4.0 * args.budgets.0.iter().cloned().fold(0.0, f64::max)),
            ),
        ),
    };
    let clock = args.clock;
    if clock == Clock::Cpu && crate::cpu_time::process_cpu_seconds().is_none() {
        bail!("--clock cpu: this platform does not report the process's CPU time");
    }
    let shared = match (&args.reference, args.own_reference) {
        (Some(r), _) => Some(plt_image::read_image(r)?),
        (None, true) => None,
        (None, false) => {
            let (scene, opts) = build(args, &Setting(vec![]))?;
            Some(render_reference(
                &scene,
                &opts,
                reference_budget,
                &dir.join("reference.exr"),
            )?)
        }
    };
    let mut results: Vec<Vec<Point>> = Vec::new();
    for (si, ((scene, opts), setting)) in built.iter().zip(&settings).enumerate() {
        let own;
        let reference = match &shared {
            Some(r) => r,
            None => {
                eprintln!("{}: its own reference", setting.label());
                own = render_reference(
                    scene,
                    opts,
                    reference_budget,
                    &dir.join(format!("reference-{si}.exr")),
                )?;
                &own
            }
        };
        let mut points = Vec::new();
        for (bi, budget) in budgets.iter().enumerate() {
            let opts = budget.options(opts, 1 + (si * budgets.len() + bi) as u64);
            let cpu0 = crate::cpu_time::process_cpu_seconds();
            let r = plt_render::render(scene, &opts, &|_| {})?;
            let time_s = match (clock, cpu0, crate::cpu_time::process_cpu_seconds()) {
                (Clock::Cpu, Some(a), Some(b)) => b - a,
                _ => r.stats.pass_time.as_secs_f64(),
            };
            let st = plt_image::compare(&r.image, reference).with_context(|| {
                format!(
                    "setting {}: the reference does not fit the render",
                    setting.label()
                )
            })?;
            let p = Point {
                time_s,
                spp: r.stats.spp,
                samples: r.stats.samples,
                rmse: st.rmse,
                relmse: st.relmse,
            };
            eprintln!(
                "{}: budget {}: {:.2} {}, {} spp, RMSE {:.5}",
                setting.label(),
                budget.label(),
                p.time_s,
                clock.unit(),
                p.spp,
                p.rmse
            );
            points.push(p);
        }
        results.push(points);
    }
    let csv = dir.join("converge.csv");
    write_csv(&csv, &settings, &budgets, clock, &results)?;
    let png = dir.join("converge.png");
    crate::plot::rmse_vs_time(
        &png,
        &format!("{}: RMSE vs render time", title_of(&args.scene.scene)),
        clock.describe(),
        &settings
            .iter()
            .zip(&results)
            .map(|(s, pts)| (s.label(), pts.iter().map(|p| (p.time_s, p.rmse)).collect()))
            .collect::<Vec<_>>(),
    )?;
    // Summaries: the target is the first setting's RMSE at its longest budget.
    let target = results[0].last().map(|p| p.rmse).unwrap_or(0.0);
    let t_first = time_to_reach(target, &results[0]).map(|(t, _)| t);
    for (setting, pts) in settings.iter().zip(&results) {
        let line = fit(pts);
        let last = pts.last().expect("at least one budget");
        let (time, samples, spp) = pts.iter().fold((0.0, 0u64, 0u64), |a, p| {
            (a.0 + p.time_s, a.1 + p.samples, a.2 + p.spp as u64)
        });
        let reach = match (time_to_reach(target, pts), t_first) {
            (Some((t, how)), Some(t0)) => format!(
                "reaches RMSE {target:.4} in {t:.2} {}{} = {:.2}x the first setting's time",
                clock.unit(),
                how.note(),
                t / t0
            ),
            _ => {
                format!("does not reach RMSE {target:.4} (no point below it, and no falling trend)")
            }
        };
        println!(
            "{}: {:.3} us/sample, {:.4} {u}/spp, RMSE {:.4} at {:.1} {u} ({} spp), slope {}; {reach}",
            setting.label(),
            time * 1e6 / samples.max(1) as f64,
            time / spp.max(1) as f64,
            last.rmse,
            last.time_s,
            last.spp,
            line.map_or("n/a".into(), |(k, _)| format!("{k:.2}")),
            u = clock.unit(),
        );
    }
    println!("{}\n{}", csv.display(), png.display());
    Ok(ExitCode::SUCCESS)
}

/// The scene's folder and file name (`cornell-box/cornell-box.xml`): the plot's title.
fn title_of(scene: &Path) -> String {
    let parts: Vec<_> = scene.iter().collect();
    let tail: PathBuf = parts[parts.len().saturating_sub(2)..].iter().collect();
    tail.display().to_string()
}

/// One row per render: the budget (`budget_s` seconds or `budget_spp` samples per pixel), the
/// time it took by `clock` (named in the last column), and what it reached.
fn write_csv(
    path: &Path,
    settings: &[Setting],
    budgets: &[Budget],
    clock: Clock,
    results: &[Vec<Point>],
) -> anyhow::Result<()> {
    let unit = match budgets.first() {
        Some(Budget::Spp(_)) => "spp",
        _ => "s",
    };
    let mut text = format!("setting,budget_{unit},time_s,spp,samples,rmse,relmse,clock\n");
    for (s, pts) in settings.iter().zip(results) {
        for (b, p) in budgets.iter().zip(pts) {
            text.push_str(&format!(
                "\"{}\",{},{:.4},{},{},{:.6e},{:.6e},{}\n",
                s.label(),
                b.value(),
                p.time_s,
                p.spp,
                p.samples,
                p.rmse,
                p.relmse,
                clock.name()
            ));
        }
    }
    let tmp = path.with_extension("csv.tmp");
    let mut f =
        std::fs::File::create(&tmp).with_context(|| format!("cannot write {}", tmp.display()))?;
    f.write_all(text.as_bytes())
        .and_then(|_| f.sync_all())
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_are_every_combination_in_order() {
        let c = combinations(&[
            ("integrator".into(), vec!["path".into(), "bdpt".into()]),
            ("maxDepth".into(), vec!["2".into(), "8".into()]),
        ]);
        let labels: Vec<String> = c.iter().map(Setting::label).collect();
        assert_eq!(
            labels,
            [
                "integrator=path maxDepth=2",
                "integrator=path maxDepth=8",
                "integrator=bdpt maxDepth=2",
                "integrator=bdpt maxDepth=8"
            ]
        );
        assert_eq!(combinations(&[])[0].label(), "as given");
    }

    /// RMSE = c·t^(−½) is fitted exactly, and the time to a target follows; a flat (biased) curve
    /// never reaches it.
    #[test]
    fn power_law_fit_and_time_to_target() {
        let pts: Vec<Point> = [1.0, 2.0, 4.0, 8.0]
            .iter()
            .map(|t: &f64| Point {
                time_s: *t,
                spp: 1,
                samples: 1,
                rmse: 0.1 / t.sqrt(),
                relmse: 0.0,
            })
            .collect();
        let (k, _) = fit(&pts).unwrap();
        assert!((k + 0.5).abs() < 1e-9);
        let t = time_to(0.1 / 4.0, fit(&pts)).unwrap();
        assert!((t - 16.0).abs() < 1e-6, "{t}");
        let flat: Vec<Point> = pts.iter().map(|p| Point { rmse: 0.05, ..*p }).collect();
        assert_eq!(time_to(0.01, fit(&flat)), None);
        // measured crossing between 2 s and 4 s, interpolated on the log-log line
        let (t, how) = time_to_reach(0.1 / 3.0_f64.sqrt(), &pts).unwrap();
        assert_eq!(how, Reach::Measured);
        assert!((t - 3.0).abs() < 1e-9, "{t}");
        assert_eq!(time_to_reach(0.2, &pts), Some((1.0, Reach::AtMost)));
        assert_eq!(time_to_reach(0.025, &pts).unwrap().1, Reach::Extrapolated);
        assert_eq!(time_to_reach(0.01, &flat), None);
    }
}
