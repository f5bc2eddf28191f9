//! The loosely-coupled filter epoch with the higher-order error states of
//! a [`FilterVariant`] (method.md §1 "Richer filters"), one run, the equations as written with
//! nalgebra: the reference the Monte Carlo's lockstep copy
//! ([`super::ext_lanes`]) is tested against. Groves' `LC_KF_Epoch`
//! (groves-model.md §8) on
//! N = 15 + extra states: the transition (14.50) with the blocks of
//! [`super::kf_terms`], system noise (14.82), propagation (3.46),
//! measurement matrix (14.115), gain and update (3.21), (3.24), (3.25),
//! correction (14.7)-(14.9) and of the estimated M_a, M_g, G_g.
//!
//! States: Groves' 15 (attitude, velocity, position, accelerometer bias,
//! gyro bias), then the estimated elements of M_a, of M_g (in
//! [`FilterVariant::m_elements`] order) and, for `full`, G_g's nine row by
//! row. With every extra state's initial uncertainty and noise zero it is
//! the 15-state epoch ([`super::kf::lc_kf_epoch`]) to roundoff (test).

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use super::earth::{geocentric_radius, gravity_ecef, omega_ie_e};
use super::frames::skew;
use super::kf::{ATT, BA, BG, EpochInput, ImuBias, KfConfig, KfError, POS, VEL};
use super::kf_terms::{FilterVariant, HigherOrderBlocks};
use super::nav::NavState;

/// The extra states' tuning: initial SDs and random-walk PSDs per element.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HigherOrderConfig {
    /// Initial SD of each estimated element of M_a, M_g (unitless) and G_g
    /// (rad s/m).
    pub init_m_a_unc: f64,
    pub init_m_g_unc: f64,
    pub init_g_g_unc: f64,
    /// Random-walk PSDs (1/s, 1/s, rad^2 s/m^2).
    pub m_a_psd: f64,
    pub m_g_psd: f64,
    pub g_g_psd: f64,
}

/// The filter's running estimates of the higher-order errors (zero where
/// the variant does not estimate them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HigherOrderEstimates {
    pub m_a: Matrix3<f64>,
    pub m_g: Matrix3<f64>,
    pub g_g: Matrix3<f64>,
}

impl Default for HigherOrderEstimates {
    fn default() -> Self {
        HigherOrderEstimates {
            m_a: Matrix3::zeros(),
            m_g: Matrix3::zeros(),
            g_g: Matrix3::zeros(),
        }
    }
}

impl HigherOrderEstimates {
    /// The IMU outputs corrected for the estimates, Groves (4.16), (4.17)
    /// inverted to second order, the biases already removed:
    /// f = (I + M_a)^-1 f~ ~ f~ - M_a (f~ - M_a f~), and with
    /// v = omega~ - G_g f, omega = v - M_g (v - M_g v). What is left is of
    /// order M^3 f (3e-5 m/s^2 at 1.5 % and 1 g), where the first order
    /// left M^2 f (2-4e-3 m/s^2, 0.2-0.4 mg), which only the extra states'
    /// random walk absorbed (method.md §1 "Richer filters").
    pub fn correct(&self, f: &Vector3<f64>, omega: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let f_1 = f - self.m_a * f;
        let f_c = f - self.m_a * f_1;
        let v = omega - self.g_g * f_c;
        let w_1 = v - self.m_g * v;
        (f_c, v - self.m_g * w_1)
    }
}

/// Where the extra states start: M_a's, M_g's, G_g's (G_g's only in `full`).
pub fn offsets(variant: FilterVariant) -> (usize, usize, Option<usize>) {
    let m = variant.m_elements().len();
    let ma = 15;
    let mg = ma + m;
    (ma, mg, variant.estimates_g_dependence().then_some(mg + m))
}

/// Initial P: diagonal (Groves' `Initialize_LC_P_matrix` for the 15, the
/// extra states' SDs squared).
pub fn initialize_p_ext<const N: usize>(
    variant: FilterVariant,
    config: &KfConfig,
    ho: &HigherOrderConfig,
) -> SMatrix<f64, N, N> {
    assert_eq!(N, variant.n_states(), "the matrix size is the variant's");
    let mut p = SMatrix::<f64, N, N>::zeros();
    p.fixed_view_mut::<15, 15>(0, 0)
        .copy_from(&super::kf::initialize_p_matrix(config));
    let (ma, mg, gg) = offsets(variant);
    for k in 0..variant.m_elements().len() {
        p[(ma + k, ma + k)] = ho.init_m_a_unc.powi(2);
        p[(mg + k, mg + k)] = ho.init_m_g_unc.powi(2);
    }
    if let Some(gg) = gg {
        for k in 0..9 {
            p[(gg + k, gg + k)] = ho.init_g_g_unc.powi(2);
        }
    }
    p
}

