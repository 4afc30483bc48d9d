//! [`render`]: the entry point. Instantiates the scene's integrator for the chosen light state and
//! number of hero wavelengths (in one place, [`with_wavelengths!`]), renders the crop window in
//! tiles in parallel, merges everything deterministically and develops XYZ into linear sRGB.
//!
//! Determinism: a sample's value depends only on (pixel, sample index, seed); tiles write into
//! their own padded blocks and splat lists, which are merged in tile order (splats by bands, see
//! [`SplatFilm`]); so the image is bit-identical for any number of threads. Integrators that
//! splat (bdpt) render in passes of [`SPLAT_PASS_SPP`] samples over chunks of [`TILE_CHUNK`] tiles,
//! which bounds the memory of the splat lists independently of the film size and sample count.

use crate::films::{ImageBlock, Splat, SplatFilm};
use crate::integrators::bdpt::Bdpt;
use crate::integrators::path::PathIntegrator;
use crate::integrators::{CameraSample, Counters, Integrator, IntegratorSettings, SampleSink};
use crate::light_state::Radiometric;
use crate::sampler::PixelSampler;
use crate::scene::Scene;
use crate::tiles::{tiles, Progress, Tile};
use glam::Vec2;
use plt_geometry::Ray;
use plt_image::Image;
use plt_spectrum::{xyz_to_linear_srgb, SampledWavelengths};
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
    /// Samples per pixel instead of the sampler's `sampleCount`.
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
    pub samples: u64,
    pub rays: u64,
    /// Samples and splats dropped because their value was NaN or infinite.
    pub nonfinite_samples: u64,
    pub spp: u32,
    pub threads: usize,
}

/// A rendered image (linear sRGB, the crop window's size, 3 channels), the integrator's extra
/// layers (name, image), and the statistics.
#[derive(Clone, Debug)]
pub struct RenderResult {
    pub image: Image,
    pub layers: Vec<(String, Image)>,
    pub stats: RenderStats,
}

/// The developed film: the filtered camera-sample images and the splat film, per layer.
struct Developed {
    block: ImageBlock,
    splats: SplatFilm,
    names: Vec<String>,
}

/// Renders `scene`. `progress` is called (from worker threads) after each finished tile.
pub fn render(
    scene: &Scene,
    opts: &RenderOptions,
    progress: &(dyn Fn(Progress) + Sync),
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
    let (dev, counters) =
        pool.install(|| with_wavelengths!(opts.wavelengths, render_n(scene, opts, spp, progress)))?;
    let wall_time = start.elapsed();
    let secs = wall_time.as_secs_f64().max(1e-9);
    let develop = |layer: usize| -> anyhow::Result<Image> {
        let mut pix = dev.block.develop(layer);
        if dev.splats.width > 0 {
            for (a, b) in pix
                .iter_mut()
                .zip(dev.splats.develop(layer, 1.0 / spp as f32))
            {
                a[0] += b[0];
                a[1] += b[1];
                a[2] += b[2];
            }
        }
        let mut data = Vec::with_capacity(pix.len() * 3);
        for a in &pix {
            data.extend_from_slice(&xyz_to_linear_srgb(*a));
        }
        Image::from_data(dev.block.width as usize, dev.block.height as usize, 3, data)
    };
    let image = develop(0)?;
    let mut layers = Vec::with_capacity(dev.names.len());
    for (i, name) in dev.names.iter().enumerate() {
        layers.push((name.clone(), develop(1 + i)?));
    }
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
            spp,
            threads,
        },
    })
}

/// The scene's integrator with `N` wavelengths (the radiometric light state).
fn render_n<const N: usize>(
    scene: &Scene,
    opts: &RenderOptions,
    spp: u32,
    progress: &(dyn Fn(Progress) + Sync),
) -> (Developed, Counters) {
    match scene.integrator {
        IntegratorSettings::Path(p) => render_with(
            &PathIntegrator::<Radiometric<N>>::new(p),
            scene,
            opts,
            spp,
            progress,
        ),
        IntegratorSettings::Bdpt(mut b) => {
            b.strategy_layers = opts.strategy_layers as i32;
            render_with::<Bdpt, N>(&Bdpt::new(b), scene, opts, spp, progress)
        }
    }
}

