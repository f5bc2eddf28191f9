//! Measures the floor of the designer rule's bias-state sigma (method.md
//! §1 "Tuning"): for each candidate floor (a multiple of the
//! study's least figures, 1 mg and 10 deg/h) and for the study's rule, at
//! random noises and higher-order levels of both profiles, a 5 x 5 block of
//! biases (accelerometer 0.1-21.5 mg, gyro 0.1-848 deg/h, below and inside
//! the study's range) is simulated (100 runs, seed 1), and every pair of
//! the block ordered componentwise (S <= S') where S fails and S' passes
//! is counted: a verdict that punishes a better sensor.
//!
//!     cargo run --release --example tuning_floor [blocks per profile]
use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{ACCEL_BIAS_SIGMA_FLOOR, BiasPsdTuning, ErrorSds, GYRO_BIAS_SIGMA_FLOOR, Level};
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

const G_0: f64 = 9.80665;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;
const ACCEL_MG: [f64; 5] = [0.1, 0.3162, 1.0, 4.642, 21.54];
const GYRO_DEG_H: [f64; 5] = [0.1, 1.0, 10.0, 92.12, 848.5];

fn main() {
    let blocks: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(12);
    let floors = [0.1, 0.3, 1.0, 3.0];
    let mut tunings: Vec<(String, BiasPsdTuning)> = floors
        .iter()
        .map(|&k| {
            (
                format!("designer, floor x{k}"),
                BiasPsdTuning {
                    sigma_floor: [k * ACCEL_BIAS_SIGMA_FLOOR, k * GYRO_BIAS_SIGMA_FLOOR],
                    ..BiasPsdTuning::default()
                },
            )
        })
        .collect();
    tunings.push(("study".into(), BiasPsdTuning::study()));
    // [tuning] -> (ordered pairs, violations, fails below the study's range, points)
    let mut counts = vec![(0usize, 0usize, 0usize, 0usize); tunings.len()];
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(18);
    for name in ["car", "quadcopter"] {
        let prep = PreparedProfile::new(name, &builtin::builtin(name).unwrap().render()).unwrap();
        for _ in 0..blocks {
            let accel_level = Level::ALL[(rng.next_u64() % 5) as usize];
            let gyro_level = Level::ALL[(rng.next_u64() % 5) as usize];
            let accel_noise = (100.0 + 100.0 * (rng.next_u64() % 5) as f64) * 1e-6 * G_0;
            let gyro_noise = [0.01, 0.03663, 0.1342, 0.4914, 1.8][(rng.next_u64() % 5) as usize] * DEG_H * 60.0;
            for (t, (label, tuning)) in tunings.iter().enumerate() {
                let pass: Vec<Vec<bool>> = ACCEL_MG
                    .iter()
                    .map(|&a| {
                        GYRO_DEG_H
                            .iter()
                            .map(|&g| {
                                let sds = ErrorSds::from_levels(
                                    a * 1e-3 * G_0,
                                    g * DEG_H,
                                    accel_noise,
                                    gyro_noise,
                                    accel_level,
                                    gyro_level,
                                );
                                run_point(
                                    &prep,
                                    &PointSpec {
                                        sds,
                                        tuning: *tuning,
                                        runs: 100,
                                        seed: 1,
                                        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
                                    },
                                )
                                .pass
                            })
                            .collect()
                    })
                    .collect();
                let c = &mut counts[t];
                for i in 0..5 {
                    for j in 0..5 {
                        c.3 += 1;
                        if !pass[i][j] && (i < 2 || j < 2) {
                            c.2 += 1;
                        }
                        for i2 in i..5 {
                            for j2 in j..5 {
                                if (i2, j2) == (i, j) {
                                    continue;
                                }
                                c.0 += 1;
                                if !pass[i][j] && pass[i2][j2] {
                                    c.1 += 1;
                                }
                            }
                        }
                    }
                }
                eprintln!(
                    "{name} {} {} noise {:.0} ug {:.3} deg/rth | {label}: {}",
                    accel_level.name(),
                    gyro_level.name(),
                    accel_noise / G_0 * 1e6,
                    gyro_noise / DEG_H / 60.0,
                    pass.iter()
                        .map(|r| r.iter().map(|&p| if p { 'P' } else { 'f' }).collect::<String>())
                        .collect::<Vec<_>>()
                        .join(" ")
                );
            }
        }
    }
    println!(
        "| tuning | points | ordered pairs | better sensor fails, worse passes | fails with a bias below the study's range |"
    );
    println!("|---|---|---|---|---|");
    for ((label, _), c) in tunings.iter().zip(&counts) {
        println!("| {label} | {} | {} | {} | {} |", c.3, c.0, c.1, c.2);
    }
}
