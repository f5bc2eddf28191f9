//! What every run driver shares: the initialization errors, the INS
//! solution at t = 0 from the first fix, and how a run ends and why
//! ([`RunOutcome`]: a blow-up or a failed filter epoch is a result, never
//! a panic).

use crate::motion::truth::TruthEpoch;
use crate::sim::frames::{ecef_to_ned, euler_to_ctm, ned_to_ecef};
use crate::sim::gnss::GnssFix;
use crate::sim::kf::KfError;
use crate::sim::nav::NavState;
use nalgebra::Vector3;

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

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// Reached the end of the profile.
    Completed,
    /// The numbers blew up or the GNSS solution failed at time `t`.
    Diverged { t: f64, reason: String },
}

/// Beyond these the navigation equations are meaningless: a solution
/// 100,000 km from the Earth's centre or moving at 1,000 km/s has blown up.
/// Engineering choice (method.md §2, a blow-up is a result).
const MAX_RANGE_M: f64 = 1e8;
const MAX_SPEED_MPS: f64 = 1e6;

/// Why a navigation solution counts as blown up, if it does.
pub(crate) fn nav_blown_up(nav: &NavState) -> Option<&'static str> {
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

/// Why a filter epoch failed, as a diverged run's reason.
pub(crate) fn kf_error_reason(e: KfError) -> &'static str {
    match e {
        KfError::NonFinite => "filter covariance is not finite",
        KfError::SingularInnovation => "innovation covariance is not positive definite",
        KfError::NotPositiveDefinite => "filter covariance is not positive definite",
    }
}

/// The INS solution at t = 0 of a loosely-coupled run: position and
/// velocity from the first fix, attitude the truth's perturbed (5.109),
/// (5.111), resolved with the fix's latitude and longitude.
pub(crate) fn initial_nav(fix: &GnssFix, init: &InitErrors, e0: &TruthEpoch) -> NavState {
    let est0 = ecef_to_ned(&fix.r_ea_e, &fix.v_ea_e, &nalgebra::Matrix3::identity());
    let c_b_n = euler_to_ctm(&-init.delta_eul_nb_n) * e0.ned.c_b_n;
    let (_, _, c_b_e) = ned_to_ecef(est0.lat, est0.lon, est0.h, &est0.v_eb_n, &c_b_n);
    NavState {
        r_eb_e: fix.r_ea_e,
        v_eb_e: fix.v_ea_e,
        c_b_e,
    }
}
