//! One value of a datasheet checked: a figure with its unit (per axis,
//! bounds, `%FS`), a full-scale range, a ratio, a text, `sigma`, the
//! array. Every problem is collected; none stops the reading.

use std::path::Path;

use nalgebra::Vector3;

use super::Written;
use super::schema::{MAX_ARRAY, beyond_physical, example, suggestion};
use crate::error::Error;
use crate::units::{BOUND_HELP, Dimension, Quantity, parse_figure};
use crate::yaml::{Node, Spanned};

/// How one figure's values are judged: its dimension, whether per-axis
/// values may be signed offsets, whether it is a noise density (an RMS
/// figure: no sigma), and the section's full-scale range for `%FS`.
struct FigureRule {
    dim: Dimension,
    signed: bool,
    noise: bool,
    full_scale: Option<f64>,
}

/// The checker: every problem is collected, none stops the reading.
pub(super) struct Reader<'a> {
    pub(super) path: &'a Path,
    pub(super) errors: Vec<Error>,
    pub(super) written: Vec<Written>,
    pub(super) notes: Vec<String>,
    /// How many SDs a '±' figure is, and an upper bound (`bound_sigma`).
    pub(super) sigma: f64,
    pub(super) bound_sigma: Option<f64>,
    /// The full-scale range of each section (SI), for `%FS` figures.
    pub(super) accel_range: Option<f64>,
    pub(super) gyro_range: Option<f64>,
    /// `calibrated:` as read (before the sections).
    pub(super) calibrated: Option<bool>,
}

