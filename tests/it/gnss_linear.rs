//! The Monte Carlo engine's precomputed GNSS solution against the full
//! iterated least squares, on the same random draws.

use imucheck::mc::gnss_source::{GnssGeometry, GnssSource, LinearizedGnss, SimulatedGnss};
use imucheck::motion::truth::Truth;
use imucheck::sim::gnss::{GnssConfig, RangeRateLos};
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

#[test]
fn linearized_fix_equals_iterated_least_squares() {
    for profile in [
        imucheck::motion::builtin::car(),
        imucheck::motion::builtin::quadcopter(),
    ] {
        let truth = Truth::from_profile(&profile.render());
        let cfg = GnssConfig {
            sis_err_sd: 0.0,
            zenith_iono_err_sd: 0.0,
            zenith_trop_err_sd: 0.0,
            range_rate_los: RangeRateLos::Rotated,
            ..GnssConfig::groves_demo()
        };
        let geometry = GnssGeometry::new(&truth, &cfg).unwrap();
        let mut sim = SimulatedGnss::new(cfg);
        let mut lin = LinearizedGnss::new(&geometry);
        let mut r1 = Xoshiro256PlusPlus::seed_from_u64(11);
        let mut r2 = r1.clone();
        // The full chain draws 3 range biases per satellite first (SD 0 here).
        for _ in 0..3 * cfg.no_sat {
            let _: f64 = StandardNormal.sample(&mut r2);
        }
        let mut a = sim.initial_fix(&truth, &mut r1).unwrap();
        let mut b = lin.initial_fix(&truth, &mut r2).unwrap();
        let (mut dr, mut dv, mut noise_r) = (0.0f64, 0.0f64, 0.0f64);
        let mut time_last = 0.0;
        for k in 0..truth.len() {
            let t = truth.epochs[k].t;
            if k > 0 {
                if t - time_last < cfg.epoch_interval {
                    continue;
                }
                time_last = t;
                a = sim.fix(&truth, k, &a, &mut r1).unwrap();
                b = lin.fix(&truth, k, &b, &mut r2).unwrap();
            }
            dr = dr.max((a.r_ea_e - b.r_ea_e).norm());
            dv = dv.max((a.v_ea_e - b.v_ea_e).norm());
            noise_r = noise_r.max((a.r_ea_e - truth.epochs[k].nav.r_eb_e).norm());
        }
        assert_eq!(geometry.len(), (profile.duration() / 0.5) as usize + 1);
        // Fixes err by metres (noise_r); the two solutions agree to
        // second order in the errors: |dr|^2 / range ~ 1e-7 m.
        assert!(
            noise_r > 1.0,
            "{}: noise did not reach the fixes ({noise_r})",
            profile.name
        );
        assert!(dr < 1e-5, "{}: position differs by {dr:e} m", profile.name);
        assert!(dv < 1e-5, "{}: velocity differs by {dv:e} m/s", profile.name);
        eprintln!("{}: linearized vs iterated LS: {dr:.2e} m, {dv:.2e} m/s", profile.name);
    }
}
