//! The report of `imucheck simulate`: one point as a table or as the JSON
//! of interface.md.

use serde::Serialize;

use super::{JsonFilter, finite, psd_rule_text, psd_values_text, reported_score, score_text, text_table};
use crate::mc::montecarlo::PointResult;

#[derive(Serialize)]
struct JsonState {
    name: &'static str,
    score: Option<f64>,
    exceed_fraction: f64,
}

/// The SDs of a point, SI (m/s^2, rad/s, m/s^1.5, rad/s^0.5, ratios,
/// rad/s per m/s^2).
#[derive(Serialize)]
pub struct JsonErrors {
    accel_bias: [f64; 3],
    gyro_bias: [f64; 3],
    accel_noise: f64,
    gyro_noise: f64,
    accel_scale_factor: f64,
    accel_cross_axis: f64,
    gyro_scale_factor: f64,
    gyro_cross_axis: f64,
    gyro_g_sensitivity: f64,
    accel_quant: f64,
    gyro_quant: f64,
}

impl JsonErrors {
    pub fn new(s: &crate::mc::point::ErrorSds) -> Self {
        JsonErrors {
            accel_bias: s.accel_bias.into(),
            gyro_bias: s.gyro_bias.into(),
            accel_noise: s.accel_noise,
            gyro_noise: s.gyro_noise,
            accel_scale_factor: s.accel_ho.scale_factor,
            accel_cross_axis: s.accel_ho.cross_axis,
            gyro_scale_factor: s.gyro_ho.scale_factor,
            gyro_cross_axis: s.gyro_ho.cross_axis,
            gyro_g_sensitivity: s.gyro_ho.g_sensitivity,
            accel_quant: s.accel_quant,
            gyro_quant: s.gyro_quant,
        }
    }
}

/// A number `y` such that `y * factor == x` exactly (the unit parser
/// multiplies by the unit's factor): `x / factor`, or a float a few ulps
/// away when that division rounds the other way.
fn exact_in(x: f64, factor: f64) -> String {
    let y0 = x / factor;
    let mut y = y0;
    for _ in 0..8 {
        let t = crate::fmt::fmt_g(y);
        if t.parse::<f64>().is_ok_and(|v| v * factor == x) {
            return t;
        }
        y = if y * factor < x { y.next_up() } else { y.next_down() };
    }
    crate::fmt::fmt_g(y0)
}

/// The `imucheck simulate` command that re-runs a point exactly: every SD
/// in SI with the shortest digits that round-trip, so the same bits go in,
/// with the filter it was judged with (`--filter`, a richer one only).
pub fn simulate_command(
    profile: &str,
    s: &crate::mc::point::ErrorSds,
    runs: usize,
    seed: u64,
    tuning: &crate::mc::point::BiasPsdTuning,
    filter: crate::sim::kf_terms::FilterVariant,
) -> String {
    use crate::fmt::fmt_g;
    let v3 =
        |v: &nalgebra::Vector3<f64>, u: &str| format!("'{} {u},{} {u},{} {u}'", fmt_g(v.x), fmt_g(v.y), fmt_g(v.z));
    let mut c = format!(
        "imucheck simulate --profile {profile} --runs {runs} --seed {seed} --accel-bias {} --gyro-bias {} \
         --accel-noise '{} m/s^2/rtHz' --gyro-noise '{} rad/s/rtHz' --accel-sf '{} ppm' --accel-cross '{} ppm' \
         --gyro-sf '{} ppm' --gyro-cross '{} ppm' --gyro-g '{} rad/s/(m/s^2)' --accel-quant '{} m/s^2' \
         --gyro-quant '{} rad/s' --bias-psd-time '{} s'",
        v3(&s.accel_bias, "m/s^2"),
        v3(&s.gyro_bias, "rad/s"),
        fmt_g(s.accel_noise),
        fmt_g(s.gyro_noise),
        exact_in(s.accel_ho.scale_factor, 1e-6),
        exact_in(s.accel_ho.cross_axis, 1e-6),
        exact_in(s.gyro_ho.scale_factor, 1e-6),
        exact_in(s.gyro_ho.cross_axis, 1e-6),
        fmt_g(s.gyro_ho.g_sensitivity),
        fmt_g(s.accel_quant),
        fmt_g(s.gyro_quant),
        fmt_g(tuning.time),
    );
    if let Some(a) = tuning.accel {
        c.push_str(&format!(" --accel-bias-psd {}", fmt_g(a)));
    }
    if let Some(g) = tuning.gyro {
        c.push_str(&format!(" --gyro-bias-psd {}", fmt_g(g)));
    }
    if tuning.rule != crate::mc::point::TuningRule::Designer {
        c.push_str(&format!(" --tuning {}", tuning.rule.name()));
    }
    if let Some(a) = tuning.tune_accel_bias {
        c.push_str(&format!(" --tune-accel-bias {}", v3(&a, "m/s^2")));
    }
    if let Some(g) = tuning.tune_gyro_bias {
        c.push_str(&format!(" --tune-gyro-bias {}", v3(&g, "rad/s")));
    }
    if filter != crate::sim::kf_terms::FilterVariant::Basic {
        c.push_str(&format!(" --filter {}", filter.name()));
    }
    c
}

