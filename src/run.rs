//! The run drivers: one IMU flown along a truth trajectory, either
//! unaided (Groves' `Inertial_navigation_ECEF`) or integrated with GNSS in
//! the loosely-coupled filter (Groves' `Loosely_coupled_INS_GNSS`),
//! with the book's timing (groves-model.md §8.6).
//!
//! What a run produces is handed to an [`Observer`] as it happens, so
//! trace files, Monte Carlo statistics and tests each take what they need
//! without the driver storing anything. A run whose numbers blow up, or
//! whose GNSS solution fails, ends with [`RunOutcome::Diverged`]: a result,
//! never a panic.

use nalgebra::Vector3;
use rand::Rng;

use crate::earth::radii_of_curvature;
use crate::frames::{ecef_to_llh, ecef_to_ned, euler_to_ctm, ned_to_ecef};
use crate::gnss::{GnssConfig, GnssFix, GnssSource, SimulatedGnss};
use crate::imu::{ImuErrors, QuantResiduals, draw_imu_noise, imu_model};
use crate::kf::{ImuBias, KfConfig, Mat15, initialize_p_matrix, lc_kf_epoch};
use crate::nav::{NavState, nav_equations_ecef};
use crate::truth::{Truth, TruthEpoch};

/// Initialization errors (Groves' `initialization_errors`), NED, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitErrors {
    /// Position error (m), INS mode only: LC starts from the GNSS fix.
    pub delta_r_eb_n: Vector3<f64>,
    /// Velocity error (m/s), INS mode only.
    pub delta_v_eb_n: Vector3<f64>,
    /// Attitude error, NED Euler angles (rad).
    pub delta_eul_nb_n: Vector3<f64>,
}

/// Everything one filter epoch (or the initial state at t = 0) exposes.
#[derive(Clone, Copy, Debug)]
pub struct KfEpoch<'a> {
    /// Truth epoch index (0 for the initial state).
    pub k: usize,
    pub nav: &'a NavState,
    pub bias: &'a ImuBias,
    pub p: &'a Mat15,
    pub fix: &'a GnssFix,
    pub truth: &'a TruthEpoch,
}

/// Receives a run's results as they are produced. Every method has an
/// empty default.
pub trait Observer {
    /// The solution at t = 0. In INS mode `init` carries the initialization
    /// errors, which the reference records instead of computing them.
    fn initial(&mut self, _nav: &NavState, _truth: &TruthEpoch, _init: Option<&InitErrors>) {}
    /// The solution after IMU epoch `k` (after any filter correction).
    fn imu_epoch(&mut self, _k: usize, _nav: &NavState, _truth: &TruthEpoch) {}
    /// The filter state at t = 0 (`k == 0`) and after every filter update.
    fn kf_epoch(&mut self, _e: &KfEpoch<'_>) {}
}

/// An observer that records nothing.
impl Observer for () {}

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// Reached the end of the profile.
    Completed,
    /// The numbers blew up or the GNSS solution failed at time `t`.
    Diverged { t: f64, reason: String },
}

/// Unaided INS run along `truth`. Groves' `Inertial_navigation_ECEF`.
pub fn run_ins<R: Rng + ?Sized>(
    truth: &Truth,
    imu: &ImuErrors,
    init: &InitErrors,
    rng: &mut R,
    obs: &mut impl Observer,
) -> RunOutcome {
    let e0 = &truth.epochs[0];
    // Groves' Initialize_NED: R_N, R_E at the true latitude.
    let (r_n, r_e) = radii_of_curvature(e0.ned.lat);
    let lat = e0.ned.lat + init.delta_r_eb_n.x / (r_n + e0.ned.h);
    let lon = e0.ned.lon + init.delta_r_eb_n.y / ((r_e + e0.ned.h) * e0.ned.lat.cos());
    let h = e0.ned.h - init.delta_r_eb_n.z;
    let v_eb_n = e0.ned.v_eb_n + init.delta_v_eb_n;
    // Groves (5.109), (5.111): C_b_n,est = Euler_to_CTM(-delta) C_b_n,true
    let c_b_n = euler_to_ctm(&-init.delta_eul_nb_n) * e0.ned.c_b_n;
    let (r_eb_e, v_eb_e, c_b_e) = ned_to_ecef(lat, lon, h, &v_eb_n, &c_b_n);
    let mut nav = NavState { r_eb_e, v_eb_e, c_b_e };
    obs.initial(&nav, e0, Some(init));
    let mut res = QuantResiduals::default();
    for k in 1..truth.len() {
        let (z_a, z_g) = draw_imu_noise(rng);
        let meas = imu_model(
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            imu,
            &z_a,
            &z_g,
            &mut res,
        );
        nav = nav_equations_ecef(truth.tau_i[k], &nav, &meas.f_ib_b, &meas.omega_ib_b);
        if let Some(reason) = nav_blown_up(&nav) {
            return RunOutcome::Diverged {
                t: truth.epochs[k].t,
                reason: reason.into(),
            };
        }
        obs.imu_epoch(k, &nav, &truth.epochs[k]);
    }
    RunOutcome::Completed
}

