//! YAML input with errors that name the file, line and field.
//!
//! serde-saphyr (maintained, panic-free, budgeted against alias bombs)
//! deserializes straight into typed structs with `deny_unknown_fields`;
//! duplicate keys are errors by default. Inputs over 1 MB are refused
//! before parsing.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// Largest YAML input accepted (bytes).
pub const MAX_YAML_BYTES: usize = 1024 * 1024;

/// Read and deserialize a YAML file.
pub fn read_yaml<T: DeserializeOwned>(path: &Path) -> Result<T> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, &e))?;
    if meta.len() > MAX_YAML_BYTES as u64 {
        return Err(Error::new(
            path,
            format!(
                "file is {} bytes; YAML inputs are limited to {MAX_YAML_BYTES}",
                meta.len()
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, &e))?;
    parse_yaml(&text, path)
}

/// Deserialize YAML text; `path` names the source in errors.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    if text.len() > MAX_YAML_BYTES {
        return Err(Error::new(
            path,
            format!(
                "input is {} bytes; YAML inputs are limited to {MAX_YAML_BYTES}",
                text.len()
            ),
        ));
    }
    serde_saphyr::from_str::<T>(text).map_err(|e| {
        let plain = e.without_snippet().to_string();
        let mut msg = plain.trim_start_matches("error: ").to_string();
        // Drop the "line L column C: " prefix; the line goes in its own field.
        if msg.starts_with("line ")
            && let Some((_, rest)) = msg.split_once(": ")
        {
            msg = rest.to_string();
        }
        // And a trailing " at line L, column C" that some messages repeat.
        if let Some(i) = msg.rfind(" at line ") {
            msg.truncate(i);
        }
        let mut err = Error::new(path, msg);
        if let Some(loc) = e.location() {
            err = err.at_line(loc.line() as usize);
        }
        err
    })
}
