//! Random datasheets and the invariants every report of them must keep
//! (docs/method.md §5 "What a report promises"): a generator of plausible
//! datasheets, consumer to navigation grade, typed as datasheets print
//! them, and a checker that runs the real `imucheck` binary on each and
//! asserts, per report, that every line agrees with every other and every
//! remedy holds at seeds no search saw.
//!
//! Shared by the test suite (a cheap fixed-seed run, tests/it/advice.rs)
//! and `examples/advice_invariants.rs` (hundreds of sensors, resumable).
//! The checker is a black box: it reads the JSON, Markdown and exit status
//! a user gets and re-simulates with `imucheck simulate`, so it checks any
//! build of the binary, the one before a change and the one after alike.

use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The invariants, by letter (docs/method.md §5 "What a report promises").
pub const INVARIANTS: [(char, &str); 8] = [
    (
        'a',
        "an array called impossible fails at the largest size; a proposed array holds at unused seeds",
    ),
    (
        'b',
        "no edge interval reaches a value scored wholly on the other side of 2; edges lie between their rungs",
    ),
    (
        'c',
        "with --filter all, every sensor its own tuning fails gets the richer filters' answers",
    ),
    (
        'd',
        "the first table carries the headline: no FAIL row where the headline passes, unexplained",
    ),
    (
        'e',
        "a confident table answer agrees with auto; table advice auto would not give is marked; marginal answers exit alike",
    ),
    (
        'f',
        "UNDECIDED as documented at any --max-runs, and every exit status as documented",
    ),
    ('g', "every remedy re-simulated at two unused seeds passes"),
    (
        'h',
        "the headline is monotone: a better sensor never fails where a worse one passes",
    ),
];

/// The seeds no search or confirmation of a seed-1 report used (it
/// confirms at seeds 2-5: method.md §5 "Confirmation").
pub const UNUSED_SEEDS: [u64; 2] = [6, 7];

/// Student's t(0.975, 9), the reports' interval multiplier (method.md §2).
const T_95: f64 = 2.262;

/// One datasheet figure as generated: its key, the value (1 sigma, in the
/// unit written) and the text written.
#[derive(Clone, Debug)]
pub struct Figure {
    pub section: &'static str,
    pub key: &'static str,
    pub text: String,
    /// The value as written (before any `±`, sigma or suffix), to scale
    /// it for a better sensor.
    pub value: f64,
    pub unit: &'static str,
    pub prefix: &'static str,
    pub suffix: String,
}

/// A generated datasheet.
#[derive(Clone, Debug)]
pub struct Sheet {
    pub index: usize,
    pub grade: &'static str,
    pub header: Vec<String>,
    pub figures: Vec<Figure>,
}

impl Sheet {
    /// The YAML text.
    pub fn yaml(&self) -> String {
        let mut out = self.header.join("\n");
        out.push('\n');
        for section in ["accelerometer", "gyroscope"] {
            out.push_str(section);
            out.push_str(":\n");
            for f in self.figures.iter().filter(|f| f.section == section) {
                out.push_str(&format!("  {}: {}\n", f.key, f.text));
            }
        }
        out
    }

    /// The same sensor with every bias, noise and higher-order figure
    /// multiplied by a factor of at most 1 (drawn by `rng`): a better one.
    pub fn better(&self, rng: &mut Xoshiro256PlusPlus) -> Sheet {
        let mut s = self.clone();
        for f in &mut s.figures {
            if f.key == "range" {
                continue;
            }
            let k: f64 = if rng.random_bool(0.3) {
                1.0
            } else {
                10f64.powf(-rng.random_range(0.0..1.0))
            };
            f.value *= k;
            f.text = format!("{}{} {}{}", f.prefix, sig(f.value), f.unit, f.suffix);
        }
        s.header[0] = format!("name: random sensor {} (better)", self.index);
        s
    }
}

/// Four significant digits.
fn sig(x: f64) -> String {
    format!("{}", format!("{x:.3e}").parse::<f64>().unwrap_or(x))
}

/// Log-uniform in [lo, hi].
fn log_uniform(rng: &mut Xoshiro256PlusPlus, lo: f64, hi: f64) -> f64 {
    (lo.ln() + rng.random_range(0.0..1.0) * (hi / lo).ln()).exp()
}

/// The generator of plausible datasheets: grades from consumer to
/// navigation, every optional figure present or missing at random, the
/// bias under the names datasheets print (the in-run stability beside
/// the turn-on figure), sigma conventions (a file's `sigma:`, a sigma
/// beside a figure), units as printed, arrays. Keys the reader refuses by
/// design (synonyms it points to ours, a bias given only as in-run
/// stability) are tested on their own (tests/it/datasheet_input.rs).
pub struct Generator {
    rng: Xoshiro256PlusPlus,
    /// Write sigma beside figures, synonyms and in-run-only biases (the
    /// datasheet syntax of docs/interface.md "Figures as printed").
    pub printed_syntax: bool,
}

