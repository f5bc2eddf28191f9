//! The truth trajectory in the form the simulation consumes: every epoch
//! in NED and ECEF, and the true IMU kinematics of every interval.
//!
//! Computed once per profile and shared read-only by every run (nothing
//! here depends on the IMU or the random draws).

use nalgebra::{Matrix3, Vector3};

use crate::motion::profile::Profile;
use crate::sim::frames::{NedSolution, euler_to_ctm, ned_to_ecef};
use crate::sim::kinematics::kinematics_ecef;
use crate::sim::nav::NavState;

/// One truth epoch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TruthEpoch {
    pub t: f64,
    pub ned: NedSolution,
    pub nav: NavState,
}

/// Precomputed truth: epochs and, for every k >= 1, the interval
/// tau_i = t_k - t_{k-1} with the true mean f_ib_b and omega_ib_b over it
/// (index 0 holds zeros).
#[derive(Clone, Debug)]
pub struct Truth {
    pub epochs: Vec<TruthEpoch>,
    /// The epochs' times again, side by side: the run drivers read one per
    /// IMU epoch, and a stream of them stays in cache where the records
    /// would not.
    pub t: Vec<f64>,
    pub tau_i: Vec<f64>,
    pub f_ib_b: Vec<Vector3<f64>>,
    pub omega_ib_b: Vec<Vector3<f64>>,
}

impl Truth {
    /// Convert every profile row to ECEF and derive the kinematics
    /// (Groves' `Kinematics_ECEF`).
    pub fn from_profile(profile: &Profile) -> Truth {
        use rayon::prelude::*;
        let n = profile.rows.len();
        // Each epoch, and each pair of neighbours, on its own: computed in
        // parallel, identical at any thread count.
        let epochs: Vec<TruthEpoch> = profile
            .rows
            .par_iter()
            .map(|row| {
                // Groves (2.22): C_b_n = Euler_to_CTM(eul)'
                let c_b_n: Matrix3<f64> = euler_to_ctm(&row.eul_nb).transpose();
                let (r_eb_e, v_eb_e, c_b_e) = ned_to_ecef(row.lat, row.lon, row.h, &row.v_eb_n, &c_b_n);
                TruthEpoch {
                    t: row.t,
                    ned: NedSolution {
                        lat: row.lat,
                        lon: row.lon,
                        h: row.h,
                        v_eb_n: row.v_eb_n,
                        c_b_n,
                    },
                    nav: NavState { r_eb_e, v_eb_e, c_b_e },
                }
            })
            .collect();
        let kinematics: Vec<(f64, Vector3<f64>, Vector3<f64>)> = (0..n)
            .into_par_iter()
            .map(|k| {
                if k == 0 {
                    return (0.0, Vector3::zeros(), Vector3::zeros());
                }
                let (old, new) = (&epochs[k - 1].nav, &epochs[k].nav);
                let tau = epochs[k].t - epochs[k - 1].t;
                let (f, w) = kinematics_ecef(tau, &new.c_b_e, &old.c_b_e, &new.v_eb_e, &old.v_eb_e, &old.r_eb_e);
                (tau, f, w)
            })
            .collect();
        let tau_i = kinematics.iter().map(|k| k.0).collect();
        let f_ib_b = kinematics.iter().map(|k| k.1).collect();
        let omega_ib_b = kinematics.iter().map(|k| k.2).collect();
        Truth {
            t: epochs.iter().map(|e| e.t).collect(),
            epochs,
            tau_i,
            f_ib_b,
            omega_ib_b,
        }
    }

    /// Number of epochs.
    pub fn len(&self) -> usize {
        self.epochs.len()
    }

    /// True if there are no epochs.
    pub fn is_empty(&self) -> bool {
        self.epochs.is_empty()
    }
}
