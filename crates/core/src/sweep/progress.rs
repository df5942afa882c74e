//! The progress bar of a sweep on stderr, the one the CLI's `sweep` and
//! Python's `sweep(progress=True)` draw (feature `progress`): elapsed
//! time, bar, cases done of those to run, rate and ETA.

use super::report::{CaseDone, PlanSummary, SweepObserver};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// The bar's template (indicatif).
const TEMPLATE: &str = "{elapsed_precise} [{bar:30}] {pos}/{len} cases, {per_sec}, ETA {eta} {msg}";

/// A [`SweepObserver`] drawing the progress bar.
#[derive(Debug)]
pub struct SweepProgress {
    bar: ProgressBar,
}

impl SweepProgress {
    /// A bar on stderr when `shown` and stderr is a terminal; hidden
    /// otherwise.
    pub fn new(shown: bool) -> SweepProgress {
        let target = if shown && std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = ProgressBar::with_draw_target(Some(0), target);
        if let Ok(style) = ProgressStyle::with_template(TEMPLATE) {
            bar.set_style(style.progress_chars("=> "));
        }
        SweepProgress { bar }
    }

    /// Prints `line` on stderr, above the bar when it is drawn.
    pub fn println(&self, line: &str) {
        if self.bar.is_hidden() {
            eprintln!("{line}");
        } else {
            self.bar.println(line);
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl SweepObserver for SweepProgress {
    fn planned(&self, p: &PlanSummary) {
        self.bar.set_length(p.to_run as u64);
        self.bar.reset_eta();
    }

    fn case_done(&self, _d: &CaseDone<'_>) {
        self.bar.inc(1);
    }
}
