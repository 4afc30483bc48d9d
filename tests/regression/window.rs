//! The stressed-window demo through its analyser: crossed and parallel analysers split the light
//! exactly (M_P(0°) + M_P(90°) = the identity on intensity), the crossed pair is dark around the
//! window, and the window's retardance shows as fringes; in polarised skylight (the sky demo) the sky itself
//! is the first polariser.

use plt_regression::{load, luminance, render_full};

fn render(defines: &[(&str, &str)]) -> plt_image::Image {
    let mut d = vec![("res", "32")];
    d.extend_from_slice(defines);
    let scene = load("stressed-window/stressed-window.xml", &d, None).expect("demo loads");
    let r = render_full(&scene, 4, 9, 16).expect("renders");
    assert_eq!(r.stats.nonfinite_samples, 0);
    r.image
}

#[test]
fn crossed_and_parallel_analysers_split_the_window_s_light() {
    let crossed = render(&[("analyser", "90")]);
    let parallel = render(&[("analyser", "0")]);
    let open = render(&[("useAnalyser", "false")]);
    // Same seeds, same paths (the analyser only weighs what reaches the sensor): per pixel the two
    // analysers sum to the open image, up to float rounding of the sums (1e−4 relative).
    let mut worst: f64 = 0.0;
    for ((c, p), o) in crossed.data.iter().zip(&parallel.data).zip(&open.data) {
        let err = ((*c as f64 + *p as f64) - *o as f64).abs() / (*o as f64).max(1e-3);
        worst = worst.max(err);
    }
    println!("crossed + parallel vs open: worst relative difference {worst:.2e}");
    assert!(worst < 1e-4, "{worst}");
    // Around the window (the image's corners: the polariser sheet alone) the crossed pair passes
    // nothing; the parallel pair passes the polarised light whole.
    let corner = |img: &plt_image::Image| luminance(img.pixel(1, 1)) + luminance(img.pixel(30, 30));
    println!(
        "corners: crossed {:.2e}, parallel {:.4}",
        corner(&crossed),
        corner(&parallel)
    );
    assert!(
        corner(&crossed) < 1e-4 * corner(&parallel),
        "dark around the window"
    );
    // Inside the window the retardance (up to 2 µm, several orders) makes fringes: the crossed
    // image's luminance ranges over most of the open one's.
    let window: Vec<f64> = (10..22)
        .flat_map(|y| (10..22).map(move |x| (x, y)))
        .map(|(x, y)| luminance(crossed.pixel(x, y)) / luminance(open.pixel(x, y)))
        .collect();
    let (lo, hi) = window
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), v| (l.min(*v), h.max(*v)));
    println!("crossed / open inside the window: {lo:.3} … {hi:.3}");
    assert!(hi - lo > 0.3 && hi <= 1.0 + 1e-4, "{lo} … {hi}");
}

/// The sky demo at 32×32, 4 spp, seed 9, 16 wavelengths per path.
fn sky(defines: &[(&str, &str)]) -> plt_image::Image {
    let mut d = vec![("res", "32")];
    d.extend_from_slice(defines);
    let scene = load("stressed-window/stressed-window-sky.xml", &d, None).expect("demo loads");
    let r = render_full(&scene, 4, 9, 16).expect("renders");
    assert_eq!(r.stats.nonfinite_samples, 0);
    r.image
}

#[test]
fn polarised_skylight_is_the_first_polariser() {
    let polarised = sky(&[]);
    let unpolarised = sky(&[("polarization", "0")]);
    // The sky above the window, rows 0–2 and columns 14–17: the pixel centres look 17.1–19.4° above
    // the horizontal (tan = 0.364 × 13.5/16 … 15.5/16), so γ = 70.6–72.9° from the sun (straight
    // up), and Rayleigh's degree P = sin²γ/(1 + cos²γ) is 0.80–0.84, its field along the image's x
    // (⊥ the plane through the sun and the view) within 1° of it. The crossed analyser passes
    // (1 − P cos 2ψ)/2 of the polarised sky and 1/2 of the unpolarised one: a ratio of 0.16–0.20.
    // Same seeds, same paths: no noise in the ratio beyond the spread of P over the region.
    let region = |img: &plt_image::Image| -> f64 {
        (0..3)
            .flat_map(|y| (14..18).map(move |x| (x, y)))
            .map(|(x, y)| luminance(img.pixel(x, y)))
            .sum()
    };
    let ratio = region(&polarised) / region(&unpolarised);
    println!("crossed analyser, sky above the window: polarised / unpolarised = {ratio:.4}");
    assert!((0.155..0.205).contains(&ratio), "{ratio}");
    // Inside the window an unpolarised sky gives no fringes (the crossed analyser passes half of
    // whatever the window lets through, polarisation-blind but for its weak Fresnel diattenuation):
    // the window's luminance varies by a few per cent. The polarised sky makes the window's
    // retardance visible: the same pixels range over a large part of the unpolarised level.
    let spread = |img: &plt_image::Image| -> (f64, f64) {
        let v: Vec<f64> = (12..20)
            .flat_map(|y| (12..20).map(move |x| (x, y)))
            .map(|(x, y)| luminance(img.pixel(x, y)) / luminance(unpolarised.pixel(x, y)))
            .collect();
        v.iter()
            .fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(*x), h.max(*x)))
    };
    let (pl, ph) = spread(&polarised);
    println!("inside the window, / unpolarised: polarised sky {pl:.3} … {ph:.3}");
    assert!(ph - pl > 0.5, "fringes: {pl} … {ph}");
}
