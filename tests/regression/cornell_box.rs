//! The bundled Cornell box at 64×64 against a reference rendered by plt itself at high spp.
//!
//! The reference (`tests/references/cornell-box-64.exr`) and the tolerances come from
//! `tools/make_reference.sh mitsuba_scenes/cornell-box/cornell-box.xml tests/references/cornell-box-64.exr`,
//! which renders the reference with 8192 spp and then the
//! test's 64 spp render with 8 different seeds, printing each seed's relMSE and mean ratio against the
//! reference. The bounds below are set above the worst of those 8 seeds with a margin, so the test
//! fails on a real change (a wrong colour, a missing bounce, a mirrored camera) but not on noise.

use plt_regression::{load, reference_path, render};

/// Measured over seeds 1–8 (see the module doc): relMSE of the 64 spp render against the 8192 spp
/// reference was 0.00163–0.00173 (reference noise adds 64/8192 of that).
const RELMSE_SEEDS_MAX: f64 = 0.00173;
/// 1.5 × the worst seed: the seed-to-seed spread is ±3 %, far below the margin, while a uniform 5 %
/// brightness error adds about 0.002 and fails.
const RELMSE_BOUND: f64 = 1.5 * RELMSE_SEEDS_MAX;
/// The image mean of a 64 spp render scattered by at most 0.4 % over the 8 seeds.
const MEAN_RATIO_TOL: f64 = 0.01;

#[test]
fn cornell_box_64px_matches_reference() {
    let scene =
        load("cornell-box/cornell-box.xml", &[("res", "64")], None).expect("bundled scene loads");
    let image = render(&scene, 64, 1).expect("renders");
    let reference =
        plt_image::read_image(reference_path("cornell-box-64.exr")).expect("reference exists");
    let s = plt_image::compare(&image, &reference).expect("same size");
    assert_eq!(s.nonfinite_a, 0, "NaN/Inf in the render");
    assert!(
        s.relmse <= RELMSE_BOUND,
        "relMSE {} > {RELMSE_BOUND} (mean ratio {})",
        s.relmse,
        s.mean_ratio
    );
    assert!(
        (s.mean_ratio - 1.0).abs() <= MEAN_RATIO_TOL,
        "mean ratio {}",
        s.mean_ratio
    );
}

#[test]
fn cornell_box_left_wall_is_red_and_right_wall_green() {
    // Guards the camera convention independently of the reference: Mitsuba's lookAt frame puts the
    // red wall (reflectance 0.63, 0.065, 0.05) on the image's left.
    let scene = load("cornell-box/cornell-box.xml", &[("res", "64")], None).unwrap();
    let image = render(&scene, 16, 3).unwrap();
    let avg = |x0: usize, x1: usize| {
        let mut acc = [0.0f64; 3];
        let mut n = 0.0;
        for y in 24..40 {
            for x in x0..x1 {
                let i = (y * image.width + x) * image.channels;
                for (a, v) in acc.iter_mut().zip(&image.data[i..i + 3]) {
                    *a += *v as f64;
                }
                n += 1.0;
            }
        }
        acc.map(|v| v / n)
    };
    let left = avg(2, 8);
    let right = avg(56, 62);
    assert!(left[0] > 2.0 * left[1], "left wall not red: {left:?}");
    assert!(right[1] > 1.5 * right[0], "right wall not green: {right:?}");
}
