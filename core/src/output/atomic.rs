//! Atomic file writes: temporary file in the target's directory, then `rename`.

use std::io;
use std::path::{Path, PathBuf};

/// Call `write` with a temporary path beside `path`, then rename it onto `path`. On any error
/// the temporary file is removed and `path` is left untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> io::Result<()>,
) -> io::Result<()> {
    let tmp = temp_path(path);
    let result = write(&tmp).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn temp_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp-{}{ext}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_write_leaves_no_file_and_success_renames() {
        let dir = std::env::temp_dir().join(format!("snell-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("a.txt");
        let err = write_atomically(&target, |tmp| {
            std::fs::write(tmp, "partial")?;
            Err(io::Error::other("boom"))
        });
        assert!(err.is_err());
        assert!(!target.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        write_atomically(&target, |tmp| std::fs::write(tmp, "done")).unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "done");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
