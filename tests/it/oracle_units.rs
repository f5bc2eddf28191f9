//! Unit vectors from `oracle/units/` and the first three filter epochs:
//! each book step alone against Groves' code.

use imucheck::motion::truth::Truth;
use imucheck::sim::earth::DEG_TO_RAD;
use imucheck::sim::frames::{ecef_to_llh, euler_to_ctm, ned_to_ecef};
use imucheck::sim::gnss::measurements::{elevations, iono_trop_sd};
use imucheck::sim::gnss::{
    GnssConfig, GnssMeasurement, MAX_SATS, UserTruth, generate_gnss_measurements, gnss_ls_position_velocity,
    satellite_positions_and_velocities,
};
use imucheck::sim::imu::{ImuErrors, QuantResiduals, imu_model};
use imucheck::sim::kf::{EpochInput, ImuBias, KfConfig, KfState, Mat15, lc_kf_epoch};
use imucheck::sim::nav::NavState;
use nalgebra::{Matrix3, Vector3};
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

use crate::oracle::{assert_close, kf_calls, profile, read_csv};

/// The oracle's tactical IMU "T" (oracle/README.md), exact doubles.
pub fn tactical_t() -> ImuErrors {
    let d2r = 0.01745329252;
    ImuErrors {
        b_a: Vector3::new(0.0088259849999999997, -0.012748645000000001, 0.0078453200000000011),
        b_g: Vector3::new(-4.3633231300000001e-05, 6.3025778544444449e-05, -3.878509448888889e-05),
        m_a: Matrix3::new(500., -300., 200., -150., -600., 250., -250., 100., 450.) * 1e-6,
        m_g: Matrix3::new(400., -300., 250., 0., -300., -150., 0., 0., -350.) * 1e-6,
        g_g: Matrix3::new(0.9, -1.1, -0.6, -0.5, 1.9, -1.6, 0.3, 1.1, -1.3) * (d2r / (3600.0 * 9.80665)),
        ..Default::default()
    }
}

/// Demo GNSS configuration with every error source off (the LC cases).
pub fn gnss_errorless() -> GnssConfig {
    GnssConfig {
        sis_err_sd: 0.0,
        zenith_iono_err_sd: 0.0,
        zenith_trop_err_sd: 0.0,
        code_track_err_sd: 0.0,
        rate_track_err_sd: 0.0,
        ..GnssConfig::groves_demo()
    }
}

#[test]
fn gravity_matches_oracle() {
    let csv = read_csv("units/gravity_ecef.csv");
    for row in &csv.rows {
        let g = imucheck::sim::earth::gravity_ecef(&Vector3::new(row[0], row[1], row[2]));
        for i in 0..3 {
            assert_close(g[i], row[3 + i], 1e-14, 1e-14, "gravity");
        }
    }
}

