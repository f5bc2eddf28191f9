//! The Monte Carlo engine: N runs of random IMU errors at one point,
//! scored by the consistency test of method.md §2.
//!
//! Everything that does not depend on the run is prepared once per profile
//! ([`PreparedProfile`]: truth kinematics, motion statistics, GNSS
//! geometry). Runs execute in parallel (rayon); each run's random stream is
//! Xoshiro256++ seeded from (seed, run index) alone, its systematic errors
//! are drawn first, and results are aggregated in run order, so the same
//! seed gives bit-identical results at any thread count and run i sees the
//! same underlying normal variates at every point (common random numbers).

use nalgebra::Vector3;
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::mc::gnss_source::{GnssGeometry, LinearizedGnss};
pub use crate::mc::lane_groups::{LANE_COST, LANES, VARIANT_LANE_COST, lane_groups, lane_groups_for};
use crate::mc::lockstep::Group;
use crate::mc::noise::{NormalLanes, splitmix64_mix};
use crate::mc::point::{BiasPsdTuning, BiasPsds, ErrorSds, ErrorVariates, tune};
use crate::mc::run::{KfEpoch, LaneRuns, Observer, RunOutcome, run_lc_lanes};
use crate::mc::score::StateScore;
use crate::mc::tally::Tally;
pub use crate::mc::tally::{RunRecord, SAMPLE_RUNS};
use crate::motion::profile::Profile;
use crate::motion::stats::MotionStats;
use crate::motion::truth::Truth;
use crate::sim::frames::attitude_error_vector;
use crate::sim::gnss::{GnssConfig, RangeRateLos};
use crate::sim::kf::{BA, BG, N_STATES, POS, VEL};
use crate::sim::kf_terms::FilterVariant;

/// GNSS of method.md §1: tracking noise only (1 m, 0.02 m/s), no range
/// biases, exact (rotated) line of sight, 2 Hz, Groves' constellation.
pub fn gnss_config() -> GnssConfig {
    GnssConfig {
        sis_err_sd: 0.0,
        zenith_iono_err_sd: 0.0,
        zenith_trop_err_sd: 0.0,
        code_track_err_sd: 1.0,
        rate_track_err_sd: 0.02,
        range_rate_los: RangeRateLos::Rotated,
        ..GnssConfig::groves_demo()
    }
}

/// A truth profile with everything the runs share.
pub struct PreparedProfile {
    pub name: String,
    pub truth: Truth,
    pub stats: MotionStats,
    pub gnss: GnssConfig,
    pub geometry: GnssGeometry,
}

impl PreparedProfile {
    /// Prepare `profile` (named `name` in reports and errors).
    pub fn new(name: &str, profile: &Profile) -> Result<PreparedProfile> {
        let truth = Truth::from_profile(profile);
        let gnss = gnss_config();
        // Independent of each other: side by side where there are threads.
        let (stats, geometry) = rayon::join(|| MotionStats::of(&truth), || GnssGeometry::new(&truth, &gnss));
        let geometry = geometry.map_err(|e| Error::new(name, e))?;
        if geometry.len() < 2 {
            return Err(Error::new(
                name,
                "the profile is shorter than one filter interval (0.5 s)",
            ));
        }
        Ok(PreparedProfile {
            name: name.to_string(),
            truth,
            stats,
            gnss,
            geometry,
        })
    }

    /// Filter epochs after t = 0.
    pub fn filter_epochs(&self) -> usize {
        self.geometry.len() - 1
    }
}

/// One point to simulate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSpec {
    pub sds: ErrorSds,
    /// How the bias random-walk PSDs follow from `sds`.
    pub tuning: BiasPsdTuning,
    pub runs: usize,
    pub seed: u64,
    /// The filter the runs use (docs/method.md §1 "Richer
    /// filters"): the basic 15 states on the lockstep lanes
    /// ([`simulate_runs`]), a richer variant on its own lockstep copy
    /// ([`simulate_runs_variant`]).
    pub filter: FilterVariant,
}

/// SplitMix64 (Steele, Lea & Flood 2014), one step: decorrelates keys.
fn splitmix64(z: u64) -> u64 {
    splitmix64_mix(z.wrapping_add(0x9E37_79B9_7F4A_7C15))
}

/// The key of run `run` under `seed`: SplitMix64(SplitMix64(seed) + run).
pub fn run_key(seed: u64, run: u64) -> u64 {
    splitmix64(splitmix64(seed).wrapping_add(run))
}

