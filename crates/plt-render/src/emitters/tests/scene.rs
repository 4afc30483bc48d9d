//! Emitters built from XML objects: scene assembly, plugin names, the envmap's file.

use super::*;

#[test]
fn scene_emitters_from_objects() {
    use plt_xml::{Intent, SpectrumValue};
    let geom = square_geometry(1.0);
    let area = object(
        ObjectKind::Emitter,
        "area",
        vec![(
            "radiance",
            Value::Spectrum(SpectrumValue::Constant {
                value: 5.0,
                intent: Intent::Illuminant,
            }),
        )],
    );
    let shape = object(ObjectKind::Shape, "obj", vec![("", Value::Object(area))]);
    let point = object(
        ObjectKind::Emitter,
        "point",
        vec![("position", Value::Point(DVec3::new(0.0, 0.0, 3.0)))],
    );
    let env = object(ObjectKind::Emitter, "constant", vec![]);
    let root = object(
        ObjectKind::Scene,
        "",
        vec![("", Value::Object(point)), ("", Value::Object(env))],
    );
    let mut cache = BuildCache::new();
    let em = build_scene_emitters(&root, &[&shape], &geom, &mut cache).unwrap();
    assert_eq!(em.len(), 3);
    assert_eq!(em.area_light(0), Some(0));
    assert_eq!(em.area_light(1), None);
    assert_eq!(em.infinite().map(|(i, _)| i).collect::<Vec<_>>(), vec![2]);
    for i in 0..3 {
        assert!((em.pmf(i) - 1.0 / 3.0).abs() < 1e-6, "uniform selection");
    }
    let (i, pmf) = em.sample(0.5).unwrap();
    assert_eq!(i, 1);
    assert!((pmf - 1.0 / 3.0).abs() < 1e-6);
    // the area light's radiance is D65 × 5 (Mitsuba 0.6's rule for values in emitters)
    let w = wl();
    let ls = em
        .get(0)
        .sample_li(&geom, Vec3::ZERO, Vec2::new(0.4, 0.4), &w)
        .unwrap();
    assert!((ls.li[0] - 5.0 * d65(w.lambda(0))).abs() < 1e-4 * ls.li[0]);
    // power-based selection weights by power
    let lights = em.lights().to_vec();
    let total: f32 = lights.iter().map(|l| l.power()).sum();
    let by_power = Emitters::new(lights.clone(), 1, LightSelection::Power);
    assert!((by_power.pmf(1) - lights[1].power() / total).abs() < 1e-5);
    // errors: an unknown type, an area light outside a shape
    let bad = object(ObjectKind::Emitter, "skylight", vec![]);
    let ctx = EmitterBuildContext {
        geometry: &geom,
        shape: None,
        sphere: BoundingSphere::of_geometry(&geom),
    };
    let err = build_emitter(&bad, &ctx, &mut cache)
        .unwrap_err()
        .to_string();
    assert!(err.contains("skylight") && err.contains("<test>"), "{err}");
    let lone_area = object(ObjectKind::Emitter, "area", vec![]);
    assert!(build_emitter(&lone_area, &ctx, &mut cache).is_err());
    for t in [
        "area",
        "point",
        "spot",
        "directional",
        "collimated",
        "constant",
        "envmap",
        "sky",
        "sun",
        "sunsky",
    ] {
        assert!(
            is_known_emitter(t),
            "{t}: every Mitsuba 0.6 emitter is implemented"
        );
    }
    assert!(!is_known_emitter("skylight"));
}

#[test]
fn envmap_builds_from_an_exr_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("env.exr");
    plt_image::write_exr(&path, &image(8, 4, |_, _| [1.0; 3])).unwrap();
    let geom = square_geometry(1.0);
    let obj = object(
        ObjectKind::Emitter,
        "envmap",
        vec![
            (
                "filename",
                Value::String(path.to_string_lossy().into_owned()),
            ),
            ("scale", Value::Float(3.0)),
        ],
    );
    let ctx = EmitterBuildContext {
        geometry: &geom,
        shape: None,
        sphere: BoundingSphere::of_geometry(&geom),
    };
    let e = build_emitter(&obj, &ctx, &mut BuildCache::new()).unwrap();
    let w = wl();
    let le = e.le_escaped(Vec3::new(0.3, 0.5, -0.2).normalize(), &w);
    assert!((le[0] - 3.0 * d65(w.lambda(0))).abs() < 1e-3 * le[0]);
    assert!(obj.props.unused().is_empty(), "{:?}", obj.props.unused());
    // a missing file is an error naming it
    let missing = object(
        ObjectKind::Emitter,
        "envmap",
        vec![("filename", Value::String("nope.exr".into()))],
    );
    let err = build_emitter(&missing, &ctx, &mut BuildCache::new())
        .unwrap_err()
        .to_string();
    assert!(err.contains("nope.exr"), "{err}");
}

#[test]
fn empty_and_zero_power_emitters() {
    let e = Emitters::new(vec![], 3, LightSelection::Power);
    assert!(
        e.is_empty() && e.sample(0.3).is_none() && e.pmf(0) == 0.0 && e.area_light(1).is_none()
    );
    assert!(e.le_escaped(Vec3::Z, &wl()).is_black());
    // all-black lights under power selection fall back to uniform instead of never sampling
    let black = Emitter::Point(PointLight::new(Vec3::ZERO, Spectrum::constant(0.0), 1.0));
    let e = Emitters::new(vec![black.clone(), black], 0, LightSelection::Power);
    assert!((e.pmf(1) - 0.5).abs() < 1e-6);
}

#[test]
fn the_sunsky_demo_scene_renders() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../mitsuba_scenes/sunsky/sunsky.xml");
    let options = plt_xml::LoadOptions {
        defines: vec![("res".into(), "24".into()), ("spp".into(), "8".into())],
        ..Default::default()
    };
    let tree = plt_xml::load_file(&path, &options).expect("the demo scene loads");
    let scene = crate::Scene::build(&tree).expect("and builds");
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let opts = crate::RenderOptions {
        threads: 1,
        seed: Some(1),
        ..Default::default()
    };
    let r = crate::render(&scene, &opts, &|_| {}).unwrap();
    assert_eq!(r.stats.nonfinite_samples, 0);
    let img = &r.image;
    assert!(img.data.iter().all(|v| v.is_finite() && *v >= 0.0));
    // the top row is sky: blue over red; the bottom row is sunlit ground: not black
    let row_mean = |y: usize, c: usize| {
        (0..img.width).map(|x| img.pixel(x, y)[c]).sum::<f32>() / img.width as f32
    };
    assert!(row_mean(0, 2) > 1.2 * row_mean(0, 0), "a blue sky");
    assert!(row_mean(img.height - 1, 1) > 0.05, "a lit ground");
}
