//! The 15-state loosely-coupled INS/GNSS Kalman filter epoch, ECEF,
//! closed-loop. Groves' `LC_KF_Epoch` (groves-model.md §8): transition
//! (14.50), system noise (14.82), propagation (3.46), measurement matrix
//! (14.115), gain and update (3.21), (3.24), (3.25), correction (14.7-14.9).
//!
//! States, in Groves' order: attitude error (ECEF), velocity error (ECEF),
//! position error (ECEF), accelerometer bias, gyro bias (body). Errors are
//! INS minus truth.
//!
//! Over 500 lines on purpose: one step of Groves' code (`LC_KF_Epoch`),
//! its equations in his order, so that the file reads against the book
//! and groves-model.md §8.
#![allow(non_snake_case)]

use nalgebra::{SMatrix, SVector, Vector3};

use crate::sim::earth::{geocentric_radius, gravity_ecef, omega_ie_e};
use crate::sim::frames::skew;
use crate::sim::gnss::GnssFix;
use crate::sim::lanes::{Aligned, NavLanes, fma, rows_not_lanes};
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
#[cfg(test)]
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

/// The filter state of `L` runs in lockstep, structure of arrays (as
/// [`crate::sim::lanes`]): P column-major (`p[i + 15 j][l]`), and the
/// accumulated bias estimates.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct KfLanes<const L: usize> {
    pub p: [[f64; L]; N_STATES * N_STATES],
    pub b_a: [[f64; L]; 3],
    pub b_g: [[f64; L]; 3],
}

impl<const L: usize> KfLanes<L> {
    /// P0 of each lane's configuration, zero bias estimates.
    pub fn new(configs: &[KfConfig; L]) -> Self {
        let mut k = KfLanes {
            p: [[0.0; L]; N_STATES * N_STATES],
            b_a: [[0.0; L]; 3],
            b_g: [[0.0; L]; 3],
        };
        for (l, c) in configs.iter().enumerate() {
            k.set_p(l, &initialize_p_matrix(c));
        }
        k
    }

    /// Lane `l`'s P.
    pub fn p(&self, l: usize) -> Mat15 {
        Mat15::from_fn(|i, j| self.p[i + N_STATES * j][l])
    }

    pub fn set_p(&mut self, l: usize, p: &Mat15) {
        for (v, x) in self.p.iter_mut().zip(p.as_slice()) {
            v[l] = *x;
        }
    }

    /// Lane `l`'s variances, P's diagonal.
    pub fn p_diag(&self, l: usize) -> [f64; N_STATES] {
        std::array::from_fn(|i| self.p[i * (N_STATES + 1)][l])
    }

    /// Whether each lane's P is finite everywhere (all lanes in one pass,
    /// without branches: x * 0 is 0 for a finite x and NaN otherwise).
    #[inline(always)]
    pub fn finite_lanes(&self) -> [bool; L] {
        let mut acc = [0.0f64; L];
        for v in &self.p {
            rows_not_lanes();
            for l in 0..L {
                acc[l] += v[l] * 0.0;
            }
        }
        acc.map(|a| a == 0.0)
    }

    /// Lane `l`'s bias estimates.
    pub fn bias(&self, l: usize) -> ImuBias {
        ImuBias {
            b_a: Vector3::new(self.b_a[0][l], self.b_a[1][l], self.b_a[2][l]),
            b_g: Vector3::new(self.b_g[0][l], self.b_g[1][l], self.b_g[2][l]),
        }
    }

    pub fn set_bias(&mut self, l: usize, b: &ImuBias) {
        for i in 0..3 {
            self.b_a[i][l] = b.b_a[i];
            self.b_g[i][l] = b.b_g[i];
        }
    }
}

/// What one filter epoch takes besides the state, per lane: the GNSS fix,
/// the single current (bias-corrected) specific force and the latitude of
/// the previous IMU epoch's solution (as the reference).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct KfInput<const L: usize> {
    pub r_ea_e: [[f64; L]; 3],
    pub v_ea_e: [[f64; L]; 3],
    pub meas_f_ib_b: [[f64; L]; 3],
    /// Geocentric radius at the surface (Groves (2.137)) at the latitude
    /// of the previous IMU epoch's solution (the reference's est_L_b), m.
    pub est_r_es_old: [f64; L],
    /// Whether to check that the updated P is still positive definite (a
    /// 15 x 15 Cholesky per lane, a third of the epoch's cost: the driver
    /// asks every [`CHECK_PD_EVERY`] epochs and at the last); otherwise only
    /// its diagonal is checked positive.
    pub check_positive_definite: bool,
}

