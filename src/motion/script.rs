//! Motion scripts: a vehicle's motion in a few lines of YAML, the model the
//! built-in motions use ([`super::spec`]: a start state, then segments
//! that change speed, heading and climb rate with smooth corners).
//! docs/interface.md "Motion scripts" is the contract; a script reads
//!
//! ```yaml
//! name: delivery-robot
//! vehicle: ground            # ground, multirotor (with drag:) or fixed-wing
//! start: {latitude: 50.4 deg, longitude: -3.6 deg, height: 20 m, heading: 90 deg}
//! segments:
//!   - wait: 30 s
//!   - accelerate: {to: 2 m/s, at: 0.5 m/s^2}
//!   - drive: 300 m
//!   - turn: {by: 90 deg, rate: 0.3 rad/s}
//!   - stop: {at: 0.5 m/s^2}
//!   - wait: 30 s
//! ```
//!
//! and every value carries its unit, as a datasheet's does. Each segment
//! is one command (`wait`/`hold`, `accelerate`, `stop`, `drive`, `turn`,
//! `climb`) or the general form `{for: 10 s, speed: +2 m/s, heading: +90
//! deg, climb: +1 m/s, ramp: 0.5 s}` the built-ins are written in. Errors
//! name the file, the line and the field.
//!
//! Over 500 lines on purpose: the grammar and every refusal it makes in
//! one file, so that what is read and what is refused cannot drift.

use std::path::Path;

use super::profile::RATE_RANGE_HZ;
use super::spec::{MotionSpec, Segment, Vehicle};
use crate::error::{Error, Result};
use crate::fmt::fmt_g;
use crate::units::Dimension;
use crate::yaml::{Node, Spanned};

/// The length of a command's smooth corners where the script gives no
/// `ramp:`. Engineering choice (docs/interface.md "Motion scripts"): half a
/// second rounds a step in acceleration or turn rate into a raised cosine a
/// vehicle's actuators could follow, well inside the filter's 0.5 s interval
/// statistics (k_f, k_w compare 0.5 s with 5 s windows).
pub const DEFAULT_RAMP: f64 = 0.5;

/// The rate a script is sampled at where it gives no `rate:`: the study's
/// IMU rate (method.md §1).
pub const DEFAULT_RATE_HZ: f64 = 100.0;

/// Linear drag of a multirotor where the script gives none: the
/// quadcopter's (method.md §1).
pub const DEFAULT_DRAG: f64 = 0.3;

/// Read and render-check a motion script file.
pub fn read_script(path: &Path) -> Result<MotionSpec> {
    let tree = crate::yaml::read_tree(path)?;
    from_tree(&tree, path)
}

/// Parse motion-script text; `path` names the source in errors.
pub fn parse_script(text: &str, path: &Path) -> Result<MotionSpec> {
    let tree = crate::yaml::parse_tree(text, path)?;
    from_tree(&tree, path)
}

/// A mapping's entries, refusing duplicates and keys outside `allowed`
/// (with the closest allowed one suggested).
fn entries<'a>(
    node: &'a Spanned,
    path: &Path,
    what: &str,
    allowed: &[&str],
) -> Result<Vec<(&'a str, &'a Spanned, usize)>> {
    let Node::Map(map) = &node.node else {
        return Err(Error::new(
            path,
            format!("{what} must be a mapping of keys to values; found {}", node.node.kind()),
        )
        .at_line(node.line));
    };
    let mut out: Vec<(&str, &Spanned, usize)> = Vec::new();
    for (k, v) in map {
        let Node::Str(key) = &k.node else {
            return Err(Error::new(path, format!("`{}` is not a key name", k.node.text())).at_line(k.line));
        };
        if let Some((_, _, first)) = out.iter().find(|(name, _, _)| name == key) {
            return Err(Error::new(
                path,
                format!("`{key}` is given twice in {what} (first on line {first}); keep one"),
            )
            .at_line(k.line)
            .in_field(key.as_str()));
        }
        if !allowed.contains(&key.as_str()) {
            let near = allowed
                .iter()
                .min_by_key(|a| strsim::damerau_levenshtein(a, key))
                .filter(|a| strsim::damerau_levenshtein(a, key) <= 2);
            return Err(Error::new(
                path,
                format!(
                    "`{key}` is not a key of {what}{}; allowed: {}",
                    near.map_or(String::new(), |n| format!(" (did you mean `{n}`?)")),
                    allowed.join(", ")
                ),
            )
            .at_line(k.line)
            .in_field(key.as_str()));
        }
        out.push((key.as_str(), v, k.line));
    }
    Ok(out)
}

