//! Physical quantities as users type them: a number followed by a unit,
//! written the way datasheets write it (`../shared/interface.md`,
//! "Quantities with units"). Converted once, here, to SI.

use std::fmt;

use crate::sim::earth::{DEG_TO_RAD, G_0};

/// What a quantity measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dimension {
    /// m/s^2.
    Acceleration,
    /// Accelerometer noise root-PSD, m/s^2/rtHz = m s^-1.5.
    AccelNoise,
    /// rad/s.
    AngularRate,
    /// Gyro noise root-PSD, rad/s/rtHz = rad s^-0.5.
    RateNoise,
    /// Unitless fraction (% or ppm).
    Ratio,
    /// A fraction, or a misalignment angle converted by its sine.
    RatioOrAngle,
    /// Gyro g-sensitivity, rad/s per m/s^2 = rad s / m.
    GSensitivity,
    /// A duration, s.
    Duration,
}

impl Dimension {
    /// Units accepted, as shown in messages.
    pub fn allowed(self) -> &'static str {
        match self {
            Dimension::Acceleration => "m/s^2, m/s², g, mg, ug, µg, micro-g",
            Dimension::AccelNoise => {
                "m/s^2/rtHz, m/s²/√Hz, g/rtHz, mg/rtHz, ug/rtHz, µg/√Hz, m/s/rth (velocity random walk)"
            }
            Dimension::AngularRate => "rad/s, deg/s, °/s, º/s, dps, mdps, deg/h, °/h, deg/hr, rad/h",
            Dimension::RateNoise => {
                "rad/s/rtHz, deg/s/rtHz, °/s/√Hz, dps/√Hz, mdps/√Hz, deg/h/rtHz, deg/rth, deg/√h, °/√hr, rad/rth"
            }
            Dimension::Ratio => "%, ppm",
            Dimension::RatioOrAngle => "%, ppm, or an alignment angle in deg, °, mrad, rad (converted by its sine)",
            Dimension::GSensitivity => "deg/s/g, °/s/g, dps/g, deg/h/g, °/h/g, rad/s/g, rad/s/(m/s^2)",
            Dimension::Duration => "s, ms, min, h",
        }
    }

    /// The unit values of this dimension are printed in.
    pub fn display_unit(self) -> &'static str {
        match self {
            Dimension::Acceleration => "m/s^2",
            Dimension::AccelNoise => "m/s^2/rtHz",
            Dimension::AngularRate => "rad/s",
            Dimension::RateNoise => "rad/s/rtHz",
            Dimension::Ratio | Dimension::RatioOrAngle => "1",
            Dimension::GSensitivity => "rad/s/(m/s^2)",
            Dimension::Duration => "s",
        }
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Dimension::Acceleration => "an acceleration",
            Dimension::AccelNoise => "an accelerometer noise density",
            Dimension::AngularRate => "an angular rate",
            Dimension::RateNoise => "a gyro noise density",
            Dimension::Ratio => "a ratio",
            Dimension::RatioOrAngle => "a ratio or alignment angle",
            Dimension::GSensitivity => "a gyro g-sensitivity",
            Dimension::Duration => "a duration",
        };
        f.write_str(s)
    }
}

/// Canonical spelling of a unit: spaces removed, lower case, Unicode and
/// synonym forms folded (`²` -> `^2`, `µ` -> `u`, `°` -> `deg`, `√Hz` and
/// `sqrt(Hz)` -> `rthz`, `√h`/`sqrt(hr)` -> `rth`, `dps` -> `deg/s`).
fn canonical(unit: &str) -> String {
    let mut u: String = unit
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect::<String>()
        .to_lowercase();
    for (from, to) in [
        ("²", "^2"),
        ("µ", "u"),
        ("μ", "u"),
        ("°", "deg"),
        ("º", "deg"),
        ("micro-g", "ug"),
        ("microg", "ug"),
        ("√hz", "rthz"),
        ("sqrt(hz)", "rthz"),
        ("√hr", "rth"),
        ("√h", "rth"),
        ("sqrt(hr)", "rth"),
        ("sqrt(h)", "rth"),
        ("rthr", "rth"),
        ("mdps", "mdeg/s"),
        ("dps", "deg/s"),
        ("/hr", "/h"),
        ("degs", "deg"),
        ("degrees", "deg"),
        ("m/s2", "m/s^2"),
        ("m/s/s", "m/s^2"),
    ] {
        u = u.replace(from, to);
    }
    u
}

