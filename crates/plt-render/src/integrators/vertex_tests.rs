//! The values [`Vertex`] caches when it is made agree with what they cache.

use super::*;
use crate::test_scenes::caustic_xml;
use plt_geometry::Ray;
use std::path::Path;

fn scene(xml: &str) -> Scene {
    let tree = plt_xml::load_str(xml, Path::new("test.xml"), &Default::default()).unwrap();
    Scene::build(&tree).unwrap()
}

/// The surface vertex at the first hit of the ray from `o` along `d`.
fn vertex_at(scene: &Scene, o: Vec3, d: Vec3) -> Vertex<4> {
    let hit = scene.geometry.intersect(&Ray::new(o, d)).expect("a hit");
    Vertex::surface(scene, &hit, -d, SampledSpectrum::splat(1.0), 0.0)
}

/// `connectible` reads the cached `delta_bsdf`: false on the glass sphere (all delta lobes),
/// true on the diffuse floor, each as the vertex's BSDF says.
#[test]
fn connectible_follows_the_bsdf() {
    let s = scene(&caustic_xml(4, 4, 1, 0.5));
    let down = Vec3::new(0.0, -1.0, 0.0);
    let glass = vertex_at(&s, Vec3::new(0.0, 2.0, 0.0), down);
    let floor = vertex_at(&s, Vec3::new(2.0, 2.0, 0.0), down);
    assert!(glass.bsdf(&s).is_delta() && glass.delta_bsdf && !glass.connectible(&s));
    assert!(!floor.bsdf(&s).is_delta() && !floor.delta_bsdf && floor.connectible(&s));
    let cam = Vertex::<4>::camera(Vec3::ZERO, Vec3::Z, SampledSpectrum::splat(1.0));
    assert!(cam.connectible(&s));
}

/// The incident direction's shading-frame coordinates and cosines are cached as the vertex's
/// frame and normals give them.
#[test]
fn incident_terms_are_cached_as_computed() {
    let s = scene(&caustic_xml(4, 4, 1, 0.5));
    let d = Vec3::new(0.3, -1.0, 0.2).normalize();
    for o in [Vec3::new(0.1, 2.0, 0.0), Vec3::new(1.5, 2.0, 0.5)] {
        let v = vertex_at(&s, o, d);
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        assert_eq!(bits(v.wi_local), bits(v.frame.to_local(-d)));
        assert_eq!(v.wi_cos_ns.to_bits(), (-d).dot(v.frame.n).abs().to_bits());
        assert_eq!(v.wi_cos_ng.to_bits(), (-d).dot(v.ng).abs().to_bits());
        assert!(v.wi_cos_ns > 0.0 && v.wi_local.z != 0.0);
    }
}

/// The reflectance looked up once at a vertex is the texture value of the side its `wi` sees
/// (a textured front, a plain back), none for other BSDFs, and `f` through the context that
/// carries it equals `f` without it bit for bit, towards both sides.
#[test]
fn looked_up_reflectance_leaves_f_unchanged() {
    let s = scene(
        r#"<scene version="0.6.0">
        <sensor type="perspective">
            <transform name="toWorld"><lookat origin="0, 0, 4" target="0, 0, 0" up="0, 1, 0"/></transform>
            <film type="hdrfilm"><integer name="width" value="4"/><integer name="height" value="4"/></film>
        </sensor>
        <shape type="rectangle">
            <bsdf type="twosided">
                <bsdf type="diffuse"><texture type="checkerboard" name="reflectance"><rgb name="color0" value="0.1, 0.2, 0.3"/><rgb name="color1" value="0.6"/></texture></bsdf>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.1, 0.4"/></bsdf>
            </bsdf>
        </shape>
        <shape type="sphere"><point name="center" x="5" y="0" z="0"/><bsdf type="roughplastic"/></shape>
        </scene>"#,
    );
    let wl = SampledWavelengths::<4>::sample_visible(0.37);
    let bits = |f: SampledSpectrum<4>| f.0.map(f32::to_bits);
    let up = Vec3::new(0.1, 0.05, 1.0).normalize();
    let cases = [
        (Vec3::new(0.3, 0.6, 2.0), -up, true),
        (Vec3::new(-0.4, 0.2, 2.0), -up, true),
        (Vec3::new(0.3, -0.6, -2.0), up, true),
        (Vec3::new(5.0, 0.0, 3.0), Vec3::new(0.0, 0.0, -1.0), false),
    ];
    let mut fronts = Vec::new();
    for (o, d, diffuse) in cases {
        let v = vertex_at(&s, o, d);
        let mut cached = v;
        cached.look_up_reflectance(&s, &wl);
        assert_eq!(cached.reflectance.is_some(), diffuse, "{o}");
        if let Some(rho) = cached.reflectance {
            let tex = v.bsdf(&s).diffuse_reflectance(v.wi_local).unwrap();
            let ctx = v.context(&s, &wl, TransportMode::Radiance);
            assert_eq!(bits(rho), bits(tex.lookup(&ctx)));
            if v.wi_local.z > 0.0 {
                fronts.push(bits(rho));
            }
        }
        for to in [
            o,
            v.p + Vec3::new(0.7, -0.3, 1.0),
            v.p - Vec3::new(0.2, 0.5, 1.0),
        ] {
            for mode in [TransportMode::Radiance, TransportMode::Importance] {
                let want = v.f(&s, to, &wl, mode);
                assert_eq!(bits(cached.f(&s, to, &wl, mode)), bits(want), "{o} {to}");
            }
        }
        assert!(!v.f(&s, o, &wl, TransportMode::Radiance).is_black());
    }
    // the two front points lie on different checker squares
    assert_eq!(fronts.len(), 2);
    assert_ne!(fronts[0], fronts[1]);
}
