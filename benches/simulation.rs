//! Benchmarks of the simulation core (`cargo bench`). Timing lives here,
//! never in tests.

use imucheck::cli::scenario::demo3_kf_config;
use imucheck::mc::run::{InitErrors, LcConfig, run_ins, run_lc};
use imucheck::motion::truth::Truth;
use imucheck::sim::gnss::GnssConfig;
use imucheck::sim::imu::ImuErrors;
use nalgebra::{Matrix3, Vector3};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

fn main() {
    divan::main();
}

fn tactical() -> ImuErrors {
    let ug = 9.80665e-6;
    let dph = imucheck::sim::earth::DEG_TO_RAD / 3600.0;
    ImuErrors {
        b_a: Vector3::new(900.0, -1300.0, 800.0) * ug,
        b_g: Vector3::new(-9.0, 13.0, -8.0) * dph,
        m_a: Matrix3::new(500., -300., 200., -150., -600., 250., -250., 100., 450.) * 1e-6,
        m_g: Matrix3::new(400., -300., 250., 0., -300., -150., 0., 0., -350.) * 1e-6,
        g_g: Matrix3::new(0.9, -1.1, -0.6, -0.5, 1.9, -1.6, 0.3, 1.1, -1.3) * (dph / 9.80665),
        accel_noise_root_psd: 100.0 * ug,
        gyro_noise_root_psd: 0.01 * imucheck::sim::earth::DEG_TO_RAD / 60.0,
        accel_quant_level: 1e-2,
        gyro_quant_level: 2e-4,
    }
}

/// One loosely-coupled run along the 175 s car profile (17,500 IMU
/// epochs, 350 filter epochs), truth precomputed.
#[divan::bench]
fn lc_run_car(bencher: divan::Bencher) {
    let truth = Truth::from_profile(&imucheck::motion::builtin::car().render());
    let cfg = LcConfig {
        imu: tactical(),
        init: InitErrors {
            delta_eul_nb_n: Vector3::new(-0.05, 0.04, 1.0) * imucheck::sim::earth::DEG_TO_RAD,
            ..Default::default()
        },
        gnss: GnssConfig::groves_demo(),
        kf: demo3_kf_config(),
    };
    let mut seed = 0;
    bencher.bench_local(|| {
        seed += 1;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        run_lc(&truth, &cfg, &mut rng, &mut ())
    });
}

/// Unaided INS along the car profile.
#[divan::bench]
fn ins_run_car(bencher: divan::Bencher) {
    let truth = Truth::from_profile(&imucheck::motion::builtin::car().render());
    let imu = tactical();
    bencher.bench_local(|| {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        run_ins(&truth, &imu, &InitErrors::default(), &mut rng, &mut ())
    });
}

/// Truth preparation: render the car profile and derive its kinematics.
#[divan::bench]
fn truth_car() -> Truth {
    Truth::from_profile(&imucheck::motion::builtin::car().render())
}

fn tactical_point(
    runs: usize,
) -> (
    imucheck::mc::montecarlo::PreparedProfile,
    imucheck::mc::montecarlo::PointSpec,
) {
    use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
    let prep =
        imucheck::mc::montecarlo::PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
    let d2r = imucheck::sim::earth::DEG_TO_RAD;
    let sds = ErrorSds::from_levels(
        1e-3 * 9.80665,
        10.0 * d2r / 3600.0,
        100e-6 * 9.80665,
        0.01 * d2r / 60.0,
        Level::Tactical,
        Level::Tactical,
    );
    (
        prep,
        imucheck::mc::montecarlo::PointSpec {
            sds,
            tuning: BiasPsdTuning::default(),
            runs,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        },
    )
}

/// One Monte Carlo run of the car point (draws, LC run, error recording).
#[divan::bench]
fn mc_run_car(bencher: divan::Bencher) {
    let (prep, spec) = tactical_point(1);
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        imucheck::mc::montecarlo::simulate_run(&prep, &spec, i)
    });
}

/// One Monte Carlo run of the car point with a richer filter (
/// its lockstep driver with one lane, `mc::variant`), beside `mc_run_car`
/// (the basic filter's single run) in the same `cargo bench`: the per-run
/// cost of 21, 33 and 42 states.
#[divan::bench(args = ["sf", "sfc", "full"])]
fn mc_run_car_variant(bencher: divan::Bencher, name: &str) {
    use imucheck::sim::kf_terms::FilterVariant;
    let (prep, spec) = tactical_point(1);
    let v = FilterVariant::parse(name).unwrap();
    let spec = imucheck::mc::montecarlo::PointSpec { filter: v, ..spec };
    let mut i = 0;
    bencher.bench_local(|| {
        i += 1;
        imucheck::mc::montecarlo::simulate_run(&prep, &spec, i)
    });
}

