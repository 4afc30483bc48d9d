//! Texture filtering through the renderer: ray differentials from the camera reach the `bitmap`
//! lookups, and EWA removes the aliasing of a texel checkerboard on a plane seen at grazing
//! angles.

use crate::render::{render, RenderOptions};
use crate::scene::Scene;
use plt_image::{write_png, Image};
use std::path::Path;

/// A 64×64 checkerboard of 4 × 4-texel checks (0 and 1, exact in sRGB).
fn checker_png(dir: &Path) -> std::path::PathBuf {
    let n = 64;
    let mut img = Image::new(n, n, 3);
    for y in 0..n {
        for x in 0..n {
            let v = ((x / 4 + y / 4) % 2) as f32;
            img.pixel_mut(x, y).copy_from_slice(&[v, v, v]);
        }
    }
    let p = dir.join("checker.png");
    write_png(&p, &img).unwrap();
    p
}

/// A 100 × 100 ground plane (y = 0) textured with the checkerboard repeated 8 times per axis
/// (every check ≈ 0.2 units), lit by a directional light (deterministic next-event estimation),
/// seen from 0.5 above it towards the horizon: the checks shrink far below a pixel.
fn grazing_xml(png: &Path, filter: &str) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"><integer name="maxDepth" value="2"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="40"/>
            <transform name="toWorld"><lookat origin="0, 0.5, 0" target="0, 0.2, -10" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="1"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="64"/><integer name="height" value="32"/>
                <rfilter type="box"/>
            </film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld">
                <scale value="50"/><rotate x="1" angle="-90"/><translate z="-49"/>
            </transform>
            <bsdf type="diffuse">
                <texture type="bitmap" name="reflectance">
                    <string name="filename" value="{}"/>
                    <string name="filterType" value="{filter}"/>
                    <float name="uscale" value="32"/><float name="vscale" value="32"/>
                </texture>
            </bsdf>
        </shape>
        <emitter type="directional">
            <vector name="direction" value="0, -1, 0"/>
            <spectrum name="irradiance" value="3.14159"/>
        </emitter>
        </scene>"#,
        png.display()
    )
}

fn render_y(xml: &str, spp: u32, seed: u64) -> Vec<f32> {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    let scene = Scene::build(&tree).unwrap();
    let r = render(
        &scene,
        &RenderOptions {
            spp_override: Some(spp),
            seed: Some(seed),
            threads: 2,
            wavelengths: 16,
            tile_size: 16,
            ..Default::default()
        },
        &|_| {},
    )
    .unwrap();
    assert_eq!(r.stats.nonfinite_samples, 0);
    let img = &r.image;
    (0..img.width * img.height)
        .map(|i| {
            let p = &img.data[i * img.channels..];
            0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2]
        })
        .collect()
}

/// The image rows showing the far part of the plane, from the horizon (row 12) down, where a
/// pixel covers many checks.
const FAR: std::ops::Range<usize> = 12..24;

/// RMS difference over `rows`.
fn rms_rows(a: &[f32], b: &[f32], rows: std::ops::Range<usize>) -> f32 {
    let w = 64;
    let mut s = 0.0;
    let mut n = 0;
    for y in rows {
        for x in 0..w {
            let d = a[y * w + x] - b[y * w + x];
            s += d * d;
            n += 1;
        }
    }
    (s / n as f32).sqrt()
}

/// At 1 spp, nearest lookups alias (each pixel shows one random check, 0 or 1, against a true
/// pixel mean near 0.5); EWA prefilters the footprint the camera's ray differentials give.
/// Reference: the box-filtered pixel average, nearest at 1024 spp (its own noise ≤ 0.5/√1024 ≈
/// 0.016). Measured on this scene (far rows): nearest@1 ≈ 0.46 RMS, EWA@1 ≈ 0.075, trilinear@1
/// ≈ 0.07. The bound 0.15 is twice EWA's error: what remains is not aliasing but the difference
/// between EWA's Gaussian (σ ≈ ½ pixel) and the box pixel filter of the reference.
#[test]
fn ewa_removes_aliasing_at_grazing_angles() {
    let dir = tempfile::tempdir().unwrap();
    let png = checker_png(dir.path());
    let reference = render_y(&grazing_xml(&png, "nearest"), 1024, 1);
    let nearest = render_y(&grazing_xml(&png, "nearest"), 1, 2);
    let ewa = render_y(&grazing_xml(&png, "ewa"), 1, 2);
    let trilinear = render_y(&grazing_xml(&png, "trilinear"), 1, 2);
    let (e_n, e_ewa, e_tri) = (
        rms_rows(&nearest, &reference, FAR),
        rms_rows(&ewa, &reference, FAR),
        rms_rows(&trilinear, &reference, FAR),
    );
    eprintln!(
        "far rows, RMS vs 1024-spp nearest: nearest {e_n:.4}, ewa {e_ewa:.4}, trilinear {e_tri:.4}"
    );
    assert!(e_n > 0.3, "the scene must alias without filtering ({e_n})");
    assert!(e_ewa < 0.15, "EWA aliasing bound exceeded: {e_ewa}");
    assert!(e_tri < e_n, "trilinear {e_tri} vs nearest {e_n}");
}

