//! The datasheet file (docs/interface.md, "The datasheet file"): an
//! IMU described as its datasheet prints it, values with units, converted
//! here (once) to the SDs of a Monte Carlo point.
//!
//! A '±' figure is `sigma` SDs (1 unless the datasheet says otherwise);
//! noise densities are RMS figures and are not divided. Figures the
//! datasheet does not give (scale factor, cross-axis, g-sensitivity) may be
//! left out: they are then judged twice, at the tactical-grade value of
//! method.md §3 (the most favourable) and at a typical value for the
//! sensor's grade ([`Grade`]), and the report says which verdict holds
//! where.
//!
//! The file is read as a tree and checked field by field, so that every
//! problem in it is reported at once, in file order, each with its line,
//! the field as written, what was found and how to fix it.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::mc::point::{ACCEL_QUANT, AccelHigherOrder, ErrorSds, GYRO_QUANT, GyroHigherOrder, Level};
use crate::sim::earth::{DEG_TO_RAD, G_0};
use crate::units::{BOUND_HELP, Dimension, Quantity, parse_figure};
use crate::yaml::{Node, Spanned};

/// Largest array a datasheet may declare.
pub const MAX_ARRAY: u32 = 1024;

/// The class of a sensor, which sets the typical value assumed for a
/// figure its datasheet leaves out (the unfavourable end of the range the
/// verdict is judged over).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grade {
    /// Uncalibrated consumer MEMS (phone, drone, hobby parts).
    Consumer,
    /// Factory-calibrated MEMS IMU modules.
    Industrial,
    /// Tactical and navigation grade (the study's tactical level).
    Tactical,
}

/// Gyro bias SD at or above which an undeclared grade is taken as consumer.
pub const CONSUMER_GYRO_BIAS: f64 = 0.1 * DEG_TO_RAD;
/// Gyro bias SD at or above which an undeclared grade is industrial.
pub const INDUSTRIAL_GYRO_BIAS: f64 = 10.0 * DEG_TO_RAD / 3600.0;

impl Grade {
    pub fn name(self) -> &'static str {
        match self {
            Grade::Consumer => "consumer",
            Grade::Industrial => "industrial",
            Grade::Tactical => "tactical",
        }
    }

    fn parse(s: &str) -> Option<Grade> {
        match s.trim().to_lowercase().as_str() {
            "consumer" => Some(Grade::Consumer),
            "industrial" => Some(Grade::Industrial),
            "tactical" | "navigation" => Some(Grade::Tactical),
            _ => None,
        }
    }

    /// The grade a gyro bias SD suggests when the file names none.
    pub fn from_gyro_bias(sd: f64) -> Grade {
        if sd >= CONSUMER_GYRO_BIAS {
            Grade::Consumer
        } else if sd >= INDUSTRIAL_GYRO_BIAS {
            Grade::Industrial
        } else {
            Grade::Tactical
        }
    }

    /// Typical higher-order figures of the grade (SI, 1 sigma), the values
    /// a missing figure is also judged at.
    /// - consumer: 0.5 % scale factor and 1 % cross-axis for both sensors,
    ///   0.1 deg/s/g: the typical figures printed by the consumer parts of
    ///   shipped datasheets (`datasheets/`; ICM-20948 and ICM-42688-P sensitivity
    ///   tolerance ±0.5 %, LSM6DSOX ±0.5 % to MPU-6050 ±2 % cross-axis,
    ///   MPU-6050 family 0.1 º/s/g);
    /// - industrial: the study's "low" level (method.md §3);
    /// - tactical: the study's tactical level (the favourable values).
    pub fn typical(self) -> (AccelHigherOrder, GyroHigherOrder) {
        match self {
            Grade::Consumer => (
                AccelHigherOrder {
                    scale_factor: 0.005,
                    cross_axis: 0.01,
                },
                GyroHigherOrder {
                    scale_factor: 0.005,
                    cross_axis: 0.01,
                    g_sensitivity: 0.1 * DEG_TO_RAD / G_0,
                },
            ),
            Grade::Industrial => (Level::Low.accel(), Level::Low.gyro()),
            Grade::Tactical => (Level::Tactical.accel(), Level::Tactical.gyro()),
        }
    }
}

/// How the user wrote one figure: the unit as typed and SI per unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// The datasheet field, e.g. `gyroscope.noise`.
    pub field: &'static str,
    pub unit: String,
    pub to_si: f64,
}

/// A figure the datasheet leaves out.
#[derive(Clone, Debug, PartialEq)]
pub struct Missing {
    pub field: &'static str,
    /// The favourable value assumed (SI) and as text.
    pub favourable: f64,
    pub favourable_text: &'static str,
    /// The grade's typical value (SI) and as text.
    pub typical: f64,
    pub typical_text: String,
}

/// A validated datasheet, SI, 1-sigma.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    pub file: PathBuf,
    pub name: String,
    pub source: String,
    /// How many SDs a '±' figure is.
    pub sigma: f64,
    /// The single-triad SDs (before any array averaging), missing figures
    /// at their favourable values.
    pub sds: ErrorSds,
    /// Triads averaged (1 = a single sensor).
    pub array: u32,
    /// The sensor's grade, and whether the file named it (`grade:`, or
    /// `calibrated:`; else inferred from the gyro bias).
    pub grade: Grade,
    pub grade_given: bool,
    /// `calibrated:` as the file says it (a factory-calibrated module).
    pub calibrated: Option<bool>,
    /// Figures the datasheet does not give.
    pub missing: Vec<Missing>,
    /// What was assumed where the datasheet is silent (empty if nothing).
    pub assumptions: Vec<String>,
    /// How figures were read that the method takes otherwise than printed
    /// (which bias figure stands for the turn-on bias, bounds, `%FS`,
    /// zeros), each with its reason (docs/method.md §4).
    pub notes: Vec<String>,
    /// Units as written, for reports.
    pub written: Vec<Written>,
}

