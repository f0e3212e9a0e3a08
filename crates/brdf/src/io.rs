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
    let mut builder = tempfile::Builder::new();
    builder.prefix(".brdfkit-").suffix(".tmp");
    // A temporary file is private (0600) by default; the result is an ordinary file, readable
    // like any other the user creates (0644 less the umask).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o644));
    let tmp = builder.tempfile_in(dir).map_err(io_err)?;
    {
        let mut w = BufWriter::new(tmp.as_file());
        write(&mut w).map_err(io_err)?;
        w.flush().map_err(io_err)?;
    }
    tmp.persist(path).map_err(|e| BrdfError::io(path, e.error))?;
    Ok(())
}

#[cfg(all(test, unix))]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn written_files_have_ordinary_permissions() {
        let dir = tempfile::tempdir().unwrap();
        // A file created the ordinary way shows the umask: 0666 & !umask.
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"x").unwrap();
        let plain_mode = std::fs::metadata(&plain).unwrap().permissions().mode() & 0o777;
        let path = dir.path().join("atomic");
        super::write_atomic(&path, |w| w.write_all(b"x")).unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, plain_mode & 0o644, "mode {mode:o}, umask-derived {plain_mode:o}");
    }
}
