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

use nalgebra::Vector3;
use rand::Rng;

use crate::mc::gnss_source::{GnssSource, SimulatedGnss};
use crate::mc::noise::NormalLanes;
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::earth::radii_of_curvature;
use crate::sim::frames::{ecef_to_ned, euler_to_ctm, geocentric_radius_below, ned_to_ecef};
use crate::sim::gnss::{GnssConfig, GnssFix};
use crate::sim::imu::{ImuErrors, QuantResiduals, draw_imu_noise, imu_model};
use crate::sim::kf::{CHECK_PD_EVERY, ImuBias, KfConfig, KfError, KfInput, KfLanes, Mat15, lc_kf_epoch_lanes_dispatch};
use crate::sim::lanes::{Aligned, ImuLanes, NavLanes, Simd, imu_nav_epoch_dispatch};
use crate::sim::nav::{NavState, nav_equations_ecef};

/// Initialization errors (Groves' `initialization_errors`), NED, SI.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InitErrors {
    /// Position error (m), INS mode only: LC starts from the GNSS fix.
    pub delta_r_eb_n: Vector3<f64>,
    /// Velocity error (m/s), INS mode only.
    pub delta_v_eb_n: Vector3<f64>,
    /// Attitude error, NED Euler angles (rad).
    pub delta_eul_nb_n: Vector3<f64>,
}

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

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum RunOutcome {
    /// Reached the end of the profile.
    Completed,
    /// The numbers blew up or the GNSS solution failed at time `t`.
    Diverged { t: f64, reason: String },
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

/// Beyond these the navigation equations are meaningless: a solution
/// 100,000 km from the Earth's centre or moving at 1,000 km/s has blown up.
/// Engineering choice (method.md §2, a blow-up is a result).
const MAX_RANGE_M: f64 = 1e8;
const MAX_SPEED_MPS: f64 = 1e6;

/// Why a navigation solution counts as blown up, if it does.
pub(crate) fn nav_blown_up(nav: &NavState) -> Option<&'static str> {
    if !nav
        .r_eb_e
        .iter()
        .chain(nav.v_eb_e.iter())
        .chain(nav.c_b_e.iter())
        .all(|v| v.is_finite())
    {
        Some("navigation solution is not finite")
    } else if nav.r_eb_e.norm() > MAX_RANGE_M || nav.v_eb_e.norm() > MAX_SPEED_MPS {
        Some("navigation solution blew up (|r| > 1e8 m or |v| > 1e6 m/s)")
    } else {
        None
    }
}

/// Why a filter epoch failed, as a diverged run's reason.
pub(crate) fn kf_error_reason(e: KfError) -> &'static str {
    match e {
        KfError::NonFinite => "filter covariance is not finite",
        KfError::SingularInnovation => "innovation covariance is not positive definite",
        KfError::NotPositiveDefinite => "filter covariance is not positive definite",
    }
}

/// The INS solution at t = 0 of a loosely-coupled run: position and
/// velocity from the first fix, attitude the truth's perturbed (5.109),
/// (5.111), resolved with the fix's latitude and longitude.
pub(crate) fn initial_nav(fix: &GnssFix, init: &InitErrors, e0: &TruthEpoch) -> NavState {
    let est0 = ecef_to_ned(&fix.r_ea_e, &fix.v_ea_e, &nalgebra::Matrix3::identity());
    let c_b_n = euler_to_ctm(&-init.delta_eul_nb_n) * e0.ned.c_b_n;
    let (_, _, c_b_e) = ned_to_ecef(est0.lat, est0.lon, est0.h, &est0.v_eb_n, &c_b_n);
    NavState {
        r_eb_e: fix.r_ea_e,
        v_eb_e: fix.v_ea_e,
        c_b_e,
    }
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
    let obs = std::cell::RefCell::new(obs);
    let group = Group { gnss, noise, rngs };
    let drive = Drive {
        truth,
        epoch_interval: runs.epoch_interval,
        imu: runs.imu,
        wants_imu_epochs: O::WANTS_IMU_EPOCHS,
    };
    drive_lanes(
        &drive,
        start,
        &mut filter,
        group,
        &mut |k, l, state: &NavState, f: &BasicLanes<'_, L>, fix: &GnssFix, te: &TruthEpoch| {
            report_kf_epoch(&mut obs.borrow_mut()[l], k, state, &f.kf, l, fix, te)
        },
        &mut |k, l, state: &NavState, te: &TruthEpoch| obs.borrow_mut()[l].imu_epoch(k, state, te),
    )
}

