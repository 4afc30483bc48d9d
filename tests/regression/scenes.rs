//! Every demo scene of `mitsuba_scenes/` at 64×64 against its reference, rendered by plt itself at
//! high spp and committed under `tests/references/NAME-64.exr`.
//!
//! One line per scene in [`scenes!`]: `test_name: "FOLDER/NAME.xml", TEST_SPP, WORST_RELMSE,
//! WORST_MEAN_DEVIATION;`, exactly as `tools/make_reference.sh mitsuba_scenes/FOLDER/NAME.xml`
//! prints it after re-rendering the reference and the test's render with seeds 1–8 (the worst
//! relMSE and worst |mean ratio − 1| of those seeds against the new reference: the seed-to-seed
//! noise, measured, not guessed). The test renders with seed 1 and allows 1.5× the worst relMSE
//! (the 8 seeds scatter by far less; a uniform 5 % brightness error, a missing bounce or a mirrored
//! image exceeds it) and 2× the worst mean deviation, at least 1 %.
//! [`every_demo_scene_has_a_regression_test`] fails when a scene folder has no line here.

use plt_regression::{load, reference_path, render_full, scene_wavelengths};

/// How far a regression render may be from its reference (see the module doc).
pub struct Case {
    pub scene: &'static str,
    pub spp: u32,
    pub worst_relmse: f64,
    pub worst_mean_dev: f64,
}

/// Expands each `name: "FOLDER/NAME.xml", spp, worst relMSE, worst mean deviation;` into a test
/// `name` and an entry of [`CASES`].
macro_rules! scenes {
    ($($name:ident: $scene:literal, $spp:literal, $relmse:literal, $dev:literal;)*) => {
        /// Every scene of the table.
        pub const CASES: &[Case] = &[$(Case {
            scene: $scene,
            spp: $spp,
            worst_relmse: $relmse,
            worst_mean_dev: $dev,
        }),*];
        $(
            #[test]
            fn $name() {
                check(&CASES.iter().find(|c| c.scene == $scene).unwrap());
            }
        )*
    };
}

// One line per demo scene, as tools/make_reference.sh prints it.
scenes! {
    cornell_box: "cornell-box/cornell-box.xml", 64, 0.00173, 0.004;
    material_preview: "material-preview/material-preview.xml", 64, 0.00251, 0.0022;
    sunsky: "sunsky/sunsky.xml", 64, 0.000362, 0.00076;
    // bdpt's caustic fireflies: seeds 1–8 gave relMSE 0.009–0.018 but one 0.208, so the bound is
    // loose here; the mean (caustic energy) is still held to 2 × 4 %.
    caustic: "caustic/caustic.xml", 64, 0.207930, 0.040662;
    // bdpt_plt's demos (references at 512, 128, 1024, 256 and 512 spp). The sun's narrow orders are
    // found by light sampling only (the envelopes sample far wider lobes), so the sun disc's mean
    // scatters by up to 24 % between seeds at 32 spp.
    grating_disc_sun: "grating-disc/grating-disc-sun.xml", 32, 0.023870, 0.237386;
    // (dim: the sun's irradiance spread over the whole disc, so relMSE, whose 10⁻² floor dominates,
    // is small; the mean bound of ±1 % still holds it)
    grating_disc_led: "grating-disc/grating-disc-led.xml", 4, 0.000050, 0.004971;
    twin_scarab: "twin-scarab/twin-scarab.xml", 32, 0.000258, 0.002288;
    stressed_window: "stressed-window/stressed-window.xml", 8, 0.001347, 0.00148;
    stressed_window_sky: "stressed-window/stressed-window-sky.xml", 8, 0.001182, 0.001484;
    brewster: "brewster/brewster.xml", 16, 0.000186, 0.000903;
    gltf_iridescent: "gltf/iridescent.xml", 64, 0.000843, 0.001745;
}

fn check(c: &Case) {
    let scene = load(c.scene, &[("res", "64")], None).expect("bundled scene loads");
    let result = render_full(&scene, c.spp, 1, scene_wavelengths(&scene)).expect("renders");
    // No NaN/Inf may reach a pixel; the renderer drops non-finite samples, so count those too.
    assert_eq!(
        result.stats.nonfinite_samples, 0,
        "{}: non-finite samples",
        c.scene
    );
    let image = result.image;
    let name = std::path::Path::new(c.scene)
        .file_stem()
        .unwrap()
        .to_string_lossy();
    let reference = plt_image::read_image(reference_path(&format!("{name}-64.exr")))
        .expect("reference exists (tools/make_reference.sh makes it)");
    let s = plt_image::compare(&image, &reference).expect("same size");
    assert_eq!(s.nonfinite_a, 0, "{}: NaN/Inf in the render", c.scene);
    let bound = 1.5 * c.worst_relmse;
    assert!(
        s.relmse <= bound,
        "{}: relMSE {} > {bound} (mean ratio {})",
        c.scene,
        s.relmse,
        s.mean_ratio
    );
    let dev = (2.0 * c.worst_mean_dev).max(0.01);
    assert!(
        (s.mean_ratio - 1.0).abs() <= dev,
        "{}: mean ratio {} beyond 1 ± {dev}",
        c.scene,
        s.mean_ratio
    );
}

/// Each folder of `mitsuba_scenes/` holding a renderable scene (one with a `<sensor>`) is in the
/// table.
#[test]
fn every_demo_scene_has_a_regression_test() {
    let root = plt_regression::root().join("mitsuba_scenes");
    let mut missing = Vec::new();
    for dir in std::fs::read_dir(&root).unwrap() {
        let dir = dir.unwrap().path();
        for f in std::fs::read_dir(&dir).unwrap() {
            let f = f.unwrap().path();
            if f.extension().is_some_and(|e| e == "xml")
                && std::fs::read_to_string(&f).unwrap().contains("<sensor")
            {
                let rel = f
                    .strip_prefix(&root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                if !CASES.iter().any(|c| c.scene == rel) {
                    missing.push(rel);
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "demo scenes without a regression line in tests/regression/scenes.rs: {missing:?} \
         (tools/make_reference.sh SCENE prints it)"
    );
}
