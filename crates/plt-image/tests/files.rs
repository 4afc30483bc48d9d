//! Round trips through files, atomic writes and read errors.

use plt_image::*;
use std::path::Path;

fn gradient(width: usize, height: usize, channels: usize) -> Image {
    let mut img = Image::new(width, height, channels);
    for y in 0..height {
        for x in 0..width {
            let p = img.pixel_mut(x, y);
            p[0] = x as f32 / width as f32;
            p[1] = y as f32 / height as f32;
            p[2] = 0.25 + 10.0 * (x * y) as f32; // HDR values beyond 1
            if channels == 4 {
                p[3] = 0.5;
            }
        }
    }
    img
}

/// Files in `dir` other than `keep` (a failed or finished write must leave no temp file).
fn stray_files(dir: &Path, keep: &[&str]) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| !keep.contains(&n.as_str()))
        .collect()
}

#[test]
fn exr_round_trip_rgb_and_rgba_is_exact() {
    let dir = tempfile::tempdir().unwrap();
    for channels in [3, 4] {
        let img = gradient(7, 5, channels);
        let path = dir.path().join(format!("t{channels}.exr"));
        write_exr(&path, &img).unwrap();
        let back = read_image(&path).unwrap();
        // float EXR with lossless ZIP: bit-exact, orientation and channel order kept
        assert_eq!(back, img);
    }
    assert_eq!(
        stray_files(dir.path(), &["t3.exr", "t4.exr"]),
        Vec::<String>::new()
    );
}

#[test]
fn exr_reads_half_and_luminance_files() {
    use exr::prelude::*;
    let dir = tempfile::tempdir().unwrap();
    // a half-float Y-only file, as some tools write
    let y = vec![
        f16::from_f32(0.5),
        f16::from_f32(2.0),
        f16::from_f32(0.125),
        f16::from_f32(0.0),
    ];
    let ch = AnyChannels::sort(SmallVec::from_vec(vec![AnyChannel::new(
        "Y",
        FlatSamples::F16(y),
    )]));
    let path = dir.path().join("y.exr");
    exr::image::Image::from_channels((2, 2), ch)
        .write()
        .to_file(&path)
        .unwrap();
    let img = read_image(&path).unwrap();
    assert_eq!((img.width, img.height, img.channels), (2, 2, 3));
    assert_eq!(img.rgb(1, 0), [2.0, 2.0, 2.0]);
    assert_eq!(img.rgb(0, 1), [0.125, 0.125, 0.125]);

    // half RGBA through exr's own writer
    let path = dir.path().join("rgba16.exr");
    write_rgba_file(&path, 3, 2, |x, y| {
        (
            f16::from_f32(x as f32),
            f16::from_f32(y as f32),
            f16::from_f32(0.5),
            f16::from_f32(1.0),
        )
    })
    .unwrap();
    let img = read_image(&path).unwrap();
    assert_eq!(img.channels, 4);
    assert_eq!(img.pixel(2, 1), &[2.0, 1.0, 0.5, 1.0]);

    // no colour channel: a clear error naming the file and the channels found
    let ch = AnyChannels::sort(SmallVec::from_vec(vec![AnyChannel::new(
        "Z",
        FlatSamples::F32(vec![1.0; 4]),
    )]));
    let path = dir.path().join("depth.exr");
    exr::image::Image::from_channels((2, 2), ch)
        .write()
        .to_file(&path)
        .unwrap();
    let err = format!("{:#}", read_image(&path).unwrap_err());
    assert!(err.contains("depth.exr") && err.contains("Z"), "{err}");
}

#[test]
fn png_round_trip_within_quantisation() {
    let dir = tempfile::tempdir().unwrap();
    for channels in [3, 4] {
        let mut img = gradient(6, 4, channels);
        img.data.iter_mut().for_each(|v| *v = v.min(1.0));
        let path = dir.path().join(format!("t{channels}.png"));
        write_png(&path, &img).unwrap();
        let back = read_image(&path).unwrap();
        assert_eq!((back.width, back.height, back.channels), (6, 4, channels));
        for (a, b) in img.data.iter().zip(&back.data) {
            // 8-bit sRGB: half a code value is ≤ 0.5/255 in encoded units, and the slope of
            // the decoding is ≤ 2.4·1.055/1.055 ≈ 2.4 → ≤ 0.005 in linear units
            assert!((a - b).abs() < 0.005, "{a} vs {b}");
        }
    }
}