/// What a lockstep driver needs of a filter ([`drive_lanes`]): the basic
/// one ([`BasicLanes`]) or a richer one (`mc::variant`).
pub(crate) trait LaneFilter<const L: usize> {
    /// One IMU epoch of every lane: the IMU outputs, corrected with the
    /// filter's current estimates, and the navigation equations with them.
    fn imu_step(&mut self, simd: Simd, step: ImuStep<'_, L>, nav: &mut NavLanes<L>);
    /// One filter epoch over `tau_s` with `input`.
    fn kf_epoch(
        &mut self,
        simd: Simd,
        tau_s: f64,
        nav: &mut NavLanes<L>,
        input: &KfInput<L>,
    ) -> [Result<(), KfError>; L];
}

/// One IMU epoch's inputs and outputs for [`LaneFilter::imu_step`]: the
/// IMU model, the interval, the true specific force and angular rate, the
/// epoch's noise draws, and where the corrected outputs go.
pub(crate) struct ImuStep<'a, const L: usize> {
    pub imu: &'a mut ImuLanes<L>,
    pub tau_i: f64,
    pub true_f_ib_b: &'a Vector3<f64>,
    pub true_omega_ib_b: &'a Vector3<f64>,
    pub z: &'a [[f64; L]; 6],
    pub f_ib_b: &'a mut [[f64; L]; 3],
    pub omega_ib_b: &'a mut [[f64; L]; 3],
}

/// The basic (15-state) filter of a lockstep group and its tuning.
pub(crate) struct BasicLanes<'a, const L: usize> {
    pub kf: KfLanes<L>,
    pub config: &'a [KfConfig; L],
}

impl<const L: usize> LaneFilter<L> for BasicLanes<'_, L> {
    #[inline]
    fn imu_step(&mut self, simd: Simd, s: ImuStep<'_, L>, nav: &mut NavLanes<L>) {
        imu_nav_epoch_dispatch(
            simd,
            s.imu,
            s.tau_i,
            s.true_f_ib_b,
            s.true_omega_ib_b,
            s.z,
            &self.kf.b_a,
            &self.kf.b_g,
            nav,
            s.f_ib_b,
            s.omega_ib_b,
        );
    }

    #[inline]
    fn kf_epoch(
        &mut self,
        simd: Simd,
        tau_s: f64,
        nav: &mut NavLanes<L>,
        input: &KfInput<L>,
    ) -> [Result<(), KfError>; L] {
        lc_kf_epoch_lanes_dispatch(simd, tau_s, nav, &mut self.kf, input, self.config)
    }
}

/// The sources of a lockstep group's randomness: each lane's GNSS fixes
/// and GNSS error stream, and the group's IMU noise streams.
pub struct Group<'a, R, G, const L: usize> {
    pub gnss: &'a mut [G; L],
    pub noise: &'a mut NormalLanes<L>,
    pub rngs: &'a mut [R; L],
}

/// What [`drive_lanes`] flies: the truth, the filter's epoch interval,
/// each lane's IMU errors, and whether the caller wants every IMU epoch
/// reported (else only the last).
pub(crate) struct Drive<'a, const L: usize> {
    pub truth: &'a Truth,
    pub epoch_interval: f64,
    pub imu: &'a [ImuErrors; L],
    pub wants_imu_epochs: bool,
}