/// P must stay a covariance: finite, symmetric (to the roundoff growth of
/// the reference's non-Joseph update), every 2x2 principal minor positive
/// (|P_ij| < sqrt(P_ii P_jj)), and, where `full`, positive definite
/// (Cholesky of the symmetric part).
pub fn check_covariance_with(p: &Mat15, full: bool) -> Result<(), String> {
    if !p.iter().all(|v| v.is_finite()) {
        return Err("filter covariance is not finite".into());
    }
    for i in 0..15 {
        if p[(i, i)] <= 0.0 {
            return Err(format!("filter variance of state {i} is not positive"));
        }
        for j in 0..i {
            // Squared forms of |P_ij - P_ji| > 1e-6 s and |P_ij| >= s, s = sqrt(P_ii P_jj).
            let s2 = p[(i, i)] * p[(j, j)];
            let asym = p[(i, j)] - p[(j, i)];
            if asym * asym > 1e-12 * s2 {
                return Err(format!("filter covariance lost symmetry at ({i}, {j})"));
            }
            if p[(i, j)] * p[(i, j)] >= s2 {
                return Err(format!(
                    "filter covariance is not positive definite (correlation of states {i}, {j} >= 1)"
                ));
            }
        }
    }
    if full && (0.5 * (p + p.transpose())).cholesky().is_none() {
        return Err("filter covariance is not positive definite".into());
    }
    Ok(())
}

/// The full check of [`check_covariance_with`].
pub fn check_covariance(p: &Mat15) -> Result<(), String> {
    check_covariance_with(p, true)
}

/// The driver runs the full positive-definiteness check every this many
/// filter epochs (and at the last); the cheap checks run at every epoch.
const FULL_CHECK_EVERY: usize = 16;

/// Beyond these the navigation equations are meaningless: a solution
/// 100,000 km from the Earth's centre or moving at 1,000 km/s has blown up.
const MAX_RANGE_M: f64 = 1e8;
const MAX_SPEED_MPS: f64 = 1e6;

/// Why a navigation solution counts as blown up, if it does.
fn nav_blown_up(nav: &NavState) -> Option<&'static str> {
    if !nav
        .r_eb_e
        .iter()
        .chain(nav.v_eb_e.iter())
        .chain(nav.c_b_e.iter())
        .all(|v| v.is_finite())
    {
        Some("navigation solution is not finite")
    } else if nav.r_eb_e.norm() > MAX_RANGE_M || nav.v_eb_e.norm() > MAX_SPEED_MPS {
        Some("navigation solution blew up (|r| > 1e8 m or |v| > 1e6 m/s)")
    } else {
        None
    }
}

/// Configuration of one loosely-coupled run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LcConfig {
    pub imu: ImuErrors,
    pub init: InitErrors,
    pub gnss: GnssConfig,
    pub kf: KfConfig,
}

/// Loosely-coupled INS/GNSS run along `truth` with Groves' full GNSS
/// chain (generator and iterated least squares). Groves'
/// `Loosely_coupled_INS_GNSS`.
pub fn run_lc<R: Rng + ?Sized>(truth: &Truth, cfg: &LcConfig, rng: &mut R, obs: &mut impl Observer) -> RunOutcome {
    let mut gnss = SimulatedGnss::new(cfg.gnss);
    run_lc_with(
        truth,
        &cfg.imu,
        &cfg.init,
        &cfg.kf,
        cfg.gnss.epoch_interval,
        &mut gnss,
        rng,
        obs,
    )
}

