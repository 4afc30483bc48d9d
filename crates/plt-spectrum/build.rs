//! Generates the Jakob–Hanika (2019) RGB → spectrum coefficient table for linear sRGB once per
//! build (into `OUT_DIR`, embedded by `src/rgb.rs`), so no render ever optimises it. The
//! workspace compiles build scripts with `opt-level = 3` (`[profile.*.build-override]`).
//! See `build/rgb2spec_opt.rs` for the optimiser and why it differs from the `rgb2spec` crate's.

#[path = "build/rgb2spec_opt.rs"]
mod opt;

use std::io::Write;
use std::path::PathBuf;

const TABLE_LEN: usize = 95;
include!("src/d65_raw.rs");

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rerun-if-changed=build/rgb2spec_opt.rs");
    println!("cargo:rerun-if-changed=src/d65_raw.rs");
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    let start = std::time::Instant::now();
    use colorbox::tables::cie_1931_xyz as cmf;
    let q = opt::Quadrature::new([cmf::X, cmf::Y, cmf::Z], &D65_RAW);
    // one thread per largest channel
    let parts: Vec<(Vec<f32>, f64)> = std::thread::scope(|s| {
        let q = &q;
        let handles: Vec<_> = (0..3)
            .map(|l| s.spawn(move || opt::optimise(q, l)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("optimiser thread"))
            .collect()
    });
    let secs = start.elapsed().as_secs_f64();
    let worst = parts.iter().map(|p| p.1).fold(0.0f64, f64::max).sqrt();

    let mut bytes = Vec::new();
    bytes.extend_from_slice(b"PLTJH19\0");
    bytes.extend_from_slice(&(opt::RES_XY as u32).to_le_bytes());
    bytes.extend_from_slice(&(opt::RES_Z as u32).to_le_bytes());
    for z in opt::z_knots() {
        bytes.extend_from_slice(&z.to_le_bytes());
    }
    for (data, _) in &parts {
        for v in data {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(out.join("srgb_jh19.table"), &bytes).expect("write the RGB table to OUT_DIR");
    let mut stats = std::fs::File::create(out.join("srgb_jh19_stats.rs")).expect("OUT_DIR");
    writeln!(
        stats,
        "/// Seconds the build script spent optimising the table.\n\
         pub const TABLE_BUILD_SECONDS: f64 = {secs:.3};\n\
         /// Largest CIELAB ΔE between a table entry's target and its fit (z ≥ 10⁻³).\n\
         pub const TABLE_WORST_DELTA_E: f64 = {worst:e};\n\
         /// Size of the embedded table in bytes.\n\
         pub const TABLE_BYTES: usize = {};",
        bytes.len()
    )
    .expect("OUT_DIR");
}