impl Datasheet {
    /// The single-triad SDs with every missing figure at its grade's
    /// typical value; None when nothing is missing or the typical values
    /// are the favourable ones.
    pub fn typical_sds(&self) -> Option<ErrorSds> {
        self.missing
            .iter()
            .any(|m| m.typical != m.favourable)
            .then(|| self.sds_with_missing(1.0))
    }

    /// The single-triad SDs with every missing figure a fraction `t` of
    /// the way (in log space) from its favourable (0) to its typical (1)
    /// value.
    pub fn sds_with_missing(&self, t: f64) -> ErrorSds {
        let mut s = self.sds;
        for m in &self.missing {
            let v = self.missing_at(m, t);
            match m.field {
                "accelerometer.scale_factor" => s.accel_ho.scale_factor = v,
                "accelerometer.cross_axis" => s.accel_ho.cross_axis = v,
                "gyroscope.scale_factor" => s.gyro_ho.scale_factor = v,
                "gyroscope.cross_axis" => s.gyro_ho.cross_axis = v,
                "gyroscope.g_sensitivity" => s.gyro_ho.g_sensitivity = v,
                _ => {}
            }
        }
        s
    }

    /// A missing figure's value a fraction `t` of the way from favourable
    /// to typical (log space).
    pub fn missing_at(&self, m: &Missing, t: f64) -> f64 {
        m.favourable * (m.typical / m.favourable).powf(t)
    }

    /// The unit the user wrote `field` in.
    pub fn written(&self, field: &str) -> Option<&Written> {
        self.written.iter().find(|w| w.field == field)
    }
}

/// The keys of each section: (key, required).
const TOP: [(&str, bool); 9] = [
    ("name", true),
    ("source", true),
    ("sigma", false),
    ("bound_sigma", false),
    ("grade", false),
    ("calibrated", false),
    ("accelerometer", true),
    ("gyroscope", true),
    ("array", false),
];
const ACCEL: [(&str, bool); 10] = [
    ("bias", false),
    ("turn_on_bias", false),
    ("zero_g_offset", false),
    ("bias_over_temperature", false),
    ("in_run_bias_stability", false),
    ("bias_instability", false),
    ("noise", true),
    ("scale_factor", false),
    ("cross_axis", false),
    ("range", false),
];
const GYRO: [(&str, bool); 11] = [
    ("bias", false),
    ("turn_on_bias", false),
    ("zero_rate_offset", false),
    ("bias_over_temperature", false),
    ("in_run_bias_stability", false),
    ("bias_instability", false),
    ("noise", true),
    ("scale_factor", false),
    ("cross_axis", false),
    ("g_sensitivity", false),
    ("range", false),
];

/// What a bias key of a datasheet stands for (docs/method.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BiasKind {
    /// The turn-on (run-to-run) bias: what the filter must estimate.
    TurnOn,
    /// The bias band over the operating temperatures.
    OverTemperature,
    /// The in-run bias stability (the Allan-deviation minimum).
    InRun,
}

/// The bias keys of a section and what each stands for.
fn bias_kind(key: &str) -> Option<BiasKind> {
    match key {
        "bias" | "turn_on_bias" | "zero_g_offset" | "zero_rate_offset" => Some(BiasKind::TurnOn),
        "bias_over_temperature" => Some(BiasKind::OverTemperature),
        "in_run_bias_stability" | "bias_instability" => Some(BiasKind::InRun),
        _ => None,
    }
}

/// Names datasheets use for the keys (a synonym points to its key).
const SYNONYMS: [(&str, &str); 31] = [
    ("offset", "bias"),
    ("zero_rate", "zero_rate_offset"),
    ("zero_rate_output", "zero_rate_offset"),
    ("zero_rate_level", "zero_rate_offset"),
    ("zro", "zero_rate_offset"),
    ("zero_g", "zero_g_offset"),
    ("zero_g_level", "zero_g_offset"),
    ("bias_sd", "bias"),
    ("bias_stability", "in_run_bias_stability"),
    ("in_run_bias", "in_run_bias_stability"),
    ("bias_repeatability", "turn_on_bias"),
    ("full_scale", "range"),
    ("full_scale_range", "range"),
    ("fsr", "range"),
    ("noise_density", "noise"),
    ("arw", "noise"),
    ("vrw", "noise"),
    ("angle_random_walk", "noise"),
    ("velocity_random_walk", "noise"),
    ("sensitivity", "scale_factor"),
    ("scale", "scale_factor"),
    ("sf", "scale_factor"),
    ("misalignment", "cross_axis"),
    ("cross_axis_sensitivity", "cross_axis"),
    ("g_sens", "g_sensitivity"),
    ("linear_acceleration_sensitivity", "g_sensitivity"),
    ("accel", "accelerometer"),
    ("accelerometers", "accelerometer"),
    ("gyro", "gyroscope"),
    ("gyros", "gyroscope"),
    ("gyroscopes", "gyroscope"),
];