/// The random stream of run `run` under `seed` for its systematic errors
/// and GNSS errors: Xoshiro256++ seeded from [`run_key`].
pub fn run_rng(seed: u64, run: u64) -> rand_xoshiro::Xoshiro256PlusPlus {
    use rand_xoshiro::rand_core::SeedableRng;
    rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(run_key(seed, run))
}

/// The key of run `run`'s IMU-noise stream (Xoshiro256++ in
/// [`crate::mc::noise`]): SplitMix64 of the run key with "noise" mixed in,
/// so the two streams share no state.
pub fn noise_key(seed: u64, run: u64) -> u64 {
    splitmix64(run_key(seed, run) ^ 0x006E_6F69_7365)
}

/// Attitude errors at or beyond this angle count as a blown-up run
/// (method.md §2: "attitude error past pi").
pub const DIVERGED_ATTITUDE: f64 = 0.99 * std::f64::consts::PI;

struct Recorder {
    rec: RunRecord,
    b_a_eff: Vector3<f64>,
    b_g_eff: Vector3<f64>,
}

/// The 15 states' errors at one filter epoch against `truth` (INS minus
/// truth; the bias states against the effective biases `b_a_eff`,
/// `b_g_eff`, method.md §2), marking `rec` diverged once the attitude error
/// passes [`DIVERGED_ATTITUDE`]. Shared by the basic engine and the richer
/// filters' driver (`mc::variant`).
pub(crate) fn record_errors(
    rec: &mut RunRecord,
    nav: &crate::sim::nav::NavState,
    bias: &crate::sim::kf::ImuBias,
    truth: &crate::motion::truth::TruthEpoch,
    b_a_eff: &Vector3<f64>,
    b_g_eff: &Vector3<f64>,
) -> [f64; N_STATES] {
    let psi = attitude_error_vector(&nav.c_b_e, &truth.nav.c_b_e);
    let angle = psi.norm();
    if rec.diverged.is_none() && (angle.is_nan() || angle >= DIVERGED_ATTITUDE) {
        rec.diverged = Some((truth.t, format!("attitude error reached {angle:.2} rad")));
    }
    let dv = nav.v_eb_e - truth.nav.v_eb_e;
    let dr = nav.r_eb_e - truth.nav.r_eb_e;
    let dba = bias.b_a - b_a_eff;
    let dbg = bias.b_g - b_g_eff;
    let mut err = [0.0; N_STATES];
    for i in 0..3 {
        err[i] = psi[i];
        err[VEL + i] = dv[i];
        err[POS + i] = dr[i];
        err[BA + i] = dba[i];
        err[BG + i] = dbg[i];
    }
    err
}

/// A run's record finished with its outcome: diverged where the run
/// ended so, or where an error or sigma is not finite.
pub(crate) fn finish_record(mut rec: RunRecord, outcome: RunOutcome) -> RunRecord {
    if let RunOutcome::Diverged { t, reason } = outcome {
        rec.diverged.get_or_insert((t, reason));
    }
    if rec.diverged.is_none()
        && rec
            .errors
            .iter()
            .flatten()
            .chain(rec.sigmas.iter().flatten())
            .any(|v| !v.is_finite())
    {
        rec.diverged = Some((f64::NAN, "non-finite error or sigma".into()));
    }
    rec
}

impl Observer for Recorder {
    const WANTS_IMU_EPOCHS: bool = false;

    fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
        if e.k == 0 {
            return;
        }
        let err = record_errors(&mut self.rec, e.nav, e.bias, e.truth, &self.b_a_eff, &self.b_g_eff);
        let sig = std::array::from_fn(|i| e.p_diag[i].sqrt());
        self.rec.errors.push(err);
        self.rec.sigmas.push(sig);
    }
}

/// Simulate run `run` of a point (with its filter variant).
pub fn simulate_run(prep: &PreparedProfile, spec: &PointSpec, run: usize) -> RunRecord {
    let [r] = match spec.filter {
        FilterVariant::Basic => simulate_runs::<1>(prep, spec, [run]),
        FilterVariant::Sf => simulate_runs_variant::<21, 1>(prep, spec, [run]),
        FilterVariant::Sfc => simulate_runs_variant::<33, 1>(prep, spec, [run]),
        FilterVariant::Full => simulate_runs_variant::<42, 1>(prep, spec, [run]),
    };
    r
}