/// 1-sigma ranges per grade: accel bias (mg), gyro bias (deg/h), accel
/// noise (ug/rtHz), gyro noise (deg/rth), scale factor and cross-axis (%),
/// g-sensitivity (deg/h/g). Spanning the shipped datasheets
/// (docs/method.md §4) and past them on both sides.
const GRADES: [(&str, [(f64, f64); 7]); 4] = [
    (
        "consumer",
        [
            (8.0, 150.0),
            (700.0, 60000.0),
            (60.0, 400.0),
            (0.15, 1.8),
            (0.3, 3.0),
            (0.2, 2.0),
            (30.0, 700.0),
        ],
    ),
    (
        "industrial",
        [
            (0.8, 15.0),
            (5.0, 500.0),
            (25.0, 200.0),
            (0.05, 0.6),
            (0.03, 0.5),
            (0.02, 0.5),
            (3.0, 70.0),
        ],
    ),
    (
        "tactical",
        [
            (0.05, 2.0),
            (0.3, 10.0),
            (15.0, 100.0),
            (0.02, 0.3),
            (0.005, 0.05),
            (0.005, 0.05),
            (0.3, 5.0),
        ],
    ),
    (
        "navigation",
        [
            (0.01, 0.1),
            (0.002, 0.05),
            (5.0, 30.0),
            (0.001, 0.005),
            (0.0005, 0.005),
            (0.0005, 0.005),
            (0.01, 0.3),
        ],
    ),
];

impl Generator {
    pub fn new(seed: u64) -> Generator {
        Generator {
            rng: Xoshiro256PlusPlus::seed_from_u64(seed),
            printed_syntax: true,
        }
    }