/// How often (in filter epochs) the Monte Carlo driver checks that P is
/// positive definite; finiteness is checked at every epoch. Engineering
/// choice (method.md §2, a blow-up is a result): a lost P is caught within
/// 16 filter epochs, at 1/16 of the check's cost.
pub const CHECK_PD_EVERY: usize = 16;

/// 3 x 3 blocks, row-major, one per lane.
type Block<const L: usize> = [[f64; L]; 9];

/// One 15-vector of `p` (entries `p[base + stride * o]`, o = 0..15: a
/// column for stride 1, a row for stride 15) <- Phi times it, in place:
/// Phi = I + D with D's non-zero blocks of Groves (14.50). Only the
/// attitude, velocity and position entries change.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn apply_transition<const L: usize>(
    p: &mut [[f64; L]],
    base: usize,
    stride: usize,
    aa: &[f64; 9],
    vv: &[f64; 9],
    c_tau: &Block<L>,
    va: &Block<L>,
    vp: &Block<L>,
    tau_s: f64,
) {
    let at = |o: usize| base + stride * o;
    for l in 0..L {
        let v3 = |o: usize| [p[at(o)][l], p[at(o + 1)][l], p[at(o + 2)][l]];
        let (att, vel, pos, ba, bg) = (v3(ATT), v3(VEL), v3(POS), v3(BA), v3(BG));
        for i in 0..3 {
            let r = 3 * i;
            // Row r of each block times its part of x, fused into the sum.
            let dot = |acc: f64, m: [f64; 3], v: [f64; 3]| fma(m[0], v[0], fma(m[1], v[1], fma(m[2], v[2], acc)));
            let lane = |b: &Block<L>| [b[r][l], b[r + 1][l], b[r + 2][l]];
            let row = |m: &[f64; 9]| [m[r], m[r + 1], m[r + 2]];
            let d_att = dot(dot(0.0, lane(c_tau), bg), row(aa), att);
            let d_vel = dot(
                dot(dot(dot(0.0, lane(c_tau), ba), lane(vp), pos), row(vv), vel),
                lane(va),
                att,
            );
            p[at(ATT + i)][l] += d_att;
            p[at(VEL + i)][l] += d_vel;
            p[at(POS + i)][l] = fma(tau_s, vel[i], p[at(POS + i)][l]);
        }
    }
}

/// Copy the lower triangle of the column-major 15 x 15 `p` onto its upper.
#[inline(always)]
fn mirror_lower<const L: usize>(p: &mut [[f64; L]]) {
    for j in 0..N_STATES {
        for i in (j + 1)..N_STATES {
            rows_not_lanes();
            p[j + N_STATES * i] = p[i + N_STATES * j];
        }
    }
}

