//! The datasheet file (`../shared/interface.md`, "The datasheet file"): an
//! IMU described as its datasheet prints it, values with units, converted
//! here (once) to the SDs of a Monte Carlo point.
//!
//! A '±' figure is `sigma` SDs (1 unless the datasheet says otherwise);
//! noise densities are RMS figures and are not divided. Figures the
//! datasheet does not give (scale factor, cross-axis, g-sensitivity) may be
//! left out: the tactical-grade value of method.md §3 is then assumed (the
//! most favourable), and every report says so and that the verdict depends
//! on it (a fail stands; a pass may not).

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;
use serde_saphyr::Spanned;

use crate::error::{Error, Result};
use crate::mc::point::{ACCEL_QUANT, AccelHigherOrder, ErrorSds, GYRO_QUANT, GyroHigherOrder, Level};
use crate::units::{Dimension, parse_quantity};

/// Largest array a datasheet may declare.
pub const MAX_ARRAY: u32 = 1024;

#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum Scalar {
    Text(String),
    Number(f64),
}

#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum Figure {
    One(Scalar),
    Three(Vec<Scalar>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAccel {
    bias: Spanned<Figure>,
    noise: Spanned<Figure>,
    scale_factor: Option<Spanned<Figure>>,
    cross_axis: Option<Spanned<Figure>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGyro {
    bias: Spanned<Figure>,
    noise: Spanned<Figure>,
    scale_factor: Option<Spanned<Figure>>,
    cross_axis: Option<Spanned<Figure>>,
    g_sensitivity: Option<Spanned<Figure>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDatasheet {
    name: String,
    source: String,
    sigma: Option<Spanned<f64>>,
    accelerometer: RawAccel,
    gyroscope: RawGyro,
    array: Option<Spanned<f64>>,
}

/// A validated datasheet, SI, 1-sigma.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    pub file: PathBuf,
    pub name: String,
    pub source: String,
    /// How many SDs a '±' figure is.
    pub sigma: f64,
    /// The single-triad SDs (before any array averaging).
    pub sds: ErrorSds,
    /// Triads averaged (1 = a single sensor).
    pub array: u32,
    /// What was assumed where the datasheet is silent (empty if nothing).
    pub assumptions: Vec<String>,
}

struct Ctx<'a> {
    path: &'a Path,
}

impl Ctx<'_> {
    fn err(&self, field: &str, line: u64, msg: impl Into<String>) -> Error {
        let e = Error::new(self.path, msg).in_field(field);
        if line > 0 { e.at_line(line as usize) } else { e }
    }

    /// One scalar figure as a non-negative finite SI value.
    fn scalar(&self, field: &str, line: u64, s: &Scalar, dim: Dimension) -> Result<f64> {
        let v = match s {
            Scalar::Text(t) => parse_quantity(t, dim).map_err(|m| self.err(field, line, m))?,
            Scalar::Number(x) => {
                return Err(self.err(
                    field,
                    line,
                    format!("found the bare number {x}; {dim} needs a unit: {}", dim.allowed()),
                ));
            }
        };
        if v < 0.0 {
            return Err(self.err(
                field,
                line,
                format!(
                    "found a negative value ({v} {}); figures are magnitudes >= 0",
                    dim.display_unit()
                ),
            ));
        }
        Ok(v)
    }

    /// A figure given once (all axes) or as x, y, z.
    fn vector(&self, field: &str, f: &Spanned<Figure>, dim: Dimension) -> Result<Vector3<f64>> {
        let line = f.referenced.line();
        match &f.value {
            Figure::One(s) => Ok(Vector3::repeat(self.scalar(field, line, s, dim)?)),
            Figure::Three(v) if v.len() == 3 => Ok(Vector3::new(
                self.scalar(field, line, &v[0], dim)?,
                self.scalar(field, line, &v[1], dim)?,
                self.scalar(field, line, &v[2], dim)?,
            )),
            Figure::Three(v) => Err(self.err(
                field,
                line,
                format!("found a list of {}; give one value or three (x, y, z)", v.len()),
            )),
        }
    }

    /// A figure that is one number for the triad (the largest axis is taken
    /// if three are given: the method's SDs are per sensor, not per axis).
    fn single(&self, field: &str, f: &Spanned<Figure>, dim: Dimension) -> Result<f64> {
        Ok(self.vector(field, f, dim)?.max())
    }

    fn ratio(&self, field: &str, f: &Spanned<Figure>, dim: Dimension) -> Result<f64> {
        let v = self.single(field, f, dim)?;
        if v >= 1.0 {
            return Err(self.err(
                field,
                f.referenced.line(),
                format!(
                    "found {:.4} %; a scale factor or cross-axis error must be below 100 %",
                    v * 100.0
                ),
            ));
        }
        Ok(v)
    }
}

