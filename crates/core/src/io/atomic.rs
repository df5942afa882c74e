//! The one way every output file is written: under a temporary name beside
//! its target, then renamed onto it when complete.
//!
//! An [`AtomicFile`] writes `.<name>.<random>.tmp` in the target's directory
//! (so the rename never crosses a file system), buffered; [`AtomicFile::commit`]
//! flushes it, syncs its data to the disk, renames it onto the target and
//! syncs the directory, so that after a power loss the target is either
//! its old version or the whole new file, never an empty or partial one
//! (a rename can reach the disk before the data it names). Until then
//! nothing exists at
//! the target (or its previous version stays); dropped uncommitted (an
//! error, a panic, a cancelled sweep), it removes its temporary. A killed
//! process can leave a temporary behind: [`is_temporary`] recognizes them,
//! so a resumed sweep removes them.
//!
//! Files get ordinary permissions (`0666` less the umask), as a plain
//! `File::create` would.

use super::OutputError;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// Capacity of the write buffer (it bounds the writer's memory; MCAP chunks
/// are written through it in pieces of this size).
const BUFFER_BYTES: usize = 1 << 16;

/// A file being written under a temporary name; see the [module docs](self).
#[derive(Debug)]
pub struct AtomicFile {
    path: PathBuf,
    temp: BufWriter<NamedTempFile>,
}

impl AtomicFile {
    /// Starts writing `path`; its directory must exist.
    pub fn create(path: impl AsRef<Path>) -> Result<AtomicFile, OutputError> {
        let path = path.as_ref().to_path_buf();
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = path.file_name().ok_or_else(|| {
            OutputError::write_without_cause(path.display(), "the path has no file name")
        })?;
        let prefix = format!(".{}.", name.to_string_lossy());
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // Ordinary file permissions (tempfile defaults to owner-only),
        // still restricted by the umask.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let file = builder.tempfile_in(&dir).map_err(|e| {
            OutputError::write(
                path.display(),
                format!("cannot create a temporary file in {}", dir.display()),
                e,
            )
        })?;
        Ok(AtomicFile {
            temp: BufWriter::with_capacity(BUFFER_BYTES, file),
            path,
        })
    }

    /// The final path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the temporary, syncs it, renames it onto the final path and
    /// syncs the directory. On failure the temporary is removed and the
    /// final path is untouched (or, if only the directory sync failed, the
    /// new file is in place and the error says so).
    pub fn commit(self) -> Result<(), OutputError> {
        let err = |what: &str, e: std::io::Error| OutputError::write(self.path.display(), what, e);
        let file = self
            .temp
            .into_inner()
            .map_err(|e| err("", e.into_error()))?;
        file.as_file()
            .sync_all()
            .map_err(|e| err("cannot sync the temporary file", e))?;
        // On failure the temporary is dropped, which removes it.
        file.persist(&self.path)
            .map_err(|e| err("cannot rename the temporary file", e.error))?;
        sync_dir(&self.path).map_err(|e| err("cannot sync its directory", e))
    }
}

/// Syncs the directory holding `path`, so that a rename into it is durable
/// (POSIX: fsync of the directory). Elsewhere a no-op.
pub fn sync_dir(path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        std::fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        Ok(())
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.temp.write(buf)
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.temp.write_all(buf)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.temp.flush()
    }
}

impl Seek for AtomicFile {
    fn seek(&mut self, pos: SeekFrom) -> std::io::Result<u64> {
        self.temp.seek(pos)
    }
}

/// Writes `bytes` to `path` through an [`AtomicFile`].
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let mut f = AtomicFile::create(path)?;
    f.write_all(bytes)
        .map_err(|e| OutputError::write(path.display(), "", e))?;
    f.commit()
}

/// Whether a file name is a temporary of an [`AtomicFile`]
/// (`.<name>.<random>.tmp`), or of the sweep writers of earlier versions
/// (`.<name>.tmp-<pid>`), which a killed run may have left.
pub fn is_temporary(name: &str) -> bool {
    name.starts_with('.') && (name.contains(".tmp-") || name.ends_with(".tmp"))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Names of the entries of `dir`, sorted (the tests of every writer
    /// look at what a directory holds).
    pub(crate) fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn file_appears_only_on_commit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let mut f = AtomicFile::create(&p).unwrap();
        f.write_all(b"x\n").unwrap();
        assert!(!p.exists());
        let written = entries(dir.path());
        assert_eq!(written.len(), 1);
        assert!(is_temporary(&written[0]), "{written:?}");
        drop(f);
        assert!(!p.exists());
        assert!(entries(dir.path()).is_empty());
        // Written, then overwritten.
        for _ in 0..2 {
            let mut f = AtomicFile::create(&p).unwrap();
            f.write_all(b"y\n").unwrap();
            f.commit().unwrap();
            assert_eq!(std::fs::read(&p).unwrap(), b"y\n");
            assert_eq!(entries(dir.path()), ["a.csv"]);
        }
        write_atomic(&p, b"z").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"z");
    }

    #[cfg(unix)]
    #[test]
    fn files_get_ordinary_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.json");
        write_atomic(&p, b"{}").unwrap();
        let plain = dir.path().join("plain");
        std::fs::File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        // As `File::create` makes them (0666 less the umask), not owner-only.
        assert_eq!(mode(&p), mode(&plain));
    }

    #[test]
    fn temporaries_are_recognized() {
        for t in [".results.csv.tmp-42", ".0001-abcd.mcap.Xy12Ab.tmp"] {
            assert!(is_temporary(t), "{t}");
        }
        for n in ["results.csv", "0001-abcd.mcap", ".hidden", "a.tmp"] {
            assert!(!is_temporary(n), "{n}");
        }
    }
}
