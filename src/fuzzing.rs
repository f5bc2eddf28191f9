//! Entry points for the fuzzers (`fuzz/`) and for the replay of their
//! corpus in the tests (`tests/it/fuzz_corpus.rs`): each feeds arbitrary
//! bytes to one of the parsers a user's input reaches. A parser may
//! refuse its input (an error is an answer); it must not panic, hang or
//! allocate without bound. Not part of imucheck's interface.

use std::path::Path;

/// Bytes as text, if they are UTF-8 (every reader takes text).
fn text(data: &[u8]) -> Option<&str> {
    std::str::from_utf8(data).ok()
}

/// A datasheet file (YAML with units).
pub fn datasheet(data: &[u8]) {
    if let Some(t) = text(data) {
        let _ = crate::advisor::datasheet::Datasheet::parse(t, Path::new("fuzz.yaml"));
    }
}

/// A quantity with its unit: the first byte picks the dimension.
pub fn units(data: &[u8]) {
    use crate::units::Dimension as D;
    let Some((&pick, rest)) = data.split_first() else {
        return;
    };
    let dims = [
        D::Acceleration,
        D::AccelNoise,
        D::AngularRate,
        D::RateNoise,
        D::Ratio,
        D::RatioOrAngle,
        D::GSensitivity,
        D::Duration,
    ];
    if let Some(t) = text(rest) {
        let _ = crate::units::parse(t, dims[pick as usize % dims.len()]);
    }
}

/// A truth profile in Groves' CSV format.
pub fn profile_csv(data: &[u8]) {
    if let Some(t) = text(data) {
        let _ = crate::motion::profile::Profile::parse_csv(t, Path::new("fuzz.csv"));
    }
}

/// A `trace` scenario file.
pub fn scenario(data: &[u8]) {
    if let Some(t) = text(data) {
        let _ = crate::cli::scenario::Scenario::parse(t, Path::new("fuzz.yaml"));
    }
}

/// A boundary table file, read against the grid its own header states
/// (so that small tables get past the header), and against the shipped
/// car grid.
pub fn table(data: &[u8]) {
    use crate::boundary::table::{Depth, parse_table_at};
    let Some(t) = text(data) else { return };
    let path = Path::new("fuzz.tsv");
    if let Ok(grid) = crate::boundary::Grid::from_header(t.lines().take(64))
        && grid.len() <= 4096
        && let Ok(spec) = crate::boundary::table_spec_on("car", grid)
    {
        for depth in [Depth::Full, Depth::Index] {
            let _ = parse_table_at(t, path, &spec, depth);
        }
    }
    if let Ok(spec) = crate::boundary::table_spec("car") {
        let _ = parse_table_at(t, path, &spec, Depth::Full);
    }
}
