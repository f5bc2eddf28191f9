//! The richer filters in lockstep (`sim::ext_lanes`,
//! `mc::variant::run_lc_variant_lanes`): each lane of the IMU step and of
//! the filter epoch is the reference computation of one run (nalgebra, the
//! equations as written: `HigherOrderEstimates::correct`,
//! `nav_equations_ecef`, `HigherOrderBlocks::add_for`, `lc_kf_epoch_ext`)
//! to roundoff, and bit for bit the same in every group width and every
//! SIMD copy; whole runs are the same in any group, dead lanes included.

use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, simulate_run, simulate_runs_variant};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::mc::tally::RunRecord;
use imucheck::sim::earth::{DEG_TO_RAD, G_0, geocentric_radius};
use imucheck::sim::ext_lanes::{
    EstimatesLanes, HigherOrderBlocksLanes, KfExtLanes, imu_nav_epoch_ext_dispatch, lc_kf_epoch_ext_lanes_dispatch,
};
use imucheck::sim::gnss::GnssFix;
use imucheck::sim::imu::ImuErrors;
use imucheck::sim::kf::{EpochInput, ImuBias, KfInput};
use imucheck::sim::kf_ext::{ExtState, HigherOrderConfig, HigherOrderEstimates, initialize_p_ext, lc_kf_epoch_ext};
use imucheck::sim::kf_terms::{FilterVariant, HigherOrderBlocks};
use imucheck::sim::lanes::{ImuLanes, NavLanes, Simd};
use imucheck::sim::nav::{NavState, nav_equations_ecef};
use nalgebra::{Matrix3, SMatrix, Vector3};

use crate::kf_terms::epoch::config;

const FULL: usize = 42;

const HO: HigherOrderConfig = HigherOrderConfig {
    init_m_a_unc: 1e-3,
    init_m_g_unc: 2e-3,
    init_g_g_unc: 1e-5,
    m_a_psd: 1e-12,
    m_g_psd: 2e-12,
    g_g_psd: 1e-16,
};

/// Lane l's starting state, fix, specific force and higher-order blocks:
/// four different runs.
fn state(l: usize) -> NavState {
    NavState {
        r_eb_e: Vector3::new(3_980_000.0 + 10.0 * l as f64, -250_000.0, 4_970_000.0),
        v_eb_e: Vector3::new(1.0, 20.0 - l as f64, -0.3),
        c_b_e: imucheck::sim::frames::c_e_n(0.88, -0.06 + 0.01 * l as f64).transpose(),
    }
}

fn fix(l: usize) -> GnssFix {
    GnssFix {
        r_ea_e: state(l).r_eb_e + Vector3::new(1.0, -2.0, 0.5 * l as f64),
        v_ea_e: state(l).v_eb_e + Vector3::new(0.01, 0.02, -0.03),
        clock: [0.0; 2],
    }
}

fn force(l: usize) -> Vector3<f64> {
    Vector3::new(0.1 * l as f64, -0.2, -9.8)
}

fn blocks(l: usize) -> HigherOrderBlocks {
    let mut b = HigherOrderBlocks::default();
    let c = state(l).c_b_e;
    for k in 0..50 {
        let w = Vector3::new(0.01, 0.02 * l as f64, 0.2 - 0.001 * k as f64);
        b.add(0.01, &c, &(force(l) + Vector3::repeat(0.01 * k as f64)), &w);
    }
    b
}

type Single = (NavState, ImuBias, HigherOrderEstimates, SMatrix<f64, FULL, FULL>);

/// Ten epochs of lane l's run through the reference epoch.
fn reference(l: usize) -> Single {
    let mut s = ExtState {
        nav: state(l),
        bias: ImuBias::default(),
        est: HigherOrderEstimates::default(),
        p: initialize_p_ext::<FULL>(FilterVariant::Full, &config(), &HO),
    };
    let (gnss, f) = (fix(l), force(l));
    let input = EpochInput {
        gnss: &gnss,
        tau_s: 0.5,
        meas_f_ib_b: &f,
        est_l_b_old: 0.88,
    };
    for _ in 0..10 {
        lc_kf_epoch_ext(FilterVariant::Full, &mut s, &input, &blocks(l), &config(), &HO).unwrap();
    }
    (s.nav, s.bias, s.est, s.p)
}

