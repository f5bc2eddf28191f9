//! Physical quantities as users type them: a number followed by a unit,
//! written the way datasheets write it (docs/interface.md,
//! "Quantities with units"). Converted once, here, to SI.
//!
//! Over 500 lines on purpose: one grammar, its word tables and its parser
//! (the help text `UNITS_HELP` lists the same words), kept in one file so
//! the three stay in step.
//!
//! A unit is read as an expression, not looked up as a whole: words from
//! [`UNITS_HELP`]'s list joined by `/`, `*`, `.`, `·` or a space, powers
//! (`^2`, `²`, `^0.5`, `^(1/2)`) and square roots (`√`, `sqrt(...)`,
//! `rt`/`sqrt` glued to a word: `rtHz`, `rt-hr`, `sqrtHz`). Its dimension
//! (length, time, angle) decides what it measures, so `ft/s/√h` is a
//! velocity random walk and `dps/(m/s^2)` a g-sensitivity without either
//! being listed. A leading `±` (or `+/-`) is the datasheet's way of printing
//! an SD figure and is accepted; trailing `typ`, `(typ)`, `typical` and
//! `rms` are dropped.

use std::fmt;

use crate::sim::earth::{DEG_TO_RAD, G_0};

/// One display unit in SI: a value in SI divided by it is in the unit the
/// reports and figures print, a value in that unit times it is in SI.
/// The display conversions go through these, so that this file stays the
/// one place where units are converted. Each is the unit's definition
/// (the SI prefixes, 1 h = 3600 s, 1 deg/rth = 1/60 deg/s/rtHz, with
/// Groves' g and degree, `sim::earth`).
pub mod display {
    use crate::sim::earth::{DEG_TO_RAD, G_0};

    /// One mg in m/s^2 (accelerometer bias); by definition.
    pub const MG: f64 = 1e-3 * G_0;
    /// One ug in m/s^2 (accelerometer noise, ug/rtHz in m/s^2/rtHz); by definition.
    pub const UG: f64 = 1e-6 * G_0;
    /// One degree in rad.
    pub const DEG: f64 = DEG_TO_RAD;
    /// One deg/h in rad/s (gyro bias); by definition.
    pub const DEG_PER_H: f64 = DEG_TO_RAD / 3600.0;
    /// One deg/rth in rad/s/rtHz (angle random walk); by definition.
    pub const DEG_PER_RT_H: f64 = DEG_TO_RAD / 60.0;
    /// One deg/s/g in rad/s/(m/s^2) (gyro g-sensitivity).
    pub const DEG_PER_S_PER_G: f64 = DEG_TO_RAD / G_0;
}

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
    /// A distance or height, m (motion scripts).
    Length,
    /// A speed, m/s (motion scripts).
    Speed,
    /// An angle, rad (motion scripts: latitude, heading, turns).
    Angle,
    /// A frequency or inverse time, Hz = 1/s (motion scripts: rates, drag).
    Frequency,
}

/// Doubled exponents of (length, time, angle): a square root halves them.
type Dims = [i32; 3];

impl Dimension {
    /// Examples of accepted units, as shown in messages.
    pub fn allowed(self) -> &'static str {
        match self {
            Dimension::Acceleration => "e.g. m/s^2, m/s², mm/s^2, g, mg, milli-g, ug, µg, micro-g",
            Dimension::AccelNoise => {
                "e.g. m/s^2/rtHz, m/s²/√Hz, ug/rtHz, µg/√Hz, mg/sqrt(Hz), m/s/rth or ft/s/√h (velocity random walk)"
            }
            Dimension::AngularRate => "e.g. rad/s, mrad/s, deg/s, deg/sec, °/s, dps, mdps, deg/h, °/hr, dph",
            Dimension::RateNoise => {
                "e.g. deg/s/rtHz, dps/√Hz, dps/sqrtHz, dps/Hz^0.5, mdps/√Hz, deg/h/rtHz, or deg/rth, deg/√h, deg/rt-hr (angle random walk)"
            }
            Dimension::Ratio => "%, percent, ppm",
            Dimension::RatioOrAngle => {
                "%, percent, ppm, or an alignment angle in deg, °, mrad, rad, arcmin, arcsec (converted by its sine)"
            }
            Dimension::GSensitivity => "e.g. deg/s/g, °/s/g, dps/g, deg/h/g, rad/s/g, dps/(m/s^2), rad/s/(m/s^2)",
            Dimension::Duration => "s, sec, ms, min, h, hr",
            Dimension::Length => "m, mm, cm, km, ft",
            Dimension::Speed => "e.g. m/s, km/h, kn (knot), mph, ft/s",
            Dimension::Angle => "deg, °, rad, mrad, arcmin, arcsec",
            Dimension::Frequency => "Hz, 1/s",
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
            Dimension::Length => "m",
            Dimension::Speed => "m/s",
            Dimension::Angle => "rad",
            Dimension::Frequency => "Hz",
        }
    }

    fn dims(self) -> Dims {
        match self {
            Dimension::Acceleration => [2, -4, 0],
            Dimension::AccelNoise => [2, -3, 0],
            Dimension::AngularRate => [0, -2, 2],
            Dimension::RateNoise => [0, -1, 2],
            Dimension::Ratio | Dimension::RatioOrAngle => [0, 0, 0],
            Dimension::GSensitivity => [-2, 2, 2],
            Dimension::Duration => [0, 2, 0],
            Dimension::Length => [2, 0, 0],
            Dimension::Speed => [2, -2, 0],
            Dimension::Angle => [0, 0, 2],
            Dimension::Frequency => [0, -2, 0],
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
            Dimension::Length => "a length",
            Dimension::Speed => "a speed",
            Dimension::Angle => "an angle",
            Dimension::Frequency => "a frequency",
        };
        f.write_str(s)
    }
}

