//! The 15-state loosely-coupled INS/GNSS Kalman filter epoch, ECEF,
//! closed-loop. Groves' `LC_KF_Epoch` (groves-model.md §8): transition
//! (14.50), system noise (14.82), propagation (3.46), measurement matrix
//! (14.115), gain and update (3.21), (3.24), (3.25), correction (14.7-14.9).
//!
//! States, in Groves' order: attitude error (ECEF), velocity error (ECEF),
//! position error (ECEF), accelerometer bias, gyro bias (body). Errors are
//! INS minus truth.
//!
//! This file holds the 15-state filter's configuration, P0 and the
//! lockstep kernel's transition and propagation; the measurement update,
//! correction and checks it shares with the richer filters are in
//! [`super::kf_update`], and [`super::kf_ext::lc_kf_epoch_ext`] (nalgebra,
//! the equations as written, for any of the filters) is the reference the
//! kernel is tested against.
#![allow(non_snake_case)]

use nalgebra::{SMatrix, SVector, Vector3};

use crate::sim::earth::{geocentric_radius, gravity_ecef, omega_ie_e};
use crate::sim::frames::skew;
use crate::sim::gnss::GnssFix;
use crate::sim::kf_update::{self, Carried, MeasurementNoise, UpdateScratch};
use crate::sim::lanes::{Aligned, NavLanes, fma, rows_not_lanes};
use crate::sim::nav::NavState;

pub use crate::sim::kf_update::{ATT, BA, BG, KfError, KfInput, POS, VEL};

/// Number of states: Groves' 15 (groves-model.md §8).
pub const N_STATES: usize = 15;

pub type Mat15 = SMatrix<f64, 15, 15>;
pub type Vec15 = SVector<f64, 15>;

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
/// [`crate::sim::lanes`]): P column-major (`p[j][i][l]` is lane l's
/// P(i, j)), and the accumulated bias estimates.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct KfLanes<const L: usize> {
    pub p: [[[f64; L]; N_STATES]; N_STATES],
    pub b_a: [[f64; L]; 3],
    pub b_g: [[f64; L]; 3],
}

