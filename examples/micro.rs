//! Micro-timing of the per-epoch pieces (development aid, not a benchmark).
use imucheck::imu::{ImuErrors, QuantResiduals, draw_imu_noise, imu_model};
use imucheck::nav::nav_equations_ecef;
use imucheck::truth::Truth;
use rand_xoshiro::rand_core::SeedableRng;
use std::time::Instant;

fn main() {
    let truth = Truth::from_profile(&imucheck::motion::car().render());
    let n = truth.len();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(1);
    let reps = 50;
    let t = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        for _ in 1..n {
            let (a, b) = draw_imu_noise(&mut rng);
            acc += a.x + b.z;
        }
    }
    println!(
        "normals: {:.1} ns/epoch",
        t.elapsed().as_nanos() as f64 / (reps * n) as f64
    );
    let imu = ImuErrors {
        accel_noise_root_psd: 1e-3,
        gyro_noise_root_psd: 1e-5,
        accel_quant_level: 0.01,
        gyro_quant_level: 2e-4,
        ..Default::default()
    };
    let t = Instant::now();
    for _ in 0..reps {
        let mut res = QuantResiduals::default();
        for k in 1..n {
            let m = imu_model(
                truth.tau_i[k],
                &truth.f_ib_b[k],
                &truth.omega_ib_b[k],
                &imu,
                &truth.f_ib_b[k - 1],
                &truth.omega_ib_b[k - 1],
                &mut res,
            );
            acc += m.f_ib_b.x;
        }
    }
    println!(
        "imu model: {:.1} ns/epoch",
        t.elapsed().as_nanos() as f64 / (reps * n) as f64
    );
    let t = Instant::now();
    for _ in 0..reps {
        let mut nav = truth.epochs[0].nav;
        for k in 1..n {
            nav = nav_equations_ecef(truth.tau_i[k], &nav, &truth.f_ib_b[k], &truth.omega_ib_b[k]);
        }
        acc += nav.r_eb_e.x;
    }
    println!(
        "nav equations: {:.1} ns/epoch",
        t.elapsed().as_nanos() as f64 / (reps * n) as f64
    );
    let t = Instant::now();
    for _ in 0..reps {
        let mut nav = imucheck::lanes::NavLanes::<4>::from_states(&[truth.epochs[0].nav; 4]);
        for k in 1..n {
            let f = std::array::from_fn(|i| [truth.f_ib_b[k][i]; 4]);
            let w = std::array::from_fn(|i| [truth.omega_ib_b[k][i]; 4]);
            imucheck::lanes::nav_equations_lanes(truth.tau_i[k], &mut nav, &f, &w);
        }
        acc += nav.r[0][0];
    }
    println!(
        "nav equations, 4 lanes: {:.1} ns/epoch/run",
        t.elapsed().as_nanos() as f64 / (4 * reps * n) as f64
    );
    println!("{acc}");
}

#[allow(dead_code)]
fn lanes_timing() {}