/// Every accepted unit word and how words combine, for `--help` and the
/// docs/guide.md (a test checks the guide carries it verbatim).
pub const UNITS_HELP: &str = "\
Units (a number, then a unit; case and spaces do not matter):
  length        m, mm, um (µm, micron), cm, km, ft (foot, feet)
  time          s (sec, second), ms (msec), min (minute), h (hr, hour); Hz
  angle         rad, mrad, urad (µrad), deg (°, º, degree), mdeg, arcmin, arcsec
  acceleration  g, mg (milli-g), ug (µg, micro-g)
  angular rate  dps (deg/s), mdps, dph (deg/h)
  ratio         % (percent, pct), ppm
Words combine with / * . · x or a space; powers as ^2, ², ^-1, ^0.5, ^(1/2)
or flattened (s2, Hz-1/2); square roots as √Hz, √(Hz), sqrt(Hz), sqrtHz,
rtHz, rt-hr. So deg/s/rtHz, dps/Hz^0.5, µg x Hz-1/2, deg/√hour, ft/s/√h,
µm/sec², mm/s^2 and dps/(m/s^2) all read as meant. Plurals (seconds,
hours, degrees, radians, meters) are read too. A leading ± (or +/-) and a
trailing typ, (typ), typical or rms are accepted. A bound (max, <, ≤, up
to) needs the datasheet's bound_sigma; %FS needs its range. Figures in LSB
(counts) must first be divided by the sensitivity figure.";

/// One unit word: SI factor and doubled (length, time, angle) exponents;
/// `rt`/`sqrt` glued to a word (`rtHz`, `rt-hr`, `sqrtHz`) is its root.
fn word(w: &str) -> Option<(f64, Dims)> {
    base_word(w).or_else(|| {
        let rest = w
            .strip_prefix("sqrt")
            .or_else(|| w.strip_prefix("rt"))
            .map(|r| r.strip_prefix('-').unwrap_or(r))?;
        let (f, d) = base_word(rest)?;
        if d.iter().any(|e| e % 2 != 0) {
            return None;
        }
        Some((f.sqrt(), d.map(|e| e / 2)))
    })
}

