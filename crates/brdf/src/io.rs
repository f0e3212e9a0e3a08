//! File output that never leaves a partial file behind.

use std::io::{BufWriter, Write};
use std::path::Path;

use crate::BrdfError;

/// Writes a file atomically: the contents go to a temporary file in the same directory, which
/// is renamed over `path` only once everything was written. If `write` fails, `path` is left
/// untouched and the temporary file is removed.
///
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("out.txt");
/// brdf::io::write_atomic(&path, |w| w.write_all(b"hello")).unwrap();
/// assert_eq!(std::fs::read(&path).unwrap(), b"hello");
/// let failed = brdf::io::write_atomic(&path, |_| Err(std::io::Error::other("boom")));
/// assert!(failed.is_err());
/// assert_eq!(std::fs::read(&path).unwrap(), b"hello");
/// ```
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), BrdfError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let io_err = |e| BrdfError::io(path, e);
    let tmp = tempfile::Builder::new()
        .prefix(".brdfkit-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(io_err)?;
    {
        let mut w = BufWriter::new(tmp.as_file());
        write(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)?;
    }
    tmp.persist(path).map_err(|e| BrdfError::io(path, e.error))?;
    Ok(())
}