/// SI factor of a canonical unit in a dimension, if it belongs there.
/// Angles are returned with `angle = true`.
fn factor(dim: Dimension, u: &str) -> Option<(f64, bool)> {
    let ug = 1e-6 * G_0;
    let dph = DEG_TO_RAD / 3600.0;
    let f = match (dim, u) {
        (Dimension::Acceleration, "m/s^2") => 1.0,
        (Dimension::Acceleration, "g") => G_0,
        (Dimension::Acceleration, "mg") => 1e-3 * G_0,
        (Dimension::Acceleration, "ug") => ug,
        (Dimension::AccelNoise, "m/s^2/rthz") => 1.0,
        (Dimension::AccelNoise, "g/rthz") => G_0,
        (Dimension::AccelNoise, "mg/rthz") => 1e-3 * G_0,
        (Dimension::AccelNoise, "ug/rthz") => ug,
        // Velocity random walk: 1 m/s/sqrt(h) = 1/60 m/s/sqrt(s).
        (Dimension::AccelNoise, "m/s/rth") => 1.0 / 60.0,
        (Dimension::AngularRate, "rad/s") => 1.0,
        (Dimension::AngularRate, "rad/h") => 1.0 / 3600.0,
        (Dimension::AngularRate, "deg/s") => DEG_TO_RAD,
        (Dimension::AngularRate, "mdeg/s") => 1e-3 * DEG_TO_RAD,
        (Dimension::AngularRate, "deg/h") => dph,
        (Dimension::RateNoise, "rad/s/rthz") => 1.0,
        (Dimension::RateNoise, "deg/s/rthz") => DEG_TO_RAD,
        (Dimension::RateNoise, "mdeg/s/rthz") => 1e-3 * DEG_TO_RAD,
        (Dimension::RateNoise, "deg/h/rthz") => dph,
        // Angle random walk: 1 deg/sqrt(h) = (pi/180)/60 rad/sqrt(s).
        (Dimension::RateNoise, "deg/rth") => DEG_TO_RAD / 60.0,
        (Dimension::RateNoise, "rad/rth") => 1.0 / 60.0,
        (Dimension::Ratio | Dimension::RatioOrAngle, "%") => 1e-2,
        (Dimension::Ratio | Dimension::RatioOrAngle, "ppm") => 1e-6,
        (Dimension::RatioOrAngle, "deg") => return Some((DEG_TO_RAD, true)),
        (Dimension::RatioOrAngle, "mrad") => return Some((1e-3, true)),
        (Dimension::RatioOrAngle, "rad") => return Some((1.0, true)),
        (Dimension::GSensitivity, "deg/s/g" | "deg/s/(g)") => DEG_TO_RAD / G_0,
        (Dimension::GSensitivity, "deg/h/g") => dph / G_0,
        (Dimension::GSensitivity, "rad/s/g") => 1.0 / G_0,
        (Dimension::GSensitivity, "rad/s/(m/s^2)" | "rad.s/m" | "rads/m") => 1.0,
        (Dimension::Duration, "s" | "sec") => 1.0,
        (Dimension::Duration, "ms") => 1e-3,
        (Dimension::Duration, "min") => 60.0,
        (Dimension::Duration, "h" | "hr") => 3600.0,
        _ => return None,
    };
    Some((f, false))
}

/// Every dimension, to name the one a misplaced unit belongs to.
const ALL: [Dimension; 7] = [
    Dimension::Acceleration,
    Dimension::AccelNoise,
    Dimension::AngularRate,
    Dimension::RateNoise,
    Dimension::RatioOrAngle,
    Dimension::GSensitivity,
    Dimension::Duration,
];

