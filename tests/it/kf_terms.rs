//! The system-matrix blocks the higher-order error states add
//! (docs/method.md §1 "Richer filters"), against a finite-difference
//! linearisation of the navigation equations: perturb one element of M_a,
//! M_g or G_g, fly one filter interval (0.5 s, 50 IMU steps) of the
//! quadcopter along its true specific force and angular rate, and compare
//! the velocity and attitude differences per unit perturbation with the
//! blocks summed over the interval's steps; and show why they are summed,
//! not taken from one sample.

use imucheck::motion::truth::Truth;
use imucheck::sim::kf_terms::{FilterVariant, HigherOrderBlocks};
use imucheck::sim::nav::{NavState, nav_equations_ecef};
use nalgebra::{Matrix3, Vector3};

/// The quadcopter's truth and a filter interval in a banked turn.
fn interval() -> (Truth, usize, usize) {
    let truth = Truth::from_profile(&imucheck::motion::builtin::quadcopter().render());
    // 16.0-16.5 s: rolling into the first 90 deg turn (its turn rate ramps
    // up over 15.25-16.05 s), where f, omega and C_b_e all change.
    (truth, 1600, 1650)
}

/// An IMU error: (df, domega) of (f, omega).
type ImuError<'a> = &'a dyn Fn(&Vector3<f64>, &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>);

/// Fly steps k0+1..=k1 from the truth state at k0, the IMU outputs changed
/// by `err(f, omega) -> (df, domega)`.
fn fly(truth: &Truth, k0: usize, k1: usize, err: ImuError) -> NavState {
    let mut nav = truth.epochs[k0].nav;
    for k in k0 + 1..=k1 {
        let (f, w) = (truth.f_ib_b[k], truth.omega_ib_b[k]);
        let (df, dw) = err(&f, &w);
        nav = nav_equations_ecef(truth.tau_i[k], &nav, &(f + df), &(w + dw));
    }
    nav
}

fn blocks(truth: &Truth, k0: usize, k1: usize) -> HigherOrderBlocks {
    let mut b = HigherOrderBlocks::default();
    for k in k0 + 1..=k1 {
        // The step's mean attitude: C_b_e at its start and end.
        let c = 0.5 * (truth.epochs[k - 1].nav.c_b_e + truth.epochs[k].nav.c_b_e);
        b.add(truth.tau_i[k], &c, &truth.f_ib_b[k], &truth.omega_ib_b[k]);
    }
    b
}

/// psi with c_est = (I + [psi x]) c_true, for angles far below round-off
/// of an arc cosine: the skew part of c_est c_true'.
fn small_angle(c_est: &Matrix3<f64>, c_true: &Matrix3<f64>) -> Vector3<f64> {
    let d = c_est * c_true.transpose();
    0.5 * Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)])
}

fn unit(i: usize, j: usize) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    m[(i, j)] = 1.0;
    m
}

#[test]
fn the_higher_order_blocks_match_a_finite_difference_linearisation() {
    let (truth, k0, k1) = interval();
    let b = blocks(&truth, k0, k1);
    let nominal = fly(&truth, k0, k1, &|_, _| (Vector3::zeros(), Vector3::zeros()));
    // Small enough to stay linear, large enough above round-off.
    let eps = 1e-6;
    let mut worst: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            let e = unit(i, j) * eps;
            // dM_a: the specific force errs by dM_a f.
            let n = fly(&truth, k0, k1, &|f, _| (e * f, Vector3::zeros()));
            let dv = (n.v_eb_e - nominal.v_eb_e) / eps;
            let want = b.vel_m_a.column(3 * i + j);
            let rel = (dv - want).norm() / want.norm().max(1e-12);
            assert!(
                rel < 2e-4,
                "M_a({i},{j}): finite difference {dv:?}, block {want:?} ({rel:.2e})"
            );
            worst = worst.max(rel);
            // dM_g: the angular rate errs by dM_g omega.
            let n = fly(&truth, k0, k1, &|_, w| (Vector3::zeros(), e * w));
            let psi = small_angle(&n.c_b_e, &nominal.c_b_e) / eps;
            let want = b.att_m_g.column(3 * i + j);
            let rel = (psi - want).norm() / want.norm().max(1e-12);
            assert!(
                rel < 2e-4,
                "M_g({i},{j}): finite difference {psi:?}, block {:?} ({rel:.2e}) w {:?}",
                want.clone_owned(),
                truth.omega_ib_b[k1]
            );
            worst = worst.max(rel);
            // dG_g: the angular rate errs by dG_g f.
            let n = fly(&truth, k0, k1, &|f, _| (Vector3::zeros(), e * f));
            let psi = small_angle(&n.c_b_e, &nominal.c_b_e) / eps;
            let want = b.att_g_g.column(3 * i + j);
            let rel = (psi - want).norm() / want.norm().max(1e-12);
            assert!(
                rel < 2e-4,
                "G_g({i},{j}): finite difference {psi:?}, block {want:?} ({rel:.2e})"
            );
            worst = worst.max(rel);
        }
    }
    eprintln!("worst relative difference: {worst:.2e}");
}

