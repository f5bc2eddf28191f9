//! The run drivers: one IMU flown along a truth trajectory, either
//! unaided (Groves' `Inertial_navigation_ECEF`) or integrated with GNSS in
//! the loosely-coupled filter (Groves' `Loosely_coupled_INS_GNSS`),
//! with the book's timing (groves-model.md §8.6).
//!
//! What a run produces is handed to an [`Observer`] as it happens, so
//! trace files, Monte Carlo statistics and tests each take what they need
//! without the driver storing anything. A run whose numbers blow up, or
//! whose GNSS solution fails, ends with [`RunOutcome::Diverged`]: a result,
//! never a panic.

use rand::Rng;

use crate::mc::gnss_source::{GnssSource, SimulatedGnss};
pub use crate::mc::lockstep::Group;
use crate::mc::lockstep::{BasicLanes, Drive, LaneReports, drive_lanes, start_lanes};
use crate::mc::noise::NormalLanes;
use crate::mc::run_state::nav_blown_up;
pub use crate::mc::run_state::{InitErrors, RunOutcome};
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::earth::radii_of_curvature;
use crate::sim::frames::{euler_to_ctm, ned_to_ecef};
use crate::sim::gnss::{GnssConfig, GnssFix};
use crate::sim::imu::{ImuErrors, QuantResiduals, draw_imu_noise, imu_model};
use crate::sim::kf::{ImuBias, KfConfig, KfLanes, Mat15};
use crate::sim::nav::{NavState, nav_equations_ecef};

/// Everything one filter epoch (or the initial state at t = 0) exposes.
#[derive(Clone, Copy, Debug)]
pub struct KfEpoch<'a> {
    /// Truth epoch index (0 for the initial state).
    pub k: usize,
    pub nav: &'a NavState,
    pub bias: &'a ImuBias,
    /// The filter's variances, P's diagonal.
    pub p_diag: &'a [f64; 15],
    /// The whole P, for observers that ask ([`Observer::WANTS_COVARIANCE`]).
    pub p: Option<&'a Mat15>,
    pub fix: &'a GnssFix,
    pub truth: &'a TruthEpoch,
}

/// Receives a run's results as they are produced. Every method has an
/// empty default.
pub trait Observer {
    /// Whether [`Observer::imu_epoch`] wants calls (building a solution per
    /// IMU epoch costs time the Monte Carlo engine does not spend).
    const WANTS_IMU_EPOCHS: bool = true;
    /// Whether [`KfEpoch::p`] should carry the whole covariance.
    const WANTS_COVARIANCE: bool = false;
    /// The solution at t = 0. In INS mode `init` carries the initialization
    /// errors, which the reference records instead of computing them.
    fn initial(&mut self, _nav: &NavState, _truth: &TruthEpoch, _init: Option<&InitErrors>) {}
    /// The solution after IMU epoch `k` (after any filter correction).
    fn imu_epoch(&mut self, _k: usize, _nav: &NavState, _truth: &TruthEpoch) {}
    /// The filter state at t = 0 (`k == 0`) and after every filter update.
    fn kf_epoch(&mut self, _e: &KfEpoch<'_>) {}
}

/// An observer that records nothing.
impl Observer for () {
    const WANTS_IMU_EPOCHS: bool = false;
}

impl<O: Observer> Observer for &mut O {
    const WANTS_IMU_EPOCHS: bool = O::WANTS_IMU_EPOCHS;
    const WANTS_COVARIANCE: bool = O::WANTS_COVARIANCE;
    fn initial(&mut self, nav: &NavState, truth: &TruthEpoch, init: Option<&InitErrors>) {
        (**self).initial(nav, truth, init)
    }
    fn imu_epoch(&mut self, k: usize, nav: &NavState, truth: &TruthEpoch) {
        (**self).imu_epoch(k, nav, truth)
    }
    fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
        (**self).kf_epoch(e)
    }
}