    /// The next datasheet.
    pub fn sheet(&mut self, index: usize) -> Sheet {
        let r = &mut self.rng;
        let g = match r.random_range(0..10) {
            0..=4 => 0,
            5..=7 => 1,
            8 => 2,
            _ => 3,
        };
        let (grade, ranges) = GRADES[g];
        let v: Vec<f64> = ranges.iter().map(|&(lo, hi)| log_uniform(r, lo, hi)).collect();
        let sigma_file = [1.0, 1.0, 1.0, 2.0, 3.0][r.random_range(0..5)];
        let mut header = vec![
            format!("name: random sensor {index}"),
            format!("source: \"generated (seeded), {grade} grade\""),
        ];
        if sigma_file != 1.0 {
            header.push(format!("sigma: {sigma_file}"));
        }
        match r.random_range(0..4) {
            0 | 1 => header.push(format!(
                "grade: {}",
                if grade == "navigation" { "tactical" } else { grade }
            )),
            2 if g == 0 => header.push("calibrated: false".into()),
            _ => {}
        }
        if r.random_bool(0.12) {
            header.push(format!("array: {}", [2, 4, 9, 16, 64, 256][r.random_range(0..6)]));
        }
        let printed = self.printed_syntax;
        let mut figures = Vec::new();
        // A '±' figure written at `k` sigma: by the file's convention or
        // beside it; the value written is k times its 1-sigma value.
        let pm = |r: &mut Xoshiro256PlusPlus,
                  section: &'static str,
                  key: &'static str,
                  one_sigma: f64,
                  units: &[(&'static str, f64)]| {
            let (unit, per) = units[r.random_range(0..units.len())];
            let beside = printed && r.random_bool(0.15);
            let k = if beside {
                [1.0, 2.0, 3.0][r.random_range(0..3)]
            } else {
                sigma_file
            };
            let value = one_sigma * per * k;
            let prefix = if r.random_bool(0.6) { "±" } else { "" };
            let mut suffix = String::new();
            if beside {
                suffix = [" (1σ)", " (2σ)", " (3σ)", " (3 sigma)", " (1-sigma)", " 1σ"][match k as u8 {
                    1 => [0usize, 4, 5][r.random_range(0..3)],
                    2 => 1,
                    _ => [2usize, 3][r.random_range(0..2)],
                }]
                .to_string();
            } else if r.random_bool(0.3) {
                suffix = " typ".into();
            }
            Figure {
                section,
                key,
                text: format!("{prefix}{} {unit}{suffix}", sig(value)),
                value,
                unit,
                prefix,
                suffix,
            }
        };
        let accel_bias_key =
            ["bias", "bias", "zero_g_offset", "turn_on_bias", "bias_over_temperature"][r.random_range(0..5)];
        let gyro_bias_key = ["bias", "bias", "zero_rate_offset", "turn_on_bias"][r.random_range(0..4)];
        let gyro_bias = v[1];
        // mg -> unit: the factor to multiply a value in mg by.
        figures.push(pm(
            r,
            "accelerometer",
            accel_bias_key,
            v[0],
            &[("mg", 1.0), ("m/s^2", 9.80665e-3), ("µg", 1e3)],
        ));
        if printed && r.random_bool(0.2) {
            figures.push(pm(
                r,
                "accelerometer",
                "in_run_bias_stability",
                v[0] / 10.0,
                &[("mg", 1.0), ("µg", 1e3)],
            ));
        }
        let noise = |r: &mut Xoshiro256PlusPlus,
                     section: &'static str,
                     key: &'static str,
                     x: f64,
                     units: &[(&'static str, f64)]| {
            let (unit, per) = units[r.random_range(0..units.len())];
            let value = x * per;
            Figure {
                section,
                key,
                text: format!("{} {unit}", sig(value)),
                value,
                unit,
                prefix: "",
                suffix: String::new(),
            }
        };
        figures.push(noise(
            r,
            "accelerometer",
            "noise",
            v[2],
            &[("µg/√Hz", 1.0), ("ug/rtHz", 1.0), ("m/s^2/rtHz", 9.80665e-6)],
        ));
        let sf_key = "scale_factor";
        if r.random_bool(0.75) {
            figures.push(pm(r, "accelerometer", sf_key, v[4], &[("%", 1.0), ("ppm", 1e4)]));
        }
        if r.random_bool(0.7) {
            figures.push(pm(r, "accelerometer", "cross_axis", v[5], &[("%", 1.0)]));
        }
        // deg/h -> unit.
        figures.push(pm(
            r,
            "gyroscope",
            gyro_bias_key,
            gyro_bias,
            &[
                ("°/h", 1.0),
                ("deg/s", 1.0 / 3600.0),
                ("dps", 1.0 / 3600.0),
                ("mdps", 1.0 / 3.6),
            ],
        ));
        if printed && r.random_bool(0.2) {
            figures.push(pm(
                r,
                "gyroscope",
                "in_run_bias_stability",
                v[1] / 10.0,
                &[("°/h", 1.0)],
            ));
        }
        let noise_key = "noise";
        // deg/rth -> unit.
        let f = noise(
            r,
            "gyroscope",
            noise_key,
            v[3],
            &[
                ("°/√h", 1.0),
                ("deg/rth", 1.0),
                ("°/s/√Hz", 1.0 / 60.0),
                ("mdps/√Hz", 1000.0 / 60.0),
            ],
        );
        figures.push(f);
        if r.random_bool(0.75) {
            figures.push(pm(r, "gyroscope", sf_key, v[4] * 1.5, &[("%", 1.0), ("ppm", 1e4)]));
        }
        if r.random_bool(0.7) {
            figures.push(pm(r, "gyroscope", "cross_axis", v[5] * 1.5, &[("%", 1.0)]));
        }
        if r.random_bool(0.7) {
            let key = "g_sensitivity";
            figures.push(pm(
                r,
                "gyroscope",
                key,
                v[6],
                &[("°/h/g", 1.0), ("°/s/g", 1.0 / 3600.0)],
            ));
        }
        Sheet {
            index,
            grade,
            header,
            figures,
        }
    }
}

/// A user's own motion for the checker: the delivery robot of
/// docs/interface.md "Motion scripts", written to `dir`.
pub fn user_motion(dir: &Path) -> PathBuf {
    let path = dir.join("delivery-robot.yaml");
    let text = "name: delivery-robot\nvehicle: ground\nrate: 100 Hz\nstart: {latitude: 52.2 deg, longitude: 0.12 deg, height: 15 m, heading: 45 deg}\nsegments:\n  - wait: 10 s\n  - accelerate: {to: 2 m/s, at: 0.5 m/s^2}\n  - drive: 100 m\n  - turn: {by: 90 deg, rate: 0.3 rad/s}\n  - drive: 60 m\n  - turn: {by: -120 deg, rate: 0.3 rad/s}\n  - accelerate: {to: 3 m/s, at: 0.5 m/s^2}\n  - drive: 120 m\n  - stop: {at: 0.5 m/s^2}\n  - wait: 5 s\n";
    std::fs::write(&path, text).expect("write the motion");
    path
}

/// What one binary run gave.
pub struct Run {
    pub status: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `imucheck` with `args`.
pub fn run(bin: &Path, args: &[String]) -> Run {
    // The cache off: the check computes what this build computes.
    let out = Command::new(bin)
        .args(args)
        .env("IMUCHECK_CACHE", "off")
        .output()
        .expect("run imucheck");
    Run {
        status: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A shell command as the reports print it, split into words as a POSIX
/// shell splits single-quoted words.
pub fn shell_words(cmd: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    for c in cmd.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                any = true;
            }
            ' ' if !quoted => {
                if any {
                    out.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            _ => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        out.push(cur);
    }
    out
}

/// A `simulate` command's arguments (without `imucheck simulate`).
#[derive(Clone, Debug)]
pub struct SimArgs(pub Vec<String>);

impl SimArgs {
    pub fn from_rerun(cmd: &str) -> Option<SimArgs> {
        let w = shell_words(cmd);
        (w.len() > 2 && w[0] == "imucheck" && w[1] == "simulate").then(|| SimArgs(w[2..].to_vec()))
    }

    fn position(&self, flag: &str) -> Option<usize> {
        self.0.iter().position(|w| w == flag)
    }

    /// Sets `flag` to `value`, adding it where absent.
    pub fn set(&mut self, flag: &str, value: &str) {
        match self.position(flag) {
            Some(i) => self.0[i + 1] = value.to_string(),
            None => {
                self.0.push(flag.to_string());
                self.0.push(value.to_string());
            }
        }
    }

    /// Multiplies every number of `flag`'s value (`a unit,b unit`) by `k`.
    pub fn scale(&mut self, flag: &str, k: f64) {
        if let Some(i) = self.position(flag) {
            let scaled: Vec<String> = self.0[i + 1]
                .split(',')
                .map(|item| {
                    let item = item.trim();
                    let end = item
                        .find(|c: char| !(c.is_ascii_digit() || ".eE+-".contains(c)))
                        .unwrap_or(item.len());
                    match item[..end].parse::<f64>() {
                        Ok(x) => format!("{:e}{}", x * k, &item[end..]),
                        Err(_) => item.to_string(),
                    }
                })
                .collect();
            self.0[i + 1] = scaled.join(",");
        }
    }
}

/// The `simulate` flags a parameter of the advice moves.
pub fn flags_of(parameter: &str) -> &'static [&'static str] {
    match parameter {
        "gyro_bias" => &["--gyro-bias"],
        "accel_bias" => &["--accel-bias"],
        "accel_higher_order" => &["--accel-sf", "--accel-cross"],
        "gyro_higher_order" => &["--gyro-sf", "--gyro-cross"],
        "gyro_g_sensitivity" => &["--gyro-g"],
        "gyro_noise" => &["--gyro-noise"],
        "accel_noise" => &["--accel-noise"],
        _ => &[],
    }
}

/// Every error flag an array divides (interface.md: every SD, noise
/// root-PSD and quantization level by sqrt(N)).
const ARRAY_FLAGS: [&str; 11] = [
    "--accel-bias",
    "--gyro-bias",
    "--accel-noise",
    "--gyro-noise",
    "--accel-sf",
    "--accel-cross",
    "--gyro-sf",
    "--gyro-cross",
    "--gyro-g",
    "--accel-quant",
    "--gyro-quant",
];

/// One simulated point's answer.
#[derive(Clone, Copy, Debug)]
pub struct Sim {
    pub pass: bool,
    pub score: f64,
    pub low: f64,
    pub high: f64,
    pub diverged: u64,
}

impl Sim {
    /// Passes with its whole interval below 2.
    pub fn sure_pass(&self) -> bool {
        self.pass && self.high < 2.0
    }
    /// Fails with its whole interval above 2, or with runs diverged.
    pub fn sure_fail(&self) -> bool {
        self.diverged > 0 || self.low > 2.0
    }
}

/// The checker: the binary, a folder for its files, the motion flags.
pub struct Checker {
    pub bin: PathBuf,
    pub dir: PathBuf,
    /// `--profile` values for `check` (empty: the default two).
    pub profiles: Vec<String>,
    /// Extra `check` options (e.g. `--runs 16` for a cheap check).
    pub check_opts: Vec<String>,
    /// Runs of a re-simulation (at an unused seed, or at an edge's end):
    /// the report's `--runs` (set from the report).
    pub runs: std::cell::Cell<usize>,
    /// Run `--filter all` (minutes per failing sensor).
    pub filters: bool,
    /// Run `--mode table` (built-in motions with the default runs only).
    pub table: bool,
    pub log: bool,
    pub sims: std::cell::Cell<usize>,
}

/// One broken promise.
#[derive(Clone, Debug)]
pub struct Violation {
    pub invariant: char,
    pub what: String,
}

/// One sensor's outcome.
#[derive(Debug, Default)]
pub struct Outcome {
    pub violations: Vec<Violation>,
    /// Own-tuning verdicts not monotone (data, not a violation).
    pub own_tuning_nonmonotone: bool,
    /// Refused (exit 2): the message.
    pub refused: Option<String>,
    pub status: i32,
    pub headline: String,
    pub seconds: f64,
    pub sims: usize,
}

impl Checker {
    fn check_args(&self, file: &Path, extra: &[&str]) -> Vec<String> {
        let mut a: Vec<String> = vec!["check".into(), file.display().to_string()];
        for p in &self.profiles {
            a.push("--profile".into());
            a.push(p.clone());
        }
        a.extend(self.check_opts.iter().cloned());
        a.extend(extra.iter().map(|s| s.to_string()));
        a
    }

    fn json(&self, r: &Run) -> Option<Value> {
        serde_json::from_str(&r.stdout).ok()
    }

    /// `simulate` with `args` at `seed` and `runs`.
    pub fn simulate(&self, args: &SimArgs, seed: u64, runs: usize) -> Option<Sim> {
        let mut a = args.clone();
        a.set("--seed", &seed.to_string());
        a.set("--runs", &runs.to_string());
        a.set("--format", "json");
        let mut full = vec!["simulate".to_string()];
        full.extend(a.0);
        self.sims.set(self.sims.get() + 1);
        let r = run(&self.bin, &full);
        let v: Value = serde_json::from_str(&r.stdout).ok()?;
        let score = v["score"].as_f64().unwrap_or(f64::INFINITY);
        let se = v["score_spread"].as_f64().unwrap_or(f64::INFINITY);
        Some(Sim {
            pass: v["pass"].as_bool()?,
            score,
            low: score - T_95 * se,
            high: score + T_95 * se,
            diverged: v["diverged_runs"].as_u64().unwrap_or(0),
        })
    }

    /// Whether the point of `base` (one per profile) changed by `change`
    /// passes every profile at both unused seeds; the failures, in words.
    fn holds(&self, bases: &[SimArgs], change: &dyn Fn(&mut SimArgs)) -> Result<(), String> {
        for b in bases {
            let mut a = b.clone();
            change(&mut a);
            for seed in UNUSED_SEEDS {
                match self.simulate(&a, seed, self.runs.get()) {
                    Some(s) if s.pass => {}
                    Some(s) => {
                        return Err(format!(
                            "{} seed {seed}: score {:.2} ({} diverged)",
                            profile_of(&a),
                            s.score,
                            s.diverged
                        ));
                    }
                    None => return Err(format!("{} seed {seed}: simulate gave no answer", profile_of(&a))),
                }
            }
        }
        Ok(())
    }

    /// Checks one datasheet; the pair's better sensor `better` for (h).
    pub fn check(&self, sheet: &Sheet, better: &Sheet) -> Outcome {
        self.check_text(&format!("sensor-{:04}", sheet.index), &sheet.yaml(), &better.yaml())
    }

    /// Checks the datasheet `yaml` (written as `stem`.yaml) and, for (h),
    /// the better sensor `better`.
    pub fn check_text(&self, stem: &str, yaml: &str, better: &str) -> Outcome {
        let t0 = std::time::Instant::now();
        let mut out = Outcome::default();
        let file = self.dir.join(format!("{stem}.yaml"));
        std::fs::write(&file, yaml).expect("write the datasheet");
        let main = run(&self.bin, &self.check_args(&file, &["--format", "json"]));
        out.status = main.status;
        if main.status == 2 {
            out.refused = Some(main.stderr.lines().take(3).collect::<Vec<_>>().join(" / "));
            out.seconds = t0.elapsed().as_secs_f64();
            return out;
        }
        let Some(report) = self.json(&main) else {
            out.violations.push(Violation {
                invariant: 'f',
                what: format!(
                    "no JSON report (exit {}): {}",
                    main.status,
                    main.stderr.lines().last().unwrap_or("")
                ),
            });
            return out;
        };
        self.runs.set(report["run"]["runs"].as_u64().unwrap_or(100) as usize);
        let mut v = |invariant: char, what: String| out.violations.push(Violation { invariant, what });
        let sensors = report["sensors"].as_array().cloned().unwrap_or_default();
        let headline = sensors
            .iter()
            .map(|s| format!("x{}:{}", s["array"], s["verdict"].as_str().unwrap_or("?")))
            .collect::<Vec<_>>()
            .join(",");
        // (f) the exit status as documented (interface.md "Exit status").
        let expected = expected_status(&report, "auto");
        if expected != main.status {
            v('f', format!("exit {} where the report says {expected}", main.status));
        }
        for s in &sensors {
            self.check_sensor(s, &mut v);
        }
        // (f) at --max-runs equal to --runs (no growth: a verdict whose
        // interval holds 2 is UNDECIDED all the same).
        let runs = report["run"]["runs"].as_u64().unwrap_or(100).to_string();
        let fixed = run(
            &self.bin,
            &self.check_args(&file, &["--no-advice", "--format", "json", "--max-runs", &runs]),
        );
        if let Some(r) = self.json(&fixed) {
            let expected = expected_status(&r, "auto");
            if expected != fixed.status {
                v(
                    'f',
                    format!(
                        "--max-runs {runs}: exit {} where the report says {expected}",
                        fixed.status
                    ),
                );
            }
            for s in r["sensors"].as_array().into_iter().flatten() {
                undecided_as_documented(s, &format!("--max-runs {runs}"), &mut v);
            }
        }
        // (d) the first table of the Markdown report carries the headline.
        let md = run(
            &self.bin,
            &self.check_args(&file, &["--no-advice", "--format", "markdown"]),
        );
        first_table_carries_headline(&md.stdout, &sensors, &mut v);
        // (e) table mode against auto.
        if self.table {
            let t = run(
                &self.bin,
                &self.check_args(&file, &["--mode", "table", "--format", "json"]),
            );
            if let Some(tr) = self.json(&t) {
                let expected = expected_status(&tr, "table");
                if expected != t.status {
                    v(
                        'e',
                        format!("--mode table: exit {} where the report says {expected}", t.status),
                    );
                }
                table_agrees_with_auto(&tr, &report, &mut v);
            }
        }
        // (c) the third remedy.
        if self.filters {
            let f = run(
                &self.bin,
                &self.check_args(&file, &["--filter", "all", "--format", "json"]),
            );
            if let Some(fr) = self.json(&f) {
                let mut any = false;
                for s in fr["sensors"].as_array().into_iter().flatten() {
                    let n = s["filters"].as_array().map_or(0, Vec::len);
                    any |= n > 0;
                    if s["verdict_own_tuning"] != "pass" && n < 3 {
                        v(
                            'c',
                            format!(
                                "x{}: own tuning {} (headline {}), {n} richer filters answered",
                                s["array"], s["verdict_own_tuning"], s["verdict"]
                            ),
                        );
                    }
                    for fi in s["filters"].as_array().into_iter().flatten() {
                        self.check_sensor(&fi["report"], &mut v);
                    }
                }
                let announced = f.stderr.contains("third remedy");
                if announced != any {
                    v('c', format!("third remedy announced: {announced}, done: {any}"));
                }
            }
        }
        // (h) a better sensor's headline.
        let bfile = self.dir.join(format!("{stem}-better.yaml"));
        std::fs::write(&bfile, better).expect("write the datasheet");
        let b = run(
            &self.bin,
            &self.check_args(&bfile, &["--no-advice", "--format", "json"]),
        );
        if let (Some(br), Some(s)) = (self.json(&b), sensors.first())
            && let Some(bs) = br["sensors"].as_array().and_then(|a| a.first())
            && s["array"] == bs["array"]
        {
            let sure = |s: &Value, own: bool| -> (bool, bool) {
                let key = if own { "verdict_own_tuning" } else { "verdict" };
                let res = if own || s["verdict_own_tuning"] == "pass" {
                    &s["results"]
                } else {
                    &s["retuning"]["results"]
                };
                let rs = res.as_array().cloned().unwrap_or_default();
                let pass = s[key] == "pass" && rs.iter().all(|r| r["score_high"].as_f64().is_some_and(|h| h < 2.0));
                let fail = s[key] == "fail"
                    && rs.iter().any(|r| {
                        r["diverged_runs"].as_u64().unwrap_or(0) > 0 || r["score_low"].as_f64().is_some_and(|l| l > 2.0)
                    });
                (pass, fail)
            };
            if sure(s, false).0 && sure(bs, false).1 {
                v(
                    'h',
                    format!(
                        "passes ({}) but the better sensor fails ({})",
                        s["verdict"], bs["verdict"]
                    ),
                );
            }
            out.own_tuning_nonmonotone = sure(s, true).0 && sure(bs, true).1;
        }
        out.headline = headline;
        out.seconds = t0.elapsed().as_secs_f64();
        out.sims = self.sims.get();
        out
    }

    /// The invariants of one sensor entry (or a richer filter's report).
    fn check_sensor(&self, s: &Value, v: &mut dyn FnMut(char, String)) {
        let name = format!("x{}{}", s["array"], filter_tag(s));
        undecided_as_documented(s, &name, v);
        let bases: Vec<SimArgs> = reruns(&s["results"]);
        if bases.is_empty() {
            return;
        }
        let results: Vec<&Value> = s["results"].as_array().into_iter().flatten().collect();
        // Limits for a sensor its own tuning does not pass (fails or is
        // undecided), margins for one it passes.
        let failing_now = s["verdict_own_tuning"] != "pass";
        // Edges are printed to three significant digits: compared within
        // that rounding (at most 0.5 %).
        const ROUNDING: f64 = 1.005;
        // Limits and margins: (g) at unused seeds, (b) edges.
        for a in s["advice"].as_array().into_iter().flatten() {
            let p = a["parameter"].as_str().unwrap_or("");
            let (Some(cur), Some(limit)) = (a["current"].as_f64(), a["limit"].as_f64()) else {
                continue;
            };
            if cur <= 0.0 || a["unsure"].as_bool() == Some(true) {
                continue;
            }
            let k = limit / cur;
            if a["confirmed"].as_bool() != Some(false)
                && let Err(e) = self.holds(&bases, &|x| flags_of(p).iter().for_each(|f| x.scale(f, k)))
            {
                v('g', format!("{name} {p} limit {limit}: {e}"));
            }
            if let (Some(lo), Some(hi)) = (a["edge_low"].as_f64(), a["edge_high"].as_f64()) {
                if failing_now && hi > cur * ROUNDING {
                    v(
                        'b',
                        format!("{name} {p} edge {lo}-{hi} reaches past the failing value {cur}"),
                    );
                }
                if !failing_now && lo < cur / ROUNDING {
                    v(
                        'b',
                        format!("{name} {p} margin edge {lo}-{hi} reaches below the passing value {cur}"),
                    );
                }
                if limit > hi * ROUNDING {
                    v('b', format!("{name} {p} limit {limit} above its edge {lo}-{hi}"));
                }
                self.edge_ends(
                    &bases,
                    &name,
                    p,
                    &|x, m| flags_of(p).iter().for_each(|f| x.scale(f, m / cur)),
                    lo,
                    hi,
                    v,
                );
            } else if a["capped"] != true && a["edge_note"].is_null() {
                v(
                    'b',
                    format!("{name} {p} limit {limit} carries no edge and says not why"),
                );
            }
        }
        // The combined plan: (g), and its targets' edges (b).
        if let Some(plan) = s["plan"].as_array() {
            // The steps that reduce a figure: the plan's line scales
            // those alone (interface.md `target_edge_*`).
            let steps: Vec<(String, f64, f64)> = plan
                .iter()
                .filter(|st| st["factor"].as_f64().is_some_and(|f| f > 1.0 + 1e-9))
                .filter_map(|st| {
                    Some((
                        st["parameter"].as_str()?.to_string(),
                        st["current"].as_f64()?,
                        st["target"].as_f64()?,
                    ))
                })
                .collect();
            let apply = |x: &mut SimArgs, m: f64| {
                for (p, cur, target) in &steps {
                    if *cur > 0.0 {
                        flags_of(p).iter().for_each(|f| x.scale(f, target * m / cur));
                    }
                }
            };
            if let Err(e) = self.holds(&bases, &|x| apply(x, 1.0)) {
                v('g', format!("{name} plan: {e}"));
            }
            if let Some((lo, hi)) = plan.iter().find_map(|st| {
                let t = st["target"].as_f64()?;
                Some((
                    st["target_edge_low"].as_f64()? / t,
                    st["target_edge_high"].as_f64()? / t,
                ))
            }) {
                self.edge_ends(&bases, &name, "plan", &|x, m| apply(x, m), lo, hi, v);
            }
        }
        // The smallest array: (a) and (g), its edge (b).
        let n_entry = s["array"].as_f64().unwrap_or(1.0);
        match s["array_needed"].as_f64() {
            Some(n) => {
                let k = (n_entry / n).sqrt();
                if let Err(e) = self.holds(&bases, &|x| ARRAY_FLAGS.iter().for_each(|f| x.scale(f, k))) {
                    v('a', format!("{name} array of {n}: {e}"));
                }
                if let (Some(lo), Some(hi)) = (s["array_edge_low"].as_f64(), s["array_edge_high"].as_f64()) {
                    if hi > n * ROUNDING {
                        v('b', format!("{name} array edge {lo}-{hi} above the size offered {n}"));
                    }
                    if lo < 1.0 / ROUNDING {
                        v('b', format!("{name} array edge {lo}-{hi} below one sensor"));
                    }
                    // One sensor is a measured point: it fails where arrays are asked.
                    if (n_entry - 1.0).abs() < 1e-9
                        && lo < 0.9999
                        && results.iter().any(|r| r["score_low"].as_f64().is_some_and(|l| l > 2.0))
                    {
                        v(
                            'b',
                            format!("{name} array edge {lo}-{hi} reaches one sensor, which fails for sure"),
                        );
                    }
                    let at = |x: &mut SimArgs, m: f64| {
                        let k = (n_entry / m).sqrt();
                        ARRAY_FLAGS.iter().for_each(|f| x.scale(f, k));
                    };
                    // Larger arrays pass: the passing side is `hi`.
                    self.edge_ends(&bases, &name, "array", &at, hi.ceil(), lo.floor().max(1.0), v);
                }
            }
            None if s["advice"].as_array().is_some_and(|a| !a.is_empty())
                && s["verdict_own_tuning"] != "pass"
                && s["array_note"].is_null() =>
            {
                // Called impossible: the largest size must fail (at the
                // report's own seed, the report's runs).
                let k = (n_entry / 1024.0).sqrt();
                let mut sure_pass_everywhere = true;
                for b in &bases {
                    let mut a = b.clone();
                    ARRAY_FLAGS.iter().for_each(|f| a.scale(f, k));
                    match self.simulate(&a, 1, self.runs.get()) {
                        Some(sim) if sim.pass => {}
                        _ => sure_pass_everywhere = false,
                    }
                }
                if sure_pass_everywhere {
                    v(
                        'a',
                        format!("{name}: no array up to 1024 passes, yet 1024 passes every profile at seed 1"),
                    );
                }
            }
            None => {}
        }
        // The retuning: (g).
        if s["verdict"] == "pass" && s["verdict_own_tuning"] != "pass" {
            let rb: Vec<SimArgs> = reruns(&s["retuning"]["results"]);
            if let Err(e) = self.holds(&rb, &|_| {}) {
                v('g', format!("{name} retuning: {e}"));
            }
        }
        // At typical values: the retuning there, the array there.
        let typical = &s["typical"];
        if typical.is_object() {
            let tb: Vec<SimArgs> = reruns(&typical["results"]);
            if let Some(n) = typical["array_needed"].as_f64() {
                let k = (n_entry / n).sqrt();
                if let Err(e) = self.holds(&tb, &|x| ARRAY_FLAGS.iter().for_each(|f| x.scale(f, k))) {
                    v('a', format!("{name} array of {n} at typical values: {e}"));
                }
            }
            if typical["verdict"] == "pass" && typical["verdict_own_tuning"] != "pass" {
                let rb: Vec<SimArgs> = reruns(&typical["retuning"]["results"]);
                if let Err(e) = self.holds(&rb, &|_| {}) {
                    v('g', format!("{name} retuning at typical values: {e}"));
                }
            }
        }
    }

    /// (b): the ends of an edge interval simulated at the report's seed:
    /// the passing end (`pass_end`) must not fail for sure on any profile,
    /// the failing end must not pass for sure on every profile. `at`
    /// moves a base point to the line's value.
    #[allow(clippy::too_many_arguments)]
    fn edge_ends(
        &self,
        bases: &[SimArgs],
        name: &str,
        what: &str,
        at: &dyn Fn(&mut SimArgs, f64),
        pass_end: f64,
        fail_end: f64,
        v: &mut dyn FnMut(char, String),
    ) {
        let sims = |m: f64| -> Vec<Sim> {
            bases
                .iter()
                .filter_map(|b| {
                    let mut a = b.clone();
                    at(&mut a, m);
                    self.simulate(&a, 1, self.runs.get())
                })
                .collect()
        };
        let p = sims(pass_end);
        if p.iter().any(Sim::sure_fail) {
            v(
                'b',
                format!("{name} {what} edge: its passing end {pass_end:.4} fails for sure"),
            );
        }
        let f = sims(fail_end);
        if !f.is_empty() && f.iter().all(Sim::sure_pass) {
            v(
                'b',
                format!("{name} {what} edge: its failing end {fail_end:.4} passes for sure everywhere"),
            );
        }
    }
}

/// The `simulate` commands of a list of results (their `rerun`).
fn reruns(results: &Value) -> Vec<SimArgs> {
    results
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(|r| r["rerun"].as_str().and_then(SimArgs::from_rerun))
        .collect()
}

fn profile_of(a: &SimArgs) -> String {
    a.position("--profile").map_or(String::new(), |i| a.0[i + 1].clone())
}

fn filter_tag(s: &Value) -> String {
    match s["filter_variant"].as_str() {
        Some(f) if f != "basic" => format!(" ({f})"),
        _ => String::new(),
    }
}

/// (f): a Monte Carlo verdict whose interval holds 2 (no run diverged) is
/// UNDECIDED, and an UNDECIDED one's interval holds 2.
fn undecided_as_documented(s: &Value, name: &str, v: &mut dyn FnMut(char, String)) {
    for r in s["results"].as_array().into_iter().flatten() {
        if r["method"] != "monte-carlo" || r["diverged_runs"].as_u64().unwrap_or(0) > 0 {
            continue;
        }
        let (Some(lo), Some(hi)) = (r["score_low"].as_f64(), r["score_high"].as_f64()) else {
            continue;
        };
        let holds_two = lo <= 2.0 && 2.0 <= hi;
        let undecided = r["verdict"] == "undecided";
        if holds_two != undecided {
            v(
                'f',
                format!(
                    "{name} {}: {} with interval {lo:.3}-{hi:.3} at {} runs",
                    r["profile"].as_str().unwrap_or(""),
                    r["verdict"],
                    r["runs"]
                ),
            );
        }
    }
}

/// The exit status interface.md documents for a report (`mode` auto,
/// fresh or table).
pub fn expected_status(report: &Value, mode: &str) -> i32 {
    let sensors: Vec<&Value> = report["sensors"].as_array().into_iter().flatten().collect();
    let sure_fail = |s: &Value| {
        s["verdict"] == "fail"
            && (mode != "table"
                || s["results"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .any(|r| r["verdict"] == "fail" && r["marginal"] == false))
    };
    if sensors.iter().any(|s| sure_fail(s)) {
        1
    } else if sensors
        .iter()
        .any(|s| s["verdict"] == "pass" && s["verdict_if_typical"] == "fail")
    {
        4
    } else if sensors.iter().any(|s| s["verdict"] == "undecided") {
        5
    } else if mode == "table"
        && sensors.iter().any(|s| {
            s["results"]
                .as_array()
                .into_iter()
                .flatten()
                .any(|r| r["marginal"] == true)
        })
    {
        3
    } else {
        0
    }
}

/// (d): in the first table of a Markdown report, a row that reads FAIL
/// for a sensor whose headline passes says so in the same row.
fn first_table_carries_headline(md: &str, sensors: &[Value], v: &mut dyn FnMut(char, String)) {
    let rows: Vec<&str> = md
        .lines()
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .collect();
    let Some(header) = rows.first() else {
        v('d', "no table in the Markdown report".into());
        return;
    };
    let cols: Vec<&str> = header.split('|').map(str::trim).collect();
    let verdict_col = cols.iter().position(|c| *c == "verdict");
    let array_col = cols.iter().position(|c| *c == "array");
    for row in rows.iter().skip(2) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let (Some(vc), Some(ac)) = (verdict_col, array_col) else {
            return;
        };
        let (Some(cell), Some(array)) = (cells.get(vc), cells.get(ac)) else {
            continue;
        };
        let headline_pass = sensors
            .iter()
            .any(|s| s["array"].as_u64() == array.parse::<u64>().ok() && s["verdict"] == "pass");
        if headline_pass && cell.contains("FAIL") && !row.contains("PASS") {
            v('d', format!("first table: `{}` where the headline passes", row.trim()));
        }
    }
}

/// (e): a confident table answer agrees with auto's verdict; table advice
/// auto would not give (a sufficient limit where auto finds none) is
/// marked unsure.
pub fn table_agrees_with_auto(table: &Value, auto: &Value, v: &mut dyn FnMut(char, String)) {
    let empty = vec![];
    let ts = table["sensors"].as_array().unwrap_or(&empty);
    let as_ = auto["sensors"].as_array().unwrap_or(&empty);
    for (t, a) in ts.iter().zip(as_) {
        for (tr, ar) in t["results"]
            .as_array()
            .unwrap_or(&empty)
            .iter()
            .zip(a["results"].as_array().unwrap_or(&empty))
        {
            if tr["confidence"] == "confident" && ar["verdict"] != "undecided" && tr["verdict"] != ar["verdict"] {
                v(
                    'e',
                    format!(
                        "x{} {}: table says {} with confidence ({:.2}), auto {} ({:.2})",
                        t["array"],
                        tr["profile"].as_str().unwrap_or(""),
                        tr["verdict"],
                        tr["score"].as_f64().unwrap_or(f64::NAN),
                        ar["verdict"],
                        ar["score"].as_f64().unwrap_or(f64::NAN)
                    ),
                );
            }
        }
        if t["verdict_own_tuning"] != a["verdict_own_tuning"] {
            continue;
        }
        for ta in t["advice"].as_array().unwrap_or(&empty) {
            let p = &ta["parameter"];
            let auto_limit = a["advice"]
                .as_array()
                .unwrap_or(&empty)
                .iter()
                .find(|x| x["parameter"] == *p)
                .map(|x| x["limit"].clone());
            if ta["limit"].is_number() && auto_limit.is_some_and(|l| l.is_null()) && ta["unsure"] != true {
                v(
                    'e',
                    format!(
                        "x{} {}: table advice limit {} where auto finds none, unmarked",
                        t["array"], p, ta["limit"]
                    ),
                );
            }
        }
    }
}
