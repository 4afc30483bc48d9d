//! bdpt against `path` and analytic results; the scenes are inline ([`crate::test_scenes`]).
//!
//! Comparisons are statistical. Every estimate is the mean of two renders with independent seeds,
//! whose difference estimates the per-pixel variance of the mean; two estimates agree when every
//! block of pixels (and the whole image) has the same per-channel mean within [`K_SIGMA`] combined
//! standard errors, plus 0.2 % of the value for f32 accumulation. A block's standard error sums the
//! variances of its pixels, so a firefly widens its own error bar (self-normalising, which keeps
//! heavy-tailed `path` estimates of caustics from failing spuriously).

use super::super::{BdptSettings, IntegratorSettings, PathSettings};
use crate::render::{render, RenderOptions, RenderResult};
use crate::scene::Scene;
use crate::test_scenes::{caustic_xml, cornell_xml, furnace_xml, open_xml};
use std::path::Path;

/// Standard errors two unbiased estimates may differ by (the comparisons of one test number
/// ~100, so a Gaussian false alarm has probability ~1e-4 per test run).
const K_SIGMA: f64 = 5.0;
/// Relative slack for f32 accumulation.
const REL_SLACK: f64 = 2e-3;

fn scene(xml: &str) -> Scene {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    Scene::build(&tree).unwrap()
}

fn bdpt(max_depth: i32) -> IntegratorSettings {
    IntegratorSettings::Bdpt(BdptSettings {
        max_depth,
        ..Default::default()
    })
}

fn path(max_depth: i32) -> IntegratorSettings {
    IntegratorSettings::Path(PathSettings {
        max_depth,
        ..Default::default()
    })
}

