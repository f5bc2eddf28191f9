//! The pass/fail region of a table over two of its six parameters, the
//! others fixed, as an SVG written as plain text: the study's figure 16
//! is this plot for accel bias against gyro bias at tactical higher-order
//! errors and the least noises. The region is the table's own lookup on a
//! fine raster; the refined edge along gyro bias is drawn as a line;
//! sensors are markers (circle a single sensor, square an array of 4,
//! diamond 64, triangle any other size), one colour per sensor, each in a
//! ring coloured by the table's verdict at all of the sensor's own
//! figures (its own slice): the background is one slice, and a sensor's
//! noise or higher-order level off that slice can turn its verdict.

use super::svg::{Area, Svg, esc};
use crate::boundary::grid::AXIS_NAMES;
use crate::boundary::lookup::{Confidence, Reason, Table, level_at_least, lookup};
use crate::mc::point::{ErrorSds, Level};
use crate::units::display;

/// Parameter names a plot takes (the grid's axes), with display units.
pub const PARAMS: [(&str, &str); 6] = [
    ("accel_ho", "accel higher-order level"),
    ("gyro_ho", "gyro higher-order level"),
    ("accel_noise", "accel noise (ug/rtHz)"),
    ("gyro_noise", "gyro noise (deg/rth)"),
    ("accel_bias", "accel bias SD (mg)"),
    ("gyro_bias", "gyro bias SD (deg/h)"),
];

/// The axis of a parameter name (`accel_bias` or the grid's full
/// `accel_bias_mg`).
pub fn param_axis(name: &str) -> Option<usize> {
    PARAMS
        .iter()
        .position(|(p, _)| *p == name)
        .or_else(|| AXIS_NAMES.iter().position(|a| *a == name))
}

/// The defaults of the parameters a plot does not draw: the study's
/// tactical point (1 mg, 10 deg/h, 100 ug/rtHz, 0.01 deg/rth, tactical
/// levels), in display units (levels by index).
pub const DEFAULT_FIXED: [f64; 6] = [0.0, 0.0, 100.0, 0.01, 1.0, 10.0];

/// A sensor marker: a label, the sensor's colour slot, its array size,
/// and its SDs (per the array).
#[derive(Clone, Debug)]
pub struct Marker {
    pub label: String,
    pub colour: usize,
    pub array: u32,
    pub sds: ErrorSds,
}

/// The SDs at display coordinates `v` (levels by index).
pub fn sds_at(v: &[f64; 6]) -> ErrorSds {
    let level = |x: f64| Level::ALL[(x.round().max(0.0) as usize).min(Level::ALL.len() - 1)];
    ErrorSds::from_levels(
        v[4] * display::MG,
        v[5] * display::DEG_PER_H,
        v[2] * display::UG,
        v[3] * display::DEG_PER_RT_H,
        level(v[0]),
        level(v[1]),
    )
}

/// A sensor's display coordinates (per-axis figures by their largest axis,
/// higher-order figures by the least level covering them, one past the
/// top if none does).
pub fn coords_of(s: &ErrorSds) -> [f64; 6] {
    let top = Level::ALL.len();
    [
        level_at_least(s, false).unwrap_or(top) as f64,
        level_at_least(s, true).unwrap_or(top) as f64,
        s.accel_noise / display::UG,
        s.gyro_noise / display::DEG_PER_RT_H,
        s.accel_bias.max() / display::MG,
        s.gyro_bias.max() / display::DEG_PER_H,
    ]
}

const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

/// One plotted axis, from `lo` to `hi` (log for the
/// continuous axes, linear level index for the levels).
struct PlotAxis {
    lo: f64,
    hi: f64,
    log: bool,
}

impl PlotAxis {
    fn new(table: &Table, axis: usize) -> PlotAxis {
        let v = &table.spec.grid.axes[axis].values;
        let log = axis >= 2;
        let (lo, hi) = (v[0], v[v.len() - 1]);
        if log {
            PlotAxis { lo, hi, log }
        } else {
            PlotAxis {
                lo: lo - 0.5,
                hi: hi + 0.5,
                log,
            }
        }
    }

