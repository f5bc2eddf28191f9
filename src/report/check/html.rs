//! The review report (`--format html`): one self-contained page for a
//! design review, on screen or on paper. It opens with the headline per
//! sensor and array, then per sensor: its verdicts, where it sits on each
//! profile's pass/fail map, its figures as read, every remedy with what
//! its search saw, the limiting state over time, the assumptions and the
//! commands that re-run each result; the method's caveats and how the
//! run was made last.
//!
//! Nothing is fetched and no script runs: styles are inline, figures are
//! inline SVG (each with a title and a text alternative), fonts are the
//! reader's own. Light and dark follow the reader's setting (figures keep
//! their white ground, as on paper); at 360 px the tables stack their
//! cells and figures scroll sideways in their own box; printed, A4 or
//! Letter, each sensor starts a page and no figure or table row is cut
//! across pages.
//!
//! The words and numbers are the view's, as every text format prints
//! them; rows carry the sensor, array, profile and parameter they are of
//! (`data-` attributes) so that a test can hold each against the JSON.

use super::Renderer;
use super::view::{CheckView, RESULT_COLUMNS, ResultRow, SensorView, TYPICAL_COLUMN, TableView};
use crate::error::Result;
use crate::report::review::{Figure, LADDER_KEY, MAP_KEY, PLAN_KEY, ReviewFigures, SensorFigures, TRACE_KEY};
use crate::report::svg::esc as h;

pub struct Html;

impl Renderer for Html {
    fn render(&self, view: &CheckView) -> Result<String> {
        Ok(page(view, None))
    }
}