/// A richer run's further quantities per epoch ([`RunRecord::aux_errors`]):
/// first the six bias states (accelerometer x, y, z, gyro x, y, z) scored
/// state by state, then the extra states in state order (method.md §1
/// "What the motion makes observable": the per-state score beside).
const AUX_BIASES: usize = 6;

/// One richer-filter run's record in the making, with what scoring it
/// needs: the drawn errors and the effective biases of its bias states.
struct VariantRecorder {
    rec: RunRecord,
    imu: crate::sim::imu::ImuErrors,
    b_a_eff: Vector3<f64>,
    b_g_eff: Vector3<f64>,
}

impl VariantRecorder {
    /// Record one filter epoch (see [`simulate_runs_variant`]).
    fn record<const N: usize, const L: usize>(
        &mut self,
        e: &crate::mc::variant::VariantEpoch<'_, N, L>,
        weights: &[Vec<(usize, f64)>; 6],
        variant: FilterVariant,
    ) {
        let rec = &mut self.rec;
        let mut err = record_errors(rec, &e.nav, &e.bias, e.truth, &self.b_a_eff, &self.b_g_eff);
        let mut sig: [f64; N_STATES] = std::array::from_fn(|i| e.p(i, i).sqrt());
        let extra = crate::mc::variant::extra_errors(variant, &e.est, &self.imu);
        let x = |i: usize| if i < N_STATES { err[i] } else { extra[i - N_STATES] };
        // The biases state by state, then the extra states.
        rec.aux_errors.extend_from_slice(&err[BA..BA + AUX_BIASES]);
        rec.aux_sigmas.extend_from_slice(&sig[BA..BA + AUX_BIASES]);
        rec.aux_errors.extend_from_slice(&extra[..N - N_STATES]);
        rec.aux_sigmas.extend((N_STATES..N).map(|i| e.p(i, i).sqrt()));
        // The combinations' errors and sigmas (a^T P a).
        let comb: [(f64, f64); 6] = std::array::from_fn(|r| {
            let row = &weights[r];
            let value = row.iter().map(|&(i, w)| w * x(i)).sum::<f64>();
            let var = row
                .iter()
                .flat_map(|&(i, wi)| row.iter().map(move |&(j, wj)| (i, j, wi * wj)))
                .map(|(i, j, w)| w * e.p(i, j))
                .sum::<f64>();
            (value, var.max(0.0).sqrt())
        });
        for (r, (value, sigma)) in comb.into_iter().enumerate() {
            err[BA + r] = value;
            sig[BA + r] = sigma;
        }
        rec.errors.push(err);
        rec.sigmas.push(sig);
    }
}

