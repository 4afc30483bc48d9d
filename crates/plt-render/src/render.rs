//! [`render`]: the entry point. Instantiates the scene's integrator for the chosen light state and
//! number of hero wavelengths (in one place, [`with_wavelengths!`]), renders the crop window in
//! tiles in parallel and in passes of samples, merges everything deterministically into an
//! [`Accumulation`] (sums and weights) and develops XYZ into linear sRGB.
//!
//! Determinism: a sample's value depends only on (pixel, sample index, seed); tiles write into
//! their own padded blocks and splat lists, which are merged in tile order (splats by bands, see
//! [`SplatFilm`]); so the image is bit-identical for any number of threads. Integrators that
//! splat (bdpt) render in passes of [`SPLAT_PASS_SPP`] samples over chunks of [`TILE_CHUNK`] tiles,
//! which bounds the memory of the splat lists independently of the film size and sample count.
//!
//! Passes: a render is a sequence of passes over the whole window, each adding the next sample
//! indices. [`render_resumable`] stops starting passes when a time budget would be exceeded
//! ([`budget_allows_next_pass`]), hands the running [`Accumulation`] to a callback after each pass
//! (checkpoints) and continues a stored one with the following sample indices: a resumed render
//! with the same pass size is bit-identical to an uninterrupted one.

use crate::accumulation::{Accumulation, SampleRange};
use crate::films::Splat;
use crate::integrators::bdpt::Bdpt;
use crate::integrators::path::PathIntegrator;
use crate::integrators::{CameraSample, Counters, Integrator, IntegratorSettings, SampleSink};
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use crate::tiles::{tiles, Progress, Tile};
use anyhow::bail;
use glam::Vec2;
use plt_geometry::Ray;
use plt_image::Image;
use plt_spectrum::SampledWavelengths;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Numbers of hero wavelengths per sample that [`render`] supports.
pub const SUPPORTED_WAVELENGTHS: &[usize] = &[1, 2, 4, 8, 16];

/// Samples per pixel per pass of a splatting integrator.
pub const SPLAT_PASS_SPP: u32 = 16;
/// Tiles rendered in parallel before their splats are merged.
pub const TILE_CHUNK: usize = 64;

/// Calls `$f::<N>($args…)` for the runtime wavelength count `$n` (one of
/// [`SUPPORTED_WAVELENGTHS`]): every monomorphised instance of the renderer is generated here.
macro_rules! with_wavelengths {
    ($n:expr, $f:ident($($arg:expr),*)) => {
        match $n {
            1 => Ok($f::<1>($($arg),*)),
            2 => Ok($f::<2>($($arg),*)),
            4 => Ok($f::<4>($($arg),*)),
            8 => Ok($f::<8>($($arg),*)),
            16 => Ok($f::<16>($($arg),*)),
            n => Err(anyhow::anyhow!(
                "{n} wavelengths per sample are not supported (choose one of {SUPPORTED_WAVELENGTHS:?})"
            )),
        }
    };
}

/// How to render (everything the command line can override).
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Samples per pixel instead of the sampler's `sampleCount`. With a time budget: the most
    /// samples per pixel (none: as many as the budget allows).
    pub spp_override: Option<u32>,
    /// Seed instead of the sampler's `seed`.
    pub seed: Option<u64>,
    /// Worker threads; 0 = one per core.
    pub threads: usize,
    /// Hero wavelengths per camera sample (one of [`SUPPORTED_WAVELENGTHS`]).
    pub wavelengths: usize,
    /// Tile edge in pixels.
    pub tile_size: u32,
    /// bdpt: write per-strategy layers for paths of up to this many segments (0 = none).
    pub strategy_layers: u32,
    /// Samples per pixel per pass (none: all at once, [`SPLAT_PASS_SPP`] for splatting integrators).
    pub pass_spp: Option<u32>,
    /// Render whole passes until this much time is spent (see [`budget_allows_next_pass`]).
    pub time_budget: Option<Duration>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            spp_override: None,
            seed: None,
            threads: 0,
            wavelengths: plt_spectrum::DEFAULT_N,
            tile_size: 16,
            strategy_layers: 0,
            pass_spp: None,
            time_budget: None,
        }
    }
}

