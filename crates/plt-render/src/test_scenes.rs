//! Small scenes written inline, shared by the tests and the benchmark (no files needed).

/// A Cornell-box-like scene made of rectangles: box [−1, 1] × [0, 2] × [−1, 1], red wall at x = −1
/// (left in the image, as in Bitterli's box), green wall at x = +1, a 0.5 × 0.5 light facing down
/// under the ceiling, and Bitterli's camera (at (0, 1, 6.8), looking down −z, fov 19.5°).
pub fn cornell_xml(width: u32, height: u32, spp: u32, rfilter: &str) -> String {
    cornell_with(width, height, spp, rfilter, "")
}

/// The box of [`cornell_xml`] with two spheres (radius 0.4, on the floor, left and right) of the
/// given BSDF elements: a box whose paths meet non-diffuse, polarising or coherence-dependent
/// surfaces.
pub fn cornell_spheres_xml(width: u32, height: u32, spp: u32, left: &str, right: &str) -> String {
    let sphere = |x: f32, bsdf: &str| {
        format!(
            r#"<shape type="sphere"><point name="center" x="{x}" y="0.4" z="0.1"/><float name="radius" value="0.4"/>{bsdf}</shape>"#
        )
    };
    let extra = format!("{}{}", sphere(-0.45, left), sphere(0.45, right));
    cornell_with(width, height, spp, "gaussian", &extra)
}

/// [`cornell_xml`] with `extra` shapes.
fn cornell_with(width: u32, height: u32, spp: u32, rfilter: &str, extra: &str) -> String {
    let wall = |name: &str, matrix: &str, rgb: &str| {
        format!(
            r#"<shape type="rectangle" id="{name}">
                <transform name="toWorld"><matrix value="{matrix}"/></transform>
                <bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="{rgb}"/></bsdf></bsdf>
            </shape>"#
        )
    };
    let white = "0.725, 0.71, 0.68";
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"><integer name="maxDepth" value="8"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="19.5"/>
            <transform name="toWorld"><matrix value="-1 0 0 0 0 1 0 1 0 0 -1 6.8 0 0 0 1"/></transform>
            <sampler type="sobol"><integer name="sampleCount" value="{spp}"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="{width}"/><integer name="height" value="{height}"/>
                <rfilter type="{rfilter}"/>
            </film>
        </sensor>
        {floor}{ceiling}{back}{left}{right}{extra}
        <shape type="rectangle">
            <transform name="toWorld"><matrix value="0.25 0 0 0 0 0 -0.25 1.98 0 0.25 0 0 0 0 0 1"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0, 0, 0"/></bsdf>
            <emitter type="area"><rgb name="radiance" value="17, 12, 4"/></emitter>
        </shape>
        </scene>"#,
        floor = wall("floor", "1 0 0 0 0 0 1 0 0 -1 0 0 0 0 0 1", white),
        ceiling = wall("ceiling", "1 0 0 0 0 0 1 2 0 -1 0 0 0 0 0 1", white),
        back = wall("back", "1 0 0 0 0 1 0 1 0 0 1 -1 0 0 0 1", white),
        left = wall(
            "left",
            "0 0 1 -1 0 1 0 1 -1 0 0 0 0 0 0 1",
            "0.63, 0.065, 0.05"
        ),
        right = wall(
            "right",
            "0 0 1 1 0 1 0 1 -1 0 0 0 0 0 0 1",
            "0.14, 0.45, 0.091"
        ),
    )
}