impl Reader<'_> {
    pub(super) fn error(&mut self, field: &str, line: usize, msg: impl Into<String>) {
        let mut e = Error::new(self.path, msg).in_field(field);
        if line > 0 {
            e = e.at_line(line);
        }
        self.errors.push(e);
    }

    /// The entries of a mapping by key, after reporting unknown and
    /// repeated keys and missing required ones; `section` names the
    /// section (empty at the top).
    pub(super) fn entries<'n>(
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
                None => match super::schema::not_modelled(&key) {
                    Some(why) => self.error(&prefix(&key), k.line, why),
                    None => {
                        let hint = suggestion(&key, &names, section);
                        self.error(&prefix(&key), k.line, format!("unknown key `{key}`{hint}"));
                    }
                },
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
    pub(super) fn figure(
        &mut self,
        field: &'static str,
        v: &Spanned,
        dim: Dimension,
        signed: bool,
    ) -> Option<Vector3<f64>> {
        let full_scale = if field.starts_with("accelerometer.") {
            self.accel_range
        } else {
            self.gyro_range
        };
        let noise = matches!(dim, Dimension::AccelNoise | Dimension::RateNoise);
        let rule = FigureRule {
            dim,
            signed,
            noise,
            full_scale,
        };
        let one = |r: &mut Self, s: &Spanned, per_axis: bool| r.one_value(field, s, &rule, per_axis);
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
        // The unit the figure was written in: the first ratio's, else the
        // first angle's (shown back as an angle).
        if !self.written.iter().any(|w| w.field == field)
            && let Some(q) = qs.iter().find(|q| !q.angle).or(qs.first())
        {
            self.written.push(Written {
                field,
                unit: q.unit.clone(),
                to_si: q.to_si,
                angle: q.angle,
            });
        }
        if let Some(q) = qs.iter().find(|q| q.of_full_scale)
            && !matches!(dim, Dimension::Ratio | Dimension::RatioOrAngle)
        {
            self.notes.push(format!(
                "{field}: `{} {}` read as that share of the full-scale range (`range:`), {} {}",
                crate::fmt::fmt_g(q.value),
                q.unit,
                // Four significant digits: the share is the datasheet's, to
                // its few digits.
                crate::fmt::g(q.si),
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

    /// One value of a figure as written: a quantity with its unit (the
    /// sigma beside it, a bound, a negative value judged by `rule`), or
    /// refused.
    fn one_value(&mut self, field: &'static str, s: &Spanned, rule: &FigureRule, per_axis: bool) -> Option<Quantity> {
        match &s.node {
            Node::Str(written) => self.written_value(field, s.line, written, rule, per_axis),
            Node::Number(x) => {
                self.error(
                    field,
                    s.line,
                    format!(
                        "found the bare number {}; {} needs a unit ({}), e.g. `{}`",
                        crate::fmt::fmt_g(*x),
                        rule.dim,
                        rule.dim.allowed(),
                        example(field)
                    ),
                );
                None
            }
            other => {
                self.error(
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
    }

    /// A value written as text: its sigma beside it (a noise density's is
    /// 1), the quantity, and where it is a bound, the SDs it is read as.
    fn written_value(
        &mut self,
        field: &'static str,
        line: usize,
        written: &str,
        rule: &FigureRule,
        per_axis: bool,
    ) -> Option<Quantity> {
        // A sigma written beside the figure is its own,
        // overriding the file's `sigma:` (interface.md).
        let (t, beside) = split_sigma(written);
        let beside = match beside {
            Some(Err(m)) => {
                self.error(field, line, format!("found `{written}`: {m}"));
                return None;
            }
            Some(Ok(k)) if rule.noise && k != 1.0 => {
                self.error(
                    field,
                    line,
                    format!("found `{written}`: a noise density is an RMS figure (1 sigma); a sigma of {} beside it has no meaning: give the density as printed", crate::fmt::fmt_g(k)),
                );
                return None;
            }
            Some(Ok(k)) => Some(k),
            None => None,
        };
        let t = t.as_str();
        match parse_figure(t, rule.dim, rule.full_scale) {
            Ok(q) if q.si < 0.0 && !(rule.signed && per_axis) => {
                let why = if rule.noise {
                    "a noise density is an RMS figure, give its size"
                } else {
                    "an SD figure is a size: give it without the sign (signed values are read only per axis, as the x, y, z offsets of one part)"
                };
                self.error(field, line, format!("found `{t}`, which is negative; {why}"));
                None
            }
            Ok(q) if q.bound => match beside.or(self.bound_sigma) {
                None => {
                    self.error(field, line, format!("found `{t}`, which {BOUND_HELP}"));
                    None
                }
                Some(k) => {
                    let mut q = q;
                    if rule.noise {
                        self.notes.push(format!(
                        "{field}: `{t}` is a bound; used as it stands (a noise density is not divided by a sigma, and the bound is the worse figure)"
                    ));
                    } else {
                        self.notes.push(format!(
                            "{field}: `{written}` is a bound, read as {} SDs ({})",
                            crate::fmt::fmt_g(k),
                            if beside.is_some() {
                                "the sigma beside it"
                            } else {
                                "`bound_sigma`"
                            }
                        ));
                        // The caller divides by `sigma`: scale so
                        // that leaves the bound / bound_sigma.
                        q.si *= self.sigma / k;
                    }
                    Some(q)
                }
            },
            Ok(mut q) => {
                if let Some(k) = beside.filter(|_| !rule.noise) {
                    if k != self.sigma {
                        self.notes.push(format!(
                            "{field}: `{written}` read at the sigma beside it, {} SDs, not the file's `sigma: {}`",
                            crate::fmt::fmt_g(k),
                            crate::fmt::fmt_g(self.sigma)
                        ));
                    }
                    // The caller divides by `sigma`: scale so
                    // that leaves the figure / k.
                    q.si *= self.sigma / k;
                }
                Some(q)
            }
            Err(m) => {
                self.error(field, line, m);
                None
            }
        }
    }

    /// A section's full-scale range: above 0.
    pub(super) fn range(&mut self, field: &'static str, v: &Spanned, dim: Dimension) -> Option<f64> {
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
    pub(super) fn ratio(&mut self, field: &'static str, v: &Spanned, dim: Dimension) -> Option<f64> {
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

    pub(super) fn text(&mut self, field: &str, v: &Spanned) -> Option<String> {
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
    pub(super) fn sigma(&mut self, field: &str, v: &Spanned) -> Option<f64> {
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

    pub(super) fn array(&mut self, v: &Spanned) -> Option<u32> {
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

/// A sigma written beside a figure, as datasheets print it: `(3σ)`,
/// `(3 sigma)`, `(1-sigma)`, `1σ`, `(2 SD)`, after the value and unit.
/// Returns the text without it and, where one was written, how many SDs
/// (a positive number) or why it cannot be read.
pub(super) fn split_sigma(text: &str) -> (String, Option<std::result::Result<f64, String>>) {
    let t = text.trim_end();
    // The annotation: inside trailing parentheses, or the last words.
    let (head, inner) = match t
        .strip_suffix(')')
        .and_then(|x| x.rfind('(').map(|i| (&x[..i], &x[i + 1..])))
    {
        Some((head, inner)) => (head, inner),
        None => ("", t),
    };
    let inner = inner.trim();
    let lower = inner.to_lowercase();
    if lower.len() != inner.len() {
        return (text.to_string(), None);
    }
    let Some(body) = ["sigma", "σ", "sd"]
        .iter()
        .find_map(|w| lower.strip_suffix(w))
        .map(|b| b.trim_end().trim_end_matches('-').trim_end())
    else {
        return (text.to_string(), None);
    };
    // The number before the word: the last token of `body`.
    let cut = body.rfind(|c: char| c.is_whitespace()).map_or(0, |i| i + 1);
    let number = &body[cut..];
    if head.is_empty() && cut == 0 {
        // `1σ` with nothing before it: a figure with no value.
        return (text.to_string(), None);
    }
    let rest = if head.is_empty() {
        // Without parentheses: the words before the number are the figure
        // (lower-casing keeps byte offsets for these ASCII and σ words).
        inner[..cut.min(inner.len())].trim_end().to_string()
    } else {
        format!(
            "{}{}",
            head.trim_end(),
            if cut > 0 {
                format!(" {}", &inner[..cut].trim())
            } else {
                String::new()
            }
        )
        .trim_end()
        .to_string()
    };
    let k = match number.parse::<f64>() {
        Ok(k) if k.is_finite() && k > 0.0 => Ok(k),
        _ => Err(format!(
            "`{number}` before `sigma` is not a positive number of SDs; write the sigma as `(3σ)`, `(3 sigma)` or `(1-sigma)`"
        )),
    };
    (rest, Some(k))
}
