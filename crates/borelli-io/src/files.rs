//! Result files written so that a failure never leaves a partial file that looks complete, into
//! folders created as OpenSim's tools create their results directory, each written file reported
//! with what it holds and whether it replaced an earlier one.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use serde::Serialize;

/// A file a run wrote.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct WrittenFile {
    /// Where, as given (relative paths stay relative to the working folder).
    pub path: PathBuf,
    /// What it holds, in a few words.
    pub content: String,
    /// Whether a file of that name was there before and has been replaced.
    pub replaced: bool,
}

/// A result file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {reason}")]
pub struct WriteError {
    /// The file, or the folder that could not be created.
    pub path: PathBuf,
    /// Why.
    pub reason: io::Error,
}

/// Writes `bytes` to `path`, creating its folder when missing, through a temporary file in the
/// same folder and a rename: `path` is either the complete new file or untouched, whatever
/// happens to the process and whoever reads it meanwhile. `content` says what the file holds.
///
/// The file is not synced to disk (as OpenSim's tools do not sync theirs): an `fsync` costs
/// 7–12 ms per file on a virtual disk, more than solving a whole inverse-kinematics trial, and
/// only an operating-system crash right after the rename could lose a result that a rerun
/// recomputes.
pub fn write_atomic(
    path: &Path,
    bytes: &[u8],
    content: impl Into<String>,
) -> Result<WrittenFile, WriteError> {
    let failed = |path: &Path, reason| WriteError {
        path: path.to_path_buf(),
        reason,
    };
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty());
    if let Some(dir) = dir {
        fs::create_dir_all(dir).map_err(|e| failed(dir, e))?;
    }
    let name = path.file_name().ok_or_else(|| {
        failed(
            path,
            io::Error::new(io::ErrorKind::InvalidInput, "not a file path"),
        )
    })?;
    let tmp_name = format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id());
    let tmp = match dir {
        Some(d) => d.join(tmp_name),
        None => tmp_name.into(),
    };
    let replaced = path.exists();
    let write = || -> io::Result<()> {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = fs::remove_file(&tmp);
        failed(path, e)
    })?;
    Ok(WrittenFile {
        path: path.to_path_buf(),
        content: content.into(),
        replaced,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_in_a_missing_folder_is_written_and_a_second_write_says_it_replaced_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("results/walk/ik.mot");
        let first = write_atomic(&path, b"one", "a motion").unwrap();
        assert!(!first.replaced);
        let second = write_atomic(&path, b"two", "a motion").unwrap();
        assert!(second.replaced);
        assert_eq!(fs::read(&path).unwrap(), b"two");
        // No temporary file is left beside it.
        assert_eq!(fs::read_dir(path.parent().unwrap()).unwrap().count(), 1);
    }

    #[test]
    fn a_path_that_cannot_be_written_names_it() {
        let dir = tempfile::tempdir().unwrap();
        let blocker = dir.path().join("file");
        fs::write(&blocker, b"x").unwrap();
        let e = write_atomic(&blocker.join("inside.sto"), b"x", "t").unwrap_err();
        assert!(e.to_string().contains("file"), "{e}");
    }
}
