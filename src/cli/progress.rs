//! A check's progress (interface.md "Progress"): a bar with an ETA on a
//! terminal, a line every 30 s when piped, and long work announced with
//! what it is expected to take.
//!
//! The work is known only roughly before it starts (the searches stop
//! where the answers are), so it is expected in points from what checks
//! measured took ([`expected_points`]), and in seconds at the rate this
//! check itself runs at: a second into the work, the seconds spent per run
//! so far (a few runs timed, where no point has finished yet) times the
//! runs expected. Work expected to outlast [`ANNOUNCE_ABOVE_S`] is
//! announced then; a check the result cache answers is over before it.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::time::{Duration, Instant};

use crate::advisor::Scope;
use crate::sim::kf_terms::FilterVariant;

/// Work expected to take longer than this is announced (seconds).
/// Engineering choice (interface.md "Progress"): a user waiting over 10 s
/// wants to know for how long, and the estimates run 0.5-1.8x what the
/// work takes (benches/results/2026-12-22-cost.txt), so work expected
/// above 8 s is announced.
pub const ANNOUNCE_ABOVE_S: f64 = 8.0;

/// How long into the work the announcement is made (seconds): long enough
/// for a rate measured on the check's own points (the first second's are
/// mostly early-stopped search steps, slower per run than the check's
/// average: fewer lockstep groups than threads; a point timed one second
/// in, beside the work, gave estimates 1.2-2.6x long on random sensors,
/// benches/results/2026-12-22-cost.txt), short beside the work announced.
pub const ANNOUNCE_AT_S: f64 = 3.0;

/// A line this often when stderr is no terminal (seconds). Engineering
/// choice: interface.md "Progress".
pub const LINE_EVERY_S: u64 = 30;

/// The mean runs of a Monte Carlo point of a check with advice, as a
/// fraction of `--runs`: early stops lower it, confirmations at the full
/// count and grown verdicts raise it. As measured
/// (benches/results/2026-12-22-cost.txt, runs / points): 0.73-0.98, mean
/// 0.81, for the shipped datasheets one at a time; 0.78 for the shipped
/// set at `--array 1,4,64`.
pub const RUNS_PER_POINT: f64 = 0.8;

/// The Monte Carlo points one sensor at one array size is expected to
/// take on `profiles` motions. Measured on the shipped datasheets one at a
/// time at one size (benches/results/2026-12-22-cost.txt): with advice,
/// 180-341 points on the study's two motions where figures are left out
/// (their typical values get their own plan and array), 107-240 where
/// none is, about 130 and 90 per motion; the verdicts alone, one per
/// motion (two with figures left out), fewer where a table answers.
pub fn expected_points(profiles: usize, has_typical: bool, scope: Scope) -> u64 {
    let p = profiles as u64;
    match (scope, has_typical) {
        (Scope::Full, true) => 130 * p,
        (Scope::Full, false) => 90 * p,
        (Scope::VerdictsOnly, true) => 2 * p,
        (Scope::VerdictsOnly, false) => p,
    }
}

/// The third remedy's points for one failing sensor and one richer
/// filter, on `profiles` motions. Measured (`--filter all` on the
/// MPU-9150, benches/results/2026-12-22-cost.txt): 246-328 per richer
/// filter on the two motions (sf 328, sfc and full 246); about 110 per
/// motion.
pub fn expected_filter_points(profiles: usize) -> u64 {
    110 * profiles as u64
}

/// What a run of `filter` costs beside one of the basic filter's.
/// Measured (`--filter all` on the MPU-9150, benches/results/2026-12-22-cost.txt:
/// seconds per run of each filter's searches against the basic filter's):
/// 1.8 (sf, 21 states), 2.8 (sfc, 33), 4.0 (full, 42); over all of its
/// phases, confirmations included, 1.83, 2.58 and 3.60.
pub fn run_weight(filter: FilterVariant) -> f64 {
    match filter {
        FilterVariant::Basic => 1.0,
        FilterVariant::Sf => 1.8,
        FilterVariant::Sfc => 2.8,
        FilterVariant::Full => 4.0,
    }
}

/// A duration for people: seconds, minutes or hours.
pub fn duration_text(secs: f64) -> String {
    if secs < 90.0 {
        format!("{secs:.0} s")
    } else if secs < 5400.0 {
        format!("{:.0} min", secs / 60.0)
    } else {
        format!("{:.1} h", secs / 3600.0)
    }
}

/// The work expected of a check.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Expected {
    /// Monte Carlo points.
    pub points: u64,
    /// Their runs, each weighted by its filter ([`run_weight`]).
    pub weighted_runs: f64,
}

