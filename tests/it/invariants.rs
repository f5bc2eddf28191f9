//! Checks that need no oracle: closed forms and invariants.

use imucheck::cli::scenario::demo3_kf_config;
use imucheck::mc::run::{InitErrors, KfEpoch, LcConfig, Observer, RunOutcome, check_covariance, run_ins, run_lc};
use imucheck::motion::builtin::{Segment, Vehicle};
use imucheck::motion::truth::{Truth, TruthEpoch};
use imucheck::sim::frames::attitude_error_vector;
use imucheck::sim::imu::ImuErrors;
use imucheck::sim::nav::NavState;
use nalgebra::{Matrix3, Vector3};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

use crate::oracle_units::tactical_t;

/// A stationary, level IMU (body axes = NED, yaw 0) for `secs` seconds.
fn stationary(secs: f64) -> Truth {
    let mut m = imucheck::motion::builtin::car();
    m.speed = 0.0;
    m.heading = 0.0;
    m.segments = vec![Segment::hold(secs)];
    m.vehicle = Vehicle::Car;
    Truth::from_profile(&m.render())
}

/// Records the largest errors of every epoch, in ECEF.
#[derive(Default)]
struct MaxErrors {
    pos: f64,
    orthonormality: f64,
    last: Option<(NavState, TruthEpoch)>,
    covariances_checked: usize,
}

impl Observer for MaxErrors {
    fn imu_epoch(&mut self, _k: usize, nav: &NavState, truth: &TruthEpoch) {
        self.pos = self.pos.max((nav.r_eb_e - truth.nav.r_eb_e).norm());
        let c = nav.c_b_e;
        self.orthonormality = self
            .orthonormality
            .max((c * c.transpose() - Matrix3::identity()).amax());
        self.last = Some((*nav, *truth));
    }
    const WANTS_COVARIANCE: bool = true;
    fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
        check_covariance(e.p.expect("asked for")).unwrap();
        self.covariances_checked += 1;
    }
}

fn ins(truth: &Truth, imu: &ImuErrors) -> MaxErrors {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let mut obs = MaxErrors::default();
    assert_eq!(
        run_ins(truth, imu, &InitErrors::default(), &mut rng, &mut obs),
        RunOutcome::Completed
    );
    obs
}

#[test]
fn error_free_imu_at_rest_stays_put_for_60_s() {
    let truth = stationary(60.0);
    let obs = ins(&truth, &ImuErrors::default());
    assert!(obs.pos < 1e-5, "max position error {:e} m", obs.pos);
}

#[test]
fn attitude_stays_orthonormal_over_18000_steps() {
    // Car motion padded to 180 s with the tactical errors: 18,000 attitude
    // updates with no re-orthonormalisation (Groves (5.73) is exact).
    let mut m = imucheck::motion::builtin::car();
    m.segments.push(Segment::hold(5.0));
    let truth = Truth::from_profile(&m.render());
    assert_eq!(truth.len() - 1, 18_000);
    let obs = ins(&truth, &tactical_t());
    assert!(obs.orthonormality < 1e-9, "|C C' - I| reached {:e}", obs.orthonormality);
}

#[test]
fn gyro_bias_at_rest_gives_the_closed_form_attitude_drift() {
    // At rest in ECEF, Groves (14.48) reduces to d(psi)/dt = -[omega_ie x] psi + C_b_e b_g,
    // solved exactly: psi_z = u_z t; psi_x + i psi_y = u (1 - e^{-i w t}) / (i w).
    let t = 60.0;
    let truth = stationary(t);
    let b_g = Vector3::new(1.0, -2.0, 3.0) * (10.0 * imucheck::sim::earth::DEG_TO_RAD / 3600.0);
    let obs = ins(
        &truth,
        &ImuErrors {
            b_g,
            ..Default::default()
        },
    );
    let (nav, te) = obs.last.unwrap();
    let psi = attitude_error_vector(&nav.c_b_e, &te.nav.c_b_e);
    let u = te.nav.c_b_e * b_g;
    let w = imucheck::sim::earth::OMEGA_IE;
    let (s, c) = (w * t).sin_cos();
    // (ux + i uy)(1 - cos + i sin)/(i w) = (ux + i uy)(sin - i (1 - cos)) / w
    let expect = Vector3::new(
        (u.x * s + u.y * (1.0 - c)) / w,
        (u.y * s - u.x * (1.0 - c)) / w,
        u.z * t,
    );
    let err = (psi - expect).norm() / expect.norm();
    assert!(
        err < 1e-4,
        "attitude drift {psi:?} vs closed form {expect:?} (rel. {err:e})"
    );
    assert!((expect.norm() - b_g.norm() * t).abs() / (b_g.norm() * t) < 1e-4);
}

