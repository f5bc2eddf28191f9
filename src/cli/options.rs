//! Parsing of the options `simulate` and `check` share, and of quantities
//! typed on the command line ("low" strings to "high" SI values).

use crate::error::{Error, Result};
use crate::mc::point::{BiasPsds, Level};
use crate::units::{Dimension, parse_quantity};

/// Most runs one point may ask for.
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

pub fn level(flag: &str, v: &str) -> Result<Level> {
    Level::parse(v).ok_or_else(|| {
        Error::flag(
            flag,
            format!("`{v}` is not a level; allowed: tactical, low, medium, high, very-high"),
        )
    })
}
