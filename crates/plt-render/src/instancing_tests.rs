//! `shapegroup` + `instance` through the renderer: 1000 instances render as the same geometry
//! written out flat, in a small fraction of its memory; the Mitsuba 0.6 rules are located errors.

use crate::render::{render, RenderOptions};
use crate::scene::Scene;
use std::fmt::Write;
use std::path::Path;

/// A UV sphere of radius 1 as an OBJ file: 12 rings × 24 segments (528 triangles).
fn sphere_obj(dir: &Path) -> std::path::PathBuf {
    let (rings, segs) = (12, 24);
    let mut s = String::new();
    for i in 0..=rings {
        let th = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..segs {
            let ph = 2.0 * std::f32::consts::PI * j as f32 / segs as f32;
            let (x, y, z) = (th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin());
            writeln!(s, "v {x} {y} {z}").unwrap();
        }
    }
    let v = |i: usize, j: usize| i * segs + (j % segs) + 1;
    for i in 0..rings {
        for j in 0..segs {
            let (a, b, c, d) = (v(i, j), v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
            if i > 0 {
                writeln!(s, "f {a} {b} {c}").unwrap();
            }
            if i + 1 < rings {
                writeln!(s, "f {a} {c} {d}").unwrap();
            }
        }
    }
    let p = dir.join("sphere.obj");
    std::fs::write(&p, s).unwrap();
    p
}

/// The toWorld of sphere `k` of a 10 × 10 × 10 grid (spacing 1, radius 0.3).
fn placement(k: usize) -> String {
    let (x, y, z) = (k % 10, (k / 10) % 10, k / 100);
    format!(
        r#"<transform name="toWorld"><scale value="0.3"/><translate x="{}" y="{}" z="{}"/></transform>"#,
        x as f32 - 4.5,
        y as f32 - 4.5,
        -(z as f32)
    )
}

/// The grid seen from the front, lit by the sky and a directional light; `shapes` is either 1000
/// instances of one group or the 1000 spheres written out.
fn grid_xml(shapes: &str) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"><integer name="maxDepth" value="3"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="50"/>
            <transform name="toWorld"><lookat origin="3, 4, 12" target="0, 0, -4.5" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="8"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="64"/><integer name="height" value="64"/>
                <rfilter type="box"/>
            </film>
        </sensor>
        <bsdf type="diffuse" id="mat"><rgb name="reflectance" value="0.7, 0.4, 0.2"/></bsdf>
        {shapes}
        <emitter type="constant"><spectrum name="radiance" value="0.5"/></emitter>
        <emitter type="directional">
            <vector name="direction" value="-1, -2, -1"/>
            <spectrum name="irradiance" value="2"/>
        </emitter>
        </scene>"#
    )
}

fn instanced(obj: &Path) -> String {
    let mut s = format!(
        r#"<shape type="shapegroup" id="ball">
            <shape type="obj"><string name="filename" value="{}"/><ref id="mat"/></shape>
        </shape>"#,
        obj.display()
    );
    for k in 0..1000 {
        write!(
            s,
            r#"<shape type="instance"><ref id="ball"/>{}</shape>"#,
            placement(k)
        )
        .unwrap();
    }
    s
}

fn flat(obj: &Path) -> String {
    (0..1000)
        .map(|k| {
            format!(
                r#"<shape type="obj"><string name="filename" value="{}"/><ref id="mat"/>{}</shape>"#,
                obj.display(),
                placement(k)
            )
        })
        .collect()
}

fn load(xml: &str) -> Scene {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    Scene::build(&tree).unwrap()
}

fn render_y(scene: &Scene, seed: u64) -> Vec<f64> {
    let opts = RenderOptions {
        seed: Some(seed),
        threads: 2,
        wavelengths: 4,
        ..Default::default()
    };
    let r = render(scene, &opts, &|_| {}).unwrap();
    r.image
        .data
        .chunks_exact(3)
        .map(|p| 0.2126 * p[0] as f64 + 0.7152 * p[1] as f64 + 0.0722 * p[2] as f64)
        .collect()
}

/// Mitsuba's relMSE: mean((a − b)² / (b² + 10⁻²)).
fn relmse(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2) / (y * y + 1e-2))
        .sum::<f64>()
        / a.len() as f64
}

fn mean(a: &[f64]) -> f64 {
    a.iter().sum::<f64>() / a.len() as f64
}