/// Timing and throughput of a render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderStats {
    pub wall_time: Duration,
    /// Camera samples per second (all pixels, all threads).
    pub samples_per_sec: f64,
    /// Camera, bounce, connection and shadow rays per second.
    pub rays_per_sec: f64,
    /// Camera samples and rays of this run (not of a resumed part).
    pub samples: u64,
    pub rays: u64,
    /// Samples and splats dropped because their value was NaN or infinite.
    pub nonfinite_samples: u64,
    /// Samples per pixel in the image (a resumed part included).
    pub spp: u32,
    pub threads: usize,
    /// Passes of this run, the longest of them and the time spent in them.
    pub passes: u32,
    pub longest_pass: Duration,
    pub pass_time: Duration,
}

/// A rendered image (linear sRGB, the crop window's size, 3 channels), the integrator's extra
/// layers (name, image), the sums they were developed from, and the statistics.
#[derive(Clone, Debug)]
pub struct RenderResult {
    pub image: Image,
    pub layers: Vec<(String, Image)>,
    pub accumulation: Accumulation,
    pub stats: RenderStats,
}

/// After a pass: what the callback of [`render_resumable`] is told besides the sums.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PassInfo {
    /// Passes of this run so far.
    pub passes: u32,
    /// Time since this run's first pass began.
    pub elapsed: Duration,
}

/// Whether a time-budgeted render starts another pass: always the first; afterwards only when the
/// last pass, taken as the estimate of the next, still fits into the budget. So the render ends
/// within one pass of the budget on either side: it stops short by less than the last pass, and it
/// overruns only by how much the next pass takes longer than the last.
pub fn budget_allows_next_pass(
    budget: Duration,
    elapsed: Duration,
    last_pass: Duration,
    passes_done: u32,
) -> bool {
    passes_done == 0 || elapsed + last_pass <= budget
}

/// The callback [`render_resumable`] calls between passes with the running sums.
pub type AfterPass<'a> = &'a mut (dyn FnMut(&Accumulation, &PassInfo) -> anyhow::Result<()> + Send);

/// Renders `scene`. `progress` is called (from worker threads) after each finished tile.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: &(dyn Fn(Progress) + Sync),
) -> anyhow::Result<RenderResult> {
    render_resumable(scene, opts, None, progress, &mut |_, _| Ok(()))
}

/// Renders `scene` in passes, continuing `resume` (a render of the same scene and settings, see
/// [`crate::checkpoint`]) when given: its seed and sample-block length, from its next sample index
/// up to the requested spp. `after_pass` is called between passes (one at a time) with the running
/// sums; an error from it ends the render with that error.
pub fn render_resumable(
    scene: &Scene,
    opts: &RenderOptions,
    resume: Option<Accumulation>,
    progress: &(dyn Fn(Progress) + Sync),
    after_pass: AfterPass,
) -> anyhow::Result<RenderResult> {
    let spp = opts.spp_override.unwrap_or(scene.sampler.sample_count);
    anyhow::ensure!(
        spp >= 1,
        "the number of samples per pixel must be at least 1"
    );
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()?;
    let threads = pool.current_num_threads();
    let start = Instant::now();
    let job = Job {
        scene,
        opts,
        progress,
    };
    let (acc, counters, passes) =
        pool.install(|| with_wavelengths!(opts.wavelengths, render_n(&job, resume, after_pass)))??;
    let wall_time = start.elapsed();
    let secs = wall_time.as_secs_f64().max(1e-9);
    let (image, layers) = acc.develop_all();
    Ok(RenderResult {
        image,
        layers,
        stats: RenderStats {
            wall_time,
            samples_per_sec: counters.samples as f64 / secs,
            rays_per_sec: counters.rays as f64 / secs,
            samples: counters.samples,
            rays: counters.rays,
            nonfinite_samples: counters.nonfinite,
            spp: acc.spp().min(u32::MAX as u64) as u32,
            threads,
            passes: passes.passes,
            longest_pass: passes.longest,
            pass_time: passes.total,
        },
        accumulation: acc,
    })
}

