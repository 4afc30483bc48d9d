//! Plugin construction from scene objects: registry, shared references, textures from files,
//! errors naming the plugin and the location.

use crate::{
    build_bsdf, build_texture, is_known_bsdf, is_known_texture, Bsdf, BsdfContext, BuildCache,
    Texture,
};
use glam::{Vec2, Vec3};
use plt_image::Image;
use plt_spectrum::SampledWavelengths;
use plt_xml::{Intent, Location, Object, ObjectKind, Properties, Property, SpectrumValue, Value};
use std::sync::Arc;

fn loc() -> Location {
    Location::synthetic("scene.xml")
}

fn object(kind: ObjectKind, ty: &str, props: Vec<(&str, Value)>) -> Arc<Object> {
    Object::build(kind, ty, loc(), props).unwrap()
}

fn rgb(v: [f64; 3]) -> Value {
    Value::Spectrum(SpectrumValue::Rgb {
        rgb: v,
        srgb: false,
        intent: Intent::Reflectance,
    })
}

fn wl() -> SampledWavelengths<4> {
    SampledWavelengths::sample_uniform(0.4)
}

#[test]
fn twosided_diffuse_with_checkerboard_from_objects() {
    let tex = object(
        ObjectKind::Texture,
        "checkerboard",
        vec![
            ("color0", rgb([0.8; 3])),
            ("color1", rgb([0.1; 3])),
            ("uscale", Value::Float(2.0)),
        ],
    );
    let diffuse = object(
        ObjectKind::Bsdf,
        "diffuse",
        vec![("reflectance", Value::Object(tex.clone()))],
    );
    let two = object(
        ObjectKind::Bsdf,
        "twosided",
        vec![("", Value::Object(diffuse.clone()))],
    );
    let mut cache = BuildCache::new();
    let b = build_bsdf(&two, &mut cache).unwrap();
    assert!(matches!(b, Bsdf::TwoSided(_)));
    for o in [&tex, &diffuse, &two] {
        assert!(o.props.unused().is_empty(), "{:?}", o.props.unused());
    }
    let w = wl();
    // uscale 2: u = 0.1 → 0.2 → patch 0 (color0); u = 0.3 → 0.6 → patch 1 (color1)
    let f = |u: f32, wi: Vec3| {
        b.eval(
            wi,
            Vec3::new(0.0, 0.6, 0.8 * wi.z.signum()),
            &BsdfContext::new(Vec2::new(u, 0.1), &w),
        )[0]
    };
    let pi = std::f32::consts::PI;
    assert!((f(0.1, Vec3::Z) - 0.8 / pi).abs() < 1e-5);
    assert!((f(0.3, Vec3::Z) - 0.1 / pi).abs() < 1e-5);
    assert!((f(0.1, -Vec3::Z) - 0.8 / pi).abs() < 1e-5, "two-sided");
    // the same object referenced twice is built once
    let again = build_bsdf(&diffuse, &mut cache).unwrap();
    assert!(matches!(again, Bsdf::Diffuse(_)));
    assert_eq!(cache.num_bsdfs(), 2);
}

#[test]
fn defaults_and_diffuse_reflectance_alias() {
    let mut cache = BuildCache::new();
    let w = wl();
    let ctx = BsdfContext::new(Vec2::ZERO, &w);
    // (the objects stay alive during the build, as in a scene tree: the cache keys by address)
    let plain = object(ObjectKind::Bsdf, "diffuse", vec![]);
    let d = build_bsdf(&plain, &mut cache).unwrap();
    assert!((d.eval(Vec3::Z, Vec3::Z, &ctx)[0] - 0.5 / std::f32::consts::PI).abs() < 1e-6);
    let a = object(
        ObjectKind::Bsdf,
        "diffuse",
        vec![("diffuseReflectance", Value::Float(0.25))],
    );
    let d = build_bsdf(&a, &mut cache).unwrap();
    assert!((d.eval(Vec3::Z, Vec3::Z, &ctx)[0] - 0.25 / std::f32::consts::PI).abs() < 1e-6);
    assert!(a.props.unused().is_empty());
}

#[test]
fn unknown_plugins_are_errors_naming_type_and_location() {
    let mut cache = BuildCache::new();
    let err = build_bsdf(&object(ObjectKind::Bsdf, "irawan", vec![]), &mut cache)
        .unwrap_err()
        .to_string();
    assert!(err.contains("irawan") && err.contains("scene.xml"), "{err}");
    let t = object(ObjectKind::Texture, "wireframe", vec![]);
    let d = object(
        ObjectKind::Bsdf,
        "diffuse",
        vec![("reflectance", Value::Object(t))],
    );
    let err = build_bsdf(&d, &mut cache).unwrap_err().to_string();
    assert!(err.contains("wireframe"), "{err}");
    let none = object(ObjectKind::Bsdf, "twosided", vec![]);
    assert!(build_bsdf(&none, &mut cache).is_err());
    assert!(
        is_known_bsdf("diffuse")
            && is_known_bsdf("twosided")
            && is_known_bsdf("plastic")
            && !is_known_bsdf("irawan")
    );
    assert!(
        is_known_texture("bitmap")
            && is_known_texture("checkerboard")
            && is_known_texture("scale")
            && !is_known_texture("wireframe")
    );
}