/// "did you mean" for an unknown key in a section with `keys`.
fn suggestion(key: &str, keys: &[&str], section: &str) -> String {
    let k = key.trim().to_lowercase().replace(['-', ' '], "_");
    if let Some((_, to)) = SYNONYMS.iter().find(|(from, _)| *from == k)
        && keys.contains(to)
    {
        return format!("; did you mean `{to}`?");
    }
    if keys.contains(&k.as_str()) {
        return format!("; did you mean `{k}` (keys are lower case with underscores)?");
    }
    let best = keys
        .iter()
        .map(|c| (strsim::damerau_levenshtein(&k, c), *c))
        .min_by_key(|&(d, _)| d);
    if let Some((d, c)) = best
        && d <= 2.max(c.len() / 4)
    {
        return format!("; did you mean `{c}`?");
    }
    // `gyro_noise`, `accelerometer.bias`: a section and its key run together.
    for (sec, alias) in [("accelerometer", "accel"), ("gyroscope", "gyro")] {
        for lead in [sec, alias] {
            let rest = k
                .strip_prefix(lead)
                .and_then(|r| r.strip_prefix(['_', '.']))
                .map(|r| SYNONYMS.iter().find(|(f, _)| *f == r).map_or(r, |(_, t)| *t));
            let keys_of = if sec == "accelerometer" { &ACCEL[..] } else { &GYRO[..] };
            if let Some(r) = rest
                && keys_of.iter().any(|(x, _)| *x == r)
            {
                return format!("; write it as `{r}:` under `{sec}:`");
            }
        }
    }
    // A key of another section.
    let elsewhere: Vec<&str> = [("accelerometer", &ACCEL[..]), ("gyroscope", &GYRO[..])]
        .iter()
        .filter(|(s, ks)| *s != section && ks.iter().any(|(x, _)| *x == k))
        .map(|(s, _)| *s)
        .collect();
    if let Some(s) = elsewhere.first() {
        return format!("; `{k}` belongs under `{s}:`");
    }
    format!("; allowed here: {}", keys.join(", "))
}

/// Example values for messages about a missing or malformed figure.
fn example(field: &str) -> &'static str {
    match field {
        "accelerometer.bias" => "bias: 20 mg",
        "accelerometer.noise" => "noise: 100 ug/rtHz",
        "accelerometer.scale_factor" => "scale_factor: 0.5 %",
        "accelerometer.cross_axis" => "cross_axis: 1 %",
        "gyroscope.bias" => "bias: 0.5 deg/s",
        "gyroscope.noise" => "noise: 0.005 deg/s/rtHz",
        "gyroscope.scale_factor" => "scale_factor: 0.5 %",
        "gyroscope.cross_axis" => "cross_axis: 1 %",
        "gyroscope.g_sensitivity" => "g_sensitivity: 0.1 deg/s/g",
        "name" => "name: InvenSense MPU-9150",
        "source" => "source: \"PS-MPU-9150A-00 Rev 4.3 §6.1\"",
        _ => "",
    }
}

/// The checker: every problem is collected, none stops the reading.
struct Reader<'a> {
    path: &'a Path,
    errors: Vec<Error>,
    written: Vec<Written>,
    notes: Vec<String>,
    /// How many SDs a '±' figure is, and an upper bound (`bound_sigma`).
    sigma: f64,
    bound_sigma: Option<f64>,
    /// The full-scale range of each section (SI), for `%FS` figures.
    accel_range: Option<f64>,
    gyro_range: Option<f64>,
    /// `calibrated:` as read (before the sections).
    calibrated: Option<bool>,
}

