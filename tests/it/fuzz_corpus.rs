//! The fuzzers' corpus replayed: every input the coverage-
//! guided fuzzers in `fuzz/` kept, and every crash they found once (fixed
//! since, kept as a regression), fed to the same parser entry points on
//! stable Rust. A parser may refuse an input; it must not panic, and no
//! input may take more than a second.

use std::path::Path;

fn replay(target: &str, run: fn(&[u8])) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        let t = std::time::Instant::now();
        let outcome = std::panic::catch_unwind(|| run(&data));
        assert!(outcome.is_ok(), "{target}: {} panics", path.display());
        assert!(
            t.elapsed().as_secs_f64() < 1.0,
            "{target}: {} took {:?}",
            path.display(),
            t.elapsed()
        );
        n += 1;
    }
    assert!(n >= 3, "{target}: only {n} corpus inputs in {}", dir.display());
}

#[test]
fn datasheet_corpus() {
    replay("datasheet", imucheck::fuzzing::datasheet);
}

#[test]
fn units_corpus() {
    replay("units", imucheck::fuzzing::units);
}

#[test]
fn profile_csv_corpus() {
    replay("profile_csv", imucheck::fuzzing::profile_csv);
}

#[test]
fn scenario_corpus() {
    replay("scenario", imucheck::fuzzing::scenario);
}

#[test]
fn table_corpus() {
    replay("table", imucheck::fuzzing::table);
}

#[test]
fn grid_corpus() {
    replay("grid", imucheck::fuzzing::grid);
}

#[test]
fn shard_corpus() {
    replay("shard", imucheck::fuzzing::shard);
}

#[test]
fn motion_script_corpus() {
    replay("motion_script", imucheck::fuzzing::motion_script);
}

#[test]
fn gnss_ins_sim_corpus() {
    replay("gnss_ins_sim", imucheck::fuzzing::gnss_ins_sim);
}
