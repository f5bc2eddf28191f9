//! The per-IMU-epoch work of `L` independent runs in lockstep, structure
//! of arrays: every quantity is `[f64; L]` (one value per run), so the
//! loops over lanes vectorize and the runs' dependency chains (attitude,
//! velocity -> gravity -> position) overlap instead of waiting on each
//! other. Each lane's arithmetic is the same whatever `L` is, so results
//! do not depend on how runs are grouped; `L = 1` is the scalar driver.
//!
//! The equations are those of [`crate::nav::nav_equations_ecef`] (Groves
//! (2.145), (5.73), (5.75), (5.84), (5.85), (5.36), (5.38)) and
//! [`crate::imu::imu_model`] ((4.16), (4.17)), written out per component.

use nalgebra::{Matrix3, Vector3};

use crate::earth::{J_2, MU, OMEGA_IE, R_0};
use crate::imu::{ImuErrors, ImuSample, QuantResiduals, imu_model};
use crate::kinematics::rotation_coefficients;
use crate::nav::NavState;

/// `L` navigation solutions: r, v (3 x L), C_b_e row-major (9 x L).
#[derive(Clone, Copy, Debug)]
pub struct NavLanes<const L: usize> {
    pub r: [[f64; L]; 3],
    pub v: [[f64; L]; 3],
    pub c: [[f64; L]; 9],
}

impl<const L: usize> NavLanes<L> {
    pub fn from_states(states: &[NavState; L]) -> Self {
        let mut n = NavLanes {
            r: [[0.0; L]; 3],
            v: [[0.0; L]; 3],
            c: [[0.0; L]; 9],
        };
        for (l, s) in states.iter().enumerate() {
            n.set(l, s);
        }
        n
    }

    /// Lane `l` as a [`NavState`].
    pub fn get(&self, l: usize) -> NavState {
        NavState {
            r_eb_e: Vector3::new(self.r[0][l], self.r[1][l], self.r[2][l]),
            v_eb_e: Vector3::new(self.v[0][l], self.v[1][l], self.v[2][l]),
            c_b_e: Matrix3::from_fn(|i, j| self.c[3 * i + j][l]),
        }
    }

    /// Overwrite lane `l`.
    pub fn set(&mut self, l: usize, s: &NavState) {
        for i in 0..3 {
            self.r[i][l] = s.r_eb_e[i];
            self.v[i][l] = s.v_eb_e[i];
            for j in 0..3 {
                self.c[3 * i + j][l] = s.c_b_e[(i, j)];
            }
        }
    }
}

/// Groves' `Nav_equations_ECEF` for `L` runs over the same interval
/// `tau_i`, with per-lane specific force `f` and angular rate `w` (body,
/// bias-corrected).
#[inline]
pub fn nav_equations_lanes<const L: usize>(tau_i: f64, nav: &mut NavLanes<L>, f: &[[f64; L]; 3], w: &[[f64; L]; 3]) {
    let alpha_ie = OMEGA_IE * tau_i;
    let ce = crate::kinematics::c_earth(alpha_ie);
    let (ce0, se0) = (ce[(0, 0)], ce[(0, 1)]);
    let mut m2s = [0.0; L];
    for l in 0..L {
        let (ax, ay, az) = (w[0][l] * tau_i, w[1][l] * tau_i, w[2][l] * tau_i);
        m2s[l] = ax * ax + ay * ay + az * az;
    }
    // Series coefficients for every lane; the closed form where a lane's
    // rotation exceeds the series' range (rare: > 2 rad/s at 100 Hz).
    let mut cs = [[0.0; L]; 3];
    for l in 0..L {
        let (c1, c2, c3) = rotation_coefficients(m2s[l]);
        cs[0][l] = c1;
        cs[1][l] = c2;
        cs[2][l] = c3;
    }
    for l in 0..L {
        let (ax, ay, az) = (w[0][l] * tau_i, w[1][l] * tau_i, w[2][l] * tau_i);
        let (c1, c2, c3, m2) = (cs[0][l], cs[1][l], cs[2][l], m2s[l]);
        // Groves (5.73): C_new_old = I + c1 [a x] + c2 [a x]^2, [a x]^2 = a a' - m2 I
        let n = [
            1.0 + c2 * (ax * ax - m2),
            -c1 * az + c2 * (ax * ay),
            c1 * ay + c2 * (ax * az),
            c1 * az + c2 * (ay * ax),
            1.0 + c2 * (ay * ay - m2),
            -c1 * ax + c2 * (ay * az),
            -c1 * ay + c2 * (az * ax),
            c1 * ax + c2 * (az * ay),
            1.0 + c2 * (az * az - m2),
        ];
        let o = [
            nav.c[0][l],
            nav.c[1][l],
            nav.c[2][l],
            nav.c[3][l],
            nav.c[4][l],
            nav.c[5][l],
            nav.c[6][l],
            nav.c[7][l],
            nav.c[8][l],
        ];
        // T = C_old C_new_old
        let mut t = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                t[3 * i + j] = o[3 * i] * n[j] + o[3 * i + 1] * n[3 + j] + o[3 * i + 2] * n[6 + j];
            }
        }
        // Groves (5.75): C = C_Earth T, C_Earth = [c s 0; -s c 0; 0 0 1] (2.145)
        for j in 0..3 {
            nav.c[j][l] = ce0 * t[j] + se0 * t[3 + j];
            nav.c[3 + j][l] = -se0 * t[j] + ce0 * t[3 + j];
            nav.c[6 + j][l] = t[6 + j];
        }
        // Groves (5.84), (5.85): f_e = C_old (f + c2 a x f + c3 a x (a x f)) - alpha_ie/2 [z x] C_old f
        let (fx, fy, fz) = (f[0][l], f[1][l], f[2][l]);
        let (bx, by, bz) = (ay * fz - az * fy, az * fx - ax * fz, ax * fy - ay * fx);
        let (dx, dy, dz) = (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
        let (gx, gy, gz) = (fx + c2 * bx + c3 * dx, fy + c2 * by + c3 * dy, fz + c2 * bz + c3 * dz);
        let cfx = o[0] * fx + o[1] * fy + o[2] * fz;
        let cfy = o[3] * fx + o[4] * fy + o[5] * fz;
        let fex = o[0] * gx + o[1] * gy + o[2] * gz + 0.5 * alpha_ie * cfy;
        let fey = o[3] * gx + o[4] * gy + o[5] * gz - 0.5 * alpha_ie * cfx;
        let fez = o[6] * gx + o[7] * gy + o[8] * gz;
        // Gravity at the old position, Groves (2.142), (2.133)
        let (rx, ry, rz) = (nav.r[0][l], nav.r[1][l], nav.r[2][l]);
        let mag2 = rx * rx + ry * ry + rz * rz;
        let inv_r = 1.0 / mag2.sqrt();
        let inv_r2 = inv_r * inv_r;
        let z_scale = 5.0 * (rz * rz) * inv_r2;
        let k = 1.5 * J_2 * (R_0 * R_0) * inv_r2;
        let mu_r3 = -MU * inv_r2 * inv_r;
        let w2 = OMEGA_IE * OMEGA_IE;
        let grx = mu_r3 * (rx + k * (1.0 - z_scale) * rx) + w2 * rx;
        let gry = mu_r3 * (ry + k * (1.0 - z_scale) * ry) + w2 * ry;
        let grz = mu_r3 * (rz + k * (3.0 - z_scale) * rz);
        // Groves (5.36) and (5.38)
        let (vx, vy, vz) = (nav.v[0][l], nav.v[1][l], nav.v[2][l]);
        let nvx = vx + tau_i * (fex + grx + 2.0 * OMEGA_IE * vy);
        let nvy = vy + tau_i * (fey + gry - 2.0 * OMEGA_IE * vx);
        let nvz = vz + tau_i * (fez + grz);
        nav.r[0][l] = rx + (nvx + vx) * 0.5 * tau_i;
        nav.r[1][l] = ry + (nvy + vy) * 0.5 * tau_i;
        nav.r[2][l] = rz + (nvz + vz) * 0.5 * tau_i;
        nav.v[0][l] = nvx;
        nav.v[1][l] = nvy;
        nav.v[2][l] = nvz;
    }
}

