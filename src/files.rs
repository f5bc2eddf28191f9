//! Files a command writes whole or not at all: the text goes to a new file
//! beside the target and is renamed over it, so a command stopped at any
//! moment (Ctrl-C, a kill, a full disk) leaves the target as it was, or
//! absent, never half written.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The file beside `out` that [`replace_file`] writes first.
pub fn partial_path(out: &Path) -> PathBuf {
    let mut tmp = out.as_os_str().to_owned();
    tmp.push(".partial");
    PathBuf::from(tmp)
}

/// Write `text` to a new file beside `out` and rename it over `out` (a
/// rename within one folder is atomic on POSIX file systems).
pub fn replace_file(out: &Path, text: &str) -> Result<()> {
    let tmp = partial_path(out);
    std::fs::write(&tmp, text).map_err(|e| Error::io(&tmp, &e))?;
    std::fs::rename(&tmp, out).map_err(|e| {
        // Nothing half done is left behind.
        let _ = std::fs::remove_file(&tmp);
        Error::io(out, &e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("imucheck-files-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_write_stopped_midway_leaves_the_old_file_whole() {
        let d = dir("stopped");
        let out = d.join("plot.svg");
        replace_file(&out, "<svg>old</svg>\n").unwrap();
        // A write killed midway: what it left is the partial file beside,
        // cut short; the target is untouched.
        std::fs::write(partial_path(&out), "<svg>ne").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "<svg>old</svg>\n");
        // The next write replaces both, whole.
        replace_file(&out, "<svg>new</svg>\n").unwrap();
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "<svg>new</svg>\n");
        assert!(!partial_path(&out).exists());
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_write_that_cannot_finish_leaves_nothing_behind() {
        // The rename fails (the target is a folder): no file by the
        // target's name holds part of the text, and none beside it.
        let d = dir("blocked");
        let out = d.join("plot.svg");
        std::fs::create_dir(&out).unwrap();
        let err = replace_file(&out, "<svg/>").unwrap_err();
        assert_eq!(err.file, out);
        assert!(out.is_dir());
        assert!(!partial_path(&out).exists(), "nor a partial file beside it");
        std::fs::remove_dir_all(&d).unwrap();
    }
}