fn run(s: &Scene, spp: u32, seed: u64, threads: usize, layers: u32) -> RenderResult {
    let r = render(
        s,
        &RenderOptions {
            spp_override: Some(spp),
            seed: Some(seed),
            threads,
            tile_size: 8,
            strategy_layers: layers,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    assert_eq!(r.stats.nonfinite_samples, 0, "non-finite samples");
    assert!(r.image.data.iter().all(|v| v.is_finite()));
    r
}

/// A per-pixel RGB estimate and the variance of each value.
#[derive(Clone)]
struct Estimate {
    width: usize,
    mean: Vec<f64>,
    var: Vec<f64>,
}

impl Estimate {
    fn from_pair(width: usize, a: &[f32], b: &[f32]) -> Self {
        let mean = a
            .iter()
            .zip(b)
            .map(|(x, y)| 0.5 * (*x as f64 + *y as f64))
            .collect();
        let var = a
            .iter()
            .zip(b)
            .map(|(x, y)| 0.25 * (*x as f64 - *y as f64).powi(2))
            .collect();
        Estimate { width, mean, var }
    }

    /// `self − other` (independent estimates: variances add).
    fn minus(&self, other: &Estimate) -> Estimate {
        Estimate {
            width: self.width,
            mean: self
                .mean
                .iter()
                .zip(&other.mean)
                .map(|(a, b)| a - b)
                .collect(),
            var: self
                .var
                .iter()
                .zip(&other.var)
                .map(|(a, b)| a + b)
                .collect(),
        }
    }

    /// Per block of `edge`² pixels (the last block of a row or column may be smaller) and channel:
    /// (sum of means, sum of variances); the whole image last.
    fn blocks(&self, edge: usize) -> Vec<[(f64, f64); 3]> {
        let height = self.mean.len() / 3 / self.width;
        let (bx, by) = (self.width.div_ceil(edge), height.div_ceil(edge));
        let mut out = vec![[(0.0, 0.0); 3]; bx * by + 1];
        for y in 0..height {
            for x in 0..self.width {
                let b = (y / edge) * bx + x / edge;
                let i = (y * self.width + x) * 3;
                for k in [b, bx * by] {
                    for (c, acc) in out[k].iter_mut().enumerate() {
                        acc.0 += self.mean[i + c];
                        acc.1 += self.var[i + c];
                    }
                }
            }
        }
        out
    }
}

/// The estimate of `s` (two renders of `spp / 2` samples, seeds `seed` and `seed + 1`): the main
/// image and every layer, in order.
fn estimate(s: &Scene, spp: u32, seed: u64, layers: u32) -> Vec<(String, Estimate)> {
    let a = run(s, spp / 2, seed, 2, layers);
    let b = run(s, spp / 2, seed + 1, 2, layers);
    let w = a.image.width;
    let mut out = vec![(
        "main".to_string(),
        Estimate::from_pair(w, &a.image.data, &b.image.data),
    )];
    for ((name, la), (_, lb)) in a.layers.iter().zip(&b.layers) {
        out.push((name.clone(), Estimate::from_pair(w, &la.data, &lb.data)));
    }
    out
}

fn main_image(s: &Scene, spp: u32, seed: u64) -> Estimate {
    estimate(s, spp, seed, 0).swap_remove(0).1
}

/// Asserts that `a` and `b` have the same expectation (see the module doc), block by block.
fn assert_agree(label: &str, a: &Estimate, b: &Estimate, edge: usize) {
    let (ba, bb) = (a.blocks(edge), b.blocks(edge));
    let mut worst = 0.0f64;
    for (i, (x, y)) in ba.iter().zip(&bb).enumerate() {
        for c in 0..3 {
            let (d, se) = (x[c].0 - y[c].0, (x[c].1 + y[c].1).sqrt());
            let tol = K_SIGMA * se + REL_SLACK * x[c].0.abs().max(y[c].0.abs());
            worst = worst.max(d.abs() / tol.max(1e-30));
            assert!(
                d.abs() <= tol,
                "{label}: block {i} channel {c}: {} vs {} (difference {d:.4e}, standard error {se:.4e})",
                x[c].0,
                y[c].0
            );
        }
    }
    let total = ba.last().unwrap();
    eprintln!(
        "{label}: image sums R {:.4} / {:.4}, worst block at {:.2} of its tolerance",
        total[0].0,
        bb.last().unwrap()[0].0,
        worst
    );
}

/// Asserts the estimate is not trivially zero (so that an agreement means something).
fn assert_lit(label: &str, e: &Estimate) {
    let sum: f64 = e.mean.iter().sum();
    assert!(sum > 1e-3 * e.mean.len() as f64, "{label}: black image");
}

/// The Cornell box: bdpt (all strategies, MIS) and path converge to the same image.
#[test]
fn bdpt_equals_path_on_the_cornell_box() {
    let mut s = scene(&cornell_xml(24, 24, 1, "box"));
    s.integrator = path(8);
    let p = main_image(&s, 512, 1);
    s.integrator = bdpt(8);
    let b = main_image(&s, 128, 11);
    assert_lit("cornell", &p);
    assert_agree("cornell bdpt vs path", &b, &p, 6);
}

/// A glass sphere on a floor: caustics through a delta BSDF (only light tracing and the camera
/// hitting the light reach them) and paths through refraction of every length.
#[test]
fn bdpt_equals_path_on_a_glass_caustic() {
    // a larger light than the bundled scene's, so that path converges in test time
    let mut s = scene(&caustic_xml(24, 24, 1, 0.5));
    s.integrator = path(10);
    let p = main_image(&s, 1024, 1);
    s.integrator = bdpt(10);
    let b = main_image(&s, 128, 11);
    assert_lit("caustic", &p);
    assert_agree("caustic bdpt vs path", &b, &p, 6);
}

/// Each strategy alone, unweighted, estimates all light transport of its path length: for paths
/// of exactly 2 and 3 segments every (s, t) layer equals `path` restricted to that length
/// (path with maxDepth d minus path with maxDepth d − 1), and the weighted layers sum to it.
#[test]
fn each_strategy_alone_integrates_its_path_length() {
    // a larger light makes the strategies that must hit it by chance (s = 0) less noisy
    let xml = cornell_xml(16, 16, 1, "box").replace(
        "0.25 0 0 0 0 0 -0.25 1.98 0 0.25 0 0",
        "0.6 0 0 0 0 0 -0.6 1.98 0 0.6 0 0",
    );
    let mut s = scene(&xml);
    let mut by_depth = Vec::new();
    for d in 1..=3 {
        s.integrator = path(d);
        by_depth.push(main_image(&s, 512, 100 + d as u64));
    }
    s.integrator = bdpt(3);
    let layers = estimate(&s, 1024, 7, 3);
    let names: Vec<&str> = layers.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "main",
            "s0t2",
            "s0t2.unweighted",
            "s0t3",
            "s0t3.unweighted",
            "s1t2",
            "s1t2.unweighted",
            "s2t1",
            "s2t1.unweighted",
            "s0t4",
            "s0t4.unweighted",
            "s1t3",
            "s1t3.unweighted",
            "s2t2",
            "s2t2.unweighted",
            "s3t1",
            "s3t1.unweighted"
        ]
    );
    let layer = |n: &str| &layers.iter().find(|(m, _)| m == n).unwrap().1;
    for depth in 2..=3usize {
        let exact = by_depth[depth - 1].minus(&by_depth[depth - 2]);
        assert_lit(&format!("depth {depth}"), &exact);
        let mut sum: Option<Estimate> = None;
        for s_ in 0..=depth {
            let t = depth + 1 - s_;
            let name = format!("s{s_}t{t}");
            assert_agree(
                &format!("{name} unweighted vs path at depth {depth}"),
                layer(&format!("{name}.unweighted")),
                &exact,
                8,
            );
            let w = layer(&name).clone();
            sum = Some(match sum {
                None => w,
                Some(acc) => Estimate {
                    width: acc.width,
                    mean: acc.mean.iter().zip(&w.mean).map(|(a, b)| a + b).collect(),
                    var: acc.var.iter().zip(&w.var).map(|(a, b)| a + b).collect(),
                },
            });
        }
        assert_agree(
            &format!("weighted strategies of depth {depth} vs path"),
            &sum.unwrap(),
            &exact,
            8,
        );
    }
    // the main image is the sum of all weighted strategies (up to depth 3 here)
    let mut total = layer("s0t2").clone();
    for (n, e) in &layers[3..] {
        if !n.ends_with("unweighted") {
            total
                .mean
                .iter_mut()
                .zip(&e.mean)
                .for_each(|(a, b)| *a += b);
        }
    }
    let main = layer("main");
    for (a, b) in total.mean.iter().zip(&main.mean) {
        assert!((a - b).abs() <= 1e-4 * (1.0 + b.abs()), "{a} vs {b}");
    }
}