/// A quantity with its unit, in SI.
fn quantity(node: &Spanned, path: &Path, field: &str, dim: Dimension) -> Result<f64> {
    let err = |m: String| Error::new(path, m).at_line(node.line).in_field(field);
    let text = match &node.node {
        Node::Str(s) => s.clone(),
        // Zero is zero in any unit (`heading: 0`).
        Node::Number(x) if *x == 0.0 => return Ok(0.0),
        Node::Number(x) => {
            return Err(err(format!(
                "{} is a bare number; give {dim} with its unit ({})",
                fmt_g(*x),
                dim.allowed()
            )));
        }
        other => {
            return Err(err(format!(
                "found {}; {dim} is needed ({})",
                other.kind(),
                dim.allowed()
            )));
        }
    };
    // `0.3 /s` and `0.3 1/s`: an inverse second, which the unit grammar
    // spells s^-1.
    let text = match (dim, crate::units::split_number(&text)) {
        (Dimension::Frequency, Some((v, u))) if matches!(u.trim(), "/s" | "1/s") => format!("{v} s^-1"),
        _ => text,
    };
    crate::units::parse_quantity(&text, dim).map_err(err)
}

fn text(node: &Spanned, path: &Path, field: &str) -> Result<String> {
    match &node.node {
        Node::Str(s) => Ok(s.clone()),
        other => Err(Error::new(path, format!("found {}; text is needed", other.kind()))
            .at_line(node.line)
            .in_field(field)),
    }
}

/// The state a segment starts from: what commands like `drive` and
/// `accelerate: {to: ..}` are relative to.
#[derive(Clone, Copy, Debug)]
struct Now {
    speed: f64,
    climb: f64,
}

const TOP_KEYS: [&str; 9] = [
    "name",
    "description",
    "source",
    "vehicle",
    "drag",
    "rate",
    "ramp",
    "start",
    "segments",
];
const START_KEYS: [&str; 6] = ["latitude", "longitude", "height", "speed", "heading", "climb"];
const COMMANDS: [&str; 8] = ["wait", "hold", "accelerate", "stop", "drive", "turn", "climb", "for"];

/// The script's parts are read each on its own, so that every problem in
/// it is reported at once ([`Error::all`]), as a datasheet's are: a part
/// refused counts as absent for the parts after it.
fn from_tree(tree: &Spanned, path: &Path) -> Result<MotionSpec> {
    let top = entries(tree, path, "a motion script", &TOP_KEYS)?;
    let get = |k: &str| top.iter().find(|(n, _, _)| *n == k).map(|(_, v, _)| *v);
    let mut errors = Vec::new();
    let name = match get("name") {
        Some(v) => kept(&mut errors, text(v, path, "name")),
        None => Some(
            path.file_stem()
                .map_or_else(|| "motion".to_string(), |s| s.to_string_lossy().into_owned()),
        ),
    };
    let vehicle = kept(&mut errors, read_vehicle(tree, &get, path));
    let rate_hz = kept(&mut errors, read_rate(&get, path));
    let default_ramp = match get("ramp") {
        Some(v) => kept(
            &mut errors,
            quantity(v, path, "ramp", Dimension::Duration).and_then(|x| nonnegative(x, v, path, "ramp")),
        ),
        None => Some(DEFAULT_RAMP),
    };
    let start = kept(&mut errors, read_start(tree, &get, path));
    let now = start.as_ref().map_or(Now { speed: 0.0, climb: 0.0 }, |s| Now {
        speed: s.speed,
        climb: s.climb,
    });
    let segments = kept(
        &mut errors,
        read_segments(tree, &get, path, now, default_ramp.unwrap_or(DEFAULT_RAMP)),
    );
    if let Some(e) = Error::all(errors) {
        return Err(e);
    }
    // (A part is missing only where its error was kept, returned above.)
    let (Some(name), Some(vehicle), Some(rate_hz), Some(start), Some(segments)) =
        (name, vehicle, rate_hz, start, segments)
    else {
        return Err(Error::new(path, "a part of the motion script could not be read"));
    };
    let Start {
        lat,
        lon,
        h,
        speed,
        heading,
        climb,
    } = start;
    Ok(MotionSpec {
        name,
        lat,
        lon,
        h,
        speed,
        heading,
        climb,
        vehicle,
        rate_hz,
        segments,
    })
}