/// Groves' `IMU_model` for `L` runs sharing the truth (`true_f_ib_b`,
/// `true_omega_ib_b`) with per-lane errors and unit-normal draws.
#[inline]
pub fn imu_model_lanes<const L: usize>(
    tau_i: f64,
    true_f_ib_b: &Vector3<f64>,
    true_omega_ib_b: &Vector3<f64>,
    errors: &[ImuErrors; L],
    z: &[[f64; 6]; L],
    residuals: &mut [QuantResiduals; L],
) -> [ImuSample; L] {
    std::array::from_fn(|l| {
        let z_a = Vector3::new(z[l][0], z[l][1], z[l][2]);
        let z_g = Vector3::new(z[l][3], z[l][4], z[l][5]);
        imu_model(
            tau_i,
            true_f_ib_b,
            true_omega_ib_b,
            &errors[l],
            &z_a,
            &z_g,
            &mut residuals[l],
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nav::nav_equations_ecef;

    #[test]
    fn lanes_match_the_scalar_navigation_equations() {
        let c = crate::frames::euler_to_ctm(&Vector3::new(0.1, -0.2, 2.0)).transpose();
        let s0 = NavState {
            r_eb_e: Vector3::new(4_022_036.9, -120.0, 4_933_552.4),
            v_eb_e: Vector3::new(1.0, 20.0, -0.3),
            c_b_e: crate::frames::c_e_n(0.89, 0.0).transpose() * c,
        };
        let cases = [
            (Vector3::new(0.1, -0.2, -9.8), Vector3::new(0.01, -0.02, 0.3)),
            (Vector3::new(-3.0, 5.0, -12.0), Vector3::new(2.5, 1.0, -1.5)), // beyond the series' range
            (Vector3::new(0.0, 0.0, -9.81), Vector3::zeros()),
        ];
        let mut lanes = NavLanes::<3>::from_states(&[s0; 3]);
        let mut f = [[0.0; 3]; 3];
        let mut w = [[0.0; 3]; 3];
        for (l, (fl, wl)) in cases.iter().enumerate() {
            for i in 0..3 {
                f[i][l] = fl[i];
                w[i][l] = wl[i];
            }
        }
        let mut scalar = [s0; 3];
        for _ in 0..1000 {
            nav_equations_lanes(0.01, &mut lanes, &f, &w);
            for (l, (fl, wl)) in cases.iter().enumerate() {
                scalar[l] = nav_equations_ecef(0.01, &scalar[l], fl, wl);
            }
        }
        for (l, b) in scalar.iter().enumerate() {
            let a = lanes.get(l);
            assert!(
                (a.r_eb_e - b.r_eb_e).norm() < 1e-7,
                "lane {l}: {}",
                (a.r_eb_e - b.r_eb_e).norm()
            );
            assert!((a.v_eb_e - b.v_eb_e).norm() < 1e-9, "lane {l}");
            assert!((a.c_b_e - b.c_b_e).amax() < 1e-12, "lane {l}");
        }
    }
}