/// What one tile pass produces.
struct TileOutput {
    block: ImageBlock,
    splats: Vec<Splat>,
    counters: Counters,
}

/// Renders with integrator `I`.
fn render_with<I: Integrator<N>, const N: usize>(
    integrator: &I,
    scene: &Scene,
    opts: &RenderOptions,
    spp: u32,
    progress: &(dyn Fn(Progress) + Sync),
) -> (Developed, Counters) {
    let film = &scene.film;
    let crop = film.crop;
    let filter = &film.filter;
    let seed = opts.seed.unwrap_or(scene.sampler.seed);
    let names = integrator.layers();
    let nl = names.len();
    let splatting = integrator.splats();
    let pass = if splatting {
        SPLAT_PASS_SPP.min(spp)
    } else {
        spp
    };
    let crop_origin = Vec2::new(crop.x as f32, crop.y as f32);

    let render_tile = |t: &Tile, samples: std::ops::Range<u32>| -> TileOutput {
        let mut block = ImageBlock::padded(t.x as i32, t.y as i32, t.width, t.height, filter, nl);
        let mut splats = Vec::new();
        let mut c = Counters::default();
        let mut scratch = integrator.scratch();
        let mut pixel = vec![[0.0f32; 3]; 1 + nl];
        for y in t.y..t.y + t.height {
            for x in t.x..t.x + t.width {
                let (fx, fy) = (x + crop.x, y + crop.y);
                for i in samples.clone() {
                    let mut s = PixelSampler::new(fx, fy, i, spp, seed);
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
                        diff_scale: 1.0 / (spp as f32).sqrt(),
                    };
                    pixel.iter_mut().for_each(|p| *p = [0.0; 3]);
                    let mut sink = SampleSink::new(&cs.wl, &mut pixel, &mut splats, crop_origin);
                    integrator.sample(scene, &cs, &mut s, &mut scratch, &mut sink, &mut c);
                    c.nonfinite += sink.nonfinite;
                    c.samples += 1;
                    if !block.splat(filter, film_pos - crop_origin, &pixel) {
                        c.nonfinite += 1;
                    }
                }
            }
        }
        TileOutput {
            block,
            splats,
            counters: c,
        }
    };

    let list = tiles(crop.width, crop.height, opts.tile_size);
    let passes = spp.div_ceil(pass);
    let total = list.len() * passes as usize;
    let done = std::sync::atomic::AtomicUsize::new(0);
    let mut image = ImageBlock::new(0, 0, crop.width, crop.height, nl);
    let mut splat_film = if splatting {
        SplatFilm::new(crop.width, crop.height, nl, filter)
    } else {
        SplatFilm::new(0, 0, nl, filter)
    };
    let mut counters = Counters::default();
    for p in 0..passes {
        let samples = p * pass..((p + 1) * pass).min(spp);
        for chunk in list.chunks(TILE_CHUNK) {
            let outputs: Vec<TileOutput> = chunk
                .par_iter()
                .map(|t| {
                    let out = render_tile(t, samples.clone());
                    let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    progress(Progress {
                        tiles_done: d,
                        tiles_total: total,
                    });
                    out
                })
                .collect();
            let mut splat_lists = Vec::with_capacity(outputs.len());
            for o in outputs {
                image.merge(&o.block);
                counters += o.counters;
                splat_lists.push(o.splats);
            }
            if splatting {
                splat_film.apply(filter, &splat_lists);
            }
        }
    }
    (
        Developed {
            block: image,
            splats: splat_film,
            names,
        },
        counters,
    )
}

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
