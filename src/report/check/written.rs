//! Values as the datasheet wrote them: a parameter's value per sensor in
//! the unit the datasheet used (else one for people), rounded as the
//! reports print it (two significant digits, down, for a limit), and the
//! marks of figures that were assumed.

use crate::advisor::{Parameter, PlanStep, SensorReport};
use crate::datasheet::Datasheet;
use crate::fmt::g;
use crate::fmt::{clean, sig2_down};

/// A value of `param` (in its JSON display unit) in the unit the datasheet
/// wrote it in, else in a unit for people (gyro biases below 0.1 deg/s in
/// deg/h, gyro noise below 0.001 deg/s/rtHz in deg/rth).
pub(super) fn as_written(param: Parameter, v: f64, sheet: &Datasheet) -> (f64, String) {
    if let Some(w) = sheet.written(param.datasheet_field()) {
        return (w.from_si(v / param.unit().1), w.unit.clone());
    }
    for_people(param, v)
}

/// A value of `param` (its JSON display unit) in a unit for people.
pub(super) fn for_people(param: Parameter, v: f64) -> (f64, String) {
    use Parameter::*;
    match param {
        GyroBias if v < 0.1 => (v * 3600.0, "deg/h".into()),
        GyroNoise if v < 1e-3 => (v * 60.0, "deg/rth".into()),
        GyroGSensitivity if v < 0.01 => (v * 3600.0, "deg/h/g".into()),
        p => (v, p.unit().0.into()),
    }
}

/// A datasheet figure for people (the number as typed).
pub(super) fn current_text(param: Parameter, v: f64, sheet: &Datasheet) -> String {
    let (x, u) = as_written(param, v, sheet);
    format!("{} {u}", g(clean(x)))
}

/// A limit or target for people: two significant digits, rounded down.
pub(super) fn limit_text(param: Parameter, v: f64, sheet: &Datasheet) -> String {
    let (x, u) = as_written(param, v, sheet);
    format!("{} {u}", g(sig2_down(x)))
}

/// Per-sensor value of an array's averaged figure.
pub(super) fn per_sensor(v: f64, array: u32) -> f64 {
    v * f64::from(array).sqrt()
}

/// A current value for a report's column, marked where the datasheet
/// leaves it out (the value is then the assumed one).
pub(super) fn current_cell(param: Parameter, v: f64, r: &SensorReport) -> String {
    let t = current_text(param, v, &r.sheet);
    match assumed_mark(param, &r.sheet, "assumed") {
        Some(mark) => format!("{t} {mark}"),
        None => t,
    }
}

/// A plan step's target: the datasheet value itself where none is asked.
pub(super) fn target_text(s: &PlanStep, r: &SensorReport) -> String {
    if s.factor > 1.0 + 1e-9 {
        limit_text(s.parameter, per_sensor(s.target, r.array), &r.sheet)
    } else {
        current_text(s.parameter, per_sensor(s.current, r.array), &r.sheet)
    }
}

pub(super) fn current_header(r: &SensorReport) -> String {
    let mut h = String::from("current (1σ");
    if r.array > 1 {
        h.push_str(", per sensor");
    }
    if r.sheet.sigma != 1.0 {
        h.push_str(&format!(": ± figure / {}", g(r.sheet.sigma)));
    }
    h.push(')');
    h
}

pub(super) fn limit_header(r: &SensorReport) -> &'static str {
    match (r.pass(), r.array > 1) {
        (true, false) => "could be up to",
        (true, true) => "could be up to (per sensor)",
        (false, false) => "limit",
        (false, true) => "limit (per sensor)",
    }
}

/// A per-axis figure: one number when the axes agree.
pub(super) fn axes(v: &nalgebra::Vector3<f64>, unit: &str) -> String {
    let u = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    if v.x == v.y && v.y == v.z {
        format!("{}{u}", g(v.x))
    } else {
        format!("[{}, {}, {}]{u}", g(v.x), g(v.y), g(v.z))
    }
}

/// A datasheet's figures, in the order the report lists them.
pub(super) const FIELDS: [&str; 9] = [
    "accelerometer.bias",
    "accelerometer.noise",
    "accelerometer.scale_factor",
    "accelerometer.cross_axis",
    "gyroscope.bias",
    "gyroscope.noise",
    "gyroscope.scale_factor",
    "gyroscope.cross_axis",
    "gyroscope.g_sensitivity",
];

