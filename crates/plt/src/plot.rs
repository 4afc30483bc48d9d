//! Log-log line plots with plotters, rendered into an RGB buffer and written as a PNG through
//! plt-image (atomically). Text uses the bundled DejaVu Sans subset (`data/`), so plotting needs no
//! system fonts.

use anyhow::{bail, Context};
use plotters::prelude::*;
use std::path::Path;

const FONT: &[u8] = include_bytes!("../data/DejaVuSans-subset.ttf");
const SIZE: (u32, u32) = (900, 600);

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid font (a unit test draws with them); failure leaves text undrawn.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// `(label, [(time s, rmse)])` per line: RMSE against time, both axes logarithmic; `x_desc`
/// names the time axis (which clock measured it).
pub fn rmse_vs_time(
    path: &Path,
    title: &str,
    x_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
) -> anyhow::Result<()> {
    register_font();
    let pts: Vec<(f64, f64)> = lines
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .filter(|(t, r)| *t > 0.0 && *r > 0.0 && t.is_finite() && r.is_finite())
        .collect();
    if pts.is_empty() {
        bail!(
            "{}: nothing to plot (no positive time and RMSE)",
            path.display()
        );
    }
    let (t0, t1) = pts
        .iter()
        .fold((f64::MAX, 0.0f64), |a, p| (a.0.min(p.0), a.1.max(p.0)));
    let (r0, r1) = pts
        .iter()
        .fold((f64::MAX, 0.0f64), |a, p| (a.0.min(p.1), a.1.max(p.1)));
    let mut buf = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut buf, SIZE).into_drawing_area();
        let draw = || -> Result<(), Box<dyn std::error::Error + '_>> {
            root.fill(&WHITE)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(title, ("sans-serif", 22))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(70)
                .build_cartesian_2d(
                    (t0 / 1.3..t1 * 1.3).log_scale(),
                    (r0 / 1.3..r1 * 1.3).log_scale(),
                )?;
            chart
                .configure_mesh()
                .x_labels(10)
                .y_labels(10)
                .x_label_formatter(&|v| significant(*v))
                .y_label_formatter(&|v| significant(*v))
                .x_desc(x_desc)
                .y_desc("RMSE against the reference")
                .label_style(("sans-serif", 14))
                .draw()?;
            for (i, (label, p)) in lines.iter().enumerate() {
                let colour = Palette99::pick(i).to_rgba();
                let p: Vec<(f64, f64)> = p
                    .iter()
                    .copied()
                    .filter(|(t, r)| *t > 0.0 && *r > 0.0)
                    .collect();
                chart
                    .draw_series(LineSeries::new(p.clone(), colour.stroke_width(2)))?
                    .label(label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                chart.draw_series(p.iter().map(|&q| Circle::new(q, 4, colour.filled())))?;
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 14))
                .position(SeriesLabelPosition::UpperRight)
                .draw()?;
            root.present()?;
            Ok(())
        };
        draw().map_err(|e| anyhow::anyhow!("{}: cannot draw the plot: {e}", path.display()))?;
    }
    // 8-bit sRGB → linear → 8-bit sRGB through plt-image's PNG writer is exact for every byte value.
    let data: Vec<f32> = buf
        .iter()
        .map(|&b| plt_image::srgb_to_linear(b as f32 / 255.0))
        .collect();
    let img = plt_image::Image::from_data(SIZE.0 as usize, SIZE.1 as usize, 3, data)?;
    plt_image::write_png(path, &img).with_context(|| format!("cannot write {}", path.display()))
}

/// `v` with 3 significant digits and no trailing zeros (axis labels).
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plot is written, has its size, and is not blank: the lines, labels and legend put
    /// coloured and dark pixels on the white background (text needs the bundled font).
    #[test]
    fn plot_is_drawn_with_lines_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("p.png");
        let lines = vec![
            (
                "path".to_string(),
                vec![(1.0, 0.1), (2.0, 0.07), (4.0, 0.05)],
            ),
            (
                "bdpt".to_string(),
                vec![(1.0, 0.05), (2.0, 0.035), (4.0, 0.025)],
            ),
        ];
        rmse_vs_time(&p, "test", "render time (s)", &lines).unwrap();
        let img = plt_image::read_image(&p).unwrap();
        assert_eq!((img.width, img.height), (900, 600));
        let dark = img
            .data
            .chunks_exact(3)
            .filter(|c| c.iter().all(|v| *v < 0.2))
            .count();
        let coloured = img
            .data
            .chunks_exact(3)
            .filter(|c| {
                c.iter().cloned().fold(0.0, f32::max) - c.iter().cloned().fold(1.0, f32::min) > 0.3
            })
            .count();
        assert!(dark > 1000, "{dark} dark pixels: no axes or text");
        assert!(coloured > 500, "{coloured} coloured pixels: no lines");
        // the round trip through linear is exact for 8-bit values
        for b in 0..=255u8 {
            let v = plt_image::linear_to_srgb(plt_image::srgb_to_linear(b as f32 / 255.0));
            assert_eq!((v * 255.0 + 0.5) as u8, b);
        }
        assert!(rmse_vs_time(&dir.path().join("q.png"), "x", "t", &[]).is_err());
        assert_eq!(significant(0.7000000001), "0.7");
        assert_eq!(significant(0.01234567), "0.0123");
        assert_eq!(significant(40.0), "40");
    }
}
