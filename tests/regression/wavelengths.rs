//! Per-wavelength coherence: `bdpt_plt` carries each hero wavelength's own coherence, so 1, 4 and 16
//! wavelengths per path are the same estimator with more or fewer samples of λ: the thin-film
//! scarabs (whose colours are all coherence) converge to the same image — the same colour of each
//! film highlight and the same mean.

use plt_regression::{load, luminance, render_full};

/// Pixels across the renders.
const RES: usize = 32;

/// The four regions: each sphere's highlight (its pixels, away from the silhouette's edge, at least
/// a tenth as bright as its brightest in `guide`; small, middle and large source) and the whole
/// image.
fn region_sets(guide: &plt_image::Image) -> Vec<Vec<(usize, usize)>> {
    let mut sets: Vec<Vec<(usize, usize)>> = [-1.1, 0.0, 1.1]
        .iter()
        .map(|&cx| {
            let px = crate::scarab::sphere_pixels(RES, cx, 0.9);
            let max = px
                .iter()
                .map(|&(x, y)| luminance(guide.pixel(x, y)))
                .fold(0.0, f64::max);
            px.into_iter()
                .filter(|&(x, y)| luminance(guide.pixel(x, y)) > 0.1 * max)
                .collect()
        })
        .collect();
    sets.push(
        (0..RES)
            .flat_map(|y| (0..RES).map(move |x| (x, y)))
            .collect(),
    );
    sets
}

/// The mean RGB of each region of one render.
fn regions(img: &plt_image::Image, sets: &[Vec<(usize, usize)>]) -> [[f64; 3]; 4] {
    let mut out = [[0.0; 3]; 4];
    for (o, set) in out.iter_mut().zip(sets) {
        for &(x, y) in set {
            for (oc, v) in o.iter_mut().zip(img.pixel(x, y)) {
                *oc += *v as f64 / set.len() as f64;
            }
        }
    }
    out
}

/// `seeds` renders with `wavelengths` per path at `spp`.
fn renders(wavelengths: usize, spp: u32, seeds: u64) -> Vec<plt_image::Image> {
    let res = RES.to_string();
    let scene = load(
        "twin-scarab/twin-scarab.xml",
        &[("res", res.as_str()), ("floor", "0")],
        None,
    )
    .expect("demo loads");
    (0..seeds)
        .map(|s| {
            let r = render_full(&scene, spp, 100 + s, wavelengths).expect("renders");
            assert_eq!(r.stats.nonfinite_samples, 0);
            r.image
        })
        .collect()
}

/// Mean and standard error (over the renders) of each region's channels.
fn measure(
    images: &[plt_image::Image],
    sets: &[Vec<(usize, usize)>],
) -> ([[f64; 3]; 4], [[f64; 3]; 4]) {
    let runs: Vec<[[f64; 3]; 4]> = images.iter().map(|i| regions(i, sets)).collect();
    let k = runs.len() as f64;
    let mut mean = [[0.0; 3]; 4];
    let mut se = [[0.0; 3]; 4];
    for r in 0..4 {
        for c in 0..3 {
            let m = runs.iter().map(|x| x[r][c]).sum::<f64>() / k;
            let var = runs.iter().map(|x| (x[r][c] - m).powi(2)).sum::<f64>() / (k - 1.0);
            mean[r][c] = m;
            se[r][c] = (var / k).sqrt();
        }
    }
    (mean, se)
}

#[test]
fn one_four_and_sixteen_wavelengths_per_path_converge_to_the_same_image() {
    // The same number of wavelength samples per pixel for each count (spp × wavelengths = 1024),
    // 4 seeds each: the seed-to-seed scatter gives each region's standard error.
    let seeds = 4;
    let images: Vec<(usize, Vec<plt_image::Image>)> = [(16, 64), (4, 256), (1, 1024)]
        .into_iter()
        .map(|(w, spp)| (w, renders(w, spp, seeds)))
        .collect();
    // The highlights' pixels, from the first 16-wavelength render (the same set for every count).
    let sets = region_sets(&images[0].1[0]);
    for (name, set) in ["small", "middle", "large"].iter().zip(&sets) {
        assert!(
            set.len() >= 3,
            "the {name} source's highlight has {} pixels",
            set.len()
        );
    }
    let results: Vec<(usize, _)> = images
        .iter()
        .map(|(w, i)| (*w, measure(i, &sets)))
        .collect();
    let names = [
        "small source's highlight",
        "middle source's highlight",
        "large source's highlight",
        "whole image",
    ];
    let (_, (m16, s16)) = &results[0];
    for (w, (m, s)) in &results[1..] {
        for r in 0..4 {
            for c in 0..3 {
                let diff = m[r][c] - m16[r][c];
                let se = (s[r][c].powi(2) + s16[r][c].powi(2)).sqrt();
                println!(
                    "{} channel {c}: {w} wavelengths {:.5} vs 16: {:.5} (difference {diff:+.5}, {:.1} standard errors)",
                    names[r],
                    m[r][c],
                    m16[r][c],
                    diff / se
                );
                // Each standard error comes from 4 seeds, so diff/se follows Student's t with about
                // 6 degrees of freedom: |t| > 6 has probability 1e−3, i.e. under 3 % that any of
                // these 24 comparisons fails by chance (the seeds are fixed, so the test is
                // deterministic). A missing or doubled wavelength weight, or coherence shared across
                // wavelengths, moves a region by many standard errors.
                assert!(
                    diff.abs() <= 6.0 * se,
                    "{}: {w} wavelengths give {} against 16's {} (± {se})",
                    names[r],
                    m[r][c],
                    m16[r][c]
                );
            }
        }
    }
}