/// A medium referenced by a shape or a sensor is refused with a located error naming it (a
/// `<ref>` already by the loader, an inline `<medium>` by the scene check, naming its user);
/// one that nothing references is only a warning.
#[test]
fn referenced_media_are_located_errors_naming_the_medium() {
    let scene = |shape_extra: &str, sensor_extra: &str| {
        format!(
            r#"<scene version="0.6.0">
            <medium type="homogeneous" id="fog"><rgb name="sigmaS" value="1"/></medium>
            <sensor type="perspective">{sensor_extra}
                <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
            </sensor>
            <shape type="sphere">{shape_extra}</shape>
            </scene>"#
        )
    };
    let build = |xml: &str| -> Result<Scene, String> {
        let tree = plt_xml::load_str(xml, Path::new("m.xml"), &Default::default())
            .map_err(|e| e.to_string())?;
        Scene::build(&tree).map_err(|e| e.to_string())
    };
    let ok = build(&scene("", "")).unwrap();
    assert!(
        ok.warnings.iter().any(|w| w.contains("medium")),
        "{:?}",
        ok.warnings
    );
    for (shape, sensor, expect) in [
        (
            r#"<ref name="interior" id="fog"/>"#,
            "",
            [
                "m.xml:6",
                "\"fog\" (type \"homogeneous\", declared at m.xml:2",
            ],
        ),
        (
            "",
            r#"<medium type="heterogeneous" id="smoke" name="exterior"/>"#,
            [
                "m.xml:3",
                "\"smoke\" (type \"heterogeneous\") inside <sensor>",
            ],
        ),
    ] {
        let e = build(&scene(shape, sensor)).err().expect("refused");
        assert!(expect.iter().all(|x| e.contains(x)), "{e}");
    }
}

/// bdpt gives its camera-subpath vertices the footprints `path` gives the same hits, so a
/// minified bitmap filters the same under both. On the grazing checkerboard with the light image
/// off (maxDepth 2 then leaves bdpt the single strategy s = 1, t = 2: the camera vertex on the
/// plane connected to the directional light, exactly path's next-event estimate) and the same
/// seed (so the same camera rays), both images agree up to float rounding: the bound 0.01 RMS
/// over the far rows is ~40× below the 0.4 an unfiltered (level-0) lookup on either side gives
/// against the filtered one (measured: nearest@1 vs its reference ≈ 0.46 RMS, above).
#[test]
fn bdpt_filters_textures_like_path() {
    let dir = tempfile::tempdir().unwrap();
    let png = checker_png(dir.path());
    let path_xml = grazing_xml(&png, "ewa");
    let bdpt_xml = path_xml.replace(
        r#"<integrator type="path"><integer name="maxDepth" value="2"/></integrator>"#,
        r#"<integrator type="bdpt"><integer name="maxDepth" value="2"/><boolean name="lightImage" value="false"/></integrator>"#,
    );
    assert_ne!(path_xml, bdpt_xml);
    let p = render_y(&path_xml, 1, 5);
    let b = render_y(&bdpt_xml, 1, 5);
    let unfiltered = render_y(&grazing_xml(&png, "nearest"), 1, 5);
    let (e, e_unfiltered) = (rms_rows(&b, &p, FAR), rms_rows(&unfiltered, &p, FAR));
    eprintln!("far rows, RMS vs path: bdpt {e:.4}, unfiltered path {e_unfiltered:.4}");
    assert!(
        e_unfiltered > 0.2,
        "the scene must alias without filtering ({e_unfiltered})"
    );
    assert!(e < 0.01, "bdpt and path filter differently: {e}");
}