#[test]
fn a_variant_sums_the_columns_its_states_use_and_only_those() {
    // HigherOrderBlocks::add_for(variant) is `add` (checked against the
    // finite-difference linearisation above) on the columns of the
    // variant's states, and leaves the others zero.
    let truth = Truth::from_profile(&imucheck::motion::builtin::quadcopter().render());
    let mut all = HigherOrderBlocks::default();
    let mut parts: Vec<(FilterVariant, HigherOrderBlocks)> =
        [FilterVariant::Sf, FilterVariant::Sfc, FilterVariant::Full]
            .map(|v| (v, HigherOrderBlocks::default()))
            .to_vec();
    for k in 1..200 {
        let c = truth.epochs[k].nav.c_b_e;
        all.add(truth.tau_i[k], &c, &truth.f_ib_b[k], &truth.omega_ib_b[k]);
        for (v, b) in &mut parts {
            b.add_for(*v, truth.tau_i[k], &c, &truth.f_ib_b[k], &truth.omega_ib_b[k]);
        }
    }
    for (v, b) in &parts {
        for col in 0..9 {
            let used = v.m_elements().iter().any(|&(i, j)| 3 * i + j == col);
            for (mine, full) in [(&b.vel_m_a, &all.vel_m_a), (&b.att_m_g, &all.att_m_g)] {
                let want = if used {
                    full.column(col).into_owned()
                } else {
                    nalgebra::Vector3::zeros()
                };
                assert_eq!(mine.column(col), want.column(0), "{v:?} column {col}");
            }
            let want = if v.estimates_g_dependence() {
                all.att_g_g.column(col).into_owned()
            } else {
                nalgebra::Vector3::zeros()
            };
            assert_eq!(b.att_g_g.column(col), want.column(0), "{v:?} g column {col}");
        }
    }
}

#[test]
fn one_sample_times_the_interval_is_not_the_block() {
    // The issue's caution, on the quadcopter: the blocks from the sample at
    // the update times tau_s differ from the summed ones by a large part
    // where the specific force and attitude change within the interval.
    let (truth, k0, k1) = interval();
    let summed = blocks(&truth, k0, k1);
    let tau_s = truth.epochs[k1].t - truth.epochs[k0].t;
    let mut one = HigherOrderBlocks::default();
    one.add(
        tau_s,
        &truth.epochs[k1].nav.c_b_e,
        &truth.f_ib_b[k1],
        &truth.omega_ib_b[k1],
    );
    let rel = (one.att_m_g - summed.att_m_g).norm() / summed.att_m_g.norm();
    eprintln!("one sample against the sum: {rel:.3}");
    assert!(rel > 0.05, "{rel}");
}

#[test]
fn the_variants_name_their_extra_states() {
    for v in FilterVariant::ALL {
        assert_eq!(v.extra_state_names().len(), v.n_states() - 15, "{v:?}");
    }
    assert_eq!(FilterVariant::Full.extra_state_names()[18], "gg_xx");
    assert_eq!(FilterVariant::Sf.extra_state_names()[3], "sg_x");
}

#[test]
fn the_variants_count_their_states() {
    // 15 + 2 x 3 scale factors; + 2 x 9 matrix elements; + 9 of G_g.
    for v in FilterVariant::ALL {
        let extra = 2 * v.m_elements().len() + if v.estimates_g_dependence() { 9 } else { 0 };
        assert_eq!(v.n_states(), 15 + extra, "{v:?}");
        assert_eq!(FilterVariant::parse(v.name()), Some(v));
    }
    assert_eq!(FilterVariant::Sfc.n_states() - FilterVariant::Basic.n_states() + 9, 27);
}

pub(crate) mod epoch {
    use imucheck::sim::gnss::GnssFix;
    use imucheck::sim::kf::{EpochInput, ImuBias, KfConfig, KfState, initialize_p_matrix, lc_kf_epoch};
    use imucheck::sim::kf_ext::{ExtState, HigherOrderConfig, HigherOrderEstimates, initialize_p_ext, lc_kf_epoch_ext};
    use imucheck::sim::kf_terms::{FilterVariant, HigherOrderBlocks};
    use imucheck::sim::nav::NavState;
    use nalgebra::{SMatrix, Vector3};