/// The inputs every instance of the renderer shares.
struct Job<'a> {
    scene: &'a Scene,
    opts: &'a RenderOptions,
    progress: &'a (dyn Fn(Progress) + Sync),
}

#[derive(Default)]
struct PassTimes {
    passes: u32,
    longest: Duration,
    total: Duration,
}

type Rendered = anyhow::Result<(Accumulation, Counters, PassTimes)>;

/// The scene's integrator with `N` wavelengths.
fn render_n<const N: usize>(
    job: &Job,
    resume: Option<Accumulation>,
    after_pass: AfterPass,
) -> Rendered {
    match job.scene.integrator {
        IntegratorSettings::Path(p) => {
            render_with::<PathIntegrator, N>(&PathIntegrator::new(p), job, resume, after_pass)
        }
        IntegratorSettings::Bdpt(mut b) => {
            b.strategy_layers = job.opts.strategy_layers as i32;
            render_with::<Bdpt, N>(&Bdpt::new(b), job, resume, after_pass)
        }
        IntegratorSettings::BdptPlt(mut p) => {
            p.bdpt.strategy_layers = job.opts.strategy_layers as i32;
            render_with::<Bdpt, N>(&Bdpt::new_plt(p, job.scene), job, resume, after_pass)
        }
    }
}

/// What one tile pass produces.
struct TileOutput {
    block: crate::films::ImageBlock,
    splats: Vec<Splat>,
    counters: Counters,
}

/// Checks that `acc` can be continued by this integrator on this film.
fn check_resumable(
    acc: &Accumulation,
    names: &[String],
    splatting: bool,
    job: &Job,
) -> anyhow::Result<SampleRange> {
    let crop = job.scene.film.crop;
    if (acc.width(), acc.height()) != (crop.width, crop.height) {
        bail!(
            "it is {}x{}, the scene's film {}x{}",
            acc.width(),
            acc.height(),
            crop.width,
            crop.height
        );
    }
    if acc.names != names || acc.splatting() != splatting {
        bail!(
            "its layers ({:?}, splat film {}) are not this integrator's ({:?}, splat film {})",
            acc.names,
            acc.splatting(),
            names,
            splatting
        );
    }
    let [range] = acc.ranges[..] else {
        bail!(
            "it merges {} renders; only a single render can be continued",
            acc.ranges.len()
        );
    };
    if let Some(seed) = job.opts.seed {
        if seed != range.seed {
            bail!(
                "it was rendered with seed {}, not --seed {seed}",
                range.seed
            );
        }
    }
    Ok(range)
}