/// Ten epochs of runs `lanes` in one lockstep group through `simd`'s copy,
/// every other epoch with the full positive-definiteness check.
fn lockstep<const L: usize>(simd: Simd, lanes: [usize; L]) -> Vec<Single> {
    let mut nav = NavLanes::<L>::from_states(&lanes.map(state));
    let mut kf = KfExtLanes::<FULL, L>::new(FilterVariant::Full, &[config(); L], &[HO; L]);
    let fx = lanes.map(fix);
    let mut b = HigherOrderBlocksLanes::<L>::default();
    for (i, &l) in lanes.iter().enumerate() {
        let one = blocks(l);
        for r in 0..3 {
            for c in 0..9 {
                b.vel_m_a[r][c][i] = one.vel_m_a[(r, c)];
                b.att_m_g[r][c][i] = one.att_m_g[(r, c)];
                b.att_g_g[r][c][i] = one.att_g_g[(r, c)];
            }
        }
    }
    for epoch in 0..10 {
        let input = KfInput {
            r_ea_e: std::array::from_fn(|i| std::array::from_fn(|k| fx[k].r_ea_e[i])),
            v_ea_e: std::array::from_fn(|i| std::array::from_fn(|k| fx[k].v_ea_e[i])),
            meas_f_ib_b: std::array::from_fn(|i| std::array::from_fn(|k| force(lanes[k])[i])),
            est_r_es_old: [geocentric_radius(0.88); L],
            check_positive_definite: epoch % 2 == 1,
        };
        let r = lc_kf_epoch_ext_lanes_dispatch(simd, 0.5, &mut nav, &mut kf, &input, &b, &[config(); L], &[HO; L]);
        assert!(r.iter().all(|x| x.is_ok()), "{r:?}");
    }
    (0..L)
        .map(|i| (nav.get(i), kf.est.bias(i), kf.est.higher_order(i), kf.p(i)))
        .collect()
}

#[test]
fn each_lane_of_the_lockstep_epoch_is_the_reference_epoch_in_every_width_and_copy() {
    let want: Vec<Single> = (0..4).map(reference).collect();
    let portable = lockstep::<4>(Simd::Portable, [0, 1, 2, 3]);
    let mut worst = [0.0f64; 4];
    for (l, (got, want)) in portable.iter().zip(&want).enumerate() {
        let (g, w) = (&got.0, &want.0);
        worst[0] = worst[0].max((g.r_eb_e - w.r_eb_e).amax());
        worst[1] = worst[1].max((g.v_eb_e - w.v_eb_e).amax());
        worst[2] = worst[2].max((g.c_b_e - w.c_b_e).amax());
        let est = |e: &ImuBias, h: &HigherOrderEstimates| {
            let mut v: Vec<f64> = e.b_a.iter().chain(e.b_g.iter()).copied().collect();
            v.extend(h.m_a.iter().chain(h.m_g.iter()).chain(h.g_g.iter()));
            v
        };
        let (ge, we) = (est(&got.1, &got.2), est(&want.1, &want.2));
        for (i, (a, b)) in ge.iter().zip(&we).enumerate() {
            assert!((a - b).abs() <= 1e-9 * b.abs(), "lane {l} estimate {i}: {a} vs {b}");
        }
        // Every estimate moves (6 biases and 27 higher-order elements) but
        // lane 0's M_g column y, which only omega_y would show (zero in
        // lane 0's blocks): zero in both.
        let moved = we.iter().filter(|&&b| b != 0.0).count();
        assert_eq!(moved, if l == 0 { 30 } else { 33 }, "lane {l}: estimates that moved");
        for i in 0..FULL {
            for j in 0..FULL {
                let (a, b) = (got.3[(i, j)], want.3[(i, j)]);
                let scale = (want.3[(i, i)] * want.3[(j, j)]).sqrt();
                worst[3] = worst[3].max((a - b).abs() / scale);
            }
        }
        assert_eq!(got.3, got.3.transpose(), "lane {l}: P symmetric");
    }
    eprintln!(
        "lockstep against the reference epoch: r {:.1e} m, v {:.1e} m/s, C {:.1e}, P {:.1e} (relative)",
        worst[0], worst[1], worst[2], worst[3]
    );
    assert!(
        worst[0] < 1e-6 && worst[1] < 1e-9 && worst[2] < 1e-12 && worst[3] < 1e-9,
        "{worst:?}"
    );
    // Bit for bit: every copy, and the lanes in groups of one and of eight
    // (lanes 4-7 run again as 0-3 in other places).
    for simd in Simd::available() {
        assert_eq!(lockstep::<4>(simd, [0, 1, 2, 3]), portable, "{simd:?}");
        let eight = lockstep::<8>(simd, [3, 2, 1, 0, 0, 1, 2, 3]);
        for l in 0..4 {
            assert_eq!(eight[3 - l], portable[l], "{simd:?} 8 lanes, lane {l}");
            assert_eq!(eight[4 + l], portable[l], "{simd:?} 8 lanes, lane {l}");
            assert_eq!(lockstep::<1>(simd, [l])[0], portable[l], "{simd:?} one lane, lane {l}");
        }
    }
}