    /// The epoch tests' filter tuning (shared with tests/it/ext_lanes.rs).
    pub(crate) fn config() -> KfConfig {
        KfConfig {
            init_att_unc: 0.02,
            init_vel_unc: 0.2,
            init_pos_unc: 5.0,
            init_b_a_unc: Vector3::new(0.01, 0.02, 0.03),
            init_b_g_unc: Vector3::repeat(1e-4),
            gyro_noise_psd: 1e-10,
            accel_noise_psd: 1e-6,
            accel_bias_psd: Vector3::new(1e-7, 2e-7, 3e-7),
            gyro_bias_psd: Vector3::repeat(2e-12),
            pos_meas_sd: 2.5,
            vel_meas_sd: 0.1,
        }
    }

    fn start() -> (NavState, GnssFix, Vector3<f64>) {
        let c = imucheck::sim::frames::c_e_n(0.88, -0.06).transpose();
        let nav = NavState {
            r_eb_e: Vector3::new(3_980_000.0, -250_000.0, 4_970_000.0),
            v_eb_e: Vector3::new(1.0, 20.0, -0.3),
            c_b_e: c,
        };
        let fix = GnssFix {
            r_ea_e: nav.r_eb_e + Vector3::new(1.0, -2.0, 0.5),
            v_ea_e: nav.v_eb_e + Vector3::new(0.01, 0.02, -0.03),
            clock: [0.0; 2],
        };
        (nav, fix, Vector3::new(0.3, -0.2, -9.8))
    }

    /// Ten epochs of `variant` with its extra states' uncertainty `ho`.
    fn run<const N: usize>(
        variant: FilterVariant,
        ho: &HigherOrderConfig,
    ) -> (NavState, ImuBias, HigherOrderEstimates, SMatrix<f64, N, N>) {
        let (nav, fix, f) = start();
        let mut s = ExtState {
            nav,
            bias: ImuBias::default(),
            est: HigherOrderEstimates::default(),
            p: initialize_p_ext::<N>(variant, &config(), ho),
        };
        let mut blocks = HigherOrderBlocks::default();
        for _ in 0..50 {
            blocks.add(0.01, &nav.c_b_e, &f, &Vector3::new(0.01, 0.02, 0.2));
        }
        let input = EpochInput {
            gnss: &fix,
            tau_s: 0.5,
            meas_f_ib_b: &f,
            est_l_b_old: 0.88,
        };
        for _ in 0..10 {
            lc_kf_epoch_ext(variant, &mut s, &input, &blocks, &config(), ho).unwrap();
        }
        (s.nav, s.bias, s.est, s.p)
    }

    const NONE: HigherOrderConfig = HigherOrderConfig {
        init_m_a_unc: 0.0,
        init_m_g_unc: 0.0,
        init_g_g_unc: 0.0,
        m_a_psd: 0.0,
        m_g_psd: 0.0,
        g_g_psd: 0.0,
    };