/// A check's progress, shared by the judges' point callbacks and the
/// announcement.
pub struct Progress {
    bar: indicatif::ProgressBar,
    /// stderr is no terminal: lines instead of the bar.
    piped: bool,
    started: Instant,
    last_line: Mutex<Instant>,
    runs_done: AtomicU64,
    /// Runs done, weighted by their filter, in thousandths.
    weighted_milli: AtomicU64,
    /// When the first point was done, and the weighted runs then: the
    /// rate is measured from there, past the motions' preparation.
    first: Mutex<Option<(Instant, f64)>>,
    expected: Expected,
    runs: usize,
    /// The seconds announced (the whole check's, as expected then).
    announced: Mutex<Option<f64>>,
    finished: (Mutex<bool>, Condvar),
    past: AtomicBool,
}

impl Progress {
    /// Progress of a check expected to do `expected` at `runs` runs a point.
    pub fn new(expected: Expected, runs: usize) -> Arc<Progress> {
        use std::io::IsTerminal;
        let bar = indicatif::ProgressBar::new(expected.points.max(1));
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{spinner} {msg}: {pos}/~{len} Monte Carlo points ({prefix}, {per_sec}), {elapsed}, about {eta} left",
        ) {
            bar.set_style(style);
        }
        bar.enable_steady_tick(Duration::from_millis(200));
        bar.set_message("Monte Carlo points");
        Arc::new(Progress {
            bar,
            piped: !std::io::stderr().is_terminal(),
            started: Instant::now(),
            last_line: Mutex::new(Instant::now()),
            runs_done: AtomicU64::new(0),
            weighted_milli: AtomicU64::new(0),
            first: Mutex::new(None),
            expected,
            runs,
            announced: Mutex::new(None),
            finished: (Mutex::new(false), Condvar::new()),
            past: AtomicBool::new(false),
        })
    }

    /// The bar (for its stage message).
    pub fn bar(&self) -> &indicatif::ProgressBar {
        &self.bar
    }

    /// What was expected, and the seconds expected when the announcement
    /// was due, announced or not (None: the work was over by then).
    pub fn expectation(&self) -> (Expected, Option<f64>) {
        (self.expected, self.announced.lock().ok().and_then(|a| *a))
    }

    /// The callback after each point of a judge running `filter`, with
    /// the runs simulated for it now.
    pub fn callback(self: &Arc<Self>, filter: FilterVariant) -> Box<dyn Fn(usize) + Sync> {
        let me = self.clone();
        let weight = run_weight(filter);
        Box::new(move |point_runs| me.point_done(point_runs, weight))
    }

    fn point_done(&self, point_runs: usize, weight: f64) {
        // The runs simulated so far: a point stopped early adds fewer, a
        // verdict grown more (method.md §2 "Runs that adapt"), one read
        // from the cache none, so that the rate is the simulation's.
        let total = self.runs_done.fetch_add(point_runs as u64, Ordering::Relaxed) + point_runs as u64;
        let milli = (point_runs as f64 * weight * 1000.0) as u64;
        let weighted_milli = self.weighted_milli.fetch_add(milli, Ordering::Relaxed) + milli;
        if let Ok(mut first) = self.first.lock()
            && first.is_none()
        {
            *first = Some((Instant::now(), weighted_milli as f64 / 1000.0));
        }
        self.bar.set_prefix(format!("{total} runs"));
        let estimate = self.expected.points.max(1);
        let done = self.bar.position() + 1;
        if self.piped
            && let Ok(mut last) = self.last_line.lock()
            && last.elapsed().as_secs() >= LINE_EVERY_S
        {
            *last = Instant::now();
            let so_far = duration_text(self.started.elapsed().as_secs_f64());
            if done <= estimate {
                eprintln!("imucheck: {done}/~{estimate} Monte Carlo points ({total} runs), {so_far} so far");
            } else {
                eprintln!(
                    "imucheck: {done} Monte Carlo points ({total} runs), past the estimate of {estimate}, {so_far} so far"
                );
            }
        }
        // Past the estimate the bar shows no total (a total that grew with
        // the count would say nothing): the points so far, the time.
        if done > estimate
            && !self.past.swap(true, Ordering::Relaxed)
            && let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
                "{{spinner}} {{msg}}: {{pos}} Monte Carlo points ({{prefix}}), past the estimate of {estimate}, {{elapsed}}"
            ))
        {
            self.bar.set_style(style);
        }
        self.bar.inc(1);
    }

    /// Waits [`ANNOUNCE_AT_S`] (or until [`Progress::finish`]); if the
    /// work goes on, says what it is expected to take at the rate so far
    /// (with no point done yet, `probe`'s seconds per run of the basic
    /// filter, timed before the work started, or else once the first
    /// point is done); announced where above [`ANNOUNCE_ABOVE_S`]. `hint`
    /// follows the estimate.
    pub fn announce_when_due(&self, probe: Option<f64>, hint: &str) {
        let mut wait = Duration::from_secs_f64(ANNOUNCE_AT_S);
        let per_run = loop {
            if self.wait_finished(wait) {
                return;
            }
            if let Some(rate) = self.seconds_per_run() {
                break rate;
            }
            if let Some(p) = probe {
                break p;
            }
            // Engineering choice: a quarter second's delay on a point
            // that has taken over a second already.
            wait = Duration::from_millis(250);
        };
        let elapsed = self.started.elapsed().as_secs_f64();
        // What is done took what it took; the rest at the rate measured.
        let done = self.weighted_milli.load(Ordering::Relaxed) as f64 / 1000.0;
        let secs = elapsed + (self.expected.weighted_runs - done).max(0.0) * per_run;
        if let Ok(mut a) = self.announced.lock() {
            *a = Some(secs);
        }
        if secs > ANNOUNCE_ABOVE_S {
            let points = self.expected.points;
            let line = format!(
                "imucheck: about {points} Monte Carlo point{} of {} runs ahead: about {} in all at the rate measured on this machine ({} threads){hint}",
                if points == 1 { "" } else { "s" },
                self.runs,
                duration_text(secs),
                rayon::current_num_threads()
            );
            self.say(&line);
        }
    }

    /// A line on stderr, above the bar on a terminal.
    pub fn say(&self, line: &str) {
        if self.piped {
            eprintln!("{line}");
        } else {
            self.bar.println(line);
        }
    }

    /// Whether the work is over, waiting up to `wait` for it.
    fn wait_finished(&self, wait: Duration) -> bool {
        let (lock, done) = &self.finished;
        let Ok(guard) = lock.lock() else { return true };
        match done.wait_timeout_while(guard, wait, |f| !*f) {
            Ok((guard, _)) => *guard,
            Err(_) => true,
        }
    }

    /// The seconds per basic-filter run spent so far (None: no run done):
    /// since the first point was done where as many runs again have been
    /// done since (the motions' preparation before it is paid once), else
    /// since the start.
    pub fn seconds_per_run(&self) -> Option<f64> {
        let weighted = self.weighted_milli.load(Ordering::Relaxed) as f64 / 1000.0;
        if weighted < 1.0 {
            return None;
        }
        if let Ok(first) = self.first.lock()
            && let Some((at, then)) = *first
            && weighted >= 2.0 * then
        {
            return Some(at.elapsed().as_secs_f64() / (weighted - then));
        }
        Some(self.started.elapsed().as_secs_f64() / weighted)
    }

    /// The work is over: the bar cleared, an announcement not yet made
    /// never made.
    pub fn finish(&self) {
        if let Ok(mut f) = self.finished.0.lock() {
            *f = true;
        }
        self.finished.1.notify_all();
        self.bar.finish_and_clear();
    }
}