/// The inverse of each lane's symmetric positive-definite 6 x 6 `s`
/// (column-major) through its Cholesky factor; `ok[l]` false where lane
/// l's is not positive definite.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
pub(crate) fn inverse_spd6_lanes<const L: usize>(s: &[[f64; L]; 36], ok: &mut [bool; L]) -> [[f64; L]; 36] {
    let mut lo = [[[0.0f64; L]; 6]; 6];
    for j in 0..6 {
        let mut d = s[j + 6 * j];
        for k in 0..j {
            for l in 0..L {
                d[l] = fma(-lo[j][k][l], lo[j][k][l], d[l]);
            }
        }
        let mut ljj = [0.0; L];
        for l in 0..L {
            // A lane that is not positive definite carries on with 1 (its
            // result is discarded), so it cannot disturb the others.
            let good = d[l] > 0.0;
            ok[l] &= good;
            ljj[l] = if good { d[l].sqrt() } else { 1.0 };
        }
        lo[j][j] = ljj;
        for i in (j + 1)..6 {
            let mut v = s[i + 6 * j];
            for k in 0..j {
                for l in 0..L {
                    v[l] = fma(-lo[i][k][l], lo[j][k][l], v[l]);
                }
            }
            for l in 0..L {
                lo[i][j][l] = v[l] / ljj[l];
            }
        }
    }
    // inv(L) by forward substitution, then inv(S) = inv(L)' inv(L).
    let mut li = [[[0.0f64; L]; 6]; 6];
    for j in 0..6 {
        for l in 0..L {
            li[j][j][l] = 1.0 / lo[j][j][l];
        }
        for i in (j + 1)..6 {
            let mut v = [0.0; L];
            for k in j..i {
                for l in 0..L {
                    v[l] = fma(-lo[i][k][l], li[k][j][l], v[l]);
                }
            }
            for l in 0..L {
                li[i][j][l] = v[l] / lo[i][i][l];
            }
        }
    }
    let mut out = [[0.0; L]; 36];
    for i in 0..6 {
        for j in 0..=i {
            let mut v = [0.0; L];
            for k in i..6 {
                for l in 0..L {
                    v[l] = fma(li[k][i][l], li[k][j][l], v[l]);
                }
            }
            out[i + 6 * j] = v;
            out[j + 6 * i] = v;
        }
    }
    out
}

/// Whether each lane's symmetric 15 x 15 `p` (column-major) is positive
/// definite: its Cholesky factorization succeeds with every pivot > 0
/// (false for NaN too). All lanes at once; a failing lane carries on with
/// pivot 1, so it cannot disturb the others.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
fn positive_definite_lanes<const L: usize>(p: &[[f64; L]; N_STATES * N_STATES]) -> [bool; L] {
    // Row i of the factor, packed: lo[i (i + 1) / 2 + j] for j <= i.
    let tri = |i: usize, j: usize| i * (i + 1) / 2 + j;
    let mut lo = Aligned([[0.0f64; L]; N_STATES * (N_STATES + 1) / 2]);
    let mut ok = [true; L];
    for j in 0..N_STATES {
        let mut d = p[j + N_STATES * j];
        for k in 0..j {
            rows_not_lanes();
            for l in 0..L {
                d[l] = fma(-lo[tri(j, k)][l], lo[tri(j, k)][l], d[l]);
            }
        }
        let mut inv = [0.0; L];
        for l in 0..L {
            let good = d[l] > 0.0;
            ok[l] &= good;
            let ljj = if good { d[l].sqrt() } else { 1.0 };
            lo[tri(j, j)][l] = ljj;
            inv[l] = 1.0 / ljj;
        }
        for i in (j + 1)..N_STATES {
            rows_not_lanes();
            let mut v = p[i + N_STATES * j];
            for k in 0..j {
                rows_not_lanes();
                for l in 0..L {
                    v[l] = fma(-lo[tri(i, k)][l], lo[tri(j, k)][l], v[l]);
                }
            }
            for l in 0..L {
                lo[tri(i, j)][l] = v[l] * inv[l];
            }
        }
    }
    ok
}