/// Say in datasheet terms what serde's untagged-enum message means.
fn explain(mut e: Error) -> Error {
    if e.message.contains("untagged enum Figure") || e.message.contains("untagged enum Scalar") {
        e.message = "expected a value with a unit (e.g. `1 mg`) or a list of three (x, y, z)".into();
    }
    e
}

impl Ctx<'_> {
    /// An optional figure: ratios checked below 100 %, others as given.
    fn ratio_or_value(&self, field: &str, f: &Spanned<Figure>, dim: Dimension) -> Result<f64> {
        match dim {
            Dimension::Ratio | Dimension::RatioOrAngle => self.ratio(field, f, dim),
            _ => self.single(field, f, dim),
        }
    }
}

impl Datasheet {
    /// Read and validate a datasheet file.
    pub fn read(path: &Path) -> Result<Datasheet> {
        let raw: RawDatasheet = crate::yaml::read_yaml(path).map_err(explain)?;
        Datasheet::from_raw(raw, path)
    }

    /// Parse and validate datasheet text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Datasheet> {
        let raw: RawDatasheet = crate::yaml::parse_yaml(text, path).map_err(explain)?;
        Datasheet::from_raw(raw, path)
    }

    fn from_raw(raw: RawDatasheet, path: &Path) -> Result<Datasheet> {
        let c = Ctx { path };
        if raw.name.trim().is_empty() {
            return Err(Error::new(path, "is empty; name the sensor").in_field("name"));
        }
        if raw.source.trim().is_empty() {
            return Err(Error::new(
                path,
                "is empty; say where every figure came from (document, revision, section)",
            )
            .in_field("source"));
        }
        let sigma = match &raw.sigma {
            None => 1.0,
            Some(s) if s.value.is_finite() && s.value > 0.0 => s.value,
            Some(s) => {
                return Err(c.err(
                    "sigma",
                    s.referenced.line(),
                    format!(
                        "found {}; sigma (SDs per '±' figure) must be a finite number > 0",
                        s.value
                    ),
                ));
            }
        };
        let array = match &raw.array {
            None => 1,
            Some(a) if a.value.fract() == 0.0 && a.value >= 1.0 && a.value <= f64::from(MAX_ARRAY) => a.value as u32,
            Some(a) => {
                return Err(c.err(
                    "array",
                    a.referenced.line(),
                    format!(
                        "found {}; an array is a whole number of triads from 1 to {MAX_ARRAY}",
                        a.value
                    ),
                ));
            }
        };
        let a = &raw.accelerometer;
        let g = &raw.gyroscope;
        let tactical_a = Level::Tactical.accel();
        let tactical_g = Level::Tactical.gyro();
        let mut assumptions = Vec::new();
        let mut optional =
            |name: &str, f: &Option<Spanned<Figure>>, dim: Dimension, assumed: f64, shown: &str| -> Result<f64> {
                match f {
                    Some(f) => Ok(c.ratio_or_value(name, f, dim)? / sigma),
                    None => {
                        assumptions.push(format!(
                            "{name} not given: assumed {shown} (tactical grade, method.md §3)"
                        ));
                        Ok(assumed)
                    }
                }
            };
        let accel_ho = AccelHigherOrder {
            scale_factor: optional(
                "accelerometer.scale_factor",
                &a.scale_factor,
                Dimension::Ratio,
                tactical_a.scale_factor,
                "0.06 %",
            )?,
            cross_axis: optional(
                "accelerometer.cross_axis",
                &a.cross_axis,
                Dimension::RatioOrAngle,
                tactical_a.cross_axis,
                "0.025 %",
            )?,
        };
        let gyro_ho = GyroHigherOrder {
            scale_factor: optional(
                "gyroscope.scale_factor",
                &g.scale_factor,
                Dimension::Ratio,
                tactical_g.scale_factor,
                "0.03 %",
            )?,
            cross_axis: optional(
                "gyroscope.cross_axis",
                &g.cross_axis,
                Dimension::RatioOrAngle,
                tactical_g.cross_axis,
                "0.02 %",
            )?,
            g_sensitivity: optional(
                "gyroscope.g_sensitivity",
                &g.g_sensitivity,
                Dimension::GSensitivity,
                tactical_g.g_sensitivity,
                "1 deg/h/g",
            )?,
        };
        let sds = ErrorSds {
            accel_bias: c.vector("accelerometer.bias", &a.bias, Dimension::Acceleration)? / sigma,
            gyro_bias: c.vector("gyroscope.bias", &g.bias, Dimension::AngularRate)? / sigma,
            accel_noise: c.single("accelerometer.noise", &a.noise, Dimension::AccelNoise)?,
            gyro_noise: c.single("gyroscope.noise", &g.noise, Dimension::RateNoise)?,
            accel_ho,
            gyro_ho,
            accel_quant: ACCEL_QUANT,
            gyro_quant: GYRO_QUANT,
        };
        Ok(Datasheet {
            file: path.to_path_buf(),
            name: raw.name,
            source: raw.source,
            sigma,
            sds,
            array,
            assumptions,
        })
    }
}