/// Runs `runs` of a point with a richer filter (`spec.filter`, N its state
/// count; docs/method.md §1 "Richer filters") in lockstep
/// ([`crate::mc::variant::run_lc_variant_lanes`]), each recorded as the
/// basic engine records its runs but for the bias states: their errors and
/// sigmas are those of the observable combinations b + M f̄ (the verdict's
/// criterion, [`crate::mc::variant::combination_weights`]), and the
/// biases state by state (the per-state criterion, reported beside) and
/// the extra states (estimate minus the drawn M_a, M_g, G_g) go to
/// [`RunRecord::aux_errors`] in that order. The drawn errors and streams
/// are those of the basic engine's runs; each lane's record is the same as
/// [`simulate_run`]'s for that run.
pub fn simulate_runs_variant<const N: usize, const L: usize>(
    prep: &PreparedProfile,
    spec: &PointSpec,
    runs: [usize; L],
) -> [RunRecord; L] {
    use crate::mc::variant::{VariantRun, combination_weights, run_lc_variant_lanes, unestimated_part};
    let variant = spec.filter;
    let mut rngs: [_; L] = std::array::from_fn(|l| run_rng(spec.seed, runs[l] as u64));
    let (kf, ho) = crate::mc::variant::variant_tuning(&spec.sds, &prep.stats, &spec.tuning, variant);
    let k = prep.filter_epochs();
    let draws: [_; L] = std::array::from_fn(|l| ErrorVariates::draw(&mut rngs[l]).scale(&spec.sds));
    let mut recorders: [VariantRecorder; L] = std::array::from_fn(|l| {
        let imu = draws[l].0;
        // method.md §2: a bias state's truth is the effective bias over the
        // errors the filter does not estimate.
        let (m_a, m_g, g_g) = unestimated_part(&imu, variant);
        VariantRecorder {
            rec: RunRecord {
                errors: Vec::with_capacity(k),
                sigmas: Vec::with_capacity(k),
                aux_width: AUX_BIASES + N - N_STATES,
                aux_errors: Vec::with_capacity(k * (AUX_BIASES + N - N_STATES)),
                aux_sigmas: Vec::with_capacity(k * (AUX_BIASES + N - N_STATES)),
                diverged: None,
            },
            imu,
            b_a_eff: imu.b_a + m_a * prep.stats.f_mean,
            b_g_eff: imu.b_g + m_g * prep.stats.w_mean + g_g * prep.stats.f_mean,
        }
    });
    let weights = combination_weights(variant, &prep.stats.f_mean, &prep.stats.w_mean);
    let cfg: [VariantRun<'_>; L] = std::array::from_fn(|l| VariantRun {
        variant,
        imu: &draws[l].0,
        init: &draws[l].1,
        kf: &kf,
        ho: &ho,
        epoch_interval: prep.gnss.epoch_interval,
    });
    let outcomes = run_lc_variant_lanes::<N, L, _, _>(
        &prep.truth,
        &cfg,
        &mut std::array::from_fn(|_| LinearizedGnss::new(&prep.geometry)),
        &mut NormalLanes::new(std::array::from_fn(|l| noise_key(spec.seed, runs[l] as u64))),
        &mut rngs,
        &mut |e| {
            if e.k > 0 {
                recorders[e.lane].record(e, &weights, variant);
            }
        },
    );
    let mut outcomes = outcomes.into_iter();
    recorders.map(|r| finish_record(r.rec, outcomes.next().unwrap_or(RunOutcome::Completed)))
}

/// The runs of one lockstep group.
pub fn simulate_group(prep: &PreparedProfile, spec: &PointSpec, (first, width): (usize, usize)) -> Vec<RunRecord> {
    let ids = |l: usize| first + l;
    let one_by_one = || (first..first + width).map(|i| simulate_run(prep, spec, i)).collect();
    match (spec.filter, width) {
        (FilterVariant::Basic, LANES) => simulate_runs::<LANES>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Basic, 8) => simulate_runs::<8>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Basic, 4) => simulate_runs::<4>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Sf, 8) => simulate_runs_variant::<21, 8>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Sf, 4) => simulate_runs_variant::<21, 4>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Sfc, 8) => simulate_runs_variant::<33, 8>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Sfc, 4) => simulate_runs_variant::<33, 4>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Full, 8) => simulate_runs_variant::<42, 8>(prep, spec, std::array::from_fn(ids)).into(),
        (FilterVariant::Full, 4) => simulate_runs_variant::<42, 4>(prep, spec, std::array::from_fn(ids)).into(),
        _ => one_by_one(),
    }
}

/// Simulate runs `runs` of a point in lockstep; each lane's result is the
/// same as [`simulate_run`]'s for that run.
pub fn simulate_runs<const L: usize>(prep: &PreparedProfile, spec: &PointSpec, runs: [usize; L]) -> [RunRecord; L] {
    let mut rngs: [_; L] = std::array::from_fn(|l| run_rng(spec.seed, runs[l] as u64));
    let mut imu = [crate::sim::imu::ImuErrors::default(); L];
    let mut init = [crate::mc::run::InitErrors::default(); L];
    let kf_one = tune(&spec.sds, &prep.stats, &spec.tuning);
    let k = prep.filter_epochs();
    let mut obs: [Recorder; L] = std::array::from_fn(|l| {
        let variates = ErrorVariates::draw(&mut rngs[l]);
        let (i, n) = variates.scale(&spec.sds);
        imu[l] = i;
        init[l] = n;
        // method.md §2: the truth of a bias state is the effective bias.
        Recorder {
            rec: RunRecord {
                errors: Vec::with_capacity(k),
                sigmas: Vec::with_capacity(k),
                ..RunRecord::default()
            },
            b_a_eff: i.b_a + i.m_a * prep.stats.f_mean,
            b_g_eff: i.b_g + i.m_g * prep.stats.w_mean + i.g_g * prep.stats.f_mean,
        }
    });
    let mut gnss: [LinearizedGnss; L] = std::array::from_fn(|_| LinearizedGnss::new(&prep.geometry));
    let mut noise = NormalLanes::new(runs.map(|r| noise_key(spec.seed, r as u64)));
    let lanes = LaneRuns {
        imu: &imu,
        init: &init,
        kf: &[kf_one; L],
        epoch_interval: prep.gnss.epoch_interval,
    };
    let group = Group {
        gnss: &mut gnss,
        noise: &mut noise,
        rngs: &mut rngs,
    };
    let outcomes = run_lc_lanes(&prep.truth, &lanes, group, &mut obs);
    let mut out: [RunRecord; L] = std::array::from_fn(|_| RunRecord::default());
    for (l, (o, outcome)) in obs.into_iter().zip(outcomes).enumerate() {
        out[l] = finish_record(o.rec, outcome);
    }
    out
}