#[test]
fn bitmap_texture_from_png_and_exr_files() {
    let dir = tempfile::tempdir().unwrap();
    // 2×2: top-left red, top-right green, bottom-left blue, bottom-right white (linear values
    // that survive 8-bit sRGB quantisation to within 1 %)
    let mut img = Image::new(2, 2, 3);
    img.pixel_mut(0, 0).copy_from_slice(&[0.9, 0.02, 0.02]);
    img.pixel_mut(1, 0).copy_from_slice(&[0.02, 0.9, 0.02]);
    img.pixel_mut(0, 1).copy_from_slice(&[0.02, 0.02, 0.9]);
    img.pixel_mut(1, 1).copy_from_slice(&[0.5, 0.5, 0.5]);
    let png = dir.path().join("t.png");
    let exr = dir.path().join("t.exr");
    plt_image::write_png(&png, &img).unwrap();
    plt_image::write_exr(&exr, &img).unwrap();
    let w = SampledWavelengths::<4>::from_parts([450.0, 540.0, 620.0, 700.0], [1.0; 4]);
    for path in [&png, &exr] {
        let tex = object(
            ObjectKind::Texture,
            "bitmap",
            vec![
                (
                    "filename",
                    Value::String(path.to_string_lossy().into_owned()),
                ),
                ("filterType", Value::String("nearest".into())),
            ],
        );
        let mut cache = BuildCache::new();
        let t = crate::build_texture(&tex, &mut cache).unwrap();
        assert!(matches!(t, Texture::Bitmap(_)));
        assert!(tex.props.unused().is_empty());
        // v = 0 is the top row
        let red = t.eval(Vec2::new(0.25, 0.25), &w);
        let blue = t.eval(Vec2::new(0.25, 0.75), &w);
        let grey = t.eval(Vec2::new(0.75, 0.75), &w);
        assert!(
            red[2] > 3.0 * red[0],
            "red reflects long wavelengths: {red:?}"
        );
        assert!(
            blue[0] > 3.0 * blue[2],
            "blue reflects short wavelengths: {blue:?}"
        );
        for i in 0..4 {
            // grey 0.5 after 8-bit sRGB round trip: within 1 %
            assert!((grey[i] - 0.5).abs() < 0.005, "{grey:?}");
        }
    }
    // relative filename: resolved against the directory of the XML file
    let mut p = Properties::new("bitmap", loc());
    let xml_loc = Location {
        file: Arc::new(dir.path().join("scene.xml")),
        line: 3,
        column: 5,
    };
    p.insert(Property::new(
        "filename",
        Value::String("t.png".into()),
        xml_loc,
    ))
    .unwrap();
    let rel = Arc::new(Object {
        kind: ObjectKind::Texture,
        plugin_type: "bitmap".into(),
        id: None,
        props: p,
        location: loc(),
    });
    assert!(crate::build_texture(&rel, &mut BuildCache::new()).is_ok());
    // a missing file names the file and the property's place
    let missing = object(
        ObjectKind::Texture,
        "bitmap",
        vec![("filename", Value::String("absent.png".into()))],
    );
    let err = crate::build_texture(&missing, &mut BuildCache::new())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("absent.png") && err.contains("scene.xml"),
        "{err}"
    );
}

#[test]
fn gridtexture_scale_and_vertexcolors_build_from_objects() {
    let mut cache = BuildCache::new();
    let grid = object(
        ObjectKind::Texture,
        "gridtexture",
        vec![
            ("color1", rgb([0.8, 0.8, 0.8])),
            ("lineWidth", Value::Float(0.1)),
        ],
    );
    let t = build_texture(&grid, &mut cache).unwrap();
    let w = wl();
    assert!((t.eval(glam::Vec2::new(0.05, 0.5), &w)[0] - 0.8).abs() < 1e-3);
    assert!((t.eval(glam::Vec2::new(0.5, 0.5), &w)[0] - 0.2).abs() < 1e-3);
    assert!((t.max_value() - 0.8).abs() < 1e-3);
    let scale = object(
        ObjectKind::Texture,
        "scale",
        vec![
            ("scale", Value::Float(0.5)),
            ("nested", Value::Object(grid.clone())),
        ],
    );
    let s = build_texture(&scale, &mut cache).unwrap();
    assert!((s.eval(glam::Vec2::new(0.05, 0.5), &w)[0] - 0.4).abs() < 1e-3);
    let empty = object(ObjectKind::Texture, "scale", vec![]);
    let e = build_texture(&empty, &mut cache).unwrap_err().to_string();
    assert!(e.contains("nested texture"), "{e}");
    let vc = object(ObjectKind::Texture, "vertexcolors", vec![]);
    let v = build_texture(&vc, &mut cache).unwrap();
    assert!(cache.uses_vertex_colors());
    let mut tc = crate::texture::TexCoord::point(glam::Vec2::ZERO);
    tc.color = [0.25; 3];
    assert!((v.eval_at(&tc, &w)[0] - 0.25).abs() < 1e-4);
}