/// A whole 100-run car point, on rayon's default pool (all cores).
#[divan::bench(sample_count = 20)]
fn mc_point_car_100(bencher: divan::Bencher) {
    let (prep, spec) = tactical_point(100);
    bencher.bench_local(|| imucheck::mc::montecarlo::run_point(&prep, &spec));
}

/// One filter epoch (propagation, update, correction) on a state taken
/// from the middle of a car run.
#[divan::bench]
fn kf_epoch(bencher: divan::Bencher) {
    use imucheck::mc::run::{KfEpoch, Observer};
    struct Grab(
        Option<(
            imucheck::sim::nav::NavState,
            imucheck::sim::kf::ImuBias,
            imucheck::sim::kf::Mat15,
            imucheck::sim::gnss::GnssFix,
        )>,
    );
    impl Observer for Grab {
        const WANTS_COVARIANCE: bool = true;
        fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
            if e.k == 10_000 {
                self.0 = Some((*e.nav, *e.bias, *e.p.expect("asked for"), *e.fix));
            }
        }
    }
    let truth = Truth::from_profile(&imucheck::motion::builtin::car().render());
    let cfg = LcConfig {
        imu: tactical(),
        init: InitErrors::default(),
        gnss: GnssConfig::groves_demo(),
        kf: demo3_kf_config(),
    };
    let mut grab = Grab(None);
    run_lc(&truth, &cfg, &mut Xoshiro256PlusPlus::seed_from_u64(1), &mut grab);
    let (nav, bias, p, fix) = grab.0.unwrap();
    let f = Vector3::new(0.1, -0.2, -9.8);
    let input = imucheck::sim::kf::EpochInput {
        gnss: &fix,
        tau_s: 0.5,
        meas_f_ib_b: &f,
        est_l_b_old: 0.88,
    };
    bencher.bench_local(|| {
        let mut s = imucheck::sim::kf::KfState { nav, bias, p };
        imucheck::sim::kf::lc_kf_epoch(&mut s, &input, &cfg.kf).unwrap();
        s.p
    });
}

/// L Monte Carlo runs of the car point in lockstep on one thread (the
/// engine's unit of work: 16 its widest group, 8 and 4 the remainders):
/// the per-run cost is this time / L.
#[divan::bench(consts = [4, 8, 16])]
fn mc_runs_car_lanes<const L: usize>(bencher: divan::Bencher) {
    let (prep, spec) = tactical_point(L);
    let mut g = 0;
    bencher.bench_local(|| {
        g += 1;
        imucheck::mc::montecarlo::simulate_runs::<L>(&prep, &spec, std::array::from_fn(|l| L * g + l))
    });
}

/// L Monte Carlo runs of the car point with a richer filter in lockstep on
/// one thread (`mc::variant::run_lc_variant_lanes`): the per-run
/// cost is this time / L, against `mc_run_car_variant` (one lane) and
/// `mc_runs_car_lanes` (the basic filter) in the same `cargo bench`.
#[divan::bench(consts = [4, 8, 16], args = ["sf", "sfc", "full"])]
fn mc_runs_car_variant_lanes<const L: usize>(bencher: divan::Bencher, name: &str) {
    use imucheck::mc::montecarlo::{PointSpec, simulate_runs_variant};
    use imucheck::sim::kf_terms::FilterVariant;
    let (prep, spec) = tactical_point(L);
    let v = FilterVariant::parse(name).unwrap();
    let spec = PointSpec { filter: v, ..spec };
    let mut g = 0;
    bencher.bench_local(|| {
        g += 1;
        let runs = std::array::from_fn(|l| L * g + l);
        match v {
            FilterVariant::Sf => simulate_runs_variant::<21, L>(&prep, &spec, runs),
            FilterVariant::Sfc => simulate_runs_variant::<33, L>(&prep, &spec, runs),
            _ => simulate_runs_variant::<42, L>(&prep, &spec, runs),
        }
    });
}

