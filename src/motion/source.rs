//! Where a truth motion comes from (docs/interface.md "Your own motion"):
//! a built-in one by name, a Groves CSV profile, a motion script (YAML) or
//! a gnss-ins-sim motion definition (CSV), each read, rendered and checked
//! into a [`Motion`] the same way.

use std::path::{Path, PathBuf};

use super::builtin;
use super::profile::Profile;
use crate::error::{Error, Result};

/// Where the truth comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum ProfileSource {
    /// A built-in scenario (`car`, `quadcopter`, `robot`, `fixed-wing`).
    BuiltIn(String),
    /// A file: a Groves CSV, a motion script or a gnss-ins-sim definition.
    File(PathBuf),
}

/// The kind of file a motion was read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MotionKind {
    BuiltIn,
    /// Groves' 10-column truth profile.
    GrovesCsv,
    /// A motion script ([`super::script`]).
    Script,
    /// A gnss-ins-sim motion definition ([`super::gnss_ins_sim`]).
    GnssInsSim,
}

impl MotionKind {
    /// For reports.
    pub fn describe(self) -> &'static str {
        match self {
            MotionKind::BuiltIn => "built-in",
            MotionKind::GrovesCsv => "Groves CSV profile",
            MotionKind::Script => "motion script",
            MotionKind::GnssInsSim => "gnss-ins-sim motion definition",
        }
    }
}

/// A motion ready to judge on: its name (reports, tables), where it came
/// from, the rendered truth and what the checks warn of.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    pub name: String,
    pub kind: MotionKind,
    /// The file (None for a built-in).
    pub file: Option<PathBuf>,
    pub profile: Profile,
    /// What a verdict on it should be read with (docs/interface.md).
    pub warnings: Vec<String>,
}

/// The names of the motions a `--profile` may name besides files.
pub fn builtin_names_text() -> String {
    builtin::BUILTIN_NAMES.join(", ")
}

/// Load a profile for one deterministic run (`trace`): a built-in scenario
/// by name, or a file of any motion kind, its file checks made but not
/// the verdict's (a trace of a motion shorter than [`super::validate::MIN_DURATION`]
/// is still a trace).
pub fn load_profile(source: &ProfileSource) -> Result<Profile> {
    match source {
        ProfileSource::BuiltIn(name) => load_motion(name).map(|m| m.profile),
        ProfileSource::File(p) => read_file(p).map(|m| m.profile),
    }
}

/// A `--profile` or scenario `profile:` value: a built-in motion's name,
/// else a file.
pub fn source_of(arg: &str) -> ProfileSource {
    if builtin::builtin_script(arg).is_some() {
        ProfileSource::BuiltIn(arg.to_string())
    } else {
        ProfileSource::File(PathBuf::from(arg))
    }
}

/// A motion by `--profile` argument: a built-in name, else a file path.
pub fn load_motion(arg: &str) -> Result<Motion> {
    if let Some(spec) = builtin::builtin(arg) {
        return Ok(Motion {
            name: spec.name.clone(),
            kind: MotionKind::BuiltIn,
            file: None,
            profile: spec.render(),
            warnings: Vec::new(),
        });
    }
    let path = Path::new(arg);
    if !path.exists() {
        // A name close to a built-in one is a mistyped name, not a file.
        let close = (path.extension().is_none())
            .then(|| builtin_near(arg))
            .flatten()
            .map(|b| format!("did you mean `{b}`? "))
            .unwrap_or_default();
        return Err(Error::new(
            path,
            format!(
                "no such motion file, nor a built-in motion; {close}built in: {}; or give a Groves CSV profile, a motion script (.yaml) or a gnss-ins-sim motion definition (.csv)",
                builtin_names_text()
            ),
        )
        .in_field("--profile"));
    }
    read_motion(path)
}

/// The built-in motion a mistyped `name` most likely means: within two
/// edits (Damerau-Levenshtein), case aside.
fn builtin_near(name: &str) -> Option<&'static str> {
    let lower = name.to_lowercase();
    builtin::BUILTIN_NAMES
        .iter()
        .map(|&b| (strsim::damerau_levenshtein(&lower, b), b))
        .filter(|&(d, _)| d <= 2)
        .min()
        .map(|(_, b)| b)
}

/// Read a motion file to judge on: read, rendered and checked, and long enough for a
/// verdict ([`super::validate::too_short`]).
pub fn read_motion(path: &Path) -> Result<Motion> {
    let m = read_file(path)?;
    if let Some(why) = super::validate::too_short(&m.profile) {
        return Err(Error::new(path, why));
    }
    Ok(m)
}

/// Read a motion file, its kind told by its extension and first line.
fn read_file(path: &Path) -> Result<Motion> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let stem = path
        .file_stem()
        .map_or_else(|| "motion".to_string(), |s| s.to_string_lossy().into_owned());
    // A file named as a built-in motion (`profile car --out car.csv`) is
    // named by its whole file name, so that reports and tables tell it
    // from the built-in.
    let stem = if builtin::builtin_script(&stem).is_some() {
        path.file_name().map_or(stem, |f| f.to_string_lossy().into_owned())
    } else {
        stem
    };
    let mut warnings = Vec::new();
    let (name, kind, profile) = if ext == "yaml" || ext == "yml" {
        let spec = super::script::read_script(path)?;
        if spec.duration() > super::validate::MAX_DURATION {
            return Err(Error::new(
                path,
                format!(
                    "the segments last {} s in all; at most {} s is judged",
                    crate::fmt::fmt_g(spec.duration()),
                    crate::fmt::fmt_g(super::validate::MAX_DURATION)
                ),
            )
            .in_field("segments"));
        }
        (spec.name.clone(), MotionKind::Script, spec.render())
    } else {
        let text = crate::error::read_bounded(path, super::profile::MAX_PROFILE_BYTES, "motion files")?;
        if super::gnss_ins_sim::looks_like(&text) {
            let def = super::gnss_ins_sim::parse(&text, path)?;
            let (profile, no_gps) = super::gnss_ins_sim::render(&def, path)?;
            if let (Some(first), Some(last)) = (no_gps.first(), no_gps.last()) {
                warnings.push(format!(
                    "{} command{} (lines {first}-{last}) {} GPS visibility 0: imucheck's filter has GNSS throughout (no outages are modelled, docs/method.md §6)",
                    no_gps.len(),
                    if no_gps.len() == 1 { "" } else { "s" },
                    if no_gps.len() == 1 { "has" } else { "have" }
                ));
            }
            (stem, MotionKind::GnssInsSim, profile)
        } else {
            (stem, MotionKind::GrovesCsv, Profile::parse_csv(&text, path)?)
        }
    };
    if builtin::builtin_script(&name).is_some() && kind != MotionKind::BuiltIn {
        return Err(Error::new(
            path,
            format!(
                "the motion is named `{name}`, which is a built-in motion's name; give the script another `name:` so reports and tables cannot confuse the two"
            ),
        ));
    }
    warnings.extend(super::validate::acceleration_warning(&profile));
    Ok(Motion {
        name,
        kind,
        file: Some(path.to_path_buf()),
        profile,
        warnings,
    })
}
