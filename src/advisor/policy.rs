//! The judge policy: where a check's verdicts come from. The boundary
//! tables hold the method's defaults only (100 runs, seed 1, the default
//! tuning: `boundary/README.md`), so any other choice means a fresh Monte
//! Carlo; `--mode auto` answers from the tables with a fresh Monte Carlo
//! where they are unsure, `table` from the tables alone, `fresh` from a
//! fresh Monte Carlo always (interface.md, `check --mode`).

use super::judge::{Judge, TableJudge};
use crate::boundary::lookup::Table;
use crate::error::{Error, Result};
use crate::mc::point::BiasPsdTuning;
use crate::motion::source::{Motion, MotionKind};
use crate::sim::kf_terms::FilterVariant;

/// Where verdicts come from, as asked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// The tables, with a fresh Monte Carlo where they cannot decide.
    Auto,
    /// The tables only.
    Table,
    /// A fresh Monte Carlo for every point.
    Fresh,
}

impl Source {
    pub fn name(self) -> &'static str {
        match self {
            Source::Auto => "auto",
            Source::Table => "table",
            Source::Fresh => "fresh",
        }
    }
}

/// Why a policy cannot be followed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Refusal {
    /// Tables only, but with other runs, seed or tuning than theirs.
    TablesHoldDefaultsOnly,
    /// Tables only, and none for this profile.
    NoTableFor(String),
}

/// The policy of one check: the source asked, whether the run options are
/// the tables' own, and the tables (given, then the embedded ones for the
/// profiles none was given for).
pub struct Policy {
    pub source: Source,
    /// The filter the verdicts are made with: the embedded tables hold the
    /// basic one only.
    pub filter: FilterVariant,
    /// Runs, seed and tuning are the tables' (only then do they answer).
    pub defaults: bool,
    pub tables: Vec<Table>,
}

impl Policy {
    /// The policy for `profiles` with the tables `given` (`--table`) and
    /// the embedded ones where the tables answer. What it cannot follow is
    /// asked of [`Policy::refusal`].
    pub fn new(
        source: Source,
        (runs, seed, tuning, filter): (usize, u64, &BiasPsdTuning, FilterVariant),
        profiles: &[&str],
        given: Vec<Table>,
    ) -> Result<Policy> {
        let defaults = runs == crate::boundary::TABLE_RUNS
            && seed == crate::boundary::TABLE_SEED
            && *tuning == BiasPsdTuning::default();
        let mut tables = given;
        if defaults && source != Source::Fresh && filter == FilterVariant::Basic {
            for n in profiles {
                if !tables.iter().any(|t| t.spec.profile == *n)
                    && let Some(t) = crate::boundary::embedded::table(n)?
                {
                    tables.push(t);
                }
            }
        }
        Ok(Policy {
            source,
            filter,
            defaults,
            tables,
        })
    }

    /// Why the tables-only policy cannot be followed: other options than
    /// the tables', else a profile in `profiles` without a table (None:
    /// nothing to refuse, or another source).
    pub fn refusal(&self, profiles: &[&str]) -> Option<Refusal> {
        if self.source != Source::Table {
            return None;
        }
        if !self.defaults {
            return Some(Refusal::TablesHoldDefaultsOnly);
        }
        profiles
            .iter()
            .find(|p| !self.tables.iter().any(|t| t.spec.profile == **p))
            .map(|p| Refusal::NoTableFor(p.to_string()))
    }

    /// Whether the tables answer (else every verdict is a fresh Monte
    /// Carlo).
    pub fn uses_tables(&self) -> bool {
        self.defaults && !self.tables.is_empty() && self.source != Source::Fresh
    }

    fn tables_for<'a>(&'a self, profiles: &'a [&str]) -> impl Iterator<Item = &'a Table> {
        profiles
            .iter()
            .filter_map(|n| self.tables.iter().find(|t| t.spec.profile == *n))
    }