/// Lane l's IMU errors and filter estimates for the IMU-step test.
fn imu_errors(l: usize) -> (ImuErrors, ImuBias, HigherOrderEstimates) {
    let s = 1.0 + 0.5 * l as f64;
    let imu = ImuErrors {
        b_a: Vector3::new(0.01, -0.02, 0.015) * s,
        b_g: Vector3::new(1e-3, -2e-3, 5e-4) * s,
        m_a: Matrix3::new(5e-3, -3e-4, 2e-4, 1e-4, -6e-3, 2e-4, -2e-4, 1e-4, 4e-3) * s,
        m_g: Matrix3::new(4e-3, -3e-4, 2e-4, 0.0, -3e-3, -1e-4, 1e-4, 0.0, -3e-3) * s,
        g_g: Matrix3::new(1.0, -1.0, -0.5, -0.5, 2.0, -1.5, 0.3, 1.0, -1.3) * (1e-5 * s),
        accel_noise_root_psd: 1e-3,
        gyro_noise_root_psd: 1e-4,
        accel_quant_level: 1e-2,
        gyro_quant_level: 2e-4,
    };
    let bias = ImuBias {
        b_a: imu.b_a * 0.9,
        b_g: imu.b_g * 0.8,
    };
    let est = HigherOrderEstimates {
        m_a: imu.m_a * 0.7,
        m_g: imu.m_g * 0.6,
        g_g: imu.g_g * 0.5,
    };
    (imu, bias, est)
}

/// 50 IMU steps of the quadcopter's banked turn (16.0-16.5 s) for runs
/// `lanes` in lockstep through `simd`'s copy: the final solutions, the
/// last step's corrected outputs and the summed blocks.
#[allow(clippy::type_complexity)]
fn imu_steps<const L: usize>(
    simd: Simd,
    variant: FilterVariant,
    lanes: [usize; L],
) -> Vec<(NavState, Vector3<f64>, Vector3<f64>, HigherOrderBlocks)> {
    let truth = imucheck::motion::truth::Truth::from_profile(&imucheck::motion::builtin::quadcopter().render());
    let e = lanes.map(imu_errors);
    let mut imu = ImuLanes::new(&e.map(|x| x.0));
    let mut est = EstimatesLanes::<L> {
        b_a: [[0.0; L]; 3],
        b_g: [[0.0; L]; 3],
        m_a: [[0.0; L]; 9],
        m_g: [[0.0; L]; 9],
        g_g: [[0.0; L]; 9],
    };
    for (k, x) in e.iter().enumerate() {
        for i in 0..3 {
            est.b_a[i][k] = x.1.b_a[i];
            est.b_g[i][k] = x.1.b_g[i];
        }
        for i in 0..9 {
            est.m_a[i][k] = x.2.m_a[(i / 3, i % 3)];
            est.m_g[i][k] = x.2.m_g[(i / 3, i % 3)];
            est.g_g[i][k] = x.2.g_g[(i / 3, i % 3)];
        }
    }
    let mut nav = NavLanes::<L>::from_states(&[truth.epochs[1600].nav; L]);
    let (mut f, mut w) = ([[0.0; L]; 3], [[0.0; L]; 3]);
    let mut blocks = HigherOrderBlocksLanes::<L>::default();
    for k in 1601..=1650 {
        // Lane l's unit normals, a fixed pattern of its run.
        let z: [[f64; L]; 6] =
            std::array::from_fn(|i| std::array::from_fn(|c| ((k * 7 + i * 3 + lanes[c] * 5) % 11) as f64 / 5.0 - 1.0));
        imu_nav_epoch_ext_dispatch(
            simd,
            &mut imu,
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            &z,
            &est,
            &mut nav,
            &mut f,
            &mut w,
            &mut blocks,
            variant,
        );
    }
    (0..L)
        .map(|c| {
            let v = |a: &[[f64; L]; 3]| Vector3::new(a[0][c], a[1][c], a[2][c]);
            (nav.get(c), v(&f), v(&w), blocks.get(c))
        })
        .collect()
}

