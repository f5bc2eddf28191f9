//! Runs with a richer filter (method.md §1 "Richer filters"), its tuning and what its states
//! make observable: the driver of `L` runs in lockstep
//! ([`crate::sim::ext_lanes`]), with the timing of
//! [`crate::mc::run::run_lc_lanes`] (groves-model.md §8.6). The IMU outputs
//! are corrected for the biases and for the estimated M_a, M_g, G_g; the
//! higher-order transition blocks are summed over each filter interval's
//! IMU steps ([`crate::sim::kf_terms::HigherOrderBlocks`]) and handed to
//! the filter epoch.
//!
//! With no extra uncertainty its runs are the basic engine's to roundoff
//! (tests/it/kf_terms.rs): the basic filter's numbers are the reference
//! the variants are checked against.

use nalgebra::{Matrix3, Vector3};
use rand::Rng;

use crate::mc::gnss_source::GnssSource;
use crate::mc::lockstep::{Drive, Group, ImuStep, LaneFilter, LaneReports, drive_lanes, start_lanes};
use crate::mc::noise::NormalLanes;
use crate::mc::point::{BiasPsdTuning, ErrorSds, tune};
use crate::mc::run_state::{InitErrors, RunOutcome};
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::ext_lanes::{
    HigherOrderBlocksLanes, KfExtLanes, imu_nav_epoch_ext_dispatch, lc_kf_epoch_ext_lanes_dispatch,
};
use crate::sim::gnss::GnssFix;
use crate::sim::imu::ImuErrors;
use crate::sim::kf::{ImuBias, KfConfig, KfError, KfInput};
use crate::sim::kf_ext::{HigherOrderConfig, HigherOrderEstimates};
use crate::sim::kf_terms::FilterVariant;
use crate::sim::lanes::{NavLanes, Simd};
use crate::sim::nav::NavState;

/// What one filter epoch (or t = 0) of lane `lane` of a variant run
/// exposes: its solution and estimates, and its P through [`Self::p`].
#[derive(Clone, Copy)]
pub struct VariantEpoch<'a, const N: usize, const L: usize> {
    /// Truth epoch index (0 for the initial state).
    pub k: usize,
    pub lane: usize,
    pub nav: NavState,
    pub bias: ImuBias,
    pub est: HigherOrderEstimates,
    pub truth: &'a TruthEpoch,
    filter: &'a KfExtLanes<N, L>,
}

impl<const N: usize, const L: usize> VariantEpoch<'_, N, L> {
    /// The lane's P(i, j).
    #[inline]
    pub fn p(&self, i: usize, j: usize) -> f64 {
        self.filter.p_entry(i, j, self.lane)
    }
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

/// One run along `truth` with `cfg.variant`'s filter, N its state count:
/// [`run_lc_variant_lanes`] with one lane. The IMU noise comes from
/// `noise`, the GNSS errors from `rng`, as in a basic single run
/// ([`crate::mc::run::run_lc_with`]).
pub fn run_lc_variant<const N: usize, R: Rng, G: GnssSource>(
    truth: &Truth,
    cfg: &VariantRun<'_>,
    gnss: &mut G,
    noise: &mut NormalLanes<1>,
    rng: &mut R,
    on_epoch: &mut dyn FnMut(&VariantEpoch<'_, N, 1>),
) -> RunOutcome {
    let [outcome] = run_lc_variant_lanes::<N, 1, _, _>(
        truth,
        std::array::from_ref(cfg),
        std::array::from_mut(gnss),
        noise,
        std::array::from_mut(rng),
        &mut |e| on_epoch(e),
    );
    outcome
}

/// The driver of `L` runs of one richer filter in lockstep
/// ([`crate::sim::ext_lanes`]), N its state count: the timing of
/// [`crate::mc::run::run_lc_lanes`] (covariance propagated only at GNSS
/// epochs, `>=` epoch test, the filter fed the interval's last corrected
/// f_ib_b and the previous epoch's geocentric radius; groves-model.md
/// §8.6), the higher-order blocks summed over each interval's IMU steps
/// ([`crate::sim::kf_terms::HigherOrderBlocks`]). Lane l's IMU noise comes
/// from its stream in `noise`, its GNSS errors from `rngs[l]`; its numbers
/// are the same in any group (tests/it/ext_lanes.rs). `on_epoch` sees every
/// lane's t = 0 and each filter epoch it survives.
pub fn run_lc_variant_lanes<const N: usize, const L: usize, R: Rng, G: GnssSource>(
    truth: &Truth,
    cfg: &[VariantRun<'_>; L],
    gnss: &mut [G; L],
    noise: &mut NormalLanes<L>,
    rngs: &mut [R; L],
    on_epoch: &mut dyn FnMut(&VariantEpoch<'_, N, L>),
) -> [RunOutcome; L] {
    let variant = cfg[0].variant;
    assert!(cfg.iter().all(|c| c.variant == variant), "one filter per group");
    let kf: [KfConfig; L] = std::array::from_fn(|l| *cfg[l].kf);
    let ho: [HigherOrderConfig; L] = std::array::from_fn(|l| *cfg[l].ho);
    let start = start_lanes(truth, gnss, rngs, &std::array::from_fn(|l| cfg[l].init));
    let mut filter = VariantLanes {
        kf: KfExtLanes::<N, L>::new(variant, &kf, &ho),
        blocks: HigherOrderBlocksLanes::default(),
        config: &kf,
        ho: &ho,
    };
    let imu: [ImuErrors; L] = std::array::from_fn(|l| *cfg[l].imu);
    let drive = Drive {
        truth,
        epoch_interval: cfg[0].epoch_interval,
        imu: &imu,
    };
    drive_lanes(
        &drive,
        start,
        &mut filter,
        Group { gnss, noise, rngs },
        &mut Epochs(on_epoch),
    )
}

/// A variant run's filter epochs, each handed to the caller as a
/// [`VariantEpoch`] (no IMU epochs).
struct Epochs<'a, const N: usize, const L: usize>(&'a mut dyn for<'f> FnMut(&VariantEpoch<'f, N, L>));

impl<const N: usize, const L: usize> LaneReports<VariantLanes<'_, N, L>> for Epochs<'_, N, L> {
    const WANTS_IMU_EPOCHS: bool = false;

    fn kf_epoch(
        &mut self,
        k: usize,
        lane: usize,
        nav: &NavState,
        f: &VariantLanes<'_, N, L>,
        _: &GnssFix,
        truth: &TruthEpoch,
    ) {
        (self.0)(&VariantEpoch {
            k,
            lane,
            nav: *nav,
            bias: f.kf.est.bias(lane),
            est: f.kf.est.higher_order(lane),
            truth,
            filter: &f.kf,
        });
    }

    fn imu_epoch(&mut self, _: usize, _: usize, _: &NavState, _: &TruthEpoch) {}
}

/// A richer filter of a lockstep group: its state, the higher-order
/// blocks summed over the current filter interval, and its tuning.
struct VariantLanes<'a, const N: usize, const L: usize> {
    kf: KfExtLanes<N, L>,
    blocks: HigherOrderBlocksLanes<L>,
    config: &'a [KfConfig; L],
    ho: &'a [HigherOrderConfig; L],
}

