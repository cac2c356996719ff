//! The terminal progress display of `rmures run`: one bar over the whole
//! sweep (cells done, cells reused, ETA) and one for the cell in flight
//! (a learner's training epochs, then its Monte Carlo episodes; a spinner
//! while a planner plans).
//!
//! Hidden when asked to be quiet and when standard error is not a terminal
//! (a batch job's log gets no control characters).

use crate::config::Cell;
use crate::runner::{CellResult, RunObserver};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

/// Both bars.
pub struct Progress {
    multi: MultiProgress,
    sweep: ProgressBar,
    cell: ProgressBar,
}

fn style(template: &str) -> ProgressStyle {
    ProgressStyle::with_template(template).expect("valid template")
}

impl Progress {
    /// Bars drawn on standard error, unless `quiet` or it is not a terminal.
    pub fn new(quiet: bool) -> Self {
        let target = if quiet || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let multi = MultiProgress::with_draw_target(target);
        let sweep = multi.add(ProgressBar::new(0));
        sweep.set_style(style(
            "[{elapsed_precise}] {bar:30} {pos}/{len} cells{msg}, ETA {eta}",
        ));
        let cell = multi.add(ProgressBar::new(0));
        cell.set_style(style("{spinner} {prefix} {msg}"));
        Progress { multi, sweep, cell }
    }

    /// True if nothing is drawn.
    pub fn is_hidden(&self) -> bool {
        self.multi.is_hidden()
    }

    /// Removes the bars.
    pub fn finish(&self) {
        self.cell.finish_and_clear();
        self.sweep.finish_and_clear();
    }
}

impl RunObserver for Progress {
    fn sweep_started(&self, cells: usize, reused: usize) {
        self.sweep.set_length(cells as u64);
        self.sweep.set_position(reused as u64);
        if reused > 0 {
            self.sweep.set_message(format!(" ({reused} reused)"));
        }
        // the reused cells took no time: estimate from the cells run now
        self.sweep.reset_eta();
    }
    fn cell_preparing(&self, cell: &Cell) {
        self.cell
            .set_style(style("{spinner} {prefix} {msg} [{elapsed}]"));
        self.cell
            .set_prefix(format!("cell {} {}", cell.index, cell.label()));
        self.cell.set_message("training or planning");
        self.cell.reset();
        self.cell.enable_steady_tick(Duration::from_millis(200));
    }
    fn epochs_done(&self, _cell: &Cell, done: u64, total: u64) {
        if self.cell.length() != Some(total) {
            self.cell.disable_steady_tick();
            self.cell.set_style(style(
                "  {prefix} training {bar:20} {pos}/{len} epochs, ETA {eta}",
            ));
            self.cell.set_length(total);
        }
        self.cell.set_position(done);
    }
    fn cell_started(&self, _cell: &Cell, episodes: u64) {
        self.cell.disable_steady_tick();
        self.cell.set_style(style(
            "  {prefix} Monte Carlo {bar:20} {pos}/{len} episodes",
        ));
        self.cell.set_length(episodes);
        self.cell.set_position(0);
    }
    fn episodes_done(&self, n: u64) {
        self.cell.inc(n);
    }
    fn cell_finished(&self, _cell: &Cell, _r: &CellResult) {
        self.sweep.inc(1);
    }
}
