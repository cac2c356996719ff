//! The terminal progress display of `rmures run`: one bar over the whole
//! sweep (cells done, cells reused, ETA) and one for each cell in flight
//! (a learner's training epochs, then its Monte Carlo episodes; a spinner
//! while a planner plans). Several cells run at once on several threads,
//! so a cell's bar comes and goes with it.
//!
//! Hidden when asked to be quiet and when standard error is not a terminal
//! (a batch job's log gets no control characters).

use crate::config::Cell;
use crate::runner::{CellResult, RunObserver};
use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::HashMap;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::Duration;

/// The sweep's bar and the bars of the cells in flight.
pub struct Progress {
    multi: MultiProgress,
    sweep: ProgressBar,
    /// By cell index.
    cells: Mutex<HashMap<usize, ProgressBar>>,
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
        Progress {
            multi,
            sweep,
            cells: Mutex::new(HashMap::new()),
        }
    }

    /// True if nothing is drawn.
    pub fn is_hidden(&self) -> bool {
        self.multi.is_hidden()
    }

    /// Removes the bars.
    pub fn finish(&self) {
        for bar in self.cells.lock().expect("bars").drain().map(|(_, b)| b) {
            bar.finish_and_clear();
        }
        self.sweep.finish_and_clear();
    }

    /// Clears a cell's bar off the display.
    fn retire(&self, bar: ProgressBar) {
        bar.finish_and_clear();
        self.multi.remove(&bar);
    }

    /// `f` on the bar of `cell`, if it is in flight.
    fn with_bar(&self, cell: &Cell, f: impl FnOnce(&ProgressBar)) {
        if let Some(bar) = self.cells.lock().expect("bars").get(&cell.index) {
            f(bar);
        }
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
        let bar = self.multi.add(ProgressBar::new(0));
        bar.set_style(style("{spinner} {prefix} {msg} [{elapsed}]"));
        bar.set_prefix(format!("cell {} {}", cell.index, cell.label()));
        bar.set_message("training or planning");
        bar.enable_steady_tick(Duration::from_millis(200));
        if let Some(old) = self.cells.lock().expect("bars").insert(cell.index, bar) {
            self.retire(old);
        }
    }
    fn epochs_done(&self, cell: &Cell, done: u64, total: u64) {
        self.with_bar(cell, |bar| {
            if bar.length() != Some(total) {
                bar.disable_steady_tick();
                bar.set_style(style(
                    "  {prefix} training {bar:20} {pos}/{len} epochs, ETA {eta}",
                ));
                bar.set_length(total);
            }
            bar.set_position(done);
        });
    }
    fn cell_started(&self, cell: &Cell, episodes: u64) {
        self.with_bar(cell, |bar| {
            bar.disable_steady_tick();
            bar.set_style(style(
                "  {prefix} Monte Carlo {bar:20} {pos}/{len} episodes",
            ));
            bar.set_length(episodes);
            bar.set_position(0);
        });
    }
    fn episodes_done(&self, cell: &Cell, n: u64) {
        self.with_bar(cell, |bar| bar.inc(n));
    }
    fn cell_finished(&self, cell: &Cell, _r: &CellResult) {
        let bar = self.cells.lock().expect("bars").remove(&cell.index);
        if let Some(bar) = bar {
            self.retire(bar);
        }
        self.sweep.inc(1);
    }
}