/// 1000 instances against the same 1000 spheres written out. Images: the instanced render
/// (seed 1) against the flat one (seed 2) must differ by no more than two flat renders of
/// different seeds do (the noise floor at 8 spp, measured here, not assumed): relMSE within 1.5×
/// the floor (relMSE of independent renders fluctuates by a few % over 4096 pixels) and image
/// means within 4 standard errors of the per-pixel difference. Memory: the group holds one mesh
/// and one small BVH, the top level 1000 boxes, so it must stay under 5% of the flat geometry's.
#[test]
fn thousand_instances_render_like_flat_geometry_in_a_fraction_of_the_memory() {
    let dir = tempfile::tempdir().unwrap();
    let obj = sphere_obj(dir.path());
    let t0 = std::time::Instant::now();
    let inst = load(&grid_xml(&instanced(&obj)));
    let t_inst = t0.elapsed();
    let t0 = std::time::Instant::now();
    let flat = load(&grid_xml(&flat(&obj)));
    let t_flat = t0.elapsed();
    let (m_inst, m_flat) = (inst.geometry.memory_bytes(), flat.geometry.memory_bytes());
    eprintln!(
        "geometry memory: instanced {m_inst} B (load {t_inst:.2?}), flat {m_flat} B (load {t_flat:.2?}), ratio {:.4}",
        m_inst as f64 / m_flat as f64
    );
    assert!(m_inst * 20 < m_flat, "{m_inst} vs {m_flat}");

    let t0 = std::time::Instant::now();
    let a = render_y(&inst, 1);
    let t_a = t0.elapsed();
    let t0 = std::time::Instant::now();
    let b = render_y(&flat, 2);
    let t_b = t0.elapsed();
    let c = render_y(&flat, 3);
    let floor = relmse(&c, &b);
    let err = relmse(&a, &b);
    let diffs: Vec<f64> = a.iter().zip(&b).map(|(x, y)| x - y).collect();
    let d_mean = mean(&diffs);
    let d_sd =
        (diffs.iter().map(|d| (d - d_mean).powi(2)).sum::<f64>() / diffs.len() as f64).sqrt();
    let se = d_sd / (diffs.len() as f64).sqrt();
    eprintln!(
        "render: instanced {t_a:.2?}, flat {t_b:.2?}; relMSE {err:.5} (noise floor {floor:.5}); \
         means {:.5} vs {:.5} (difference {d_mean:.5}, s.e. {se:.5})",
        mean(&a),
        mean(&b)
    );
    assert!(mean(&b) > 0.05, "the grid must be visible");
    assert!(err < 1.5 * floor, "relMSE {err} vs noise floor {floor}");
    assert!(
        d_mean.abs() < 4.0 * se,
        "means differ by {d_mean} (s.e. {se})"
    );
}

/// Mitsuba 0.6's instancing rules, each an error at the offending element.
#[test]
fn instancing_rules_are_located_errors() {
    let group = |inner: &str| {
        format!(r#"<shape type="shapegroup" id="g"><shape type="sphere">{inner}</shape></shape>"#)
    };
    let cases = [
        (
            group(r#"<emitter type="area"><spectrum name="radiance" value="1"/></emitter>"#)
                + r#"<shape type="instance"><ref id="g"/></shape>"#,
            "may not be emitters",
        ),
        (
            group("") + r#"<shape type="instance"><ref id="g"/><ref id="mat"/></shape>"#,
            "takes none of its own",
        ),
        (
            r#"<shape type="sphere" id="s"/><shape type="instance"><ref id="s"/></shape>"#.into(),
            "not a sphere shape",
        ),
        (
            r#"<shape type="instance"/>"#.into(),
            "exactly one shapegroup",
        ),
        (
            group("")
                + r#"<shape type="shapegroup" id="h"><shape type="instance"><ref id="g"/></shape></shape>"#,
            "does not nest",
        ),
        (
            group("")
                + r#"<shape type="instance"><ref id="g"/><transform name="toWorld"><scale x="0"/></transform></shape>"#,
            "invertible",
        ),
    ];
    for (shapes, expect) in cases {
        let xml = grid_xml(&shapes);
        let tree = plt_xml::load_str(&xml, Path::new("test.xml"), &Default::default()).unwrap();
        let e = Scene::build(&tree).err().expect("refused").to_string();
        assert!(
            e.contains("test.xml:") && e.contains(expect),
            "{expect}: {e}"
        );
    }
}
