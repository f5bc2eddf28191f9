//! Precise ECEF inertial navigation equations, one IMU interval at a time.
//! Groves' `Nav_equations_ECEF` (groves-model.md §6): (2.145), (5.73),
//! (5.75), (5.84), (5.85), (5.36), (5.38).

use nalgebra::{Matrix3, Vector3};

use crate::sim::earth::{OMEGA_IE, gravity_ecef};
use crate::sim::frames::skew;
use crate::sim::kinematics::{c_earth, rotation_coefficients};

/// An ECEF navigation solution: position, velocity, body-to-ECEF attitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavState {
    pub r_eb_e: Vector3<f64>,
    pub v_eb_e: Vector3<f64>,
    pub c_b_e: Matrix3<f64>,
}

/// Advance `old` over `tau_i` with the (bias-corrected) mean specific force
/// `f_ib_b` and angular rate `omega_ib_b`, both held over the interval.
#[inline]
pub fn nav_equations_ecef(tau_i: f64, old: &NavState, f_ib_b: &Vector3<f64>, omega_ib_b: &Vector3<f64>) -> NavState {
    let alpha_ie = OMEGA_IE * tau_i;
    let alpha_ib_b = omega_ib_b * tau_i;
    let (c1, c2, c3) = rotation_coefficients(alpha_ib_b.norm_squared());
    let a = skew(&alpha_ib_b);
    let a2 = a * a;
    // Groves (5.73): exact Rodrigues attitude increment.
    let c_new_old = Matrix3::identity() + c1 * a + c2 * a2;
    // Groves (5.75), with the Earth-rotation matrix of (2.145).
    let c_b_e = c_earth(alpha_ie) * (old.c_b_e * c_new_old);
    // Groves (5.84), (5.85): f_ib_e = ave_C_b_e f_ib_b, applied to the vector:
    // C_old (f + c2 alpha x f + c3 alpha x (alpha x f)) - alpha_ie/2 [z x] C_old f.
    let axf = alpha_ib_b.cross(f_ib_b);
    let f_body = f_ib_b + c2 * axf + c3 * alpha_ib_b.cross(&axf);
    let c_f = old.c_b_e * f_ib_b;
    let f_ib_e = old.c_b_e * f_body - 0.5 * alpha_ie * Vector3::new(-c_f.y, c_f.x, 0.0);
    // Groves (5.36): velocity, gravity at the old position, Coriolis from the old velocity.
    let coriolis = 2.0 * OMEGA_IE * Vector3::new(-old.v_eb_e.y, old.v_eb_e.x, 0.0);
    let v_eb_e = old.v_eb_e + tau_i * (f_ib_e + gravity_ecef(&old.r_eb_e) - coriolis);
    // Groves (5.38): trapezoidal position update.
    let r_eb_e = old.r_eb_e + (v_eb_e + old.v_eb_e) * 0.5 * tau_i;
    NavState { r_eb_e, v_eb_e, c_b_e }
}
