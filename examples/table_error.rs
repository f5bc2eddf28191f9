//! Measures how far the table's own reading errs
//! (`src/boundary/rules.rs`): random points inside the grid, off its
//! points, each read from a table and re-simulated (100 runs, seed 1, the
//! table's tuning), two kinds per profile:
//! - `interpolation`: the higher-order figures exactly at a level, the
//!   biases (isotropic) and noises log-uniform over the grid's span;
//! - `between_levels`: the same, every higher-order figure log-uniform
//!   between two adjacent levels (independently per figure).
//!
//! Writes the rows of `boundary/table-error.tsv` (read: the table's
//! score, as `--mode table` gives it), then as comments the measured
//! ranges and, with the spreads then in the code, how many confident
//! answers disagree with the Monte Carlo:
//!
//!     cargo run --release --example table_error -- car=boundary/car.tsv \
//!         quadcopter=boundary/quadcopter.tsv > boundary/table-error.tsv
use imucheck::boundary::lookup::{Confidence, Table, lookup};
use imucheck::boundary::rules::{Measured, Rule, Spread, measured_range};
use imucheck::boundary::table::read_table;
use imucheck::boundary::table_spec;
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{ErrorSds, Level};
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

const G_0: f64 = 9.80665;
const DEG: f64 = std::f64::consts::PI / 180.0;
/// Points of each kind per profile.
const POINTS: usize = 250;

fn main() {
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(18);
    let mut u = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    println!("# imucheck table-error measurement: examples/table_error.rs (see its doc and src/boundary/rules.rs)");
    println!(
        "# runs: 100; seed: 1; tuning: the table's; {POINTS} points of each kind per profile, drawn with Xoshiro256++ seed 18"
    );
    println!("# read: the table's score; true: a fresh Monte Carlo's (inf: runs diverged)");
    let mut rows: Vec<Measured> = Vec::new();
    let mut wrong = Vec::new();
    let mut confident = 0;
    let mut tables = Vec::new();
    for arg in std::env::args().skip(1) {
        let (name, path) = arg.split_once('=').expect("give PROFILE=TABLE");
        let spec = table_spec(name).unwrap();
        let file = read_table(std::path::Path::new(path), &spec).unwrap_or_else(|e| panic!("{e}"));
        let table = Table::new(spec.clone(), file);
        let (done, all) = table.coverage();
        assert_eq!(done, all, "{path}: the table is not complete");
        println!("# {name}: {path}, {done} points");
        tables.push((name.to_string(), spec, table));
    }
    println!("{}", Measured::HEADER);
    for (name, spec, table) in &tables {
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        for rule in [Rule::Interpolation, Rule::BetweenLevels] {
            for _ in 0..POINTS {
                let mut log_uniform = |lo: f64, hi: f64| (lo.ln() + u() * (hi / lo).ln()).exp();
                let mut s = ErrorSds::from_levels(
                    log_uniform(0.1, 215.4) * 1e-3 * G_0,
                    log_uniform(0.1, 72000.0) * DEG / 3600.0,
                    log_uniform(100.0, 500.0) * 1e-6 * G_0,
                    log_uniform(0.01, 6.593) * DEG / 60.0,
                    Level::ALL[((u() * 6.0) as usize).min(5)],
                    Level::ALL[((u() * 6.0) as usize).min(5)],
                );
                if rule == Rule::BetweenLevels {
                    let (la, lg) = (1 + ((u() * 5.0) as usize).min(4), 1 + ((u() * 5.0) as usize).min(4));
                    let (a0, a1) = (Level::ALL[la - 1].accel(), Level::ALL[la].accel());
                    let (g0, g1) = (Level::ALL[lg - 1].gyro(), Level::ALL[lg].gyro());
                    let mut between = |lo: f64, hi: f64| (lo.ln() + u() * (hi / lo).ln()).exp();
                    s.accel_ho.scale_factor = between(a0.scale_factor, a1.scale_factor);
                    s.accel_ho.cross_axis = between(a0.cross_axis, a1.cross_axis);
                    s.gyro_ho.scale_factor = between(g0.scale_factor, g1.scale_factor);
                    s.gyro_ho.cross_axis = between(g0.cross_axis, g1.cross_axis);
                    s.gyro_ho.g_sensitivity = between(g0.g_sensitivity, g1.g_sensitivity);
                }
                let a = lookup(table, &s);
                let r = run_point(
                    &prep,
                    &PointSpec {
                        sds: s,
                        tuning: spec.tuning,
                        runs: 100,
                        seed: 1,
                        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
                    },
                );
                if a.confidence == Confidence::Confident {
                    confident += 1;
                    if a.pass != r.pass {
                        wrong.push(format!(
                            "# confidently wrong: {name} {}: table {} {:.3}, Monte Carlo {} {:.3} ({} diverged)",
                            rule.name(),
                            if a.pass { "pass" } else { "fail" },
                            a.score,
                            if r.pass { "pass" } else { "fail" },
                            r.score,
                            r.diverged_runs
                        ));
                    }
                }
                if !(a.score.is_finite() && a.score > 0.0) {
                    continue;
                }
                let m = Measured {
                    rule,
                    profile: name.clone(),
                    read: a.score,
                    reference: None,
                    truth: if r.diverged_runs == 0 { r.score } else { f64::INFINITY },
                    sensor: s,
                };
                println!("{}", m.line());
                rows.push(m);
            }
        }
    }
    let profiles: Vec<String> = {
        let mut p: Vec<String> = rows.iter().map(|r| r.profile.clone()).collect();
        p.dedup();
        p
    };
    for rule in [Rule::Interpolation, Rule::BetweenLevels] {
        for p in &profiles {
            let (lo, hi, n, diverged) = measured_range(&rows, rule, Some(p));
            let Spread { lo: slo, hi: shi } = Spread::from_measured(lo, hi);
            println!(
                "# {} ({p}): {n} rows, true / read {lo:.4} to {hi:.4}, {diverged} diverged; widened 1 % and rounded outward: {slo:.2} to {shi:.2}",
                rule.name()
            );
        }
    }
    println!(
        "# with the spreads in the code: {confident} confident answers, {} disagreeing with the Monte Carlo",
        wrong.len()
    );
    for w in wrong {
        println!("{w}");
    }
}
