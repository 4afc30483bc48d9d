//! The grating under `bdpt_plt`: dispersed orders where the grating equation puts them (a flat
//! grating seen from above), and the grating disc's colours washed out by a weakly coherent LED
//! against the sun (the `grating-disc` demo scenes).

use plt_regression::{load, load_xml, luminance, render, render_full};

/// A flat aluminium grating of pitch `pitch_um` in the plane y = 0 (ĝ along world x), lit at normal
/// incidence by a distant light (the sun's coherence) of a narrow band 10 nm wide about
/// `band_nm`, seen by a camera 1 m above looking straight down: a strip of `W` × 4 pixels spanning
/// ±30° along x.
fn flat_grating_xml(pitch_um: f64, band_nm: f64) -> String {
    let (a, b, c, d) = (band_nm - 8.0, band_nm - 5.0, band_nm + 5.0, band_nm + 8.0);
    format!(
        r#"<scene version="0.6.0">
        <integrator type="bdpt_plt"><integer name="maxDepth" value="2"/><integer name="spectralSamples" value="4"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="60"/><string name="fovAxis" value="x"/>
            <transform name="toWorld"><lookat origin="0, 1, 0" target="0, 0, 0" up="0, 0, -1"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="16"/></sampler>
            <film type="hdrfilm"><integer name="width" value="{W}"/><integer name="height" value="4"/><rfilter type="box"/></film>
        </sensor>
        <emitter type="directional">
            <vector name="direction" x="0" y="-1" z="0"/>
            <spectrum name="irradiance" value="{a}:0, {b}:1, {c}:1, {d}:0"/>
        </emitter>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="3"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="grating">
                <float name="pitch" value="{pitch_um}"/><float name="height" value="0.1"/>
                <boolean name="gratingInDirectionU" value="false"/><string name="material" value="Al"/>
            </bsdf>
        </shape>
        </scene>"#
    )
}

/// Pixels across the strip.
const W: usize = 128;
/// tan of the half field of view.
fn tan_half() -> f64 {
    30f64.to_radians().tan()
}

/// tan of the viewing angle (from the vertical) of column `i`'s centre.
fn column_tan(i: f64) -> f64 {
    (2.0 * (i + 0.5) / W as f64 - 1.0) * tan_half()
}

/// The luminance of each column of a render of `xml`.
fn columns(xml: &str, spp: u32) -> Vec<f64> {
    let scene = load_xml(xml).expect("scene builds");
    let img = render(&scene, spp, 3).expect("renders");
    assert!(img.data.iter().all(|v| v.is_finite()));
    (0..img.width)
        .map(|x| (0..img.height).map(|y| luminance(img.pixel(x, y))).sum())
        .collect()
}

/// tan of the angle of the brightest column on one side with |tan θ| in (0.1, `max`) (beyond the
/// zeroth order's few pixels, short of the second order), refined by a parabola through it and its
/// neighbours.
fn peak_tan(col: &[f64], right: bool, max: f64) -> f64 {
    let range: Vec<usize> = (0..W)
        .filter(|&i| {
            let t = column_tan(i as f64);
            (t > 0.0) == right && t.abs() > 0.1 && t.abs() < max
        })
        .collect();
    let &i = range
        .iter()
        .max_by(|a, b| col[**a].total_cmp(&col[**b]))
        .unwrap();
    let (l, c, r) = (col[i - 1], col[i], col[i + 1]);
    let denom = l - 2.0 * c + r;
    let shift = if denom < 0.0 {
        0.5 * (l - r) / denom
    } else {
        0.0
    };
    column_tan(i as f64 + shift)
}

#[test]
fn a_grating_under_the_sun_disperses_its_orders_at_the_grating_equation_angles() {
    // Normal incidence: order ±1 leaves at sin θ = λ/Λ along ĝ, i.e. in the column whose viewing
    // ray has tan θ = tan asin(λ/Λ) (the camera is at the grating's 1 m height, so a point at x
    // seen at tan θ = x/1 m sends its light toward the camera at that angle). With Λ = 2 µm the
    // second order (sin θ = 2λ/Λ ≥ 0.45) is in view only for blue; the first order is looked for
    // between the zeroth and halfway to the second (sin θ < 1.5 λ/Λ).
    let pitch = 2.0;
    // One pixel spans 2 tan 30°/128 = 0.009 in tan θ; the bands' ±5 nm flat top spans ±0.003 about
    // the centre wavelength and the sun's lobe width (λ/2πσ ≈ 1.4e−3 rad) is below a pixel: the
    // peak lies within a pixel of the prediction.
    let pixel = 2.0 * tan_half() / W as f64;
    let mut found = Vec::new();
    for band in [450.0, 550.0, 630.0] {
        let col = columns(&flat_grating_xml(pitch, band), 32);
        let want = (band * 1e-3 / pitch).asin().tan();
        let max = (1.5 * band * 1e-3 / pitch).asin().tan();
        let (r, l) = (peak_tan(&col, true, max), peak_tan(&col, false, max));
        println!(
            "λ = {band} nm: first orders at tan θ = {r:.4} and {l:.4}, grating equation ±{want:.4} (pixel {pixel:.4})"
        );
        assert!(
            (r - want).abs() < pixel,
            "{band} nm: +1 order at {r}, expected {want}"
        );
        assert!(
            (l + want).abs() < pixel,
            "{band} nm: −1 order at {l}, expected −{want}"
        );
        // The order stands out: its column is far brighter than the median one.
        let mut sorted = col.clone();
        sorted.sort_by(f64::total_cmp);
        let peak = col.iter().cloned().fold(0.0, f64::max);
        assert!(
            peak > 20.0 * sorted[W / 2],
            "{band} nm: peak {peak}, median {}",
            sorted[W / 2]
        );
        found.push(r);
    }
    // Dispersion: red diffracts further than green, green further than blue.
    assert!(found[0] < found[1] && found[1] < found[2], "{found:?}");
}