#[test]
fn ned_ecef_round_trip_matches_oracle() {
    let csv = read_csv("units/ned_ecef_profile1_samples.csv");
    for row in &csv.rows {
        let c_b_n = euler_to_ctm(&Vector3::new(row[7], row[8], row[9])).transpose();
        let (r, v, c) = ned_to_ecef(row[1], row[2], row[3], &Vector3::new(row[4], row[5], row[6]), &c_b_n);
        for i in 0..3 {
            assert_close(r[i], row[10 + i], 1e-8, 0.0, "r_eb_e");
            assert_close(v[i], row[13 + i], 1e-12, 1e-14, "v_eb_e");
            for j in 0..3 {
                assert_close(c[(i, j)], row[16 + 3 * i + j], 1e-15, 0.0, "c_b_e");
            }
        }
        let (lat, lon, h) = ecef_to_llh(&r);
        assert_close(lat, row[25], 1e-15, 0.0, "lat");
        assert_close(lon, row[26], 1e-15, 0.0, "lon");
        assert_close(h, row[27], 1e-8, 0.0, "h");
    }
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn kinematics_and_imu_model_match_oracle_every_epoch() {
    let profile = profile("Profile_1.csv");
    let truth = Truth::from_profile(&profile);
    let csv = read_csv("units/kinematics_imu_profile1.csv");
    assert_eq!(csv.rows.len(), truth.len() - 1);
    let imu = tactical_t();
    let mut res = QuantResiduals::default();
    let (mut max_f, mut max_w) = (0.0f64, 0.0f64);
    for (k, row) in csv.rows.iter().enumerate().map(|(i, r)| (i + 1, r)) {
        assert_close(truth.epochs[k].t, row[0], 1e-12, 0.0, "time");
        assert_close(truth.tau_i[k], row[1], 1e-15, 0.0, "tau_i");
        let meas = imu_model(
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            &imu,
            &Vector3::zeros(),
            &Vector3::zeros(),
            &mut res,
        );
        for i in 0..3 {
            max_f = max_f.max((truth.f_ib_b[k][i] - row[2 + i]).abs());
            max_w = max_w.max((truth.omega_ib_b[k][i] - row[5 + i]).abs());
            assert_close(meas.f_ib_b[i], row[8 + i], 1e-9, 0.0, "meas_f");
            assert_close(meas.omega_ib_b[i], row[11 + i], 1e-12, 0.0, "meas_omega");
        }
    }
    // Differenced truth: roundoff in v(k)-v(k-1) over 0.01 s is ~1e-10 m/s^2.
    assert!(max_f < 1e-9, "max f_ib_b deviation {max_f:e}");
    assert!(max_w < 1e-12, "max omega_ib_b deviation {max_w:e}");
}

#[test]
fn imu_model_matches_oracle_every_epoch_from_its_own_true_inputs() {
    // The IMU model alone, fed the oracle's true f_ib_b and omega_ib_b
    // (no profile needed): Groves (4.16), (4.17) with the tactical errors.
    let csv = read_csv("units/kinematics_imu_profile1.csv");
    assert_eq!(csv.rows.len(), 6000, "every epoch after t = 0");
    let imu = tactical_t();
    let mut res = QuantResiduals::default();
    for row in &csv.rows {
        let (f, w) = (
            Vector3::new(row[2], row[3], row[4]),
            Vector3::new(row[5], row[6], row[7]),
        );
        let meas = imu_model(row[1], &f, &w, &imu, &Vector3::zeros(), &Vector3::zeros(), &mut res);
        for i in 0..3 {
            assert_close(meas.f_ib_b[i], row[8 + i], 1e-15, 1e-15, "meas_f");
            assert_close(meas.omega_ib_b[i], row[11 + i], 1e-18, 1e-15, "meas_omega");
        }
    }
}

#[test]
fn satellites_elevations_and_error_sds_match_oracle() {
    let csv = read_csv("units/satellites_profile1.csv");
    let cfg = GnssConfig::groves_demo();
    for row in &csv.rows {
        let t = row[0];
        let te = true_at(t);
        let sats = satellite_positions_and_velocities(t, &cfg);
        let j = row[1] as usize - 1;
        for i in 0..3 {
            assert_close(sats.r_es_e[j][i], row[2 + i], 1e-6, 0.0, "sat r");
            assert_close(sats.v_es_e[j][i], row[5 + i], 1e-9, 0.0, "sat v");
        }
        let el = elevations(&sats, &te.r_eb_e, te.lat, te.lon)[j];
        assert_close(el, row[8], 1e-13, 0.0, "elevation");
        assert_eq!(el >= cfg.mask_angle, row[9] == 1.0, "visibility of sat {}", j + 1);
        let (s_iono, s_trop) = iono_trop_sd(el, &cfg);
        assert_close(s_iono, row[10], 1e-12, 0.0, "iono SD");
        assert_close(s_trop, row[11], 1e-12, 0.0, "trop SD");
    }
}

/// The true position, velocity and geodetic position at `t` (0, 30.5 or
/// 60 s of Profile_1), as the oracle's unit files give them: the least
/// squares file holds the truth at its two epochs, the NED/ECEF samples
/// the last epoch. So these tests need no profile file.
struct TrueAt {
    r_eb_e: Vector3<f64>,
    v_eb_e: Vector3<f64>,
    lat: f64,
    lon: f64,
}

fn true_at(t: f64) -> TrueAt {
    let ls = read_csv("units/gnss_ls_profile1.csv");
    if let Some(row) = ls.rows.iter().find(|r| (r[0] - t).abs() < 1e-9) {
        let r_eb_e = Vector3::new(row[10], row[11], row[12]);
        let (lat, lon, _) = ecef_to_llh(&r_eb_e);
        return TrueAt {
            r_eb_e,
            v_eb_e: Vector3::new(row[13], row[14], row[15]),
            lat,
            lon,
        };
    }
    let ned = read_csv("units/ned_ecef_profile1_samples.csv");
    let row = ned
        .rows
        .iter()
        .find(|r| (r[0] - t).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no truth at t = {t} in the unit files"));
    TrueAt {
        r_eb_e: Vector3::new(row[10], row[11], row[12]),
        v_eb_e: Vector3::new(row[13], row[14], row[15]),
        lat: row[1],
        lon: row[2],
    }
}

fn measurements_at(t: f64, cfg: &GnssConfig) -> ([GnssMeasurement; MAX_SATS], usize) {
    let te = true_at(t);
    let sats = satellite_positions_and_velocities(t, cfg);
    let mut out = [GnssMeasurement::default(); MAX_SATS];
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let user = UserTruth {
        r_ea_e: te.r_eb_e,
        v_ea_e: te.v_eb_e,
        lat: te.lat,
        lon: te.lon,
    };
    let n = generate_gnss_measurements(t, &sats, &user, &[0.0; MAX_SATS], cfg, &mut rng, &mut out);
    (out, n)
}

#[test]
fn gnss_measurements_match_oracle() {
    let csv = read_csv("units/gnss_measurements_profile1.csv");
    let cfg = gnss_errorless();
    for t in [0.0, 30.5] {
        let (meas, n) = measurements_at(t, &cfg);
        let rows: Vec<_> = csv.rows.iter().filter(|r| r[0] == t).collect();
        assert_eq!(n, rows.len(), "visible satellites at t={t}");
        for (m, row) in meas.iter().zip(rows) {
            assert_close(m.pseudo_range, row[2], 1e-6, 0.0, "pseudo-range");
            assert_close(m.pseudo_range_rate, row[3], 1e-9, 0.0, "pseudo-range rate");
            assert_close(m.r_es_e.x, row[4], 1e-6, 0.0, "sat r_x");
        }
    }
}

#[test]
fn least_squares_matches_oracle() {
    let csv = read_csv("units/gnss_ls_profile1.csv");
    let cfg = gnss_errorless();
    for row in &csv.rows {
        let (meas, n) = measurements_at(row[0], &cfg);
        assert_eq!(n as f64, row[1]);
        let fix = gnss_ls_position_velocity(&meas, n, &Vector3::zeros(), &Vector3::zeros()).unwrap();
        for i in 0..3 {
            assert_close(fix.r_ea_e[i], row[2 + i], 1e-7, 0.0, "LS r");
            assert_close(fix.v_ea_e[i], row[5 + i], 1e-9, 0.0, "LS v");
        }
        assert_close(fix.clock[0], row[8], 1e-7, 0.0, "clock offset");
        assert_close(fix.clock[1], row[9], 1e-9, 0.0, "clock drift");
    }
}

fn v3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

fn m3(v: &[f64]) -> Matrix3<f64> {
    Matrix3::from_row_slice(v)
}

pub fn demo3_kf() -> KfConfig {
    KfConfig {
        init_att_unc: 0.017453292519943295,
        init_vel_unc: 0.1,
        init_pos_unc: 10.0,
        init_b_a_unc: Vector3::repeat(0.0098066500000000001),
        init_b_g_unc: Vector3::repeat(4.8481368111111111e-05),
        gyro_noise_psd: 3.3846379976520888e-11,
        accel_noise_psd: 3.8468153689000013e-06,
        accel_bias_psd: Vector3::repeat(1.0e-7),
        gyro_bias_psd: Vector3::repeat(2.0e-12),
        pos_meas_sd: 2.5,
        vel_meas_sd: 0.1,
    }
}

#[test]
fn first_three_filter_epochs_match_oracle() {
    for case in ["lc_c_profile1_deterministic", "lc_c0_profile1_deterministic_zero_init"] {
        let calls = kf_calls(&format!("{case}_first3_kf_epochs.txt"));
        assert_eq!(calls.len(), 3);
        for (i, c) in calls.iter().enumerate() {
            let fix = imucheck::sim::gnss::GnssFix {
                r_ea_e: v3(&c["GNSS_r_eb_e"]),
                v_ea_e: v3(&c["GNSS_v_eb_e"]),
                clock: [0.0; 2],
            };
            let nav = NavState {
                r_eb_e: v3(&c["est_r_eb_e_old"]),
                v_eb_e: v3(&c["est_v_eb_e_old"]),
                c_b_e: m3(&c["est_C_b_e_old"]),
            };
            let b = &c["est_IMU_bias_old"];
            let bias = ImuBias {
                b_a: v3(&b[0..3]),
                b_g: v3(&b[3..6]),
            };
            let p = Mat15::from_row_slice(&c["P_matrix_old"]);
            let f = v3(&c["meas_f_ib_b"]);
            let input = EpochInput {
                gnss: &fix,
                tau_s: c["tor_s"][0],
                meas_f_ib_b: &f,
                est_l_b_old: c["est_L_b_old"][0],
            };
            let mut s = KfState { nav, bias, p };
            lc_kf_epoch(&mut s, &input, &demo3_kf()).unwrap();
            let KfState { nav, bias, p } = s;
            let what = |s: &str| format!("{case} call {} {s}", i + 1);
            let c_new = m3(&c["est_C_b_e_new"]);
            let r_new = v3(&c["est_r_eb_e_new"]);
            let v_new = v3(&c["est_v_eb_e_new"]);
            let b_new = &c["est_IMU_bias_new"];
            let p_new = Mat15::from_row_slice(&c["P_matrix_new"]);
            for a in 0..3 {
                assert_close(nav.r_eb_e[a], r_new[a], 1e-8, 0.0, &what("r"));
                assert_close(nav.v_eb_e[a], v_new[a], 1e-12, 0.0, &what("v"));
                assert_close(bias.b_a[a], b_new[a], 1e-15, 1e-9, &what("b_a"));
                assert_close(bias.b_g[a], b_new[3 + a], 1e-17, 1e-9, &what("b_g"));
                for j in 0..3 {
                    assert_close(nav.c_b_e[(a, j)], c_new[(a, j)], 1e-13, 0.0, &what("C_b_e"));
                }
            }
            for a in 0..15 {
                for j in 0..15 {
                    let scale = (p_new[(a, a)] * p_new[(j, j)]).sqrt();
                    assert_close(
                        p[(a, j)],
                        p_new[(a, j)],
                        1e-10 * scale,
                        0.0,
                        &what(&format!("P[{a},{j}]")),
                    );
                }
            }
        }
    }
}

#[test]
fn mask_angle_uses_exact_degrees() {
    assert_eq!(GnssConfig::groves_demo().mask_angle, 10.0 * DEG_TO_RAD);
}
