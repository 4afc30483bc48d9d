//! The polarised sky under `bdpt_plt`: the Rayleigh degree k·sin²γ/(1 + cos²γ) at the angle γ from
//! the sun, the electric field perpendicular to the plane through the sun and the view, in the image
//! frame of the Stokes layers.

use super::plt::stokes_sums;
use super::scene;

/// Open sky, the sun at the zenith, a narrow camera looking `elevation` degrees above the horizon.
fn sky_xml(model: &str, polarization: f64, elevation: f64) -> String {
    let (s, c) = elevation.to_radians().sin_cos();
    format!(
        r#"<scene version="0.6.0">
        <integrator type="bdpt_plt"><integer name="maxDepth" value="3"/><string name="model" value="{model}"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="2"/>
            <transform name="toWorld"><lookat origin="0, 0, 0" target="0, {s}, {mc}" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="2"/></sampler>
            <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
        </sensor>
        <emitter type="sky">
            <vector name="sunDirection" x="0" y="1" z="0"/>
            <float name="polarization" value="{polarization}"/>
        </emitter>
        </scene>"#,
        mc = -c
    )
}

#[test]
fn the_sky_is_polarised_perpendicular_to_the_sun_with_the_rayleigh_degree() {
    // Sun at the zenith: every scattering plane through it is vertical, so the field is horizontal,
    // along the image's x̂: S1/S0 = +P, S2 = S3 = 0. P = k sin²γ/(1 + cos²γ) with γ = 90° − elevation;
    // the 2° field spreads γ by ±1°, which moves the mean degree by < 1e−3 at these angles.
    for (elevation, k) in [(10.0f64, 0.8), (45.0, 0.8), (30.0, 1.0)] {
        let g = (90.0 - elevation).to_radians();
        let want = k * g.sin().powi(2) / (1.0 + g.cos().powi(2));
        for model in ["polarimetric", "coherent"] {
            let s = stokes_sums(&sky_xml(model, k, elevation), 2);
            assert!(s[0] > 0.0, "the sky is dark: {s:?}");
            let (p1, p2, p3) = (s[1] / s[0], s[2] / s[0], s[3] / s[0]);
            assert!(
                (p1 - want).abs() < 2e-3 && p2.abs() < 2e-3 && p3.abs() < 1e-6,
                "{model} elevation {elevation}, k {k}: S/S0 = ({p1}, {p2}, {p3}), want ({want}, 0, 0)"
            );
        }
    }
    // polarization = 0: unpolarised; auto then needs no polarisation at all for an empty scene.
    let s = stokes_sums(&sky_xml("polarimetric", 0.0, 10.0), 2);
    assert!(s[0] > 0.0 && (s[1] / s[0]).abs() < 1e-6, "{s:?}");
}

#[test]
fn a_polarised_sky_through_glass_makes_auto_choose_the_polarimetric_model() {
    // One Fresnel event plus the polarised sky: two diattenuating events on a path.
    let xml = sky_xml("auto", 1.0, 30.0).replace(
        "</scene>",
        r#"<shape type="rectangle"><transform name="toWorld"><translate z="-3"/></transform><bsdf type="dielectric"/></shape></scene>"#,
    );
    let s = scene(&xml.replace(
        r#"<integer name="maxDepth" value="3"/>"#,
        r#"<integer name="maxDepth" value="2"/>"#,
    ));
    let c = s.wave_model.as_ref().unwrap();
    assert_eq!(c.model.name(), "polarimetric", "{}", c.reason);
    let unpolarised = scene(&xml.replace(r#"value="1""#, r#"value="0""#).replace(
        r#"<integer name="maxDepth" value="3"/>"#,
        r#"<integer name="maxDepth" value="2"/>"#,
    ));
    assert_eq!(
        unpolarised.wave_model.as_ref().unwrap().model.name(),
        "radiometric"
    );
}
