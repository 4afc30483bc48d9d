//! The twin-scarab demo (the paper's Fig. 11 idea): the same thin film is saturated under the most
//! coherent (small) source and washed out under the least coherent (large) one.

use plt_regression::{load, luminance, render_full};

/// Pixels of `res` × `res` whose centre ray (the demo's camera: origin (0, 1, 3.4), target
/// (0, 0.5, 0), up +y, 45° horizontal field of view; image right = world +x) hits the sphere of
/// radius 0.4 × `shrink` about (`cx`, 0.4, 0) — inside its silhouette, away from its edge pixels.
pub fn sphere_pixels(res: usize, cx: f64, shrink: f64) -> Vec<(usize, usize)> {
    let o = [0.0, 1.0, 3.4];
    let d = {
        let v = [0.0, -0.5, -3.4];
        let n: f64 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        v.map(|c: f64| c / n.sqrt())
    };
    // right = d × up, true up = right × d
    let right = [-d[2], 0.0, d[0]].map(|c| c / (d[0] * d[0] + d[2] * d[2]).sqrt());
    let up = [
        right[1] * d[2] - right[2] * d[1],
        right[2] * d[0] - right[0] * d[2],
        right[0] * d[1] - right[1] * d[0],
    ];
    let t = 22.5f64.to_radians().tan();
    let (c, r) = ([cx, 0.4, 0.0], 0.4 * shrink);
    let mut out = Vec::new();
    for y in 0..res {
        for x in 0..res {
            let sx = (2.0 * (x as f64 + 0.5) / res as f64 - 1.0) * t;
            let sy = (1.0 - 2.0 * (y as f64 + 0.5) / res as f64) * t;
            let dir: Vec<f64> = (0..3).map(|i| d[i] + sx * right[i] + sy * up[i]).collect();
            let oc: Vec<f64> = (0..3).map(|i| o[i] - c[i]).collect();
            let a: f64 = dir.iter().map(|v| v * v).sum();
            let b: f64 = 2.0 * (0..3).map(|i| dir[i] * oc[i]).sum::<f64>();
            let cc: f64 = oc.iter().map(|v| v * v).sum::<f64>() - r * r;
            if b * b - 4.0 * a * cc > 0.0 {
                out.push((x, y));
            }
        }
    }
    out
}

/// Luminance-weighted mean distance of the pixels' CIE xy chromaticity from D65's, and their summed
/// luminance.
fn saturation(img: &plt_image::Image, pixels: &[(usize, usize)]) -> (f64, f64) {
    let (mut sw, mut w) = (0.0, 0.0);
    for &(x, y) in pixels {
        let px = img.pixel(x, y);
        let yl = luminance(px);
        let [r, g, b] = [px[0] as f64, px[1] as f64, px[2] as f64];
        let xx = 0.4124 * r + 0.3576 * g + 0.1805 * b;
        let z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
        let sum = xx + yl + z;
        if yl > 0.0 && sum > 0.0 {
            sw += yl * ((xx / sum - 0.3127).powi(2) + (yl / sum - 0.3290).powi(2)).sqrt();
            w += yl;
        }
    }
    (sw / w, w)
}

#[test]
fn the_small_source_keeps_the_film_s_colours_and_the_large_one_washes_them_out() {
    // With a black floor the spheres mirror only their own light (black walls between the booths),
    // seen at about 60° incidence: the film's sheared beams interfere fully for the small source
    // (σ ≈ 30 µm), partly for the middle one and not for the large one (σ ≈ 3 nm).
    let res = 64;
    let scene = load(
        "twin-scarab/twin-scarab.xml",
        &[("res", "64"), ("floor", "0")],
        None,
    )
    .expect("demo loads");
    let r = render_full(&scene, 64, 7, 16).expect("renders");
    assert_eq!(r.stats.nonfinite_samples, 0);
    let sat: Vec<(f64, f64)> = [-1.1, 0.0, 1.1]
        .iter()
        .map(|&cx| saturation(&r.image, &sphere_pixels(res, cx, 0.9)))
        .collect();
    println!(
        "film highlight saturation (xy distance from D65) and summed luminance: small source {:.4} ({:.2}), middle {:.4} ({:.2}), large {:.4} ({:.2})",
        sat[0].0, sat[0].1, sat[1].0, sat[1].1, sat[2].0, sat[2].1
    );
    // Every sphere shows its light.
    assert!(sat.iter().all(|s| s.1 > 0.0), "{sat:?}");
    // Saturation falls with the source's coherence; the large source's highlight is near white.
    // (64 spp × 16 wavelengths over the highlight's pixels: the colour noise is far below these
    // differences.)
    assert!(
        sat[0].0 > 2.0 * sat[2].0,
        "small {} vs large {}",
        sat[0].0,
        sat[2].0
    );
    assert!(sat[0].0 > sat[1].0 && sat[1].0 > sat[2].0, "{sat:?}");
}
