//! What a sweep's progress report says, apart from how it is drawn: the
//! estimated time left (which counts the cases running in parallel) and,
//! where no progress bar can be drawn (stderr not a terminal: a batch log, a
//! Slurm job), when to print a plain line.

use std::time::Duration;

/// A plain progress line is printed when a case finishes and at least this
/// share of the cases has finished since the last line…
pub const LINE_EVERY_FRACTION: f64 = 0.05;
/// …or at least this long has passed since it (the last case always prints).
pub const LINE_EVERY: Duration = Duration::from_secs(30);

/// Estimated time left: `remaining × mean case time / p`, with `p` the
/// cases that run at once, `min(jobs, remaining)`. The mean is taken over the
/// cases finished so far (their own wall times, not the sweep's elapsed time,
/// which would count a first wave of `jobs` cases as one case's time and
/// overestimate by up to `jobs` times). `None` before a case has finished.
pub fn eta(
    remaining: usize,
    jobs: usize,
    finished: usize,
    case_time_sum: Duration,
) -> Option<Duration> {
    if finished == 0 {
        return None;
    }
    if remaining == 0 {
        return Some(Duration::ZERO);
    }
    let mean = case_time_sum.as_secs_f64() / finished as f64;
    let p = jobs.clamp(1, remaining) as f64;
    Some(Duration::from_secs_f64(remaining as f64 * mean / p))
}

/// `h:mm:ss`.
pub fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
}

/// When to print the next plain line ([`LINE_EVERY_FRACTION`],
/// [`LINE_EVERY`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LineSchedule {
    last_done: usize,
    last_at: Duration,
}

impl LineSchedule {
    /// Whether `done` of `total` cases finished at `elapsed` (since the
    /// sweep started) deserve a line; if so, it is recorded as printed.
    pub fn due(&mut self, done: usize, total: usize, elapsed: Duration) -> bool {
        let step = ((total as f64 * LINE_EVERY_FRACTION).ceil() as usize).max(1);
        let due = done >= total
            || done >= self.last_done + step
            || (done > self.last_done && elapsed >= self.last_at + LINE_EVERY);
        if due {
            self.last_done = done;
            self.last_at = elapsed;
        }
        due
    }
}

/// The plain line: `sweep: 3/12 cases (25 %), 1 failed, elapsed 0:00:42, ETA 0:02:06`.
pub fn plain_line(
    done: usize,
    total: usize,
    failed: usize,
    elapsed: Duration,
    eta: Option<Duration>,
) -> String {
    let pct = if total == 0 {
        100.0
    } else {
        100.0 * done as f64 / total as f64
    };
    let mut s = format!("sweep: {done}/{total} cases ({pct:.0} %)");
    if failed > 0 {
        s.push_str(&format!(", {failed} failed"));
    }
    s.push_str(&format!(", elapsed {}", clock(elapsed)));
    if let Some(e) = eta.filter(|_| done < total) {
        s.push_str(&format!(", ETA {}", clock(e)));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eta_counts_the_cases_running_in_parallel() {
        let s = Duration::from_secs;
        // 4 workers, 10 s a case: after the first 4 (at t = 10 s), 8 remain,
        // two more waves: 20 s. The sweep's rate so far (4 in 10 s) says the
        // same; one case's time per remaining case would say 80 s.
        assert_eq!(eta(8, 4, 4, s(40)), Some(s(20)));
        // Fewer left than workers: the last ones run side by side.
        assert_eq!(eta(2, 4, 10, s(100)), Some(s(10)));
        // One thread: one after the other.
        assert_eq!(eta(3, 1, 2, s(20)), Some(s(30)));
        assert_eq!(eta(5, 4, 0, Duration::ZERO), None);
        assert_eq!(eta(0, 4, 7, s(70)), Some(Duration::ZERO));
    }

    #[test]
    fn plain_lines_every_5_percent_or_30_s_and_at_the_end() {
        let s = Duration::from_secs;
        let mut l = LineSchedule::default();
        // 100 cases: every 5th case…
        let printed: Vec<usize> = (1..=100).filter(|&d| l.due(d, 100, s(d as u64))).collect();
        assert_eq!(printed, (1..=20).map(|k| 5 * k).collect::<Vec<_>>());
        // …or after 30 s with something new; never without a new case.
        let mut l = LineSchedule::default();
        assert!(!l.due(0, 1000, s(60)));
        assert!(l.due(1, 1000, s(31)));
        assert!(!l.due(2, 1000, s(40)));
        assert!(l.due(3, 1000, s(61)));
        assert!(l.due(1000, 1000, s(62)));
        // 3 cases: each one.
        let mut l = LineSchedule::default();
        assert!((1..=3).all(|d| l.due(d, 3, Duration::ZERO)));
    }

    #[test]
    fn plain_line_reads_as_a_log_line() {
        let s = Duration::from_secs;
        assert_eq!(
            plain_line(3, 12, 1, s(42), Some(s(126))),
            "sweep: 3/12 cases (25 %), 1 failed, elapsed 0:00:42, ETA 0:02:06"
        );
        assert_eq!(
            plain_line(12, 12, 0, s(3725), Some(Duration::ZERO)),
            "sweep: 12/12 cases (100 %), elapsed 1:02:05"
        );
    }
}
