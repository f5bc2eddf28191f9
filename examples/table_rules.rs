//! Measures the boundary table's edge rules (boundary/README.md, "Edges
//! of the grid"; `src/boundary/rules.rs`): how far the true score lies
//! from the one read when a sensor is read at an edge of the grid. At 64
//! random grid points of each profile (100 runs, seed 1, the table's
//! tuning), each point is cut past the edge and re-simulated:
//! - accelerometer and gyro noise below the grid's least (the point with
//!   its noises at the least, cut to 50, 25, 12.5, 6.25 and 3 %);
//! - quantization as fine as a 4- and a 64-array's;
//! - higher-order figures below tactical (the point at tactical levels,
//!   every figure cut to 50, 25 and 12.5 %);
//! - accelerometer and gyro bias below the grid's least (the point with
//!   that bias at the least, cut as the noises);
//! - biases that differ by axis (the point as drawn, two of each
//!   sensor's axes cut to a random 10-100 % or to zero).
//!
//! Both scores run at the same seed, so the ratio is the rule's effect,
//! not Monte Carlo noise. Writes the rows of `boundary/edge-rules.tsv`:
//!
//!     cargo run --release --example table_rules > boundary/edge-rules.tsv
use imucheck::boundary::rules::{Measured, Rule, Spread, measured_range};
use imucheck::boundary::{Grid, table_spec};
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::ErrorSds;
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

/// Noise and bias factors below the grid's least: down to 3 % (a
/// 64-array of a part at a quarter of the least).
const FACTORS: [f64; 5] = [0.5, 0.25, 0.125, 0.0625, 0.03];
/// Grid points drawn per profile.
const POINTS: usize = 64;

fn main() {
    let grid = Grid::shipped();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(7);
    let mut u = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
    println!("# imucheck edge-rule measurement: examples/table_rules.rs (see its doc and src/boundary/rules.rs)");
    println!(
        "# runs: 100; seed: 1; tuning: the table's; grid points: {POINTS} per profile, drawn with Xoshiro256++ seed 7"
    );
    println!(
        "# read: the score at the grid's edge (grid index `reference`); true: the sensor's own (inf: runs diverged)"
    );
    println!("{}", Measured::HEADER);
    let mut rows: Vec<Measured> = Vec::new();
    let mut skipped = 0;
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
                    filter: imucheck::sim::kf_terms::FilterVariant::Basic,
                },
            );
            if r.diverged_runs == 0 { r.score } else { f64::INFINITY }
        };
        let mut emit = |rule: Rule, reference: usize, read: f64, sensor: ErrorSds| {
            let m = Measured {
                rule,
                profile: name.to_string(),
                read,
                reference: Some(reference),
                truth: score(sensor),
                sensor,
            };
            println!("{}", m.line());
            rows.push(m);
        };
        for _ in 0..POINTS {
            let c0 = grid.coords(((u() * grid.len() as f64) as usize).min(grid.len() - 1));
            // Each reference read once; a diverged one leaves its rule out.
            let reference = |c: [usize; 6]| {
                let i = grid.index(&c);
                (i, grid.sds(i), score(grid.sds(i)))
            };
            let mut at_least_noise = c0;
            at_least_noise[2] = 0;
            at_least_noise[3] = 0;
            let (i, base, s0) = reference(at_least_noise);
            if s0.is_finite() {
                for k in FACTORS {
                    emit(
                        Rule::LowAccelNoise,
                        i,
                        s0,
                        ErrorSds {
                            accel_noise: base.accel_noise * k,
                            ..base
                        },
                    );
                }
                for k in FACTORS {
                    emit(
                        Rule::LowGyroNoise,
                        i,
                        s0,
                        ErrorSds {
                            gyro_noise: base.gyro_noise * k,
                            ..base
                        },
                    );
                }
                for n in [4.0f64, 64.0] {
                    let q = ErrorSds {
                        accel_quant: base.accel_quant / n.sqrt(),
                        gyro_quant: base.gyro_quant / n.sqrt(),
                        ..base
                    };
                    emit(Rule::FinerQuant, i, s0, q);
                }
            } else {
                skipped += 1;
            }
            let (i, tactical, st) = reference([0, 0, c0[2], c0[3], c0[4], c0[5]]);
            if st.is_finite() {
                for k in [0.5, 0.25, 0.125] {
                    let mut s = tactical;
                    s.accel_ho.scale_factor *= k;
                    s.accel_ho.cross_axis *= k;
                    s.gyro_ho.scale_factor *= k;
                    s.gyro_ho.cross_axis *= k;
                    s.gyro_ho.g_sensitivity *= k;
                    emit(Rule::BelowTactical, i, st, s);
                }
            } else {
                skipped += 1;
            }
            for (rule, axis) in [(Rule::LowAccelBias, 4usize), (Rule::LowGyroBias, 5)] {
                let mut cb = c0;
                cb[axis] = 0;
                let (i, at_least, sb) = reference(cb);
                if !sb.is_finite() {
                    skipped += 1;
                    continue;
                }
                for k in FACTORS {
                    let mut s = at_least;
                    if axis == 4 {
                        s.accel_bias *= k;
                    } else {
                        s.gyro_bias *= k;
                    }
                    emit(rule, i, sb, s);
                }
            }
            let (i, drawn, sd) = reference(c0);
            if !sd.is_finite() {
                skipped += 1;
                continue;
            }
            for _ in 0..3 {
                // One axis of each sensor keeps the largest, the other two
                // are cut (a sixth of them to zero).
                let mut s = drawn;
                for v in [&mut s.accel_bias, &mut s.gyro_bias] {
                    let keep = ((u() * 3.0) as usize).min(2);
                    for a in (0..3).filter(|&a| a != keep) {
                        v[a] *= if u() < 1.0 / 6.0 {
                            0.0
                        } else {
                            (0.1f64.ln() * u()).exp()
                        };
                    }
                }
                emit(Rule::PerAxisBias, i, sd, s);
            }
        }
    }
    println!("# references whose runs diverged (their rule left out at that point): {skipped}");
    for rule in &Rule::ALL[..7] {
        let (lo, hi, n, diverged) = measured_range(&rows, *rule, None);
        let Spread { lo: slo, hi: shi } = Spread::from_measured(lo, hi);
        println!(
            "# {}: {n} rows, true / read {lo:.4} to {hi:.4}, {diverged} diverged; widened 1 % and rounded outward: {slo:.2} to {shi:.2}",
            rule.name()
        );
    }
}