    /// Where the verdicts come from, in words (the reports' first line).
    pub fn method_text(&self, profiles: &[&str]) -> String {
        let coverage: Vec<String> = self
            .tables_for(profiles)
            .map(|t| {
                let (done, all) = t.coverage();
                let pct = 100.0 * done as f64 / all as f64;
                let pct = if done < all { pct.min(99.9) } else { pct };
                format!("{} {:.1} %", t.spec.profile, pct)
            })
            .collect();
        match (self.source, self.uses_tables()) {
            (Source::Fresh, _) => "fresh Monte Carlo".into(),
            (Source::Table, _) => format!(
                "boundary table only (unsure answers marked marginal; advice searched on its interpolated scores; points computed: {})",
                coverage.join(", ")
            ),
            (Source::Auto, true) => {
                let untabled: Vec<&str> = profiles
                    .iter()
                    .copied()
                    .filter(|p| !self.tables.iter().any(|t| t.spec.profile == *p))
                    .collect();
                format!(
                    "boundary table, with a fresh Monte Carlo where it is unsure (advice searched on its interpolated scores, a fresh Monte Carlo outside it; points computed: {}){}",
                    coverage.join(", "),
                    if untabled.is_empty() {
                        String::new()
                    } else {
                        format!("; no table for {}: a fresh Monte Carlo", untabled.join(", "))
                    }
                )
            }
            (Source::Auto, false) if !self.defaults => {
                "fresh Monte Carlo (the boundary tables hold 100 runs, seed 1 and the default tuning only)".into()
            }
            (Source::Auto, false) if self.filter != FilterVariant::Basic => format!(
                "fresh Monte Carlo (the shipped boundary tables hold the basic filter, not {})",
                self.filter.name()
            ),
            (Source::Auto, false) => "fresh Monte Carlo (no boundary table for these profiles)".into(),
        }
    }

    /// The tables that answer, each by where it came from, its checksum
    /// and size (empty where none does).
    pub fn table_names(&self, profiles: &[&str]) -> Vec<String> {
        if !self.uses_tables() {
            return Vec::new();
        }
        self.tables_for(profiles)
            .map(|t| {
                format!(
                    "{}: {} ({}, {} points)",
                    t.spec.profile,
                    t.origin,
                    t.checksum
                        .as_ref()
                        .map_or("not sealed".into(), |c| format!("fnv1a-64 {c}")),
                    t.spec.grid.len()
                )
            })
            .collect()
    }

    /// The judge the policy names: the tables (with `fresh` as their
    /// fallback in auto mode), or `fresh` itself.
    pub fn judge(self, fresh: &dyn Judge) -> Chosen<'_> {
        if self.uses_tables() {
            Chosen::Tables(TableJudge::new(
                self.tables,
                (self.source == Source::Auto).then_some(fresh),
            ))
        } else {
            Chosen::Fresh(fresh)
        }
    }
}

/// The judge a policy chose.
pub enum Chosen<'a> {
    Tables(TableJudge<'a>),
    Fresh(&'a dyn Judge),
}

impl Chosen<'_> {
    pub fn as_judge(&self) -> &dyn Judge {
        match self {
            Chosen::Tables(t) => t,
            Chosen::Fresh(f) => *f,
        }
    }
}
/// A table given must hold the filter the verdicts are made with.
pub fn tables_match_filter(tables: &[Table], filter: FilterVariant, paths: &[std::path::PathBuf]) -> Result<()> {
    for (t, path) in tables.iter().zip(paths) {
        if t.spec.filter != filter {
            return Err(Error::new(
                path,
                format!(
                    "the table was built with the {} filter and the verdicts are the {} filter's (the smallest --filter): give --filter {} or a table built with `boundary build --filter {}`",
                    t.spec.filter.name(),
                    filter.name(),
                    t.spec.filter.name(),
                    filter.name()
                ),
            )
            .in_field("--table"));
        }
    }
    Ok(())
}