    /// Fraction 0..1 of the way along the axis.
    fn frac(&self, x: f64) -> f64 {
        if self.log {
            (x.max(1e-300).ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (x - self.lo) / (self.hi - self.lo)
        }
    }

    fn at(&self, f: f64) -> f64 {
        if self.log {
            (self.lo.ln() + f * (self.hi.ln() - self.lo.ln())).exp()
        } else {
            self.lo + f * (self.hi - self.lo)
        }
    }

    /// Tick positions and labels.
    fn ticks(&self) -> Vec<(f64, String)> {
        if !self.log {
            return (0..Level::ALL.len())
                .filter(|&k| (k as f64) > self.lo && (k as f64) < self.hi)
                .map(|k| (k as f64, Level::ALL[k].name().to_string()))
                .collect();
        }
        let (a, b) = (self.lo.log10().floor() as i32, self.hi.log10().ceil() as i32);
        (a..=b)
            .map(|e| 10f64.powi(e))
            .filter(|&t| t >= self.lo * 0.999 && t <= self.hi * 1.001)
            .map(|t| (t, crate::fmt::fmt_g(t)))
            .collect()
    }
}

/// The plot. `fixed` gives every parameter's value (display units, levels
/// by index); those of `x` and `y` are ignored. `title` heads it.
pub fn slice_svg(table: &Table, x: usize, y: usize, fixed: &[f64; 6], markers: &[Marker], title: &str) -> String {
    let (w, h) = (980.0, 640.0);
    let area = Area {
        left: 90.0,
        top: 70.0,
        width: 600.0,
        height: 480.0,
    };
    let plot = Slice {
        table,
        x,
        y,
        fixed,
        ax: PlotAxis::new(table, x),
        ay: PlotAxis::new(table, y),
        area,
    };
    let mut s = Svg::new(w, h, &format!(r#"<rect width="{w}" height="{h}" fill="white"/>"#));
    s.line(format_args!(
        r#"<text x="{}" y="24" font-size="16">{}</text>"#,
        area.left,
        esc(title)
    ));
    s.line(format_args!(
        r##"<text x="{}" y="42" font-size="12" fill="#444">slice: {}</text>"##,
        area.left,
        esc(&plot.others_text())
    ));
    s.line(format_args!(
        r##"<text x="{}" y="58" font-size="12" fill="#444">(sensors placed by their plotted figures; ring: the verdict at all their own figures)</text>"##,
        area.left
    ));
    plot.region(&mut s);
    plot.refined_edge(&mut s);
    plot.frame(&mut s);
    plot.sensors(&mut s, markers);
    plot.legend(&mut s, markers);
    s.finish()
}

/// One slice being drawn: the table, the plotted parameters, the others'
/// values, the axes and where the plot sits.
struct Slice<'a> {
    table: &'a Table,
    x: usize,
    y: usize,
    fixed: &'a [f64; 6],
    ax: PlotAxis,
    ay: PlotAxis,
    area: Area,
}

impl Slice<'_> {
    fn px(&self, v: f64) -> f64 {
        self.area.left + self.ax.frac(v).clamp(0.0, 1.0) * self.area.width
    }

    fn py(&self, v: f64) -> f64 {
        self.area.top + (1.0 - self.ay.frac(v).clamp(0.0, 1.0)) * self.area.height
    }

    /// The parameters not plotted, with their values.
    fn others_text(&self) -> String {
        let others: Vec<String> = (0..6)
            .filter(|&k| k != self.x && k != self.y)
            .map(|k| {
                let v = self.fixed[k];
                let text = if k < 2 {
                    Level::ALL[(v as usize).min(5)].name().to_string()
                } else {
                    let unit = ["", "", "ug/rtHz", "deg/rth", "mg", "deg/h"][k];
                    // Three significant digits: a sensor's own slice is not
                    // on the grid's round values.
                    let v3: f64 = format!("{v:.2e}").parse().unwrap_or(v);
                    format!("{} {unit}", crate::fmt::fmt_g(v3))
                };
                format!("{} {}", PARAMS[k].0, text)
            })
            .collect();
        others.join(", ")
    }

    /// The region's fill at raster cell (i, j) of (nx, ny): the lookup's
    /// verdict and confidence there.
    fn fill_at(&self, i: usize, j: usize, nx: usize, ny: usize) -> &'static str {
        let (x, y) = (self.x, self.y);
        let mut v = *self.fixed;
        v[x] = self.ax.at((i as f64 + 0.5) / nx as f64);
        v[y] = self.ay.at(1.0 - (j as f64 + 0.5) / ny as f64);
        if x < 2 {
            v[x] = v[x].round();
        }
        if y < 2 {
            v[y] = v[y].round();
        }
        let a = lookup(self.table, &sds_at(&v));
        match (&a.confidence, a.pass) {
            (Confidence::Confident, true) => "#cfe8cf",
            (Confidence::Confident, false) => "#f4cccc",
            (Confidence::Marginal(Reason::NotComputed { .. }), _) => "#dddddd",
            (Confidence::Marginal(_), _) => "#f3ecc2",
        }
    }

