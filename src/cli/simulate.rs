//! `imucheck simulate`: one Monte Carlo point with every parameter
//! explicit (interface.md). Arguments are parsed here, with their units,
//! into a validated [`PointSpec`]; output as a table or JSON.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use comfy_table::{Table, presets::UTF8_FULL_CONDENSED};
use nalgebra::Vector3;
use serde::Serialize;

use crate::cli::scenario::ProfileSource;
use crate::error::{Error, Result};
use crate::mc::montecarlo::{PointResult, PointSpec, PreparedProfile, run_point};
use crate::mc::point::{ACCEL_QUANT, AccelHigherOrder, BiasPsds, ErrorSds, GYRO_QUANT, GyroHigherOrder, Level};
use crate::units::{Dimension, parse_quantity};

/// Output format of `simulate`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SimFormat {
    Table,
    Json,
}

/// The options of `imucheck simulate` ("low": strings as typed).
#[derive(Args, Debug, Clone)]
pub struct SimulateArgs {
    /// Truth motion: car, quadcopter, or a Groves CSV profile.
    #[arg(long, default_value = "car")]
    pub profile: String,
    /// Monte Carlo runs.
    #[arg(long, default_value = "100")]
    pub runs: String,
    /// Seed of the run streams.
    #[arg(long, default_value = "1")]
    pub seed: String,
    /// Accelerometer bias SD, e.g. `1 mg`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_bias: Option<String>,
    /// Gyro bias SD, e.g. `10 deg/h`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_bias: Option<String>,
    /// Accelerometer noise root-PSD, e.g. `100 ug/rtHz`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_noise: Option<String>,
    /// Gyro noise root-PSD, e.g. `0.01 deg/rth`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_noise: Option<String>,
    /// Accelerometer higher-order level: tactical, low, medium, high, very-high.
    #[arg(long)]
    pub accel_ho: Option<String>,
    /// Accelerometer scale-factor SD, e.g. `0.06 %` (with --accel-cross, instead of --accel-ho).
    #[arg(long, allow_hyphen_values = true)]
    pub accel_sf: Option<String>,
    /// Accelerometer cross-axis SD, e.g. `0.025 %` or `0.1 deg`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_cross: Option<String>,
    /// Gyro higher-order level: tactical, low, medium, high, very-high.
    #[arg(long)]
    pub gyro_ho: Option<String>,
    /// Gyro scale-factor SD (with --gyro-cross and --gyro-g, instead of --gyro-ho).
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_sf: Option<String>,
    /// Gyro cross-axis SD.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_cross: Option<String>,
    /// Gyro g-dependent bias SD, e.g. `1 deg/h/g`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_g: Option<String>,
    /// The filter's accelerometer bias random-walk PSD (m^2/s^5).
    #[arg(long, default_value = "1e-7", allow_hyphen_values = true)]
    pub accel_bias_psd: String,
    /// The filter's gyro bias random-walk PSD (rad^2/s^3).
    #[arg(long, default_value = "2e-12", allow_hyphen_values = true)]
    pub gyro_bias_psd: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: SimFormat,
    /// Also draw the worst state's RMSE, 2 sigma and a few runs to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Most runs one point may ask for.
pub const MAX_RUNS: usize = 100_000;

fn quantity(flag: &str, v: &Option<String>, dim: Dimension, example: &str) -> Result<f64> {
    let text = v
        .as_deref()
        .ok_or_else(|| Error::flag(flag, format!("is required: {dim}, e.g. `{flag} \"{example}\"`")))?;
    let x = parse_quantity(text, dim).map_err(|m| Error::flag(flag, m))?;
    if x < 0.0 {
        return Err(Error::flag(flag, format!("`{text}` is negative; an SD must be >= 0")));
    }
    Ok(x)
}

/// A bias random-walk PSD: a number, optionally followed by its SI unit.
pub fn parse_psd(flag: &str, text: &str, si_unit: &str) -> Result<f64> {
    let t = text.trim();
    let num = t.strip_suffix(si_unit).unwrap_or(t).trim();
    let v: f64 = num
        .parse()
        .map_err(|_| Error::flag(flag, format!("`{text}` is not a number (in {si_unit})")))?;
    if !v.is_finite() || v < 0.0 {
        return Err(Error::flag(
            flag,
            format!("`{text}` must be a finite number >= 0 (in {si_unit})"),
        ));
    }
    Ok(v)
}

/// `--runs`, `--seed` and the two bias random-walk PSD options, shared by
/// `simulate` and `check`.
pub fn parse_run_options(runs: &str, seed: &str, accel_psd: &str, gyro_psd: &str) -> Result<(usize, u64, BiasPsds)> {
    let n: usize = runs
        .trim()
        .parse()
        .map_err(|_| Error::flag("--runs", format!("`{runs}` is not a whole number")))?;
    if n == 0 || n > MAX_RUNS {
        return Err(Error::flag("--runs", format!("found {n}; allowed 1 to {MAX_RUNS}")));
    }
    let seed: u64 = seed
        .trim()
        .parse()
        .map_err(|_| Error::flag("--seed", format!("`{seed}` is not a whole number >= 0")))?;
    let psds = BiasPsds {
        accel: parse_psd("--accel-bias-psd", accel_psd, "m^2/s^5")?,
        gyro: parse_psd("--gyro-bias-psd", gyro_psd, "rad^2/s^3")?,
    };
    Ok((n, seed, psds))
}

fn level(flag: &str, v: &str) -> Result<Level> {
    Level::parse(v).ok_or_else(|| {
        Error::flag(
            flag,
            format!("`{v}` is not a level; allowed: tactical, low, medium, high, very-high"),
        )
    })
}

impl SimulateArgs {
    /// The validated point and its profile source ("high" layer, SI).
    pub fn validate(&self) -> Result<(ProfileSource, PointSpec)> {
        let (runs, seed, psds) = parse_run_options(&self.runs, &self.seed, &self.accel_bias_psd, &self.gyro_bias_psd)?;
        let accel_ho = match (&self.accel_ho, &self.accel_sf, &self.accel_cross) {
            (Some(l), None, None) => level("--accel-ho", l)?.accel(),
            (None, sf @ Some(_), cross @ Some(_)) => AccelHigherOrder {
                scale_factor: quantity("--accel-sf", sf, Dimension::Ratio, "0.06 %")?,
                cross_axis: quantity("--accel-cross", cross, Dimension::RatioOrAngle, "0.025 %")?,
            },
            (Some(_), _, _) => {
                return Err(Error::flag(
                    "--accel-ho",
                    "give either --accel-ho or --accel-sf with --accel-cross, not both",
                ));
            }
            (None, None, None) => {
                return Err(Error::flag(
                    "--accel-ho",
                    "is required (or --accel-sf with --accel-cross): tactical, low, medium, high, very-high",
                ));
            }
            (None, None, Some(_)) => return Err(Error::flag("--accel-sf", "is required with --accel-cross")),
            (None, Some(_), None) => return Err(Error::flag("--accel-cross", "is required with --accel-sf")),
        };
        let gyro_ho = match (&self.gyro_ho, &self.gyro_sf, &self.gyro_cross, &self.gyro_g) {
            (Some(l), None, None, None) => level("--gyro-ho", l)?.gyro(),
            (None, Some(_), Some(_), Some(_)) => GyroHigherOrder {
                scale_factor: quantity("--gyro-sf", &self.gyro_sf, Dimension::Ratio, "0.03 %")?,
                cross_axis: quantity("--gyro-cross", &self.gyro_cross, Dimension::RatioOrAngle, "0.02 %")?,
                g_sensitivity: quantity("--gyro-g", &self.gyro_g, Dimension::GSensitivity, "1 deg/h/g")?,
            },
            (Some(_), _, _, _) => {
                return Err(Error::flag(
                    "--gyro-ho",
                    "give either --gyro-ho or --gyro-sf, --gyro-cross and --gyro-g, not both",
                ));
            }
            (None, None, None, None) => {
                return Err(Error::flag(
                    "--gyro-ho",
                    "is required (or --gyro-sf, --gyro-cross and --gyro-g): tactical, low, medium, high, very-high",
                ));
            }
            (None, sf, cross, _) => {
                let missing = if sf.is_none() {
                    "--gyro-sf"
                } else if cross.is_none() {
                    "--gyro-cross"
                } else {
                    "--gyro-g"
                };
                return Err(Error::flag(
                    missing,
                    "is required with the other explicit gyro higher-order options",
                ));
            }
        };
        let sds = ErrorSds {
            accel_bias: Vector3::repeat(quantity(
                "--accel-bias",
                &self.accel_bias,
                Dimension::Acceleration,
                "1 mg",
            )?),
            gyro_bias: Vector3::repeat(quantity(
                "--gyro-bias",
                &self.gyro_bias,
                Dimension::AngularRate,
                "10 deg/h",
            )?),
            accel_noise: quantity("--accel-noise", &self.accel_noise, Dimension::AccelNoise, "100 ug/rtHz")?,
            gyro_noise: quantity("--gyro-noise", &self.gyro_noise, Dimension::RateNoise, "0.01 deg/rth")?,
            accel_ho,
            gyro_ho,
            accel_quant: ACCEL_QUANT,
            gyro_quant: GYRO_QUANT,
        };
        let source = match self.profile.as_str() {
            "car" | "quadcopter" => ProfileSource::BuiltIn(self.profile.clone()),
            p => ProfileSource::File(PathBuf::from(p)),
        };
        Ok((source, PointSpec { sds, psds, runs, seed }))
    }
}

#[derive(Serialize)]
struct JsonState {
    name: &'static str,
    score: Option<f64>,
    exceed_fraction: f64,
}

#[derive(Serialize)]
struct JsonFilter {
    accel_bias_psd: f64,
    gyro_bias_psd: f64,
}

/// The JSON of interface.md, "imucheck simulate".
#[derive(Serialize)]
pub struct JsonPoint {
    profile: String,
    runs: usize,
    seed: u64,
    pass: bool,
    score: Option<f64>,
    worst_state: &'static str,
    exceed_fraction: f64,
    states: Vec<JsonState>,
    diverged_runs: usize,
    elapsed_s: f64,
    filter: JsonFilter,
}

/// Finite numbers as themselves, infinities (no run completed) as null.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

impl JsonPoint {
    pub fn new(r: &PointResult, elapsed_s: f64) -> Self {
        JsonPoint {
            profile: r.profile.clone(),
            runs: r.runs,
            seed: r.seed,
            pass: r.pass,
            score: finite(r.score),
            worst_state: r.worst.name,
            exceed_fraction: r.worst.exceed_fraction,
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
            filter: JsonFilter {
                accel_bias_psd: r.psds.accel,
                gyro_bias_psd: r.psds.gyro,
            },
        }
    }
}

/// The human-readable report of one point.
pub fn table(r: &PointResult, elapsed_s: f64) -> String {
    let mut out = String::new();
    let verdict = if r.pass { "PASS" } else { "FAIL" };
    out.push_str(&format!(
        "{verdict}: profile {}, {} runs (seed {}), score {:.3} on {} ({:.1} % of epochs above 2 sigma), {} diverged, {:.2} s\n",
        r.profile,
        r.runs,
        r.seed,
        r.score,
        r.worst.name,
        100.0 * r.worst.exceed_fraction,
        r.diverged_runs,
        elapsed_s
    ));
    out.push_str(&format!(
        "filter bias random-walk PSDs: accel {:e} m^2/s^5, gyro {:e} rad^2/s^3; pass iff score <= 2\n",
        r.psds.accel, r.psds.gyro
    ));
    let mut t = Table::new();
    t.load_style(UTF8_FULL_CONDENSED);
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

/// Run `simulate`: print the result; exit status 0 pass, 1 fail.
pub fn cmd_simulate(args: &SimulateArgs) -> Result<i32> {
    let (source, spec) = args.validate()?;
    let profile = crate::cli::load_profile(&source).map_err(|mut e| {
        if e.file == std::path::Path::new("<profile>") {
            e = Error::flag("--profile", e.message);
        }
        e
    })?;
    let name = match &source {
        ProfileSource::BuiltIn(n) => n.clone(),
        ProfileSource::File(p) => p.display().to_string(),
    };
    let prep = PreparedProfile::new(&name, &profile)?;
    let start = Instant::now();
    let result = run_point(&prep, &spec);
    let elapsed = start.elapsed().as_secs_f64();
    match args.format {
        SimFormat::Table => print!("{}", table(&result, elapsed)),
        SimFormat::Json => {
            let json = serde_json::to_string_pretty(&JsonPoint::new(&result, elapsed))
                .map_err(|e| Error::new("<stdout>", e.to_string()))?;
            println!("{json}");
        }
    }
    if let Some(path) = &args.plot {
        std::fs::write(path, crate::cli::plot::point_svg(&result)).map_err(|e| Error::io(path, &e))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(if result.pass { 0 } else { 1 })
}
