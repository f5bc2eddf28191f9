//! Parsing of the options `simulate` and `check` share, and of quantities
//! typed on the command line ("low" strings to "high" SI values).

use clap::Args;

use crate::error::{Error, Result};
use crate::mc::point::{BiasPsdTuning, Level, MAX_ARRAY, TuningRule};
use crate::units::{Dimension, parse_quantity, split_number};

/// Most runs one point may ask for.
/// Engineering choice (interface.md, `--runs`): 1000x the method's 100.
pub const MAX_RUNS: usize = 100_000;

pub fn quantity(flag: &str, v: &Option<String>, dim: Dimension, example: &str) -> Result<f64> {
    let text = v
        .as_deref()
        .ok_or_else(|| Error::flag(flag, format!("is required: {dim}, e.g. `{flag} \"{example}\"`")))?;
    let x = parse_quantity(text, dim).map_err(|m| Error::flag(flag, m))?;
    if x < 0.0 {
        return Err(Error::flag(flag, format!("`{text}` is negative; an SD must be >= 0")));
    }
    Ok(x)
}

/// A fixed bias random-walk PSD: a finite number > 0, optionally followed
/// by its SI unit (no other unit is accepted: these PSDs have no datasheet
/// spelling).
pub fn parse_psd(flag: &str, text: &str, si_unit: &str) -> Result<f64> {
    let (v, unit) = split_number(text).ok_or_else(|| {
        Error::flag(
            flag,
            format!("`{text}` is not a number; give the PSD in {si_unit}, e.g. `{flag} 1e-7`"),
        )
    })?;
    let canon = |u: &str| u.chars().filter(|c| !c.is_whitespace()).collect::<String>();
    if !unit.is_empty() && canon(unit) != si_unit {
        return Err(Error::flag(
            flag,
            format!("`{text}` has unit `{unit}`; allowed: {si_unit} (or a bare number in {si_unit})"),
        ));
    }
    if !v.is_finite() || v <= 0.0 {
        return Err(Error::flag(
            flag,
            format!("found {v}; allowed a finite number > 0 (in {si_unit})"),
        ));
    }
    Ok(v)
}

/// Monte Carlo and filter-tuning options shared by `simulate` and `check`
/// ("low": strings as typed).
#[derive(Args, Debug, Clone)]
pub struct RunOptions {
    /// Monte Carlo runs per point.
    #[arg(long, default_value = "100")]
    pub runs: String,
    /// Seed of the run streams.
    #[arg(long, default_value = "1")]
    pub seed: String,
    /// T_b of the filter's bias random-walk PSDs: per axis (bias SD)^2 / T_b.
    #[arg(long, default_value = "1000 s", allow_hyphen_values = true)]
    pub bias_psd_time: String,
    /// Fix the filter's accelerometer bias random-walk PSD (m^2/s^5) instead of the rule.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_bias_psd: Option<String>,
    /// Fix the filter's gyro bias random-walk PSD (rad^2/s^3) instead of the rule.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_bias_psd: Option<String>,
    /// The filter-tuning rule: `designer` (the headline: one bias sigma for P0 and the random walk,
    /// at least 1 mg and 10 deg/h) or `study` (the study's, which makes small biases fail).
    #[arg(long, default_value = "designer")]
    pub tuning: String,
}

impl RunOptions {
    /// Runs, seed and the bias-PSD tuning, validated ("high", SI).
    pub fn validate(&self) -> Result<(usize, u64, BiasPsdTuning)> {
        let n: usize = self
            .runs
            .trim()
            .parse()
            .map_err(|_| Error::flag("--runs", format!("`{}` is not a whole number", self.runs)))?;
        if n == 0 || n > MAX_RUNS {
            return Err(Error::flag("--runs", format!("found {n}; allowed 1 to {MAX_RUNS}")));
        }
        let seed: u64 = self
            .seed
            .trim()
            .parse()
            .map_err(|_| Error::flag("--seed", format!("`{}` is not a whole number >= 0", self.seed)))?;
        let time =
            parse_quantity(&self.bias_psd_time, Dimension::Duration).map_err(|m| Error::flag("--bias-psd-time", m))?;
        if time <= 0.0 {
            return Err(Error::flag(
                "--bias-psd-time",
                format!("`{}` must be a duration > 0", self.bias_psd_time),
            ));
        }
        let fixed =
            |flag: &str, v: &Option<String>, unit: &str| v.as_deref().map(|t| parse_psd(flag, t, unit)).transpose();
        let rule = TuningRule::parse(&self.tuning).ok_or_else(|| {
            Error::flag(
                "--tuning",
                format!("`{}` is not a tuning rule; allowed: designer, study", self.tuning),
            )
        })?;
        let tuning = BiasPsdTuning {
            rule,
            time,
            accel: fixed("--accel-bias-psd", &self.accel_bias_psd, "m^2/s^5")?,
            gyro: fixed("--gyro-bias-psd", &self.gyro_bias_psd, "rad^2/s^3")?,
            ..BiasPsdTuning::default()
        };
        Ok((n, seed, tuning))
    }
}

pub fn level(flag: &str, v: &str) -> Result<Level> {
    Level::parse(v).ok_or_else(|| {
        Error::flag(
            flag,
            format!("`{v}` is not a level; allowed: tactical, low, medium, high, very-high, extreme"),
        )
    })
}

/// An `--array` size: a whole number from 1 to [`MAX_ARRAY`].
pub fn array_size(s: &str) -> Result<u32> {
    match s.trim().parse::<u32>() {
        Ok(n) if (1..=MAX_ARRAY).contains(&n) => Ok(n),
        _ => Err(Error::flag(
            "--array",
            format!("`{s}` is not an array size; allowed whole numbers 1 to {MAX_ARRAY}"),
        )),
    }
}

/// The filter variant `--filter` names (docs/method.md §1 "Richer filters").
pub fn filter_variant(text: &str) -> Result<crate::sim::kf_terms::FilterVariant> {
    crate::sim::kf_terms::FilterVariant::parse(text.trim()).ok_or_else(|| {
        Error::flag(
            "--filter",
            format!("`{text}` is not a filter; allowed: basic, sf, sfc, full"),
        )
    })
}
/// The subcommands, for "did you mean" (clap's own list, and `help`: a
/// test holds the two together, tests/it/cli.rs).
pub const COMMANDS: [&str; 9] = [
    "profile",
    "trace",
    "simulate",
    "check",
    "boundary",
    "cache",
    "completions",
    "man",
    "help",
];
