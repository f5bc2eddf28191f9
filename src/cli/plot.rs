//! SVG plots of a Monte Carlo point, written as plain text (no font or
//! graphics libraries): for the worst state, RMSE and 2x the mean filter
//! sigma over time with the failing epochs marked, and a few runs'
//! individual errors, in the manner of Martin, Groves & Newman's figures.

use std::fmt::Write as _;

use crate::cli::report::psd_values_text;
use crate::mc::montecarlo::PointResult;
use crate::mc::score::THRESHOLD;

/// Display unit and scale of a state's errors (SI value * scale).
fn display_unit(state: usize) -> (&'static str, f64) {
    let d = 180.0 / std::f64::consts::PI;
    match state {
        0..=2 => ("deg", d),
        3..=5 => ("m/s", 1.0),
        6..=8 => ("m", 1.0),
        9..=11 => ("mg", 1e3 / crate::sim::earth::G_0),
        _ => ("deg/h", d * 3600.0),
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

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Refuse a plot path before any simulation: an `.svg` file in a folder
/// that exists (the plot is SVG, whatever the name says).
pub fn check_plot_path(flag: &str, path: &std::path::Path) -> crate::error::Result<()> {
    use crate::error::Error;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_lowercase);
    if ext.as_deref() != Some("svg") {
        return Err(Error::flag(
            flag,
            format!(
                "`{}`: the plot is written as SVG; give a name ending in .svg",
                path.display()
            ),
        ));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return Err(Error::flag(
            flag,
            format!("`{}`: the folder `{}` does not exist", path.display(), parent.display()),
        ));
    }
    if path.is_dir() {
        return Err(Error::flag(
            flag,
            format!("`{}` is a folder; give a file name", path.display()),
        ));
    }
    Ok(())
}

/// The plot of `result`'s worst state as an SVG document.
pub fn point_svg(result: &PointResult) -> String {
    let state = result
        .states
        .iter()
        .position(|s| s.name == result.worst.name)
        .unwrap_or(0);
    let (unit, scale) = display_unit(state);
    let (w, h) = (900.0, 520.0);
    let (left, right, top, bottom) = (90.0, 30.0, 60.0, 60.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let t = &result.times;
    let t0 = t.first().copied().unwrap_or(0.0).min(0.0);
    let t1 = t.last().copied().unwrap_or(1.0).max(t0 + 1e-9);
    let rmse: Vec<f64> = result.rmse.iter().map(|r| r[state] * scale).collect();
    let two_sigma: Vec<f64> = result.sigma.iter().map(|s| THRESHOLD * s[state] * scale).collect();
    let runs: Vec<Vec<f64>> = result
        .sample_runs
        .iter()
        .map(|r| r.iter().map(|e| e[state] * scale).collect())
        .collect();
    let finite = |v: &f64| v.is_finite() && *v > 0.0;
    let peak = rmse
        .iter()
        .chain(&two_sigma)
        .copied()
        .filter(finite)
        .fold(0.0f64, f64::max)
        .max(1e-12);
    let mut sorted: Vec<f64> = two_sigma.iter().copied().filter(finite).collect();
    sorted.sort_by(f64::total_cmp);
    let median = sorted.get(sorted.len() / 2).copied().unwrap_or(peak);
    // A wide dynamic range (a transient, or a blown-up state) reads better
    // on a log scale of magnitudes; otherwise signed errors, linear.
    let log = peak / median.max(1e-300) > 30.0;
    let (ymin, ymax) = if log {
        let lo = rmse
            .iter()
            .chain(&two_sigma)
            .copied()
            .filter(finite)
            .fold(f64::INFINITY, f64::min)
            .max(peak * 1e-8);
        (10f64.powf(lo.log10().floor()), 10f64.powf(peak.log10().ceil()))
    } else {
        let m = runs
            .iter()
            .flatten()
            .map(|v| v.abs())
            .filter(finite)
            .fold(peak, f64::max)
            * 1.05;
        (-m, m)
    };
    let x = |tv: f64| left + (tv - t0) / (t1 - t0) * pw;
    let y = |v: f64| {
        if log {
            let v = v.abs().max(ymin).min(ymax);
            top + (ymax.log10() - v.log10()) / (ymax.log10() - ymin.log10()) * ph
        } else {
            top + (ymax - v.clamp(ymin, ymax)) / (ymax - ymin) * ph
        }
    };
    let path = |vals: &[f64]| {
        let mut d = String::new();
        let mut first = true;
        for (tv, v) in t.iter().zip(vals) {
            if v.is_finite() {
                let _ = write!(d, "{}{:.1},{:.1} ", if first { 'M' } else { 'L' }, x(*tv), y(*v));
                first = false;
            }
        }
        d
    };
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let verdict = if result.pass { "pass" } else { "FAIL" };
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="24" font-size="16" font-weight="bold">{} — worst state {}: score {} ({verdict}), {:.1} % of epochs above 2σ</text>"#,
        esc(&result.profile),
        result.worst.name,
        esc(&crate::cli::report::score_text(result.score, result.diverged_runs)),
        100.0 * result.worst.exceed_fraction
    );
    let _ = writeln!(
        s,
        r##"<text x="{left}" y="44" fill="#555">{} runs, seed {}, {} diverged; filter bias PSDs {}</text>"##,
        result.runs,
        result.seed,
        result.diverged_runs,
        esc(&psd_values_text(&result.psds))
    );
    // Axes and grid.
    let _ = writeln!(
        s,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    );
    let mut yticks = Vec::new();
    if log {
        let mut e = ymin.log10().round() as i32;
        while f64::from(e) <= ymax.log10() + 1e-9 {
            yticks.push(10f64.powi(e));
            e += 1;
        }
    } else {
        let ys = tick_step(ymax - ymin);
        let mut v = (ymin / ys).ceil() * ys;
        while v <= ymax {
            yticks.push((v / ys).round() * ys);
            v += ys;
        }
    }
    for v in yticks {
        let yy = y(v);
        let _ = writeln!(
            s,
            r##"<line x1="{left}" x2="{}" y1="{yy:.1}" y2="{yy:.1}" stroke="#ddd"/>"##,
            left + pw
        );
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            yy + 4.0,
            crate::fmt::fmt_g(v)
        );
    }
    let xs = tick_step(t1 - t0);
    let mut tv = (t0 / xs).ceil() * xs;
    while tv <= t1 + 1e-9 {
        let xx = x(tv);
        let _ = writeln!(
            s,
            r##"<line x1="{xx:.1}" x2="{xx:.1}" y1="{top}" y2="{}" stroke="#ddd"/>"##,
            top + ph
        );
        let _ = writeln!(
            s,
            r#"<text x="{xx:.1}" y="{}" text-anchor="middle">{}</text>"#,
            top + ph + 18.0,
            crate::fmt::fmt_g(tv)
        );
        tv += xs;
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">time (s)</text>"#,
        left + pw / 2.0,
        h - 14.0
    );
    let _ = writeln!(
        s,
        r#"<text transform="translate(22,{}) rotate(-90)" text-anchor="middle">{}{} error ({unit}){}</text>"#,
        top + ph / 2.0,
        if log { "|" } else { "" },
        result.worst.name,
        if log { "|, log scale" } else { "" }
    );
    // Individual runs (only when there are a few completed ones to show),
    // then the envelopes.
    let completed = result.runs - result.diverged_runs;
    let show_runs = runs.len() >= 2;
    for r in runs.iter().filter(|_| show_runs) {
        let _ = writeln!(
            s,
            r##"<path d="{}" fill="none" stroke="#9ab" stroke-width="0.8"/>"##,
            path(r)
        );
    }
    let neg: Vec<f64> = two_sigma.iter().map(|v| -v).collect();
    let envelopes = if log {
        vec![path(&two_sigma)]
    } else {
        vec![path(&two_sigma), path(&neg)]
    };
    for d in envelopes {
        let _ = writeln!(
            s,
            r##"<path d="{d}" fill="none" stroke="#000" stroke-width="1.5" stroke-dasharray="6,4"/>"##
        );
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="none" stroke="#1f5fbf" stroke-width="2"/>"##,
        path(&rmse)
    );
    for ((tv, r), ts) in t.iter().zip(&rmse).zip(&two_sigma) {
        if r.is_nan() || ts.is_nan() || r > ts {
            let _ = writeln!(
                s,
                r##"<circle cx="{:.1}" cy="{:.1}" r="2.5" fill="#d22"/>"##,
                x(*tv),
                y(*r)
            );
        }
    }
    // Legend, on a white box so curves behind it do not cross the text.
    let lx = left + pw - 300.0;
    let runs_label = if result.diverged_runs > 0 {
        format!(
            "{} of the {completed} completed runs ({} diverged)",
            runs.len(),
            result.diverged_runs
        )
    } else {
        format!("{} individual runs", runs.len())
    };
    let mut items = vec![
        ("#1f5fbf", "", "RMSE over runs"),
        (
            "#000",
            "6,4",
            if log {
                "2 × mean filter σ"
            } else {
                "± 2 × mean filter σ"
            },
        ),
    ];
    if show_runs {
        items.push(("#9ab", "", runs_label.as_str()));
    }
    let _ = writeln!(
        s,
        r##"<rect x="{}" y="{}" width="292" height="{}" fill="white" fill-opacity="0.9" stroke="#999"/>"##,
        lx - 8.0,
        top + 6.0,
        18.0 * (items.len() + 1) as f64 + 8.0
    );
    for (i, (c, dash, label)) in items.iter().enumerate() {
        let yy = top + 18.0 + 18.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{lx}" x2="{}" y1="{yy}" y2="{yy}" stroke="{c}" stroke-width="2" stroke-dasharray="{dash}"/><text x="{}" y="{}">{label}</text>"#,
            lx + 28.0,
            lx + 34.0,
            yy + 4.0
        );
    }
    let yy = top + 18.0 + 18.0 * items.len() as f64;
    let _ = writeln!(
        s,
        r##"<circle cx="{}" cy="{yy}" r="3" fill="#d22"/><text x="{}" y="{}">RMSE &gt; 2σ (failing epoch)</text>"##,
        lx + 14.0,
        lx + 34.0,
        yy + 4.0
    );
    s.push_str("</svg>\n");
    s
}
