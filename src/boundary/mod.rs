//! The precomputed pass/fail boundary (method.md §3): a grid over the study's
//! six dimensions, each point a fresh Monte Carlo with the default runs,
//! seed and tuning, kept as text tables in `boundary/`.

pub mod build;
pub mod embedded;
pub mod grid;
pub mod lookup;
pub mod refine;
pub mod rules;
pub mod summary;
pub mod table;

pub use build::{Built, build, compute_point, merge};
pub use grid::Grid;
pub use table::{Row, TableSpec};

/// The table's Monte Carlo: the method's default runs, seed and tuning
/// (a table answers only for these).
/// The method's defaults (method.md §2, boundary/README.md).
pub const TABLE_RUNS: usize = 100;
pub const TABLE_SEED: u64 = 1;

/// The spec of a table on `grid` (a user's own, read by
/// [`read_grid`]) for a built-in `profile`.
pub fn table_spec_on(profile: &str, grid: Grid) -> Result<TableSpec, NotBuiltIn> {
    Ok(TableSpec {
        grid,
        ..table_spec(profile)?
    })
}

/// A grid from a file of the six `# grid NAME: v1 v2 ...` lines (as a
/// table's header gives them; other lines are ignored).
pub fn read_grid(path: &std::path::Path) -> crate::error::Result<Grid> {
    let text = crate::error::read_bounded(path, table::MAX_TABLE_BYTES, "grid and table files")?;
    parse_grid(&text, path)
}

/// The grid of grid or table text (as [`read_grid`]); `path` names it in errors.
pub fn parse_grid(text: &str, path: &std::path::Path) -> crate::error::Result<Grid> {
    Grid::from_header(text.lines()).map_err(|(line, m)| {
        let e = crate::error::Error::new(path, format!("not a grid: {m}"));
        match line {
            Some(n) => e.at_line(n),
            None => e,
        }
    })
}

/// A profile name that is no built-in one (the tables are built on the
/// built-in profiles).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotBuiltIn(pub String);

impl std::fmt::Display for NotBuiltIn {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        write!(
            f,
            "`{}` is not a built-in motion; allowed: {} (or a motion file)",
            self.0,
            crate::motion::source::builtin_names_text()
        )
    }
}

/// FNV-1a 64 of a motion's truth as Groves CSV text: what a table built on
/// a user motion records, so it is never used with another motion.
pub fn fingerprint(profile: &crate::motion::profile::Profile) -> u64 {
    table::checksum(profile.to_csv().as_bytes())
}

/// The spec of a table on the shipped grid for `motion`: a built-in one's
/// by name, a user motion's with its fingerprint.
pub fn table_spec_of(motion: &crate::motion::source::Motion) -> TableSpec {
    match table_spec(&motion.name) {
        Ok(spec) if motion.kind == crate::motion::source::MotionKind::BuiltIn => spec,
        _ => TableSpec {
            profile: motion.name.clone(),
            motion: Some(fingerprint(&motion.profile)),
            filter: crate::sim::kf_terms::FilterVariant::Basic,
            runs: TABLE_RUNS,
            seed: TABLE_SEED,
            tuning: crate::mc::point::BiasPsdTuning::default(),
            grid: Grid::shipped(),
        },
    }
}

/// The spec a table file's header names: a built-in profile's, or a user
/// motion's with the fingerprint on its `# motion:` line.
pub fn table_spec_from_header(text: &str) -> Result<TableSpec, String> {
    let header = || text.lines().take_while(|l| l.starts_with('#'));
    let filter = match header().find_map(|l| l.strip_prefix(table::FILTER_PREFIX)) {
        None => crate::sim::kf_terms::FilterVariant::Basic,
        Some(rest) => {
            let name = rest.split_whitespace().next().unwrap_or("");
            crate::sim::kf_terms::FilterVariant::parse(name)
                .ok_or_else(|| format!("`# filter: {rest}`: `{name}` is not a filter; allowed: sf, sfc, full"))?
        }
    };
    Ok(TableSpec {
        filter,
        ..table_spec_from_header_motion(text)?
    })
}

/// [`table_spec_from_header`] but for the filter.
fn table_spec_from_header_motion(text: &str) -> Result<TableSpec, String> {
    let header = || text.lines().take_while(|l| l.starts_with('#'));
    let profile = header()
        .find_map(|l| l.strip_prefix("# profile: "))
        .ok_or("no `# profile:` header line: not a boundary table")?;
    let fingerprint = header().find_map(|l| l.strip_prefix(table::MOTION_PREFIX));
    match fingerprint {
        None => table_spec(profile).map_err(|e| {
            format!("{e}; a table built on your own motion has a `# motion:` line, and this one has none")
        }),
        Some(rest) => {
            let hex = rest.split_whitespace().next().unwrap_or("");
            let fp = u64::from_str_radix(hex, 16)
                .map_err(|_| format!("`# motion: fnv1a-64 {rest}`: `{hex}` is not a hex fingerprint"))?;
            Ok(TableSpec {
                profile: profile.to_string(),
                motion: Some(fp),
                filter: crate::sim::kf_terms::FilterVariant::Basic,
                runs: TABLE_RUNS,
                seed: TABLE_SEED,
                tuning: crate::mc::point::BiasPsdTuning::default(),
                grid: Grid::shipped(),
            })
        }
    }
}

/// The spec of the shipped table for a built-in `profile`.
pub fn table_spec(profile: &str) -> Result<TableSpec, NotBuiltIn> {
    if crate::motion::builtin::builtin(profile).is_none() {
        return Err(NotBuiltIn(profile.to_string()));
    }
    Ok(TableSpec {
        profile: profile.to_string(),
        motion: None,
        filter: crate::sim::kf_terms::FilterVariant::Basic,
        runs: TABLE_RUNS,
        seed: TABLE_SEED,
        tuning: crate::mc::point::BiasPsdTuning::default(),
        grid: Grid::shipped(),
    })
}