/// The style sheet: light and dark, narrow screens, print.
const STYLE: &str = r#"
:root { color-scheme: light dark; --bg: #ffffff; --fg: #1b1f23; --muted: #57606a; --rule: #d0d7de;
  --head: #f3f5f7; --pass: #1a7f37; --fail: #cf222e; --undecided: #9a6700; --code: #f6f8fa; --link: #0a58ca; }
@media (prefers-color-scheme: dark) {
  :root { --bg: #0d1117; --fg: #e6edf3; --muted: #9198a1; --rule: #3d444d; --head: #161b22;
    --pass: #3fb950; --fail: #f85149; --undecided: #d29922; --code: #161b22; --link: #58a6ff; }
}
* { box-sizing: border-box; }
html { -webkit-text-size-adjust: 100%; text-size-adjust: 100%; }
body { margin: 0; background: var(--bg); color: var(--fg);
  font: 15px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Noto Sans", "DejaVu Sans", sans-serif; }
main { max-width: 72rem; margin: 0 auto; padding: 1rem 1.25rem 3rem; }
h1 { font-size: 1.6rem; margin: 0.5rem 0; }
h2 { font-size: 1.3rem; margin: 2rem 0 0.5rem; border-bottom: 1px solid var(--rule); padding-bottom: 0.2rem; }
h3 { font-size: 1.08rem; margin: 1.5rem 0 0.4rem; }
p, li { overflow-wrap: break-word; }
a { color: var(--link); }
.muted, .source, figcaption { color: var(--muted); }
table { border-collapse: collapse; width: 100%; margin: 0.5rem 0 1rem; font-size: 0.92rem; }
th, td { border: 1px solid var(--rule); padding: 0.3rem 0.5rem; text-align: left; vertical-align: top;
  overflow-wrap: break-word; }
th { background: var(--head); font-weight: 600; }
.verdict { font-weight: 700; }
.pass { color: var(--pass); } .fail { color: var(--fail); } .undecided { color: var(--undecided); }
.headline { font-size: 1.05rem; }
pre { background: var(--code); border: 1px solid var(--rule); border-radius: 6px; padding: 0.6rem 0.8rem;
  white-space: pre-wrap; overflow-wrap: anywhere; word-break: break-all; font-size: 0.8rem; }
pre code { user-select: all; -webkit-user-select: all; }
figure { margin: 1rem 0 1.5rem; break-inside: avoid; page-break-inside: avoid; }
.fig { background: #ffffff; border: 1px solid var(--rule); border-radius: 6px; overflow-x: auto; }
.fig svg { display: block; width: 100%; height: auto; min-width: 40rem; }
figcaption { font-size: 0.88rem; margin-top: 0.35rem; }
.figs { display: grid; grid-template-columns: repeat(auto-fill, minmax(min(100%, 34rem), 1fr)); gap: 0 1.25rem; }
.figs figure { margin: 0.5rem 0 1rem; min-width: 0; }
.figs .fig svg { min-width: 30rem; }
.figs.wide { grid-template-columns: 1fr; }
.figs.wide .fig svg { min-width: 40rem; max-width: 62rem; margin: 0 auto; }
figcaption strong { color: var(--fg); }
.notes li, p.key { color: var(--muted); font-size: 0.9rem; }
nav ul { padding-left: 1.2rem; }
@media (max-width: 40rem) {
  main { padding: 0.75rem 0.75rem 2rem; }
  h1 { font-size: 1.3rem; }
  table.stack, table.stack tbody, table.stack tr, table.stack td { display: block; width: 100%; }
  table.stack thead { display: none; }
  table.stack tr { border: 1px solid var(--rule); border-radius: 6px; margin-bottom: 0.6rem; padding: 0.2rem 0; }
  table.stack td { border: none; padding: 0.15rem 0.6rem; }
  table.stack td::before { content: attr(data-label) ": "; color: var(--muted); font-weight: 600; }
}
@page { margin: 14mm 12mm; }
@media print {
  body { font-size: 9.5pt; background: #fff; color: #000; }
  main { max-width: none; padding: 0; }
  section.sensor { break-before: page; page-break-before: always; }
  h2, h3, p.key { break-after: avoid; page-break-after: avoid; }
  tr, li, pre { break-inside: avoid; page-break-inside: avoid; }
  .fig { overflow: visible; border: none; }
  .fig svg { min-width: 0; max-height: 200mm; }
  .figs { grid-template-columns: 1fr 1fr; gap: 0 6mm; }
  .figs.wide { grid-template-columns: 1fr; }
  .figs .fig svg { min-width: 0; }
  a { color: inherit; text-decoration: none; }
  pre { font-size: 7.5pt; }
}
"#;

/// The page, with the figures where given.
pub fn page(v: &CheckView, figures: Option<&ReviewFigures>) -> String {
    let names: Vec<&str> = {
        let mut n: Vec<&str> = v.reports.iter().map(|r| r.sheet.name.as_str()).collect();
        n.dedup();
        n
    };
    let mut o = String::new();
    o.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    o.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    o.push_str("<meta name=\"color-scheme\" content=\"light dark\">\n");
    o.push_str(&format!(
        "<meta name=\"generator\" content=\"imucheck {}\">\n<title>imucheck review: {}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<main>\n",
        env!("CARGO_PKG_VERSION"),
        h(&names.join(", "))
    ));
    o.push_str("<header>\n<h1>imucheck: in-run calibration verdicts</h1>\n");
    o.push_str("<p class=\"muted\">Method: Martin, Groves &amp; Newman, NAVIGATION 63(2) 2016, on Groves' loosely-coupled INS/GNSS filter (docs/method.md in the imucheck repository).</p>\n</header>\n");
    headlines(&mut o, v);
    o.push_str("<section id=\"results\">\n<h2>Every verdict</h2>\n");
    results_table(&mut o, v, &v.results);
    o.push_str("</section>\n");
    for (i, s) in v.sensors.iter().enumerate() {
        let f = figures.and_then(|f| f.sensors.get(i));
        let rows: Vec<&ResultRow> = rows_of(v, i);
        sensor(&mut o, v, i, s, &rows, f);
    }
    o.push_str("<footer>\n<section id=\"run\">\n<h2>How the verdicts were made</h2>\n<ul>\n");
    for l in &v.header {
        o.push_str(&format!("<li>{}</li>\n", h(l)));
    }
    o.push_str("</ul>\n</section>\n<section id=\"caveats\">\n<h2>What a verdict does not say</h2>\n");
    o.push_str(&format!(
        "<p>{}</p>\n</section>\n</footer>\n</main>\n</body>\n</html>\n",
        h(v.caveats)
    ));
    o
}

/// The rows of the results table that are sensor `i`'s (the view's rows
/// run sensor by sensor, a row per profile).
fn rows_of<'v>(v: &'v CheckView, i: usize) -> Vec<&'v ResultRow> {
    let start: usize = v.reports[..i].iter().map(|r| r.results.len()).sum();
    v.results[start..start + v.reports[i].results.len()].iter().collect()
}

/// The CSS class of a verdict's text ("pass", "fail", "undecided").
fn verdict_class(text: &str) -> &'static str {
    let t = text.to_ascii_lowercase();
    if t.starts_with("pass") {
        "pass"
    } else if t.starts_with("undecided") {
        "undecided"
    } else {
        "fail"
    }
}

/// The headline per sensor and array, linked to its section.
fn headlines(o: &mut String, v: &CheckView) {
    o.push_str("<section id=\"headlines\">\n<h2>Headlines</h2>\n<table class=\"stack\">\n<thead><tr><th>sensor</th><th>array</th><th>headline</th></tr></thead>\n<tbody>\n");
    for (i, (r, s)) in v.reports.iter().zip(&v.sensors).enumerate() {
        o.push_str(&format!(
            "<tr data-sensor=\"{}\" data-array=\"{}\"><td data-label=\"sensor\"><a href=\"#s-{i}\">{}</a></td><td data-label=\"array\">{}</td><td data-label=\"headline\" class=\"headline\"><span class=\"verdict {}\">{}</span></td></tr>\n",
            h(&r.sheet.name),
            r.array,
            h(&r.sheet.name),
            r.array,
            verdict_class(&s.headline),
            h(&s.headline)
        ));
    }
    o.push_str("</tbody>\n</table>\n</section>\n");
}

/// A results table of `rows`.
fn results_table(o: &mut String, v: &CheckView, rows: &[impl std::borrow::Borrow<ResultRow>]) {
    let head = RESULT_COLUMNS.iter().chain(v.any_typical.then_some(&TYPICAL_COLUMN));
    o.push_str("<table class=\"stack results\">\n<thead><tr>");
    for c in head {
        o.push_str(&format!("<th>{}</th>", h(c)));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for r in rows {
        let r = r.borrow();
        o.push_str(&format!(
            "<tr data-sensor=\"{}\" data-array=\"{}\" data-profile=\"{}\">",
            h(&r.sensor),
            h(&r.array),
            h(&r.profile)
        ));
        // The cells a test reads by class: verdict, score, runs.
        const CLASSES: [&str; 8] = ["", "", "", "verdict", "score", "runs", "diverged", "state"];
        for ((label, text), class) in RESULT_COLUMNS.iter().zip(r.cells()).zip(CLASSES) {
            let class = if class == "verdict" {
                format!("verdict {}", verdict_class(text))
            } else {
                class.to_string()
            };
            o.push_str(&format!(
                "<td data-label=\"{label}\" class=\"{class}\">{}</td>",
                h(text)
            ));
        }
        if let Some(t) = &r.typical {
            o.push_str(&format!(
                "<td data-label=\"at typical values\" class=\"typical\">{}</td>",
                h(t)
            ));
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody>\n</table>\n");
}

/// A view table; `keys` names each row's `data-parameter` where given.
fn table<const N: usize>(o: &mut String, t: &TableView<N>, class: &str, keys: &[&str]) {
    if !t.intro.is_empty() {
        o.push_str(&format!("<p>{}</p>\n", h(&t.intro)));
    }
    o.push_str(&format!("<table class=\"stack {class}\">\n<thead><tr>"));
    for c in &t.header {
        o.push_str(&format!("<th>{}</th>", h(c)));
    }
    o.push_str("</tr></thead>\n<tbody>\n");
    for (k, row) in t.rows.iter().enumerate() {
        match keys.get(k) {
            Some(key) => o.push_str(&format!("<tr data-parameter=\"{key}\">")),
            None => o.push_str("<tr>"),
        }
        for (c, cell) in row.iter().enumerate() {
            o.push_str(&format!("<td data-label=\"{}\">{}</td>", h(&t.header[c]), h(cell)));
        }
        o.push_str("</tr>\n");
    }
    o.push_str("</tbody>\n</table>\n");
}

fn paragraph(o: &mut String, text: &str, class: &str) {
    if class.is_empty() {
        o.push_str(&format!("<p>{}</p>\n", h(text)));
    } else {
        o.push_str(&format!("<p class=\"{class}\">{}</p>\n", h(text)));
    }
}

fn list(o: &mut String, items: impl IntoIterator<Item = String>, class: &str) {
    o.push_str(&format!("<ul class=\"{class}\">\n"));
    for i in items {
        o.push_str(&format!("<li>{}</li>\n", h(&i)));
    }
    o.push_str("</ul>\n");
}

/// A figure: the SVG inline, titled and described, then its caption.
fn figure(o: &mut String, f: &Figure, id: &str) {
    let svg = f
        .svg
        .trim_end()
        .replacen(
            "<svg ",
            &format!("<svg role=\"img\" aria-labelledby=\"{id}-t {id}-d\" "),
            1,
        )
        .replacen(
            ">\n",
            &format!(
                ">\n<title id=\"{id}-t\">{}</title>\n<desc id=\"{id}-d\">{}</desc>\n",
                h(&f.title),
                h(&f.alt)
            ),
            1,
        );
    o.push_str(&format!(
        "<figure id=\"{id}\">\n<div class=\"fig\">\n{svg}\n</div>\n<figcaption><strong>{}.</strong> {}</figcaption>\n</figure>\n",
        h(&f.title),
        h(&f.caption)
    ));
}

/// Figures in a grid, two a row where the page is wide enough (`wide`:
/// one a row, for the detailed maps).
fn figures(o: &mut String, fs: &[Figure], id: &str, wide: bool) {
    o.push_str(if wide {
        "<div class=\"figs wide\">\n"
    } else {
        "<div class=\"figs\">\n"
    });
    for (k, f) in fs.iter().enumerate() {
        figure(o, f, &format!("{id}-{k}"));
    }
    o.push_str("</div>\n");
}

/// One sensor at one array size.
fn sensor(o: &mut String, v: &CheckView, i: usize, s: &SensorView, rows: &[&ResultRow], f: Option<&SensorFigures>) {
    let r = &v.reports[i];
    o.push_str(&format!(
        "<section class=\"sensor\" id=\"s-{i}\" data-sensor=\"{}\" data-array=\"{}\">\n<h2>{}: <span class=\"verdict {}\">{}</span></h2>\n",
        h(&r.sheet.name),
        r.array,
        h(&s.title),
        verdict_class(&s.headline),
        h(&s.headline)
    ));
    paragraph(o, &format!("Source: {}", s.source), "source");
    if let Some(l) = &s.headline_basis {
        paragraph(o, l, "");
    }
    o.push_str("<h3>Verdicts</h3>\n");
    results_table(o, v, rows);
    if let Some(f) = f.filter(|f| !f.slices.is_empty()) {
        o.push_str("<h3>Where it sits on the pass/fail map</h3>\n");
        paragraph(o, MAP_KEY, "key");
        figures(o, &f.slices, &format!("s-{i}-map"), true);
    }
    o.push_str("<h3>Figures as read</h3>\n");
    paragraph(o, &s.figures_intro, "");
    table(
        o,
        &TableView {
            intro: String::new(),
            header: ["figure".into(), "1σ as used".into(), "given or assumed".into()],
            rows: s.figures.clone(),
        },
        "figures",
        &[],
    );
    if let Some(l) = &s.array_note {
        paragraph(o, l, "");
    }
    // The remedies, under their heading where there are any (none with
    // --no-advice).
    let mut rem = String::new();
    remedies(&mut rem, i, s, r, f);
    if !rem.is_empty() {
        o.push_str("<h3>Remedies</h3>\n");
        o.push_str(&rem);
    }
    if let Some(f) = f.filter(|f| !f.traces.is_empty()) {
        o.push_str("<h3>The limiting state over time</h3>\n");
        paragraph(o, TRACE_KEY, "key");
        figures(o, &f.traces, &format!("s-{i}-trace"), false);
    }
    if let Some(f) = f.filter(|f| !f.notes.is_empty()) {
        list(o, f.notes.iter().cloned(), "notes");
    }
    o.push_str("<h3>Assumptions and notes</h3>\n");
    list(o, s.assumptions.iter().cloned(), "assumptions");
    o.push_str("<h3>Re-run each result bit for bit</h3>\n");
    for c in &s.reruns {
        o.push_str(&format!("<pre><code>{}</code></pre>\n", h(c)));
    }
    o.push_str("</section>\n");
}

/// The remedies: a retuning, the "passes only if" figures, limits or
/// margins (with their ladders), the plan (with its), the array, the
/// richer filters, the plan at typical values, how they were confirmed.
fn remedies(o: &mut String, i: usize, s: &SensorView, r: &crate::advisor::SensorReport, f: Option<&SensorFigures>) {
    if !s.retuning.is_empty() {
        list(o, s.retuning.iter().cloned(), "retuning");
    }
    if !s.only_if.is_empty() {
        paragraph(
            o,
            if s.only_if_without_retuning {
                "Without that retuning it passes only if (each measured by the test named):"
            } else {
                "It passes only if (each measured by the test named):"
            },
            "",
        );
        list(
            o,
            s.only_if
                .iter()
                .zip(&s.only_if_how)
                .map(|(l, how)| format!("{l}; measured by {how}")),
            "only-if",
        );
    }
    if let Some(a) = &s.advice {
        let keys: Vec<&str> = r.advice.iter().map(|a| a.parameter.name()).collect();
        table(o, a, "advice", &keys);
    }
    if let Some(f) = f.filter(|f| !f.limits.is_empty()) {
        paragraph(o, LADDER_KEY, "key");
        figures(o, &f.limits, &format!("s-{i}-limit"), false);
    }
    if let Some(plan) = &s.plan {
        let keys: Vec<&str> = r.plan.iter().flatten().map(|p| p.parameter.name()).collect();
        table(o, plan, "plan", &keys);
        if let Some(f) = f.filter(|f| !f.plan.is_empty()) {
            paragraph(o, PLAN_KEY, "key");
            figures(o, &f.plan, &format!("s-{i}-plan"), false);
        }
        if let Some(l) = &s.limiting_state {
            paragraph(o, l, "");
        }
    }
    if let Some(l) = &s.no_plan {
        paragraph(o, l, "no-plan");
    }
    if let Some(l) = &s.array_line {
        paragraph(o, l, "array-line");
    }
    if let Some(t) = &s.filters {
        table(o, t, "filters", &[]);
    }
    if let Some(t) = &s.typical_plan {
        table(o, t, "typical-plan", &[]);
    }
    if let Some(l) = &s.no_typical_plan {
        paragraph(o, l, "");
    }
    if let Some(l) = &s.confirmation {
        paragraph(o, &format!("{}{}", l[..1].to_uppercase(), &l[1..]), "confirmation");
    }
}