/// `r`'s value, or None with its error added to `errors`.
fn kept<T>(errors: &mut Vec<Error>, r: Result<T>) -> Option<T> {
    r.map_err(|e| errors.push(e)).ok()
}

/// A top-level key's value, as a script's top level holds it.
type Get<'a, 't> = &'a dyn Fn(&str) -> Option<&'t Spanned>;

/// `vehicle:` (and a multirotor's `drag:`).
fn read_vehicle(tree: &Spanned, get: Get<'_, '_>, path: &Path) -> Result<Vehicle> {
    let vehicle_line = get("vehicle").map_or(tree.line, |v| v.line);
    let vehicle_name = match get("vehicle") {
        Some(v) => text(v, path, "vehicle")?,
        None => {
            return Err(Error::new(
                path,
                "no `vehicle:`; give ground, multirotor or fixed-wing (it decides how attitude follows the motion)",
            )
            .at_line(tree.line)
            .in_field("vehicle"));
        }
    };
    let drag = get("drag")
        .map(|v| quantity(v, path, "drag", Dimension::Frequency))
        .transpose()?;
    let vehicle = match vehicle_name.as_str() {
        "ground" | "car" => Vehicle::Car,
        "multirotor" | "quadcopter" => Vehicle::Multirotor {
            drag: drag.unwrap_or(DEFAULT_DRAG),
        },
        "fixed-wing" | "plane" => Vehicle::FixedWing,
        other => {
            return Err(Error::new(
                path,
                format!("`{other}` is not a vehicle; allowed: ground, multirotor, fixed-wing"),
            )
            .at_line(vehicle_line)
            .in_field("vehicle"));
        }
    };
    if drag.is_some() && !matches!(vehicle, Vehicle::Multirotor { .. }) {
        return Err(Error::new(path, "`drag:` applies to a multirotor only")
            .at_line(get("drag").map_or(0, |v| v.line))
            .in_field("drag"));
    }
    if let (Some(d), Some(v)) = (drag, get("drag"))
        && !(d > 0.0 && d <= 10.0)
    {
        return Err(Error::new(path, format!("drag {} /s is outside (0, 10] /s", fmt_g(d)))
            .at_line(v.line)
            .in_field("drag"));
    }
    Ok(vehicle)
}

/// `rate:`, in its range, or the default.
fn read_rate(get: Get<'_, '_>, path: &Path) -> Result<f64> {
    Ok(match get("rate") {
        Some(v) => {
            let r = quantity(v, path, "rate", Dimension::Frequency)?;
            if !(RATE_RANGE_HZ.0..=RATE_RANGE_HZ.1).contains(&r) {
                return Err(Error::new(
                    path,
                    format!(
                        "rate {} Hz is outside {}-{} Hz",
                        fmt_g(r),
                        fmt_g(RATE_RANGE_HZ.0),
                        fmt_g(RATE_RANGE_HZ.1)
                    ),
                )
                .at_line(v.line)
                .in_field("rate"));
            }
            r
        }
        None => DEFAULT_RATE_HZ,
    })
}

/// The state a script starts from (`start:`).
struct Start {
    lat: f64,
    lon: f64,
    h: f64,
    speed: f64,
    heading: f64,
    climb: f64,
}

