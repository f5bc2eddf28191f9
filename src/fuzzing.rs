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
        let _ = crate::datasheet::Datasheet::parse(t, Path::new("fuzz.yaml"));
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
        D::Length,
        D::Speed,
        D::Angle,
        D::Frequency,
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

/// A motion script (YAML): parsed, and rendered where it is short (a
/// fuzzer's input must run in milliseconds; the readers bound a real
/// motion's length).
pub fn motion_script(data: &[u8]) {
    if let Some(t) = text(data)
        && let Ok(spec) = crate::motion::script::parse_script(t, Path::new("fuzz.yaml"))
        && spec.duration() * spec.rate_hz < 20_000.0
    {
        let _ = spec.render();
    }
}

/// A gnss-ins-sim motion definition (CSV): parsed, and rendered where it is
/// short (as [`motion_script`]).
pub fn gnss_ins_sim(data: &[u8]) {
    if let Some(t) = text(data)
        && let Ok(def) = crate::motion::gnss_ins_sim::parse(t, Path::new("fuzz.csv"))
        && def.commands.iter().map(|c| c.duration).sum::<f64>() < 200.0
    {
        let _ = crate::motion::gnss_ins_sim::render(&def, Path::new("fuzz.csv"));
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

/// A grid file (`--grid`): the six `# grid` lines, bounded before any
/// allocation; a grid that reads is small enough to index every point.
pub fn grid(data: &[u8]) {
    let Some(t) = text(data) else { return };
    if let Ok(g) = crate::boundary::Grid::from_header(t.lines()) {
        assert!(g.len() <= crate::boundary::grid::MAX_GRID_POINTS);
        let last = g.len() - 1;
        assert_eq!(g.index(&g.coords(last)), last);
    }
}

/// A shard file: a valid header on a small grid with a `# shard: K/N`
/// line (K, N from the first two bytes), then the rest as its rows; read
/// as a shard (labels checked) and as a table to resume.
pub fn shard(data: &[u8]) {
    use crate::boundary::table::{Depth, parse_table_at};
    let [k, n, rest @ ..] = data else { return };
    let Some(rows) = text(rest) else { return };
    let n = usize::from(*n % 8) + 1;
    let k = usize::from(*k) % n + 1;
    let Ok(grid) = crate::boundary::Grid::from_header(SHARD_GRID.lines()) else {
        return;
    };
    let Ok(spec) = crate::boundary::table_spec_on("car", grid) else {
        return;
    };
    let mut lines = spec.header();
    lines.push(format!("# shard: {k}/{n}"));
    lines.push(crate::boundary::table::COLUMNS.join("\t"));
    let file = lines.join("\n") + "\n" + rows;
    for depth in [Depth::Full, Depth::Index] {
        if let Ok(t) = parse_table_at(&file, Path::new("fuzz-shard.tsv"), &spec, depth) {
            assert!(
                t.rows.iter().all(|r| r.index % n == k - 1),
                "a shard's rows are its own"
            );
        }
    }
}

/// The grid of [`shard`]'s header: 2 x 1 x 2 x 1 x 3 x 4 = 48 points.
const SHARD_GRID: &str = "# grid accel_ho: 0 4\n# grid gyro_ho: 0\n# grid accel_noise_ug_rthz: 100 500\n# grid gyro_noise_deg_rth: 0.01\n# grid accel_bias_mg: 1 10 100\n# grid gyro_bias_deg_h: 10 100 1000 10000\n";