/// One run's state for the reference epoch: the navigation solution, the
/// bias and higher-order estimates, and P over `variant`'s N states.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExtState<const N: usize> {
    pub nav: NavState,
    pub bias: ImuBias,
    pub est: HigherOrderEstimates,
    pub p: SMatrix<f64, N, N>,
}

/// The reference filter epoch of every filter: one run with `variant`'s
/// states (the basic filter's 15 included), in nalgebra, the equations as
/// Groves writes them; the lockstep kernels (`kf::lc_kf_epoch_lanes`,
/// `ext_lanes::lc_kf_epoch_ext_lanes`) are tested against it. `blocks`
/// are the higher-order blocks summed over the interval's IMU steps
/// ([`HigherOrderBlocks`], zero for the basic filter), `input` the fix,
/// the interval, its last corrected specific force and the previous IMU
/// epoch's latitude (as [`super::kf::lc_kf_epoch`]). On an error nothing
/// is changed.
pub fn lc_kf_epoch_ext<const N: usize>(
    variant: FilterVariant,
    state: &mut ExtState<N>,
    input: &EpochInput<'_>,
    blocks: &HigherOrderBlocks,
    config: &KfConfig,
    ho: &HigherOrderConfig,
) -> Result<(), KfError> {
    let EpochInput { gnss, tau_s, .. } = *input;
    let ExtState { nav, bias, est, p } = state;
    assert_eq!(N, variant.n_states(), "the matrix size is the variant's");
    let c_b_e = nav.c_b_e;
    // 1. Transition, first order. Groves (14.50).
    let d = transition(variant, nav, input, blocks);
    // 2. System noise, Groves (14.82), and the extra states' random walks.
    let q = system_noise::<N>(variant, tau_s, config, ho);
    // 3-4. Propagate, Groves (3.46).
    let p_minus = propagate(p, &d, &q);
    let (ma, mg, gg) = offsets(variant);
    // 5. H = [0 0 -I3 0 0 ...; 0 -I3 0 0 0 ...] (14.115), R: P- H' is
    // minus P-'s position and velocity columns, H P- H' their rows of it.
    const MEASURED: [usize; 6] = [POS, POS + 1, POS + 2, VEL, VEL + 1, VEL + 2];
    let pht = SMatrix::<f64, N, 6>::from_fn(|r, c| -p_minus[(r, MEASURED[c])]);
    let mut s = SMatrix::<f64, 6, 6>::from_fn(|a, b| -pht[(MEASURED[a], b)]);
    for i in 0..3 {
        s[(i, i)] += config.pos_meas_sd * config.pos_meas_sd;
        s[(3 + i, 3 + i)] += config.vel_meas_sd * config.vel_meas_sd;
    }
    if !s.iter().all(|x| x.is_finite()) {
        return Err(KfError::NonFinite);
    }
    // 7. Gain, Groves (3.21), through S's Cholesky factor.
    let s_inv = s.cholesky().ok_or(KfError::SingularInnovation)?.inverse();
    let k_gain = pht * s_inv;
    // 8. Innovation, Groves (14.102), zero lever arm.
    let mut dz = SVector::<f64, 6>::zeros();
    for i in 0..3 {
        dz[i] = gnss.r_ea_e[i] - nav.r_eb_e[i];
        dz[3 + i] = gnss.v_ea_e[i] - nav.v_eb_e[i];
    }
    // 9-10. Update, Groves (3.24), (3.25).
    let x = k_gain * dz;
    // (I - K H) P- = P- - K (P- H')', P- symmetric: 6 N^2 operations.
    let mut p_plus = p_minus - k_gain * pht.transpose();
    p_plus = 0.5 * (p_plus + p_plus.transpose());
    if !p_plus.iter().all(|v| v.is_finite()) || !x.iter().all(|v| v.is_finite()) {
        return Err(KfError::NonFinite);
    }
    // Positive definite on the states it carries: a state with no
    // uncertainty (a zero row and column, as an extra state tuned out) is
    // given a unit variance for the test only.
    let mut test = p_plus;
    for i in 0..N {
        if p_plus[(i, i)] == 0.0 && p_plus.row(i).iter().all(|&v| v == 0.0) {
            test[(i, i)] = 1.0;
        }
    }
    if test.cholesky().is_none() {
        return Err(KfError::NotPositiveDefinite);
    }
    // Closed-loop correction, Groves (14.7)-(14.9), and the estimates.
    let dpsi = Vector3::new(x[ATT], x[ATT + 1], x[ATT + 2]);
    nav.c_b_e = (Matrix3::identity() - skew(&dpsi)) * c_b_e;
    for i in 0..3 {
        nav.v_eb_e[i] -= x[VEL + i];
        nav.r_eb_e[i] -= x[POS + i];
        bias.b_a[i] += x[BA + i];
        bias.b_g[i] += x[BG + i];
    }
    for (k, &(i, j)) in variant.m_elements().iter().enumerate() {
        est.m_a[(i, j)] += x[ma + k];
        est.m_g[(i, j)] += x[mg + k];
    }
    if let Some(gg) = gg {
        for k in 0..9 {
            est.g_g[(k / 3, k % 3)] += x[gg + k];
        }
    }
    *p = p_plus;
    Ok(())
}