/// Split `text` into its leading number and the unit after it.
pub fn split_number(text: &str) -> Option<(f64, &str)> {
    let t = text.trim();
    let end = t
        .char_indices()
        .take_while(|&(i, c)| {
            c.is_ascii_digit()
                || c == '.'
                || ((c == '+' || c == '-') && (i == 0 || matches!(t.as_bytes()[i - 1], b'e' | b'E')))
                || ((c == 'e' || c == 'E')
                    && i > 0
                    && t[i + 1..].starts_with(|d: char| d.is_ascii_digit() || d == '-' || d == '+'))
        })
        .map(|(i, c)| i + c.len_utf8())
        .last()?;
    let v: f64 = t[..end].parse().ok()?;
    Some((v, t[end..].trim()))
}

/// Parse "number unit" as a quantity of dimension `dim`, in SI.
/// Errors say what was found and what is allowed.
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, String> {
    let (v, unit) =
        split_number(text).ok_or_else(|| format!("`{text}` is not a number followed by a unit ({})", dim.allowed()))?;
    if !v.is_finite() {
        return Err(format!("`{text}` is not finite"));
    }
    if unit.is_empty() {
        return Err(format!("`{text}` has no unit; {dim} needs one of: {}", dim.allowed()));
    }
    let u = canonical(unit);
    match factor(dim, &u) {
        Some((f, false)) => Ok(v * f),
        Some((f, true)) => Ok((v * f).sin()),
        None => {
            let other = ALL.iter().find(|d| **d != dim && factor(**d, &u).is_some());
            Err(match other {
                Some(d) => format!("`{text}` is {d}, but {dim} is needed ({})", dim.allowed()),
                None => format!("unknown unit `{unit}` in `{text}`; {dim} takes {}", dim.allowed()),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn q(s: &str, d: Dimension) -> f64 {
        parse_quantity(s, d).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn every_interface_unit_converts() {
        let ug = 9.80665e-6;
        let d2r = std::f64::consts::PI / 180.0;
        use Dimension::*;
        for (s, d, si) in [
            ("0.784 m/s^2", Acceleration, 0.784),
            ("0.784 m/s²", Acceleration, 0.784),
            ("1 g", Acceleration, 9.80665),
            ("1 mg", Acceleration, 1e3 * ug),
            ("900 ug", Acceleration, 900.0 * ug),
            ("900 µg", Acceleration, 900.0 * ug),
            ("900 micro-g", Acceleration, 900.0 * ug),
            ("0.0039 m/s^2/rtHz", AccelNoise, 0.0039),
            ("0.0039 m/s²/√Hz", AccelNoise, 0.0039),
            ("100 ug/rtHz", AccelNoise, 100.0 * ug),
            ("100 µg/√Hz", AccelNoise, 100.0 * ug),
            ("0.1 mg/rtHz", AccelNoise, 100.0 * ug),
            ("0.06 m/s/rth", AccelNoise, 0.001),
            ("100 µg/sqrt(Hz)", AccelNoise, 100.0 * ug),
            ("1 rad/s", AngularRate, 1.0),
            ("20 deg/s", AngularRate, 20.0 * d2r),
            ("20 °/s", AngularRate, 20.0 * d2r),
            ("20 º/s", AngularRate, 20.0 * d2r),
            ("20 dps", AngularRate, 20.0 * d2r),
            ("10 deg/h", AngularRate, 10.0 * d2r / 3600.0),
            ("10 °/h", AngularRate, 10.0 * d2r / 3600.0),
            ("10 deg/hr", AngularRate, 10.0 * d2r / 3600.0),
            ("0.005 deg/s/rtHz", RateNoise, 0.005 * d2r),
            ("0.005 °/s/√Hz", RateNoise, 0.005 * d2r),
            ("0.005 dps/√Hz", RateNoise, 0.005 * d2r),
            ("5 mdps/√Hz", RateNoise, 0.005 * d2r),
            ("0.01 deg/rth", RateNoise, 0.01 * d2r / 60.0),
            ("0.01 deg/√h", RateNoise, 0.01 * d2r / 60.0),
            ("0.01 °/√hr", RateNoise, 0.01 * d2r / 60.0),
            ("0.01 deg/sqrt(h)", RateNoise, 0.01 * d2r / 60.0),
            ("1e-4 rad/s/rtHz", RateNoise, 1e-4),
            ("3 %", Ratio, 0.03),
            ("500 ppm", Ratio, 5e-4),
            ("0.1 deg", RatioOrAngle, (0.1 * d2r).sin()),
            ("2 mrad", RatioOrAngle, (2e-3f64).sin()),
            ("0.1 deg/s/g", GSensitivity, 0.1 * d2r / 9.80665),
            ("0.1 °/s/g", GSensitivity, 0.1 * d2r / 9.80665),
            ("1 deg/h/g", GSensitivity, d2r / 3600.0 / 9.80665),
            ("2e-7 rad/s/(m/s^2)", GSensitivity, 2e-7),
            ("1000 s", Duration, 1000.0),
            ("500 ms", Duration, 0.5),
            ("2 min", Duration, 120.0),
            ("0.5 h", Duration, 1800.0),
        ] {
            let got = q(s, d);
            assert!((got - si).abs() <= 1e-12 * si.abs(), "{s}: {got} vs {si}");
        }
    }

    #[test]
    fn wrong_dimension_and_missing_unit_are_named() {
        let e = parse_quantity("20 deg/s", Dimension::Acceleration).unwrap_err();
        assert!(
            e.contains("an angular rate") && e.contains("an acceleration is needed"),
            "{e}"
        );
        let e = parse_quantity("20", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("no unit"), "{e}");
        let e = parse_quantity("abc deg/s", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("not a number"), "{e}");
        let e = parse_quantity("3 furlongs", Dimension::Ratio).unwrap_err();
        assert!(e.contains("unknown unit"), "{e}");
        assert!(parse_quantity("1 deg", Dimension::Ratio).is_err());
    }

    #[test]
    fn equivalent_spellings_round_trip_to_the_same_si_value() {
        use Dimension::*;
        let same = |a: &str, b: &str, d: Dimension| {
            let (x, y) = (q(a, d), q(b, d));
            assert!((x - y).abs() <= 1e-12 * x.abs().max(y.abs()), "{a} = {x} but {b} = {y}");
        };
        same("1 deg/s", "3600 deg/h", AngularRate);
        same("1 dps", "1000 mdps", AngularRate);
        same("1 rad/s", "57.29577951308232 deg/s", AngularRate);
        same("1 g", "1000 mg", Acceleration);
        same("1 mg", "1000 ug", Acceleration);
        same("1 mg", "0.00980665 m/s^2", Acceleration);
        same("60 deg/h/rtHz", "1 deg/rth", RateNoise); // 1 deg/sqrt(h) = 60 deg/h/sqrt(Hz)
        same("1 deg/rth", "0.016666666666666666 deg/s/rtHz", RateNoise);
        same("1 m/s/rth", "0.016666666666666666 m/s^2/rtHz", AccelNoise);
        same("1 mg/rtHz", "1000 ug/rtHz", AccelNoise);
        same("1 %", "10000 ppm", Ratio);
        same("1 deg/s/g", "3600 deg/h/g", GSensitivity);
        // Every value printed in SI with its SI unit parses back to itself.
        for (d, unit) in [
            (Acceleration, "m/s^2"),
            (AccelNoise, "m/s^2/rtHz"),
            (AngularRate, "rad/s"),
            (RateNoise, "rad/s/rtHz"),
            (GSensitivity, "rad/s/(m/s^2)"),
        ] {
            let v = q("0.0123 mg", Acceleration) * 7.7;
            assert_eq!(q(&format!("{v} {unit}"), d), v);
            assert_eq!(d.display_unit(), unit);
        }
    }

    #[test]
    fn negative_and_exponent_numbers_parse() {
        assert_eq!(q("-2.5e-3 m/s^2", Dimension::Acceleration), -2.5e-3);
        assert!((q("1E2 ppm", Dimension::Ratio) - 1e-4).abs() < 1e-18);
    }
}
