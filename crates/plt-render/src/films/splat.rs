//! The splat film: contributions that land anywhere on the film (bdpt's light tracing, t = 1),
//! accumulated unnormalised and divided by the sample count when developed — not by filter weight,
//! which would bias them (Veach 1997, §10.3.4; Mitsuba 0.6's light image).
//!
//! A splat of value v at film position p adds `v · h(c − p) / ∫h` to every pixel centre c within
//! the filter's radius: the filter normalised to unit integral, so a splat's expected contribution
//! to a pixel is the same measurement the camera samples make (their filter-weighted average).
//!
//! Determinism: integrators record splats per tile as [`Splat`]s; [`SplatFilm::apply`] adds a set
//! of tiles' records in tile order, record order within a tile, in parallel over horizontal bands
//! of the film (each pixel belongs to one band and sees the records in the same order whatever the
//! thread count). So images stay bit-identical for any `--threads`.

use super::round::{ceil_i32, floor_i32};
use crate::rfilters::{FilterProfile, RFilter};
use glam::Vec2;
use rayon::prelude::*;

/// One contribution at a film position (crop-window pixel coordinates), in XYZ, for image
/// `layer` (0 = main).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Splat {
    pub pos: Vec2,
    pub xyz: [f32; 3],
    pub layer: u32,
}

/// Rows of the film per band of the parallel application.
const BAND_ROWS: usize = 16;

/// Pixels per row whose x weights a splat evaluates once (wider footprints evaluate per pixel).
const MAX_FOOTPRINT: usize = 34;

/// The accumulated splats of a crop window, for the main image and `layers` extra layers.
#[derive(Clone, Debug, PartialEq)]
pub struct SplatFilm {
    pub width: u32,
    pub height: u32,
    pub layers: usize,
    /// Per pixel 3 values per image (main first).
    data: Vec<f32>,
    /// 1 / ∫h over the plane.
    inv_integral: f32,
}

impl SplatFilm {
    pub fn new(width: u32, height: u32, layers: usize, filter: &RFilter) -> Self {
        SplatFilm {
            width,
            height,
            layers,
            data: vec![0.0; width as usize * height as usize * 3 * (1 + layers)],
            inv_integral: 1.0 / filter.integral(),
        }
    }

    /// Adds `tiles` (each a list of splats, in tile order) with the filter `filter` (the renderer
    /// passes its [`FilterTable`](crate::rfilters::FilterTable)); a splat's x weights are
    /// evaluated once, not once per row.
    ///
    /// The splats are first sorted into the bands their rows touch (a stable counting sort, so a
    /// band's list keeps tile and record order); each band then walks only its own splats, rather
    /// than every band testing every splat (64 bands × millions of splats on a 1024² film).
    pub fn apply(&mut self, filter: &(impl FilterProfile + Sync), tiles: &[Vec<Splat>]) {
        if tiles.iter().all(|t| t.is_empty()) {
            return;
        }
        let (w, stride) = (self.width as usize, 3 * (1 + self.layers));
        let row_len = w * stride;
        let (inv, r) = (self.inv_integral, filter.radius());
        let (width, height) = (self.width as i32, self.height as i32);
        // The film rows a splat touches: pixel rows whose centre is within r of it.
        let rows_of = |s: &Splat| {
            let y_lo = ceil_i32(s.pos.y - 0.5 - r).max(0);
            let y_hi = floor_i32(s.pos.y - 0.5 + r).min(height - 1);
            (y_lo, y_hi)
        };
        let bands = (self.height as usize).div_ceil(BAND_ROWS);
        let band_span = |s: &Splat| {
            let (y_lo, y_hi) = rows_of(s);
            (y_lo <= y_hi).then_some((y_lo as usize / BAND_ROWS, y_hi as usize / BAND_ROWS))
        };
        let mut start = vec![0usize; bands + 1];
        for s in tiles.iter().flatten() {
            if let Some((b0, b1)) = band_span(s) {
                start[b0 + 1..=b1 + 1].iter_mut().for_each(|c| *c += 1);
            }
        }
        for b in 0..bands {
            start[b + 1] += start[b];
        }
        // Each band's splats at start[band]..start[band + 1], in tile and record order (the
        // placeholder is overwritten: every slot is filled).
        let Some(first) = tiles.iter().flatten().next() else {
            return;
        };
        let mut order = vec![first; start[bands]];
        let mut next = start.clone();
        for s in tiles.iter().flatten() {
            if let Some((b0, b1)) = band_span(s) {
                for n in &mut next[b0..=b1] {
                    order[*n] = s;
                    *n += 1;
                }
            }
        }
        self.data
            .par_chunks_mut(BAND_ROWS * row_len)
            .enumerate()
            .for_each(|(band, rows)| {
                let y_band = (band * BAND_ROWS) as i32;
                let y_end = y_band + (rows.len() / row_len) as i32;
                for &s in &order[start[band]..start[band + 1]] {
                    let (y_lo, y_hi) = rows_of(s);
                    let (y_lo, y_hi) = (y_lo.max(y_band), y_hi.min(y_end - 1));
                    if y_hi < y_lo {
                        continue;
                    }
                    let x_lo = ceil_i32(s.pos.x - 0.5 - r).max(0);
                    let x_hi = floor_i32(s.pos.x - 0.5 + r).min(width - 1);
                    let o = 3 * s.layer as usize;
                    let nx = (x_hi - x_lo + 1).max(0) as usize;
                    let mut wx = [0.0f32; MAX_FOOTPRINT];
                    let tabulated = nx <= MAX_FOOTPRINT;
                    if tabulated {
                        for (k, w) in wx.iter_mut().enumerate().take(nx) {
                            *w = filter.eval_1d((x_lo + k as i32) as f32 + 0.5 - s.pos.x);
                        }
                    }
                    for y in y_lo..=y_hi {
                        let wy = filter.eval_1d(y as f32 + 0.5 - s.pos.y);
                        if wy == 0.0 {
                            continue;
                        }
                        let row = (y - y_band) as usize * row_len;
                        for x in x_lo..=x_hi {
                            let wx = if tabulated {
                                wx[(x - x_lo) as usize]
                            } else {
                                filter.eval_1d(x as f32 + 0.5 - s.pos.x)
                            };
                            let wgt = wy * wx * inv;
                            if wgt == 0.0 {
                                continue;
                            }
                            let px = &mut rows[row + x as usize * stride + o..][..3];
                            px[0] += wgt * s.xyz[0];
                            px[1] += wgt * s.xyz[1];
                            px[2] += wgt * s.xyz[2];
                        }
                    }
                }
            });
    }

