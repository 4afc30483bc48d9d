//! Tiles: the crop window cut into fixed-size rectangles, which [`crate::render`] renders in
//! parallel with rayon and merges in a fixed order.
//!
//! Every sample's value depends only on (pixel, sample index, seed) (see [`crate::sampler`]); each
//! tile splats into its own padded [`ImageBlock`](crate::films::ImageBlock), and the blocks are added
//! into the image in tile order on one thread. So the floating-point sums, and therefore the image,
//! are bit-identical for any number of threads.

/// A rectangle of pixels in crop-window coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    pub index: usize,
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// Progress of a render, passed to the progress callback after each finished tile.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Tiles of this run done, over all passes.
    pub tiles_done: usize,
    /// Tiles of all passes planned (with an open-ended time budget: up to the current pass).
    pub tiles_total: usize,
    /// Samples per pixel of the passes completed (a resumed part included).
    pub spp_done: u64,
    /// The last sample index to reach; `None` with an open-ended time budget.
    pub spp_target: Option<u32>,
    /// The pass of this run under way (1 = first) and the passes planned (`None`: open-ended).
    pub pass: u32,
    pub passes: Option<u32>,
    /// Time since this run's first pass began.
    pub elapsed: std::time::Duration,
    pub time_budget: Option<std::time::Duration>,
}

/// The tiles covering a `width`×`height` window, row by row.
pub fn tiles(width: u32, height: u32, size: u32) -> Vec<Tile> {
    let size = size.max(1);
    let mut out = Vec::new();
    for y in (0..height).step_by(size as usize) {
        for x in (0..width).step_by(size as usize) {
            out.push(Tile {
                index: out.len(),
                x,
                y,
                width: size.min(width - x),
                height: size.min(height - y),
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiles_cover_the_window_once() {
        let t = tiles(37, 20, 16);
        assert_eq!(t.len(), 3 * 2);
        let mut covered = vec![0; 37 * 20];
        for tile in &t {
            for y in tile.y..tile.y + tile.height {
                for x in tile.x..tile.x + tile.width {
                    covered[(y * 37 + x) as usize] += 1;
                }
            }
        }
        assert!(covered.iter().all(|&c| c == 1));
    }
}