/// White furnace: Le / (1 − ρ) with and without light tracing (see `render`'s furnace test for
/// the tolerance; here the image-mean standard error comes from the seed pair).
#[test]
fn white_furnace_with_and_without_light_image() {
    for light_image in [true, false] {
        for (albedo, le) in [(0.5f32, 1.0f32), (0.8, 0.5)] {
            let mut s = scene(&furnace_xml(12, 1, albedo, le));
            s.integrator = IntegratorSettings::Bdpt(BdptSettings {
                light_image,
                ..Default::default()
            });
            let e = main_image(&s, 64, 3);
            let n = (e.mean.len() / 3) as f64;
            let lum = |v: &[f64]| {
                v.chunks_exact(3)
                    .map(|p| {
                        plt_spectrum::linear_srgb_to_xyz([p[0] as f32, p[1] as f32, p[2] as f32])[1]
                            as f64
                    })
                    .sum::<f64>()
                    / n
            };
            let mean = lum(&e.mean);
            // the luminance of the variances is a conservative bound for the variance of Y
            // (linear sRGB → Y has non-negative weights, and its square is bounded by them)
            let se = (e.var.iter().sum::<f64>() / 3.0).sqrt() / n;
            let expect = le as f64 / (1.0 - albedo as f64);
            eprintln!("furnace ρ {albedo} lightImage {light_image}: Y {mean:.5} ± {se:.5} (expected {expect})");
            assert!(
                (mean - expect).abs() < 5.0 * se + 1e-3 * expect,
                "ρ {albedo}, lightImage {light_image}: {mean} vs {expect} ± {se}"
            );
        }
    }
}

/// sampleDirect = false (connect to the subpaths' own endpoints) and lightImage = false change
/// the noise, not the expectation.
#[test]
fn sample_direct_and_light_image_do_not_change_the_expectation() {
    let mut s = scene(&cornell_xml(16, 16, 1, "box"));
    s.integrator = bdpt(6);
    let reference = main_image(&s, 256, 1);
    for (light_image, sample_direct) in [(true, false), (false, true), (false, false)] {
        s.integrator = IntegratorSettings::Bdpt(BdptSettings {
            max_depth: 6,
            light_image,
            sample_direct,
            ..Default::default()
        });
        let e = main_image(&s, 256, 21);
        assert_agree(
            &format!("lightImage {light_image} sampleDirect {sample_direct}"),
            &e,
            &reference,
            8,
        );
    }
}