fn base_word(w: &str) -> Option<(f64, Dims)> {
    let ug = 1e-6 * G_0;
    let (f, d): (f64, Dims) = match w {
        "m" | "meter" | "meters" | "metre" | "metres" => (1.0, [2, 0, 0]),
        "mm" => (1e-3, [2, 0, 0]),
        "cm" => (1e-2, [2, 0, 0]),
        "km" => (1e3, [2, 0, 0]),
        "um" | "micrometer" | "micrometers" | "micrometre" | "micrometres" | "micron" | "microns" => (1e-6, [2, 0, 0]),
        "ft" | "foot" | "feet" => (0.3048, [2, 0, 0]),
        // International knot and mile (exact by definition).
        "kn" | "kt" | "knot" | "knots" => (1852.0 / 3600.0, [2, -2, 0]),
        "mph" => (1609.344 / 3600.0, [2, -2, 0]),
        "s" | "sec" | "secs" | "second" | "seconds" => (1.0, [0, 2, 0]),
        "ms" | "msec" => (1e-3, [0, 2, 0]),
        "min" | "mins" | "minute" | "minutes" => (60.0, [0, 2, 0]),
        "h" | "hr" | "hrs" | "hour" | "hours" => (3600.0, [0, 2, 0]),
        "hz" => (1.0, [0, -2, 0]),
        "rad" | "radian" | "radians" => (1.0, [0, 0, 2]),
        "mrad" | "milliradian" | "milliradians" => (1e-3, [0, 0, 2]),
        "urad" | "microradian" | "microradians" => (1e-6, [0, 0, 2]),
        "deg" | "degree" | "degrees" => (DEG_TO_RAD, [0, 0, 2]),
        "mdeg" => (1e-3 * DEG_TO_RAD, [0, 0, 2]),
        "arcmin" => (DEG_TO_RAD / 60.0, [0, 0, 2]),
        "arcsec" => (DEG_TO_RAD / 3600.0, [0, 0, 2]),
        "g" => (G_0, [2, -4, 0]),
        "mg" | "milli-g" | "millig" => (1e-3 * G_0, [2, -4, 0]),
        "ug" | "micro-g" | "microg" => (ug, [2, -4, 0]),
        "dps" => (DEG_TO_RAD, [0, -2, 2]),
        "mdps" => (1e-3 * DEG_TO_RAD, [0, -2, 2]),
        "dph" => (DEG_TO_RAD / 3600.0, [0, -2, 2]),
        "%" | "percent" | "pct" => (1e-2, [0, 0, 0]),
        "ppm" => (1e-6, [0, 0, 0]),
        _ => return None,
    };
    Some((f, d))
}

/// A parsed unit: SI factor and dimension.
#[derive(Clone, Copy, Debug)]
struct Unit {
    factor: f64,
    dims: Dims,
}

impl Unit {
    fn mul(self, o: Unit, sign: i32) -> Unit {
        Unit {
            factor: if sign > 0 {
                self.factor * o.factor
            } else {
                self.factor / o.factor
            },
            dims: [0, 1, 2].map(|i| self.dims[i] + sign * o.dims[i]),
        }
    }
    /// Raised to `num/den`, which must leave the doubled exponents whole.
    fn pow(self, num: i32, den: i32) -> Option<Unit> {
        let mut dims = [0; 3];
        for (d, &e) in dims.iter_mut().zip(&self.dims) {
            if (e * num) % den != 0 {
                return None;
            }
            *d = e * num / den;
        }
        Some(Unit {
            factor: self.factor.powf(f64::from(num) / f64::from(den)),
            dims,
        })
    }
}

/// Recursive-descent reader of a folded unit string.
struct Reader<'a> {
    s: &'a [u8],
    i: usize,
}

