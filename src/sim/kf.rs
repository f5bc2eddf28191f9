//! The 15-state loosely-coupled INS/GNSS Kalman filter epoch, ECEF,
//! closed-loop. Groves' `LC_KF_Epoch` (groves-model.md §8): transition
//! (14.50), system noise (14.82), propagation (3.46), measurement matrix
//! (14.115), gain and update (3.21), (3.24), (3.25), correction (14.7-14.9).
//!
//! States, in Groves' order: attitude error (ECEF), velocity error (ECEF),
//! position error (ECEF), accelerometer bias, gyro bias (body). Errors are
//! INS minus truth.
#![allow(non_snake_case)]

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::sim::earth::{geocentric_radius, gravity_ecef, omega_ie_e};
use crate::sim::frames::skew;
use crate::sim::gnss::GnssFix;
use crate::sim::nav::NavState;

/// State offsets (Groves' order).
pub const ATT: usize = 0;
pub const VEL: usize = 3;
pub const POS: usize = 6;
pub const BA: usize = 9;
pub const BG: usize = 12;
/// Number of states.
pub const N_STATES: usize = 15;

pub type Mat15 = SMatrix<f64, 15, 15>;
pub type Vec15 = SVector<f64, 15>;
type Mat15x6 = SMatrix<f64, 15, 6>;
type Mat6 = SMatrix<f64, 6, 6>;

/// Filter tuning, SI. Names follow Groves' `LC_KF_config`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KfConfig {
    /// Initial attitude uncertainty per axis (rad).
    pub init_att_unc: f64,
    /// Initial velocity uncertainty per axis (m/s).
    pub init_vel_unc: f64,
    /// Initial position uncertainty per axis (m).
    pub init_pos_unc: f64,
    /// Initial accelerometer-bias uncertainty per body axis (m/s^2).
    pub init_b_a_unc: Vector3<f64>,
    /// Initial gyro-bias uncertainty per body axis (rad/s).
    pub init_b_g_unc: Vector3<f64>,
    /// Gyro noise PSD (rad^2/s).
    pub gyro_noise_psd: f64,
    /// Accelerometer noise PSD (m^2/s^3).
    pub accel_noise_psd: f64,
    /// Accelerometer bias random-walk PSD per body axis (m^2/s^5).
    pub accel_bias_psd: Vector3<f64>,
    /// Gyro bias random-walk PSD per body axis (rad^2/s^3).
    pub gyro_bias_psd: Vector3<f64>,
    /// Position measurement SD (m).
    pub pos_meas_sd: f64,
    /// Velocity measurement SD (m/s).
    pub vel_meas_sd: f64,
}

/// Running estimates of the IMU biases, body axes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImuBias {
    pub b_a: Vector3<f64>,
    pub b_g: Vector3<f64>,
}

/// Initial error covariance P0: diagonal, no correlations (Groves'
/// `Initialize_LC_P_matrix`).
pub fn initialize_p_matrix(config: &KfConfig) -> Mat15 {
    let mut p = Mat15::zeros();
    for i in 0..3 {
        p[(ATT + i, ATT + i)] = config.init_att_unc.powi(2);
        p[(VEL + i, VEL + i)] = config.init_vel_unc.powi(2);
        p[(POS + i, POS + i)] = config.init_pos_unc.powi(2);
        p[(BA + i, BA + i)] = config.init_b_a_unc[i].powi(2);
        p[(BG + i, BG + i)] = config.init_b_g_unc[i].powi(2);
    }
    p
}

/// Inverse of a symmetric positive-definite 6 x 6 matrix through its
/// Cholesky factor (None if it is not positive definite).
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
fn inverse_spd6(s: &Mat6) -> Option<Mat6> {
    let mut l = [[0.0f64; 6]; 6];
    for j in 0..6 {
        let mut d = s[(j, j)];
        for k in 0..j {
            d -= l[j][k] * l[j][k];
        }
        if d.is_nan() || d <= 0.0 {
            return None;
        }
        let ljj = d.sqrt();
        l[j][j] = ljj;
        for i in (j + 1)..6 {
            let mut v = s[(i, j)];
            for k in 0..j {
                v -= l[i][k] * l[j][k];
            }
            l[i][j] = v / ljj;
        }
    }
    // inv(L) by forward substitution, then inv(S) = inv(L)' inv(L).
    let mut li = [[0.0f64; 6]; 6];
    for j in 0..6 {
        li[j][j] = 1.0 / l[j][j];
        for i in (j + 1)..6 {
            let mut v = 0.0;
            for k in j..i {
                v -= l[i][k] * li[k][j];
            }
            li[i][j] = v / l[i][i];
        }
    }
    let mut out = Mat6::zeros();
    for i in 0..6 {
        for j in 0..=i {
            let mut v = 0.0;
            for k in i..6 {
                v += li[k][i] * li[k][j];
            }
            out[(i, j)] = v;
            out[(j, i)] = v;
        }
    }
    Some(out)
}