/// `start:`: latitude, longitude and height required, speed, heading and
/// climb 0 by default, each in its range.
fn read_start(tree: &Spanned, get: Get<'_, '_>, path: &Path) -> Result<Start> {
    let start = get("start").ok_or_else(|| {
        Error::new(
            path,
            "no `start:`; give at least its latitude, longitude and height (speed, heading and climb default to 0)",
        )
        .at_line(tree.line)
        .in_field("start")
    })?;
    let s = entries(start, path, "`start`", &START_KEYS)?;
    let field = |k: &str, dim: Dimension| -> Result<Option<f64>> {
        s.iter()
            .find(|(n, _, _)| *n == k)
            .map(|(_, v, _)| quantity(v, path, &format!("start.{k}"), dim))
            .transpose()
    };
    let need = |k: &str, dim: Dimension| -> Result<f64> {
        field(k, dim)?.ok_or_else(|| {
            Error::new(path, format!("`start` has no `{k}`"))
                .at_line(start.line)
                .in_field(format!("start.{k}"))
        })
    };
    let line_of = |k: &str| {
        s.iter()
            .find(|(n, _, _)| *n == k)
            .map_or(start.line, |(_, v, _)| v.line)
    };
    let lat = need("latitude", Dimension::Angle)?;
    let lon = need("longitude", Dimension::Angle)?;
    let h = need("height", Dimension::Length)?;
    let speed = field("speed", Dimension::Speed)?.unwrap_or(0.0);
    let heading = field("heading", Dimension::Angle)?.unwrap_or(0.0);
    let climb = field("climb", Dimension::Speed)?.unwrap_or(0.0);
    let deg = crate::sim::earth::DEG_TO_RAD;
    for (k, v, lo, hi, unit) in [
        ("latitude", lat / deg, -89.0, 89.0, "deg"),
        ("longitude", lon / deg, -360.0, 360.0, "deg"),
        ("height", h, -12_000.0, 100_000.0, "m"),
        ("speed", speed, 0.0, 1000.0, "m/s"),
        ("heading", heading / deg, -180.0, 360.0, "deg"),
        ("climb", climb, -1000.0, 1000.0, "m/s"),
    ] {
        if !(lo..=hi).contains(&v) {
            let why = match k {
                "latitude" => " (the navigation frame is singular at the poles)",
                "heading" => " (a normalised heading: -180..180 or 0..360)",
                "speed" => " (a speed is not negative: turn the heading instead)",
                _ => "",
            };
            return Err(Error::new(
                path,
                format!(
                    "{} {unit} is outside [{}, {}] {unit}{why}",
                    fmt_g(v),
                    fmt_g(lo),
                    fmt_g(hi)
                ),
            )
            .at_line(line_of(k))
            .in_field(format!("start.{k}")));
        }
    }
    Ok(Start {
        lat,
        lon,
        h,
        speed,
        heading,
        climb,
    })
}

/// `segments:`, each read from the state the ones before leave (`now`),
/// none leaving the speed negative.
fn read_segments(
    tree: &Spanned,
    get: Get<'_, '_>,
    path: &Path,
    mut now: Now,
    default_ramp: f64,
) -> Result<Vec<Segment>> {
    let Some(list) = get("segments") else {
        return Err(
            Error::new(path, "no `segments:`; give the motion as a list of segments")
                .at_line(tree.line)
                .in_field("segments"),
        );
    };
    let Node::Seq(items) = &list.node else {
        return Err(Error::new(
            path,
            format!(
                "`segments` must be a list (lines starting with `- `); found {}",
                list.node.kind()
            ),
        )
        .at_line(list.line)
        .in_field("segments"));
    };
    if items.is_empty() {
        return Err(Error::new(path, "`segments` is empty; a motion needs at least one")
            .at_line(list.line)
            .in_field("segments"));
    }
    // Every segment read, each error kept (a segment refused leaves the
    // speed and climb as they were for the next).
    let mut segments = Vec::with_capacity(items.len());
    let mut errors = Vec::new();
    for (i, item) in items.iter().enumerate() {
        let seg = match segment(item, path, i + 1, now, default_ramp) {
            Ok(seg) => seg,
            Err(e) => {
                errors.push(e);
                continue;
            }
        };
        now.speed += seg.d_speed;
        now.climb += seg.d_climb;
        if now.speed < -1e-9 {
            errors.push(
                Error::new(
                    path,
                    format!(
                        "segment {} leaves the speed at {} m/s; a speed is not negative (turn the heading to go back)",
                        i + 1,
                        fmt_g(now.speed)
                    ),
                )
                .at_line(item.line)
                .in_field(format!("segments[{}]", i + 1)),
            );
        }
        now.speed = now.speed.max(0.0);
        segments.push(seg);
    }
    match Error::all(errors) {
        Some(e) => Err(e),
        None => Ok(segments),
    }
}

fn nonnegative(x: f64, node: &Spanned, path: &Path, field: &str) -> Result<f64> {
    if x < 0.0 {
        return Err(
            Error::new(path, format!("{} s is negative; a length of time is not", fmt_g(x)))
                .at_line(node.line)
                .in_field(field),
        );
    }
    Ok(x)
}