/// Which of a parameter's figures the datasheet leaves out, as a mark
/// for its value: "(assumed)" (all of them), "(cross-axis assumed)" (one
/// of a group), None (all given); `word` is "assumed" or "typical".
pub(super) fn assumed_mark(param: Parameter, sheet: &Datasheet, word: &str) -> Option<String> {
    let fields: Vec<&str> = FIELDS.into_iter().filter(|f| field_parameter(f) == param).collect();
    let left_out: Vec<&str> = fields
        .iter()
        .filter(|f| sheet.missing.iter().any(|m| m.field() == **f))
        .map(|f| match f.split_once('.').map_or(*f, |(_, k)| k) {
            "scale_factor" => "scale factor",
            "cross_axis" => "cross-axis",
            "g_sensitivity" => "g-sensitivity",
            k => k,
        })
        .collect();
    match left_out.len() {
        0 => None,
        n if n == fields.len() => Some(format!("({word})")),
        _ => Some(format!("({} {word})", left_out.join(", "))),
    }
}

/// The parameter a datasheet field belongs to.
pub(super) fn field_parameter(field: &str) -> Parameter {
    match field {
        "accelerometer.bias" => Parameter::AccelBias,
        "accelerometer.noise" => Parameter::AccelNoise,
        "accelerometer.scale_factor" | "accelerometer.cross_axis" => Parameter::AccelHigherOrder,
        "gyroscope.bias" => Parameter::GyroBias,
        "gyroscope.noise" => Parameter::GyroNoise,
        "gyroscope.g_sensitivity" => Parameter::GyroGSensitivity,
        _ => Parameter::GyroHigherOrder,
    }
}

/// The figures as read (table rows): each field, its 1-sigma value
/// as used (in the unit written, else a unit for people), and whether the
/// datasheet gives it or it is assumed.
pub(super) fn figure_rows(r: &SensorReport) -> Vec<[String; 3]> {
    let sheet = &r.sheet;
    let s = &sheet.sds;
    let vec_text = |v: &nalgebra::Vector3<f64>, f: &str| {
        let one = |x: f64| value_as_written(f, x, sheet);
        if v.x == v.y && v.y == v.z {
            one(v.x)
        } else {
            format!("[{}, {}, {}]", one(v.x), one(v.y), one(v.z))
        }
    };
    let scalar = |f: &str| match f {
        "accelerometer.noise" => s.accel_noise,
        "accelerometer.scale_factor" => s.accel_ho.scale_factor,
        "accelerometer.cross_axis" => s.accel_ho.cross_axis,
        "gyroscope.noise" => s.gyro_noise,
        "gyroscope.scale_factor" => s.gyro_ho.scale_factor,
        "gyroscope.cross_axis" => s.gyro_ho.cross_axis,
        _ => s.gyro_ho.g_sensitivity,
    };
    let fields: Vec<(&str, String)> = FIELDS
        .into_iter()
        .map(|f| {
            let v = match f {
                "accelerometer.bias" => vec_text(&s.accel_bias, f),
                "gyroscope.bias" => vec_text(&s.gyro_bias, f),
                _ => value_as_written(f, scalar(f), sheet),
            };
            (f, v)
        })
        .collect();
    fields
        .iter()
        .map(|(f, v)| {
            let how = match sheet.missing.iter().find(|m| m.field() == *f) {
                Some(m) if m.typical != m.favourable => format!(
                    "assumed (not given): the tactical value; also judged at the typical {} {}",
                    sheet.grade.name(),
                    m.typical_text()
                ),
                Some(_) => "assumed (not given): the tactical value".to_string(),
                None => {
                    let noise = f.ends_with("noise");
                    if noise || sheet.sigma == 1.0 {
                        "given".to_string()
                    } else {
                        format!("given; the '±' figure / {}", g(sheet.sigma))
                    }
                }
            };
            [f.to_string(), v.clone(), how]
        })
        .collect()
}

/// A 1-sigma SI value of a datasheet field in the unit the datasheet
/// wrote it in, else in a unit for people.
pub(super) fn value_as_written(field: &str, si: f64, sheet: &Datasheet) -> String {
    if let Some(w) = sheet.written(field) {
        return format!("{} {}", g(clean(w.from_si(si))), w.unit);
    }
    let p = field_parameter(field);
    let (x, u) = for_people(p, si * p.unit().1);
    format!("{} {u}", g(clean(x)))
}

/// How to verify a "PASS only if" figure: the test that measures it.
pub(super) fn measure_how(field: &str) -> &'static str {
    field_parameter(field).how()
}
