//! Precise ECEF inertial navigation equations, one IMU interval at a time.
//! Groves' `Nav_equations_ECEF` (groves-model.md §6): (2.145), (5.73),
//! (5.75), (5.84), (5.85), (5.36), (5.38).

use nalgebra::{Matrix3, Vector3};

use crate::earth::{OMEGA_IE, gravity_ecef, omega_ie_e};
use crate::frames::skew;
use crate::kinematics::{ave_c_b_e, c_earth};

/// An ECEF navigation solution: position, velocity, body-to-ECEF attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavState {
    pub r_eb_e: Vector3<f64>,
    pub v_eb_e: Vector3<f64>,
    pub c_b_e: Matrix3<f64>,
}

/// Advance `old` over `tau_i` with the (bias-corrected) mean specific force
/// `f_ib_b` and angular rate `omega_ib_b`, both held over the interval.
pub fn nav_equations_ecef(tau_i: f64, old: &NavState, f_ib_b: &Vector3<f64>, omega_ib_b: &Vector3<f64>) -> NavState {
    let alpha_ie = OMEGA_IE * tau_i;
    let alpha_ib_b = omega_ib_b * tau_i;
    let mag_alpha = alpha_ib_b.norm();
    let a = skew(&alpha_ib_b);
    // Groves (5.73): exact Rodrigues attitude increment.
    let c_new_old = if mag_alpha > 1e-8 {
        Matrix3::identity()
            + mag_alpha.sin() / mag_alpha * a
            + (1.0 - mag_alpha.cos()) / (mag_alpha * mag_alpha) * (a * a)
    } else {
        Matrix3::identity() + a
    };
    // Groves (5.75), with the Earth-rotation matrix of (2.145).
    let c_b_e = c_earth(alpha_ie) * old.c_b_e * c_new_old;
    // Groves (5.84), (5.85): specific force frame transformation.
    let f_ib_e = ave_c_b_e(&old.c_b_e, &alpha_ib_b, alpha_ie) * f_ib_b;
    // Groves (5.36): velocity, gravity at the old position, Coriolis from the old velocity.
    let v_eb_e = old.v_eb_e + tau_i * (f_ib_e + gravity_ecef(&old.r_eb_e) - 2.0 * skew(&omega_ie_e()) * old.v_eb_e);
    // Groves (5.38): trapezoidal position update.
    let r_eb_e = old.r_eb_e + (v_eb_e + old.v_eb_e) * 0.5 * tau_i;
    NavState { r_eb_e, v_eb_e, c_b_e }
}