    #[test]
    fn the_basic_kernel_is_the_reference_epoch_and_so_is_every_variant_without_extra_uncertainty() {
        // The 15-state lockstep kernel (`lc_kf_epoch`, one lane), ten
        // epochs, against the reference epoch (`lc_kf_epoch_ext`, the
        // equations as written) with the basic filter's 15 states, and with
        // each richer filter's whose extra states carry no uncertainty.
        let (nav, fix, f) = start();
        let mut s = KfState {
            nav,
            bias: ImuBias::default(),
            p: initialize_p_matrix(&config()),
        };
        let input = EpochInput {
            gnss: &fix,
            tau_s: 0.5,
            meas_f_ib_b: &f,
            est_l_b_old: 0.88,
        };
        for _ in 0..10 {
            lc_kf_epoch(&mut s, &input, &config()).unwrap();
        }
        let KfState { nav, bias, p } = s;
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1e-12), "{what}: {a} vs {b}");
        };
        fn check<const N: usize>(
            got: &(NavState, ImuBias, HigherOrderEstimates, SMatrix<f64, N, N>),
            want: (&NavState, &ImuBias, &SMatrix<f64, 15, 15>),
            close: &dyn Fn(f64, f64, &str),
        ) {
            for i in 0..3 {
                close(got.0.r_eb_e[i], want.0.r_eb_e[i], "r");
                close(got.0.v_eb_e[i], want.0.v_eb_e[i], "v");
                close(got.1.b_a[i], want.1.b_a[i], "b_a");
                close(got.1.b_g[i], want.1.b_g[i], "b_g");
            }
            assert!((got.0.c_b_e - want.0.c_b_e).amax() < 1e-12);
            for i in 0..15 {
                for j in 0..15 {
                    let (a, b) = (got.3[(i, j)], want.2[(i, j)]);
                    let scale = (want.2[(i, i)] * want.2[(j, j)]).sqrt();
                    assert!((a - b).abs() <= 1e-9 * scale, "P({i},{j}): {a} vs {b}");
                }
            }
            assert_eq!(got.2, HigherOrderEstimates::default());
        }
        check(&run::<15>(FilterVariant::Basic, &NONE), (&nav, &bias, &p), &close);
        check(&run::<21>(FilterVariant::Sf, &NONE), (&nav, &bias, &p), &close);
        check(&run::<33>(FilterVariant::Sfc, &NONE), (&nav, &bias, &p), &close);
        check(&run::<42>(FilterVariant::Full, &NONE), (&nav, &bias, &p), &close);
    }

    #[test]
    fn with_extra_uncertainty_the_covariance_stays_one_and_the_estimates_move() {
        let ho = HigherOrderConfig {
            init_m_a_unc: 1e-3,
            init_m_g_unc: 1e-3,
            init_g_g_unc: 1e-5,
            m_a_psd: 1e-12,
            m_g_psd: 1e-12,
            g_g_psd: 1e-16,
        };
        let (_, _, est, p) = run::<42>(FilterVariant::Full, &ho);
        assert!(p.cholesky().is_some());
        assert!((p - p.transpose()).amax() == 0.0);
        // The estimates leave zero, and no extra variance grows past its
        // initial value plus its random walk (an update only shrinks it).
        assert!(
            est.m_a.amax() > 0.0 && est.m_g.amax() > 0.0 && est.g_g.amax() > 0.0,
            "{est:?}"
        );
        for (k, (p0, q)) in [(15, (1e-6, 1e-12)), (24, (1e-6, 1e-12)), (33, (1e-10, 1e-16))] {
            assert!(
                p[(k, k)] <= p0 + 10.0 * 0.5 * q * 1.000_001,
                "P({k},{k}) = {}",
                p[(k, k)]
            );
        }
    }
}

mod driver {
    use imucheck::mc::gnss_source::LinearizedGnss;
    use imucheck::mc::montecarlo::{PreparedProfile, noise_key, run_rng};
    use imucheck::mc::noise::NormalLanes;
    use imucheck::mc::point::{BiasPsdTuning, ErrorSds, ErrorVariates, Level, tune};
    use imucheck::mc::run::{Group, KfEpoch, LaneRuns, Observer, RunOutcome, run_lc_lanes};
    use imucheck::mc::variant::{VariantRun, run_lc_variant};
    use imucheck::sim::earth::{DEG_TO_RAD, G_0};
    use imucheck::sim::kf_ext::HigherOrderConfig;
    use imucheck::sim::kf_terms::FilterVariant;
    use imucheck::sim::nav::NavState;

