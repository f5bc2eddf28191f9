//! What runs that adapt would buy a boundary-table build. A
//! sample of each table's grid (every `STRIDE`-th point, both profiles,
//! the tables' own tuning, 100 runs, seed 1) run twice, alternately:
//! as the table is built (100 fixed runs, `boundary::compute_point`) and
//! with early stops (`mc::sequential`, no growth: a table keeps one count
//! per point). Prints the verdicts that differ, the runs and the time each
//! way, and the whole-table estimate the ratio gives.
//!
//!     cargo run --release --example table_adaptive [STRIDE]
use imucheck::boundary::{compute_point, table_spec};
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile};
use imucheck::mc::sequential::{Decision, Schedule, run_scheduled};
use imucheck::motion::builtin;

fn main() {
    let stride: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(997);
    let (mut fixed_secs, mut adaptive_secs, mut runs, mut points, mut differ) = (0.0, 0.0, 0usize, 0usize, 0usize);
    for name in ["car", "quadcopter"] {
        let spec = table_spec(name).unwrap();
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        let schedule = Schedule {
            runs: spec.runs,
            early: true,
            max_runs: spec.runs,
        };
        for index in (0..spec.grid.len()).step_by(stride) {
            let gyro = spec.grid.values(index)[5];
            let t0 = std::time::Instant::now();
            let row = compute_point(&prep, &spec, index, gyro);
            fixed_secs += t0.elapsed().as_secs_f64();
            let point = PointSpec {
                sds: spec.grid.sds_at(index, gyro),
                tuning: spec.tuning,
                runs: spec.runs,
                seed: spec.seed,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            };
            let t0 = std::time::Instant::now();
            let d = run_scheduled(&prep, &point, &schedule);
            adaptive_secs += t0.elapsed().as_secs_f64();
            points += 1;
            runs += d.result.runs;
            let pass = row.diverged_runs == 0 && row.score <= 2.0;
            if (d.decision == Decision::Pass) != pass {
                differ += 1;
                println!(
                    "differs: {name} point {index}: 100 runs {:.3}, early at {} runs {:.3}",
                    row.score, d.result.runs, d.result.score
                );
            }
        }
    }
    let rate = adaptive_secs / fixed_secs;
    println!(
        "{points} grid points (every {stride}th of each table): {differ} verdicts differ; {runs} runs against {} ({:.1} per point); {fixed_secs:.1} s fixed, {adaptive_secs:.1} s with early stops (x{:.2}); a whole table's build (237,600 points with the refinement rungs' 62,245 more) would take x{rate:.2} the time",
        100 * points,
        runs as f64 / points as f64,
        1.0 / rate
    );
}