/// The white furnace: the camera at the centre of a sphere of radius 10 whose inward-facing walls are
/// diffuse with albedo `albedo` and emit a constant (equal-energy) radiance `le`. Every pixel
/// converges to Le / (1 − albedo) in luminance Y.
pub fn furnace_xml(width: u32, spp: u32, albedo: f32, le: f32) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"><integer name="maxDepth" value="-1"/></integrator>
        <sensor type="perspective">
            <float name="fov" value="90"/>
            <sampler type="independent"><integer name="sampleCount" value="{spp}"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="{width}"/><integer name="height" value="{width}"/>
                <rfilter type="box"/>
            </film>
        </sensor>
        <shape type="sphere">
            <float name="radius" value="10"/>
            <boolean name="flipNormals" value="true"/>
            <bsdf type="diffuse"><spectrum name="reflectance" value="{albedo}"/></bsdf>
            <emitter type="area"><spectrum name="radiance" value="{le}" intent="reflectance"/></emitter>
        </shape>
        </scene>"#
    )
}

/// A glass caustic: a `dielectric` sphere (radius 0.5, glass) resting on a diffuse floor under a
/// square area light of half-edge `light_half` at height 3, seen from the front and above. The
/// focused light under the sphere is reachable by `path` only by hitting the light through the
/// glass by chance; bdpt's light tracing finds it directly.
pub fn caustic_xml(width: u32, height: u32, spp: u32, light_half: f32) -> String {
    // radiance scaled so the light's power does not depend on its size
    let radiance = 2.0 / (light_half * light_half);
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"/>
        <sensor type="perspective">
            <float name="fov" value="40"/>
            <transform name="toWorld"><lookat origin="0, 2.2, 3.6" target="0, 0.35, 0" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="{spp}"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="{width}"/><integer name="height" value="{height}"/>
                <rfilter type="box"/>
            </film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="3"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.6, 0.6"/></bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0" y="0.5" z="0"/><float name="radius" value="0.5"/>
            <bsdf type="dielectric"/>
        </shape>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="{light_half}"/><rotate x="1" angle="90"/><translate x="0.4" y="3" z="-0.3"/></transform>
            <emitter type="area"><spectrum name="radiance" value="{radiance}"/></emitter>
        </shape>
        </scene>"#
    )
}

/// An open scene for testing light types: a diffuse floor and a diffuse sphere lit by `emitter`
/// (an `<emitter>` element, or several), seen from the front and above.
pub fn open_xml(width: u32, spp: u32, emitter: &str) -> String {
    format!(
        r#"<scene version="0.6.0">
        <integrator type="path"/>
        <sensor type="perspective">
            <float name="fov" value="45"/>
            <transform name="toWorld"><lookat origin="0, 2, 4" target="0, 0.4, 0" up="0, 1, 0"/></transform>
            <sampler type="independent"><integer name="sampleCount" value="{spp}"/></sampler>
            <film type="hdrfilm">
                <integer name="width" value="{width}"/><integer name="height" value="{width}"/>
                <rfilter type="box"/>
            </film>
        </sensor>
        <shape type="rectangle">
            <transform name="toWorld"><scale value="4"/><rotate x="1" angle="-90"/></transform>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.5, 0.5, 0.5"/></bsdf>
        </shape>
        <shape type="sphere">
            <point name="center" x="0" y="0.6" z="0"/><float name="radius" value="0.6"/>
            <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.2"/></bsdf>
        </shape>
        {emitter}
        </scene>"#
    )
}

/// The integrator element of [`cornell_xml`] and [`cornell_spheres_xml`] (`path`, maxDepth 8).
pub const CORNELL_INTEGRATOR: &str =
    r#"<integrator type="path"><integer name="maxDepth" value="8"/></integrator>"#;

/// A Cornell scene of this module built with its integrator element replaced by `integrator`
/// (benches and tests that compare integrators on one scene).
pub fn build_with_integrator(xml: &str, integrator: &str) -> crate::Scene {
    let text = xml.replace(CORNELL_INTEGRATOR, integrator);
    assert!(
        text.contains(integrator),
        "the box's integrator line changed"
    );
    let tree = plt_xml::load_str(&text, std::path::Path::new("test.xml"), &Default::default())
        .expect("load");
    crate::Scene::build(&tree).expect("build")
}
