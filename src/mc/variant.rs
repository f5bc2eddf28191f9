//! One loosely-coupled run with a richer filter (issue 24; one run at a
//! time, no lockstep copy yet), its tuning and what its states make
//! observable: the single-run driver of [`crate::sim::kf_ext`], with the timing of
//! [`crate::mc::run::run_lc_lanes`] (groves-model.md §8.6). The IMU outputs
//! are corrected for the biases and for the estimated M_a, M_g, G_g; the
//! higher-order transition blocks are summed over each filter interval's
//! IMU steps ([`HigherOrderBlocks`]) and handed to the filter epoch.
//!
//! With no extra uncertainty its runs are the basic engine's to roundoff
//! (tests/it/kf_terms.rs): the basic filter's numbers are the reference
//! the variants are checked against.

use nalgebra::{Matrix3, SMatrix, Vector3};
use rand::Rng;

use crate::mc::gnss_source::GnssSource;
use crate::mc::noise::NormalLanes;
use crate::mc::point::{BiasPsdTuning, ErrorSds, tune};
use crate::mc::run::{InitErrors, RunOutcome, initial_nav, kf_error_reason, nav_blown_up};
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::frames::ecef_to_ned;
use crate::sim::imu::ImuErrors;
use crate::sim::kf::{ImuBias, KfConfig};
use crate::sim::kf_ext::{HigherOrderConfig, HigherOrderEstimates, initialize_p_ext, lc_kf_epoch_ext};
use crate::sim::kf_terms::{FilterVariant, HigherOrderBlocks};
use crate::sim::lanes::{ImuLanes, Simd};
use crate::sim::nav::{NavState, nav_equations_ecef};

/// What one filter epoch (or t = 0) of a variant run exposes.
#[derive(Clone, Copy, Debug)]
pub struct VariantEpoch<'a, const N: usize> {
    /// Truth epoch index (0 for the initial state).
    pub k: usize,
    pub nav: &'a NavState,
    pub bias: &'a ImuBias,
    pub est: &'a HigherOrderEstimates,
    pub p: &'a SMatrix<f64, N, N>,
    pub truth: &'a TruthEpoch,
}

/// The configuration of one variant run.
#[derive(Clone, Copy, Debug)]
pub struct VariantRun<'a> {
    pub variant: FilterVariant,
    pub imu: &'a ImuErrors,
    pub init: &'a InitErrors,
    pub kf: &'a KfConfig,
    pub ho: &'a HigherOrderConfig,
    pub epoch_interval: f64,
}

