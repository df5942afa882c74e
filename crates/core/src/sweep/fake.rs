//! **Test-only** runner: a deterministic stand-in for the coupled solver,
//! so that the sweep machinery (expansion, parallel execution, resume,
//! shards, failures) is tested on its own, fast. It computes nothing
//! physical. The CLI selects it with the hidden `--runner fake[:options]`.
//!
//! Its row depends only on the case: the speed in m/s, the total span, the
//! irregularity seed, a number drawn from the input hash, the title. A case
//! whose `title` contains `fail` returns a divergence error; one whose title
//! contains `panic` panics. Options: `sleep_ms=N` (wall time per case),
//! `work=N` (N million steps of the logistic map: CPU-bound work for the
//! throughput bench).

use super::runner::{CaseRow, CaseRunner, McapLevel, McapRequest, RowValue};
use crate::case::Case;
use crate::case::overrides::get_path;
use crate::integrate::SimError;
use crate::io::mcap::{LogOptions, McapLog};
use crate::io::schema::FlatLayout;
use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

/// The test-only runner; see the [module docs](self).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FakeRunner {
    /// Sleep per case.
    pub sleep: Duration,
    /// Millions of logistic-map steps per case.
    pub work_millions: u64,
    /// File to which each run appends the case's input hash (one line) when
    /// it starts, so tests can see which cases ran.
    pub run_log: Option<PathBuf>,
}

/// The columns, in order.
const COLUMNS: [&str; 6] = [
    "fake_speed_m_per_s",
    "fake_total_span_m",
    "fake_seed",
    "fake_hash_fraction",
    "fake_work",
    "fake_title",
];

impl FakeRunner {
    /// Parses `fake`, `fake:sleep_ms=200`, `fake:work=50,sleep_ms=10`.
    pub fn parse(spec: &str) -> Result<FakeRunner, String> {
        let mut r = FakeRunner::default();
        let options = match spec.split_once(':') {
            None if spec == "fake" => "",
            Some(("fake", rest)) => rest,
            _ => return Err(format!("`{spec}`: expected fake[:sleep_ms=N,work=N]")),
        };
        for opt in options.split(',').filter(|o| !o.is_empty()) {
            let (k, v) = opt
                .split_once('=')
                .ok_or_else(|| format!("`{opt}`: expected key=value"))?;
            let n: u64 = v
                .parse()
                .map_err(|_| format!("`{opt}`: expected a whole number"))?;
            match k {
                "sleep_ms" => r.sleep = Duration::from_millis(n),
                "work" => r.work_millions = n,
                _ => return Err(format!("`{k}`: the fake runner knows sleep_ms and work")),
            }
        }
        Ok(r)
    }

    /// Lines of the MCAP signal per level.
    fn samples(level: McapLevel) -> u64 {
        match level {
            McapLevel::Summary => 20,
            McapLevel::Full => 200,
        }
    }

    fn write_mcap(case: &Case, req: &McapRequest, x: f64) -> Result<(), crate::Error> {
        let mut log = McapLog::create(&req.path, &LogOptions::default())?;
        log.write_case(
            case.label(),
            case.tree(),
            &case.to_toml(),
            &case.input_hash(),
        )?;
        let layout = FlatLayout::new(
            "monorail_vbi.FakeSignal",
            "Test-only signal of the sweep's fake runner",
        )
        .field("y_m", "m", "a sine scaled by the case's hash fraction");
        let ch = log.add_flat_channel("/fake/signal", &layout)?;
        for i in 0..Self::samples(req.level) {
            let t_s = i as f64 * 0.01;
            log.write_values(&ch, i * 10_000_000, &[x * (10.0 * t_s).sin()])?;
        }
        log.finish()?;
        Ok(())
    }
}

/// A number in [0, 1) from the first 8 hex digits of the input hash.
fn hash_fraction(hash: &str) -> f64 {
    let n = hash
        .get(..8)
        .and_then(|h| u32::from_str_radix(h, 16).ok())
        .unwrap_or(0);
    f64::from(n) / 4_294_967_296.0
}

impl CaseRunner for FakeRunner {
    fn columns(&self, _case: &Case) -> Vec<String> {
        COLUMNS.iter().map(|c| c.to_string()).collect()
    }

    fn run(&self, case: &Case, mcap: Option<&McapRequest>) -> Result<CaseRow, crate::Error> {
        let hash = case.input_hash();
        if let Some(path) = &self.run_log
            && let Ok(mut f) = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(path)
        {
            let _ = f.write_all(format!("{hash}\n").as_bytes());
        }
        if !self.sleep.is_zero() {
            std::thread::sleep(self.sleep);
        }
        let spec = case.spec();
        let title = spec.title.as_str();
        if title.contains("panic") {
            panic!("fake runner: panic requested by the title \"{title}\"");
        }
        if title.contains("fail") {
            return Err(SimError::Diverged {
                t_s: 1.5,
                step: 1500,
                what: "fake displacement (failure requested by the title)".into(),
                value: f64::INFINITY,
            }
            .into());
        }
        let x = hash_fraction(&hash);
        let mut y = 0.25 + 0.5 * x;
        for _ in 0..self.work_millions * 1_000_000 {
            y = 3.9 * y * (1.0 - y);
        }
        if let Some(req) = mcap {
            Self::write_mcap(case, req, x)?;
        }
        let mut row = CaseRow::new();
        row.push(COLUMNS[0], spec.train.as_ref().map(|t| t.speed_m_per_s()));
        row.push(COLUMNS[1], spec.track_length_m());
        row.push(
            COLUMNS[2],
            get_path(case.tree(), "irregularity.seed").and_then(toml::Value::as_integer),
        );
        row.push(COLUMNS[3], x);
        row.push(
            COLUMNS[4],
            if self.work_millions > 0 {
                RowValue::Number(y)
            } else {
                RowValue::Missing
            },
        );
        row.push(COLUMNS[5], title);
        Ok(row)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_options() {
        assert_eq!(FakeRunner::parse("fake").unwrap(), FakeRunner::default());
        let r = FakeRunner::parse("fake:sleep_ms=20,work=3").unwrap();
        assert_eq!((r.sleep, r.work_millions), (Duration::from_millis(20), 3));
        for bad in [
            "solver",
            "fake:",
            "fake:x=1",
            "fake:sleep_ms",
            "fake:work=-1",
        ] {
            if bad == "fake:" {
                assert!(FakeRunner::parse(bad).is_ok());
            } else {
                assert!(FakeRunner::parse(bad).is_err(), "{bad}");
            }
        }
    }
}
