//! The progress report of a sweep on stderr, the one the CLI's `sweep` and
//! Python's `sweep(progress=True)` draw (feature `progress`): on a terminal
//! a bar (elapsed time, bar, cases done of those to run, rate, ETA); when
//! stderr is not a terminal (a batch log, a Slurm job, a notebook's server)
//! plain lines at the rule of [`super::eta::LineSchedule`]. The ETA counts
//! the cases running in parallel ([`super::eta::eta`]).

use super::eta::{LineSchedule, clock, eta, plain_line};
use super::report::{CaseDone, PlanSummary, SweepObserver};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The bar's template (indicatif); `{msg}` holds our ETA.
const TEMPLATE: &str = "{elapsed_precise} [{bar:30}] {pos}/{len} cases, {per_sec}{msg}";

/// How the report is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Bar,
    Lines,
    Off,
}

#[derive(Debug)]
struct Counts {
    start: Instant,
    total: usize,
    jobs: usize,
    done: usize,
    failed: usize,
    case_time: Duration,
    lines: LineSchedule,
}

/// A [`SweepObserver`] drawing the progress report.
#[derive(Debug)]
pub struct SweepProgress {
    bar: ProgressBar,
    mode: Mode,
    counts: Mutex<Counts>,
}

impl SweepProgress {
    /// A bar on stderr when `shown` and stderr is a terminal, plain lines
    /// when `shown` and it is not, nothing otherwise.
    pub fn new(shown: bool) -> SweepProgress {
        let mode = match (shown, std::io::stderr().is_terminal()) {
            (false, _) => Mode::Off,
            (true, true) => Mode::Bar,
            (true, false) => Mode::Lines,
        };
        let target = if mode == Mode::Bar {
            ProgressDrawTarget::stderr()
        } else {
            ProgressDrawTarget::hidden()
        };
        let bar = ProgressBar::with_draw_target(Some(0), target);
        if let Ok(style) = ProgressStyle::with_template(TEMPLATE) {
            bar.set_style(style.progress_chars("=> "));
        }
        SweepProgress {
            bar,
            mode,
            counts: Mutex::new(Counts {
                start: Instant::now(),
                total: 0,
                jobs: 1,
                done: 0,
                failed: 0,
                case_time: Duration::ZERO,
                lines: LineSchedule::default(),
            }),
        }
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
        if let Ok(mut c) = self.counts.lock() {
            c.start = Instant::now();
            c.total = p.to_run;
            c.jobs = p.jobs.max(1);
        }
    }

    fn case_done(&self, d: &CaseDone<'_>) {
        self.bar.inc(1);
        let Ok(mut c) = self.counts.lock() else {
            return;
        };
        c.done += 1;
        c.failed += usize::from(d.error.is_some());
        c.case_time += d.elapsed;
        let left = eta(c.total.saturating_sub(c.done), c.jobs, c.done, c.case_time);
        match self.mode {
            Mode::Bar => {
                if let Some(e) = left {
                    self.bar.set_message(format!(", ETA {}", clock(e)));
                }
            }
            Mode::Lines => {
                let elapsed = c.start.elapsed();
                let (done, total, failed) = (c.done, c.total, c.failed);
                if c.lines.due(done, total, elapsed) {
                    eprintln!("{}", plain_line(done, total, failed, elapsed, left));
                }
            }
            Mode::Off => {}
        }
    }
}
