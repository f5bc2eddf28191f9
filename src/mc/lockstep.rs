//! The one time loop of every loosely-coupled run in lockstep
//! ([`drive_lanes`]), over a [`LaneFilter`] (the basic filter's
//! [`BasicLanes`], a richer one's in `mc::variant`): t = 0 from each
//! lane's first fix, the IMU epochs, the filter epochs with their GNSS
//! fixes, divergence as a result.

use nalgebra::Vector3;
use rand::Rng;

use crate::mc::gnss_source::GnssSource;
use crate::mc::noise::NormalLanes;
use crate::mc::run_state::{InitErrors, RunOutcome, initial_nav, kf_error_reason, nav_blown_up};
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::frames::geocentric_radius_below;
use crate::sim::gnss::GnssFix;
use crate::sim::imu::ImuErrors;
use crate::sim::kf::{CHECK_PD_EVERY, KfConfig, KfError, KfInput, KfLanes, lc_kf_epoch_lanes_dispatch};
use crate::sim::lanes::{Aligned, ImuLanes, NavLanes, Simd, imu_nav_epoch_dispatch};
use crate::sim::nav::NavState;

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
/// each lane's IMU errors.
pub(crate) struct Drive<'a, const L: usize> {
    pub truth: &'a Truth,
    pub epoch_interval: f64,
    pub imu: &'a [ImuErrors; L],
}

/// Who hears of a lockstep group's lanes as they run ([`drive_lanes`]),
/// `F` the group's filter.
pub(crate) trait LaneReports<F> {
    /// Whether every IMU epoch is to be reported (else only the last).
    const WANTS_IMU_EPOCHS: bool;
    /// Lane `l` at truth epoch `k`: t = 0 (`k == 0`) and after every
    /// filter epoch it survives.
    fn kf_epoch(&mut self, k: usize, l: usize, nav: &NavState, filter: &F, fix: &GnssFix, truth: &TruthEpoch);
    /// Lane `l` after IMU epoch `k`.
    fn imu_epoch(&mut self, k: usize, l: usize, nav: &NavState, truth: &TruthEpoch);
}

/// The one time loop of every loosely-coupled run in lockstep, with the
/// book's timing (groves-model.md §8.6): covariance propagated only at
/// GNSS epochs, `>=` epoch test, the filter fed the interval's last
/// corrected f_ib_b and the previous epoch's position (for est_L_b). From
/// `start` (t = 0, [`start_lanes`]), each live lane is reported to
/// `reports` at t = 0 and after every filter epoch it survives, and after
/// every IMU epoch where it wants them (else after the last only). A lane whose filter epoch fails, or whose
/// solution blows up (checked at filter epochs and at the end), is
/// diverged: a result.
#[inline]
pub(crate) fn drive_lanes<F, R, G, P, const L: usize>(
    drive: &Drive<'_, L>,
    start: LaneStart<L>,
    filter: &mut F,
    group: Group<'_, R, G, L>,
    reports: &mut P,
) -> [RunOutcome; L]
where
    F: LaneFilter<L>,
    R: Rng,
    G: GnssSource,
    P: LaneReports<F>,
{
    let Drive {
        truth,
        epoch_interval,
        imu,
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
        reports.kf_epoch(0, l, &states[l], filter, &fix[l], e0);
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
                    None => reports.kf_epoch(k, l, &state, filter, &fix[l], te),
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
        if !(P::WANTS_IMU_EPOCHS || last) {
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
            reports.imu_epoch(k, l, &state, &truth.epochs[k]);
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