/// D of Phi = I + D, Groves (14.50), over `input`'s interval, its 9
/// attitude, velocity and position rows (the biases and the higher-order
/// states are random walks, their rows zero), the higher-order columns
/// from the interval's `blocks`.
fn transition<const N: usize>(
    variant: FilterVariant,
    nav: &NavState,
    input: &EpochInput<'_>,
    blocks: &HigherOrderBlocks,
) -> SMatrix<f64, 9, N> {
    let EpochInput {
        tau_s,
        meas_f_ib_b,
        est_l_b_old,
        ..
    } = *input;
    let omega = skew(&omega_ie_e());
    let c_b_e = nav.c_b_e;
    let mut d = SMatrix::<f64, 9, N>::zeros();
    let set = |d: &mut SMatrix<f64, 9, N>, r: usize, c: usize, b: &Matrix3<f64>| {
        for i in 0..3 {
            for j in 0..3 {
                d[(r + i, c + j)] += b[(i, j)];
            }
        }
    };
    set(&mut d, ATT, ATT, &(-omega * tau_s));
    set(&mut d, ATT, BG, &(c_b_e * tau_s));
    set(&mut d, VEL, ATT, &(-tau_s * skew(&(c_b_e * meas_f_ib_b))));
    set(&mut d, VEL, VEL, &(-2.0 * omega * tau_s));
    let r = nav.r_eb_e;
    let g = gravity_ecef(&r);
    // Groves (14.50) with (2.137): -tau_s 2 g / r_eS * r' / |r|
    let vp = (-tau_s * 2.0 / geocentric_radius(est_l_b_old)) * g * r.transpose() / r.norm();
    set(&mut d, VEL, POS, &vp);
    set(&mut d, VEL, BA, &(c_b_e * tau_s));
    set(&mut d, POS, VEL, &(Matrix3::identity() * tau_s));
    // The higher-order columns (kf_terms).
    let (ma, mg, gg) = offsets(variant);
    for (k, &(i, j)) in variant.m_elements().iter().enumerate() {
        for row in 0..3 {
            d[(VEL + row, ma + k)] += blocks.vel_m_a[(row, 3 * i + j)];
            d[(ATT + row, mg + k)] += blocks.att_m_g[(row, 3 * i + j)];
        }
    }
    if let Some(gg) = gg {
        for k in 0..9 {
            for row in 0..3 {
                d[(ATT + row, gg + k)] += blocks.att_g_g[(row, k)];
            }
        }
    }
    d
}

/// The diagonal of Q over `tau_s`: Groves (14.82) for the 15 states, the
/// extra states' random walks.
fn system_noise<const N: usize>(
    variant: FilterVariant,
    tau_s: f64,
    config: &KfConfig,
    ho: &HigherOrderConfig,
) -> SVector<f64, N> {
    let (ma, mg, gg) = offsets(variant);
    let mut q = SVector::<f64, N>::zeros();
    for i in 0..3 {
        q[ATT + i] = config.gyro_noise_psd * tau_s;
        q[VEL + i] = config.accel_noise_psd * tau_s;
        q[BA + i] = config.accel_bias_psd[i] * tau_s;
        q[BG + i] = config.gyro_bias_psd[i] * tau_s;
    }
    for k in 0..variant.m_elements().len() {
        q[ma + k] = ho.m_a_psd * tau_s;
        q[mg + k] = ho.m_g_psd * tau_s;
    }
    if let Some(gg) = gg {
        for k in 0..9 {
            q[gg + k] = ho.g_g_psd * tau_s;
        }
    }
    q
}

/// P- from P+, Groves (3.46): P- = Phi (P+ + Q/2) Phi' + Q/2. With
/// Phi = I + D and M = P+ + Q/2: Phi M Phi' = M + D M + (D M)' + D M D',
/// where D M is 9 x N: 9 N^2 operations instead of 2 N^3.
fn propagate<const N: usize>(
    p: &SMatrix<f64, N, N>,
    d: &SMatrix<f64, 9, N>,
    q: &SVector<f64, N>,
) -> SMatrix<f64, N, N> {
    let d = *d;
    let mut m = *p;
    for i in 0..N {
        m[(i, i)] += 0.5 * q[i];
    }
    let dm = d * m;
    let dmd = dm * d.transpose();
    let mut p_minus = m;
    for i in 0..N {
        p_minus[(i, i)] += 0.5 * q[i];
    }
    for r in 0..9 {
        for c in 0..N {
            p_minus[(r, c)] += dm[(r, c)];
            p_minus[(c, r)] += dm[(r, c)];
        }
        for c in 0..9 {
            p_minus[(r, c)] += dmd[(r, c)];
        }
    }
    p_minus = 0.5 * (p_minus + p_minus.transpose());
    p_minus
}