/// The one time loop of every loosely-coupled run in lockstep, with the
/// book's timing (groves-model.md §8.6): covariance propagated only at
/// GNSS epochs, `>=` epoch test, the filter fed the interval's last
/// corrected f_ib_b and the previous epoch's position (for est_L_b). From
/// `start` (t = 0, [`start_lanes`]), each live lane is reported to
/// `on_kf_epoch` at t = 0 and after every filter epoch it survives, and
/// to `on_imu_epoch` after every IMU epoch where `drive.wants_imu_epochs`
/// (else after the last only). A lane whose filter epoch fails, or whose
/// solution blows up (checked at filter epochs and at the end), is
/// diverged: a result.
#[inline]
pub(crate) fn drive_lanes<F, R, G, K, I, const L: usize>(
    drive: &Drive<'_, L>,
    start: LaneStart<L>,
    filter: &mut F,
    group: Group<'_, R, G, L>,
    on_kf_epoch: &mut K,
    on_imu_epoch: &mut I,
) -> [RunOutcome; L]
where
    F: LaneFilter<L>,
    R: Rng,
    G: GnssSource,
    K: FnMut(usize, usize, &NavState, &F, &GnssFix, &TruthEpoch),
    I: FnMut(usize, usize, &NavState, &TruthEpoch),
{
    let Drive {
        truth,
        epoch_interval,
        imu,
        wants_imu_epochs,
    } = *drive;
    let Group { gnss, noise, rngs } = group;
    let e0 = &truth.epochs[0];
    let LaneStart {
        mut fix,
        states,
        mut alive,
        mut outcome,
    } = start;
    for l in (0..L).filter(|&l| alive[l]) {
        on_kf_epoch(0, l, &states[l], filter, &fix[l], e0);
    }
    let mut nav = NavLanes::from_states(&states);
    let mut imu_lanes = ImuLanes::new(imu);
    let simd = Simd::detect();
    let mut time_last_gnss = e0.t;
    let mut kf_epochs = 0usize;
    let mut f_ib_b = Aligned([[0.0; L]; 3]);
    let mut omega_ib_b = Aligned([[0.0; L]; 3]);
    for k in 1..truth.len() {
        let t_k = truth.t[k];
        let z = noise.epoch(simd);
        // The filter needs the previous epoch's position (for est_L_b) only
        // at filter epochs: keep it only then.
        // (`then_some` would copy it at every epoch.)
        let prev_r = if t_k - time_last_gnss >= epoch_interval {
            Some(nav.r)
        } else {
            None
        };
        let step = ImuStep {
            imu: &mut imu_lanes,
            tau_i: truth.tau_i[k],
            true_f_ib_b: &truth.f_ib_b[k],
            true_omega_ib_b: &truth.omega_ib_b[k],
            z,
            f_ib_b: &mut f_ib_b,
            omega_ib_b: &mut omega_ib_b,
        };
        filter.imu_step(simd, step, &mut nav);
        if let Some(prev_r) = prev_r {
            let te = &truth.epochs[k];
            let tau_s = t_k - time_last_gnss;
            time_last_gnss = t_k;
            kf_epochs += 1;
            let lanes = LaneState {
                fix: &mut fix,
                alive: &mut alive,
                outcome: &mut outcome,
            };
            let interval = Interval {
                k,
                kf_epochs,
                f_ib_b: &f_ib_b,
                prev_r: &prev_r,
            };
            let input = filter_input(truth, &interval, gnss, rngs, lanes);
            let results = filter.kf_epoch(simd, tau_s, &mut nav, &input);
            for l in 0..L {
                if !alive[l] {
                    continue;
                }
                let state = nav.get(l);
                match results[l].err().map(kf_error_reason).or_else(|| nav_blown_up(&state)) {
                    None => on_kf_epoch(k, l, &state, filter, &fix[l], te),
                    Some(reason) => {
                        outcome[l] = RunOutcome::Diverged {
                            t: te.t,
                            reason: reason.into(),
                        };
                        alive[l] = false;
                    }
                }
            }
        }
        let last = k + 1 == truth.len();
        if !(wants_imu_epochs || last) {
            continue;
        }
        for l in 0..L {
            if !alive[l] {
                continue;
            }
            // Blow-ups are caught at filter epochs and here at the end: a
            // non-finite solution stays non-finite until then.
            let state = nav.get(l);
            if last && let Some(reason) = nav_blown_up(&state) {
                outcome[l] = RunOutcome::Diverged {
                    t: t_k,
                    reason: reason.into(),
                };
                alive[l] = false;
                continue;
            }
            on_imu_epoch(k, l, &state, &truth.epochs[k]);
        }
    }
    outcome
}

/// The lanes of a lockstep group at t = 0 (see [`start_lanes`]).
pub(crate) struct LaneStart<const L: usize> {
    pub fix: [GnssFix; L],
    pub states: [NavState; L],
    pub alive: [bool; L],
    pub outcome: [RunOutcome; L],
}