impl<const N: usize, const L: usize> LaneFilter<L> for VariantLanes<'_, N, L> {
    #[inline]
    fn imu_step(&mut self, simd: Simd, s: ImuStep<'_, L>, nav: &mut NavLanes<L>) {
        imu_nav_epoch_ext_dispatch(
            simd,
            s.imu,
            s.tau_i,
            s.true_f_ib_b,
            s.true_omega_ib_b,
            s.z,
            &self.kf.est,
            nav,
            s.f_ib_b,
            s.omega_ib_b,
            &mut self.blocks,
            self.kf.variant(),
        );
    }

    /// The epoch with the interval's blocks, which then start again.
    #[inline]
    fn kf_epoch(
        &mut self,
        simd: Simd,
        tau_s: f64,
        nav: &mut NavLanes<L>,
        input: &KfInput<L>,
    ) -> [Result<(), KfError>; L] {
        let results = lc_kf_epoch_ext_lanes_dispatch(
            simd,
            tau_s,
            nav,
            &mut self.kf,
            input,
            &self.blocks,
            self.config,
            self.ho,
        );
        self.blocks = HigherOrderBlocksLanes::default();
        results
    }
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

/// `variant`'s tuning in the study's spirit (method.md §1 "Richer filters"): the 15 states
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
    // No walk: the extra states constant (a study of what the walk hides).
    let walk = if tuning.extra_walk { 1.0 / tuning.time } else { 0.0 };
    (
        kf,
        HigherOrderConfig {
            init_m_a_unc: 2.0 * m_a,
            init_m_g_unc: 2.0 * m_g,
            init_g_g_unc: 2.0 * g_g,
            m_a_psd: m_a * m_a * walk,
            m_g_psd: m_g * m_g * walk,
            g_g_psd: g_g * g_g * walk,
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

/// The most extra states a variant has (method.md §1 "Richer filters":
/// `full` adds M_a, M_g and G_g, nine elements each).
pub const MAX_EXTRA: usize = 27;

/// The extra states' errors (estimate minus the drawn truth), in state
/// order (M_a's elements, M_g's, then G_g's row by row): the first
/// `variant.n_states() - 15` entries (the rest zero; an array, so that the
/// recorder allocates nothing per epoch).
pub fn extra_errors(variant: FilterVariant, est: &HigherOrderEstimates, imu: &ImuErrors) -> [f64; MAX_EXTRA] {
    let mut x = [0.0; MAX_EXTRA];
    let m = variant.m_elements();
    for (k, &(i, j)) in m.iter().enumerate() {
        x[k] = est.m_a[(i, j)] - imu.m_a[(i, j)];
        x[m.len() + k] = est.m_g[(i, j)] - imu.m_g[(i, j)];
    }
    if variant.estimates_g_dependence() {
        for k in 0..9 {
            x[2 * m.len() + k] = est.g_g[(k / 3, k % 3)] - imu.g_g[(k / 3, k % 3)];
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
