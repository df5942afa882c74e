//! The temporaries a killed sweep leaves behind, and the sweep's atomic
//! writes ([`AtomicFile`], synced before the rename).

use super::error::SweepError;
use crate::io::OutputError;
use crate::io::atomic::{AtomicFile, is_temporary};
use std::path::Path;

/// Starts writing `path` through an [`AtomicFile`].
pub(crate) fn create(path: &Path) -> Result<AtomicFile, SweepError> {
    AtomicFile::create(path).map_err(output_error)
}

/// Syncs, then renames `file` onto its final path.
pub(crate) fn commit(file: AtomicFile) -> Result<(), SweepError> {
    file.commit_synced().map_err(output_error)
}

/// An output error as a sweep error (`<path>: <message>`).
fn output_error(e: OutputError) -> SweepError {
    match e {
        OutputError::Write { path, message } => SweepError::Io { path, message },
        other => SweepError::Io {
            path: String::new(),
            message: other.to_string(),
        },
    }
}

/// Removes the temporaries a killed sweep left in `dir` (not recursive);
/// returns how many. A missing directory has none.
pub(crate) fn remove_temporaries(dir: &Path) -> Result<usize, SweepError> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(SweepError::io(dir, e)),
    };
    let mut n = 0;
    for entry in entries {
        let entry = entry.map_err(|e| SweepError::io(dir, e))?;
        let name = entry.file_name();
        if is_temporary(&name.to_string_lossy()) && entry.path().is_file() {
            std::fs::remove_file(entry.path()).map_err(|e| SweepError::io(&entry.path(), e))?;
            n += 1;
        }
    }
    Ok(n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn sweep_files_appear_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let mut f = create(&p).unwrap();
        f.write_all(b"y\n").unwrap();
        assert!(!p.exists());
        commit(f).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"y\n");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let e = create(&dir.path().join("no-dir/b.csv")).err().unwrap();
        assert!(e.to_string().contains("no-dir"), "{e}");
    }

    #[test]
    fn removes_only_temporaries() {
        let dir = tempfile::tempdir().unwrap();
        for n in [
            ".results.csv.tmp-42",
            ".0001-abcd.mcap.Xy12.tmp",
            "results.csv",
            "0001-abcd.mcap",
            ".hidden",
        ] {
            std::fs::write(dir.path().join(n), b"").unwrap();
        }
        assert_eq!(remove_temporaries(dir.path()).unwrap(), 2);
        let mut left: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        left.sort();
        assert_eq!(left, [".hidden", "0001-abcd.mcap", "results.csv"]);
        assert_eq!(remove_temporaries(&dir.path().join("none")).unwrap(), 0);
    }
}
