//! The evaluation journal of an envelope search (`envelope.journal.jsonl`):
//! every run's margins, appended and synced as it finishes, so a killed
//! search resumed with `--resume` reruns nothing it has already done.
//!
//! A search is deterministic given its evaluations, so replaying them
//! reproduces the same brackets and the same `envelope.csv`, bit for bit:
//! margins are stored as the bits of their `f64`. The first line names the
//! search (grid hash, key, range, criterion, engine version); a journal of
//! another search is refused. A torn last line (a kill while writing) is
//! ignored and that run made again.

use crate::sweep::SweepError;
use crate::sweep::envelope::Evaluation;
use serde_json::{Value, json};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The journal's file name in the output directory.
pub const ENVELOPE_JOURNAL: &str = "envelope.journal.jsonl";

/// The lock file that keeps two searches out of one directory.
pub const ENVELOPE_LOCK: &str = "envelope.lock";

/// Runs already made (read back on resume) and the open journal.
pub struct EvaluationJournal {
    path: PathBuf,
    /// The directory's lock (`envelope.lock`), held while the journal lives.
    _lock: std::fs::File,
    known: HashMap<String, Evaluation>,
    file: Mutex<std::fs::File>,
}

impl EvaluationJournal {
    /// Creates `dir/envelope.journal.jsonl` for the search `header`, or with
    /// `resume` reads the runs of an existing one (it must name the same
    /// search). Without `resume`, an existing journal is refused.
    pub fn open(dir: &Path, header: &Value, resume: bool) -> Result<Self, SweepError> {
        let path = dir.join(ENVELOPE_JOURNAL);
        let out_err = |reason: String| SweepError::OutDir {
            path: dir.display().to_string(),
            reason,
        };
        std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
        let lock = crate::sweep::try_lock(&dir.join(ENVELOPE_LOCK))?.map_err(|pid| {
            out_err(format!(
                "another envelope search (pid {pid}) is running in this directory ({ENVELOPE_LOCK} is locked); wait for it or choose another --out"
            ))
        })?;
        let mut known = HashMap::new();
        let exists = path.exists();
        if exists && !resume {
            return Err(out_err(format!(
                "already holds an envelope search ({ENVELOPE_JOURNAL}); pass --resume to continue it, or choose another --out"
            )));
        }
        if exists {
            let text = std::fs::read_to_string(&path).map_err(|e| SweepError::io(&path, e))?;
            let mut lines = text.lines();
            let first: Option<Value> = lines.next().and_then(|l| serde_json::from_str(l).ok());
            if first.as_ref() != Some(header) {
                return Err(out_err(format!(
                    "{ENVELOPE_JOURNAL} belongs to another search (grid, key, range, criterion or engine version differ); choose another --out"
                )));
            }
            for line in lines {
                if let Some((hash, e)) = parse_line(line) {
                    known.insert(hash, e);
                }
            }
            // Cut a torn last line, so the next run starts a line of its own.
            if !text.ends_with('\n') {
                let keep = text.rfind('\n').map_or(0, |i| i + 1) as u64;
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(&path)
                    .and_then(|f| f.set_len(keep))
                    .map_err(|e| SweepError::io(&path, e))?;
            }
        }
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .map_err(|e| SweepError::io(&path, e))?;
        if !exists {
            writeln!(file, "{header}")
                .and_then(|_| file.sync_data())
                .map_err(|e| SweepError::io(&path, e))?;
            crate::io::atomic::sync_dir(dir).map_err(|e| SweepError::io(dir, e))?;
        }
        Ok(EvaluationJournal {
            path,
            _lock: lock,
            known,
            file: Mutex::new(file),
        })
    }

    /// How many runs the journal held when it was opened.
    pub fn recovered(&self) -> usize {
        self.known.len()
    }

    /// The evaluation of the case with input hash `hash`, if made before.
    pub fn get(&self, hash: &str) -> Option<&Evaluation> {
        self.known.get(hash)
    }

    /// Appends a finished run and syncs it.
    pub fn record(&self, hash: &str, e: &Evaluation) -> Result<(), SweepError> {
        let margins: Vec<Value> = e
            .margins
            .iter()
            .map(|(n, m)| json!([n, m.to_bits()]))
            .collect();
        let line = json!({ "case": hash, "margins": margins });
        let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
        writeln!(f, "{line}")
            .and_then(|_| f.sync_data())
            .map_err(|e| SweepError::io(&self.path, e))
    }
}

/// One run line: `{"case": hash, "margins": [[name, bits], …]}`.
fn parse_line(line: &str) -> Option<(String, Evaluation)> {
    let v: Value = serde_json::from_str(line).ok()?;
    let hash = v.get("case")?.as_str()?.to_string();
    let margins = v
        .get("margins")?
        .as_array()?
        .iter()
        .map(|p| {
            let name = p.get(0)?.as_str()?.to_string();
            let bits = p.get(1)?.as_u64()?;
            Some((name, f64::from_bits(bits)))
        })
        .collect::<Option<Vec<_>>>()?;
    Some((hash, Evaluation { margins }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_survive_a_reopen_bit_for_bit_and_a_torn_line_is_ignored() {
        let dir = std::env::temp_dir().join(format!("mv-env-journal-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let header = json!({"search": "train.speed_kmh", "range": [20.0, 120.0]});
        let e = Evaluation {
            margins: vec![("a".into(), 0.1 + 0.2), ("b".into(), -f64::EPSILON)],
        };
        {
            let j = EvaluationJournal::open(&dir, &header, false).unwrap();
            j.record("h1", &e).unwrap();
        }
        // A kill in the middle of the next line.
        let p = dir.join(ENVELOPE_JOURNAL);
        let mut f = std::fs::OpenOptions::new().append(true).open(&p).unwrap();
        write!(f, "{{\"case\": \"h2\", \"marg").unwrap();
        drop(f);
        let refused = EvaluationJournal::open(&dir, &header, false).err().unwrap();
        assert!(refused.to_string().contains("--resume"), "{refused}");
        let other = json!({"search": "train.speed_kmh", "range": [20.0, 100.0]});
        let e2 = EvaluationJournal::open(&dir, &other, true).err().unwrap();
        assert!(e2.to_string().contains("another search"), "{e2}");
        let j = EvaluationJournal::open(&dir, &header, true).unwrap();
        assert_eq!(j.recovered(), 1);
        assert_eq!(j.get("h1"), Some(&e));
        assert_eq!(j.get("h2"), None);
        j.record("h3", &e).unwrap();
        drop(j);
        let j = EvaluationJournal::open(&dir, &header, true).unwrap();
        assert_eq!((j.recovered(), j.get("h3")), (2, Some(&e)));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