/// Column `dst` of the column-major 15 x 15 `ps` += c * column `src` of `a`.
#[inline(always)]
fn axpy_column(ps: &mut [f64], a: &[f64; N_STATES * N_STATES], dst: usize, src: usize, c: f64) {
    let d = &mut ps[dst * N_STATES..(dst + 1) * N_STATES];
    let s = &a[src * N_STATES..(src + 1) * N_STATES];
    for (x, y) in d.iter_mut().zip(s) {
        *x += c * y;
    }
}

/// The non-identity blocks of Phi - I (Groves (14.50)).
struct Transition {
    aa: Matrix3<f64>,
    ag: Matrix3<f64>,
    va: Matrix3<f64>,
    vv: Matrix3<f64>,
    vp: Matrix3<f64>,
    vb: Matrix3<f64>,
    tau_s: f64,
}

impl Transition {
    /// x <- Phi x for one 15-vector (a column).
    #[inline]
    fn apply(&self, x: &mut [f64]) {
        let v3 = |o: usize| Vector3::new(x[o], x[o + 1], x[o + 2]);
        let (att, vel, pos, ba, bg) = (v3(ATT), v3(VEL), v3(POS), v3(BA), v3(BG));
        let d_att = self.aa * att + self.ag * bg;
        let d_vel = self.va * att + self.vv * vel + self.vp * pos + self.vb * ba;
        for i in 0..3 {
            x[ATT + i] += d_att[i];
            x[VEL + i] += d_vel[i];
            x[POS + i] += self.tau_s * vel[i];
        }
    }
}

/// Why an epoch could not be processed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KfError {
    /// The innovation covariance H P H' + R is not positive definite.
    SingularInnovation,
    /// The propagated covariance is not finite.
    NonFinite,
}