    /// The region: the lookup on a raster, runs of one colour along a row
    /// one rectangle.
    fn region(&self, s: &mut Svg) {
        let (nx, ny) = (120, 96);
        let (cw, ch) = (self.area.width / nx as f64, self.area.height / ny as f64);
        for j in 0..ny {
            let mut run: Option<(usize, &str)> = None;
            for i in 0..=nx {
                let fill = (i < nx).then(|| self.fill_at(i, j, nx, ny));
                match (run, fill) {
                    (Some((_, f)), Some(g)) if f == g => {}
                    _ => {
                        if let Some((start, f)) = run {
                            s.line(format_args!(
                                r#"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="{f}"/>"#,
                                self.area.left + start as f64 * cw,
                                self.area.top + j as f64 * ch,
                                (i - start) as f64 * cw + 0.3,
                                ch + 0.3
                            ));
                        }
                        run = fill.map(|g| (i, g));
                    }
                }
            }
        }
    }

    /// The refined edge along gyro bias, where gyro bias is an axis and
    /// the other parameters sit on grid values: the plot coordinates of
    /// each of the other axis's grid values' edge.
    fn edge_points(&self) -> Vec<(f64, f64)> {
        let (x, y) = (self.x, self.y);
        if !((x == 5 || y == 5) && x != y) {
            return Vec::new();
        }
        let other = if x == 5 { y } else { x };
        let grid = &self.table.spec.grid;
        let on_grid: Option<Vec<usize>> = (0..5)
            .filter(|&k| k != other)
            .map(|k| {
                grid.axes[k]
                    .values
                    .iter()
                    .position(|&g| (g - self.fixed[k]).abs() <= 1e-9 * g.abs().max(1.0))
            })
            .collect();
        let Some(idx) = on_grid else {
            return Vec::new();
        };
        let mut points = Vec::new();
        for (io, &ov) in grid.axes[other].values.iter().enumerate() {
            let mut c = [0usize; 6];
            let mut rest = idx.iter();
            for (k, ck) in c.iter_mut().enumerate().take(5) {
                *ck = if k == other { io } else { *rest.next().unwrap_or(&0) };
            }
            // The largest passing gyro bias's edge: the top bracket whose
            // lower point passes.
            let n = grid.axes[5].values.len();
            let edge = (0..n - 1).rev().find_map(|ig| {
                c[5] = ig;
                let lower = grid.index(&c);
                let e = self.table.edge(lower)?;
                self.table.row(lower)?.pass().then_some(e)
            });
            if let Some((last, first)) = edge {
                let g = (last * first).sqrt();
                points.push(if x == 5 {
                    (self.px(g), self.py(ov))
                } else {
                    (self.px(ov), self.py(g))
                });
            }
        }
        points
    }

