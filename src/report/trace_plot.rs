//! SVG plots of a Monte Carlo point, written as plain text (no font or
//! graphics libraries): for the worst state, RMSE and 2x the mean filter
//! sigma over time with the failing epochs marked, and a few runs'
//! individual errors, in the manner of Martin, Groves & Newman's figures.

use std::fmt::Write as _;

use super::svg::{Area, Svg, esc};

use crate::mc::montecarlo::PointResult;
use crate::mc::score::THRESHOLD;
use crate::report::psd_values_text;

/// Display unit and scale of a state's errors (SI value * scale).
fn display_unit(state: usize) -> (&'static str, f64) {
    use crate::units::display;
    match state {
        0..=2 => ("deg", 1.0 / display::DEG),
        3..=5 => ("m/s", 1.0),
        6..=8 => ("m", 1.0),
        9..=11 => ("mg", 1.0 / display::MG),
        _ => ("deg/h", 1.0 / display::DEG_PER_H),
    }
}

/// A "nice" tick step for a span.
fn tick_step(span: f64) -> f64 {
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    mag * if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    }
}

/// The plot of `result`'s worst state as an SVG document.
pub fn point_svg(result: &PointResult) -> String {
    let (w, h) = (900.0, 520.0);
    let (left, right, top, bottom) = (90.0, 30.0, 60.0, 60.0);
    let area = Area {
        left,
        top,
        width: w - left - right,
        height: h - top - bottom,
    };
    let c = Curves::of(result);
    let scale = Scale::of(&c, area);
    let mut s = Svg::new(w, h, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let verdict = if result.pass { "pass" } else { "FAIL" };
    // The title in two lines (a diverged score's words are long), the
    // run's particulars in a third.
    s.line(format_args!(
        r#"<text x="{left}" y="22" font-size="16" font-weight="bold">{} — worst state {}: score {} ({verdict})</text>"#,
        esc(&result.profile),
        result.worst.name,
        esc(&crate::report::score_text(result.score, result.diverged_runs)),
    ));
    s.line(format_args!(
        r##"<text x="{left}" y="38" fill="#555">{:.1} % of epochs above 2σ; {} runs, seed {}, {} diverged</text>"##,
        100.0 * result.worst.exceed_fraction,
        result.runs,
        result.seed,
        result.diverged_runs,
    ));
    s.line(format_args!(
        r##"<text x="{left}" y="53" fill="#555" font-size="12">filter bias PSDs {}</text>"##,
        esc(&psd_values_text(&result.psds))
    ));
    grid(&mut s, &scale, h);
    s.line(format_args!(
        r#"<text transform="translate(22,{}) rotate(-90)" text-anchor="middle">{}{} error ({}){}</text>"#,
        top + area.height / 2.0,
        if scale.log { "|" } else { "" },
        result.worst.name,
        c.unit,
        if scale.log { "|, log scale" } else { "" }
    ));
    curves(&mut s, &c, &scale);
    legend(&mut s, result, &c, &scale);
    s.finish()
}

/// The worst state's curves in display units: RMSE over runs, 2x the
/// mean filter sigma, and the sample runs' errors, over `t`.
struct Curves<'a> {
    t: &'a [f64],
    unit: &'static str,
    rmse: Vec<f64>,
    two_sigma: Vec<f64>,
    runs: Vec<Vec<f64>>,
}

impl<'a> Curves<'a> {
    fn of(result: &'a PointResult) -> Self {
        let state = result
            .states
            .iter()
            .position(|s| s.name == result.worst.name)
            .unwrap_or(0);
        let (unit, scale) = display_unit(state);
        Curves {
            t: &result.times,
            unit,
            rmse: result.rmse.iter().map(|r| r[state] * scale).collect(),
            two_sigma: result.sigma.iter().map(|s| THRESHOLD * s[state] * scale).collect(),
            runs: result
                .sample_runs
                .iter()
                .map(|r| r.iter().map(|e| e[state] * scale).collect())
                .collect(),
        }
    }
}

fn positive(v: &f64) -> bool {
    v.is_finite() && *v > 0.0
}