/// Renders with integrator `I`.
fn render_with<I: Integrator<N>, const N: usize>(
    integrator: &I,
    job: &Job,
    resume: Option<Accumulation>,
    after_pass: AfterPass,
) -> Rendered {
    let (scene, opts) = (job.scene, job.opts);
    let film = &scene.film;
    let crop = film.crop;
    let filter = &film.filter;
    // the filter tabulated once per render (a few µs): the splats' weights are table lookups
    let table = crate::rfilters::FilterTable::new(filter);
    let table = &table;
    let names = integrator.layers();
    let nl = names.len();
    let splatting = integrator.splats();
    let requested = opts.spp_override.unwrap_or(scene.sampler.sample_count);
    // The last sample index (exclusive): with a time budget only an explicit --spp limits it.
    let target = match (opts.time_budget, opts.spp_override) {
        (Some(_), None) => u32::MAX,
        _ => requested,
    };
    let range = match &resume {
        Some(acc) => check_resumable(acc, &names, splatting, job)
            .map_err(|e| anyhow::anyhow!("cannot continue the stored render: {e}"))?,
        None => SampleRange {
            seed: opts.seed.unwrap_or(scene.sampler.seed),
            block: requested,
            start: 0,
            end: 0,
        },
    };
    let pass = opts
        .pass_spp
        .unwrap_or(if splatting { SPLAT_PASS_SPP } else { target })
        .clamp(1, target.max(1));
    let border = filter.radius().ceil() as u32 + 1;
    let mut est = crate::memory::estimate(
        crop.width,
        crop.height,
        nl,
        splatting,
        opts.tile_size,
        border,
        TILE_CHUNK as u64,
        if splatting {
            (opts.tile_size as u64).pow(2) * pass as u64 * 8
        } else {
            0
        },
    );
    est.geometry = scene.geometry.memory_bytes();
    crate::memory::check(
        &est,
        crop.width,
        crop.height,
        crate::memory::available_bytes(),
    )?;
    let mut acc = match resume {
        Some(acc) => acc,
        None => Accumulation::empty(crop.width, crop.height, names, splatting, filter, range),
    };
    let (seed, block) = (range.seed, range.block);
    let crop_origin = Vec2::new(crop.x as f32, crop.y as f32);
    // Ray differentials shrink with the requested sample count, as Mitsuba 0.6 scales them (1/√spp).
    let diff_scale = 1.0 / (requested.max(1) as f32).sqrt();

    let render_tile = |t: &Tile, samples: std::ops::Range<u32>| -> TileOutput {
        let mut block_img =
            crate::films::ImageBlock::padded(t.x as i32, t.y as i32, t.width, t.height, filter, nl);
        let mut splats = Vec::new();
        let mut c = Counters::default();
        let mut scratch = integrator.scratch();
        let mut pixel = vec![[0.0f32; 3]; 1 + nl];
        for y in t.y..t.y + t.height {
            for x in t.x..t.x + t.width {
                let (fx, fy) = (x + crop.x, y + crop.y);
                // one sampler per pixel: its per-dimension scrambles are computed once, not per sample
                let mut s = PixelSampler::for_pixel(fx, fy, block, seed);
                for i in samples.clone() {
                    s.start(i);
                    let u_film = s.next_2d();
                    let u_lens = s.next_2d();
                    let u_lambda = s.next_1d();
                    let film_pos = Vec2::new(fx as f32, fy as f32) + u_film;
                    let cr = scene.camera.generate_ray(film_pos, u_lens);
                    let cs = CameraSample {
                        film: film_pos,
                        ray: Ray {
                            o: cr.o + cr.d * cr.t_min,
                            d: cr.d,
                            t_max: cr.t_max - cr.t_min,
                        },
                        lens: cr.o,
                        wl: SampledWavelengths::<N>::sample_visible(u_lambda),
                        diff_scale,
                    };
                    pixel.iter_mut().for_each(|p| *p = [0.0; 3]);
                    let mut sink = SampleSink::new(&cs.wl, &mut pixel, &mut splats, crop_origin);
                    integrator.sample(scene, &cs, &mut s, &mut scratch, &mut sink, &mut c);
                    c.nonfinite += sink.nonfinite;
                    let alpha = sink.alpha;
                    c.samples += 1;
                    if !block_img.splat(table, film_pos - crop_origin, &pixel, alpha) {
                        c.nonfinite += 1;
                    }
                }
            }
        }
        TileOutput {
            block: block_img,
            splats,
            counters: c,
        }
    };

    let list = tiles(crop.width, crop.height, opts.tile_size);
    let first = range.end;
    let passes_planned = if target == u32::MAX {
        None
    } else {
        Some(target.saturating_sub(first).div_ceil(pass) as usize)
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut counters = Counters::default();
    let mut times = PassTimes::default();
    let mut last_pass = Duration::ZERO;
    let t0 = Instant::now();
    let mut next = first;
    while next < target {
        if let Some(budget) = opts.time_budget {
            if !budget_allows_next_pass(budget, t0.elapsed(), last_pass, times.passes) {
                break;
            }
        }
        let pass_start = Instant::now();
        let samples = next..next.saturating_add(pass).min(target);
        let spp_before = acc.spp();
        for chunk in list.chunks(TILE_CHUNK) {
            let outputs: Vec<TileOutput> = chunk
                .par_iter()
                .map(|t| {
                    let out = render_tile(t, samples.clone());
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    (job.progress)(Progress {
                        tiles_done: d,
                        tiles_total: list.len()
                            * passes_planned.unwrap_or(times.passes as usize + 1),
                        spp_done: spp_before,
                        spp_target: passes_planned.map(|_| target),
                        pass: times.passes + 1,
                        passes: passes_planned.map(|n| n as u32),
                        elapsed: t0.elapsed(),
                        time_budget: opts.time_budget,
                    });
                    out
                })
                .collect();
            let mut splat_lists = Vec::with_capacity(outputs.len());
            for o in outputs {
                acc.film.merge(&o.block);
                counters += o.counters;
                splat_lists.push(o.splats);
            }
            if splatting {
                acc.splats.apply(table, &splat_lists);
            }
        }
        acc.ranges[0].end = samples.end;
        next = samples.end;
        last_pass = pass_start.elapsed();
        times.passes += 1;
        times.longest = times.longest.max(last_pass);
        times.total = t0.elapsed();
        after_pass(
            &acc,
            &PassInfo {
                passes: times.passes,
                elapsed: times.total,
            },
        )?;
    }
    Ok((acc, counters, times))
}

#[cfg(test)]
mod passes_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scenes::{cornell_xml, furnace_xml};
    use std::path::Path;

    fn scene(xml: &str) -> Scene {
        let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
        Scene::build(&tree).unwrap()
    }

    fn opts(threads: usize) -> RenderOptions {
        RenderOptions {
            threads,
            tile_size: 8,
            ..Default::default()
        }
    }

    fn luminance(px: &[f32]) -> f64 {
        plt_spectrum::linear_srgb_to_xyz([px[0], px[1], px[2]])[1] as f64
    }

    /// White furnace: inside a closed sphere with diffuse albedo ρ emitting Le everywhere, the
    /// radiance is Le (1 + ρ + ρ² + …) = Le / (1 − ρ) in every direction. With an equal-energy Le
    /// (Y = Le): ρ = 0.5, Le = 1 → Y = 2; ρ = 0.8 (long paths, Russian roulette active), Le = 0.5 → 2.5.
    ///
    /// Tolerance from the measured noise: all 256 pixels share the expectation, so their spread
    /// estimates the per-pixel standard deviation σ and the image mean has standard error σ/√256;
    /// the mean must be within 5 standard errors (+ 0.1 % for f32 accumulation), every pixel within
    /// 6σ, and σ itself must be small (a biased or broken estimator is usually also noisy).
    #[test]
    fn white_furnace_converges_to_le_over_one_minus_albedo() {
        for (albedo, le) in [(0.5f32, 1.0f32), (0.8, 0.5)] {
            let s = scene(&furnace_xml(16, 64, albedo, le));
            let r = render(&s, &opts(2), &|_| {}).unwrap();
            let ys: Vec<f64> = r.image.data.chunks_exact(3).map(luminance).collect();
            let n = ys.len() as f64;
            let mean = ys.iter().sum::<f64>() / n;
            let sigma = (ys.iter().map(|y| (y - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let expect = le as f64 / (1.0 - albedo as f64);
            eprintln!("white furnace ρ = {albedo}: mean Y {mean:.5} (expected {expect}), per-pixel σ {sigma:.5}");
            assert!(
                (mean - expect).abs() < 5.0 * sigma / n.sqrt() + 1e-3 * expect,
                "ρ = {albedo}: mean Y {mean} vs {expect} (σ = {sigma})"
            );
            assert!(
                sigma < 0.1 * expect,
                "ρ = {albedo}: per-pixel σ {sigma} is too large"
            );
            for y in &ys {
                assert!(
                    (y - expect).abs() < 6.0 * sigma + 1e-3,
                    "ρ = {albedo}: pixel Y {y}"
                );
            }
        }
    }

    /// Same scene, seed and spp with 1 and 2 threads: bit-identical images (gaussian filter, so
    /// samples splat across tile borders).
    #[test]
    fn images_are_identical_for_any_thread_count() {
        let s = scene(&cornell_xml(24, 20, 4, "gaussian"));
        let a = render(&s, &opts(1), &|_| {}).unwrap();
        let b = render(&s, &opts(2), &|_| {}).unwrap();
        assert_eq!(a.image.data.len(), 24 * 20 * 3);
        assert!(a
            .image
            .data
            .iter()
            .zip(&b.image.data)
            .all(|(x, y)| x.to_bits() == y.to_bits()));
        // A different seed gives a different image (the seed is honoured).
        let c = render(
            &s,
            &RenderOptions {
                seed: Some(7),
                ..opts(2)
            },
            &|_| {},
        )
        .unwrap();
        assert_ne!(a.image.data, c.image.data);
    }

    /// The Cornell-like box: every pixel finite, the light directly visible where the camera
    /// projects its centre, the red wall on the LEFT and the green wall on the right (Mitsuba's
    /// camera frame; a mirrored camera swaps them), and the statistics count rays and samples.
    #[test]
    fn cornell_box_renders_with_light_visible_and_walls_not_mirrored() {
        let (w, h) = (32u32, 32u32);
        let s = scene(&cornell_xml(w, h, 8, "tent"));
        let progress_calls = std::sync::atomic::AtomicUsize::new(0);
        let r = render(&s, &opts(2), &|p| {
            assert!(p.tiles_done <= p.tiles_total);
            progress_calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        })
        .unwrap();
        let img = &r.image;
        assert!(img.data.iter().all(|v| v.is_finite()), "non-finite pixel");
        assert_eq!(r.stats.nonfinite_samples, 0);
        assert_eq!(r.stats.samples, (w * h * 8) as u64);
        assert!(
            r.stats.rays > r.stats.samples,
            "bounce and shadow rays are counted"
        );
        assert_eq!(progress_calls.into_inner(), 16);
        let px = |x: u32, y: u32| &img.data[((y * w + x) * 3) as usize..][..3];
        let light = s.camera.project(glam::Vec3::new(0.0, 1.98, 0.0)).unwrap();
        let l = luminance(px(light.x as u32, light.y as u32));
        let mean = img.data.chunks_exact(3).map(luminance).sum::<f64>() / (w * h) as f64;
        assert!(l > 5.0 * mean, "light pixel Y {l}, image mean {mean}");
        // Left and right walls: the 3 outermost columns of the middle rows.
        let (mut left, mut right) = ([0.0f64; 3], [0.0f64; 3]);
        for y in 12..20 {
            for x in 0..3 {
                for c in 0..3 {
                    left[c] += px(x, y)[c] as f64;
                    right[c] += px(w - 1 - x, y)[c] as f64;
                }
            }
        }
        assert!(left[0] > 2.0 * left[1], "left wall is not red: {left:?}");
        assert!(
            right[1] > 1.5 * right[0],
            "right wall is not green: {right:?}"
        );
    }

    #[test]
    fn unsupported_wavelength_count_is_an_error() {
        let s = scene(&cornell_xml(4, 4, 1, "box"));
        let e = render(
            &s,
            &RenderOptions {
                wavelengths: 3,
                ..opts(1)
            },
            &|_| {},
        )
        .unwrap_err();
        assert!(e.to_string().contains("wavelengths"), "{e}");
    }

    /// Every plugin plt lacks is listed in one error, each with its line.
    #[test]
    fn all_unsupported_plugins_reported_at_once() {
        let xml = r#"<scene version="0.6.0">
            <integrator type="photonmapper"/>
            <sensor type="perspective"><film type="hdrfilm"/></sensor>
            <shape type="sphere"><bsdf type="irawan"/></shape>
            <shape type="sphere"><bsdf type="diffuse"/></shape>
            <medium type="homogeneous" id="unused"/>
        </scene>"#;
        let tree = plt_xml::load_str(xml, Path::new("bad.xml"), &Default::default()).unwrap();
        let e = Scene::build(&tree).err().expect("must fail").to_string();
        assert!(e.contains("2 plugins"), "{e}");
        assert!(
            e.contains("bad.xml:2:") && e.contains("integrator type \"photonmapper\""),
            "{e}"
        );
        assert!(
            e.contains("bad.xml:4:") && e.contains("bsdf type \"irawan\""),
            "{e}"
        );
        assert!(
            !e.contains("homogeneous"),
            "an unused medium is only a warning: {e}"
        );
    }

    /// A misspelt parameter becomes a warning naming it and its line.
    #[test]
    fn unused_properties_are_warned() {
        let xml = r#"<scene version="0.6.0">
            <sensor type="perspective"><float name="fvo" value="30"/></sensor>
            <shape type="sphere"><bsdf type="diffuse"><float name="reflectnce" value="0.3"/></bsdf></shape>
        </scene>"#;
        let tree = plt_xml::load_str(xml, Path::new("typo.xml"), &Default::default()).unwrap();
        let s = Scene::build(&tree).unwrap();
        let w = s.warnings.join("\n");
        assert!(w.contains("typo.xml:2:") && w.contains("fvo"), "{w}");
        assert!(w.contains("typo.xml:3:") && w.contains("reflectnce"), "{w}");
    }

    /// Bad film and sensor parameters are errors naming the problem, not panics.
    #[test]
    fn bad_film_and_sensor_parameters_are_errors() {
        let base = cornell_xml(16, 16, 1, "box");
        let cases = [
            (
                base.replace(
                    r#"<rfilter type="box"/>"#,
                    r#"<rfilter type="box"/><integer name="cropOffsetX" value="10"/><integer name="cropWidth" value="8"/>"#,
                ),
                "crop window",
            ),
            (base.replace(r#"value="19.5""#, r#"value="-3""#), "fov"),
            (base.replace(r#"<rfilter type="box"/>"#, r#"<rfilter type="blackman"/>"#), "blackman"),
            (
                base.replace(r#"<sensor type="perspective">"#, r#"<sensor type="thinlens">"#),
                "apertureRadius",
            ),
        ];
        for (xml, needle) in cases {
            let tree = plt_xml::load_str(&xml, Path::new("bad.xml"), &Default::default()).unwrap();
            let e = Scene::build(&tree).err().expect("must fail").to_string();
            assert!(e.contains(needle), "expected {needle:?} in: {e}");
        }
    }

    /// The crop window renders only its pixels, identical to the same pixels of the full render.
    #[test]
    fn crop_window_matches_full_render() {
        let full_xml = cornell_xml(16, 16, 2, "box");
        let crop_xml = full_xml.replace(
            r#"<rfilter type="box"/>"#,
            r#"<rfilter type="box"/><integer name="cropOffsetX" value="4"/><integer name="cropOffsetY" value="6"/>
               <integer name="cropWidth" value="8"/><integer name="cropHeight" value="5"/>"#,
        );
        let full = render(&scene(&full_xml), &opts(1), &|_| {}).unwrap().image;
        let crop = render(&scene(&crop_xml), &opts(1), &|_| {}).unwrap().image;
        assert_eq!((crop.width, crop.height), (8, 5));
        for y in 0..5 {
            for x in 0..8 {
                for c in 0..3 {
                    let a = crop.data[(y * 8 + x) * 3 + c];
                    let b = full.data[((y + 6) * 16 + x + 4) * 3 + c];
                    assert_eq!(a.to_bits(), b.to_bits(), "({x}, {y})");
                }
            }
        }
    }
}