/// A richer filter's extra state and its score (method.md §1 "Richer filters").
#[derive(Serialize)]
pub struct JsonExtraState {
    name: String,
    score: Option<f64>,
    /// The final RMSE over the SD its truth was drawn with (how far the
    /// filter learnt it: 1 is no better than not estimating it; null
    /// where that SD is 0 or no run completed).
    final_error_over_truth_sd: Option<f64>,
}

/// The JSON of interface.md, "imucheck simulate".
#[derive(Serialize)]
pub struct JsonPoint {
    profile: String,
    /// The filter variant (`basic` unless `--filter`).
    filter_variant: &'static str,
    /// A richer filter's extra states and their scores (not in the
    /// verdict; empty for `basic`).
    extra_states: Vec<JsonExtraState>,
    /// How the bias states were scored (docs/method.md §1 "What the
    /// motion makes observable"): `per-state` (the basic filter: each
    /// against its effective bias) or `observable-combination` (a richer
    /// filter: b + M f̄ per axis, its sigma from P).
    criterion: &'static str,
    /// A richer filter's score with the biases scored state by state
    /// instead, and its worst state (null for `basic`).
    per_state_score: Option<f64>,
    per_state_worst_state: Option<&'static str>,
    runs: usize,
    seed: u64,
    pass: bool,
    /// Null when any run diverged (pass iff score <= 2).
    score: Option<f64>,
    /// The score of the runs that completed (null if none did).
    surviving_score: Option<f64>,
    /// The score's standard error over runs (null where unknown).
    score_spread: Option<f64>,
    /// Whether another seed could turn the verdict.
    marginal: bool,
    worst_state: &'static str,
    exceed_fraction: f64,
    states: Vec<JsonState>,
    /// The error SDs simulated (SI, 1 sigma).
    errors: JsonErrors,
    diverged_runs: usize,
    elapsed_s: f64,
    filter: JsonFilter,
}

impl JsonPoint {
    pub fn new(r: &PointResult, elapsed_s: f64) -> Self {
        JsonPoint {
            profile: r.profile.clone(),
            filter_variant: r.filter.name(),
            extra_states: r
                .extra
                .iter()
                .enumerate()
                .map(|(i, (name, score))| JsonExtraState {
                    name: name.clone(),
                    score: finite(*score),
                    final_error_over_truth_sd: r.extra_final.get(i).copied().flatten(),
                })
                .collect(),
            criterion: criterion_name(r),
            per_state_score: r.per_state.and_then(|s| finite(s.score)),
            per_state_worst_state: r.per_state.map(|s| s.name),
            runs: r.runs,
            seed: r.seed,
            pass: r.pass,
            score: reported_score(r.score, r.diverged_runs),
            surviving_score: finite(r.score),
            score_spread: r.score_se,
            marginal: crate::mc::score::is_marginal(r.score, r.score_se, r.diverged_runs),
            worst_state: r.worst.name,
            exceed_fraction: r.worst.exceed_fraction,
            errors: JsonErrors::new(&r.sds),
            states: r
                .states
                .iter()
                .map(|s| JsonState {
                    name: s.name,
                    score: finite(s.score),
                    exceed_fraction: s.exceed_fraction,
                })
                .collect(),
            diverged_runs: r.diverged_runs,
            elapsed_s,
            // A richer filter tunes its 15 states on the SDs it leaves
            // unestimated (method.md §1 "Richer filters").
            filter: JsonFilter::new(&r.tuning, &crate::mc::variant::unestimated(&r.sds, r.filter)),
        }
    }
}