/// The plot's axes: time across; up, signed errors on a linear scale or,
/// over a wide dynamic range, magnitudes on a log scale.
struct Scale {
    area: Area,
    t0: f64,
    t1: f64,
    log: bool,
    ymin: f64,
    ymax: f64,
}

impl Scale {
    fn of(c: &Curves, area: Area) -> Scale {
        let t0 = c.t.first().copied().unwrap_or(0.0).min(0.0);
        let t1 = c.t.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
        let peak = c
            .rmse
            .iter()
            .chain(&c.two_sigma)
            .copied()
            .filter(positive)
            .fold(0.0f64, f64::max)
            .max(1e-12);
        let mut sorted: Vec<f64> = c.two_sigma.iter().copied().filter(positive).collect();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied().unwrap_or(peak);
        // A wide dynamic range (a transient, or a blown-up state) reads
        // better on a log scale of magnitudes; otherwise signed errors,
        // linear.
        let log = peak / median.max(1e-300) > 30.0;
        let (ymin, ymax) = if log {
            let lo = c
                .rmse
                .iter()
                .chain(&c.two_sigma)
                .copied()
                .filter(positive)
                .fold(f64::INFINITY, f64::min)
                .max(peak * 1e-8);
            (10f64.powf(lo.log10().floor()), 10f64.powf(peak.log10().ceil()))
        } else {
            let m = c
                .runs
                .iter()
                .flatten()
                .map(|v| v.abs())
                .filter(positive)
                .fold(peak, f64::max)
                * 1.05;
            (-m, m)
        };
        Scale {
            area,
            t0,
            t1,
            log,
            ymin,
            ymax,
        }
    }

    fn x(&self, tv: f64) -> f64 {
        self.area.left + (tv - self.t0) / (self.t1 - self.t0) * self.area.width
    }

    fn y(&self, v: f64) -> f64 {
        let (top, ph, ymin, ymax) = (self.area.top, self.area.height, self.ymin, self.ymax);
        if self.log {
            let v = v.abs().max(ymin).min(ymax);
            top + (ymax.log10() - v.log10()) / (ymax.log10() - ymin.log10()) * ph
        } else {
            top + (ymax - v.clamp(ymin, ymax)) / (ymax - ymin) * ph
        }
    }

    /// The path through the finite values of `vals` at times `t`.
    fn path(&self, t: &[f64], vals: &[f64]) -> String {
        let mut d = String::new();
        let mut first = true;
        for (tv, v) in t.iter().zip(vals) {
            if v.is_finite() {
                let _ = write!(
                    d,
                    "{}{:.1},{:.1} ",
                    if first { 'M' } else { 'L' },
                    self.x(*tv),
                    self.y(*v)
                );
                first = false;
            }
        }
        d
    }

    /// The value axis's ticks: decades on a log scale, a nice step on a
    /// linear one.
    fn y_ticks(&self) -> Vec<f64> {
        let (ymin, ymax) = (self.ymin, self.ymax);
        let mut ticks = Vec::new();
        if self.log {
            let mut e = ymin.log10().round() as i32;
            while f64::from(e) <= ymax.log10() + 1e-9 {
                ticks.push(10f64.powi(e));
                e += 1;
            }
        } else {
            let ys = tick_step(ymax - ymin);
            let mut v = (ymin / ys).ceil() * ys;
            while v <= ymax {
                ticks.push((v / ys).round() * ys);
                v += ys;
            }
        }
        ticks
    }
}

/// The frame, the grid lines with their labels and the time axis's title
/// (`h` the document's height).
fn grid(s: &mut Svg, scale: &Scale, h: f64) {
    let Area {
        left,
        top,
        width: pw,
        height: ph,
    } = scale.area;
    s.line(format_args!(
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    ));
    for v in scale.y_ticks() {
        let yy = scale.y(v);
        s.line(format_args!(
            r##"<line x1="{left}" x2="{}" y1="{yy:.1}" y2="{yy:.1}" stroke="#ddd"/>"##,
            left + pw
        ));
        s.line(format_args!(
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            yy + 4.0,
            crate::fmt::fmt_g(v)
        ));
    }
    let xs = tick_step(scale.t1 - scale.t0);
    let mut tv = (scale.t0 / xs).ceil() * xs;
    while tv <= scale.t1 + 1e-9 {
        let xx = scale.x(tv);
        s.line(format_args!(
            r##"<line x1="{xx:.1}" x2="{xx:.1}" y1="{top}" y2="{}" stroke="#ddd"/>"##,
            top + ph
        ));
        s.line(format_args!(
            r#"<text x="{xx:.1}" y="{}" text-anchor="middle">{}</text>"#,
            top + ph + 18.0,
            crate::fmt::fmt_g(tv)
        ));
        tv += xs;
    }
    s.line(format_args!(
        r#"<text x="{}" y="{}" text-anchor="middle">time (s)</text>"#,
        left + pw / 2.0,
        h - 14.0
    ));
}

