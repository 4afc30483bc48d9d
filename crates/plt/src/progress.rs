//! The progress bar of `plt render`: on stderr, only when stderr is a terminal and `--quiet` is not
//! given, and only once a render has taken more than a second (short renders print just their
//! summary line). Tiles and passes done, spp reached, elapsed time and ETA; with a time budget the
//! bar fills with the budget instead.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use plt_render::Progress;
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Renders shorter than this show no bar.
const SHOW_AFTER: Duration = Duration::from_secs(1);

pub struct Bar {
    bar: Option<ProgressBar>,
    shown: AtomicBool,
}

impl Bar {
    /// A bar that shows itself after [`SHOW_AFTER`]; none when `quiet` or stderr is no terminal.
    pub fn new(quiet: bool) -> Self {
        let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
            let b = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::hidden());
            b.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{bar:40}] {percent:>3}% {msg}, {elapsed} (eta {eta})",
                )
                .expect("static template")
                .progress_chars("=> "),
            );
            b
        });
        Bar {
            bar,
            shown: AtomicBool::new(false),
        }
    }

    /// Called from the render's worker threads after each tile.
    pub fn update(&self, p: Progress) {
        let Some(bar) = &self.bar else { return };
        if p.elapsed < SHOW_AFTER {
            return;
        }
        if !self.shown.swap(true, Ordering::Relaxed) {
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        match (p.time_budget, p.spp_target) {
            (Some(budget), None) => {
                bar.set_length(budget.as_millis() as u64);
                bar.set_position((p.elapsed.as_millis() as u64).min(budget.as_millis() as u64));
            }
            _ => {
                bar.set_length(p.tiles_total as u64);
                bar.set_position(p.tiles_done as u64);
            }
        }
        let target = p.spp_target.map_or(String::new(), |t| format!("/{t}"));
        let passes = p.passes.map_or(String::new(), |n| format!("/{n}"));
        bar.set_message(format!(
            "{}/{} tiles, pass {}{passes}, {}{target} spp done",
            p.tiles_done, p.tiles_total, p.pass, p.spp_done
        ));
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}
