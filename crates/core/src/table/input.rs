//! Reading an input file the user names: only a regular file (a FIFO or a
//! device would block or never end), and only up to a size that fits its
//! kind (a 300 MB case file is a mistake, not a case).

use std::io::{self, Read};
use std::path::Path;

/// Largest case, vehicle or grid file read, bytes (16 MiB; the shipped
/// cases are a few kB).
pub const MAX_TOML_BYTES: u64 = 16 << 20;

/// Largest CSV file read (measured profiles, comfort records), bytes
/// (1 GiB: ten million rows of a few columns).
pub const MAX_CSV_BYTES: u64 = 1 << 30;

/// Reads the whole of `path`, refusing anything that is not a regular file
/// or is larger than `max_bytes`; the error says which, with the size.
pub fn read_input(path: &Path, max_bytes: u64) -> io::Result<Vec<u8>> {
    // Checked before opening: opening a FIFO for reading blocks until a
    // writer appears.
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (a directory, FIFO or device cannot be an input)",
        ));
    }
    let too_big = |n: u64| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("the file is {n} bytes, more than the {max_bytes} allowed for it"),
        )
    };
    if meta.len() > max_bytes {
        return Err(too_big(meta.len()));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // `take` bounds a file that grows while it is read.
    std::fs::File::open(path)?
        .take(max_bytes + 1)
        .read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max_bytes {
        return Err(too_big(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read_input`] as UTF-8 text.
pub fn read_input_text(path: &Path, max_bytes: u64) -> io::Result<String> {
    String::from_utf8(read_input(path, max_bytes)?)
        .map_err(|e| io::Error::new(io::ErrorKind::InvalidData, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_regular_files_of_bounded_size_are_read() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.toml");
        std::fs::write(&p, "x = 1\n").unwrap();
        assert_eq!(read_input_text(&p, 100).unwrap(), "x = 1\n");
        let e = read_input(&p, 3).unwrap_err();
        assert!(e.to_string().contains("6 bytes, more than the 3"), "{e}");
        let e = read_input(dir.path(), 100).unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        // A FIFO is refused at once instead of blocking (it would block
        // forever: nobody writes to it).
        #[cfg(unix)]
        {
            let fifo = dir.path().join("fifo");
            let ok = std::process::Command::new("mkfifo")
                .arg(&fifo)
                .status()
                .is_ok_and(|s| s.success());
            if ok {
                let e = read_input(&fifo, 100).unwrap_err();
                assert!(e.to_string().contains("not a regular file"), "{e}");
            }
        }
    }
}