/// The individual runs (only when there are a few to show), the 2-sigma
/// envelopes, the RMSE and its failing epochs.
fn curves(s: &mut Svg, c: &Curves, scale: &Scale) {
    let show_runs = c.runs.len() >= 2;
    for r in c.runs.iter().filter(|_| show_runs) {
        s.line(format_args!(
            r##"<path d="{}" fill="none" stroke="#9ab" stroke-width="0.8"/>"##,
            scale.path(c.t, r)
        ));
    }
    let neg: Vec<f64> = c.two_sigma.iter().map(|v| -v).collect();
    let envelopes = if scale.log {
        vec![scale.path(c.t, &c.two_sigma)]
    } else {
        vec![scale.path(c.t, &c.two_sigma), scale.path(c.t, &neg)]
    };
    for d in envelopes {
        s.line(format_args!(
            r##"<path d="{d}" fill="none" stroke="#000" stroke-width="1.5" stroke-dasharray="6,4"/>"##
        ));
    }
    s.line(format_args!(
        r##"<path d="{}" fill="none" stroke="#1f5fbf" stroke-width="2"/>"##,
        scale.path(c.t, &c.rmse)
    ));
    for ((tv, r), ts) in c.t.iter().zip(&c.rmse).zip(&c.two_sigma) {
        if r.is_nan() || ts.is_nan() || r > ts {
            s.line(format_args!(
                r##"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="#d22"/>"##,
                scale.x(*tv),
                scale.y(*r)
            ));
        }
    }
}

/// The legend, on a white box so curves behind it do not cross the text.
fn legend(s: &mut Svg, result: &PointResult, c: &Curves, scale: &Scale) {
    let top = scale.area.top;
    let lx = scale.area.right() - 300.0;
    let completed = result.runs - result.diverged_runs;
    let runs_label = if result.diverged_runs > 0 {
        format!(
            "{} of the {completed} completed runs ({} diverged)",
            c.runs.len(),
            result.diverged_runs
        )
    } else {
        format!("{} individual runs", c.runs.len())
    };
    let mut items = vec![
        ("#1f5fbf", "", "RMSE over runs"),
        (
            "#000",
            "6,4",
            if scale.log {
                "2 × mean filter σ"
            } else {
                "± 2 × mean filter σ"
            },
        ),
    ];
    if c.runs.len() >= 2 {
        items.push(("#9ab", "", runs_label.as_str()));
    }
    s.line(format_args!(
        r##"<rect x="{}" y="{}" width="292" height="{}" fill="white" fill-opacity="0.9" stroke="#999"/>"##,
        lx - 8.0,
        top + 6.0,
        18.0 * (items.len() + 1) as f64 + 8.0
    ));
    for (i, (colour, dash, label)) in items.iter().enumerate() {
        let yy = top + 18.0 + 18.0 * i as f64;
        s.line(format_args!(
            r#"<line x1="{lx}" x2="{}" y1="{yy}" y2="{yy}" stroke="{colour}" stroke-width="2" stroke-dasharray="{dash}"/><text x="{}" y="{}">{label}</text>"#,
            lx + 28.0,
            lx + 34.0,
            yy + 4.0
        ));
    }
    let yy = top + 18.0 + 18.0 * items.len() as f64;
    s.line(format_args!(
        r##"<circle cx="{}" cy="{yy}" r="3" fill="#d22"/><text x="{}" y="{}">RMSE &gt; 2σ (failing epoch)</text>"##,
        lx + 14.0,
        lx + 34.0,
        yy + 4.0
    ));
}