/// One filter epoch of `L` runs in lockstep over the same `tau_s`:
/// propagate P, update with each lane's GNSS fix, correct each lane's
/// navigation solution (closed loop) and accumulate its bias estimates.
/// Each lane's arithmetic is the same whatever `L` is. A lane whose
/// innovation covariance is not finite or not positive definite gets its
/// error and keeps its navigation state and bias estimates (its P is left
/// as computed: the run has failed); so does a lane whose updated P is not
/// finite or not positive definite (after its correction; the latter is
/// checked where `input` asks).
#[inline(always)]
pub fn lc_kf_epoch_lanes<const L: usize>(
    tau_s: f64,
    nav: &mut NavLanes<L>,
    kf: &mut KfLanes<L>,
    input: &KfInput<L>,
    config: &[KfConfig; L],
) -> [Result<(), KfError>; L] {
    let c_b_e = nav.c;

    // 1. Transition matrix, first order. Groves (14.50). Phi = I + D with
    // D non-zero only in these blocks; P is propagated block by block.
    let omega = skew(&omega_ie_e());
    let aa: [f64; 9] = std::array::from_fn(|k| -omega[(k / 3, k % 3)] * tau_s);
    let vv: [f64; 9] = std::array::from_fn(|k| -2.0 * omega[(k / 3, k % 3)] * tau_s);
    // C_b_e tau_s: both the attitude-gyro-bias and velocity-accel-bias blocks.
    let c_tau: Block<L> = std::array::from_fn(|k| std::array::from_fn(|l| c_b_e[k][l] * tau_s));
    let mut va: Block<L> = [[0.0; L]; 9];
    let mut vp: Block<L> = [[0.0; L]; 9];
    for l in 0..L {
        let f = &input.meas_f_ib_b;
        // -tau_s [C_b_e f x]
        let cf: [f64; 3] = std::array::from_fn(|i| {
            c_b_e[3 * i][l] * f[0][l] + c_b_e[3 * i + 1][l] * f[1][l] + c_b_e[3 * i + 2][l] * f[2][l]
        });
        let sk = [0.0, -cf[2], cf[1], cf[2], 0.0, -cf[0], -cf[1], cf[0], 0.0];
        for k in 0..9 {
            va[k][l] = -tau_s * sk[k];
        }
        // Groves (14.50) with (2.137): -tau_s 2 g / r_eS * r' / |r|
        let r = Vector3::new(nav.r[0][l], nav.r[1][l], nav.r[2][l]);
        let g = gravity_ecef(&r);
        let res = input.est_r_es_old[l];
        let norm = r.norm();
        for i in 0..3 {
            let a = -tau_s * 2.0 * g[i] / res;
            for j in 0..3 {
                vp[3 * i + j][l] = a * r[j] / norm;
            }
        }
    }

    // 2. System noise. Groves (14.82)
    let mut q_half = Aligned([[0.0; L]; N_STATES]);
    for (l, c) in config.iter().enumerate() {
        for i in 0..3 {
            q_half[ATT + i][l] = 0.5 * (c.gyro_noise_psd * tau_s);
            q_half[VEL + i][l] = 0.5 * (c.accel_noise_psd * tau_s);
            q_half[BA + i][l] = 0.5 * (c.accel_bias_psd[i] * tau_s);
            q_half[BG + i][l] = 0.5 * (c.gyro_bias_psd[i] * tau_s);
        }
    }

    // 3-4. Propagate: state is zero (closed loop, (3.14)); Groves (3.46)
    // P- = Phi (P+ + Q/2) Phi' + Q/2: A = Phi M (M = P+ + Q/2) column by
    // column, in place.
    let p = &mut kf.p;
    for i in 0..N_STATES {
        rows_not_lanes();
        for l in 0..L {
            p[i * (N_STATES + 1)][l] += q_half[i][l];
        }
    }
    for col in 0..N_STATES {
        rows_not_lanes();
        apply_transition(p, N_STATES * col, 1, &aa, &vv, &c_tau, &va, &vp, tau_s);
    }
    // Then P- = A Phi': row i of it is Phi times row i of A (as a column),
    // so each row is transformed in place and no copy of A is needed.
    // DEVIATION from Groves (3.46): P- is symmetric, so its lower triangle
    // is mirrored onto the upper (which equals it up to roundoff).
    for row in 0..N_STATES {
        rows_not_lanes();
        apply_transition(p, row, N_STATES, &aa, &vv, &c_tau, &va, &vp, tau_s);
    }
    mirror_lower(p);
    for i in 0..N_STATES {
        rows_not_lanes();
        for l in 0..L {
            p[i * (N_STATES + 1)][l] += q_half[i][l];
        }
    }

    // 5-6. H = [0 0 -I3 0 0; 0 -I3 0 0 0] (14.115): P- H' = -W with
    // W = [P-(:, pos) P-(:, vel)], H P- = -V with V = [P-(pos, :); P-(vel, :)],
    // H P- H' + R = W(sel, :) + R.
    let sel = [POS, POS + 1, POS + 2, VEL, VEL + 1, VEL + 2];
    // P- is symmetric (mirrored above), so V = W'.
    let w: Aligned<[[[f64; L]; N_STATES]; 6]> = Aligned(std::array::from_fn(|c| {
        std::array::from_fn(|i| p[i + N_STATES * sel[c]])
    }));
    let v = &*w;
    let mut s = Aligned([[0.0; L]; 36]);
    for (c, wc) in w.iter().enumerate() {
        for (r, &i) in sel.iter().enumerate() {
            s[r + 6 * c] = wc[i];
        }
    }
    for i in 0..3 {
        for (l, cfg) in config.iter().enumerate() {
            s[i * 7][l] += cfg.pos_meas_sd * cfg.pos_meas_sd;
            s[(3 + i) * 7][l] += cfg.vel_meas_sd * cfg.vel_meas_sd;
        }
    }
    // 7. Gain. Groves (3.21): K = P- H' inv(H P- H' + R) = -W inv(S)
    // S is symmetric positive definite: invert through its Cholesky factor
    // (a failure means the filter has lost positive definiteness).
    let mut finite = [true; L];
    for x in s.iter() {
        rows_not_lanes();
        for l in 0..L {
            finite[l] &= x[l].is_finite();
        }
    }
    let mut spd = finite;
    let s_inv = inverse_spd6_lanes(&s, &mut spd);
    // K(:, c) = -sum_r W(:, r) S^-1(r, c).
    let mut gain = Aligned([[[0.0; L]; N_STATES]; 6]);
    for (c, kc) in gain.iter_mut().enumerate() {
        for (r, wr) in w.iter().enumerate() {
            let coef = s_inv[r + 6 * c];
            for (k, wi) in kc.iter_mut().zip(wr) {
                rows_not_lanes();
                for l in 0..L {
                    k[l] = fma(-wi[l], coef[l], k[l]);
                }
            }
        }
    }
    // 8. Innovation. Groves (14.102), zero lever arm.
    let dz: [[f64; L]; 6] = std::array::from_fn(|c| {
        std::array::from_fn(|l| {
            if c < 3 {
                input.r_ea_e[c][l] - nav.r[c][l]
            } else {
                input.v_ea_e[c - 3][l] - nav.v[c - 3][l]
            }
        })
    });
    // 9-10. Update. Groves (3.24), (3.25): x = K dz; P+ = (I - K H) P- = P- + K V
    let mut x = Aligned([[0.0; L]; N_STATES]);
    for (kc, dzc) in gain.iter().zip(&dz) {
        for (xi, ki) in x.iter_mut().zip(kc) {
            rows_not_lanes();
            for l in 0..L {
                xi[l] = fma(ki[l], dzc[l], xi[l]);
            }
        }
    }
    // DEVIATION from Groves (3.25): P+ is symmetric, so only its lower
    // triangle is computed and mirrored (half the work; the reference's
    // product differs from its own transpose by roundoff only).
    for (j, col) in p.chunks_exact_mut(N_STATES).enumerate() {
        for (kc, vc) in gain.iter().zip(v) {
            let vj = vc[j];
            for (pi, ki) in col[j..].iter_mut().zip(&kc[j..]) {
                rows_not_lanes();
                for l in 0..L {
                    pi[l] = fma(ki[l], vj[l], pi[l]);
                }
            }
        }
    }
    mirror_lower(p);

    // Closed-loop correction. Groves (14.7)-(14.9); lanes whose update
    // failed keep their navigation state and bias estimates (their P is
    // left as computed: the run has failed).
    let ok: [bool; L] = std::array::from_fn(|l| finite[l] && spd[l]);
    for l in 0..L {
        if !ok[l] {
            continue;
        }
        let (d0, d1, d2) = (x[ATT][l], x[ATT + 1][l], x[ATT + 2][l]);
        // I - [dpsi x]
        let m = [1.0, d2, -d1, -d2, 1.0, d0, d1, -d0, 1.0];
        for i in 0..3 {
            for j in 0..3 {
                nav.c[3 * i + j][l] =
                    m[3 * i] * c_b_e[j][l] + m[3 * i + 1] * c_b_e[3 + j][l] + m[3 * i + 2] * c_b_e[6 + j][l];
            }
            nav.v[i][l] -= x[VEL + i][l];
            nav.r[i][l] -= x[POS + i][l];
            kf.b_a[i][l] += x[BA + i][l];
            kf.b_g[i][l] += x[BG + i][l];
        }
    }
    // P+ must stay a covariance: finite, and positive definite (which
    // includes a positive diagonal; it is exactly symmetric, mirrored above).
    let p_finite = kf.finite_lanes();
    // Between the full checks, the necessary condition: a positive diagonal.
    let p_pd = if input.check_positive_definite {
        positive_definite_lanes(&kf.p)
    } else {
        std::array::from_fn(|l| (0..N_STATES).all(|i| kf.p[i * (N_STATES + 1)][l] > 0.0))
    };
    std::array::from_fn(|l| {
        if !finite[l] || !p_finite[l] {
            Err(KfError::NonFinite)
        } else if !spd[l] {
            Err(KfError::SingularInnovation)
        } else if !p_pd[l] {
            Err(KfError::NotPositiveDefinite)
        } else {
            Ok(())
        }
    })
}

