//! Atomic, checked file writes. Each output is written in full to a temporary file in its
//! target's directory (`tempfile`), flushed and synced to disk, and only then renamed onto the
//! target; an error anywhere (a full disk included) removes the temporary file and leaves the
//! target untouched. [`Staged`] holds several outputs of one command so that they land
//! together: every file is written and synced before the first rename.

use std::fmt;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// A failed write: which file, and why.
#[derive(Debug)]
pub struct WriteError {
    pub(crate) path: PathBuf,
    pub(crate) source: io::Error,
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.source)
    }
}

impl std::error::Error for WriteError {}

/// Outputs written to temporary files, not yet renamed onto their targets. Dropping it
/// without [`Staged::commit`] removes every temporary file.
#[derive(Debug, Default)]
pub struct Staged {
    files: Vec<(NamedTempFile, PathBuf)>,
}

impl Staged {
    pub fn new() -> Self {
        Self::default()
    }

    /// Write one output through `write` into a temporary file beside `path`, then flush and
    /// sync it. Nothing appears at `path` until [`Staged::commit`].
    pub fn stage(
        &mut self,
        path: &Path,
        write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
    ) -> Result<(), WriteError> {
        let err = |source| WriteError {
            path: path.to_path_buf(),
            source,
        };
        let tmp = temp_file(path).map_err(err)?;
        let (file, tmp_path) = tmp.into_parts();
        let mut w = BufWriter::new(file);
        write(&mut w).map_err(err)?;
        // `into_inner` flushes and reports the error a dropped BufWriter would swallow.
        let file = w.into_inner().map_err(|e| err(e.into_error()))?;
        file.sync_all().map_err(err)?;
        self.files.push((
            NamedTempFile::from_parts(file, tmp_path),
            path.to_path_buf(),
        ));
        Ok(())
    }

    /// Stage `bytes` as the whole content of `path`.
    pub fn stage_bytes(&mut self, path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
        self.stage(path, |w| w.write_all(bytes))
    }

    /// Rename every staged file onto its target, in staging order.
    pub fn commit(self) -> Result<(), WriteError> {
        for (tmp, path) in self.files {
            tmp.persist(&path).map_err(|e| WriteError {
                path,
                source: e.error,
            })?;
        }
        Ok(())
    }
}

/// Write one output atomically (see the module documentation).
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> Result<(), WriteError> {
    let mut staged = Staged::new();
    staged.stage(path, write)?;
    staged.commit()
}

/// A temporary file `.NAME.XXXXXX.tmp` in `path`'s directory, created with the mode an
/// ordinary `File::create` would give (0666 less the umask), so the renamed output has it too.
fn temp_file(path: &Path) -> io::Result<NamedTempFile> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let prefix = format!(".{name}.");
    let mut b = tempfile::Builder::new();
    b.prefix(&prefix).suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b.tempfile_in(dir)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("snell-atomic-{tag}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn failed_write_leaves_no_file_and_success_renames() {
        let dir = scratch("one");
        let target = dir.join("a.txt");
        let err = write_atomically(&target, |w| {
            w.write_all(b"partial")?;
            Err(io::Error::other("boom"))
        });
        assert!(err.unwrap_err().to_string().contains("a.txt: boom"));
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_atomically(&target, |w| w.write_all(b"done")).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "done");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_failing_second_output_leaves_neither() {
        let dir = scratch("two");
        let (a, b) = (dir.join("a.png"), dir.join("b.json"));
        let mut staged = Staged::new();
        staged.stage_bytes(&a, b"map").unwrap();
        assert!(staged.stage(&b, |_| Err(io::Error::other("full"))).is_err());
        drop(staged);
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
