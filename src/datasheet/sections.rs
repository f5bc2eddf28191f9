//! The file's structure: the top-level keys and the two sections, read
//! in file order; which bias figure of a section stands for the turn-on
//! bias (docs/method.md §4); the figures as read, before conversion.

use std::path::Path;

use nalgebra::Vector3;

use super::grade::Grade;
use super::reader::Reader;
use super::schema::{ACCEL, BiasKind, GYRO, TOP, bias_kind, example, field_name};
use super::{LeftOut, Written};
use crate::error::{Error, Result};
use crate::sim::earth::{DEG_TO_RAD, G_0};
use crate::units::Dimension;
use crate::yaml::{Node, Spanned};

/// A datasheet's figures as read and checked (SI), before conversion:
/// '±' figures not yet divided by `sigma`.
pub struct Figures {
    pub name: String,
    pub source: String,
    pub sigma: f64,
    pub array: u32,
    pub grade: Option<Grade>,
    pub calibrated: Option<bool>,
    pub accel_bias: Vector3<f64>,
    pub accel_noise: Vector3<f64>,
    pub gyro_bias: Vector3<f64>,
    pub gyro_noise: Vector3<f64>,
    /// The higher-order figures given, in [`LeftOut::ALL`] order.
    pub higher_order: [Option<f64>; 5],
    pub notes: Vec<String>,
    pub written: Vec<Written>,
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
        BiasKind::InRun => {
            // Not a favourable pass in silence: an uncalibrated part's
            // turn-on bias is orders above its in-run stability (the
            // MPU-9150: ±20 deg/s against some deg/h), and it is the
            // turn-on bias the filter must estimate (docs/method.md §4).
            r.error(
                field_name(section, key),
                node.line,
                format!(
                    "only the in-run bias stability ({}) is given, which understates the turn-on bias the filter must estimate (an uncalibrated part's is orders larger); add the datasheet's turn-on figure (`bias`, `turn_on_bias`, `{}` or `bias_over_temperature`), or say `calibrated: true` for a factory-calibrated module, whose residual turn-on bias is taken as of the in-run order (docs/method.md §4)",
                    shown(node),
                    if section == "accelerometer" { "zero_g_offset" } else { "zero_rate_offset" }
                ),
            );
        }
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

/// Every field of the file checked; the figures as read, or every
/// problem found, in file order.
pub(super) fn read_figures(tree: &Spanned, path: &Path) -> Result<Figures> {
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
    let header = read_header(&mut r, &get);
    let figures = read_sections(&mut r, tree, &get);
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
    for (f, bias) in [("accelerometer.bias", &accel_bias), ("gyroscope.bias", &gyro_bias)] {
        if let (Some(Some(b)), Some(given)) = (bias, fig(f)) {
            bias_within_range(&mut r, f, b, given);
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
    // The figures a datasheet may leave out, in `LeftOut`'s order.
    let higher_order = LeftOut::ALL.map(|figure| opt(&mut r, figure.field(), figure.dimension()));
    let mut errors = std::mem::take(&mut r.errors);
    errors.sort_by_key(|e| e.line.unwrap_or(usize::MAX));
    if let Some(e) = Error::all(errors) {
        return Err(e);
    }
    // No error: every value is there.
    let Header {
        name: Some(name),
        source: Some(source),
        sigma: Some(sigma),
        array: Some(array),
        grade: Some(grade),
        calibrated: Some(calibrated),
    } = header
    else {
        return Err(Error::new(path, "internal: a field was neither read nor refused"));
    };
    let (
        Some(Some(accel_bias)),
        Some(Some(accel_noise)),
        Some(Some(gyro_bias)),
        Some(Some(gyro_noise)),
        Some(higher_order),
    ) = (
        accel_bias,
        accel_noise,
        gyro_bias,
        gyro_noise,
        higher_order.into_iter().collect::<Option<Vec<_>>>(),
    )
    else {
        return Err(Error::new(path, "internal: a figure was neither read nor refused"));
    };
    Ok(Figures {
        name,
        source,
        sigma,
        array,
        grade,
        calibrated,
        accel_bias,
        accel_noise,
        gyro_bias,
        gyro_noise,
        higher_order: higher_order.try_into().expect("one per LeftOut"),
        notes: r.notes,
        written: r.written,
    })
}

/// The top-level fields as read (None where refused, the refusal in the
/// reader's errors): who made the sensor and what `sigma`, `bound_sigma`,
/// `array`, `calibrated` and `grade` say (the last two `Some(None)` where
/// not given).
struct Header {
    name: Option<String>,
    source: Option<String>,
    sigma: Option<f64>,
    array: Option<u32>,
    calibrated: Option<Option<bool>>,
    grade: Option<Option<Grade>>,
}

/// Read the top-level fields (`get` finds one by key), set the reader's
/// sigma, bound_sigma and calibration from them, and refuse a
/// `calibrated:` that contradicts `grade:`.
fn read_header<'t>(r: &mut Reader, get: &dyn Fn(&str) -> Option<&'t Spanned>) -> Header {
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
    Header {
        name,
        source,
        sigma,
        array,
        calibrated,
        grade,
    }
}

/// A figure as found: the method's field and, where given, the key as
/// written with its value.
type Found<'t> = (&'static str, Option<(&'static str, &'t Spanned)>);

/// The accelerometer and gyroscope sections, in file order (so their
/// errors come out in file order): each one's `range` first (as `%FS`
/// figures need it), its turn-on bias chosen among the bias keys given
/// ([`choose_bias`]; the others are still checked), and every other
/// figure it may carry.
fn read_sections<'t>(r: &mut Reader, tree: &'t Spanned, get: &dyn Fn(&str) -> Option<&'t Spanned>) -> Vec<Found<'t>> {
    // The line of a top-level key (its section's missing keys are named there).
    let key_line = |k: &str| match &tree.node {
        Node::Map(m) => m
            .iter()
            .find(|(key, _)| key.node.text() == k)
            .map_or(0, |(key, _)| key.line),
        _ => 0,
    };
    let mut figures: Vec<Found<'t>> = Vec::new();
    for (section, keys) in [("accelerometer", &ACCEL[..]), ("gyroscope", &GYRO[..])] {
        let Some(node) = get(section) else { continue };
        let entries = r.entries(node, key_line(section), section, keys).unwrap_or_default();
        let dim = if section == "accelerometer" {
            Dimension::Acceleration
        } else {
            Dimension::AngularRate
        };
        if let Some((_, v)) = entries.iter().find(|(n, _)| *n == "range") {
            let x = r.range(field_name(section, "range"), v, dim);
            if section == "accelerometer" {
                r.accel_range = x;
            } else {
                r.gyro_range = x;
            }
        }
        let chosen = choose_bias(r, section, &entries, key_line(section));
        if let Some((key, _, v)) = chosen {
            figures.push((field_name(section, "bias"), Some((field_name(section, key), v))));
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
                r.figure(field_name(section, k), v, dim, true);
            }
        }
    }
    figures
}

/// A bias beyond the full-scale range, where the datasheet gives it, is no
/// sensor of that kind (interface.md "The datasheet file"): refused at the
/// key as written.
fn bias_within_range(r: &mut Reader, field: &str, bias: &Vector3<f64>, (key, v): (&'static str, &Spanned)) {
    let accel = field.starts_with("acc");
    let range = if accel { r.accel_range } else { r.gyro_range };
    let Some(fs) = range.filter(|&fs| bias.max() > fs) else {
        return;
    };
    let (unit, to) = if accel { ("g", G_0) } else { ("deg/s", DEG_TO_RAD) };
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
