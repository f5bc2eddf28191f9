//! What a remedy's search saw, as an SVG written as plain text: the score
//! on each profile at each rung of one figure's ladder actually measured
//! (log-log), with its 95 % interval, the pass line at 2, the sensor's
//! current value and the limit or target offered.

use super::svg::{Area, Svg, esc};
use crate::advisor::judge::{Asked, Rung};
use crate::mc::score::THRESHOLD;

/// A profile's colour (the same order as the profiles are reported).
pub const PROFILE_COLOURS: [&str; 6] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b", "#e377c2"];

/// One ladder to draw.
pub struct Ladder<'a> {
    /// The figure, in words ("gyro bias").
    pub figure: &'a str,
    /// Its display unit ("deg/s").
    pub unit: &'a str,
    /// The value per sensor the multipliers of `rungs` apply to (the
    /// sensor as it is for a limit, the plan's target for a plan step).
    pub through: f64,
    /// The sensor's value, per sensor.
    pub current: f64,
    /// The limit or target offered, per sensor (None: none offered);
    /// labelled as the reports print it, two digits rounded down.
    pub offered: Option<f64>,
    /// "limit", "margin" or "target".
    pub offered_as: &'a str,
    /// The profiles in report order (their colours).
    pub profiles: &'a [String],
    pub rungs: &'a [Rung],
}

/// A log axis over `[lo, hi]` (widened to whole decades where narrow).
struct LogAxis {
    lo: f64,
    hi: f64,
}

impl LogAxis {
    fn over(values: impl Iterator<Item = f64>) -> LogAxis {
        let (mut lo, mut hi) = values
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
        if !lo.is_finite() {
            (lo, hi) = (1.0, 10.0);
        }
        // A little room either side, at least a factor of 3 in all.
        let (a, b) = (lo.log10() - 0.08, hi.log10() + 0.08);
        let mid = 0.5 * (a + b);
        let half = (0.5 * (b - a)).max(0.25);
        LogAxis {
            lo: 10f64.powf(mid - half),
            hi: 10f64.powf(mid + half),
        }
    }

    fn frac(&self, v: f64) -> f64 {
        ((v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10())).clamp(0.0, 1.0)
    }

    /// Ticks at 1, 2 and 5 times the powers of ten within the axis (only
    /// the powers of ten where that gives more than 8).
    fn ticks(&self) -> Vec<f64> {
        let (a, b) = (self.lo.log10().floor() as i32, self.hi.log10().ceil() as i32);
        let within = |t: &f64| *t >= self.lo * 0.999 && *t <= self.hi * 1.001;
        let all: Vec<f64> = (a..=b)
            .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
            .filter(within)
            .collect();
        if all.len() > 8 {
            (a..=b).map(|e| 10f64.powi(e)).filter(within).collect()
        } else {
            all
        }
    }
}

