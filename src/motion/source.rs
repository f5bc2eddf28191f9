//! Where a truth profile comes from: a built-in scenario by name, or a
//! file in Groves' CSV format.

use std::path::PathBuf;

use super::builtin;
use super::profile::Profile;
use crate::error::{Error, Result};

/// Where the truth comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ProfileSource {
    /// A built-in scenario (`car`, `quadcopter`).
    BuiltIn(String),
    /// A Groves CSV file.
    File(PathBuf),
}

/// Load a profile: a built-in scenario by name, or a Groves CSV file.
pub fn load_profile(source: &ProfileSource) -> Result<Profile> {
    match source {
        ProfileSource::BuiltIn(name) => builtin::builtin(name).map(|m| m.render()).ok_or_else(|| {
            Error::new(
                "<profile>",
                format!("unknown built-in profile `{name}`; allowed: car, quadcopter"),
            )
        }),
        ProfileSource::File(p) => Profile::read_csv(p),
    }
}