/// The result of one point.
#[derive(Clone, Debug)]
pub struct PointResult {
    pub profile: String,
    pub runs: usize,
    pub seed: u64,
    pub pass: bool,
    /// The worst state's score (infinite if no run completed).
    pub score: f64,
    /// Its standard error over runs (grouped jackknife,
    /// [`crate::mc::tally::Tally`]); None when a run diverged or there are
    /// fewer than 10 runs.
    pub score_se: Option<f64>,
    pub worst: StateScore,
    pub states: [StateScore; N_STATES],
    pub diverged_runs: usize,
    /// Filter epoch times (s), after t = 0.
    pub times: Vec<f64>,
    /// RMSE over completed runs, per epoch and state.
    pub rmse: Vec<[f64; N_STATES]>,
    /// Mean filter sigma over completed runs, per epoch and state.
    pub sigma: Vec<[f64; N_STATES]>,
    /// The first few completed runs' errors, for plots.
    pub sample_runs: Vec<Vec<[f64; N_STATES]>>,
    /// The error SDs simulated.
    pub sds: ErrorSds,
    /// The rule the PSDs came from, and the values it gave at this point.
    pub tuning: BiasPsdTuning,
    pub psds: BiasPsds,
    /// The filter the runs used (`mc::variant`).
    pub filter: FilterVariant,
    /// A richer filter's verdict scores its bias states as the observable
    /// combinations b + M f̄ (docs/method.md §1 "What the motion makes
    /// observable"); this is its worst state scored with the biases state
    /// by state instead (None for the basic filter, where the two are one).
    pub per_state: Option<StateScore>,
    /// A richer filter's extra states, scored as the basic ones are
    /// (RMSE over completed runs against the drawn truth, over the mean
    /// sigma) but reported beside the verdict, not in it (empty for the
    /// basic filter).
    pub extra: Vec<(String, f64)>,
    /// Each extra state's final RMSE (the last filter epoch, completed
    /// runs) over the SD its truth was drawn with: how far the filter
    /// learnt it (1: no better than not estimating it; None where that SD
    /// is 0). The sigma-relative score above reads the same for a state
    /// that converged and one that did not.
    pub extra_final: Vec<Option<f64>>,
}

/// Run and score one point.
pub fn run_point(prep: &PreparedProfile, spec: &PointSpec) -> PointResult {
    let mut tally = Tally::new(prep.filter_epochs());
    extend(prep, spec, &mut tally, spec.runs);
    result(prep, spec, &tally)
}

/// Simulate runs `tally.runs()..to` of a point and add them to `tally`:
/// lockstep groups in parallel, added in run order. Lanes are independent
/// and each run's streams depend on (seed, run index) alone, so neither
/// the grouping nor how the runs are cut into calls changes any number.
pub fn extend(prep: &PreparedProfile, spec: &PointSpec, tally: &mut Tally, to: usize) {
    let first = tally.runs();
    if to <= first {
        return;
    }
    let records: Vec<RunRecord> = lane_groups_for(to - first, rayon::current_num_threads(), spec.filter)
        .into_par_iter()
        .flat_map_iter(|(start, width)| simulate_group(prep, spec, (first + start, width)))
        .collect();
    for r in records {
        tally.add(r);
    }
}