/// The ladder as an SVG document.
pub fn ladder_svg(l: &Ladder) -> String {
    let (w, h) = (760.0, 440.0);
    let area = Area {
        left: 80.0,
        top: 50.0,
        width: 520.0,
        height: 320.0,
    };
    let values = l.rungs.iter().map(|r| r.k * l.through);
    let ax = LogAxis::over(values.chain([l.current]).chain(l.offered));
    let scores = l.rungs.iter().flat_map(|r| {
        let (a, b) = r.judgement.interval.unwrap_or((r.judgement.score, r.judgement.score));
        [r.judgement.score, a, b]
    });
    let ay = LogAxis::over(scores.chain([THRESHOLD]));
    let px = |v: f64| area.left + ax.frac(v) * area.width;
    let py = |v: f64| area.top + (1.0 - ay.frac(v)) * area.height;
    let mut s = Svg::new(w, h, &format!(r#"<rect width="{w}" height="{h}" fill="white"/>"#));
    s.line(format_args!(
        r#"<text x="{}" y="22" font-size="15">{}: score at each rung the search measured</text>"#,
        area.left,
        esc(l.figure)
    ));
    // Frame, ticks and grid.
    s.line(format_args!(
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#333"/>"##,
        area.left, area.top, area.width, area.height
    ));
    for t in ax.ticks() {
        let x = px(t);
        s.line(format_args!(
            r##"<line x1="{x:.1}" y1="{}" x2="{x:.1}" y2="{}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle" font-size="12">{}</text>"##,
            area.top,
            area.bottom(),
            area.bottom() + 16.0,
            crate::fmt::fmt_g(t)
        ));
    }
    for t in ay.ticks() {
        let y = py(t);
        s.line(format_args!(
            r##"<line x1="{}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end" font-size="12">{}</text>"##,
            area.left,
            area.right(),
            area.left - 6.0,
            y + 4.0,
            crate::fmt::fmt_g(t)
        ));
    }
    s.line(format_args!(
        r#"<text x="{}" y="{}" text-anchor="middle">{} per sensor ({}), log scale</text>"#,
        area.left + area.width / 2.0,
        area.bottom() + 38.0,
        esc(l.figure),
        esc(l.unit)
    ));
    s.line(format_args!(
        r#"<text transform="translate(24,{}) rotate(-90)" text-anchor="middle">score (worst state RMSE / sigma), log scale</text>"#,
        area.top + area.height / 2.0
    ));
    // The pass line.
    let y2 = py(THRESHOLD);
    s.line(format_args!(
        r##"<line x1="{}" y1="{y2:.1}" x2="{}" y2="{y2:.1}" stroke="#000" stroke-dasharray="6 4"/><text x="{}" y="{:.1}" font-size="12">pass ≤ 2</text>"##,
        area.left,
        area.right(),
        area.left + 4.0,
        y2 - 4.0
    ));
    // The current value and the value offered.
    // Labelled inside the plot: right of the line in the left half,
    // left of it in the right half.
    let mark = |s: &mut Svg, v: f64, colour: &str, dash: &str, label: &str, row: f64| {
        let x = px(v);
        let (tx, anchor) = if x < area.left + area.width / 2.0 {
            (x + 4.0, "start")
        } else {
            (x - 4.0, "end")
        };
        s.line(format_args!(
            r#"<line x1="{x:.1}" y1="{}" x2="{x:.1}" y2="{}" stroke="{colour}" stroke-width="2" stroke-dasharray="{dash}"/><text x="{tx:.1}" y="{}" font-size="12" fill="{colour}" text-anchor="{anchor}">{}</text>"#,
            area.top,
            area.bottom(),
            area.top + row,
            esc(label)
        ));
    };
    mark(
        &mut s,
        l.current,
        "#555",
        "2 3",
        &format!("now {}", crate::fmt::fmt_g(crate::fmt::sig3(l.current))),
        14.0,
    );
    if let Some(v) = l.offered {
        mark(
            &mut s,
            v,
            "#1a7f37",
            "none",
            &format!("{} {}", l.offered_as, crate::fmt::fmt_g(crate::fmt::sig2_down(v))),
            30.0,
        );
    }
    // Each profile's rungs: the interval, the score (filled: a verdict;
    // open: a search step's answer), joined in order of the figure.
    for (i, p) in l.profiles.iter().enumerate() {
        let colour = PROFILE_COLOURS[i % PROFILE_COLOURS.len()];
        let mine: Vec<&Rung> = l.rungs.iter().filter(|r| &r.profile == p).collect();
        let finite: Vec<(f64, f64)> = mine
            .iter()
            .filter(|r| r.judgement.score.is_finite() && r.judgement.diverged_runs == 0)
            .map(|r| (px(r.k * l.through), py(r.judgement.score)))
            .collect();
        if finite.len() > 1 {
            let d: Vec<String> = finite.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
            s.line(format_args!(
                r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-opacity="0.5"/>"#,
                d.join(" ")
            ));
        }
        for r in mine {
            let x = px(r.k * l.through);
            let j = &r.judgement;
            if j.diverged_runs > 0 || !j.score.is_finite() {
                s.line(format_args!(
                    r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle" fill="{colour}" font-size="14">×</text>"#,
                    area.top + 12.0
                ));
                continue;
            }
            if let Some((a, b)) = j.interval {
                s.line(format_args!(
                    r#"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="{colour}"/>"#,
                    py(a),
                    py(b)
                ));
            }
            let fill = if r.asked == Asked::Search { "white" } else { colour };
            s.line(format_args!(
                r#"<circle cx="{x:.1}" cy="{:.1}" r="4" fill="{fill}" stroke="{colour}" stroke-width="1.5"/>"#,
                py(j.score)
            ));
        }
    }
    legend(&mut s, l, area.right() + 16.0, area.top);
    s.finish()
}

/// The key: a colour per profile, what the marks mean.
fn legend(s: &mut Svg, l: &Ladder, x: f64, top: f64) {
    let mut y = top + 8.0;
    for (i, p) in l.profiles.iter().enumerate() {
        let colour = PROFILE_COLOURS[i % PROFILE_COLOURS.len()];
        let n = l.rungs.iter().filter(|r| &r.profile == p).count();
        s.line(format_args!(
            r#"<circle cx="{}" cy="{y}" r="4" fill="{colour}"/><text x="{}" y="{}" font-size="12">{} ({n} rungs)</text>"#,
            x + 4.0,
            x + 14.0,
            y + 4.0,
            esc(p)
        ));
        y += 20.0;
    }
    for line in [
        "filled: a verdict",
        "open: a search step's",
        "  answer",
        "bar: 95 % interval",
        "×: a run diverged",
    ] {
        y += 16.0;
        s.line(format_args!(
            r##"<text x="{x}" y="{y}" font-size="12" fill="#333" xml:space="preserve">{}</text>"##,
            esc(line)
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::advisor::Judgement;

    fn rung(profile: &str, k: f64, score: f64, asked: Asked) -> Rung {
        Rung {
            profile: profile.into(),
            k,
            asked,
            judgement: Judgement {
                pass: score <= 2.0,
                score,
                interval: Some((score * 0.9, score * 1.1)),
                runs: 100,
                ..Default::default()
            },
        }
    }

    #[test]
    fn each_rung_is_one_mark_at_its_value_and_score_on_log_axes() {
        let profiles = vec!["car".to_string(), "quadcopter".to_string()];
        let rungs = vec![
            rung("car", 1.0, 4.0, Asked::Verdict),
            rung("car", 0.1, 0.4, Asked::Search),
            rung("quadcopter", 1.0, 8.0, Asked::Verdict),
        ];
        let svg = ladder_svg(&Ladder {
            figure: "gyro bias",
            unit: "deg/s",
            through: 0.5,
            current: 0.5,
            offered: Some(0.2),
            offered_as: "limit",
            profiles: &profiles,
            rungs: &rungs,
        });
        assert_eq!(
            svg.matches("<circle cx=").count() - profiles.len(),
            3,
            "one mark a rung"
        );
        assert_eq!(
            svg.matches(r##"fill="white" stroke="#1f77b4""##).count(),
            1,
            "the search step open"
        );
        assert!(svg.contains("limit 0.2") && svg.contains("now 0.5"));
        // Log axes: a score 10x another sits a fixed distance above it,
        // whatever the values (car at 0.05 deg/s scores 0.4, at 0.5 4).
        let ys: Vec<f64> = svg
            .lines()
            .filter(|l| l.starts_with("<circle") && l.contains("r=\"4\" fill") && l.contains("1f77b4\" stroke-width"))
            .filter_map(|l| l.split("cy=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect();
        assert_eq!(ys.len(), 2);
        let xs: Vec<f64> = svg
            .lines()
            .filter(|l| l.starts_with("<circle") && l.contains("1f77b4\" stroke-width"))
            .filter_map(|l| l.split("cx=\"").nth(1)?.split('"').next()?.parse().ok())
            .collect();
        let decade_y = (ys[0] - ys[1]).abs();
        let decade_x = (xs[0] - xs[1]).abs();
        // 520 px wide and 320 px high over their axes' decades.
        let ax = LogAxis::over([0.05, 0.5, 0.5, 0.2].into_iter());
        let ay = LogAxis::over([0.4, 0.36, 0.44, 4.0, 3.6, 4.4, 8.0, 7.2, 8.8, 2.0].into_iter());
        let per_decade = |a: &LogAxis, px: f64| px / (a.hi.log10() - a.lo.log10());
        assert!((decade_x - per_decade(&ax, 520.0)).abs() < 0.2, "{decade_x}");
        assert!((decade_y - per_decade(&ay, 320.0)).abs() < 0.2, "{decade_y}");
    }
}
