//! Refuse an output that would replace an input (or another output of the same command):
//! checked before anything is read, by file identity (device and inode, so hard links and
//! symbolic links are caught) where the file exists, and by canonical path where it does not.

use std::path::{Path, PathBuf};

/// What identifies a file: its identity if it exists, else its canonical path.
#[derive(Debug, PartialEq, Eq)]
enum Key {
    #[cfg(unix)]
    Inode(u64, u64),
    Path(PathBuf),
}

fn key(p: &Path) -> Key {
    #[cfg(unix)]
    if let Ok(m) = std::fs::metadata(p) {
        use std::os::unix::fs::MetadataExt;
        return Key::Inode(m.dev(), m.ino());
    }
    if let Ok(c) = p.canonicalize() {
        return Key::Path(c);
    }
    // Not there yet: its directory's canonical path and its name.
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let dir = dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf());
    Key::Path(match p.file_name() {
        Some(n) => dir.join(n),
        None => p.to_path_buf(),
    })
}

/// `Err("OUT: output is the input TAG PATH; refusing to overwrite it")` if an output is the
/// same file as an input, or two outputs are the same file. `inputs` and `outputs` pair each
/// path with the name the user knows it by (`"REF"`, `"--json"`).
pub fn refuse_overwrite(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<(), String> {
    let in_keys: Vec<Key> = inputs.iter().map(|(_, p)| key(p)).collect();
    let out_keys: Vec<Key> = outputs.iter().map(|(_, p)| key(p)).collect();
    for (k, (tag, path)) in out_keys.iter().zip(outputs) {
        if let Some(i) = in_keys.iter().position(|ik| ik == k) {
            let (itag, ipath) = inputs[i];
            return Err(format!(
                "{}: {tag} is the same file as the input {itag} ({}); refusing to overwrite an input",
                path.display(),
                ipath.display()
            ));
        }
    }
    for (j, k) in out_keys.iter().enumerate() {
        if let Some(i) = out_keys[..j].iter().position(|ok| ok == k) {
            return Err(format!(
                "{}: {} and {} name the same file; give each output its own path",
                outputs[j].1.display(),
                outputs[i].0,
                outputs[j].0
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_file_by_any_spelling_is_refused_and_distinct_files_pass() {
        let dir = std::env::temp_dir().join(format!("snell-clobber-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let a = dir.join("a.exr");
        std::fs::write(&a, "x").unwrap();
        let spelled = dir.join(".").join("a.exr");
        let e = refuse_overwrite(&[("REF", &a)], &[("--json", &spelled)]).unwrap_err();
        assert!(
            e.contains("--json is the same file as the input REF"),
            "{e}"
        );
        #[cfg(unix)]
        {
            let link = dir.join("l.exr");
            let _ = std::fs::remove_file(&link);
            std::os::unix::fs::symlink(&a, &link).unwrap();
            assert!(refuse_overwrite(&[("REF", &a)], &[("--map", &link)]).is_err());
        }
        let (j, h) = (dir.join("r"), dir.join("./r"));
        let e = refuse_overwrite(&[], &[("--json", &j), ("--html", &h)]).unwrap_err();
        assert!(e.contains("--json and --html name the same file"), "{e}");
        assert!(refuse_overwrite(&[("REF", &a)], &[("--json", &dir.join("b.json"))]).is_ok());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
