//! Profiling harness (not a benchmark): 300 Monte Carlo runs of a tactical
//! car point on one thread, for `perf record` / callgrind
//! (`profile_mc N [point|lanes|prepare]`; `prepare` renders and prepares
//! the car profile N times, the fixed cost of a command).
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, simulate_run};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};

fn main() {
    let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
    let d2r = imucheck::sim::earth::DEG_TO_RAD;
    let sds = ErrorSds::from_levels(
        1e-3 * 9.80665,
        10.0 * d2r / 3600.0,
        100e-6 * 9.80665,
        0.01 * d2r / 60.0,
        Level::Tactical,
        Level::Tactical,
    );
    let spec = PointSpec {
        sds,
        tuning: BiasPsdTuning::default(),
        runs: 1,
        seed: 1,
        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
    };
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(300);
    let mode = std::env::args().nth(2).unwrap_or_default();
    if mode == "prepare" {
        // The fixed cost of a command: render the car and prepare it, n times.
        let t = std::time::Instant::now();
        for _ in 0..n {
            let profile = imucheck::motion::builtin::car().render();
            std::hint::black_box(PreparedProfile::new("car", &profile).unwrap());
        }
        println!("prepare: {:.2} ms each", t.elapsed().as_secs_f64() * 1e3 / n as f64);
        return;
    }
    if mode == "point" {
        let spec = PointSpec { runs: n, ..spec };
        let reps: usize = std::env::args().nth(3).and_then(|s| s.parse().ok()).unwrap_or(1);
        for _ in 0..reps {
            let t = std::time::Instant::now();
            let r = imucheck::mc::montecarlo::run_point(&prep, &spec);
            println!(
                "run_point: {:.1} ms, score {}",
                t.elapsed().as_secs_f64() * 1e3,
                r.score
            );
        }
        return;
    }
    let lanes = mode == "lanes";
    let mut acc = 0.0;
    if lanes {
        for g in 0..n / 4 {
            let r = imucheck::mc::montecarlo::simulate_runs::<4>(&prep, &spec, std::array::from_fn(|l| 4 * g + l));
            acc += r.iter().map(|x| x.errors.len() as f64).sum::<f64>();
        }
    } else {
        for i in 0..n {
            acc += simulate_run(&prep, &spec, i).errors.len() as f64;
        }
    }
    println!("{acc}");
}