/// The criterion's name as the JSON gives it.
fn criterion_name(r: &PointResult) -> &'static str {
    if r.filter == crate::sim::kf_terms::FilterVariant::Basic {
        "per-state"
    } else {
        "observable-combination"
    }
}

/// The human-readable report of one point.
pub fn table(r: &PointResult, elapsed_s: f64) -> String {
    let mut out = String::new();
    let verdict = if r.pass { "PASS" } else { "FAIL" };
    out.push_str(&format!(
        "{verdict}: profile {}, {} runs (seed {}), score {} on {} ({:.1} % of epochs above 2 sigma), {} diverged, {:.2} s\n",
        r.profile,
        r.runs,
        r.seed,
        score_text(r.score, r.diverged_runs),
        r.worst.name,
        100.0 * r.worst.exceed_fraction,
        r.diverged_runs,
        elapsed_s
    ));
    if r.filter != crate::sim::kf_terms::FilterVariant::Basic {
        out.push_str(&format!(
            "filter: {} ({} states; scored on the 15 basic states, each bias as the observable combination b + M f̄ \
             at the motion's mean specific force and rate; docs/method.md §1 \"What the motion makes observable\")\n",
            r.filter.name(),
            r.filter.n_states()
        ));
        if let Some(p) = r.per_state {
            // Where the per-state criterion alone would turn the verdict.
            let per_state_pass = p.score <= crate::mc::score::THRESHOLD;
            let turns = match (r.diverged_runs == 0 && per_state_pass != r.pass, per_state_pass) {
                (false, _) => "",
                (true, true) => " (would pass)",
                (true, false) => " (would fail)",
            };
            out.push_str(&format!(
                "per state instead (each bias alone, as the basic filter's): score {} on {}{turns}\n",
                crate::fmt::g3(p.score),
                p.name
            ));
        }
        let cells: Vec<String> = r
            .extra
            .iter()
            .zip(r.extra_final.iter().chain(std::iter::repeat(&None)))
            .map(|((n, s), fin)| {
                format!(
                    "{n} {}{}{}",
                    crate::fmt::g3(*s),
                    fin.map_or(String::new(), |f| format!(
                        " (final error {} of its SD)",
                        crate::fmt::g3(f)
                    )),
                    if *s > crate::mc::score::THRESHOLD {
                        " (overconfident)"
                    } else {
                        ""
                    }
                )
            })
            .collect();
        out.push_str(&format!(
            "extra states, 95th-percentile RMSE/sigma (reported, not in the verdict): {}\n",
            cells.join(", ")
        ));
    }
    out.push_str(&format!(
        "filter bias random-walk PSDs: {} ({}); pass iff score <= 2\n",
        psd_values_text(&r.psds),
        psd_rule_text(&r.tuning)
    ));
    let mut t = text_table();
    t.set_header(vec!["state", "score (95th pct RMSE/sigma)", "epochs above 2 sigma", ""]);
    for s in &r.states {
        let mark = if s.name == r.worst.name { "worst" } else { "" };
        let score = if s.score.is_finite() {
            format!("{:.3}", s.score)
        } else {
            "inf".into()
        };
        t.add_row(vec![
            s.name.to_string(),
            score,
            format!("{:.1} %", 100.0 * s.exceed_fraction),
            mark.to_string(),
        ]);
    }
    out.push_str(&t.to_string());
    out.push('\n');
    out
}