    /// The refined edge as a line through its points.
    fn refined_edge(&self, s: &mut Svg) {
        let points = self.edge_points();
        if points.is_empty() {
            return;
        }
        let d: Vec<String> = points
            .iter()
            .enumerate()
            .map(|(k, (a, b))| format!("{}{a:.1},{b:.1}", if k == 0 { "M" } else { "L" }))
            .collect();
        s.line(format_args!(
            r#"<path d="{}" fill="none" stroke="black" stroke-width="2"/>"#,
            d.join(" ")
        ));
        for (a, b) in &points {
            s.line(format_args!(
                r#"<circle cx="{a:.1}" cy="{b:.1}" r="2.5" fill="black"/>"#
            ));
        }
    }

    /// Frame, ticks and axis titles.
    fn frame(&self, s: &mut Svg) {
        let Area {
            left,
            top,
            width: pw,
            height: ph,
        } = self.area;
        s.line(format_args!(
            r#"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
        ));
        for (t, label) in self.ax.ticks() {
            let xx = self.px(t);
            s.line(format_args!(
                r#"<line x1="{xx:.1}" y1="{}" x2="{xx:.1}" y2="{}" stroke="black"/><text x="{xx:.1}" y="{}" text-anchor="middle">{}</text>"#,
                top + ph,
                top + ph + 6.0,
                top + ph + 22.0,
                esc(&label)
            ));
        }
        for (t, label) in self.ay.ticks() {
            let yy = self.py(t);
            s.line(format_args!(
                r#"<line x1="{}" y1="{yy:.1}" x2="{left}" y2="{yy:.1}" stroke="black"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                left - 6.0,
                left - 9.0,
                yy + 4.0,
                esc(&label)
            ));
        }
        s.line(format_args!(
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            left + pw / 2.0,
            top + ph + 46.0,
            PARAMS[self.x].1
        ));
        s.line(format_args!(
            r#"<text transform="translate(22 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
            top + ph / 2.0,
            PARAMS[self.y].1
        ));
    }

    /// Each sensor's marker, hollow outside the plot, in a ring coloured
    /// by the table's verdict at its own figures.
    fn sensors(&self, s: &mut Svg, markers: &[Marker]) {
        for m in markers {
            let c = coords_of(&m.sds);
            let (mx, my) = (self.px(c[self.x]), self.py(c[self.y]));
            let inside =
                (0.0..=1.0).contains(&self.ax.frac(c[self.x])) && (0.0..=1.0).contains(&self.ay.frac(c[self.y]));
            let colour = PALETTE[m.colour % PALETTE.len()];
            let fill = if inside { colour } else { "white" };
            s.line(marker_shape(m.array, mx, my, colour, fill));
            let own = lookup(self.table, &m.sds);
            s.line(format_args!(
                r#"<circle cx="{mx:.1}" cy="{my:.1}" r="11" fill="none" stroke="{}" stroke-width="2.5"><title>{}: {} at its own figures</title></circle>"#,
                ring_colour(&own.confidence, own.pass),
                esc(&m.label),
                match (&own.confidence, own.pass) {
                    (Confidence::Confident, true) => "pass",
                    (Confidence::Confident, false) => "fail",
                    _ => "table unsure",
                }
            ));
        }
    }