/// The result of the runs in `tally` (its run count, not `spec.runs`).
pub fn result(prep: &PreparedProfile, spec: &PointSpec, tally: &Tally) -> PointResult {
    let t = tally.score();
    let (per_state, extra) = (aux_per_state(&t), aux_extra(spec.filter, &t));
    let extra_final = extra_final(spec, &t);
    let times = prep
        .geometry
        .epoch_indices()
        .skip(1)
        .map(|i| prep.truth.epochs[i].t)
        .collect();
    PointResult {
        profile: prep.name.clone(),
        runs: t.runs,
        seed: spec.seed,
        pass: t.diverged_runs == 0 && t.worst.score <= crate::mc::score::THRESHOLD,
        score: t.worst.score,
        score_se: t.score_se,
        worst: t.worst,
        states: t.states,
        diverged_runs: t.diverged_runs,
        times,
        rmse: t.rmse,
        sigma: t.sigma,
        sample_runs: tally.sample_runs(),
        sds: spec.sds,
        tuning: spec.tuning,
        // The PSDs the 15 states were tuned with (a richer filter's on the
        // errors it does not estimate: `mc::variant::variant_tuning`).
        psds: spec
            .tuning
            .psds(&crate::mc::variant::unestimated(&spec.sds, spec.filter)),
        filter: spec.filter,
        per_state,
        extra_final,
        extra,
    }
}

/// [`PointResult::extra_final`]: the last epoch's RMSE of each extra
/// state over its truth's SD (a diagonal element of M the scale factor's,
/// an off-diagonal one the cross-axis', G_g's the g-sensitivity's).
fn extra_final(spec: &PointSpec, t: &crate::mc::tally::TallyScore) -> Vec<Option<f64>> {
    let v = spec.filter;
    let m = v.m_elements();
    let (a, g) = (&spec.sds.accel_ho, &spec.sds.gyro_ho);
    let m_sd = |(i, j): (usize, usize), sf: f64, cross: f64| if i == j { sf } else { cross };
    let truth: Vec<f64> = m
        .iter()
        .map(|&e| m_sd(e, a.scale_factor, a.cross_axis))
        .chain(m.iter().map(|&e| m_sd(e, g.scale_factor, g.cross_axis)))
        .chain((0..if v.estimates_g_dependence() { 9 } else { 0 }).map(|_| g.g_sensitivity))
        .collect();
    let last = t.aux_rmse.last();
    truth
        .iter()
        .enumerate()
        .map(|(i, &sd)| {
            let rmse = last.and_then(|r| r.get(AUX_BIASES + i)).copied()?;
            (sd > 0.0 && rmse.is_finite()).then(|| rmse / sd)
        })
        .collect()
}

/// The worst state with the biases scored state by state: the 15 with
/// the bias columns taken from the runs' further quantities (None where
/// there are none: the basic filter).
fn aux_per_state(t: &crate::mc::tally::TallyScore) -> Option<StateScore> {
    if t.aux_rmse.first().is_none_or(|a| a.len() < AUX_BIASES) {
        return None;
    }
    let swap = |v: &[[f64; N_STATES]], aux: &[Vec<f64>]| -> Vec<[f64; N_STATES]> {
        v.iter()
            .zip(aux)
            .map(|(row, a)| {
                let mut r = *row;
                r[BA..BA + AUX_BIASES].copy_from_slice(&a[..AUX_BIASES]);
                r
            })
            .collect()
    };
    let states = crate::mc::score::score_states(&swap(&t.rmse, &t.aux_rmse), &swap(&t.sigma, &t.aux_sigma));
    Some(crate::mc::score::worst(&states))
}

/// The extra states' scores by name (RMSE per epoch over the mean sigma,
/// the 95 % order statistic, as a basic state's).
fn aux_extra(filter: FilterVariant, t: &crate::mc::tally::TallyScore) -> Vec<(String, f64)> {
    let names = filter.extra_state_names();
    if t.aux_rmse.first().is_none_or(|a| a.len() != AUX_BIASES + names.len()) {
        // No run completed: nothing to score.
        return names.into_iter().map(|n| (n, f64::INFINITY)).collect();
    }
    names
        .into_iter()
        .enumerate()
        .map(|(i, name)| {
            let mut ratios: Vec<f64> = t
                .aux_rmse
                .iter()
                .zip(&t.aux_sigma)
                .map(|(r, s)| crate::mc::score::ratio(r[AUX_BIASES + i], s[AUX_BIASES + i]))
                .collect();
            (name, crate::mc::score::order_statistic_95(&mut ratios))
        })
        .collect()
}