#[test]
fn png_clamps_and_writes_nan_as_zero() {
    let dir = tempfile::tempdir().unwrap();
    let img = Image::from_data(
        3,
        1,
        3,
        vec![f32::NAN, -1.0, 5.0, 0.5, 0.0, 1.0, 1.0, 1.0, 1.0],
    )
    .unwrap();
    let path = dir.path().join("c.png");
    write_png(&path, &img).unwrap();
    let raw = image::open(&path).unwrap().into_rgb8();
    assert_eq!(raw.get_pixel(0, 0).0, [0, 0, 255]);
    // linear 0.5 → sRGB 0.7354 → code 188
    assert_eq!(raw.get_pixel(1, 0).0, [188, 0, 255]);
    assert_eq!(raw.get_pixel(2, 0).0, [255, 255, 255]);
}

#[test]
fn failed_writes_leave_nothing() {
    let img = gradient(4, 4, 3);
    // parent directory missing
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no/such/dir/out.exr");
    let err = format!("{:#}", write_exr(&missing, &img).unwrap_err());
    assert!(err.contains("out.exr"), "{err}");
    assert!(write_png(dir.path().join("none/out.png"), &img).is_err());
    assert_eq!(stray_files(dir.path(), &[]), Vec::<String>::new());

    // an invalid image is rejected before anything is created
    let bad = Image {
        width: 2,
        height: 2,
        channels: 3,
        data: vec![0.0; 5],
    };
    assert!(write_exr(dir.path().join("bad.exr"), &bad).is_err());
    assert!(write_png(dir.path().join("bad.png"), &bad).is_err());
    assert_eq!(stray_files(dir.path(), &[]), Vec::<String>::new());

    // the destination is a directory: the rename fails, the temp file is removed
    std::fs::create_dir(dir.path().join("taken.exr")).unwrap();
    assert!(write_exr(dir.path().join("taken.exr"), &img).is_err());
    assert_eq!(
        stray_files(dir.path(), &["taken.exr"]),
        Vec::<String>::new()
    );
}

#[cfg(unix)]
#[test]
fn write_into_read_only_dir_fails_and_keeps_old_file() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("old.exr");
    let old = gradient(2, 2, 3);
    write_exr(&path, &old).unwrap();
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o555)).unwrap();
    let probe = dir.path().join("probe");
    let writable_anyway = std::fs::File::create(&probe).is_ok(); // running as root
    let result = write_exr(&path, &gradient(3, 3, 3));
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o755)).unwrap();
    if writable_anyway {
        // root ignores directory permissions; nothing to check beyond success
        assert!(result.is_ok());
        return;
    }
    assert!(result.is_err());
    // the old file is intact and no temp file appeared
    assert_eq!(read_image(&path).unwrap(), old);
    assert_eq!(stray_files(dir.path(), &["old.exr"]), Vec::<String>::new());
}

#[test]
fn successful_overwrite_replaces_whole_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("o.exr");
    write_exr(&path, &gradient(8, 8, 4)).unwrap();
    let small = gradient(2, 3, 3);
    write_image(&path, &small).unwrap();
    assert_eq!(read_image(&path).unwrap(), small);
    assert!(write_image(dir.path().join("x.tiff"), &small).is_err());
    assert_eq!(stray_files(dir.path(), &["o.exr"]), Vec::<String>::new());
}

