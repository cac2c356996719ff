//! Files that are either whole or absent: every write goes to a temporary
//! name in the same directory, is flushed to disk, then renamed into place.
//!
//! A kill, a crash or a full disk during a write leaves at most a
//! `.NAME.PID.partial` file, which [`remove_partials`] clears and which
//! nothing ever reads.

use anyhow::Context as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// The temporary name of `path` for this process.
fn partial(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.{}.partial", std::process::id()))
}

/// Writes `bytes` to a temporary name and flushes them; the caller renames.
fn write_partial(path: &Path, bytes: &[u8]) -> anyhow::Result<PathBuf> {
    let tmp = partial(path);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("cannot write {}", path.display()));
    }
    Ok(tmp)
}

/// Flushes a directory's entries (the renames) to disk, where the platform can.
fn sync_dir(dir: &Path) {
    if let Ok(d) = std::fs::File::open(dir) {
        let _ = d.sync_all();
    }
}

/// Writes one file atomically.
pub fn write(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let tmp = write_partial(path, bytes)?;
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))?;
    if let Some(dir) = path.parent() {
        sync_dir(dir);
    }
    Ok(())
}

/// Writes several files into `dir`: all to temporary names first, then all
/// renamed, so a failure before the renames leaves the old files untouched.
pub fn write_all(dir: &Path, files: &[(String, Vec<u8>)]) -> anyhow::Result<Vec<PathBuf>> {
    let mut staged: Vec<(PathBuf, PathBuf)> = Vec::new();
    for (name, bytes) in files {
        let fin = dir.join(name);
        match write_partial(&fin, bytes) {
            Ok(tmp) => staged.push((tmp, fin)),
            Err(e) => {
                for (tmp, _) in &staged {
                    let _ = std::fs::remove_file(tmp);
                }
                return Err(e);
            }
        }
    }
    for (tmp, fin) in &staged {
        std::fs::rename(tmp, fin).with_context(|| format!("cannot write {}", fin.display()))?;
    }
    sync_dir(dir);
    Ok(staged.into_iter().map(|(_, f)| f).collect())
}

/// Deletes the temporary files that interrupted writes left in `dir`.
pub fn remove_partials(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') && name.ends_with(".partial") {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_replace_whole_files_and_leave_no_partials() {
        let d = std::env::temp_dir().join(format!("rmures-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        write(&d.join("a"), b"one").unwrap();
        write(&d.join("a"), b"two").unwrap();
        write_all(
            &d,
            &[("b".into(), b"x".to_vec()), ("c".into(), b"y".to_vec())],
        )
        .unwrap();
        std::fs::write(partial(&d.join("z")), b"half").unwrap();
        remove_partials(&d);
        let mut names: Vec<String> = std::fs::read_dir(&d)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        assert_eq!(names, ["a", "b", "c"]);
        assert_eq!(std::fs::read(d.join("a")).unwrap(), b"two");
        assert!(write(&d.join("no/such/dir/f"), b"x").is_err());
        std::fs::remove_dir_all(&d).unwrap();
    }
}