/// Unaided INS run along `truth`. Groves' `Inertial_navigation_ECEF`.
pub fn run_ins<R: Rng + ?Sized>(
    truth: &Truth,
    imu: &ImuErrors,
    init: &InitErrors,
    rng: &mut R,
    obs: &mut impl Observer,
) -> RunOutcome {
    let e0 = &truth.epochs[0];
    // Groves' Initialize_NED: R_N, R_E at the true latitude.
    let (r_n, r_e) = radii_of_curvature(e0.ned.lat);
    let lat = e0.ned.lat + init.delta_r_eb_n.x / (r_n + e0.ned.h);
    let lon = e0.ned.lon + init.delta_r_eb_n.y / ((r_e + e0.ned.h) * e0.ned.lat.cos());
    let h = e0.ned.h - init.delta_r_eb_n.z;
    let v_eb_n = e0.ned.v_eb_n + init.delta_v_eb_n;
    // Groves (5.109), (5.111): C_b_n,est = Euler_to_CTM(-delta) C_b_n,true
    let c_b_n = euler_to_ctm(&-init.delta_eul_nb_n) * e0.ned.c_b_n;
    let (r_eb_e, v_eb_e, c_b_e) = ned_to_ecef(lat, lon, h, &v_eb_n, &c_b_n);
    let mut nav = NavState { r_eb_e, v_eb_e, c_b_e };
    obs.initial(&nav, e0, Some(init));
    let mut res = QuantResiduals::default();
    for k in 1..truth.len() {
        let (z_a, z_g) = draw_imu_noise(rng);
        let meas = imu_model(
            truth.tau_i[k],
            &truth.f_ib_b[k],
            &truth.omega_ib_b[k],
            imu,
            &z_a,
            &z_g,
            &mut res,
        );
        nav = nav_equations_ecef(truth.tau_i[k], &nav, &meas.f_ib_b, &meas.omega_ib_b);
        if let Some(reason) = nav_blown_up(&nav) {
            return RunOutcome::Diverged {
                t: truth.epochs[k].t,
                reason: reason.into(),
            };
        }
        obs.imu_epoch(k, &nav, &truth.epochs[k]);
    }
    RunOutcome::Completed
}

/// P must stay a covariance: finite with a positive diagonal, symmetric
/// (to the roundoff growth of the reference's non-Joseph update), every
/// 2x2 principal minor positive (|P_ij| < sqrt(P_ii P_jj)) and positive
/// definite (Cholesky of the symmetric part). The Monte Carlo driver
/// checks the same inside the filter epoch, across lanes; this is the
/// one-matrix form for observers and tests.
pub fn check_covariance(p: &Mat15) -> Result<(), String> {
    let ps = p.as_slice(); // column-major
    if !ps.iter().all(|v| v.is_finite()) {
        return Err("filter covariance is not finite".into());
    }
    let diag: [f64; 15] = std::array::from_fn(|i| ps[i * 16]);
    if let Some(i) = diag.iter().position(|&d| d <= 0.0) {
        return Err(format!("filter variance of state {i} is not positive"));
    }
    for j in 0..15 {
        for i in (j + 1)..15 {
            // Squared forms of |P_ij - P_ji| > 1e-6 s and |P_ij| >= s, s = sqrt(P_ii P_jj).
            let (pij, pji) = (ps[j * 15 + i], ps[i * 15 + j]);
            let s2 = diag[i] * diag[j];
            let asym = pij - pji;
            if asym * asym > 1e-12 * s2 {
                return Err(format!("filter covariance lost symmetry at ({i}, {j})"));
            }
            if pij * pij >= s2 {
                return Err(format!(
                    "filter covariance is not positive definite (correlation of states {i}, {j} >= 1)"
                ));
            }
        }
    }
    if (0.5 * (p + p.transpose())).cholesky().is_none() {
        return Err("filter covariance is not positive definite".into());
    }
    Ok(())
}

/// Configuration of one loosely-coupled run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LcConfig {
    pub imu: ImuErrors,
    pub init: InitErrors,
    pub gnss: GnssConfig,
    pub kf: KfConfig,
}

/// Loosely-coupled INS/GNSS run along `truth` with Groves' full GNSS
/// chain (generator and iterated least squares). Groves'
/// `Loosely_coupled_INS_GNSS`.
pub fn run_lc<R: Rng>(truth: &Truth, cfg: &LcConfig, rng: &mut R, obs: &mut impl Observer) -> RunOutcome {
    let mut gnss = SimulatedGnss::new(cfg.gnss);
    let run = LaneRuns {
        imu: &[cfg.imu],
        init: &[cfg.init],
        kf: &[cfg.kf],
        epoch_interval: cfg.gnss.epoch_interval,
    };
    run_lc_with(truth, &run, &mut gnss, rng, obs)
}