/// t = 0 of `L` loosely-coupled runs in lockstep: each lane's first GNSS
/// fix (Groves: from the Earth's centre; a failed one ends its run, a
/// result) and its INS solution from it ([`initial_nav`]). Shared by the
/// basic and the richer filters' drivers.
pub(crate) fn start_lanes<R: Rng, G: GnssSource, const L: usize>(
    truth: &Truth,
    gnss: &mut [G; L],
    rngs: &mut [R; L],
    init: &[&InitErrors; L],
) -> LaneStart<L> {
    let e0 = &truth.epochs[0];
    let mut start = LaneStart {
        fix: [GnssFix {
            r_ea_e: Vector3::zeros(),
            v_ea_e: Vector3::zeros(),
            clock: [0.0; 2],
        }; L],
        states: [NavState {
            r_eb_e: Vector3::zeros(),
            v_eb_e: Vector3::zeros(),
            c_b_e: nalgebra::Matrix3::identity(),
        }; L],
        alive: [true; L],
        outcome: std::array::from_fn(|_| RunOutcome::Completed),
    };
    for l in 0..L {
        match gnss[l].initial_fix(truth, &mut rngs[l]) {
            Ok(f) => start.fix[l] = f,
            Err(reason) => {
                start.outcome[l] = RunOutcome::Diverged { t: e0.t, reason };
                start.alive[l] = false;
                continue;
            }
        }
        start.states[l] = initial_nav(&start.fix[l], init[l], e0);
    }
    start
}

/// The per-lane state of a lockstep driver that a filter epoch's input
/// changes: each run's last GNSS fix, whether it is still running, and
/// its outcome.
pub(crate) struct LaneState<'a, const L: usize> {
    pub fix: &'a mut [GnssFix; L],
    pub alive: &'a mut [bool; L],
    pub outcome: &'a mut [RunOutcome; L],
}

/// A filter interval as it ends: at truth epoch `k`, filter epoch
/// `kf_epochs` (from 1), with the interval's last corrected specific force
/// and the previous IMU epoch's position.
pub(crate) struct Interval<'a, const L: usize> {
    pub k: usize,
    pub kf_epochs: usize,
    pub f_ib_b: &'a [[f64; L]; 3],
    pub prev_r: &'a [[f64; L]; 3],
}

/// The input of filter epoch `kf_epochs` (from 1) at truth epoch `k` for
/// `L` runs in lockstep (groves-model.md §8.6): each live lane's next GNSS
/// fix (a failed fix ends its run, a result), the interval's last
/// corrected specific force `f_ib_b`, the geocentric radius below the
/// previous epoch's position `prev_r` (at the reference's est_L_b, the
/// latitude of the previous epoch's solution), and whether P's positive
/// definiteness is checked in full ([`CHECK_PD_EVERY`], and at the last
/// epoch). Shared by the basic and the richer filters' drivers.
pub(crate) fn filter_input<R: Rng, G: GnssSource, const L: usize>(
    truth: &Truth,
    interval: &Interval<'_, L>,
    gnss: &mut [G; L],
    rngs: &mut [R; L],
    lanes: LaneState<'_, L>,
) -> KfInput<L> {
    let Interval {
        k,
        kf_epochs,
        f_ib_b,
        prev_r,
    } = *interval;
    let mut input = KfInput {
        r_ea_e: [[0.0; L]; 3],
        v_ea_e: [[0.0; L]; 3],
        meas_f_ib_b: *f_ib_b,
        est_r_es_old: [0.0; L],
        check_positive_definite: kf_epochs.is_multiple_of(CHECK_PD_EVERY) || k + 1 == truth.len(),
    };
    for l in 0..L {
        if !lanes.alive[l] {
            continue;
        }
        match gnss[l].fix(truth, k, &lanes.fix[l], &mut rngs[l]) {
            Ok(f) => lanes.fix[l] = f,
            Err(reason) => {
                lanes.outcome[l] = RunOutcome::Diverged {
                    t: truth.epochs[k].t,
                    reason,
                };
                lanes.alive[l] = false;
                continue;
            }
        }
        for i in 0..3 {
            input.r_ea_e[i][l] = lanes.fix[l].r_ea_e[i];
            input.v_ea_e[i][l] = lanes.fix[l].v_ea_e[i];
        }
        input.est_r_es_old[l] = geocentric_radius_below(&Vector3::new(prev_r[0][l], prev_r[1][l], prev_r[2][l]));
    }
    input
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