#[test]
fn each_lane_of_the_lockstep_imu_step_is_the_reference_step_in_every_width_and_copy() {
    let truth = imucheck::motion::truth::Truth::from_profile(&imucheck::motion::builtin::quadcopter().render());
    for variant in [FilterVariant::Sf, FilterVariant::Full] {
        let portable = imu_steps::<4>(Simd::Portable, variant, [0, 1, 2, 3]);
        for (l, got) in portable.iter().enumerate() {
            // The reference: one lane's IMU outputs (the basic engine's
            // model), then the equations as written.
            let (errors, bias, est) = imu_errors(l);
            let mut imu = ImuLanes::new(&[errors]);
            let mut nav = truth.epochs[1600].nav;
            let mut blocks = HigherOrderBlocks::default();
            let (mut f_ib_b, mut omega_ib_b) = (Vector3::zeros(), Vector3::zeros());
            for k in 1601..=1650 {
                let z: [[f64; 1]; 6] = std::array::from_fn(|i| [((k * 7 + i * 3 + l * 5) % 11) as f64 / 5.0 - 1.0]);
                let (mut f, mut w) = ([[0.0; 1]; 3], [[0.0; 1]; 3]);
                imu.sample(
                    truth.tau_i[k],
                    &truth.f_ib_b[k],
                    &truth.omega_ib_b[k],
                    &z,
                    &mut f,
                    &mut w,
                );
                let f_b = Vector3::new(f[0][0], f[1][0], f[2][0]) - bias.b_a;
                let w_b = Vector3::new(w[0][0], w[1][0], w[2][0]) - bias.b_g;
                (f_ib_b, omega_ib_b) = est.correct(&f_b, &w_b);
                let old_c = nav.c_b_e;
                nav = nav_equations_ecef(truth.tau_i[k], &nav, &f_ib_b, &omega_ib_b);
                blocks.add_for(
                    variant,
                    truth.tau_i[k],
                    &(0.5 * (old_c + nav.c_b_e)),
                    &f_ib_b,
                    &omega_ib_b,
                );
            }
            assert!((got.0.r_eb_e - nav.r_eb_e).amax() < 1e-6, "{variant:?} lane {l}: r");
            assert!((got.0.v_eb_e - nav.v_eb_e).amax() < 1e-9, "{variant:?} lane {l}: v");
            assert!((got.0.c_b_e - nav.c_b_e).amax() < 1e-12, "{variant:?} lane {l}: C");
            assert!(
                (got.1 - f_ib_b).amax() < 1e-12 && (got.2 - omega_ib_b).amax() < 1e-15,
                "{variant:?} lane {l}: outputs"
            );
            for (a, b) in [
                (&got.3.vel_m_a, &blocks.vel_m_a),
                (&got.3.att_m_g, &blocks.att_m_g),
                (&got.3.att_g_g, &blocks.att_g_g),
            ] {
                assert!(
                    (a - b).amax() <= 1e-12 * b.amax().max(1e-300),
                    "{variant:?} lane {l}: blocks"
                );
                // The columns a variant does not use stay zero in both.
                for c in 0..9 {
                    assert_eq!(
                        a.column(c).amax() == 0.0,
                        b.column(c).amax() == 0.0,
                        "{variant:?} column {c}"
                    );
                }
            }
        }
        for simd in Simd::available() {
            assert_eq!(imu_steps::<4>(simd, variant, [0, 1, 2, 3]), portable, "{simd:?}");
            let eight = imu_steps::<8>(simd, variant, [3, 2, 1, 0, 0, 1, 2, 3]);
            for l in 0..4 {
                assert_eq!(eight[3 - l], portable[l], "{simd:?} {variant:?} 8 lanes, lane {l}");
                assert_eq!(eight[4 + l], portable[l], "{simd:?} {variant:?} 8 lanes, lane {l}");
            }
        }
    }
}

fn same(a: &RunRecord, b: &RunRecord) -> bool {
    a.errors == b.errors
        && a.sigmas == b.sigmas
        && a.aux_width == b.aux_width
        && a.aux_errors == b.aux_errors
        && a.aux_sigmas == b.aux_sigmas
        && format!("{:?}", a.diverged) == format!("{:?}", b.diverged)
}