#[test]
fn accel_bias_at_rest_gives_half_b_t_squared() {
    // A north accelerometer bias on a level IMU at rest: dr_N = b t^2 / 2
    // until the Schuler loop bends it, (w_s t)^2 / 12 ~ 5e-4 after 60 s.
    let t = 60.0;
    let truth = stationary(t);
    let b = 1e-3;
    let obs = ins(
        &truth,
        &ImuErrors {
            b_a: Vector3::new(b, 0.0, 0.0),
            ..Default::default()
        },
    );
    let (nav, te) = obs.last.unwrap();
    let c_e_n = imucheck::sim::frames::c_e_n(te.ned.lat, te.ned.lon);
    let dr_n = c_e_n * (nav.r_eb_e - te.nav.r_eb_e);
    let expect = 0.5 * b * t * t;
    assert!((dr_n.x - expect).abs() / expect < 1e-3, "dr_N {} vs {expect}", dr_n.x);
    assert!(dr_n.y.abs() < 0.01 * expect, "east error {}", dr_n.y);
}

/// Consumer-grade errors (Groves' Demo_7/8 biases; scale factors and
/// cross-coupling 20x, g-dependence 10x the tactical matrices; noise and
/// quantization on).
fn consumer() -> ImuErrors {
    let ug = 9.80665e-6;
    let dph = imucheck::sim::earth::DEG_TO_RAD_GROVES / 3600.0;
    let t = tactical_t();
    ImuErrors {
        b_a: Vector3::new(9000.0, -13000.0, 8000.0) * ug,
        b_g: Vector3::new(-180.0, 260.0, -160.0) * dph,
        m_a: t.m_a * 20.0,
        m_g: t.m_g * 20.0,
        g_g: t.g_g * 10.0,
        accel_noise_root_psd: 1000.0 * ug,
        gyro_noise_root_psd: 1.0 * imucheck::sim::earth::DEG_TO_RAD_GROVES / 60.0,
        accel_quant_level: 1e-2,
        gyro_quant_level: 2e-4,
    }
}