impl<const L: usize> KfLanes<L> {
    /// P0 of each lane's configuration, zero bias estimates.
    pub fn new(configs: &[KfConfig; L]) -> Self {
        let mut k = KfLanes {
            p: [[[0.0; L]; N_STATES]; N_STATES],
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
        Mat15::from_fn(|i, j| self.p[j][i][l])
    }

    pub fn set_p(&mut self, l: usize, p: &Mat15) {
        for (v, x) in self.p.as_flattened_mut().iter_mut().zip(p.as_slice()) {
            v[l] = *x;
        }
    }

    /// Lane `l`'s variances, P's diagonal.
    pub fn p_diag(&self, l: usize) -> [f64; N_STATES] {
        std::array::from_fn(|i| self.p[i][i][l])
    }

    /// Whether each lane's P is finite everywhere.
    #[inline(always)]
    pub fn finite_lanes(&self) -> [bool; L] {
        kf_update::finite_lanes(&self.p)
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

/// How often (in filter epochs) the Monte Carlo driver checks that P is
/// positive definite; finiteness is checked at every epoch. Engineering
/// choice (method.md §2, a blow-up is a result): a lost P is caught within
/// 16 filter epochs, at 1/16 of the check's cost.
pub const CHECK_PD_EVERY: usize = 16;

/// 3 x 3 blocks, row-major, one per lane.
pub(crate) type Block<const L: usize> = [[f64; L]; 9];

/// D's non-zero blocks of Groves (14.50), Phi = I + D: attitude-attitude
/// `aa` and velocity-velocity `vv` (the same for every lane), C_b_e tau_s
/// (attitude-gyro bias and velocity-accelerometer bias), velocity-attitude
/// `va` and velocity-position `vp` per lane; position-velocity is tau_s I.
pub(crate) struct Transition<const L: usize> {
    pub aa: [f64; 9],
    pub vv: [f64; 9],
    pub c_tau: Block<L>,
    pub va: Block<L>,
    pub vp: Block<L>,
    pub tau_s: f64,
}

impl<const L: usize> Transition<L> {
    /// Step 1 of the epoch, Groves (14.50), for every filter: the blocks
    /// at each lane's attitude and position over `tau_s`, with the
    /// interval's last specific force and the previous epoch's geocentric
    /// radius (`input`).
    #[inline(always)]
    pub fn new(tau_s: f64, nav: &NavLanes<L>, input: &KfInput<L>) -> Self {
        let c_b_e = &nav.c;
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
        Transition {
            aa,
            vv,
            c_tau,
            va,
            vp,
            tau_s,
        }
    }
}

/// One 15-vector of `p` (entries `p[base + stride * o]`, o = 0..15: a
/// column for stride 1, a row for stride 15) <- Phi times it, in place:
/// Phi = I + D with D's non-zero blocks of Groves (14.50). Only the
/// attitude, velocity and position entries change.
#[inline(always)]
fn apply_transition<const L: usize>(p: &mut [[f64; L]], base: usize, stride: usize, t: &Transition<L>) {
    let Transition {
        aa,
        vv,
        c_tau,
        va,
        vp,
        tau_s,
    } = t;
    let tau_s = *tau_s;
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
    let t = Transition::new(tau_s, nav, input);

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
    let p = kf.p.as_flattened_mut();
    for i in 0..N_STATES {
        rows_not_lanes();
        for l in 0..L {
            p[i * (N_STATES + 1)][l] += q_half[i][l];
        }
    }
    for col in 0..N_STATES {
        rows_not_lanes();
        apply_transition(p, N_STATES * col, 1, &t);
    }
    // Then P- = A Phi': row i of it is Phi times row i of A (as a column),
    // so each row is transformed in place and no copy of A is needed.
    // DEVIATION from Groves (3.46): P- is symmetric, so its lower triangle
    // is mirrored onto the upper (which equals it up to roundoff).
    for row in 0..N_STATES {
        rows_not_lanes();
        apply_transition(p, row, N_STATES, &t);
    }
    kf_update::mirror_lower(&mut kf.p);
    let p = &mut kf.p;
    for i in 0..N_STATES {
        rows_not_lanes();
        for l in 0..L {
            p[i][i][l] += q_half[i][l];
        }
    }

    // 5-10. Measurement, gain, innovation and update (kf_update).
    let mut w = Aligned([[[0.0; L]; N_STATES]; 6]);
    let mut gain = Aligned([[[0.0; L]; N_STATES]; 6]);
    let noise = MeasurementNoise {
        pos_var: config.map(|c| c.pos_meas_sd * c.pos_meas_sd),
        vel_var: config.map(|c| c.vel_meas_sd * c.vel_meas_sd),
    };
    let scratch = UpdateScratch {
        w: &mut w,
        gain: &mut gain,
    };
    let update = kf_update::measurement_update(p, scratch, nav, input, &noise);

    // Closed-loop correction, Groves (14.7)-(14.9); lanes whose update
    // failed keep their navigation state and bias estimates (their P is
    // left as computed: the run has failed).
    kf_update::correct(nav, &c_b_e, (&mut kf.b_a, &mut kf.b_g), &update.x, &update.ok());
    // P+ must stay a covariance: finite, and positive definite (which
    // includes a positive diagonal; it is exactly symmetric, mirrored above).
    let p_finite = kf.finite_lanes();
    // Between the full checks, the necessary condition on the diagonal.
    let p_pd = if input.check_positive_definite {
        let mut lo = Aligned([[[0.0; L]; N_STATES]; N_STATES]);
        kf_update::positive_definite_lanes(&kf.p, &mut lo, Carried::Every)
    } else {
        kf_update::diagonal_admissible(&kf.p, Carried::Every)
    };
    kf_update::outcomes(&update.finite, &update.spd, &p_finite, &p_pd)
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

/// One run's filter state as the one-run epoch takes it (Groves'
/// `LC_KF_Epoch` arguments est_C_b_e, est_v_eb_e, est_r_eb_e, est_IMU_bias
/// and P_matrix): the navigation solution, the bias estimates and P.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KfState {
    pub nav: NavState,
    pub bias: ImuBias,
    pub p: Mat15,
}

/// What one epoch of one run takes besides its state (Groves'
/// `GNSS_r_eb_e`, `GNSS_v_eb_e`, `tor_s`, `meas_f_ib_b`, `est_L_b_old`):
/// the GNSS fix, the interval, the interval's last corrected specific
/// force and the previous IMU epoch's latitude.
#[derive(Clone, Copy, Debug)]
pub struct EpochInput<'a> {
    pub gnss: &'a GnssFix,
    pub tau_s: f64,
    pub meas_f_ib_b: &'a Vector3<f64>,
    pub est_l_b_old: f64,
}

/// One filter epoch of one run: [`lc_kf_epoch_lanes`] with one lane. On an
/// error nothing is changed.
pub fn lc_kf_epoch(state: &mut KfState, input: &EpochInput<'_>, config: &KfConfig) -> Result<(), KfError> {
    let EpochInput {
        gnss,
        tau_s,
        meas_f_ib_b,
        est_l_b_old,
    } = *input;
    let KfState { nav, bias, p } = state;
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
    fn each_lane_of_the_filter_epoch_is_the_one_lane_epoch_bit_for_bit_in_every_simd_copy() {
        // A lane's arithmetic does not depend on the group it runs in (the
        // kernel against the reference epoch: tests/it/kf_terms.rs).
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
                let mut s = KfState {
                    nav: state(l),
                    bias: ImuBias::default(),
                    p: initialize_p_matrix(&config),
                };
                let (gnss, force) = (fix(l), f(l));
                let input = EpochInput {
                    gnss: &gnss,
                    tau_s: 0.5,
                    meas_f_ib_b: &force,
                    est_l_b_old: 0.88,
                };
                for _ in 0..10 {
                    lc_kf_epoch(&mut s, &input, &config).unwrap();
                }
                (s.nav, s.bias, s.p)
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