#[test]
fn each_run_of_a_richer_filter_is_the_same_in_any_group_dead_lanes_included() {
    // The car with a consumer gyro bias (20 deg/s, medium higher-order
    // errors): some of the sfc filter's runs diverge and some complete, so
    // lanes die mid-group beside live ones. Groups of 8, of 4 and single
    // runs give every run the same record, bit for bit.
    let prep = PreparedProfile::new("car", &imucheck::motion::builtin::car().render()).unwrap();
    let spec = PointSpec {
        sds: ErrorSds::from_levels(
            10e-3 * G_0,
            20.0 * DEG_TO_RAD,
            100e-6 * G_0,
            0.01 * DEG_TO_RAD / 60.0,
            Level::Medium,
            Level::Medium,
        ),
        tuning: BiasPsdTuning::default(),
        runs: 8,
        seed: 3,
        filter: FilterVariant::Sfc,
    };
    let runs: [usize; 8] = std::array::from_fn(|l| 2 + 3 * l);
    let eight = simulate_runs_variant::<33, 8>(&prep, &spec, runs);
    let four: Vec<RunRecord> = [0, 4]
        .into_iter()
        .flat_map(|o| simulate_runs_variant::<33, 4>(&prep, &spec, std::array::from_fn(|l| runs[o + l])))
        .collect();
    let mut diverged = 0;
    for (l, (e, f)) in eight.iter().zip(&four).enumerate() {
        let single = simulate_run(&prep, &spec, runs[l]);
        assert!(same(e, &single), "run {} in 8 lanes", runs[l]);
        assert!(same(f, &single), "run {} in 4 lanes", runs[l]);
        diverged += usize::from(single.diverged.is_some());
        if single.diverged.is_none() {
            assert_eq!(single.errors.len(), prep.filter_epochs());
            assert_eq!((single.aux_width, single.aux_epochs()), (6 + 18, prep.filter_epochs()));
        }
    }
    eprintln!("{diverged} of 8 runs diverged");
    assert!(diverged > 0 && diverged < 8, "{diverged} of 8 diverged: no mixed group");
    // The full filter, a group of four against single runs.
    let full = PointSpec {
        filter: FilterVariant::Full,
        ..spec
    };
    let group = simulate_runs_variant::<42, 4>(&prep, &full, [0, 1, 2, 3]);
    for (l, g) in group.iter().enumerate() {
        assert!(same(g, &simulate_run(&prep, &full, l)), "full, run {l}");
    }
}

#[test]
#[cfg_attr(
    not(several_simd_copies),
    ignore = "this CPU has only the portable copy of the kernels: no other to compare it with"
)]
fn every_simd_copy_gives_a_richer_filter_the_same_bits() {
    // A 12-run sfc point (groups of 8 and 4) through each copy the CPU has
    // (IMUCHECK_SIMD caps the pick): the JSON reports agree byte for byte,
    // timing aside.
    let run = |simd: &str| {
        let out = crate::imucheck()
            .args(["simulate", "--profile", "quadcopter", "--runs", "12", "--seed", "4"])
            .args([
                "--filter",
                "sfc",
                "--format",
                "json",
                "--accel-ho",
                "high",
                "--gyro-ho",
                "high",
            ])
            .args([
                "--accel-bias",
                "3 mg",
                "--gyro-bias",
                "500 deg/h",
                "--accel-noise",
                "100 ug/rtHz",
            ])
            .args(["--gyro-noise", "0.01 deg/rth"])
            .env("RAYON_NUM_THREADS", "1")
            .env("IMUCHECK_SIMD", simd)
            .output()
            .unwrap();
        assert!(
            out.status.code().is_some_and(|c| c <= 1),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let mut json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        json.as_object_mut().unwrap().remove("elapsed_s");
        json
    };
    // Every copy beside the portable one against it (AVX2 and, where the
    // CPU has it, AVX-512: the default pick).
    let portable = run("portable");
    assert_eq!(portable["filter_variant"], "sfc");
    let copies = imucheck::sim::lanes::Simd::available();
    let mut others = vec!["avx2"];
    if copies.len() > 2 {
        others.push("");
    }
    for simd in others {
        assert_eq!(run(simd), portable, "IMUCHECK_SIMD={simd:?}");
    }
}