/// The colour saturation of the disc's highlight: the luminance-weighted mean distance of the pixels'
/// CIE xy chromaticity from the white point D65's (0 for white, about 0.3–0.5 on the spectral
/// locus; unlike an RGB saturation it does not clip at the sRGB gamut, which spectral colours leave),
/// over the pixels brighter than a fifth of the brightest 1 %; with their count and mean luminance.
fn highlight_saturation(img: &plt_image::Image) -> (f64, f64, usize) {
    let lum: Vec<f64> = img.data.chunks_exact(3).map(luminance).collect();
    let mut sorted = lum.clone();
    sorted.sort_by(f64::total_cmp);
    let bright = sorted[sorted.len() * 99 / 100];
    let (mut sw, mut w, mut n) = (0.0, 0.0, 0);
    for (px, &y) in img.data.chunks_exact(3).zip(&lum) {
        if y > 0.2 * bright {
            let [r, g, b] = [px[0] as f64, px[1] as f64, px[2] as f64];
            // linear sRGB (D65) to XYZ
            let x = 0.4124 * r + 0.3576 * g + 0.1805 * b;
            let z = 0.0193 * r + 0.1192 * g + 0.9505 * b;
            let sum = x + y + z;
            let d = ((x / sum - 0.3127).powi(2) + (y / sum - 0.3290).powi(2)).sqrt();
            sw += y * d;
            w += y;
            n += 1;
        }
    }
    (sw / w, w / n as f64, n)
}

/// The mean luminance of the floor's strip along the image's bottom rows (diffuse, albedo 0.08:
/// proportional to the irradiance there).
fn floor_luminance(img: &plt_image::Image) -> f64 {
    let rows = img.height / 16;
    let mut s = 0.0;
    for y in img.height - rows..img.height {
        for x in 0..img.width {
            s += luminance(img.pixel(x, y));
        }
    }
    s / (rows * img.width) as f64
}

#[test]
fn a_weakly_coherent_led_washes_out_the_grating_disc_s_colours() {
    // The sun (σ ≈ 60 µm ≫ Λ = 4 µm) keeps the orders sharp: each wavelength leaves at its own
    // angle, so a pixel sees a narrow band — saturated. The LED's radiators (A = 1 mm², Ω = 1e−6 sr:
    // σ ≈ 0.2 µm at 1 m, below Λ) broaden every order far beyond the angle between colours, so
    // the wavelengths overlap in each pixel — pale.
    let render_demo = |name: &str, spp: u32| {
        let scene = load(name, &[("res", "64")], None).expect("demo loads");
        let r = render_full(&scene, spp, 5, 4).expect("renders");
        assert_eq!(r.stats.nonfinite_samples, 0, "{name}");
        r.image
    };
    let sun_img = render_demo("grating-disc/grating-disc-sun.xml", 32);
    let led_img = render_demo("grating-disc/grating-disc-led.xml", 8);
    let (sun, sun_y, sun_n) = highlight_saturation(&sun_img);
    let (led, led_y, led_n) = highlight_saturation(&led_img);
    println!(
        "highlight saturation (xy distance from D65): sun {sun:.3} ({sun_n} px, mean luminance {sun_y:.3}), LED {led:.3} ({led_n} px, mean luminance {led_y:.3}); floor luminance sun {:.5}, LED {:.5}",
        floor_luminance(&sun_img),
        floor_luminance(&led_img)
    );
    // The comparison is at equal irradiance: the diffuse floor is as bright under both (the LED's
    // radiance is set for it; 0.8–1.25 allows for the floor's noise and the LED's nearness).
    let floor = floor_luminance(&led_img) / floor_luminance(&sun_img);
    assert!(
        (0.8..1.25).contains(&floor),
        "floor under the LED / under the sun = {floor}"
    );
    // Both are averages over dozens of pixels or more; the white point (D65) is the lights' colour
    // to within the sun's slight tint, so an LED highlight as saturated as the sun's fails.
    assert!(sun > 0.15, "the sun's orders are saturated: {sun}");
    assert!(sun > 3.0 * led, "sun {sun} vs LED {led}");
}