    /// The legend beside the plot: the region's fills, the edge, each
    /// sensor's colour, the array sizes' shapes and the rings.
    fn legend(&self, s: &mut Svg, markers: &[Marker]) {
        let mut legend = Legend {
            x: self.area.right() + 24.0,
            y: self.area.top + 8.0,
        };
        let lx = legend.x;
        for (fill, text) in [
            ("#cfe8cf", "pass"),
            ("#f4cccc", "fail"),
            ("#f3ecc2", "table unsure (near 2 or straddling)"),
            ("#dddddd", "not computed yet"),
        ] {
            let sw = format!(
                r##"<rect x="{lx:.1}" y="{:.1}" width="14" height="14" fill="{fill}" stroke="#888"/>"##,
                legend.y - 7.0
            );
            legend.item(s, &sw, text);
        }
        if self.x == 5 || self.y == 5 {
            let ly = legend.y;
            let sw = format!(
                r#"<line x1="{lx:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="black" stroke-width="2"/>"#,
                lx + 14.0
            );
            legend.item(s, &sw, "refined edge (10 % ladder)");
        }
        legend.y += 8.0;
        let mut seen = Vec::new();
        for m in markers {
            if !seen.contains(&m.colour) {
                seen.push(m.colour);
                let colour = PALETTE[m.colour % PALETTE.len()];
                let name = m.label.split(" x").next().unwrap_or(&m.label).to_string();
                legend.item(s, &marker_shape(1, lx + 7.0, legend.y, colour, colour), &name);
            }
        }
        let mut sizes: Vec<u32> = markers.iter().map(|m| m.array).collect();
        sizes.sort_unstable();
        sizes.dedup();
        if sizes.is_empty() {
            return;
        }
        legend.y += 8.0;
        for n in sizes {
            let text = if n == 1 {
                "single sensor".to_string()
            } else {
                format!("array of {n}")
            };
            legend.item(s, &marker_shape(n, lx + 7.0, legend.y, "#333", "white"), &text);
        }
        legend.item(s, "", "hollow: outside the plot");
        legend.y += 8.0;
        for (confidence, pass, text) in [
            (Confidence::Confident, true, "ring: pass at its own figures"),
            (Confidence::Confident, false, "ring: fail at its own figures"),
            (
                Confidence::Marginal(Reason::CornersDisagree),
                false,
                "ring: table unsure",
            ),
        ] {
            let sw = format!(
                r#"<circle cx="{:.1}" cy="{:.1}" r="7" fill="none" stroke="{}" stroke-width="2.5"/>"#,
                lx + 7.0,
                legend.y,
                ring_colour(&confidence, pass)
            );
            legend.item(s, &sw, text);
        }
    }
}

/// The legend's next line: a swatch at `x`, its text beside it.
struct Legend {
    x: f64,
    y: f64,
}

impl Legend {
    fn item(&mut self, s: &mut Svg, swatch: &str, text: &str) {
        s.line(format_args!(
            "{swatch}<text x=\"{:.1}\" y=\"{:.1}\">{}</text>",
            self.x + 22.0,
            self.y + 4.0,
            esc(text)
        ));
        self.y += 20.0;
    }
}

/// A marker's ring: the table's verdict at the sensor's own figures
/// (darker than the region's fills, so it shows on either).
fn ring_colour(confidence: &Confidence, pass: bool) -> &'static str {
    match (confidence, pass) {
        (Confidence::Confident, true) => "#2e7d32",
        (Confidence::Confident, false) => "#c62828",
        _ => "#b8860b",
    }
}

/// Circle (1), square (4), diamond (64), triangle (other sizes).
fn marker_shape(array: u32, x: f64, y: f64, stroke: &str, fill: &str) -> String {
    let r = 6.0;
    match array {
        1 => format!(r#"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#),
        4 => format!(
            r#"<rect x="{:.1}" y="{:.1}" width="{}" height="{}" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#,
            x - r,
            y - r,
            2.0 * r,
            2.0 * r
        ),
        64 => format!(
            r#"<path d="M{x:.1},{:.1} L{:.1},{y:.1} L{x:.1},{:.1} L{:.1},{y:.1} Z" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#,
            y - 1.3 * r,
            x + 1.3 * r,
            y + 1.3 * r,
            x - 1.3 * r
        ),
        _ => format!(
            r#"<path d="M{x:.1},{:.1} L{:.1},{:.1} L{:.1},{:.1} Z" fill="{fill}" stroke="{stroke}" stroke-width="1.5"/>"#,
            y - r,
            x + r,
            y + r,
            x - r,
            y + r
        ),
    }
}