#[test]
fn read_errors_name_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let err = format!(
        "{:#}",
        read_image(dir.path().join("missing.exr")).unwrap_err()
    );
    assert!(err.contains("missing.exr"), "{err}");
    let junk = dir.path().join("junk.png");
    std::fs::write(&junk, b"not an image at all").unwrap();
    let err = format!("{:#}", read_image(&junk).unwrap_err());
    assert!(err.contains("junk.png"), "{err}");
    let trunc = dir.path().join("trunc.exr");
    let full = dir.path().join("full.exr");
    write_exr(&full, &gradient(16, 16, 3)).unwrap();
    let bytes = std::fs::read(&full).unwrap();
    std::fs::write(&trunc, &bytes[..bytes.len() / 2]).unwrap();
    let err = format!("{:#}", read_image(&trunc).unwrap_err());
    assert!(err.contains("trunc.exr"), "{err}");
}

#[test]
fn jpeg_is_decoded_to_linear() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.jpg");
    let grey = image::RgbImage::from_pixel(8, 8, image::Rgb([128, 128, 128]));
    grey.save(&path).unwrap();
    let img = read_image(&path).unwrap();
    assert_eq!((img.width, img.height, img.channels), (8, 8, 3));
    // code 128 ± 1 (JPEG is lossy on flat areas by at most a code value or so) → 0.2158 linear
    for v in &img.data {
        assert!((v - 0.2158).abs() < 0.01, "{v}");
    }
}

/// A directory nobody may create files in, root included (the read-only test above cannot
/// deny root): /proc on Linux.
#[cfg(target_os = "linux")]
#[test]
fn write_into_proc_fails_cleanly() {
    let img = gradient(2, 2, 3);
    let path = Path::new("/proc/plt-image-test-out.exr");
    let err = format!("{:#}", write_exr(path, &img).unwrap_err());
    assert!(err.contains("plt-image-test-out.exr"), "{err}");
    assert!(write_png("/proc/plt-image-test-out.png", &img).is_err());
    assert!(!path.exists());
}

/// A finished image is an ordinary file (0666 less the umask), not the 0600 of a temporary file.
#[cfg(unix)]
#[test]
fn written_images_have_ordinary_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let img = plt_image::Image::new(2, 2, 3);
    for name in ["a.exr", "a.png"] {
        let p = dir.path().join(name);
        plt_image::write_image(&p, &img).unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert!(
            mode & 0o044 != 0 || mode == 0o600 && umask_is_077(),
            "{name}: mode {mode:o}"
        );
    }
}

#[cfg(unix)]
fn umask_is_077() -> bool {
    // The test only asserts group/other read access when the umask allows it; check the umask by
    // creating a plain file.
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("probe");
    std::fs::write(&p, b"x").unwrap();
    std::fs::metadata(&p).unwrap().permissions().mode() & 0o077 == 0
}

/// Named layers: written as `name.R` … channels of one part, read back bit-exactly by name; the
/// unnamed layer stays what `read_image` returns; bad layers are refused before anything is written.
#[test]
fn exr_layers_round_trip_and_bad_layers_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("layers.exr");
    let main = gradient(6, 4, 3);
    let mut other = gradient(6, 4, 3);
    other.data.iter_mut().for_each(|v| *v = 3.0 - *v);
    let layers = vec![
        ("s1t2".to_string(), other.clone()),
        ("s1t2.unweighted".to_string(), gradient(6, 4, 4)),
    ];
    write_exr_layers(&path, &main, &layers).unwrap();
    assert_eq!(read_image(&path).unwrap(), main);
    assert_eq!(read_exr_layer(&path, "s1t2").unwrap(), other);
    assert_eq!(
        read_exr_layer(&path, "s1t2.unweighted").unwrap(),
        gradient(6, 4, 4)
    );
    let e = read_exr_layer(&path, "s9t9").unwrap_err();
    assert!(format!("{e:#}").contains("layer s9t9"), "{e:#}");

    let bad = dir.path().join("bad.exr");
    for layers in [
        vec![("small".to_string(), gradient(5, 4, 3))],
        vec![
            ("a".to_string(), other.clone()),
            ("a".to_string(), other.clone()),
        ],
        vec![("has space".to_string(), other.clone())],
    ] {
        assert!(write_exr_layers(&bad, &main, &layers).is_err());
        assert!(!bad.exists());
    }
    assert_eq!(
        stray_files(dir.path(), &["layers.exr"]),
        Vec::<String>::new()
    );
}