/// Every kind of light endpoint, bdpt against path: delta positions (point, spot), delta
/// directions (directional), the environment (constant, sky) and the sun.
#[test]
fn bdpt_equals_path_for_every_light_type() {
    let lights = [
        (
            "point",
            r#"<emitter type="point"><point name="position" x="1" y="3" z="1"/><spectrum name="intensity" value="10"/></emitter>"#,
        ),
        (
            "spot",
            r#"<emitter type="spot"><transform name="toWorld"><lookat origin="1, 3, 1" target="0, 0, 0"/></transform>
                <spectrum name="intensity" value="20"/><float name="cutoffAngle" value="25"/><float name="beamWidth" value="15"/></emitter>"#,
        ),
        (
            "directional",
            r#"<emitter type="directional"><vector name="direction" x="-1" y="-2" z="-0.5"/><spectrum name="irradiance" value="2"/></emitter>"#,
        ),
        (
            "constant",
            r#"<emitter type="constant"><spectrum name="radiance" value="0.8"/></emitter>"#,
        ),
        (
            "sky",
            r#"<emitter type="sky"><float name="hour" value="10"/></emitter>"#,
        ),
        (
            "sun",
            r#"<emitter type="sun"><float name="hour" value="10"/><float name="scale" value="1"/><float name="sunRadiusScale" value="20"/></emitter>"#,
        ),
        (
            "point-like sun",
            r#"<emitter type="sun"><float name="hour" value="10"/><float name="sunRadiusScale" value="0"/></emitter>"#,
        ),
        (
            "sunsky",
            r#"<emitter type="sunsky"><float name="hour" value="10"/><float name="sunRadiusScale" value="20"/></emitter>"#,
        ),
        (
            "sunsky with a point-like sun",
            r#"<emitter type="sunsky"><float name="hour" value="10"/><float name="sunRadiusScale" value="0"/></emitter>"#,
        ),
    ];
    // an environment map with a bright spot (importance sampling matters)
    let dir = std::env::temp_dir().join(format!("plt-bdpt-envmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (32usize, 16usize);
    let data = (0..w * h)
        .flat_map(|i| {
            let (x, y) = (i % w, i / w);
            let spot = if (x as i32 - 8).abs() < 2 && (y as i32 - 5).abs() < 2 {
                40.0
            } else {
                0.0
            };
            [
                0.2 + spot,
                0.3 + 0.5 * spot,
                0.5 + 0.2 * y as f32 / h as f32,
            ]
        })
        .collect();
    let env = dir.join("env.exr");
    plt_image::write_exr(&env, &plt_image::Image::from_data(w, h, 3, data).unwrap()).unwrap();
    let envmap = format!(
        r#"<emitter type="envmap"><string name="filename" value="{}"/></emitter>"#,
        env.display()
    );
    let mut lights: Vec<(&str, &str)> = lights.to_vec();
    lights.push(("envmap", &envmap));
    for (name, emitter) in lights {
        let mut s = scene(&open_xml(16, 1, emitter));
        s.integrator = path(5);
        let p = main_image(&s, 256, 1);
        s.integrator = bdpt(5);
        let b = main_image(&s, 128, 11);
        assert_lit(name, &p);
        assert_agree(&format!("{name}: bdpt vs path"), &b, &p, 8);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The thin-lens camera as the sensor endpoint (its importance and lens sampling for t = 1).
#[test]
fn bdpt_equals_path_through_a_thin_lens() {
    let xml = cornell_xml(16, 16, 1, "box").replace(
        r#"<sensor type="perspective">"#,
        r#"<sensor type="thinlens"><float name="apertureRadius" value="0.15"/><float name="focusDistance" value="5"/>"#,
    );
    let mut s = scene(&xml);
    s.integrator = path(6);
    let p = main_image(&s, 512, 1);
    s.integrator = bdpt(6);
    let b = main_image(&s, 128, 11);
    assert_agree("thin lens bdpt vs path", &b, &p, 8);
}

/// Pass-through surfaces and one-sided emitters: a `null` sheet in front of the camera, a `mask`
/// (half transparent) sheet under the light, and a second light facing the back wall — bdpt as
/// path (which counts pass-through bounces as segments, as Mitsuba 0.6 does).
#[test]
fn bdpt_equals_path_through_null_and_mask_surfaces() {
    let extra = r#"
        <shape type="rectangle">
            <transform name="toWorld"><scale value="0.8"/><translate x="0" y="1" z="2.5"/></transform>
            <bsdf type="null"/>
        </shape>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="0.5"/><rotate x="1" angle="90"/><translate x="0.2" y="1.5" z="0"/></transform>
            <bsdf type="mask"><float name="opacity" value="0.5"/><bsdf type="diffuse"/></bsdf>
        </shape>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="0.15"/><translate x="-0.5" y="0.6" z="0.2"/></transform>
            <emitter type="area"><spectrum name="radiance" value="5"/></emitter>
        </shape>
        </scene>"#;
    let xml = cornell_xml(16, 16, 1, "box").replace("</scene>", extra);
    let mut s = scene(&xml);
    s.integrator = path(8);
    let p = main_image(&s, 512, 1);
    s.integrator = bdpt(8);
    let b = main_image(&s, 128, 11);
    assert_agree("null/mask bdpt vs path", &b, &p, 8);
}

/// Delta and near-delta extremes: a point light and a collimated beam on a smooth conductor
/// and a rough conductor of α = 0.001, seen through a thin lens: every sample finite, the
/// light-traced caustics present.
#[test]
fn delta_extremes_stay_finite() {
    let xml = open_xml(
        16,
        1,
        r#"<emitter type="point"><point name="position" x="0.5" y="2.5" z="0.5"/><spectrum name="intensity" value="10"/></emitter>
           <emitter type="collimated"><transform name="toWorld"><lookat origin="0, 3, 0" target="0, 0, 0.5"/></transform><spectrum name="power" value="1"/></emitter>
           <shape type="sphere"><point name="center" x="-0.9" y="0.3" z="0.6"/><float name="radius" value="0.3"/><bsdf type="conductor"/></shape>
           <shape type="sphere"><point name="center" x="0.9" y="0.3" z="0.6"/><float name="radius" value="0.3"/>
               <bsdf type="roughconductor"><float name="alpha" value="0.001"/></bsdf></shape>"#,
    )
    .replace(
        r#"<sensor type="perspective">"#,
        r#"<sensor type="thinlens"><float name="apertureRadius" value="0.05"/><float name="focusDistance" value="4"/>"#,
    );
    let mut s = scene(&xml);
    for (light_image, sample_direct) in [(true, true), (false, false)] {
        s.integrator = IntegratorSettings::Bdpt(BdptSettings {
            light_image,
            sample_direct,
            ..Default::default()
        });
        let r = run(&s, 32, 5, 2, 2);
        for (_, l) in &r.layers {
            assert!(l.data.iter().all(|v| v.is_finite()));
        }
        assert!(r.image.data.iter().any(|v| *v > 0.0));
    }
}

/// Splats cross tile borders and are merged by bands: bit-identical images (and layers) for 1, 2
/// and 3 threads.
#[test]
fn bdpt_images_are_identical_for_any_thread_count() {
    let mut s = scene(&cornell_xml(20, 18, 1, "gaussian"));
    s.integrator = bdpt(5);
    let runs: Vec<RenderResult> = (1..=3).map(|t| run(&s, 20, 9, t, 2)).collect();
    let bits = |r: &RenderResult| -> Vec<u32> {
        let mut v: Vec<u32> = r.image.data.iter().map(|x| x.to_bits()).collect();
        for (_, l) in &r.layers {
            v.extend(l.data.iter().map(|x| x.to_bits()));
        }
        v
    };
    assert_eq!(runs[0].layers.len(), 2 * 4);
    assert_eq!(bits(&runs[0]), bits(&runs[1]));
    assert_eq!(bits(&runs[0]), bits(&runs[2]));
}

#[path = "tests_plt.rs"]
mod plt;

#[path = "tests_models.rs"]
mod models;

#[path = "tests_sky.rs"]
mod sky;
