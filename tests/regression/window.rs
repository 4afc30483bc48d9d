//! The stressed-window demo through its analyser: crossed and parallel analysers split the light
//! exactly (M_P(0°) + M_P(90°) = the identity on intensity), the crossed pair is dark around the
//! window, and the window's retardance shows as fringes.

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
