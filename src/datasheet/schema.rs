//! The datasheet's schema: the keys of each section and which are
//! required, the names datasheets use for them (synonyms, "did you mean"),
//! what each bias key stands for, example values for messages, and the
//! physical limits past which a figure is refused.

use crate::mc::parameter::Parameter;

/// Largest array a datasheet may declare: the method's.
pub use crate::mc::point::MAX_ARRAY;

/// The keys of each section: (key, required).
pub(super) const TOP: [(&str, bool); 9] = [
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
/// The keys both sections have, after their offset key.
const SHARED: [(&str, bool); 6] = [
    ("bias_over_temperature", false),
    ("in_run_bias_stability", false),
    ("bias_instability", false),
    ("noise", true),
    ("scale_factor", false),
    ("cross_axis", false),
];
pub(super) const ACCEL: [(&str, bool); 10] = crate::fmt::concat(
    [("bias", false), ("turn_on_bias", false), ("zero_g_offset", false)],
    SHARED,
    [("range", false)],
);
pub(super) const GYRO: [(&str, bool); 11] = crate::fmt::concat(
    [("bias", false), ("turn_on_bias", false), ("zero_rate_offset", false)],
    SHARED,
    [("g_sensitivity", false), ("range", false)],
);

/// What a bias key of a datasheet stands for (docs/method.md §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum BiasKind {
    /// The turn-on (run-to-run) bias: what the filter must estimate.
    TurnOn,
    /// The bias band over the operating temperatures.
    OverTemperature,
    /// The in-run bias stability (the Allan-deviation minimum).
    InRun,
}

/// The bias keys of a section and what each stands for.
pub(super) fn bias_kind(key: &str) -> Option<BiasKind> {
    match key {
        "bias" | "turn_on_bias" | "zero_g_offset" | "zero_rate_offset" => Some(BiasKind::TurnOn),
        "bias_over_temperature" => Some(BiasKind::OverTemperature),
        "in_run_bias_stability" | "bias_instability" => Some(BiasKind::InRun),
        _ => None,
    }
}

/// Names datasheets use for the keys (a synonym points to its key).
pub(super) const SYNONYMS: [(&str, &str); 35] = [
    ("offset", "bias"),
    ("sensitivity_tolerance", "scale_factor"),
    ("sensitivity_error", "scale_factor"),
    ("linear_acceleration_effect", "g_sensitivity"),
    ("angular_random_walk", "noise"),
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

/// Figures datasheets print that the method does not model, and what
/// each is (docs/method.md §6): refused with that reason, not as unknown.
const NOT_MODELLED: [(&str, &str); 14] = [
    ("nonlinearity", "nonlinearity"),
    ("non_linearity", "nonlinearity"),
    ("scale_factor_nonlinearity", "nonlinearity"),
    ("offset_tempco", "temperature effects"),
    ("bias_tempco", "temperature effects"),
    ("sensitivity_tempco", "temperature effects"),
    ("scale_factor_tempco", "temperature effects"),
    ("tempco", "temperature effects"),
    ("temperature_coefficient", "temperature effects"),
    ("zero_g_offset_tempco", "temperature effects"),
    ("zero_rate_offset_tempco", "temperature effects"),
    ("vibration_rectification", "vibration rectification"),
    (
        "bandwidth",
        "the sensor's bandwidth (the simulation samples at the motion's rate)",
    ),
    (
        "output_data_rate",
        "the output data rate (the simulation samples at the motion's rate)",
    ),
];

/// Why a key is refused when it names a figure the method does not
/// model: the message, or None for any other key.
pub(super) fn not_modelled(key: &str) -> Option<String> {
    let k = key.trim().to_lowercase().replace(['-', ' '], "_");
    NOT_MODELLED.iter().find(|(from, _)| *from == k).map(|(_, what)| {
        format!(
            "`{key}` is a figure the method does not model ({what}: docs/method.md §6, the IMU errors are constant over a run, linear and at one temperature); leave it out, the report's caveats say what a verdict does not cover"
        )
    })
}

/// "did you mean" for an unknown key in a section with `keys`.
pub(super) fn suggestion(key: &str, keys: &[&str], section: &str) -> String {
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
pub(super) fn example(field: &str) -> &'static str {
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

/// The largest SD (SI) a typed figure may have, and that limit as
/// printed: past it no sensor of the kind is meant (an accelerometer bias
/// over 1 g) and the method's small-error filter would not apply. The
/// same limits stop the margin searches ([`crate::mc::parameter::Parameter::physical_max`]);
/// datasheets and `simulate` refuse beyond them alike.
pub fn physical_limit(field: &str) -> Option<(f64, &'static str)> {
    let (p, shown) = match field {
        "accelerometer.bias" => (Parameter::AccelBias, "1 g"),
        "gyroscope.bias" => (Parameter::GyroBias, "100 deg/s"),
        "accelerometer.noise" => (Parameter::AccelNoise, "10 mg/rtHz"),
        "gyroscope.noise" => (Parameter::GyroNoise, "1 deg/s/rtHz"),
        "accelerometer.scale_factor"
        | "accelerometer.cross_axis"
        | "gyroscope.scale_factor"
        | "gyroscope.cross_axis" => (Parameter::AccelHigherOrder, "10 %"),
        "gyroscope.g_sensitivity" => (Parameter::GyroGSensitivity, "1 deg/s/g"),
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
pub(super) fn field_name(section: &str, key: &str) -> &'static str {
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