crate::sim::lanes::simd_copies! {
    /// [`lc_kf_epoch_lanes`] through the copy for `simd`.
    pub fn lc_kf_epoch_lanes_dispatch<const L: usize>(
        tau_s: f64,
        nav: &mut NavLanes<L>,
        kf: &mut KfLanes<L>,
        input: &KfInput<L>,
        config: &[KfConfig; L],
    ) -> [Result<(), KfError>; L] => lc_kf_epoch_lanes
}

/// Why an epoch could not be processed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KfError {
    /// The innovation covariance H P H' + R is not positive definite.
    SingularInnovation,
    /// The propagated covariance, or the updated one, is not finite.
    NonFinite,
    /// The updated covariance is not positive definite.
    NotPositiveDefinite,
}

/// One filter epoch of one run: [`lc_kf_epoch_lanes`] with one lane. The
/// argument list mirrors Groves' `LC_KF_Epoch` one for one; on an error
/// nothing is changed.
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
    let mut lanes = NavLanes::from_states(&[*nav]);
    let mut kf = KfLanes::new(&[*config]);
    kf.set_p(0, p);
    kf.set_bias(0, bias);
    let input = KfInput {
        r_ea_e: gnss.r_ea_e.map(|x| [x]).into(),
        v_ea_e: gnss.v_ea_e.map(|x| [x]).into(),
        meas_f_ib_b: meas_f_ib_b.map(|x| [x]).into(),
        est_r_es_old: [geocentric_radius(est_l_b_old)],
        check_positive_definite: true,
    };
    let [result] = lc_kf_epoch_lanes_dispatch(
        crate::sim::lanes::Simd::detect(),
        tau_s,
        &mut lanes,
        &mut kf,
        &input,
        &[*config],
    );
    result?;
    *nav = lanes.get(0);
    *bias = kf.bias(0);
    *p = kf.p(0);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spd6_inverse_is_an_inverse_and_refuses_indefinite() {
        let a = Mat6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let s = a * a.transpose() + Mat6::identity() * 0.5;
        let mut bad = s;
        bad[(3, 3)] = -1.0;
        // Lane 0 good, lane 1 indefinite: each lane on its own.
        let lanes: [[f64; 2]; 36] = std::array::from_fn(|k| [s.as_slice()[k], bad.as_slice()[k]]);
        let mut ok = [true; 2];
        let inv = inverse_spd6_lanes(&lanes, &mut ok);
        assert_eq!(ok, [true, false]);
        let inv0 = Mat6::from_fn(|i, j| inv[i + 6 * j][0]);
        assert!((s * inv0 - Mat6::identity()).amax() < 1e-12);
    }

    #[test]
    fn positive_definiteness_agrees_with_nalgebras_cholesky_lane_by_lane() {
        // A well-conditioned SPD matrix; one made indefinite by subtracting
        // v v' just past the point where it stops being PD (v' inv(M) v = 1);
        // the first with a NaN pair; the identity.
        let a = Mat15::from_fn(|i, j| (((i * 7 + j * 3) % 11) as f64 - 5.0) / 5.0);
        let good = a * a.transpose() + Mat15::identity() * 0.1;
        let v = SVector::<f64, 15>::from_fn(|i, _| 1.0 + i as f64 * 0.1);
        let lambda = (v.transpose() * good.try_inverse().unwrap() * v)[0];
        let indefinite = good - v * v.transpose() * (1.01 / lambda);
        let mut nan = good;
        nan[(4, 2)] = f64::NAN;
        nan[(2, 4)] = f64::NAN;
        let cases = [good, indefinite, nan, Mat15::identity()];
        let lanes: [[f64; 4]; N_STATES * N_STATES] = std::array::from_fn(|k| cases.map(|m| m.as_slice()[k]));
        let got = positive_definite_lanes(&lanes);
        let want = cases.map(|m| m.cholesky().is_some() && m.iter().all(|x| x.is_finite()));
        assert_eq!(want, [true, false, false, true], "the cases are what they claim");
        assert_eq!(got, want);
    }

    #[test]
    fn each_lane_of_the_filter_epoch_is_the_single_run_epoch_for_every_simd_copy() {
        use crate::sim::lanes::Simd;
        let config = KfConfig {
            init_att_unc: 0.02,
            init_vel_unc: 0.2,
            init_pos_unc: 5.0,
            init_b_a_unc: Vector3::new(0.01, 0.02, 0.03),
            init_b_g_unc: Vector3::repeat(1e-4),
            gyro_noise_psd: 1e-10,
            accel_noise_psd: 1e-6,
            accel_bias_psd: Vector3::new(1e-7, 2e-7, 3e-7),
            gyro_bias_psd: Vector3::repeat(2e-12),
            pos_meas_sd: 2.5,
            vel_meas_sd: 0.1,
        };
        let c = crate::sim::frames::c_e_n(0.88, -0.06).transpose();
        let state = |l: usize| NavState {
            r_eb_e: Vector3::new(3_980_000.0 + 10.0 * l as f64, -250_000.0, 4_970_000.0),
            v_eb_e: Vector3::new(1.0, 20.0 - l as f64, -0.3),
            c_b_e: c,
        };
        let fix = |l: usize| GnssFix {
            r_ea_e: state(l).r_eb_e + Vector3::new(1.0, -2.0, 0.5 * l as f64),
            v_ea_e: state(l).v_eb_e + Vector3::new(0.01, 0.02, -0.03),
            clock: [0.0; 2],
        };
        let f = |l: usize| Vector3::new(0.1 * l as f64, -0.2, -9.8);
        // Single runs, ten epochs each.
        let singles: Vec<(NavState, ImuBias, Mat15)> = (0..4)
            .map(|l| {
                let (mut n, mut b, mut p) = (state(l), ImuBias::default(), initialize_p_matrix(&config));
                for _ in 0..10 {
                    lc_kf_epoch(&fix(l), 0.5, &mut n, &mut b, &mut p, &f(l), 0.88, &config).unwrap();
                }
                (n, b, p)
            })
            .collect();
        for simd in Simd::available() {
            let mut nav = NavLanes::<4>::from_states(&std::array::from_fn(state));
            let mut kf = KfLanes::new(&[config; 4]);
            let fx: [GnssFix; 4] = std::array::from_fn(fix);
            let input = KfInput {
                r_ea_e: std::array::from_fn(|i| std::array::from_fn(|l| fx[l].r_ea_e[i])),
                v_ea_e: std::array::from_fn(|i| std::array::from_fn(|l| fx[l].v_ea_e[i])),
                meas_f_ib_b: std::array::from_fn(|i| std::array::from_fn(|l| f(l)[i])),
                est_r_es_old: [geocentric_radius(0.88); 4],
                check_positive_definite: true,
            };
            for _ in 0..10 {
                let r = lc_kf_epoch_lanes_dispatch(simd, 0.5, &mut nav, &mut kf, &input, &[config; 4]);
                assert!(r.iter().all(|x| x.is_ok()));
            }
            for (l, (n, b, p)) in singles.iter().enumerate() {
                assert_eq!(nav.get(l), *n, "{simd:?} lane {l}");
                assert_eq!(kf.bias(l), *b, "{simd:?} lane {l}");
                assert_eq!(kf.p(l), *p, "{simd:?} lane {l}");
            }
        }
    }
}
