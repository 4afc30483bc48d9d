//! The memory a render will need, estimated before anything is allocated, and the check against
//! what the machine has (`MemAvailable` of `/proc/meminfo`; where that is unknown, no check); and
//! afterwards what the process did use at most (`VmHWM` of `/proc/self/status`).
//!
//! The big items scale with the crop window: the film's sums and weights (2 + 3 per image
//! floats per pixel: Σ w, Σ w·α and Σ w·XYZ), the splat film (3 per image), and at the end the developed images and the
//! EXR planes written from them. Per-tile blocks and splat lists are bounded by the tile chunk.

use anyhow::{bail, Result};

/// Bytes per item of a render (see [`estimate`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MemoryEstimate {
    /// Σ w and Σ w·v per pixel, main image and layers.
    pub film: u64,
    /// The splat film (bdpt's light image).
    pub splat_film: u64,
    /// The padded blocks and splat lists of the tiles in flight.
    pub tiles: u64,
    /// Developed images and the EXR planes written from them.
    pub output: u64,
    /// The scene's geometry (meshes, BVHs, instances): already allocated when the estimate is
    /// made, so reported but not counted in [`MemoryEstimate::total`] against the memory left.
    pub geometry: u64,
}

impl MemoryEstimate {
    pub fn total(&self) -> u64 {
        self.film + self.splat_film + self.tiles + self.output
    }
}

/// What a render of a `width`×`height` crop window with `layers` extra layers needs. `tile` is
/// the tile edge, `border` the filter's padding in pixels, `tiles_in_flight` how many tiles are
/// rendered before their results are merged, `splats_per_tile` the splat records a tile pass may
/// hold (0 without a splat film).
#[allow(clippy::too_many_arguments)]
pub fn estimate(
    width: u32,
    height: u32,
    layers: usize,
    splatting: bool,
    tile: u32,
    border: u32,
    tiles_in_flight: u64,
    splats_per_tile: u64,
) -> MemoryEstimate {
    let px = width as u64 * height as u64;
    let images = 1 + layers as u64;
    let f = 4u64;
    let film = px * (2 + 3 * images) * f;
    let splat_film = if splatting { px * 3 * images * f } else { 0 };
    let padded = (tile as u64 + 2 * border as u64).pow(2);
    let tiles_total = px.div_ceil((tile as u64).pow(2).max(1));
    let in_flight = tiles_in_flight.min(tiles_total.max(1));
    let tiles = in_flight
        * (padded * (2 + 3 * images) * f
            + splats_per_tile * std::mem::size_of::<crate::films::Splat>() as u64);
    // develop: XYZ and RGB per image and the alpha; writing: one plane per channel of the file
    // (RGBA per image, the sums, the splat sums, the weight and the alpha sum).
    let output = px * (images * 3 * 2 + 1) * f + px * (4 * images + 3 * images * 2 + 2) * f;
    MemoryEstimate {
        film,
        splat_film,
        tiles,
        output,
        geometry: 0,
    }
}

/// `MemAvailable` of `/proc/meminfo` in bytes; `None` where that is not readable.
pub fn available_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The peak resident set size of this process in bytes (`VmHWM` of `/proc/self/status`); `None`
/// where that is not readable (not Linux).
pub fn peak_resident_bytes() -> Option<u64> {
    parse_vm_hwm(&std::fs::read_to_string("/proc/self/status").ok()?)
}

/// The `VmHWM:` field of a `/proc/<pid>/status` text (`VmHWM:\t  440320 kB`), in bytes.
pub fn parse_vm_hwm(status: &str) -> Option<u64> {
    let line = status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?;
    let mut words = line.split_whitespace();
    let kb: u64 = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(kb * 1024)
}

/// A peak RSS for messages: `430.0 MiB`, or `unknown`.
pub fn format_peak(bytes: Option<u64>) -> String {
    bytes.map_or_else(
        || "unknown".to_string(),
        |b| format!("{:.1} MiB", b as f64 / (1u64 << 20) as f64),
    )
}

fn gib(b: u64) -> f64 {
    b as f64 / (1u64 << 30) as f64
}

/// Refuses an estimate above `available` bytes, with a message giving each item.
pub fn check(est: &MemoryEstimate, width: u32, height: u32, available: Option<u64>) -> Result<()> {
    let Some(avail) = available else {
        return Ok(());
    };
    if est.total() > avail {
        bail!(
            "a {width}x{height} render needs about {:.1} GiB (film sums {:.1}, splat film {:.1}, \
             tiles in flight {:.1}, output {:.1}) but this machine has {:.1} GiB available \
             (the loaded geometry holds {:.1} GiB more): \
             use a smaller film or crop window, or fewer --strategies layers",
            gib(est.total()),
            gib(est.film),
            gib(est.splat_film),
            gib(est.tiles),
            gib(est.output),
            gib(avail),
            gib(est.geometry)
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The film of the example (60000² pixels, no layers) alone is 60000² × 5 floats ×
    /// 4 bytes = 72 GB, and the check refuses it on a 24 GiB machine naming the sizes.
    #[test]
    fn a_huge_film_is_refused_with_its_size() {
        let e = estimate(60000, 60000, 0, false, 16, 2, 64, 0);
        assert_eq!(e.film, 60000u64 * 60000 * 20);
        assert!(e.total() > e.film + e.output / 2);
        let msg = check(&e, 60000, 60000, Some(24 << 30))
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains("60000x60000") && msg.contains("24.0 GiB"),
            "{msg}"
        );
        // a 64×64 render passes
        let small = estimate(64, 64, 0, true, 16, 2, 64, 1000);
        assert!(small.total() < 10 << 20);
        check(&small, 64, 64, Some(24 << 30)).unwrap();
        check(&e, 60000, 60000, None).unwrap();
    }

    /// A status text as Linux 6.x writes it: the field is found among its neighbours (`VmHWM`
    /// before `VmRSS`, which is not the peak) and read in kB.
    #[test]
    fn the_peak_rss_is_vm_hwm_in_kib() {
        let status = "Name:\tplt\nUmask:\t0022\nState:\tR (running)\nVmPeak:\t 1234568 kB\n\
                      VmSize:\t 1200000 kB\nVmLck:\t       0 kB\nVmHWM:\t  440320 kB\n\
                      VmRSS:\t  120000 kB\nThreads:\t3\n";
        assert_eq!(parse_vm_hwm(status), Some(440320 * 1024));
        assert_eq!(format_peak(parse_vm_hwm(status)), "430.0 MiB");
        assert_eq!(parse_vm_hwm("Name:\tplt\nVmRSS:\t 12 kB\n"), None);
        assert_eq!(parse_vm_hwm("VmHWM:\t 12 MB\n"), None, "only kB is known");
        assert_eq!(parse_vm_hwm("VmHWM:\t\n"), None);
        assert_eq!(format_peak(None), "unknown");
        // This process's own, where there is a /proc.
        if std::path::Path::new("/proc/self/status").exists() {
            assert!(peak_resident_bytes().is_some_and(|b| b > 0));
        }
    }
}