/// One filter epoch: propagate P over `tau_s`, update with the GNSS fix,
/// correct the navigation solution and accumulate the bias estimates.
/// `meas_f_ib_b` is the single current (bias-corrected) IMU sample and
/// `est_l_b_old` the latitude from the previous IMU epoch, as the reference.
/// The argument list mirrors Groves' `LC_KF_Epoch` one for one.
#[allow(clippy::too_many_arguments)]
pub fn lc_kf_epoch(
    gnss: &GnssFix,
    tau_s: f64,
    nav: &mut NavState,
    bias: &mut ImuBias,
    p: &mut Mat15,
    meas_f_ib_b: &Vector3<f64>,
    est_l_b_old: f64,
    config: &KfConfig,
) -> Result<(), KfError> {
    let c_b_e = nav.c_b_e;
    let r = nav.r_eb_e;
    let i3 = Matrix3::identity();

    // 1. Transition matrix, first order. Groves (14.50). Phi = I + D with
    // D non-zero only in these blocks; P is propagated block by block.
    let Omega_ie = skew(&omega_ie_e());
    let d = Transition {
        aa: -Omega_ie * tau_s,
        ag: c_b_e * tau_s,
        va: -tau_s * skew(&(c_b_e * meas_f_ib_b)),
        vv: -2.0 * Omega_ie * tau_s,
        // Groves (14.50) with (2.137): -tau_s 2 g / r_eS * r' / |r|
        vp: (-tau_s * 2.0 * gravity_ecef(&r) / geocentric_radius(est_l_b_old)) * r.transpose() / r.norm(),
        vb: c_b_e * tau_s,
        tau_s,
    };

    // 2. System noise. Groves (14.82)
    let mut q_diag = [0.0; N_STATES];
    for i in 0..3 {
        q_diag[ATT + i] = config.gyro_noise_psd * tau_s;
        q_diag[VEL + i] = config.accel_noise_psd * tau_s;
        q_diag[BA + i] = config.accel_bias_psd[i] * tau_s;
        q_diag[BG + i] = config.gyro_bias_psd[i] * tau_s;
    }

    // 3-4. Propagate: state is zero (closed loop, (3.14)); Groves (3.46)
    // P- = Phi (P+ + Q/2) Phi' + Q/2: A = Phi M (M = P+ + Q/2) column by
    // column, then A Phi' = A + A D' as combinations of A's columns.
    let mut p_prop = *p;
    for i in 0..N_STATES {
        p_prop[(i, i)] += 0.5 * q_diag[i];
    }
    let ps = p_prop.as_mut_slice();
    for col in ps.chunks_exact_mut(N_STATES) {
        d.apply(col);
    }
    let a = *p_prop
        .as_slice()
        .first_chunk::<{ N_STATES * N_STATES }>()
        .expect("15 x 15");
    let ps = p_prop.as_mut_slice();
    // (A D')(:, j) = sum_k A(:, k) D(j, k) over D's non-zero blocks.
    let mut axpy = |dst: usize, src: usize, c: f64| axpy_column(ps, &a, dst, src, c);
    for j in 0..3 {
        for k in 0..3 {
            axpy(ATT + j, ATT + k, d.aa[(j, k)]);
            axpy(ATT + j, BG + k, d.ag[(j, k)]);
            axpy(VEL + j, ATT + k, d.va[(j, k)]);
            axpy(VEL + j, VEL + k, d.vv[(j, k)]);
            axpy(VEL + j, POS + k, d.vp[(j, k)]);
            axpy(VEL + j, BA + k, d.vb[(j, k)]);
        }
        axpy(POS + j, VEL + j, d.tau_s);
    }
    for i in 0..N_STATES {
        p_prop[(i, i)] += 0.5 * q_diag[i];
    }

    // 5-6. H = [0 0 -I3 0 0; 0 -I3 0 0 0] (14.115): P- H' = -W with
    // W = [P-(:, pos) P-(:, vel)], H P- = -V with V = [P-(pos, :); P-(vel, :)],
    // H P- H' = W(sel, :).
    let sel = [POS, POS + 1, POS + 2, VEL, VEL + 1, VEL + 2];
    let mut W = Mat15x6::zeros();
    let mut V = SMatrix::<f64, 6, 15>::zeros();
    for (c, &j) in sel.iter().enumerate() {
        W.column_mut(c).copy_from(&p_prop.column(j));
        V.row_mut(c).copy_from(&p_prop.row(j));
    }
    let mut s = Mat6::zeros();
    for (c, &j) in sel.iter().enumerate() {
        for (r, &i) in sel.iter().enumerate() {
            s[(r, c)] = p_prop[(i, j)];
        }
    }
    for i in 0..3 {
        s[(i, i)] += config.pos_meas_sd.powi(2);
        s[(3 + i, 3 + i)] += config.vel_meas_sd.powi(2);
    }
    // 7. Gain. Groves (3.21): K = P- H' inv(H P- H' + R) = -W inv(S)
    // S is symmetric positive definite: invert through its Cholesky factor
    // (a failure means the filter has lost positive definiteness).
    if !s.iter().all(|v| v.is_finite()) {
        return Err(KfError::NonFinite);
    }
    let s_inv = inverse_spd6(&s).ok_or(KfError::SingularInnovation)?;
    let mut K = Mat15x6::zeros();
    {
        // K = -W S^-1, column by column: K(:, c) = -sum_r W(:, r) S^-1(r, c).
        let (ws, ks, si) = (W.as_slice(), K.as_mut_slice(), s_inv.as_slice());
        for (kc, sc) in ks.chunks_exact_mut(N_STATES).zip(si.chunks_exact(6)) {
            for (wr, &coef) in ws.chunks_exact(N_STATES).zip(sc) {
                for (k, w) in kc.iter_mut().zip(wr) {
                    *k -= w * coef;
                }
            }
        }
    }
    // 8. Innovation. Groves (14.102), zero lever arm.
    let mut delta_z = SVector::<f64, 6>::zeros();
    delta_z.fixed_rows_mut::<3>(0).copy_from(&(gnss.r_ea_e - nav.r_eb_e));
    delta_z.fixed_rows_mut::<3>(3).copy_from(&(gnss.v_ea_e - nav.v_eb_e));
    // 9-10. Update. Groves (3.24), (3.25): P+ = (I - K H) P- = P- + K V
    let x = K * delta_z;
    {
        let ks = K.as_slice();
        let vs = V.as_slice();
        let ps = p_prop.as_mut_slice();
        for (col, vj) in ps.chunks_exact_mut(N_STATES).zip(vs.chunks_exact(6)) {
            for (kc, &v) in ks.chunks_exact(N_STATES).zip(vj) {
                for (x, k) in col.iter_mut().zip(kc) {
                    *x += k * v;
                }
            }
        }
    }
    *p = p_prop;

    // Closed-loop correction. Groves (14.7)-(14.9)
    let dpsi = x.fixed_rows::<3>(ATT).into_owned();
    nav.c_b_e = (i3 - skew(&dpsi)) * c_b_e;
    nav.v_eb_e -= x.fixed_rows::<3>(VEL);
    nav.r_eb_e -= x.fixed_rows::<3>(POS);
    bias.b_a += x.fixed_rows::<3>(BA);
    bias.b_g += x.fixed_rows::<3>(BG);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spd6_inverse_is_an_inverse_and_refuses_indefinite() {
        let a = Mat6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let s = a * a.transpose() + Mat6::identity() * 0.5;
        let inv = inverse_spd6(&s).unwrap();
        assert!((s * inv - Mat6::identity()).amax() < 1e-12);
        let mut bad = s;
        bad[(3, 3)] = -1.0;
        assert!(inverse_spd6(&bad).is_none());
    }
}