impl Reader<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }
    fn skip_space(&mut self) {
        while self.peek() == Some(b' ') {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.skip_space();
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn is_word_char(c: u8) -> bool {
        c.is_ascii_alphabetic() || c == b'%' || c == b'-'
    }

    /// expr := term (op term)*, op one of / * . or adjacency.
    fn expr(&mut self) -> Result<Unit, String> {
        let mut u = self.term()?;
        loop {
            self.skip_space();
            match self.peek() {
                Some(b'/') => {
                    self.i += 1;
                    u = u.mul(self.term()?, -1);
                }
                Some(b'*' | b'.') => {
                    self.i += 1;
                    u = u.mul(self.term()?, 1);
                }
                Some(c) if Self::is_word_char(c) || c == b'(' || c == b'~' => {
                    u = u.mul(self.term()?, 1);
                }
                _ => return Ok(u),
            }
        }
    }

    /// term := primary (^ exponent)? | primary exponent (a superscript
    /// flattened in copying: `s2`, `Hz-1/2`, `Hz1/2`)
    fn term(&mut self) -> Result<Unit, String> {
        let base = self.primary()?;
        let flattened = match self.peek() {
            Some(c) if c.is_ascii_digit() => true,
            Some(b'-') => self.s.get(self.i + 1).is_some_and(u8::is_ascii_digit),
            _ => false,
        };
        if flattened || self.eat(b'^') {
            let (num, den) = self.exponent()?;
            return base
                .pow(num, den)
                .ok_or_else(|| format!("the power {num}/{den} leaves a fractional dimension"));
        }
        Ok(base)
    }

    /// A power: `2`, `-1`, `0.5`, `1/2`, `(1/2)`, `(-0.5)`.
    fn exponent(&mut self) -> Result<(i32, i32), String> {
        let paren = self.eat(b'(');
        self.skip_space();
        let start = self.i;
        // Digits and a sign; a `/` only when a digit follows (`^1/2`, but
        // `^2/rtHz` is a square, then a division).
        while let Some(c) = self.peek() {
            let fraction = c == b'/' && self.s.get(self.i + 1).is_some_and(u8::is_ascii_digit);
            if c.is_ascii_digit() || c == b'.' || c == b'-' || c == b'+' || fraction {
                self.i += 1;
            } else {
                break;
            }
        }
        let text = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        if paren && !self.eat(b')') {
            return Err("a `(` after `^` is not closed".into());
        }
        let (n, d) = text.split_once('/').unwrap_or((text, "1"));
        let n: f64 = n.parse().map_err(|_| format!("`^{text}` is not a power"))?;
        let d: f64 = d.parse().map_err(|_| format!("`^{text}` is not a power"))?;
        let twice = 2.0 * n / d;
        if !twice.is_finite() || twice.fract() != 0.0 || twice.abs() > 12.0 {
            return Err(format!(
                "`^{text}` is not a whole or half power (allowed e.g. ^2, ^-1, ^0.5)"
            ));
        }
        Ok((twice as i32, 2))
    }

    /// primary := word | ( expr ) | ~ primary (a square root) | sqrt( expr ) | rt( expr )
    fn primary(&mut self) -> Result<Unit, String> {
        self.skip_space();
        if self.eat(b'(') {
            let u = self.expr()?;
            if !self.eat(b')') {
                return Err("a `(` is not closed".into());
            }
            return Ok(u);
        }
        if self.eat(b'~') {
            let u = self.primary()?;
            return u
                .pow(1, 2)
                .ok_or_else(|| "a square root of this leaves a fractional dimension".into());
        }
        let start = self.i;
        while let Some(c) = self.peek() {
            // `Hz-1/2`: a `-` before a digit starts a flattened power.
            let power = c == b'-' && self.s.get(self.i + 1).is_some_and(u8::is_ascii_digit);
            if Self::is_word_char(c) && !power {
                self.i += 1;
            } else {
                break;
            }
        }
        let w = std::str::from_utf8(&self.s[start..self.i]).unwrap_or("");
        if w.is_empty() {
            return Err(match self.peek() {
                None => "the unit ends where a unit word was expected".into(),
                Some(c) => format!("`{}` is not part of a unit", c as char),
            });
        }
        if matches!(w, "sqrt" | "rt") && self.peek() == Some(b'(') {
            self.i += 1;
            let u = self.expr()?;
            if !self.eat(b')') {
                return Err(format!("`{w}(` is not closed"));
            }
            return u
                .pow(1, 2)
                .ok_or_else(|| "a square root of this leaves a fractional dimension".into());
        }
        let (factor, dims) = word(w).ok_or_else(|| format!("`{w}` is not a unit word"))?;
        Ok(Unit { factor, dims })
    }
}

/// Fold Unicode and spelling variants into the reader's alphabet:
/// lower case, `µ` -> `u`, `°` -> `deg`, `²` -> `^2`, `√` -> `~`,
/// `·`/`×` -> `*`, whitespace runs -> one space.
fn fold(unit: &str) -> String {
    let mut out = String::with_capacity(unit.len() + 8);
    for c in unit.chars() {
        match c {
            'µ' | 'μ' => out.push('u'),
            '°' | 'º' | '˚' => out.push_str("deg"),
            '²' => out.push_str("^2"),
            '³' => out.push_str("^3"),
            '½' => out.push_str("^0.5"),
            '√' => out.push('~'),
            '·' | '×' | '⋅' => out.push('*'),
            c if c.is_whitespace() => {
                if !out.ends_with(' ') {
                    out.push(' ')
                }
            }
            c => out.extend(c.to_lowercase()),
        }
    }
    // `µg x Hz-1/2`: a lone `x` between words is a multiplication sign.
    out.trim()
        .split(' ')
        .map(|w| if w == "x" { "*" } else { w })
        .collect::<Vec<_>>()
        .join(" ")
}

/// Longest unit accepted (characters): bounds the reader's recursion.
/// Engineering choice (interface.md, input limits).
const MAX_UNIT_CHARS: usize = 48;

fn parse_unit(unit: &str) -> Result<Unit, String> {
    if unit.chars().count() > MAX_UNIT_CHARS {
        return Err(format!("it is longer than {MAX_UNIT_CHARS} characters"));
    }
    let folded = fold(unit);
    let mut r = Reader {
        s: folded.as_bytes(),
        i: 0,
    };
    let u = r.expr()?;
    r.skip_space();
    if r.i != r.s.len() {
        let rest = String::from_utf8_lossy(&r.s[r.i..]).into_owned();
        return Err(format!("`{}` after the unit is not understood", rest.replace('~', "√")));
    }
    if u.dims == [0, 0, 0] && u.factor == 1.0 && !unit.contains('%') {
        // Hz/Hz and the like: a unit that cancels to nothing says nothing.
        return Err("the unit cancels to a plain number".into());
    }
    Ok(u)
}

/// Every dimension, to name the one a misplaced unit belongs to.
const ALL: [Dimension; 11] = [
    Dimension::Acceleration,
    Dimension::AccelNoise,
    Dimension::AngularRate,
    Dimension::RateNoise,
    Dimension::RatioOrAngle,
    Dimension::GSensitivity,
    Dimension::Duration,
    Dimension::Length,
    Dimension::Speed,
    Dimension::Angle,
    Dimension::Frequency,
];

fn dims_text(d: Dims) -> String {
    let mut parts = Vec::new();
    for (name, e) in ["m", "s", "rad"].iter().zip(d) {
        match e {
            0 => {}
            2 => parts.push(name.to_string()),
            e if e % 2 == 0 => parts.push(format!("{name}^{}", e / 2)),
            e => parts.push(format!("{name}^{}", f64::from(e) / 2.0)),
        }
    }
    if parts.is_empty() {
        "a plain number".into()
    } else {
        parts.join(" ")
    }
}

/// Split `text` into its leading number and the unit after it. A leading
/// `±`, `+/-` or `+-` is accepted (a datasheet's SD figure) and dropped.
pub fn split_number(text: &str) -> Option<(f64, &str)> {
    let t = text.trim();
    let t = ["±", "+/-", "+-"]
        .iter()
        .find_map(|p| t.strip_prefix(p))
        .map_or(t, str::trim_start);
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

/// Drop a trailing `typ`, `(typ)`, `typ.`, `typical`, `(typical)`, `rms`,
/// `(rms)`; a trailing `max` / `(max)` marks an upper bound (returned as
/// `true`); refuse `min` (a minimum bounds no error).
fn strip_annotation(unit: &str) -> Result<(&str, bool), String> {
    let mut u = unit.trim();
    let mut bound = false;
    loop {
        let lower = u.to_lowercase();
        let mut cut = None;
        for a in [
            "(typ)",
            "(typ.)",
            "(typical)",
            "(rms)",
            "(1σ)",
            "(1 sigma)",
            "(max)",
            "(max.)",
            "(maximum)",
        ] {
            if lower.ends_with(a) {
                cut = Some(a.len());
            }
        }
        for a in [" typ", " typ.", " typical", " rms", " max", " max.", " maximum"] {
            if lower.ends_with(a) {
                cut = Some(a.len() - 1);
            }
        }
        if lower.ends_with("(min)") || lower.ends_with("(minimum)") {
            return Err("is a minimum, which bounds no error from above: give the typical value".into());
        }
        match cut {
            Some(n) => {
                bound |= lower[lower.len() - n..].contains("max");
                u = u[..u.len() - n].trim_end();
            }
            None => return Ok((u, bound)),
        }
    }
}

/// Why a bound is not read as a figure without being told how many SDs
/// it is.
pub const BOUND_HELP: &str = "is an upper bound (a maximum), not an SD figure: give the typical value, or say how many SDs the datasheet's bounds are with `bound_sigma:` (e.g. `bound_sigma: 3`)";

/// A leading `<`, `<=`, `≤`, `⩽`, `up to`, `below` or `less than` (an
/// upper bound, returned as `true`); a leading `>`, `≥` or `at least` is
/// refused.
fn strip_bound(text: &str) -> Result<(&str, bool), String> {
    let t = text.trim();
    let lower = t.to_lowercase();
    for p in ["<=", "≤", "⩽", "<", "up to ", "below ", "less than ", "under "] {
        if lower.starts_with(p) {
            return Ok((t[p.len()..].trim_start(), true));
        }
    }
    for p in [">=", "≥", "⩾", ">", "at least ", "above ", "more than "] {
        if lower.starts_with(p) {
            return Err("is a lower bound, which bounds no error from above: give the typical value".into());
        }
    }
    Ok((t, false))
}

/// `%FS` and its spellings (`% FS`, `%F.S.`, `% of FS`, `%FSR`, `% of full
/// scale`): a fraction of the sensor's full-scale range.
fn is_percent_of_full_scale(unit: &str) -> bool {
    let u: String = unit
        .to_lowercase()
        .chars()
        .filter(|c| !c.is_whitespace() && *c != '.')
        .collect();
    matches!(
        u.as_str(),
        "%fs" | "%offs" | "%fsr" | "%offsr" | "%fullscale" | "%offullscale" | "%ofrange" | "%range" | "%fullscalerange"
    )
}

/// A quantity as typed and in SI.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI (an angle for a ratio: its sine).
    pub si: f64,
    /// The number as typed (sign included, `±` dropped).
    pub value: f64,
    /// The unit as typed, annotations dropped.
    pub unit: String,
    /// SI per unit as typed (for an angle, radians per unit).
    pub to_si: f64,
    /// Whether the unit is an angle converted by its sine.
    pub angle: bool,
    /// Whether the figure is an upper bound (`max`, `<`, `≤`), not an SD.
    pub bound: bool,
    /// Whether the unit was `%FS` (a fraction of the full-scale range).
    pub of_full_scale: bool,
}

/// Parse "number unit" as a quantity of dimension `dim`.
/// Errors say what was found and what is allowed; an upper bound or a
/// `%FS` figure is refused with what would make it readable.
pub fn parse(text: &str, dim: Dimension) -> Result<Quantity, String> {
    let q = parse_figure(text, dim, None)?;
    if q.bound {
        return Err(format!("`{text}` {BOUND_HELP}"));
    }
    Ok(q)
}

/// [`parse`] as a datasheet figure: an upper bound is returned marked
/// ([`Quantity::bound`]) for the caller to scale, and `%FS` is read
/// against `full_scale` (SI, the section's `range:`): a rate or
/// acceleration is that fraction of it; a ratio (scale factor,
/// cross-axis) is that fraction as it stands, the error at full scale
/// relative to full scale.
pub fn parse_figure(text: &str, dim: Dimension, full_scale: Option<f64>) -> Result<Quantity, String> {
    let (body, bound_before) = strip_bound(text).map_err(|m| format!("`{text}` {m}"))?;
    let (value, unit) = split_number(body).ok_or_else(|| {
        if text.trim().is_empty() {
            format!("is empty; {dim} needs a number and a unit ({})", dim.allowed())
        } else {
            format!("`{text}` is not a number followed by a unit ({})", dim.allowed())
        }
    })?;
    if !value.is_finite() {
        return Err(format!("`{text}` is not finite"));
    }
    let (unit, bound_after) = strip_annotation(unit).map_err(|m| format!("`{text}` {m}"))?;
    let bound = bound_before || bound_after;
    if is_percent_of_full_scale(unit) {
        let fraction = value / 100.0;
        let (si, to_si) = match (dim, full_scale) {
            (Dimension::Ratio | Dimension::RatioOrAngle, _) => (fraction, 0.01),
            (Dimension::Acceleration | Dimension::AngularRate, Some(fs)) => (fraction * fs, fs / 100.0),
            (Dimension::Acceleration | Dimension::AngularRate, None) => {
                return Err(format!(
                    "`{text}` is a percentage of the full-scale range, which is not given: add the range you use (e.g. `range: 16 g` under `accelerometer:`, `range: 2000 deg/s` under `gyroscope:`)"
                ));
            }
            _ => {
                return Err(format!(
                    "`{text}`: {dim} is not given as a percentage of full scale ({})",
                    dim.allowed()
                ));
            }
        };
        return Ok(Quantity {
            si,
            value,
            unit: unit.to_string(),
            to_si,
            angle: false,
            bound,
            of_full_scale: true,
        });
    }
    if unit.is_empty() {
        return Err(format!("`{text}` has no unit; {dim} needs one ({})", dim.allowed()));
    }
    let lower = unit.to_lowercase();
    if lower.contains("lsb") || lower.contains("digit") || lower.contains("count") {
        let which = match dim {
            Dimension::Acceleration | Dimension::AccelNoise => {
                "the accelerometer's sensitivity (LSB/g, or mg/LSB) at the full-scale range you use"
            }
            Dimension::AngularRate | Dimension::RateNoise | Dimension::GSensitivity => {
                "the gyro's sensitivity (LSB/(°/s), or mdps/LSB) at the full-scale range you use"
            }
            _ => "the sensitivity figure of the same datasheet",
        };
        return Err(format!(
            "`{text}` is in sensor counts (LSB); divide it by {which} and give the result in physical units ({})",
            dim.allowed()
        ));
    }
    let u = parse_unit(unit).map_err(|m| {
        format!(
            "cannot read the unit `{unit}` in `{text}`: {m}; {dim} takes {}",
            dim.allowed()
        )
    })?;
    let angle = dim == Dimension::RatioOrAngle && u.dims == [0, 0, 2];
    if u.dims != dim.dims() && !angle {
        let other = ALL.iter().find(|d| **d != dim && d.dims() == u.dims);
        return Err(match other {
            Some(d) => format!("`{text}` is {d}, but {dim} is needed ({})", dim.allowed()),
            None => format!(
                "`{text}` has the dimension {}, but {dim} is needed ({})",
                dims_text(u.dims),
                dim.allowed()
            ),
        });
    }
    let si = if angle {
        (value * u.factor).sin()
    } else {
        value * u.factor
    };
    Ok(Quantity {
        si,
        value,
        unit: unit.to_string(),
        to_si: u.factor,
        angle,
        bound,
        of_full_scale: false,
    })
}

/// Parse "number unit" as a quantity of dimension `dim`, in SI.
pub fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, String> {
    parse(text, dim).map(|q| q.si)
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
        assert!(e.contains("`furlongs` is not a unit word"), "{e}");
        assert!(parse_quantity("1 deg", Dimension::Ratio).is_err());
        let e = parse_quantity("3 m/s", Dimension::Acceleration).unwrap_err();
        assert!(e.contains("is a speed, but an acceleration is needed"), "{e}");
        let e = parse_quantity("3 m^3/s", Dimension::Acceleration).unwrap_err();
        assert!(e.contains("the dimension m^3 s^-1"), "{e}");
        let e = parse_quantity("3 Hz/Hz", Dimension::Ratio).unwrap_err();
        assert!(e.contains("cancels"), "{e}");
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

    #[test]
    fn datasheet_spellings_are_read_as_meant() {
        // Spellings datasheets print, and the forms around them.
        let d2r = std::f64::consts::PI / 180.0;
        let g0 = 9.80665;
        use Dimension::*;
        for (s, d, si) in [
            ("3 deg/sec", AngularRate, 3.0 * d2r),
            ("3 °/sec", AngularRate, 3.0 * d2r),
            ("3 mrad/s", AngularRate, 3e-3),
            ("3 dph", AngularRate, 3.0 * d2r / 3600.0),
            ("0.005 dps/sqrtHz", RateNoise, 0.005 * d2r),
            ("0.005 dps/√(Hz)", RateNoise, 0.005 * d2r),
            ("0.005 dps/Hz^0.5", RateNoise, 0.005 * d2r),
            ("0.005 dps/Hz^(1/2)", RateNoise, 0.005 * d2r),
            ("0.005 dps/Hz^1/2", RateNoise, 0.005 * d2r),
            ("0.005 °/sec/√Hz rms", RateNoise, 0.005 * d2r),
            ("0.3 deg/rt-hr", RateNoise, 0.3 * d2r / 60.0),
            ("0.3 deg/√hour", RateNoise, 0.3 * d2r / 60.0),
            ("0.3 deg/hr^0.5", RateNoise, 0.3 * d2r / 60.0),
            ("0.3 ft/s/√h", AccelNoise, 0.3 * 0.3048 / 60.0),
            ("5 mm/s^2", Acceleration, 5e-3),
            ("5 mm/s²", Acceleration, 5e-3),
            ("5 m s^-2", Acceleration, 5.0),
            ("20 milli-g", Acceleration, 20e-3 * g0),
            ("20 mG", Acceleration, 20e-3 * g0),
            ("0.5 percent", Ratio, 5e-3),
            ("0.01 dps/(m/s^2)", GSensitivity, 0.01 * d2r),
            ("0.01 rad·s/m", GSensitivity, 0.01),
            ("0.01 rad.s/m", GSensitivity, 0.01),
            ("0.5 dps (typ)", AngularRate, 0.5 * d2r),
            ("0.5 dps typ", AngularRate, 0.5 * d2r),
            ("0.5 dps typ.", AngularRate, 0.5 * d2r),
            ("0.5 dps(typical)", AngularRate, 0.5 * d2r),
            ("±1 %", Ratio, 0.01),
            ("± 1 %", Ratio, 0.01),
            ("+/-3 dps", AngularRate, 3.0 * d2r),
            ("±0.1 deg", RatioOrAngle, (0.1 * d2r).sin()),
            ("6 arcmin", RatioOrAngle, (0.1 * d2r).sin()),
            ("0.1 µrad", RatioOrAngle, (1e-7f64).sin()),
            // `x` for times, flattened superscripts, µm.
            ("120 µg x Hz-1/2", AccelNoise, 120e-6 * g0),
            ("120 ug x Hz^-1/2", AccelNoise, 120e-6 * g0),
            ("0.005 dps/Hz1/2", RateNoise, 0.005 * d2r),
            ("5 m/s2", Acceleration, 5.0),
            ("5 m s-2", Acceleration, 5.0),
            ("50 µm/sec²", Acceleration, 50e-6),
            ("150 µm/s²/√Hz", AccelNoise, 150e-6),
            ("0.3 deg/rt-hr", RateNoise, 0.3 * d2r / 60.0),
        ] {
            let got = q(s, d);
            assert!((got - si).abs() <= 1e-12 * si.abs(), "{s}: {got} vs {si}");
        }
        // The number and unit as written are kept for reports.
        let w = parse("±0.125 deg/rth (typ)", RateNoise).unwrap();
        assert_eq!((w.value, w.unit.as_str()), (0.125, "deg/rth"));
        assert!((w.to_si - d2r / 60.0).abs() < 1e-18);
    }

    #[test]
    fn counts_maxima_and_bad_powers_are_explained() {
        let e = parse_quantity("20 LSB", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("LSB") && e.contains("gyro's sensitivity"), "{e}");
        let e = parse_quantity("60 LSB", Dimension::Acceleration).unwrap_err();
        assert!(e.contains("accelerometer's sensitivity"), "{e}");
        let e = parse_quantity("3 dps (max)", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("not an SD figure") && e.contains("bound_sigma: 3"), "{e}");
        for b in [
            "< 6 deg/hr",
            "<6 deg/hr",
            "≤ 6 deg/hr",
            "<= 6 deg/hr",
            "up to 6 deg/hr",
            "6 deg/hr max",
        ] {
            let e = parse_quantity(b, Dimension::AngularRate).unwrap_err();
            assert!(e.contains("upper bound") && e.contains("bound_sigma"), "{b}: {e}");
            let q = parse_figure(b, Dimension::AngularRate, None).unwrap();
            assert!(q.bound && (q.si - 6.0 * DEG_TO_RAD / 3600.0).abs() < 1e-18, "{b}");
        }
        for b in ["> 6 deg/hr", "≥ 6 deg/hr", "6 deg/hr (min)"] {
            let e = parse_quantity(b, Dimension::AngularRate).unwrap_err();
            assert!(e.contains("bounds no error from above"), "{b}: {e}");
        }
        // %FS: against the range for a rate, as it stands for a ratio.
        let fs = 2000.0 * DEG_TO_RAD;
        let q = parse_figure("0.1 %FS", Dimension::AngularRate, Some(fs)).unwrap();
        assert!(q.of_full_scale && (q.si - 2.0 * DEG_TO_RAD).abs() < 1e-15);
        let q = parse_figure("±0.2 % of FS typ", Dimension::Ratio, None).unwrap();
        assert!((q.si - 0.002).abs() < 1e-18);
        let e = parse_quantity("0.1 %FS", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("range: 2000 deg/s"), "{e}");
        let e = parse_figure("0.1 %FS", Dimension::RateNoise, Some(fs)).unwrap_err();
        assert!(e.contains("not given as a percentage of full scale"), "{e}");
        let e = parse_quantity("3 dps/Hz^0.3", Dimension::RateNoise).unwrap_err();
        assert!(e.contains("half power"), "{e}");
        let e = parse_quantity("3 deg/(s", Dimension::AngularRate).unwrap_err();
        assert!(e.contains("not closed"), "{e}");
        let long = format!("1 {}", "(".repeat(100_000));
        assert!(
            parse_quantity(&long, Dimension::AngularRate)
                .unwrap_err()
                .contains("longer than")
        );
        let roots = format!("1 deg/{}hz", "rt".repeat(20));
        assert!(parse_quantity(&roots, Dimension::RateNoise).is_err());
    }
}
