//! The material preview (one sphere per classical BSDF family) at 64×64 against a reference
//! rendered by plt itself at 8192 spp.
//!
//! `tools/make_reference.sh mitsuba_scenes/material-preview/material-preview.xml
//! tests/references/material-preview-64.exr` made the reference and rendered the test's 64 spp
//! image with seeds 1–8: relMSE 0.00177–0.00251, mean ratio 0.9979–1.0022. The bound is 1.5 ×
//! the worst seed. A uniform 5 % brightness error of the seed-3 image raises its relMSE from 0.0025
//! to 0.0044 and fails; a mirrored image gives 1.15.

use plt_regression::{load, reference_path, render};

const RELMSE_SEEDS_MAX: f64 = 0.00251;
const RELMSE_BOUND: f64 = 1.5 * RELMSE_SEEDS_MAX;
/// The 8 seeds' means scattered by ±0.22 %.
const MEAN_RATIO_TOL: f64 = 0.01;

#[test]
fn material_preview_64px_matches_reference() {
    let scene = load(
        "material-preview/material-preview.xml",
        &[("res", "64")],
        None,
    )
    .expect("bundled scene loads");
    assert!(
        scene.warnings.is_empty(),
        "the preview's parameters need no adjustment: {:?}",
        scene.warnings
    );
    let image = render(&scene, 64, 1).expect("renders");
    let reference =
        plt_image::read_image(reference_path("material-preview-64.exr")).expect("reference exists");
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