#[test]
fn covariance_stays_symmetric_positive_definite_through_a_consumer_car_run() {
    let truth = Truth::from_profile(&imucheck::motion::builtin::car().render());
    let ug = 9.80665e-6;
    let kf = imucheck::sim::kf::KfConfig {
        init_b_a_unc: Vector3::repeat(20000.0 * ug),
        init_b_g_unc: Vector3::repeat(300.0 * imucheck::sim::earth::DEG_TO_RAD / 3600.0),
        accel_noise_psd: (2000.0 * ug).powi(2),
        gyro_noise_psd: (2.0 * imucheck::sim::earth::DEG_TO_RAD / 60.0).powi(2),
        ..demo3_kf_config()
    };
    let cfg = LcConfig {
        imu: consumer(),
        init: InitErrors {
            delta_eul_nb_n: Vector3::new(0.5, -0.5, 1.0) * imucheck::sim::earth::DEG_TO_RAD,
            ..Default::default()
        },
        gnss: imucheck::sim::gnss::GnssConfig::groves_demo(),
        kf,
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let mut obs = MaxErrors::default();
    let outcome = run_lc(&truth, &cfg, &mut rng, &mut obs);
    // Either every epoch's P passed the check (asserted in the observer),
    // or the run was reported as diverged: never a silent bad covariance.
    match outcome {
        RunOutcome::Completed => assert_eq!(obs.covariances_checked, 351),
        RunOutcome::Diverged { reason, .. } => assert!(reason.contains("covariance"), "{reason}"),
    }
    assert!(
        obs.pos < 20.0,
        "consumer-grade LC run lost the GNSS lock: {} m",
        obs.pos
    );
}

#[test]
fn a_blown_up_run_is_a_result_not_a_panic() {
    // An accelerometer bias of 1e300 m/s^2 overflows the velocity within one
    // step: both drivers must report divergence at the first epoch.
    let truth = Truth::from_profile(&imucheck::motion::builtin::car().render());
    let imu = ImuErrors {
        b_a: Vector3::new(1e300, -1e300, 1e300),
        ..Default::default()
    };
    let cfg = LcConfig {
        imu,
        init: InitErrors::default(),
        gnss: imucheck::sim::gnss::GnssConfig::groves_demo(),
        kf: demo3_kf_config(),
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    for outcome in [
        run_lc(&truth, &cfg, &mut rng, &mut ()),
        run_ins(&truth, &imu, &InitErrors::default(), &mut rng, &mut ()),
    ] {
        match outcome {
            RunOutcome::Diverged { t, reason } => {
                assert!(t <= 0.5, "diverged late, at {t}");
                assert!(reason.contains("not finite") || reason.contains("blew up"), "{reason}");
            }
            RunOutcome::Completed => panic!("a 1e300 m/s^2 bias cannot complete"),
        }
    }
}

mod faults {
    //! NaN and infinity injected into the IMU samples and the covariance
    //! each make every run diverged and the point fail: never a panic,
    //! never a pass (the GNSS fixes' case is a unit test of
    //! `mc::gnss_source`, which alone can reach them). A filter that becomes
    //! inconsistent without blowing up fails on the criterion.
    use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
    use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
    use imucheck::sim::earth::{DEG_TO_RAD, G_0};

    fn tactical() -> ErrorSds {
        ErrorSds::from_levels(
            1e-3 * G_0,
            10.0 * DEG_TO_RAD / 3600.0,
            100e-6 * G_0,
            0.01 * DEG_TO_RAD / 60.0,
            Level::Tactical,
            Level::Tactical,
        )
    }

    fn car() -> PreparedProfile {
        PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap()
    }

    fn point(prep: &PreparedProfile, sds: ErrorSds, tuning: BiasPsdTuning) -> imucheck::mc::montecarlo::PointResult {
        run_point(
            prep,
            &PointSpec {
                sds,
                tuning,
                runs: 16,
                seed: 1,
                filter: imucheck::sim::kf_terms::FilterVariant::Basic,
            },
        )
    }

    #[test]
    fn a_clean_tactical_point_passes() {
        // The reference the faults below are injected into.
        let r = point(&car(), tactical(), BiasPsdTuning::default());
        assert!(r.pass && r.diverged_runs == 0, "{} {}", r.score, r.diverged_runs);
    }

    #[test]
    fn non_finite_imu_samples_fail_the_point() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for (what, k) in [("specific force", 1000), ("angular rate", 9000)] {
                let mut prep = car();
                if what == "specific force" {
                    prep.truth.f_ib_b[k].y = bad;
                } else {
                    prep.truth.omega_ib_b[k].z = bad;
                }
                let r = point(&prep, tactical(), BiasPsdTuning::default());
                assert!(
                    !r.pass && r.diverged_runs == 16,
                    "{what} {bad} at epoch {k}: pass {} diverged {}",
                    r.pass,
                    r.diverged_runs
                );
            }
        }
    }

    #[test]
    fn a_non_finite_covariance_fails_the_point() {
        // Q of the bias states from a fixed PSD (the command line refuses
        // these; the library is where they could arrive): the covariance
        // turns NaN or infinite at the first propagation.
        let prep = car();
        for bad in [f64::NAN, f64::INFINITY] {
            for tuning in [BiasPsdTuning::fixed(bad, 2e-12), BiasPsdTuning::fixed(1e-7, bad)] {
                let r = point(&prep, tactical(), tuning);
                assert!(
                    !r.pass && r.diverged_runs == 16,
                    "{tuning:?}: pass {} diverged {}",
                    r.pass,
                    r.diverged_runs
                );
            }
        }
        // An initial uncertainty that is not finite: an SD of infinity.
        let mut s = tactical();
        s.gyro_bias.x = f64::INFINITY;
        let r = point(&prep, s, BiasPsdTuning::default());
        assert!(!r.pass, "infinite gyro-bias SD: pass {}", r.pass);
    }

    #[test]
    fn an_inconsistent_filter_that_stays_finite_fails_on_the_criterion() {
        // Very-high gyro scale factor and cross-axis at a tactical bias:
        // no run blows up, but the filter's sigma no longer covers its
        // errors (mc-reference: 19.8 on Profile_2), so the point fails on
        // the score alone.
        let mut s = tactical();
        s.gyro_ho = Level::VeryHigh.gyro();
        let r = point(&car(), s, BiasPsdTuning::default());
        assert!(
            r.diverged_runs == 0 && !r.pass && r.score > 4.0,
            "score {} diverged {}",
            r.score,
            r.diverged_runs
        );
    }
}