/// A table given for a user motion must have been built on that motion:
/// its `# motion:` fingerprint is the motion's.
pub fn tables_match_motions(tables: &[Table], motions: &[Motion], paths: &[std::path::PathBuf]) -> Result<()> {
    for (t, path) in tables.iter().zip(paths) {
        let Some(fp) = t.spec.motion else {
            continue;
        };
        let Some(m) = motions.iter().find(|m| m.name == t.spec.profile) else {
            return Err(Error::new(
                path,
                format!(
                    "the table is for the motion `{}`, which no --profile names: add --profile with that motion's file",
                    t.spec.profile
                ),
            )
            .in_field("--table"));
        };
        let own = crate::boundary::fingerprint(&m.profile);
        if m.kind == MotionKind::BuiltIn || own != fp {
            let motion = m.file.as_ref().map_or(m.name.clone(), |f| f.display().to_string());
            return Err(Error::new(
                path,
                format!(
                    "the table was built on another motion named `{}` (fingerprint {fp:016x}; this motion's is {own:016x}): the motion file changed since; rebuild it for this motion ({} points, on the table's own grid; resumable with --resume) with\n    {}\nthen give --table {}",
                    t.spec.profile,
                    t.spec.grid.len(),
                    rebuild_command(&t.spec, &motion, path),
                    shell_word(&rebuilt_path(path).display().to_string())
                ),
            )
            .in_field("--table"));
        }
    }
    Ok(())
}

/// Where the rebuild of the table at `path` goes: beside it, `NAME.rebuilt.tsv`
/// (the old table is kept; a build refuses an existing file).
fn rebuilt_path(path: &std::path::Path) -> std::path::PathBuf {
    let stem = path
        .file_stem()
        .map_or("table".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}.rebuilt.tsv"))
}

/// The command that builds the table of `spec` again on `motion` (a
/// file), runnable as printed: the old table's own grid (a table file is
/// a grid file too: `--grid` reads its `# grid` lines) where it is not
/// the shipped one, its filter where not the basic one, a new file.
pub fn rebuild_command(spec: &crate::boundary::TableSpec, motion: &str, path: &std::path::Path) -> String {
    let mut c = format!("imucheck boundary build --profile {}", shell_word(motion));
    if spec.grid != crate::boundary::grid::Grid::shipped() {
        c.push_str(&format!(" --grid {}", shell_word(&path.display().to_string())));
    }
    if spec.filter != FilterVariant::Basic {
        c.push_str(&format!(" --filter {}", spec.filter.name()));
    }
    c.push_str(&format!(
        " --out {}",
        shell_word(&rebuilt_path(path).display().to_string())
    ));
    c
}

/// `word` as one word of a POSIX shell command line: as it is where it
/// holds only characters no shell treats specially, else single-quoted.
pub fn shell_word(word: &str) -> String {
    let plain = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "._/-+=:,@%".contains(c));
    if plain {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::{rebuild_command, shell_word};

    #[test]
    fn a_word_is_quoted_only_where_a_shell_would_split_or_expand_it() {
        assert_eq!(shell_word("tables/my-robot.tsv"), "tables/my-robot.tsv");
        assert_eq!(shell_word("my robot.tsv"), "'my robot.tsv'");
        assert_eq!(shell_word("it's.tsv"), "'it'\\''s.tsv'");
        assert_eq!(shell_word("$HOME/t.tsv"), "'$HOME/t.tsv'");
        assert_eq!(shell_word(""), "''");
    }

    #[test]
    fn the_rebuild_command_names_the_grid_only_where_it_is_not_the_shipped_one() {
        let mut spec = crate::boundary::TableSpec {
            profile: "robot".into(),
            motion: Some(1),
            filter: crate::sim::kf_terms::FilterVariant::Basic,
            runs: 100,
            seed: 1,
            tuning: crate::mc::point::BiasPsdTuning::default(),
            grid: crate::boundary::grid::Grid::shipped(),
        };
        let path = std::path::Path::new("t/robot.tsv");
        assert_eq!(
            rebuild_command(&spec, "robot.yaml", path),
            "imucheck boundary build --profile robot.yaml --out t/robot.rebuilt.tsv"
        );
        spec.grid.axes[5].values.truncate(3);
        spec.filter = crate::sim::kf_terms::FilterVariant::Sf;
        assert_eq!(
            rebuild_command(&spec, "my robot.yaml", path),
            "imucheck boundary build --profile 'my robot.yaml' --grid t/robot.tsv --filter sf --out t/robot.rebuilt.tsv"
        );
    }
}