/// The loosely-coupled driver with any source of GNSS fixes: one run
/// (`run` of one lane).
pub fn run_lc_with<R: Rng, G: GnssSource, O: Observer>(
    truth: &Truth,
    run: &LaneRuns<'_, 1>,
    gnss: &mut G,
    rng: &mut R,
    obs: &mut O,
) -> RunOutcome {
    // The IMU noise stream is keyed by the run's first draw.
    let mut noise = NormalLanes::new([rng.next_u64()]);
    let group = Group {
        gnss: std::array::from_mut(gnss),
        noise: &mut noise,
        rngs: &mut [rng],
    };
    let [outcome] = run_lc_lanes(truth, run, group, &mut [obs]);
    outcome
}

/// What the `L` runs of a lockstep group are: each lane's IMU errors,
/// initialization errors and filter tuning, and the filter's epoch
/// interval (the same for all).
#[derive(Clone, Copy, Debug)]
pub struct LaneRuns<'a, const L: usize> {
    pub imu: &'a [ImuErrors; L],
    pub init: &'a [InitErrors; L],
    pub kf: &'a [KfConfig; L],
    pub epoch_interval: f64,
}

/// The loosely-coupled driver for `L` independent runs in lockstep
/// ([`crate::sim::lanes`]) with the basic filter: [`drive_lanes`] with
/// [`BasicLanes`]. Lane l's IMU noise comes from its stream in
/// `group.noise`, its GNSS errors from `group.rngs[l]`, exactly as a single
/// run's would.
pub fn run_lc_lanes<R: Rng, G: GnssSource, O: Observer, const L: usize>(
    truth: &Truth,
    runs: &LaneRuns<'_, L>,
    group: Group<'_, R, G, L>,
    obs: &mut [O; L],
) -> [RunOutcome; L] {
    let e0 = &truth.epochs[0];
    let mut filter = BasicLanes {
        kf: KfLanes::new(runs.kf),
        config: runs.kf,
    };
    let Group { gnss, noise, rngs } = group;
    let start = start_lanes(truth, gnss, rngs, &std::array::from_fn(|l| &runs.init[l]));
    for l in (0..L).filter(|&l| start.alive[l]) {
        obs[l].initial(&start.states[l], e0, None);
    }
    let group = Group { gnss, noise, rngs };
    let drive = Drive {
        truth,
        epoch_interval: runs.epoch_interval,
        imu: runs.imu,
    };
    drive_lanes(&drive, start, &mut filter, group, obs)
}

/// Each lane's observer hears of its lane: the basic filter's runs.
impl<O: Observer, const L: usize> LaneReports<BasicLanes<'_, L>> for [O; L] {
    const WANTS_IMU_EPOCHS: bool = O::WANTS_IMU_EPOCHS;

    fn kf_epoch(&mut self, k: usize, l: usize, nav: &NavState, f: &BasicLanes<'_, L>, fix: &GnssFix, te: &TruthEpoch) {
        report_kf_epoch(&mut self[l], k, nav, &f.kf, l, fix, te);
    }

    fn imu_epoch(&mut self, k: usize, l: usize, nav: &NavState, te: &TruthEpoch) {
        self[l].imu_epoch(k, nav, te);
    }
}

/// Hand lane `l`'s filter state to its observer.
fn report_kf_epoch<O: Observer, const L: usize>(
    obs: &mut O,
    k: usize,
    nav: &NavState,
    filter: &KfLanes<L>,
    l: usize,
    fix: &GnssFix,
    truth: &TruthEpoch,
) {
    let p = O::WANTS_COVARIANCE.then(|| filter.p(l));
    obs.kf_epoch(&KfEpoch {
        k,
        nav,
        bias: &filter.bias(l),
        p_diag: &filter.p_diag(l),
        p: p.as_ref(),
        fix,
        truth,
    });
}
