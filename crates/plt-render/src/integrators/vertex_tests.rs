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