/// The duration of a change of `delta` at a peak rate `rate` with corners
/// of `ramp`: the rate's trapezoid has area duration - ramp (ramps shorter
/// than half the segment: [`super::spec`]), so the duration is
/// |delta|/rate + ramp, or 2|delta|/rate where the corners would meet.
fn duration_at(delta: f64, rate: f64, ramp: f64) -> f64 {
    let flat = delta.abs() / rate;
    if ramp <= flat { flat + ramp } else { 2.0 * flat }
}

/// One segment. `index` counts from 1 (errors name it).
fn segment(item: &Spanned, path: &Path, index: usize, now: Now, default_ramp: f64) -> Result<Segment> {
    let field = format!("segments[{index}]");
    let err = |line: usize, m: String| Error::new(path, m).at_line(line).in_field(field.clone());
    let Node::Map(map) = &item.node else {
        return Err(err(
            item.line,
            format!(
                "a segment is one command ({}) or the general form {{for: 10 s, speed: +2 m/s, heading: +90 deg, climb: +1 m/s, ramp: 0.5 s}}; found {}",
                COMMANDS[..7].join(", "),
                item.node.kind()
            ),
        ));
    };
    let first = map.first().map(|(k, _)| k.node.text()).unwrap_or_default();
    // The general form: a duration and any changes.
    if first == "for" || map.iter().any(|(k, _)| k.node.text() == "for") {
        let e = entries(item, path, "a segment", &["for", "speed", "heading", "climb", "ramp"])?;
        let get = |k: &str, dim: Dimension| -> Result<Option<f64>> {
            e.iter()
                .find(|(n, _, _)| *n == k)
                .map(|(_, v, _)| quantity(v, path, &format!("{field}.{k}"), dim))
                .transpose()
        };
        let duration = get("for", Dimension::Duration)?.unwrap_or(0.0);
        positive_duration(duration, item.line, path, &field)?;
        let ramp = get("ramp", Dimension::Duration)?.unwrap_or(default_ramp);
        nonnegative(ramp, item, path, &format!("{field}.ramp"))?;
        return Ok(Segment {
            duration,
            d_speed: get("speed", Dimension::Speed)?.unwrap_or(0.0),
            d_heading: get("heading", Dimension::Angle)?.unwrap_or(0.0),
            d_climb: get("climb", Dimension::Speed)?.unwrap_or(0.0),
            ramp,
        });
    }
    if map.len() != 1 {
        return Err(err(
            item.line,
            format!(
                "a segment is one command; found {} keys ({}): give each command its own `- ` line, or use the general form {{for: .., speed: .., heading: .., climb: ..}}",
                map.len(),
                map.iter().map(|(k, _)| k.node.text()).collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    let e = entries(item, path, "a segment", &COMMANDS)?;
    let (command, value, line) = e[0];
    let sub = format!("{field}.{command}");
    match command {
        "wait" | "hold" => {
            let d = quantity(value, path, &sub, Dimension::Duration)?;
            positive_duration(d, line, path, &sub)?;
            Ok(Segment::hold(d))
        }
        "drive" => {
            let distance = match &value.node {
                Node::Map(_) => {
                    let m = entries(value, path, "`drive`", &["distance"])?;
                    let (_, v, _) = m.first().ok_or_else(|| err(line, "`drive` needs a distance".into()))?;
                    quantity(v, path, &sub, Dimension::Length)?
                }
                _ => quantity(value, path, &sub, Dimension::Length)?,
            };
            if distance <= 0.0 {
                return Err(err(
                    line,
                    format!("drive {} m: a distance must be positive", fmt_g(distance)),
                ));
            }
            if now.speed <= 0.0 {
                return Err(err(
                    line,
                    "`drive` holds the speed for a distance, but the vehicle is at rest here: `accelerate` first, or `wait` to stand still".into(),
                ));
            }
            Ok(Segment::hold(distance / now.speed))
        }
        "accelerate" | "stop" | "climb" | "turn" => change(command, value, path, &sub, line, now, default_ramp),
        _ => unreachable!("entries() admits COMMANDS only; `for` is handled above"),
    }
}

fn positive_duration(d: f64, line: usize, path: &Path, field: &str) -> Result<()> {
    if d <= 0.0 {
        return Err(Error::new(
            path,
            format!(
                "a segment's duration must be positive; found {} s{}",
                fmt_g(d),
                if d < 0.0 { " (negative)" } else { "" }
            ),
        )
        .at_line(line)
        .in_field(field));
    }
    Ok(())
}

/// `accelerate`, `stop`, `climb` and `turn`: a change given by its target
/// (`to`) or amount (`by`), over a time (`in`) or at a peak rate (`at`,
/// `rate`).
fn change(
    command: &str,
    value: &Spanned,
    path: &Path,
    sub: &str,
    line: usize,
    now: Now,
    default_ramp: f64,
) -> Result<Segment> {
    let err = |m: String| Error::new(path, m).at_line(line).in_field(sub);
    // `stop: 4 s` is `stop: {in: 4 s}`.
    if command == "stop" && !matches!(value.node, Node::Map(_)) {
        let d = quantity(value, path, sub, Dimension::Duration)?;
        positive_duration(d, line, path, sub)?;
        if now.speed <= 0.0 {
            return Err(err("`stop`: the vehicle is at rest here already".into()));
        }
        return Ok(Segment::speed(d, -now.speed, default_ramp.min(0.5 * d)));
    }
    let (dim, rate_dim, keys): (Dimension, Dimension, &[&str]) = match command {
        "accelerate" => (
            Dimension::Speed,
            Dimension::Acceleration,
            &["to", "by", "in", "at", "ramp"],
        ),
        "stop" => (Dimension::Speed, Dimension::Acceleration, &["in", "at", "ramp"]),
        "climb" => (
            Dimension::Speed,
            Dimension::Acceleration,
            &["to", "by", "in", "at", "ramp"],
        ),
        _ => (Dimension::Angle, Dimension::AngularRate, &["by", "in", "rate", "ramp"]),
    };
    let m = entries(value, path, &format!("`{command}`"), keys)?;
    let get = |k: &str, d: Dimension| -> Result<Option<f64>> {
        m.iter()
            .find(|(n, _, _)| *n == k)
            .map(|(_, v, _)| quantity(v, path, &format!("{sub}.{k}"), d))
            .transpose()
    };
    let current = match command {
        "climb" => now.climb,
        "turn" => 0.0,
        _ => now.speed,
    };
    let delta = match (command, get("to", dim)?, get("by", dim)?) {
        ("stop", _, _) => -now.speed,
        (_, Some(_), Some(_)) => return Err(err(format!("`{command}` takes `to` or `by`, not both"))),
        (_, Some(to), None) => to - current,
        (_, None, Some(by)) => by,
        (_, None, None) => {
            return Err(err(format!(
                "`{command}` needs {}",
                if command == "turn" {
                    "`by:` (the angle to turn, e.g. by: 90 deg; negative turns left)"
                } else {
                    "`to:` (the target) or `by:` (the change)"
                }
            )));
        }
    };
    if command == "stop" && now.speed <= 0.0 {
        return Err(err("`stop`: the vehicle is at rest here already".into()));
    }
    if delta == 0.0 {
        return Err(err(format!(
            "`{command}` changes nothing here (already at the target); use `wait` to hold"
        )));
    }
    let ramp = get("ramp", Dimension::Duration)?.unwrap_or(default_ramp);
    if ramp < 0.0 {
        return Err(err(format!("ramp {} s is negative", fmt_g(ramp))));
    }
    let rate_key = if command == "turn" { "rate" } else { "at" };
    let duration = match (get("in", Dimension::Duration)?, get(rate_key, rate_dim)?) {
        (Some(_), Some(_)) => return Err(err(format!("`{command}` takes `in` or `{rate_key}`, not both"))),
        (Some(d), None) => {
            positive_duration(d, line, path, &format!("{sub}.in"))?;
            d
        }
        (None, Some(r)) if r > 0.0 => duration_at(delta, r, ramp),
        (None, Some(r)) => return Err(err(format!("`{rate_key}` {} must be positive", fmt_g(r)))),
        (None, None) => {
            return Err(err(format!(
                "`{command}` needs `in:` (how long it takes) or `{rate_key}:` (its peak {})",
                if command == "turn" {
                    "turn rate, e.g. 0.3 rad/s"
                } else {
                    "rate of change, e.g. 0.5 m/s^2"
                }
            )));
        }
    };
    let mut seg = Segment::hold(duration);
    seg.ramp = ramp;
    match command {
        "accelerate" | "stop" => seg.d_speed = delta,
        "climb" => seg.d_climb = delta,
        _ => seg.d_heading = delta,
    }
    Ok(seg)
}
