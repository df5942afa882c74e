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
    file.commit().map_err(output_error)
}

/// An output error as a sweep error (`<path>: <message>`).
fn output_error(e: OutputError) -> SweepError {
    match e {
        OutputError::Write {
            path,
            context,
            source,
        } => SweepError::Io {
            path,
            context,
            source,
        },
        // Displayed after an empty path, as ": <the error and its causes>".
        other => SweepError::Io {
            path: String::new(),
            context: String::new(),
            source: Some(Box::new(other)),
        },
    }
}

/// Takes the advisory lock `path` (an exclusive `flock`, std's
/// [`std::fs::File::try_lock`]) without waiting, and writes this process's
/// id into it. The lock lives as long as the returned file; the kernel
/// releases it when the process dies, however it dies, so a lock file left
/// by a dead process is simply taken over. `Ok(Err(pid))`: another process
/// holds it (`pid` as that process wrote it, if readable).
pub(crate) fn try_lock(path: &Path) -> Result<Result<std::fs::File, String>, SweepError> {
    use std::io::{Read, Seek, Write};
    let mut f = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(path)
        .map_err(|e| SweepError::io(path, e))?;
    match f.try_lock() {
        Ok(()) => {}
        Err(std::fs::TryLockError::WouldBlock) => {
            let mut pid = String::new();
            let _ = f.read_to_string(&mut pid);
            let pid = pid.trim();
            return Ok(Err(if pid.is_empty() {
                "unknown".to_string()
            } else {
                pid.chars().take(20).collect()
            }));
        }
        Err(std::fs::TryLockError::Error(e)) => return Err(SweepError::io(path, e)),
    }
    let write = |f: &mut std::fs::File| -> std::io::Result<()> {
        f.set_len(0)?;
        f.rewind()?;
        writeln!(f, "{}", std::process::id())?;
        f.sync_all()
    };
    write(&mut f).map_err(|e| SweepError::io(path, e))?;
    Ok(Ok(f))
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
