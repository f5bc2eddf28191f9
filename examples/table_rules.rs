//! Measures the boundary table's edge rules (boundary/README.md, "Edges
//! of the grid"): how far the score moves below the grid's least noises
//! (100 ug/rtHz, 0.01 deg/rth), with an array's smaller quantization, and
//! with higher-order errors below the tactical level, and with biases
//! below the grid's least (0.1 mg, 0.1 deg/h), at random grid points of
//! both profiles (100 runs, seed 1).
//!
//!     cargo run --release --example table_rules [bias]
//!
//! With `bias`, only the bias rules are measured.
use imucheck::boundary::{Grid, table_spec};
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::ErrorSds;
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

/// Noise factors below the grid's least: down to 3 % (a 64-array of a
/// part at a quarter of the least).
const FACTORS: [f64; 5] = [0.5, 0.25, 0.125, 0.0625, 0.03];

fn main() {
    let grid = Grid::shipped();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
    let only_bias = std::env::args().nth(1).as_deref() == Some("bias");
    let mut ranges = [(f64::INFINITY, 0.0f64); 6];
    let mut rows = 0;
    for name in ["car", "quadcopter"] {
        let spec = table_spec(name).unwrap();
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        let score = |s: ErrorSds| {
            let r = run_point(
                &prep,
                &PointSpec {
                    sds: s,
                    tuning: spec.tuning,
                    runs: 100,
                    seed: 1,
                },
            );
            (r.diverged_runs == 0).then_some(r.score)
        };
        for _ in 0..40 {
            let mut c = grid.coords((rng.next_u64() % grid.len() as u64) as usize);
            let c0 = c;
            c[2] = 0;
            c[3] = 0;
            let base = grid.sds(grid.index(&c));
            let mut line = format!("{name}\t{c:?}");
            // The biases cut below the least, from the point with that
            // bias at the least (its other coordinates as drawn).
            for (n, axis) in [(4, 4usize), (5, 5)] {
                let mut cb = c0;
                cb[axis] = 0;
                let at_least = grid.sds(grid.index(&cb));
                line += "\t|";
                let Some(reference) = score(at_least) else { continue };
                line += &format!("\t{reference:.4}");
                for k in FACTORS {
                    let mut s = at_least;
                    if axis == 4 {
                        s.accel_bias *= k;
                    } else {
                        s.gyro_bias *= k;
                    }
                    let r = score(s).map_or(f64::INFINITY, |x| x / reference);
                    ranges[n] = (ranges[n].0.min(r), ranges[n].1.max(r));
                    line += &format!("\t{r:.4}");
                }
            }
            if only_bias {
                rows += 1;
                println!("{line}");
                continue;
            }
            let Some(s0) = score(base) else { continue };
            rows += 1;
            line += &format!("\t{s0:.4}");
            // The same point at tactical levels, its higher-order errors
            // then cut below them.
            let tactical = grid.sds(grid.index(&[0, 0, c[2], c[3], c[4], c[5]]));
            let s_tactical = score(tactical).unwrap_or(f64::INFINITY);
            let below_tactical = |k: f64| {
                let mut s = tactical;
                s.accel_ho.scale_factor *= k;
                s.accel_ho.cross_axis *= k;
                s.gyro_ho.scale_factor *= k;
                s.gyro_ho.cross_axis *= k;
                s.gyro_ho.g_sensitivity *= k;
                s
            };
            let variants: [Vec<ErrorSds>; 4] = [
                FACTORS
                    .map(|k| ErrorSds {
                        accel_noise: base.accel_noise * k,
                        ..base
                    })
                    .to_vec(),
                FACTORS
                    .map(|k| ErrorSds {
                        gyro_noise: base.gyro_noise * k,
                        ..base
                    })
                    .to_vec(),
                [4.0f64, 64.0]
                    .map(|n| ErrorSds {
                        accel_quant: base.accel_quant / n.sqrt(),
                        gyro_quant: base.gyro_quant / n.sqrt(),
                        ..base
                    })
                    .to_vec(),
                [0.5, 0.25, 0.125].map(below_tactical).to_vec(),
            ];
            for (n, (v, range)) in variants.iter().zip(&mut ranges).enumerate() {
                line += "\t|";
                let reference = if n == 3 { s_tactical } else { s0 };
                if !reference.is_finite() {
                    continue;
                }
                for &s in v {
                    let r = score(s).map_or(f64::INFINITY, |x| x / reference);
                    *range = (range.0.min(r), range.1.max(r));
                    line += &format!("\t{r:.4}");
                }
            }
            println!("{line}");
        }
    }
    println!("{rows} points; score / score at the grid's edge (runs diverged: inf):");
    for (what, (lo, hi)) in [
        "accel noise below 100 ug/rtHz",
        "gyro noise below 0.01 deg/rth",
        "quantization / 2 and / 8",
        "higher-order errors / 2, / 4, / 8 below tactical",
        "accel bias below 0.1 mg",
        "gyro bias below 0.1 deg/h",
    ]
    .iter()
    .zip(ranges)
    {
        println!("  {what}: {lo:.4} to {hi:.4}");
    }
}