impl Reader<'_> {
    fn error(&mut self, field: &str, line: usize, msg: impl Into<String>) {
        let mut e = Error::new(self.path, msg).in_field(field);
        if line > 0 {
            e = e.at_line(line);
        }
        self.errors.push(e);
    }

    /// The entries of a mapping by key, after reporting unknown and
    /// repeated keys and missing required ones; `section` names the
    /// section (empty at the top).
    fn entries<'n>(
        &mut self,
        node: &'n Spanned,
        key_line: usize,
        section: &str,
        keys: &[(&'static str, bool)],
    ) -> Option<Vec<(&'static str, &'n Spanned)>> {
        let prefix = |k: &str| {
            if section.is_empty() {
                k.to_string()
            } else {
                format!("{section}.{k}")
            }
        };
        let Node::Map(map) = &node.node else {
            let what = if section.is_empty() { "the file" } else { section };
            self.error(
                if section.is_empty() { "(top level)" } else { section },
                node.line,
                format!(
                    "found {}; {what} must be a mapping of keys ({})",
                    node.node.kind(),
                    keys.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
                ),
            );
            return None;
        };
        let names: Vec<&str> = keys.iter().map(|(k, _)| *k).collect();
        let mut out: Vec<(&'static str, &Spanned)> = Vec::new();
        let mut first_line: Vec<(&'static str, usize)> = Vec::new();
        for (k, v) in map {
            let key = k.node.text();
            match keys.iter().find(|(name, _)| *name == key) {
                None => {
                    let hint = suggestion(&key, &names, section);
                    self.error(&prefix(&key), k.line, format!("unknown key `{key}`{hint}"));
                }
                Some(&(name, _)) => {
                    if let Some((_, l)) = first_line.iter().find(|(n, _)| *n == name) {
                        let l = *l;
                        self.error(
                            &prefix(name),
                            k.line,
                            format!("`{name}` is given twice (lines {l} and {}); keep one", k.line),
                        );
                        continue;
                    }
                    first_line.push((name, k.line));
                    out.push((name, v));
                }
            }
        }
        for (name, required) in keys {
            if *required && !out.iter().any(|(n, _)| n == name) {
                let field = prefix(name);
                let ex = example(&field);
                let under = if section.is_empty() {
                    String::new()
                } else {
                    format!(" under `{section}:`")
                };
                let hint = if ex.is_empty() {
                    format!("add `{name}:`{under}")
                } else {
                    format!("add e.g. `{ex}`{under}")
                };
                self.error(&field, key_line, format!("`{field}` is missing; {hint}"));
            }
        }
        Some(out)
    }

    /// One figure: a quantity, or x, y, z (signed per-axis values are
    /// offsets whose magnitude is the SD figure; a single value must not
    /// be negative). An upper bound is read as `bound_sigma` SDs (a noise
    /// bound as it stands); `%FS` against the section's `range`. Returns
    /// per-axis SI magnitudes, as '±' figures (`sigma` SDs).
    fn figure(&mut self, field: &'static str, v: &Spanned, dim: Dimension, signed: bool) -> Option<Vector3<f64>> {
        let full_scale = if field.starts_with("accelerometer.") {
            self.accel_range
        } else {
            self.gyro_range
        };
        let noise = matches!(dim, Dimension::AccelNoise | Dimension::RateNoise);
        let one = |r: &mut Self, s: &Spanned, per_axis: bool| -> Option<Quantity> {
            match &s.node {
                Node::Str(t) => match parse_figure(t, dim, full_scale) {
                    Ok(q) if q.si < 0.0 && !(signed && per_axis) => {
                        let why = if noise {
                            "a noise density is an RMS figure, give its size"
                        } else {
                            "an SD figure is a size: give it without the sign (signed values are read only per axis, as the x, y, z offsets of one part)"
                        };
                        r.error(field, s.line, format!("found `{t}`, which is negative; {why}"));
                        None
                    }
                    Ok(q) if q.bound => match r.bound_sigma {
                        None => {
                            r.error(field, s.line, format!("found `{t}`, which {BOUND_HELP}"));
                            None
                        }
                        Some(k) => {
                            let mut q = q;
                            if noise {
                                r.notes.push(format!(
                                    "{field}: `{t}` is a bound; used as it stands (a noise density is not divided by a sigma, and the bound is the worse figure)"
                                ));
                            } else {
                                r.notes.push(format!(
                                    "{field}: `{t}` is a bound, read as {} SDs (`bound_sigma`)",
                                    crate::fmt::fmt_g(k)
                                ));
                                // The caller divides by `sigma`: scale so
                                // that leaves the bound / bound_sigma.
                                q.si *= r.sigma / k;
                            }
                            Some(q)
                        }
                    },
                    Ok(q) => Some(q),
                    Err(m) => {
                        r.error(field, s.line, m);
                        None
                    }
                },
                Node::Number(x) => {
                    r.error(
                        field,
                        s.line,
                        format!(
                            "found the bare number {}; {dim} needs a unit ({}), e.g. `{}`",
                            crate::fmt::fmt_g(*x),
                            dim.allowed(),
                            example(field)
                        ),
                    );
                    None
                }
                other => {
                    r.error(
                        field,
                        s.line,
                        format!(
                            "found {}; give a value with a unit, e.g. `{}`",
                            other.kind(),
                            example(field)
                        ),
                    );
                    None
                }
            }
        };
        let qs: Vec<Quantity> = match &v.node {
            Node::Seq(items) if items.len() == 3 => {
                let got: Vec<Option<Quantity>> = items.iter().map(|s| one(self, s, true)).collect();
                got.into_iter().collect::<Option<Vec<_>>>()?
            }
            Node::Seq(items) => {
                self.error(
                    field,
                    v.line,
                    format!(
                        "found a list of {}; give one value or three (x, y, z), e.g. `{}`",
                        items.len(),
                        example(field)
                    ),
                );
                return None;
            }
            _ => vec![one(self, v, false)?],
        };
        if !self.written.iter().any(|w| w.field == field)
            && let Some(q) = qs.iter().find(|q| !q.angle)
        {
            self.written.push(Written {
                field,
                unit: q.unit.clone(),
                to_si: q.to_si,
            });
        }
        if let Some(q) = qs.iter().find(|q| q.of_full_scale)
            && !matches!(dim, Dimension::Ratio | Dimension::RatioOrAngle)
        {
            self.notes.push(format!(
                "{field}: `{} {}` read as that share of the full-scale range (`range:`), {} {}",
                crate::fmt::fmt_g(q.value),
                q.unit,
                crate::fmt::fmt_g(q.si),
                dim.display_unit()
            ));
        }
        let m: Vec<f64> = qs.iter().map(|q| q.si.abs()).collect();
        let largest = m.iter().copied().fold(0.0, f64::max);
        if let Some(why) = beyond_physical(field, largest / if noise { 1.0 } else { self.sigma }) {
            let q = &qs[m.iter().position(|&x| x == largest).unwrap_or(0)];
            let found = format!("{} {}", crate::fmt::fmt_g(q.value.abs()), q.unit);
            self.error(field, v.line, format!("found {found}, which {why}"));
            return None;
        }
        Some(if m.len() == 3 {
            Vector3::new(m[0], m[1], m[2])
        } else {
            Vector3::repeat(m[0])
        })
    }

    /// A section's full-scale range: above 0.
    fn range(&mut self, field: &'static str, v: &Spanned, dim: Dimension) -> Option<f64> {
        let x = self.figure(field, v, dim, false)?.max();
        if x <= 0.0 {
            self.error(
                field,
                v.line,
                "found 0; a full-scale range is above 0, e.g. `range: 16 g` or `range: 2000 deg/s`",
            );
            return None;
        }
        Some(x)
    }

    /// A scale factor or cross-axis figure: below 100 %.
    fn ratio(&mut self, field: &'static str, v: &Spanned, dim: Dimension) -> Option<f64> {
        let x = self.figure(field, v, dim, true)?.max();
        if x >= 1.0 {
            self.error(
                field,
                v.line,
                format!(
                    "found {} %; a scale factor or cross-axis error must be below 100 %",
                    crate::fmt::g(x * 100.0)
                ),
            );
            return None;
        }
        Some(x)
    }

    fn text(&mut self, field: &str, v: &Spanned) -> Option<String> {
        match &v.node {
            Node::Str(s) if !s.trim().is_empty() => Some(s.clone()),
            Node::Number(_) | Node::Bool(_) => Some(v.node.text()),
            other => {
                let what = if field == "name" {
                    "name the sensor"
                } else {
                    "say where every figure came from (document, revision, section)"
                };
                let found = if matches!(other, Node::Str(_)) {
                    "empty text"
                } else {
                    other.kind()
                };
                self.error(
                    field,
                    v.line,
                    format!("found {found}; {what}, e.g. `{}`", example(field)),
                );
                None
            }
        }
    }

    /// `sigma`: a number > 0, optionally followed by `sigma`, `σ` or `SD`.
    /// `sigma` or `bound_sigma` (`field`).
    fn sigma(&mut self, field: &str, v: &Spanned) -> Option<f64> {
        let x = match &v.node {
            Node::Number(x) => Some(*x),
            Node::Str(s) => {
                let t = s.trim().to_lowercase();
                let t = ["sigmas", "sigma", "σ", "sds", "sd"]
                    .iter()
                    .find_map(|w| t.strip_suffix(w))
                    .unwrap_or(&t)
                    .trim()
                    .trim_end_matches('-')
                    .trim()
                    .to_string();
                t.parse::<f64>().ok()
            }
            _ => None,
        };
        match x {
            Some(x) if x.is_finite() && x > 0.0 => Some(x),
            _ => {
                let what = if field == "sigma" {
                    "sigma is how many SDs a '±' figure is: a number > 0, e.g. `sigma: 1` (typical values) or `sigma: 3` (3-sigma limits)"
                } else {
                    "bound_sigma is how many SDs a bound (max, <, ≤) is: a number > 0, e.g. `bound_sigma: 3`"
                };
                self.error(field, v.line, format!("found `{}`; {what}", v.node.text()));
                None
            }
        }
    }

    fn array(&mut self, v: &Spanned) -> Option<u32> {
        let x = match &v.node {
            Node::Number(x) => Some(*x),
            Node::Str(s) => s.trim().parse::<f64>().ok(),
            _ => None,
        };
        match x {
            Some(x) if x.fract() == 0.0 && (1.0..=f64::from(MAX_ARRAY)).contains(&x) => Some(x as u32),
            _ => {
                self.error(
                    "array",
                    v.line,
                    format!(
                        "found `{}`; an array is a whole number of sensor triads from 1 to {MAX_ARRAY}, e.g. `array: 4`",
                        v.node.text()
                    ),
                );
                None
            }
        }
    }
}

/// The largest SD (SI) a typed figure may have, and that limit as
/// printed: past it no sensor of the kind is meant (an accelerometer bias
/// over 1 g) and the method's small-error filter would not apply. The
/// same limits stop the margin searches ([`crate::mc::parameter::Parameter::physical_max`]);
/// datasheets and `simulate` refuse beyond them alike.
pub fn physical_limit(field: &str) -> Option<(f64, &'static str)> {
    use crate::mc::parameter::Parameter as P;
    let (p, shown) = match field {
        "accelerometer.bias" => (P::AccelBias, "1 g"),
        "gyroscope.bias" => (P::GyroBias, "100 deg/s"),
        "accelerometer.noise" => (P::AccelNoise, "10 mg/rtHz"),
        "gyroscope.noise" => (P::GyroNoise, "1 deg/s/rtHz"),
        "accelerometer.scale_factor"
        | "accelerometer.cross_axis"
        | "gyroscope.scale_factor"
        | "gyroscope.cross_axis" => (P::AccelHigherOrder, "10 %"),
        "gyroscope.g_sensitivity" => (P::GyroGSensitivity, "1 deg/s/g"),
        _ => return None,
    };
    Some((p.physical_max(), shown))
}

/// Why `si` (the SD of `field`) is refused, if it is beyond
/// [`physical_limit`].
pub fn beyond_physical(field: &str, si: f64) -> Option<String> {
    let (max, shown) = physical_limit(field)?;
    (si > max * (1.0 + 1e-9)).then(|| {
        let what = field.replace('.', " ").replace('_', "-");
        let article = if what.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
        format!(
            "is above {shown}, the most this method takes for {article} {what}: a sensor that poor is outside the small-error model its filter rests on (docs/method.md §1), so no verdict would mean anything"
        )
    })
}

/// The full field name of a section key as `'static`.
fn field_name(section: &str, key: &str) -> &'static str {
    const FIELDS: [&str; 21] = [
        "accelerometer.bias",
        "accelerometer.turn_on_bias",
        "accelerometer.zero_g_offset",
        "accelerometer.bias_over_temperature",
        "accelerometer.in_run_bias_stability",
        "accelerometer.bias_instability",
        "accelerometer.noise",
        "accelerometer.scale_factor",
        "accelerometer.cross_axis",
        "accelerometer.range",
        "gyroscope.bias",
        "gyroscope.turn_on_bias",
        "gyroscope.zero_rate_offset",
        "gyroscope.bias_over_temperature",
        "gyroscope.in_run_bias_stability",
        "gyroscope.bias_instability",
        "gyroscope.noise",
        "gyroscope.scale_factor",
        "gyroscope.cross_axis",
        "gyroscope.g_sensitivity",
        "gyroscope.range",
    ];
    FIELDS
        .iter()
        .find(|f| f.split_once('.') == Some((section, key)))
        .copied()
        .unwrap_or("?")
}

/// `calibrated:` true or false (also yes / no).
fn boolean(v: &Spanned) -> Option<bool> {
    match &v.node {
        Node::Bool(b) => Some(*b),
        Node::Str(t) => match t.trim().to_lowercase().as_str() {
            "true" | "yes" => Some(true),
            "false" | "no" => Some(false),
            _ => None,
        },
        _ => None,
    }
}

/// Which of a section's bias keys stands for the turn-on bias (docs/method.md
/// §4): a turn-on figure (`bias`, `turn_on_bias`, the offset), else the bias
/// over temperature, else the in-run bias stability. Two keys for the same
/// figure are an error; the keys not used get a note saying why.
fn choose_bias<'n>(
    r: &mut Reader,
    section: &str,
    entries: &[(&'static str, &'n Spanned)],
    section_line: usize,
) -> Option<(&'static str, BiasKind, &'n Spanned)> {
    let given: Vec<(&'static str, BiasKind, &Spanned)> = entries
        .iter()
        .filter_map(|(k, v)| bias_kind(k).map(|kind| (*k, kind, *v)))
        .collect();
    for kind in [BiasKind::TurnOn, BiasKind::InRun] {
        let same: Vec<_> = given.iter().filter(|g| g.1 == kind).collect();
        if let [first, second, ..] = same[..] {
            let what = if kind == BiasKind::TurnOn {
                "the turn-on bias"
            } else {
                "the in-run bias stability"
            };
            r.error(
                field_name(section, second.0),
                second.2.line,
                format!(
                    "`{}` and `{}` (line {}) are both {what}; keep one",
                    second.0, first.0, first.2.line
                ),
            );
        }
    }
    let chosen = [BiasKind::TurnOn, BiasKind::OverTemperature, BiasKind::InRun]
        .iter()
        .find_map(|k| given.iter().find(|g| g.1 == *k).copied());
    let Some((key, kind, node)) = chosen else {
        let field = field_name(section, "bias");
        r.error(
            field,
            section_line,
            format!(
                "`{field}` is missing; add e.g. `{}` under `{section}:` (the turn-on bias; or the datasheet's `turn_on_bias`, `{}`, `bias_over_temperature` or `in_run_bias_stability`, docs/method.md §4)",
                example(field),
                if section == "accelerometer" { "zero_g_offset" } else { "zero_rate_offset" }
            ),
        );
        return None;
    };
    let shown = |v: &Spanned| v.node.text();
    match kind {
        BiasKind::TurnOn => {}
        BiasKind::OverTemperature => r.notes.push(format!(
            "{section}.bias: no turn-on bias is given; the bias over temperature ({}) stands for it: a run started anywhere in the temperature range starts with a bias in that band (docs/method.md §4)",
            shown(node)
        )),
        BiasKind::InRun if r.calibrated == Some(true) => r.notes.push(format!(
            "{section}.bias: only the in-run bias stability ({}) is given; for a factory-calibrated module (`calibrated: true`) it stands for the turn-on bias, the offset the maker's calibration leaves being taken as of its order; the bias margin says how much larger a turn-on bias would still pass (docs/method.md §4)",
            shown(node)
        )),
        BiasKind::InRun => r.notes.push(format!(
            "{section}.bias: only the in-run bias stability ({}) is given; it stands for the turn-on bias, which it understates unless the module is factory-calibrated (say so with `calibrated: true`); the bias margin says how large a turn-on bias would still pass (docs/method.md §4)",
            shown(node)
        )),
    }
    for (k, other, v) in &given {
        if *k == key || *other == kind {
            continue;
        }
        let why = match other {
            BiasKind::OverTemperature => {
                "the runs are at one temperature (docs/method.md §6); the turn-on bias is what the filter must estimate"
            }
            _ => {
                "the filter estimates the turn-on bias; the in-run wander the stability measures is part of it and far smaller"
            }
        };
        r.notes.push(format!(
            "{section}.{k} ({}) is not used: {why} (docs/method.md §4)",
            shown(v)
        ));
    }
    Some((key, kind, node))
}

impl Datasheet {
    /// Read and validate a datasheet file.
    pub fn read(path: &Path) -> Result<Datasheet> {
        let tree = crate::yaml::read_tree(path)?;
        Datasheet::from_tree(&tree, path)
    }

    /// Parse and validate datasheet text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Datasheet> {
        let tree = crate::yaml::parse_tree(text, path)?;
        Datasheet::from_tree(&tree, path)
    }

    fn from_tree(tree: &Spanned, path: &Path) -> Result<Datasheet> {
        let mut r = Reader {
            path,
            errors: Vec::new(),
            written: Vec::new(),
            notes: Vec::new(),
            sigma: 1.0,
            bound_sigma: None,
            accel_range: None,
            gyro_range: None,
            calibrated: None,
        };
        let top = r.entries(tree, 1, "", &TOP).unwrap_or_default();
        let get = |k: &str| top.iter().find(|(n, _)| *n == k).map(|(_, v)| *v);
        // The line of a top-level key (its section's missing keys are named there).
        let key_line = |k: &str| match &tree.node {
            Node::Map(m) => m
                .iter()
                .find(|(key, _)| key.node.text() == k)
                .map_or(0, |(key, _)| key.line),
            _ => 0,
        };
        let name = get("name").and_then(|v| r.text("name", v));
        let source = get("source").and_then(|v| r.text("source", v));
        let sigma = get("sigma").map_or(Some(1.0), |v| r.sigma("sigma", v));
        let bound_sigma = get("bound_sigma").map(|v| r.sigma("bound_sigma", v));
        r.sigma = sigma.unwrap_or(1.0);
        r.bound_sigma = bound_sigma.flatten();
        let array = get("array").map_or(Some(1), |v| r.array(v));
        let calibrated = match get("calibrated") {
            None => Some(None),
            Some(v) => match boolean(v) {
                Some(b) => Some(Some(b)),
                None => {
                    r.error(
                        "calibrated",
                        v.line,
                        format!(
                            "found `{}`; `calibrated:` is true (a factory-calibrated module: figures after the maker's calibration, grade industrial) or false (an uncalibrated part, grade consumer)",
                            v.node.text()
                        ),
                    );
                    None
                }
            },
        };
        let grade = match get("grade") {
            None => Some(None),
            Some(v) => match Grade::parse(&v.node.text()) {
                Some(g) => Some(Some(g)),
                None => {
                    r.error(
                        "grade",
                        v.line,
                        format!(
                            "found `{}`; allowed: consumer, industrial, tactical (it sets the typical value of a figure the datasheet leaves out)",
                            v.node.text()
                        ),
                    );
                    None
                }
            },
        };
        r.calibrated = calibrated.flatten();
        if let (Some(Some(g)), Some(Some(c))) = (grade, calibrated)
            && (g == Grade::Consumer) == c
        {
            let line = get("calibrated").map_or(0, |v| v.line);
            r.error(
                "calibrated",
                line,
                format!(
                    "`calibrated: {c}` contradicts `grade: {}`: a consumer part is uncalibrated, industrial and tactical ones are calibrated; keep one",
                    g.name()
                ),
            );
        }
        // Sections in file order, so their errors come out in file order;
        // `range` first, as `%FS` figures need it.
        let mut figures: Vec<(&'static str, Option<(&'static str, &Spanned)>)> = Vec::new();
        let mut bias_kinds: Vec<(&'static str, BiasKind)> = Vec::new();
        for (section, keys) in [("accelerometer", &ACCEL[..]), ("gyroscope", &GYRO[..])] {
            let Some(node) = get(section) else { continue };
            let entries = r.entries(node, key_line(section), section, keys).unwrap_or_default();
            if let Some((_, v)) = entries.iter().find(|(n, _)| *n == "range") {
                let (f, dim) = if section == "accelerometer" {
                    ("accelerometer.range", Dimension::Acceleration)
                } else {
                    ("gyroscope.range", Dimension::AngularRate)
                };
                let x = r.range(f, v, dim);
                if section == "accelerometer" {
                    r.accel_range = x;
                } else {
                    r.gyro_range = x;
                }
            }
            let chosen = choose_bias(&mut r, section, &entries, key_line(section));
            if let Some((key, kind, v)) = chosen {
                let f = field_name(section, "bias");
                figures.push((f, Some((field_name(section, key), v))));
                bias_kinds.push((f, kind));
            }
            for (k, _) in keys {
                if bias_kind(k).is_some() || *k == "range" {
                    continue;
                }
                let f = field_name(section, k);
                let given = entries.iter().find(|(n, _)| n == k).map(|(_, v)| (f, *v));
                figures.push((f, given));
            }
            // The bias figures not used are still checked.
            for (k, v) in &entries {
                if bias_kind(k).is_some() && chosen.is_none_or(|(key, _, _)| key != *k) {
                    let dim = if section == "accelerometer" {
                        Dimension::Acceleration
                    } else {
                        Dimension::AngularRate
                    };
                    r.figure(field_name(section, k), v, dim, true);
                }
            }
        }
        let fig = |f: &str| figures.iter().find(|(n, _)| *n == f).and_then(|(_, v)| *v);
        // Figures, each checked (missing required ones were reported
        // above), errors naming the key as written; the unit as written is
        // recorded under the method's field.
        let vec_of = |r: &mut Reader, f: &'static str, dim: Dimension, signed: bool| {
            fig(f).map(|(key, v)| {
                let x = r.figure(key, v, dim, signed);
                for w in r.written.iter_mut().filter(|w| w.field == key) {
                    w.field = f;
                }
                x
            })
        };
        let accel_bias = vec_of(&mut r, "accelerometer.bias", Dimension::Acceleration, true);
        let accel_noise = vec_of(&mut r, "accelerometer.noise", Dimension::AccelNoise, false);
        let gyro_bias = vec_of(&mut r, "gyroscope.bias", Dimension::AngularRate, true);
        let gyro_noise = vec_of(&mut r, "gyroscope.noise", Dimension::RateNoise, false);
        // A bias beyond the full-scale range, where the datasheet gives
        // it, is no sensor of that kind (issue 19 §7).
        for (f, bias, range) in [
            ("accelerometer.bias", &accel_bias, r.accel_range),
            ("gyroscope.bias", &gyro_bias, r.gyro_range),
        ] {
            if let (Some(Some(b)), Some(fs), Some((key, v))) = (bias, range, fig(f))
                && b.max() > fs
            {
                let unit = if f.starts_with("acc") { "g" } else { "deg/s" };
                let to = if f.starts_with("acc") { G_0 } else { DEG_TO_RAD };
                r.error(
                    key,
                    v.line,
                    format!(
                        "found {}, above the full-scale range given ({} {unit}): the output saturates before the bias is reached; check the unit or the range",
                        v.node.text(),
                        crate::fmt::fmt_g((fs / to * 1e9).round() / 1e9)
                    ),
                );
            }
        }
        let opt = |r: &mut Reader, f: &'static str, dim: Dimension| -> Option<Option<f64>> {
            match fig(f) {
                None => Some(None),
                Some((_, v)) => match dim {
                    Dimension::Ratio | Dimension::RatioOrAngle => r.ratio(f, v, dim).map(Some),
                    _ => r.figure(f, v, dim, true).map(|x| Some(x.max())),
                },
            }
        };
        let a_sf = opt(&mut r, "accelerometer.scale_factor", Dimension::Ratio);
        let a_cross = opt(&mut r, "accelerometer.cross_axis", Dimension::RatioOrAngle);
        let g_sf = opt(&mut r, "gyroscope.scale_factor", Dimension::Ratio);
        let g_cross = opt(&mut r, "gyroscope.cross_axis", Dimension::RatioOrAngle);
        let g_g = opt(&mut r, "gyroscope.g_sensitivity", Dimension::GSensitivity);
        let mut errors = std::mem::take(&mut r.errors);
        errors.sort_by_key(|e| e.line.unwrap_or(usize::MAX));
        if let Some(e) = Error::all(errors) {
            return Err(e);
        }
        // No error: every value is there.
        let (Some(name), Some(source), Some(sigma), Some(array), Some(grade), Some(calibrated)) =
            (name, source, sigma, array, grade, calibrated)
        else {
            return Err(Error::new(path, "internal: a field was neither read nor refused"));
        };
        let (
            Some(Some(accel_bias)),
            Some(Some(accel_noise)),
            Some(Some(gyro_bias)),
            Some(Some(gyro_noise)),
            Some(a_sf),
            Some(a_cross),
            Some(g_sf),
            Some(g_cross),
            Some(g_g),
        ) = (
            accel_bias,
            accel_noise,
            gyro_bias,
            gyro_noise,
            a_sf,
            a_cross,
            g_sf,
            g_cross,
            g_g,
        )
        else {
            return Err(Error::new(path, "internal: a figure was neither read nor refused"));
        };
        let gyro_bias = gyro_bias / sigma;
        let grade_given = grade.is_some() || calibrated.is_some();
        let grade = grade.unwrap_or(match calibrated {
            Some(true) => Grade::Industrial,
            Some(false) => Grade::Consumer,
            None => Grade::from_gyro_bias(gyro_bias.max()),
        });
        if !grade_given && bias_kinds.contains(&("gyroscope.bias", BiasKind::InRun)) {
            r.notes.push(format!(
                "grade {} inferred from the gyro's in-run bias stability, which understates the turn-on bias the grades are drawn on: say `grade:` or `calibrated:` to set it",
                grade.name()
            ));
        }
        // Zero figures: no real sensor has none (judged as given, an
        // ideal sensor).
        for (f, x) in [
            ("accelerometer.bias", accel_bias.max()),
            ("accelerometer.noise", accel_noise.max()),
            ("gyroscope.bias", gyro_bias.max()),
            ("gyroscope.noise", gyro_noise.max()),
        ] {
            if x == 0.0 {
                r.notes.push(format!(
                    "{f} is 0: no real sensor has none; judged as given (an ideal {})",
                    if f.starts_with("acc") { "accelerometer" } else { "gyro" }
                ));
            }
        }
        let (typ_a, typ_g) = grade.typical();
        let (tac_a, tac_g) = (Level::Tactical.accel(), Level::Tactical.gyro());
        let mut missing = Vec::new();
        let pct = |x: f64| format!("{} %", crate::fmt::g(x * 100.0));
        let mut take =
            |given: Option<f64>, field: &'static str, fav: f64, fav_text: &'static str, typ: f64, typ_text: String| {
                match given {
                    Some(x) => x / sigma,
                    None => {
                        missing.push(Missing {
                            field,
                            favourable: fav,
                            favourable_text: fav_text,
                            typical: typ,
                            typical_text: typ_text,
                        });
                        fav
                    }
                }
            };
        let accel_ho = AccelHigherOrder {
            scale_factor: take(
                a_sf,
                "accelerometer.scale_factor",
                tac_a.scale_factor,
                "0.06 %",
                typ_a.scale_factor,
                pct(typ_a.scale_factor),
            ),
            cross_axis: take(
                a_cross,
                "accelerometer.cross_axis",
                tac_a.cross_axis,
                "0.025 %",
                typ_a.cross_axis,
                pct(typ_a.cross_axis),
            ),
        };
        let g_text = |x: f64| {
            let dps_g = x / DEG_TO_RAD * G_0;
            if dps_g < 0.01 {
                format!("{} deg/h/g", crate::fmt::g(dps_g * 3600.0))
            } else {
                format!("{} deg/s/g", crate::fmt::g(dps_g))
            }
        };
        let gyro_ho = GyroHigherOrder {
            scale_factor: take(
                g_sf,
                "gyroscope.scale_factor",
                tac_g.scale_factor,
                "0.03 %",
                typ_g.scale_factor,
                pct(typ_g.scale_factor),
            ),
            cross_axis: take(
                g_cross,
                "gyroscope.cross_axis",
                tac_g.cross_axis,
                "0.02 %",
                typ_g.cross_axis,
                pct(typ_g.cross_axis),
            ),
            g_sensitivity: take(
                g_g,
                "gyroscope.g_sensitivity",
                tac_g.g_sensitivity,
                "1 deg/h/g",
                typ_g.g_sensitivity,
                g_text(typ_g.g_sensitivity),
            ),
        };
        let assumptions = missing
            .iter()
            .map(|m| {
                if m.typical == m.favourable {
                    format!("{} not given: assumed {} (tactical grade, docs/method.md §3)", m.field, m.favourable_text)
                } else {
                    format!(
                        "{} not given: judged at {} (tactical grade, the most favourable, docs/method.md §3) and at {} (typical {} grade)",
                        m.field,
                        m.favourable_text,
                        m.typical_text,
                        grade.name()
                    )
                }
            })
            .collect();
        let sds = ErrorSds {
            accel_bias: accel_bias / sigma,
            gyro_bias,
            accel_noise: accel_noise.max(),
            gyro_noise: gyro_noise.max(),
            accel_ho,
            gyro_ho,
            accel_quant: ACCEL_QUANT,
            gyro_quant: GYRO_QUANT,
        };
        Ok(Datasheet {
            file: path.to_path_buf(),
            name,
            source,
            sigma,
            sds,
            array,
            grade,
            grade_given,
            calibrated,
            missing,
            assumptions,
            notes: r.notes,
            written: r.written,
        })
    }
}
