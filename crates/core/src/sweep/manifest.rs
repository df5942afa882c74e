//! `manifest.json`: what ran, with which tool and inputs, and how each case
//! ended. Rewritten atomically while the sweep runs (at most twice a
//! second) and at its end, so a killed sweep leaves a valid manifest that
//! lags the journal by at most that interval.

use super::report::CaseCounts;
use serde::Serialize;
use std::time::{SystemTime, UNIX_EPOCH};

/// The manifest file.
#[derive(Debug, Serialize)]
pub(crate) struct Manifest<'a> {
    pub tool: &'static str,
    pub tool_version: &'static str,
    /// `running`, `complete` or `stopped`.
    pub state: &'static str,
    pub started_at: &'a str,
    pub finished_at: Option<&'a str>,
    pub grid: &'a serde_json::Value,
    pub grid_hash: &'a str,
    pub shard: ShardInfo,
    pub mcap: &'static str,
    pub jobs: usize,
    pub counts: CaseCounts,
    pub columns: &'a [String],
    pub warnings: &'a [String],
    pub cases: LazySeq<'a, ManifestCase<'a>>,
}

/// The part of the grid this output directory holds.
#[derive(Debug, Serialize)]
pub(crate) struct ShardInfo {
    pub index: u32,
    pub count: u32,
}

/// A sequence serialized element by element from its index, so that the
/// manifest of a large sweep is written without building its case list.
pub(crate) struct LazySeq<'a, T> {
    pub len: usize,
    pub item: &'a dyn Fn(usize) -> T,
}

impl<T: Serialize> Serialize for LazySeq<'_, T> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq((0..self.len).map(self.item))
    }
}

impl<T> std::fmt::Debug for LazySeq<'_, T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LazySeq({})", self.len)
    }
}

/// One case.
#[derive(Debug, Serialize)]
pub(crate) struct ManifestCase<'a> {
    pub case_id: String,
    pub index: usize,
    pub input_hash: &'a str,
    /// `ok`, `failed` or `pending`.
    pub status: &'static str,
    pub resumed: bool,
    pub elapsed_s: Option<f64>,
    /// Path of the MCAP file relative to the output directory.
    pub mcap: Option<String>,
    pub error: Option<&'a str>,
    /// The run's warnings (none: the key is left out).
    #[serde(skip_serializing_if = "<[String]>::is_empty")]
    pub warnings: &'a [String],
}

/// `t` as an RFC 3339 UTC timestamp with seconds (`2026-05-01T12:00:00Z`).
pub(crate) fn utc_timestamp(t: SystemTime) -> String {
    let secs = t
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let (days, sod) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, d) = civil_from_days(days);
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        sod / 3600,
        sod % 3600 / 60,
        sod % 60
    )
}

/// Proleptic Gregorian date of a day count since 1970-01-01 (H. Hinnant,
/// "chrono-Compatible Low-Level Date Algorithms", `civil_from_days`).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    (y, m as u32, d as u32)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn timestamps_match_known_dates() {
        // Reference values: `date -u -d @N +%FT%TZ` (GNU coreutils).
        for (secs, text) in [
            (0, "1970-01-01T00:00:00Z"),
            (951_782_400, "2000-02-29T00:00:00Z"),
            (1_700_000_000, "2023-11-14T22:13:20Z"),
            (4_107_542_399, "2100-02-28T23:59:59Z"),
        ] {
            let t = UNIX_EPOCH + Duration::from_secs(secs);
            assert_eq!(utc_timestamp(t), text);
        }
    }
}