/// Eight runs' state in the middle of a car run and a filter epoch's input
/// for them (a fix 1 m and 0.01 m/s off), shared by the epoch benches.
fn epoch_8_lanes() -> (imucheck::sim::lanes::NavLanes<8>, imucheck::sim::kf::KfInput<8>) {
    let c = imucheck::sim::frames::c_e_n(0.88, -0.06).transpose();
    let state = imucheck::sim::nav::NavState {
        r_eb_e: Vector3::new(3_980_000.0, -250_000.0, 4_970_000.0),
        v_eb_e: Vector3::new(1.0, 20.0, -0.3),
        c_b_e: c,
    };
    let input = imucheck::sim::kf::KfInput {
        r_ea_e: std::array::from_fn(|i| [state.r_eb_e[i] + 1.0; 8]),
        v_ea_e: std::array::from_fn(|i| [state.v_eb_e[i] + 0.01; 8]),
        meas_f_ib_b: [[0.1; 8], [-0.2; 8], [-9.8; 8]],
        est_r_es_old: [imucheck::sim::earth::geocentric_radius(0.88); 8],
        check_positive_definite: false,
    };
    (imucheck::sim::lanes::NavLanes::<8>::from_states(&[state; 8]), input)
}

/// One filter epoch of eight runs in lockstep (per run: this / 8), against
/// `kf_epoch` (one run).
#[divan::bench]
fn kf_epoch_8_lanes(bencher: divan::Bencher) {
    use imucheck::sim::kf::{KfLanes, lc_kf_epoch_lanes_dispatch};
    use imucheck::sim::lanes::Simd;
    let cfg = demo3_kf_config();
    let (nav, input) = epoch_8_lanes();
    let kf = KfLanes::new(&[cfg; 8]);
    // The copy the engine runs (the filter's; see Simd::filter).
    let simd = Simd::detect();
    bencher.bench_local(|| {
        let (mut n, mut k) = (nav, kf);
        let r = lc_kf_epoch_lanes_dispatch(simd, 0.5, &mut n, &mut k, &input, &[cfg; 8]);
        assert!(r.iter().all(|x| x.is_ok()));
        k
    });
}

/// One filter epoch of eight runs of a richer filter in lockstep (issue
/// 24: 21, 33 and 42 states; per run: this / 8), against
/// `kf_epoch_8_lanes` (the basic filter's 15) in the same `cargo bench`:
/// how the epoch's cost grows with the state count. The epoch runs again
/// and again on one state (P settles; the work per epoch does not change).
#[divan::bench(args = ["sf", "sfc", "full"])]
fn kf_epoch_ext_8_lanes(bencher: divan::Bencher, name: &str) {
    use imucheck::sim::kf_terms::FilterVariant;
    match FilterVariant::parse(name).unwrap() {
        FilterVariant::Sf => ext_epoch::<21>(bencher, FilterVariant::Sf),
        FilterVariant::Sfc => ext_epoch::<33>(bencher, FilterVariant::Sfc),
        _ => ext_epoch::<42>(bencher, FilterVariant::Full),
    }
}

fn ext_epoch<const N: usize>(bencher: divan::Bencher, variant: imucheck::sim::kf_terms::FilterVariant) {
    use imucheck::sim::ext_lanes::{HigherOrderBlocksLanes, KfExtLanes, lc_kf_epoch_ext_lanes_dispatch};
    use imucheck::sim::kf_ext::HigherOrderConfig;
    use imucheck::sim::lanes::Simd;
    let cfg = demo3_kf_config();
    let ho = HigherOrderConfig {
        init_m_a_unc: 1e-3,
        init_m_g_unc: 1e-3,
        init_g_g_unc: 1e-5,
        m_a_psd: 1e-12,
        m_g_psd: 1e-12,
        g_g_psd: 1e-16,
    };
    let (nav, input) = epoch_8_lanes();
    let c = nav.get(0).c_b_e;
    let mut kf = KfExtLanes::<N, 8>::new(variant, &[cfg; 8], &[ho; 8]);
    let mut blocks = HigherOrderBlocksLanes::<8>::default();
    for r in 0..3 {
        for k in 0..9 {
            let v = [0.5 * c[(r, k / 3)] * (k % 3) as f64; 8];
            (blocks.vel_m_a[r][k], blocks.att_m_g[r][k], blocks.att_g_g[r][k]) = (v, v, v);
        }
    }
    let simd = Simd::detect();
    bencher.bench_local(|| {
        let mut n = nav;
        let r = lc_kf_epoch_ext_lanes_dispatch(simd, 0.5, &mut n, &mut kf, &input, &blocks, &[cfg; 8], &[ho; 8]);
        assert!(r.iter().all(|x| x.is_ok()));
        n
    });
}