/// Calls [`Progress::finish`] when dropped: the work is over however it
/// ends, a panic included.
pub struct FinishOnDrop<'a>(pub &'a Progress);

impl Drop for FinishOnDrop<'_> {
    fn drop(&mut self) {
        self.0.finish();
    }
}

/// The expected work of `points` points of the basic filter and
/// `filter_points` of each richer filter in `richer`, at `runs` runs
/// (`fixed`: every point at exactly `runs`, `--fixed-runs`).
pub fn expected(points: u64, filter_points: u64, richer: &[FilterVariant], runs: usize, fixed: bool) -> Expected {
    let per_point = if fixed { 1.0 } else { RUNS_PER_POINT } * runs as f64;
    let richer_weight: f64 = richer.iter().map(|&f| run_weight(f)).sum();
    Expected {
        points: points + filter_points * richer.len() as u64,
        weighted_runs: per_point * (points as f64 + filter_points as f64 * richer_weight),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expected_runs_weigh_each_filter() {
        let e = expected(100, 10, &[FilterVariant::Sf, FilterVariant::Full], 100, false);
        assert_eq!(e.points, 120);
        assert!((e.weighted_runs - RUNS_PER_POINT * 100.0 * (100.0 + 10.0 * (1.8 + 4.0))).abs() < 1e-9);
    }
}