/// The loosely-coupled driver with any source of GNSS fixes: covariance
/// propagated only at GNSS epochs, `>=` epoch test, the KF fed this
/// epoch's corrected f_ib_b and the previous epoch's latitude
/// (groves-model.md §8.6).
#[allow(clippy::too_many_arguments)]
pub fn run_lc_with<R: Rng + ?Sized, G: GnssSource>(
    truth: &Truth,
    imu: &ImuErrors,
    init: &InitErrors,
    kf: &KfConfig,
    epoch_interval: f64,
    gnss: &mut G,
    rng: &mut R,
    obs: &mut impl Observer,
) -> RunOutcome {
    let e0 = &truth.epochs[0];
    // t = 0: the first fix (Groves: from the Earth's centre).
    let mut fix = match gnss.initial_fix(truth, rng) {
        Ok(f) => f,
        Err(reason) => return RunOutcome::Diverged { t: e0.t, reason },
    };
    // INS position and velocity from the fix; attitude = truth perturbed (5.109), (5.111),
    // resolved with the fix's latitude and longitude.
    let est0 = ecef_to_ned(&fix.r_ea_e, &fix.v_ea_e, &nalgebra::Matrix3::identity());
    let c_b_n = euler_to_ctm(&-init.delta_eul_nb_n) * e0.ned.c_b_n;
    let (_, _, c_b_e) = ned_to_ecef(est0.lat, est0.lon, est0.h, &est0.v_eb_n, &c_b_n);
    let mut nav = NavState {
        r_eb_e: fix.r_ea_e,
        v_eb_e: fix.v_ea_e,
        c_b_e,
    };
    let mut p = initialize_p_matrix(kf);
    let mut bias = ImuBias::default();
    obs.initial(&nav, e0, None);
    obs.kf_epoch(&KfEpoch {
        k: 0,
        nav: &nav,
        bias: &bias,
        p: &p,
        fix: &fix,
        truth: e0,
    });

    let mut res = QuantResiduals::default();
    let mut time_last_gnss = e0.t;
    let mut kf_epochs = 0usize;
    for k in 1..truth.len() {
        let te = &truth.epochs[k];
        let (z_a, z_g) = draw_imu_noise(rng);
        let raw = imu_model(
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            imu,
            &z_a,
            &z_g,
            &mut res,
        );
        let f_ib_b = raw.f_ib_b - bias.b_a;
        let omega_ib_b = raw.omega_ib_b - bias.b_g;
        let prev = nav;
        nav = nav_equations_ecef(truth.tau_i[k], &prev, &f_ib_b, &omega_ib_b);
        if te.t - time_last_gnss >= epoch_interval {
            let tau_s = te.t - time_last_gnss;
            time_last_gnss = te.t;
            fix = match gnss.fix(truth, k, &fix, rng) {
                Ok(f) => f,
                Err(reason) => return RunOutcome::Diverged { t: te.t, reason },
            };
            // The reference's est_L_b: latitude of the previous epoch's solution.
            let (est_l_b, _, _) = ecef_to_llh(&prev.r_eb_e);
            if lc_kf_epoch(&fix, tau_s, &mut nav, &mut bias, &mut p, &f_ib_b, est_l_b, kf).is_err() {
                return RunOutcome::Diverged {
                    t: te.t,
                    reason: "innovation covariance is singular".into(),
                };
            }
            kf_epochs += 1;
            if let Err(reason) = check_covariance_with(&p, kf_epochs % FULL_CHECK_EVERY == 0 || k + 1 == truth.len()) {
                return RunOutcome::Diverged { t: te.t, reason };
            }
            if let Some(reason) = nav_blown_up(&nav) {
                return RunOutcome::Diverged {
                    t: te.t,
                    reason: reason.into(),
                };
            }
            obs.kf_epoch(&KfEpoch {
                k,
                nav: &nav,
                bias: &bias,
                p: &p,
                fix: &fix,
                truth: te,
            });
        }
        // Blow-ups are caught at filter epochs (above) and here at the end:
        // a non-finite solution stays non-finite until the next check.
        if k + 1 == truth.len()
            && let Some(reason) = nav_blown_up(&nav)
        {
            return RunOutcome::Diverged {
                t: te.t,
                reason: reason.into(),
            };
        }
        obs.imu_epoch(k, &nav, te);
    }
    RunOutcome::Completed
}
