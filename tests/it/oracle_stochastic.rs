//! Statistical check against `oracle/stochastic/`: 30 Octave runs of
//! Groves' shipped demo-3 configuration with every random error on. Our
//! random streams differ, so we compare RMS final errors over runs.
//!
//! Bound: for Gaussian errors, (RMS_ours / RMS_oracle)^2 over 100 and 30
//! runs follows F(100, 30); its 0.05 % and 99.95 % points are about 0.42 and
//! 2.6, so |log ratio| of the RMS beyond [0.63, 1.62] has a two-sided false
//! alarm below 1e-3 per component (below 1 % for all nine together).

use imucheck::cli::scenario::demo3_kf_config;
use imucheck::mc::run::{InitErrors, LcConfig, Observer, RunOutcome, run_lc};
use imucheck::motion::truth::{Truth, TruthEpoch};
use imucheck::sim::frames::{ecef_to_ned, errors_ned};
use imucheck::sim::gnss::GnssConfig;
use imucheck::sim::imu::ImuErrors;
use imucheck::sim::nav::NavState;
use nalgebra::Vector3;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

use crate::oracle::{profile, read_csv};
use crate::oracle_units::tactical_t;

#[derive(Default)]
struct Final([f64; 9]);

impl Observer for Final {
    fn imu_epoch(&mut self, _k: usize, nav: &NavState, truth: &TruthEpoch) {
        let est = ecef_to_ned(&nav.r_eb_e, &nav.v_eb_e, &nav.c_b_e);
        let (dr, dv, da) = errors_ned(&est, &truth.ned);
        for i in 0..3 {
            self.0[i] = dr[i];
            self.0[3 + i] = dv[i];
            self.0[6 + i] = da[i];
        }
    }
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn demo3_monte_carlo_rms_matches_oracle() {
    let profile = profile("Profile_1.csv");
    let truth = Truth::from_profile(&profile);
    let d2r = imucheck::sim::earth::DEG_TO_RAD_GROVES;
    let imu = ImuErrors {
        accel_noise_root_psd: 100.0 * 9.80665e-6,
        gyro_noise_root_psd: 0.01 * d2r / 60.0,
        accel_quant_level: 1e-2,
        gyro_quant_level: 2e-4,
        ..tactical_t()
    };
    let cfg = LcConfig {
        imu,
        init: InitErrors {
            delta_eul_nb_n: Vector3::new(-0.05, 0.04, 1.0) * d2r,
            ..Default::default()
        },
        gnss: GnssConfig::groves_demo(),
        kf: demo3_kf_config(),
    };
    let runs = 100;
    let mut sum_sq = [0.0; 9];
    for seed in 0..runs {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1000 + seed);
        let mut f = Final::default();
        assert_eq!(run_lc(&truth, &cfg, &mut rng, &mut f), RunOutcome::Completed);
        for (s, e) in sum_sq.iter_mut().zip(f.0) {
            *s += e * e;
        }
    }
    let oracle = read_csv("stochastic/mc30_demo3_profile1_rms_1s.csv");
    let last = oracle.rows.last().unwrap();
    assert_eq!(last[0], 60.0);
    for i in 0..9 {
        let ours = (sum_sq[i] / runs as f64).sqrt();
        let ratio = ours / last[1 + i];
        eprintln!(
            "stochastic {}: ours {ours:.4e} oracle {:.4e} ratio {ratio:.3}",
            oracle.header[1 + i],
            last[1 + i]
        );
        assert!(
            (0.63..=1.62).contains(&ratio),
            "{}: RMS {ours:e} vs oracle {:e} (ratio {ratio:.3})",
            oracle.header[1 + i],
            last[1 + i]
        );
    }
}