    /// The raw unnormalised sums, per pixel row-major: XYZ of the main image, then of each layer.
    pub fn data(&self) -> &[f32] {
        &self.data
    }

    /// A film from raw sums as [`SplatFilm::data`] returns them; `None` when the length does not
    /// match.
    pub fn from_data(
        width: u32,
        height: u32,
        layers: usize,
        filter: &RFilter,
        data: Vec<f32>,
    ) -> Option<Self> {
        let f = SplatFilm {
            data,
            ..SplatFilm::new(0, 0, layers, filter)
        };
        let f = SplatFilm { width, height, ..f };
        (f.data.len() == width as usize * height as usize * 3 * (1 + layers)).then_some(f)
    }

    /// Adds the sums of `other` (same size and layers).
    pub fn add(&mut self, other: &SplatFilm) {
        debug_assert_eq!(self.data.len(), other.data.len());
        for (a, b) in self.data.iter_mut().zip(&other.data) {
            *a += b;
        }
    }

    /// The accumulated values of image `layer` times `scale` (1/spp), row-major.
    pub fn develop(&self, layer: usize, scale: f32) -> Vec<[f32; 3]> {
        let (stride, o) = (3 * (1 + self.layers), 3 * layer);
        self.data
            .chunks_exact(stride)
            .map(|p| [p[o] * scale, p[o + 1] * scale, p[o + 2] * scale])
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rfilters::{BoxFilter, Gaussian};

    #[test]
    fn a_splat_integrates_to_its_value_and_lands_in_its_layer() {
        // Far from the borders, the splatted weights of the normalised filter sum to 1: the
        // pixel-centre sum of a Gaussian of σ = 1 px equals its integral to ~1e-4 (Poisson
        // summation, e^(−2π²σ²) plus the kink at the truncation radius). At σ = ½ the sum ripples
        // by ±0.7 % with the sub-pixel position; its mean over positions is still exactly 1.
        let f = RFilter::Gaussian(Gaussian::new(1.0));
        let mut film = SplatFilm::new(32, 40, 1, &f);
        let tiles = vec![vec![
            Splat {
                pos: Vec2::new(10.3, 20.7),
                xyz: [1.0, 2.0, 4.0],
                layer: 0,
            },
            Splat {
                pos: Vec2::new(20.5, 30.5),
                xyz: [3.0, 3.0, 3.0],
                layer: 1,
            },
        ]];
        film.apply(&f, &tiles);
        let main = film.develop(0, 1.0);
        let layer = film.develop(1, 0.5);
        let sum = |img: &[[f32; 3]], c: usize| img.iter().map(|p| p[c] as f64).sum::<f64>();
        assert!((sum(&main, 0) - 1.0).abs() < 1e-3 && (sum(&main, 2) - 4.0).abs() < 4e-3);
        assert!((sum(&layer, 1) - 1.5).abs() < 2e-3, "{}", sum(&layer, 1));
        // the layer-1 splat did not touch the main image near its position
        assert_eq!(main[30 * 32 + 20], [0.0; 3]);
        // box filter of radius ½: the whole value lands in one pixel
        let b = RFilter::Box(BoxFilter { radius: 0.5 });
        let mut film = SplatFilm::new(4, 4, 0, &b);
        film.apply(
            &b,
            &[vec![Splat {
                pos: Vec2::new(2.3, 1.6),
                xyz: [1.0; 3],
                layer: 0,
            }]],
        );
        let img = film.develop(0, 1.0);
        assert_eq!(img[4 + 2], [1.0; 3]);
        assert_eq!(img.iter().filter(|p| p[0] != 0.0).count(), 1);
    }

    #[test]
    fn bands_do_not_change_the_result() {
        // Splats across band borders (16 rows) give the same pixels as a band-free reference sum.
        let f = RFilter::Gaussian(Gaussian::new(0.5));
        let splats: Vec<Splat> = (0..200)
            .map(|i| Splat {
                pos: Vec2::new((i * 7 % 30) as f32 + 0.37, (i * 13 % 50) as f32 + 0.61),
                xyz: [i as f32, 1.0, 0.5],
                layer: 0,
            })
            .collect();
        let mut film = SplatFilm::new(30, 50, 0, &f);
        film.apply(&f, std::slice::from_ref(&splats));
        let img = film.develop(0, 1.0);
        let inv = 1.0 / f.integral();
        for (y, x) in [
            (15usize, 3usize),
            (16, 3),
            (31, 20),
            (32, 29),
            (0, 0),
            (49, 10),
        ] {
            let mut want = 0.0f32;
            for s in &splats {
                let w = f.eval(x as f32 + 0.5 - s.pos.x, y as f32 + 0.5 - s.pos.y) * inv;
                want += w * s.xyz[0];
            }
            let got = img[y * 30 + x][0];
            assert!(
                (got - want).abs() <= 1e-4 * want.abs().max(1.0),
                "({x}, {y}): {got} vs {want}"
            );
        }
    }

    /// The bands' bucketed lists give every pixel the same sum, in the same order, as adding all
    /// splats one after another over the whole film: bit for bit, with splats across band
    /// borders, off the film, non-finite, in two layers and several tiles.
    #[test]
    fn band_buckets_equal_the_serial_sum_bit_for_bit() {
        let f = RFilter::Gaussian(Gaussian::new(0.5));
        let (w, h) = (37usize, 70usize);
        let mut tiles: Vec<Vec<Splat>> = (0..5)
            .map(|t| {
                (0..300)
                    .map(|i| Splat {
                        pos: Vec2::new(
                            ((i * 7 + t * 3) % 41) as f32 - 2.0 + 0.013 * i as f32 % 1.0,
                            ((i * 13 + t * 11) % 76) as f32 - 3.0 + 0.029 * i as f32 % 1.0,
                        ),
                        xyz: [i as f32 * 0.1, 1.0 + t as f32, 0.5],
                        layer: (i % 2) as u32,
                    })
                    .collect()
            })
            .collect();
        tiles[2].push(Splat {
            pos: Vec2::new(f32::NAN, 5.0),
            xyz: [1.0; 3],
            layer: 0,
        });
        tiles[3].push(Splat {
            pos: Vec2::new(3.0, f32::INFINITY),
            xyz: [1.0; 3],
            layer: 1,
        });
        let mut film = SplatFilm::new(w as u32, h as u32, 1, &f);
        film.apply(&f, &tiles);
        let (inv, r, stride) = (1.0 / f.integral(), f.radius(), 6);
        let mut want = vec![0.0f32; w * h * stride];
        for s in tiles.iter().flatten() {
            let y_lo = ceil_i32(s.pos.y - 0.5 - r).max(0);
            let y_hi = floor_i32(s.pos.y - 0.5 + r).min(h as i32 - 1);
            let x_lo = ceil_i32(s.pos.x - 0.5 - r).max(0);
            let x_hi = floor_i32(s.pos.x - 0.5 + r).min(w as i32 - 1);
            for y in y_lo..=y_hi {
                let wy = f.eval_1d(y as f32 + 0.5 - s.pos.y);
                for x in x_lo..=x_hi {
                    let wgt = wy * f.eval_1d(x as f32 + 0.5 - s.pos.x) * inv;
                    if wy == 0.0 || wgt == 0.0 {
                        continue;
                    }
                    let o = (y as usize * w + x as usize) * stride + 3 * s.layer as usize;
                    (0..3).for_each(|c| want[o + c] += wgt * s.xyz[c]);
                }
            }
        }
        let got: Vec<u32> = film.data().iter().map(|v| v.to_bits()).collect();
        let want: Vec<u32> = want.iter().map(|v| v.to_bits()).collect();
        assert_eq!(got, want);
        assert!(film.data().iter().any(|&v| v > 0.0));
    }
}