/// One run along `truth` with `cfg.variant`'s filter, N its state count.
/// The IMU noise comes from `noise`, the GNSS errors from `rng`, as in a
/// basic single run ([`crate::mc::run::run_lc_with`]).
pub fn run_lc_variant<const N: usize, R: Rng, G: GnssSource>(
    truth: &Truth,
    cfg: &VariantRun<'_>,
    gnss: &mut G,
    noise: &mut NormalLanes<1>,
    rng: &mut R,
    on_epoch: &mut dyn FnMut(&VariantEpoch<'_, N>),
) -> RunOutcome {
    let e0 = &truth.epochs[0];
    let mut fix = match gnss.initial_fix(truth, rng) {
        Ok(f) => f,
        Err(reason) => return RunOutcome::Diverged { t: e0.t, reason },
    };
    let mut nav = initial_nav(&fix, cfg.init, e0);
    let mut bias = ImuBias::default();
    let mut est = HigherOrderEstimates::default();
    let mut p = initialize_p_ext::<N>(cfg.variant, cfg.kf, cfg.ho);
    on_epoch(&VariantEpoch {
        k: 0,
        nav: &nav,
        bias: &bias,
        est: &est,
        p: &p,
        truth: e0,
    });
    let mut imu = ImuLanes::new(&[*cfg.imu]);
    let simd = Simd::detect();
    let mut blocks = HigherOrderBlocks::default();
    let mut time_last_gnss = e0.t;
    let (mut f, mut w) = ([[0.0; 1]; 3], [[0.0; 1]; 3]);
    for k in 1..truth.len() {
        let t_k = truth.t[k];
        let z = noise.epoch(simd);
        let prev_r = nav.r_eb_e;
        imu.sample(
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            z,
            &mut f,
            &mut w,
        );
        let f_b = Vector3::new(f[0][0], f[1][0], f[2][0]) - bias.b_a;
        let w_b = Vector3::new(w[0][0], w[1][0], w[2][0]) - bias.b_g;
        let (f_ib_b, omega_ib_b) = est.correct(&f_b, &w_b);
        let old_c = nav.c_b_e;
        nav = nav_equations_ecef(truth.tau_i[k], &nav, &f_ib_b, &omega_ib_b);
        blocks.add_for(
            cfg.variant,
            truth.tau_i[k],
            &(0.5 * (old_c + nav.c_b_e)),
            &f_ib_b,
            &omega_ib_b,
        );
        if t_k - time_last_gnss >= cfg.epoch_interval {
            let te = &truth.epochs[k];
            let tau_s = t_k - time_last_gnss;
            time_last_gnss = t_k;
            fix = match gnss.fix(truth, k, &fix, rng) {
                Ok(x) => x,
                Err(reason) => return RunOutcome::Diverged { t: te.t, reason },
            };
            // The previous IMU epoch's latitude (the reference's est_L_b).
            let lat_old = ecef_to_ned(&prev_r, &Vector3::zeros(), &Matrix3::identity()).lat;
            let result = lc_kf_epoch_ext::<N>(
                cfg.variant,
                &fix,
                tau_s,
                &mut nav,
                &mut bias,
                &mut est,
                &mut p,
                &f_ib_b,
                lat_old,
                &blocks,
                cfg.kf,
                cfg.ho,
            );
            blocks = HigherOrderBlocks::default();
            if let Some(reason) = result.err().map(kf_error_reason).or_else(|| nav_blown_up(&nav)) {
                return RunOutcome::Diverged {
                    t: te.t,
                    reason: reason.into(),
                };
            }
            on_epoch(&VariantEpoch {
                k,
                nav: &nav,
                bias: &bias,
                est: &est,
                p: &p,
                truth: te,
            });
        }
    }
    if let Some(reason) = nav_blown_up(&nav) {
        return RunOutcome::Diverged {
            t: truth.t[truth.len() - 1],
            reason: reason.into(),
        };
    }
    RunOutcome::Completed
}

/// The SDs as the 15-state part of `variant`'s filter sees them: the
/// higher-order errors it estimates set to zero, so that the basic
/// tuning's shares for them (method.md §1, eqs. (2)-(3) of the study: the
/// bias-state RSS and the extra noise) are dropped and only those it does
/// not estimate remain.
pub fn unestimated(sds: &ErrorSds, variant: FilterVariant) -> ErrorSds {
    let mut s = *sds;
    if !variant.m_elements().is_empty() {
        s.accel_ho.scale_factor = 0.0;
        s.gyro_ho.scale_factor = 0.0;
    }
    if variant.m_elements().len() == 9 {
        s.accel_ho.cross_axis = 0.0;
        s.gyro_ho.cross_axis = 0.0;
    }
    if variant.estimates_g_dependence() {
        s.gyro_ho.g_sensitivity = 0.0;
    }
    s
}

/// `variant`'s tuning in the study's spirit (issue 24 §1): the 15 states
/// tuned by the basic rule on [`unestimated`] SDs; each extra state's
/// initial SD twice the drawn SD (the factor the attitude's P0 takes, method.md
/// §1) and a random walk of SD^2 / T_b, as the designer's rule gives the
/// biases (T_b the tuning's). An element of M takes the larger of the
/// scale-factor and cross-axis SDs where both are estimated.
pub fn variant_tuning(
    sds: &ErrorSds,
    stats: &crate::motion::stats::MotionStats,
    tuning: &BiasPsdTuning,
    variant: FilterVariant,
) -> (KfConfig, HigherOrderConfig) {
    let kf = tune(&unestimated(sds, variant), stats, tuning);
    let (a, g) = (&sds.accel_ho, &sds.gyro_ho);
    let (m_a, m_g) = if variant.m_elements().len() == 9 {
        (a.scale_factor.max(a.cross_axis), g.scale_factor.max(g.cross_axis))
    } else {
        (a.scale_factor, g.scale_factor)
    };
    let g_g = if variant.estimates_g_dependence() {
        g.g_sensitivity
    } else {
        0.0
    };
    let t_b = tuning.time;
    (
        kf,
        HigherOrderConfig {
            init_m_a_unc: 2.0 * m_a,
            init_m_g_unc: 2.0 * m_g,
            init_g_g_unc: 2.0 * g_g,
            m_a_psd: m_a * m_a / t_b,
            m_g_psd: m_g * m_g / t_b,
            g_g_psd: g_g * g_g / t_b,
        },
    )
}

/// The part of the drawn M_a, M_g, G_g a variant does not estimate: what
/// its bias states absorb, so that their truth is the effective bias of
/// method.md §2 over that part only.
pub fn unestimated_part(imu: &ImuErrors, variant: FilterVariant) -> (Matrix3<f64>, Matrix3<f64>, Matrix3<f64>) {
    let mut m_a = imu.m_a;
    let mut m_g = imu.m_g;
    for &(i, j) in variant.m_elements() {
        m_a[(i, j)] = 0.0;
        m_g[(i, j)] = 0.0;
    }
    let g_g = if variant.estimates_g_dependence() {
        Matrix3::zeros()
    } else {
        imu.g_g
    };
    (m_a, m_g, g_g)
}

/// The extra states' errors (estimate minus the drawn truth), in state
/// order (M_a's elements, M_g's, then G_g's row by row).
pub fn extra_errors(variant: FilterVariant, est: &HigherOrderEstimates, imu: &ImuErrors) -> Vec<f64> {
    let mut x = Vec::with_capacity(variant.n_states() - 15);
    for &(i, j) in variant.m_elements() {
        x.push(est.m_a[(i, j)] - imu.m_a[(i, j)]);
    }
    for &(i, j) in variant.m_elements() {
        x.push(est.m_g[(i, j)] - imu.m_g[(i, j)]);
    }
    if variant.estimates_g_dependence() {
        for k in 0..9 {
            x.push(est.g_g[(k / 3, k % 3)] - imu.g_g[(k / 3, k % 3)]);
        }
    }
    x
}

/// What the motion lets the filter know of each bias (docs/method.md §1
/// "Richer filters", "What the motion makes observable"): per axis the
/// error the IMU output carries at the motion's mean specific force f̄
/// and angular rate w̄, b_a + M_a f̄ for the accelerometer and
/// b_g + M_g w̄ + G_g f̄ for the gyro, over the elements `variant`
/// estimates, as weights on the state vector: six rows (ba_x.., bg_x..)
/// of (state index, weight). With no extra states each row is its bias
/// state alone, and the combination is the basic filter's effective bias
/// (method.md §2).
pub fn combination_weights(
    variant: FilterVariant,
    f_mean: &Vector3<f64>,
    w_mean: &Vector3<f64>,
) -> [Vec<(usize, f64)>; 6] {
    let (ma, mg, gg) = crate::sim::kf_ext::offsets(variant);
    std::array::from_fn(|r| {
        let (axis, gyro) = (r % 3, r >= 3);
        let mut row = vec![(crate::sim::kf::BA + r, 1.0)];
        for (k, &(i, j)) in variant.m_elements().iter().enumerate() {
            if i == axis {
                row.push(if gyro { (mg + k, w_mean[j]) } else { (ma + k, f_mean[j]) });
            }
        }
        if let (Some(gg), true) = (gg, gyro) {
            for j in 0..3 {
                row.push((gg + 3 * axis + j, f_mean[j]));
            }
        }
        row
    })
}
