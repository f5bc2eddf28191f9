//! What a report says of how its verdicts were made: the run's options,
//! the motions, the tables, the work done.

use super::cost::Cost;
use crate::advisor::Scope;
use crate::mc::point::BiasPsdTuning;
use crate::report::psd_rule_text;

/// How the verdicts of a report were made.
#[derive(Clone, Debug)]
pub struct RunInfo {
    pub runs: usize,
    /// The most runs a Monte Carlo verdict grows to (`runs`: never).
    pub max_runs: usize,
    /// Whether a Monte Carlo point stops early where its verdict is clear.
    pub early: bool,
    pub seed: u64,
    /// The `--mode` asked for.
    pub mode: &'static str,
    /// Where the verdicts came from, in words.
    pub method: String,
    pub profiles: Vec<String>,
    /// The motions judged on, with their statistics.
    pub motions: Vec<MotionInfo>,
    pub tuning: BiasPsdTuning,
    pub scope: Scope,
    /// Points simulated by a fresh Monte Carlo for this report.
    pub simulated: u64,
    /// Runs they took.
    pub simulated_runs: u64,
    /// The boundary tables that answered, each named by where it came
    /// from and its checksum (empty for a fresh Monte Carlo).
    pub tables: Vec<String>,
    /// The filters asked for, smallest first: the verdicts are the
    /// first's, the others the third remedy's (`--filter`).
    pub filters: Vec<crate::sim::kf_terms::FilterVariant>,
    /// Where the work went (`--verbose`: on stderr and JSON `run.cost`).
    pub cost: Option<Cost>,
}

impl RunInfo {
    /// One paragraph for the text reports.
    pub(super) fn lines(&self) -> Vec<String> {
        let mut lines = vec![
            format!(
                "imucheck {}: {}, {} runs per point{}, seed {}, --mode {}, profiles {}{}",
                env!("CARGO_PKG_VERSION"),
                self.method,
                self.runs,
                self.runs_text(),
                self.seed,
                self.mode,
                self.profiles.join(", "),
                if self.scope == Scope::VerdictsOnly {
                    " (verdicts only, --no-advice)"
                } else {
                    ""
                }
            ),
            format!(
                "motions: {}",
                self.motions.iter().map(MotionInfo::line).collect::<Vec<_>>().join("; ")
            ),
            format!("filter tuning: {}", psd_rule_text(&self.tuning)),
            self.filters_line(),
            "score: the worst state's 95th-percentile (over filter epochs) of RMSE/sigma; a point passes iff score <= 2. \
             In brackets its 95 % interval (a Monte Carlo's: ± t(0.975, 9) jackknife standard errors over runs; \
             a table's: the measured error of reading the table and a 100-run score's); a verdict is marginal \
             when 2 lies within it (another seed may turn it) and UNDECIDED when it still does at the most runs allowed \
             (docs/method.md §2)"
                .into(),
        ];
        for m in &self.motions {
            lines.extend(m.warnings.iter().map(|w| format!("warning (motion {}): {w}", m.name)));
        }
        lines
    }

    /// The `--profile` argument that names motion `name` again: a user
    /// motion's file (quoted for the shell where it needs it), a built-in
    /// one's name.
    pub fn motion_arg(&self, name: &str) -> String {
        match self
            .motions
            .iter()
            .find(|m| m.name == name)
            .and_then(|m| m.file.as_ref())
        {
            Some(f) if f.chars().all(|c| c.is_ascii_alphanumeric() || "/._-+:=@".contains(c)) => f.clone(),
            Some(f) => format!("'{}'", f.replace('\'', "'\\''")),
            None => name.to_string(),
        }
    }

    /// The filters, for the header.
    fn filters_line(&self) -> String {
        let named = |v: &crate::sim::kf_terms::FilterVariant| format!("{} ({} states)", v.name(), v.n_states());
        let Some((first, richer)) = self.filters.split_first() else {
            return "filter: basic (15 states)".into();
        };
        let mut line = format!(
            "filter: {}{}",
            named(first),
            if first.n_states() == 15 {
                ", the study's"
            } else {
                "; bias states scored as the observable combinations b + M f̄ (docs/method.md §1)"
            }
        );
        if !richer.is_empty() {
            line.push_str(&format!(
                "; the third remedy for a sensor it fails, a fresh Monte Carlo with each of: {} (docs/method.md §5 \"A richer filter\")",
                richer.iter().map(named).collect::<Vec<_>>().join(", ")
            ));
        }
        line
    }

    /// How a Monte Carlo's runs adapt, for the header.
    fn runs_text(&self) -> String {
        if self.mode == "table" {
            return String::new();
        }
        match (self.early, self.max_runs > self.runs) {
            (true, true) => format!(
                " (a Monte Carlo's fewer where its verdict is clear early, grown up to {} where its interval holds 2)",
                self.max_runs
            ),
            (true, false) => " (a Monte Carlo's fewer where its verdict is clear early)".into(),
            (false, true) => format!(" (grown up to {} where a verdict's interval holds 2)", self.max_runs),
            (false, false) => " (--fixed-runs: exactly)".into(),
        }
    }
}

/// A motion as reports name it: where it came from, how long it lasts, the
/// motion statistics the filter is tuned with (method.md §1) and the
/// warnings its checks gave.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionInfo {
    pub name: String,
    pub kind: &'static str,
    pub file: Option<String>,
    pub duration: f64,
    /// k_f (m/s^2).
    pub k_f: f64,
    /// k_w (rad/s).
    pub k_w: f64,
    pub warnings: Vec<String>,
}

impl MotionInfo {
    pub fn of(m: &crate::motion::source::Motion) -> MotionInfo {
        let truth = crate::motion::truth::Truth::from_profile(&m.profile);
        let s = crate::motion::stats::MotionStats::of(&truth);
        MotionInfo {
            name: m.name.clone(),
            kind: m.kind.describe(),
            file: m.file.as_ref().map(|f| f.display().to_string()),
            duration: s.duration,
            k_f: s.k_f,
            k_w: s.k_w,
            warnings: m.warnings.clone(),
        }
    }

    /// One line for the text reports.
    pub fn line(&self) -> String {
        format!(
            "{} ({}{}, {:.0} s, k_f {:.4} m/s^2, k_w {:.5} rad/s)",
            self.name,
            self.kind,
            self.file.as_ref().map_or(String::new(), |f| format!(" {f}")),
            self.duration,
            self.k_f,
            self.k_w
        )
    }
}