    #[derive(Default)]
    struct Last {
        nav: Option<NavState>,
        p_diag: [f64; 15],
        epochs: usize,
    }
    impl Observer for Last {
        const WANTS_IMU_EPOCHS: bool = false;
        fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
            self.nav = Some(*e.nav);
            self.p_diag = *e.p_diag;
            self.epochs += 1;
        }
    }

    fn sds(level: Level, gyro_bias_dph: f64) -> ErrorSds {
        ErrorSds::from_levels(
            1e-3 * G_0,
            gyro_bias_dph * DEG_TO_RAD / 3600.0,
            100e-6 * G_0,
            0.01 * DEG_TO_RAD / 60.0,
            level,
            level,
        )
    }

    #[test]
    fn a_variant_run_with_no_extra_uncertainty_is_the_basic_run() {
        // The car, a tactical IMU with a 100 deg/h gyro bias and medium
        // higher-order errors (drawn as run 3 of seed 1 draws them): the
        // variant driver with the sf filter tuned out against the basic
        // engine's run, epoch count and final state.
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let sds = sds(Level::Medium, 100.0);
        let kf = tune(&sds, &prep.stats, &BiasPsdTuning::default());
        let (seed, run) = (1, 3u64);
        let draw = || {
            let mut rng = run_rng(seed, run);
            let (imu, init) = ErrorVariates::draw(&mut rng).scale(&sds);
            (rng, imu, init)
        };
        let (mut rng, imu, init) = draw();
        let mut basic = Last::default();
        let lanes = LaneRuns {
            imu: &[imu],
            init: &[init],
            kf: &[kf],
            epoch_interval: prep.gnss.epoch_interval,
        };
        let group = Group {
            gnss: &mut [LinearizedGnss::new(&prep.geometry)],
            noise: &mut NormalLanes::new([noise_key(seed, run)]),
            rngs: &mut [&mut rng],
        };
        let [outcome] = run_lc_lanes(&prep.truth, &lanes, group, &mut [&mut basic]);
        assert_eq!(outcome, RunOutcome::Completed);
        let (mut rng, imu, init) = draw();
        let none = HigherOrderConfig {
            init_m_a_unc: 0.0,
            init_m_g_unc: 0.0,
            init_g_g_unc: 0.0,
            m_a_psd: 0.0,
            m_g_psd: 0.0,
            g_g_psd: 0.0,
        };
        let cfg = VariantRun {
            variant: FilterVariant::Sf,
            imu: &imu,
            init: &init,
            kf: &kf,
            ho: &none,
            epoch_interval: prep.gnss.epoch_interval,
        };
        let (mut last, mut epochs, mut p_diag) = (None, 0usize, [0.0; 15]);
        let outcome = run_lc_variant::<21, _, _>(
            &prep.truth,
            &cfg,
            &mut LinearizedGnss::new(&prep.geometry),
            &mut NormalLanes::new([noise_key(seed, run)]),
            &mut rng,
            &mut |e| {
                last = Some(e.nav);
                epochs += 1;
                p_diag = std::array::from_fn(|i| e.p(i, i));
            },
        );
        assert_eq!(outcome, RunOutcome::Completed);
        assert_eq!(epochs, basic.epochs);
        let (a, b) = (last.unwrap(), basic.nav.unwrap());
        let dr = (a.r_eb_e - b.r_eb_e).norm();
        let dv = (a.v_eb_e - b.v_eb_e).norm();
        assert!(dr < 1e-6 && dv < 1e-8, "position {dr} m, velocity {dv} m/s apart");
        for (i, (a, b)) in p_diag.iter().zip(&basic.p_diag).enumerate() {
            assert!((a / b - 1.0).abs() < 1e-6, "P({i},{i}): {a} vs {b}");
        }
    }

    /// The RMSE over `runs` runs of the six scale-factor estimates (accel
    /// x, y, z, gyro x, y, z) at t = 0 and at the end, with `variant` tuned
    /// as the Monte Carlo tunes it for the high level's SDs
    /// (`mc::variant::variant_tuning`: P0 twice the SD, a random walk of
    /// SD^2 / 1000 s).
    fn scale_factor_rmse<const N: usize>(variant: FilterVariant, runs: u64) -> ([f64; 6], [f64; 6]) {
        let prep = PreparedProfile::new("quadcopter", &imucheck::motion::builtin::quadcopter().render()).unwrap();
        let sds = sds(Level::High, 10.0);
        let (kf, ho) = imucheck::mc::variant::variant_tuning(&sds, &prep.stats, &BiasPsdTuning::default(), variant);
        let (mut first, mut last) = ([0.0f64; 6], [0.0f64; 6]);
        for run in 0..runs {
            let mut rng = run_rng(1, run);
            let (imu, init) = ErrorVariates::draw(&mut rng).scale(&sds);
            let cfg = VariantRun {
                variant,
                imu: &imu,
                init: &init,
                kf: &kf,
                ho: &ho,
                epoch_interval: prep.gnss.epoch_interval,
            };
            let mut sq = Vec::new();
            let outcome = run_lc_variant::<N, _, _>(
                &prep.truth,
                &cfg,
                &mut LinearizedGnss::new(&prep.geometry),
                &mut NormalLanes::new([noise_key(1, run)]),
                &mut rng,
                &mut |x| {
                    sq.push(std::array::from_fn::<f64, 6, _>(|k| {
                        let i = k % 3;
                        let (est, truth) = if k < 3 {
                            (&x.est.m_a, &imu.m_a)
                        } else {
                            (&x.est.m_g, &imu.m_g)
                        };
                        (est[(i, i)] - truth[(i, i)]).powi(2)
                    }))
                },
            );
            assert_eq!(outcome, RunOutcome::Completed, "{variant:?} run {run}");
            for k in 0..6 {
                first[k] += sq[0][k];
                last[k] += sq[sq.len() - 1][k];
            }
        }
        let rms = |v: [f64; 6]| v.map(|s| (s / runs as f64).sqrt());
        (rms(first), rms(last))
    }

    #[test]
    fn the_scale_factor_estimates_converge_toward_the_drawn_truth_on_the_quadcopter() {
        // High higher-order errors, 12 runs: every gyro scale factor and
        // the accelerometer's x and z converge (RMSE below half the drawn
        // spread by the end); the accelerometer's y does not, as the
        // flight gives no lasting f_y to see it by. With sf (cross-coupling
        // left out) the y estimate absorbs the unestimated cross-coupling
        // and drifts off (measured 1.9e-2 -> 4.1e-2); with sfc it stays.
        for (variant, (start, end)) in [
            (FilterVariant::Sf, scale_factor_rmse::<21>(FilterVariant::Sf, 12)),
            (FilterVariant::Sfc, scale_factor_rmse::<33>(FilterVariant::Sfc, 12)),
        ] {
            eprintln!(
                "{variant:?}: scale-factor RMSE accel x y z, gyro x y z: {:?} -> {:?}",
                start.map(|x| format!("{x:.2e}")),
                end.map(|x| format!("{x:.2e}"))
            );
            for k in [0, 2, 3, 4, 5] {
                assert!(
                    end[k] < 0.5 * start[k],
                    "{variant:?} state {k}: {} -> {}",
                    start[k],
                    end[k]
                );
            }
            if variant == FilterVariant::Sfc {
                assert!(end[1] < 1.2 * start[1], "sfc accel y: {} -> {}", start[1], end[1]);
            }
        }
    }

    use imucheck::mc::montecarlo::{PointSpec, run_point};

    #[test]
    fn with_every_higher_order_error_zero_each_variant_scores_as_the_basic_filter() {
        // Nothing for the extra states to estimate: their P0 and random
        // walks are zero and every variant's 15 states are the basic
        // filter's (the scores agree far inside the Monte Carlo error).
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let mut sds = sds(Level::Tactical, 100.0);
        sds.accel_ho.scale_factor = 0.0;
        sds.accel_ho.cross_axis = 0.0;
        sds.gyro_ho.scale_factor = 0.0;
        sds.gyro_ho.cross_axis = 0.0;
        sds.gyro_ho.g_sensitivity = 0.0;
        let spec = PointSpec {
            sds,
            tuning: BiasPsdTuning::default(),
            runs: 12,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        };
        let basic = run_point(&prep, &spec);
        for v in [FilterVariant::Sf, FilterVariant::Sfc, FilterVariant::Full] {
            let r = run_point(&prep, &PointSpec { filter: v, ..spec });
            assert_eq!(r.pass, basic.pass, "{v:?}");
            assert!(
                (r.score / basic.score - 1.0).abs() < 1e-6,
                "{v:?}: {} vs {}",
                r.score,
                basic.score
            );
        }
    }

    #[test]
    fn with_medium_scale_factors_only_sf_passes_where_basic_fails() {
        // The car, 1 mg, 10 deg/h, medium scale factors (no cross-coupling,
        // no g-dependence), 100 runs: the basic filter fails (the designer's
        // tuning shares the scale factors into its noise), the 21-state
        // filter passes (examples/variant_probe). Each beyond Z of its
        // score's standard errors (in ln) from the line at 2: a verdict
        // another 100 runs would keep, wrongly asserted with probability
        // 0.05 % each under a normal ln score.
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let mut sds = sds(Level::Medium, 10.0);
        sds.accel_ho.cross_axis = 0.0;
        sds.gyro_ho.cross_axis = 0.0;
        sds.gyro_ho.g_sensitivity = 0.0;
        let spec = PointSpec {
            sds,
            tuning: BiasPsdTuning::default(),
            runs: 100,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        };
        let basic = run_point(&prep, &spec);
        let sf = run_point(
            &prep,
            &PointSpec {
                filter: FilterVariant::Sf,
                ..spec
            },
        );
        const Z: f64 = 3.29;
        let margin = |r: &imucheck::mc::montecarlo::PointResult| {
            (r.score / 2.0).ln().abs() / (r.score_se.expect("completed runs") / r.score)
        };
        assert!(
            !basic.pass && margin(&basic) > Z,
            "basic {} ({:.1} se)",
            basic.score,
            margin(&basic)
        );
        assert!(sf.pass && margin(&sf) > Z, "sf {} ({:.1} se)", sf.score, margin(&sf));
        // Its six scale-factor states are reported beside, named, and
        // consistent here (scored like the basic states, not in the verdict).
        let names: Vec<&str> = sf.extra.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["sa_x", "sa_y", "sa_z", "sg_x", "sg_y", "sg_z"]);
        assert!(
            sf.extra.iter().all(|(_, s)| s.is_finite() && *s <= 2.0),
            "{:?}",
            sf.extra
        );
        assert!(basic.extra.is_empty());
        // The same seed gives the same variant result at any thread count.
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let again = one.install(|| {
            run_point(
                &prep,
                &PointSpec {
                    filter: FilterVariant::Sf,
                    ..spec
                },
            )
        });
        assert_eq!(again.score, sf.score);
    }

    #[test]
    fn sf_passes_large_scale_factors_with_its_states_held_constant() {
        // The IMU outputs are corrected to second order in the estimated
        // M (docs/method.md §1 "Richer filters"): the first order left
        // M^2 f (0.2-0.4 mg at 1.5 %), which only the scale-factor states'
        // random walk absorbed. With the walk switched off the states are
        // constants, as the truth is, and sf must still pass the 1.5 %
        // point (the car, 1 mg, 10 deg/h, scale factors alone, 40 runs)
        // where the basic filter fails.
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let mut sds = sds(Level::Medium, 10.0);
        sds.accel_ho.scale_factor = 0.015;
        sds.gyro_ho.scale_factor = 0.015;
        sds.accel_ho.cross_axis = 0.0;
        sds.gyro_ho.cross_axis = 0.0;
        sds.gyro_ho.g_sensitivity = 0.0;
        let still = BiasPsdTuning {
            extra_walk: false,
            ..BiasPsdTuning::default()
        };
        let spec = PointSpec {
            sds,
            tuning: still,
            runs: 40,
            seed: 1,
            filter: FilterVariant::Sf,
        };
        let sf = run_point(&prep, &spec);
        let basic = run_point(
            &prep,
            &PointSpec {
                filter: FilterVariant::Basic,
                tuning: BiasPsdTuning::default(),
                ..spec
            },
        );
        eprintln!(
            "1.5 % scale factors: basic {:.3}, sf without walk {:.3}",
            basic.score, sf.score
        );
        assert!(!basic.pass, "basic {}", basic.score);
        assert!(sf.pass && sf.diverged_runs == 0, "sf without walk {}", sf.score);
    }

    #[test]
    fn on_the_car_the_vertical_bias_is_scored_as_the_combination_the_filter_knows() {
        // Groves (4.16): the vertical accelerometer reads b_az + (1 + s_az)
        // f_z with f_z ~ -g throughout a car run, so the filter learns
        // b_az - g s_az and neither term alone. Closed form for two states
        // known only through c = b + f s: their P becomes nearly singular
        // along c, so the combination's sigma sqrt(a^T P a), a = (1, f),
        // falls far below either state's own sigma. The weights are those
        // of docs/method.md §1 "What the motion makes observable".
        use imucheck::mc::montecarlo::simulate_run;
        use imucheck::mc::variant::combination_weights;
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let f = prep.stats.f_mean;
        let w = prep.stats.w_mean;
        let rows = combination_weights(FilterVariant::Sf, &f, &w);
        // ba_z: its bias state and sa_z (state 15 + 2) weighted by f_z.
        assert_eq!(rows[2], vec![(11, 1.0), (17, f.z)]);
        // bg_x: its bias state and sg_x (state 15 + 3 + 0) weighted by w_x.
        assert_eq!(rows[3], vec![(12, 1.0), (18, w.x)]);
        assert!((f.z + 9.80).abs() < 0.05, "f_z {}", f.z);
        // The full variant adds the gyro's g-dependence row by row.
        let full = combination_weights(FilterVariant::Full, &f, &w);
        assert_eq!(full[5].len(), 1 + 3 + 3);
        assert_eq!(
            full[5][4..],
            [(15 + 18 + 6, f.x), (15 + 18 + 7, f.y), (15 + 18 + 8, f.z)]
        );

        let spec = PointSpec {
            sds: sds(Level::Tactical, 4096.0),
            tuning: BiasPsdTuning::default(),
            runs: 1,
            seed: 1,
            filter: FilterVariant::Sf,
        };
        let rec = simulate_run(&prep, &spec, 0);
        assert!(rec.diverged.is_none());
        let last = rec.aux_epochs() - 1;
        assert_eq!((last + 1, rec.aux_width), (rec.sigmas.len(), 6 + 6));
        let (sig, aux) = (rec.sigmas.last().unwrap(), rec.aux(last).1);
        // aux: the biases' own sigmas (ba_x.., bg_x..), then the extra states.
        let (combined, alone) = (sig[11], aux[2]);
        // (Measured: a fifth, 1.6e-3 against 8.1e-3 m/s^2.)
        assert!(combined < 0.3 * alone, "ba_z: combination {combined} vs alone {alone}");
        // The horizontal axes see f_x, f_y ~ 0 on average: their
        // combination is (nearly) the bias alone.
        assert!((sig[9] / aux[0] - 1.0).abs() < 0.05, "ba_x {} vs {}", sig[9], aux[0]);
        // The combination's error is the bias error plus f_z times the
        // scale-factor error, both recorded.
        let (e, a) = (rec.errors.last().unwrap(), rec.aux(last).0);
        assert!((e[11] - (a[2] + f.z * a[6 + 2])).abs() < 1e-12 * (1.0 + e[11].abs()));
    }

    #[test]
    fn the_verdict_names_its_criterion_and_gives_the_per_state_score_beside() {
        // Tactical higher-order errors, 1 mg, 4096 deg/h on the car: the
        // 21-state filter's bias states pass one by one (its ba_z sigma is
        // swollen by the scale factor it cannot separate) while the
        // combination it really knows is overconfident: the verdict is the
        // combination's (docs/method.md §1; as the
        // independent implementation found).
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let spec = PointSpec {
            sds: sds(Level::Tactical, 4096.0),
            tuning: BiasPsdTuning::default(),
            runs: 40,
            seed: 1,
            filter: FilterVariant::Sf,
        };
        let r = run_point(&prep, &spec);
        let p = r.per_state.expect("a richer filter reports the per-state score");
        assert!(!r.pass && r.worst.name == "ba_z", "{} on {}", r.score, r.worst.name);
        assert!(p.score <= 2.0, "per state {} on {}", p.score, p.name);
        let basic = run_point(
            &prep,
            &PointSpec {
                filter: FilterVariant::Basic,
                ..spec
            },
        );
        assert!(basic.per_state.is_none());
    }

    #[test]
    fn simulate_takes_the_filter_and_refuses_one_that_is_not() {
        let base = [
            "simulate",
            "--runs",
            "12",
            "--accel-bias",
            "1 mg",
            "--gyro-bias",
            "10 deg/h",
            "--accel-noise",
            "100 ug/rtHz",
            "--gyro-noise",
            "0.01 deg/rth",
            "--accel-ho",
            "medium",
            "--gyro-ho",
            "medium",
            "--format",
            "json",
        ];
        let run = |extra: &[&str]| crate::imucheck().args(base.iter().chain(extra)).output().unwrap();
        let out = run(&["--filter", "sfc"]);
        assert!(
            out.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(json["filter_variant"], "sfc");
        let extra = json["extra_states"].as_array().unwrap();
        assert_eq!(extra.len(), 18, "{extra:?}");
        assert_eq!(
            (extra[1]["name"].as_str(), extra[17]["name"].as_str()),
            (Some("ma_xy"), Some("mg_zz"))
        );
        // The same point through the library.
        let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
        let spec = PointSpec {
            sds: sds(Level::Medium, 10.0),
            tuning: BiasPsdTuning::default(),
            runs: 12,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        };
        let r = run_point(
            &prep,
            &PointSpec {
                filter: FilterVariant::Sfc,
                ..spec
            },
        );
        // (The command line's SDs are parsed from their units: last-digit
        // differences only.)
        let score = json["surviving_score"].as_f64().unwrap();
        assert!((score / r.score - 1.0).abs() < 1e-9, "{score} vs {}", r.score);
        // Its tuning block is the one its 15 states used: the basic rule
        // on the SDs it leaves unestimated (docs/method.md §1 "Richer
        // filters"), not the basic filter's, whose bias sigma carries the
        // higher-order share (issue finding: 2.17e-5 against 1.20e-7).
        let tuned = run_point(
            &prep,
            &PointSpec {
                sds: imucheck::mc::variant::unestimated(&spec.sds, FilterVariant::Sfc),
                ..spec
            },
        );
        let psd = json["filter"]["accel_bias_psd"][0].as_f64().unwrap();
        assert!(
            (psd / tuned.psds.accel[0] - 1.0).abs() < 1e-9,
            "{psd} vs {:?}",
            tuned.psds
        );
        let basic = run(&[]);
        let basic: serde_json::Value = serde_json::from_slice(&basic.stdout).unwrap();
        assert!(basic["filter"]["accel_bias_psd"][0].as_f64().unwrap() > 10.0 * psd);
        // And each extra state's final error over its truth's SD.
        assert!(
            extra.iter().all(|e| e["final_error_over_truth_sd"]
                .as_f64()
                .is_some_and(|x| x > 0.0 && x.is_finite())),
            "{extra:?}"
        );
        let out = run(&["--filter", "kalman"]);
        assert_eq!(out.status.code(), Some(2));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--filter") && err.contains("allowed: basic, sf, sfc, full"),
            "{err}"
        );
    }
}
