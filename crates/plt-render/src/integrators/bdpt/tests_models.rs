//! `bdpt_plt`'s light states against each other: a richer state gives the chosen one's image where the
//! scene does not need it, and the polarimetric rule of `model=auto` is needed (light through a glass
//! sphere is brighter at the rim than the radiometric model says).

use super::plt::with_plt;
use super::{run, scene};
use crate::test_scenes::cornell_spheres_xml;

#[test]
fn the_polarimetric_state_gives_the_coherent_image_where_nothing_reads_coherence() {
    // A silver mirror and a glass sphere: polarisation matters, coherence does not. The polarimetric
    // state is the coherent one without shape matrices, so the images agree to rounding.
    let xml = cornell_spheres_xml(
        20,
        20,
        4,
        r#"<bsdf type="conductor"><string name="material" value="Ag"/></bsdf>"#,
        r#"<bsdf type="dielectric"/>"#,
    );
    let auto = scene(&with_plt(&xml, "auto", 6));
    assert_eq!(
        auto.wave_model.as_ref().unwrap().model.name(),
        "polarimetric"
    );
    let pol = run(&auto, 4, 5, 2, 0);
    let coh = run(&scene(&with_plt(&xml, "coherent", 6)), 4, 5, 2, 0);
    let (mut sa, mut sb) = (0.0f64, 0.0f64);
    for (a, b) in pol.image.data.iter().zip(&coh.image.data) {
        assert!((a - b).abs() <= 1e-5 * b.abs().max(1e-2), "{a} vs {b}");
        sa += *a as f64;
        sb += *b as f64;
    }
    assert!(sb > 0.0 && (sa / sb - 1.0).abs() < 1e-6, "{sa} vs {sb}");
}

/// A glass sphere filling the view in front of a large emitting wall: every camera path crosses two
/// Fresnel interfaces, at grazing angles near the rim.
fn backlit_sphere_xml(model: &str, spp: u32) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="bdpt_plt"><integer name="maxDepth" value="4"/><string name="model" value="{model}"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="24"/>
            <transform name="toWorld"><lookat origin="0, 0, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="{spp}"/></sampler>
            <film type="hdrfilm"><integer name="width" value="24"/><integer name="height" value="24"/><rfilter type="box"/></film>
        </sensor>
        <shape type="sphere"><float name="radius" value="1"/><bsdf type="dielectric"><float name="intIOR" value="2.4"/></bsdf></shape>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="20"/><translate z="-3"/></transform>
            <emitter type="area"><spectrum name="radiance" value="1"/></emitter>
        </shape>
        </scene>"#
    )
}

#[test]
fn light_through_a_glass_sphere_needs_the_polarimetric_model() {
    // Through two interfaces the transmitted power is Σ_{s,p} ½ T₁T₂, more than the radiometric
    // ¼(T₁s + T₁p)(T₂s + T₂p) by ¼(T₁s − T₁p)(T₂s − T₂p) > 0: a few per cent at the rim, none at the
    // centre. Means over the rim, 8 seeds each (a high-index glass, 2.4, for a larger effect); the difference must exceed 5 standard errors.
    let (pol, rad) = (
        scene(&backlit_sphere_xml("auto", 16)),
        scene(&backlit_sphere_xml("radiometric", 16)),
    );
    assert_eq!(
        pol.wave_model.as_ref().unwrap().model.name(),
        "polarimetric"
    );
    let means = |s: &crate::scene::Scene| -> Vec<f64> {
        (0..8)
            .map(|seed| {
                let r = run(s, 16, 100 + seed, 2, 0);
                let (w, c) = (r.image.width, r.image.channels);
                // The rim: 0.5–0.9 of the silhouette's radius (0.96 of the half-width: the sphere
                // subtends asin(1/5) of the 12° half field).
                let (mut sum, mut n) = (0.0, 0);
                for (i, px) in r.image.data.chunks(c).enumerate() {
                    let x = ((i % w) as f64 + 0.5) / w as f64 * 2.0 - 1.0;
                    let y = ((i / w) as f64 + 0.5) / w as f64 * 2.0 - 1.0;
                    let rho = (x * x + y * y).sqrt() / 0.96;
                    if (0.5..0.9).contains(&rho) {
                        sum += px[0] as f64;
                        n += 1;
                    }
                }
                sum / n as f64
            })
            .collect()
    };
    let stats = |v: &[f64]| {
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64;
        (m, (var / v.len() as f64).sqrt())
    };
    let (mp, ep) = stats(&means(&pol));
    let (mr, er) = stats(&means(&rad));
    let se = (ep * ep + er * er).sqrt();
    eprintln!("polarimetric {mp:.5} ± {ep:.5}, radiometric {mr:.5} ± {er:.5}");
    assert!(mp - mr > 5.0 * se, "{mp} vs {mr} (se {se})");
    assert!(mp < 1.1 * mr, "a few per cent, not more: {mp} vs {mr}");
}
