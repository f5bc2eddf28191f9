//! Micro-timing of one filter epoch (development aid).
use imucheck::kf::{ImuBias, initialize_p_matrix, lc_kf_epoch};
use imucheck::nav::NavState;
use nalgebra::{Matrix3, Vector3};
use std::time::Instant;

fn main() {
    let kf = imucheck::scenario::demo3_kf_config();
    let nav = NavState {
        r_eb_e: Vector3::new(4_022_036.9, -120.0, 4_933_552.4),
        v_eb_e: Vector3::new(1.0, 20.0, -0.3),
        c_b_e: imucheck::frames::c_e_n(0.89, 0.0).transpose() * Matrix3::identity(),
    };
    let fix = imucheck::gnss::GnssFix {
        r_ea_e: nav.r_eb_e + Vector3::new(1.0, 2.0, -1.0),
        v_ea_e: nav.v_eb_e,
        clock: [0.0; 2],
    };
    let mut p = initialize_p_matrix(&kf);
    let mut bias = ImuBias::default();
    for _ in 0..20 {
        let mut n = nav;
        lc_kf_epoch(
            &fix,
            0.5,
            &mut n,
            &mut bias,
            &mut p,
            &Vector3::new(0.1, 0.2, -9.8),
            0.89,
            &kf,
        )
        .unwrap();
    }
    let reps = 200_000;
    let t = Instant::now();
    let mut acc = 0.0;
    for _ in 0..reps {
        let (mut n, mut b, mut pp) = (nav, bias, p);
        lc_kf_epoch(
            &fix,
            0.5,
            &mut n,
            &mut b,
            &mut pp,
            &Vector3::new(0.1, 0.2, -9.8),
            0.89,
            &kf,
        )
        .unwrap();
        acc += pp[(3, 3)];
    }
    println!(
        "kf epoch: {:.0} ns ({acc})",
        t.elapsed().as_nanos() as f64 / reps as f64
    );
}
