//! The review page (`--format html`) rendered in a real browser: headless
//! Chromium (Debian's `chromium` package, which `.ci/run` installs), at
//! 1280 px and 360 px wide (and at 1280 px in the dark colour scheme) and printed to PDF on A4 and Letter, for the
//! MPU-9150 at arrays of 1, 4 and 64 and for an incomplete datasheet (the
//! ICM-42688-P leaves its g-sensitivity out). A page fails on a console
//! message, anything fetched, a figure without content or text
//! alternative, text overflowing its box, or a page wider than the
//! viewport; a self-test plants each fault and sees it caught.
//!
//! The page is loaded in an iframe of the width asked (`srcdoc`, so the
//! harness page can look inside it), because headless Chromium lays a
//! window out at least 500 px wide whatever `--window-size` says. The
//! harness writes what it found into its own page, which `--dump-dom`
//! prints; console messages come from Chromium's log on stderr.
//!
//! Where no browser is installed these tests are ignored with that reason
//! (build.rs cfg `chromium`), and counted. The screenshots and the PDF go
//! to `target/review-pack/`; with `IMUCHECK_UPDATE_FIGURES=1` the README's
//! screenshots in `docs/figures/` are written too.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The browser: `$IMUCHECK_CHROMIUM`, else Debian's (as build.rs).
fn chromium() -> PathBuf {
    std::env::var_os("IMUCHECK_CHROMIUM").map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from)
}

/// Where the screenshots and PDFs go.
fn pack() -> PathBuf {
    let d = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/review-pack");
    std::fs::create_dir_all(&d).expect("target/review-pack");
    d
}

/// The review page of `args`.
fn page(args: &[&str]) -> String {
    crate::check_report(args, "html", &[])
}

/// Headless Chromium on `url` with `extra` flags, as the machine's notes
/// say it must start here (no sandbox as root, no background traffic,
/// a fresh profile folder): (stdout, stderr).
fn run_chromium(url: &str, extra: &[String], profile: &Path) -> (String, String) {
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(url)
        .output()
        .expect("chromium starts");
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The checks run inside the page, once loaded: a JSON object of what
/// failed (each list empty for a page that passes).
const CHECKS: &str = r#"
window.addEventListener('load', () => {
  const f = document.getElementById('page');
  const w = f.contentWindow, d = f.contentDocument;
  const r = { wider: null, overflow: [], empty_figures: [], fetched: [], figures: 0, sections: 0 };
  const vw = d.documentElement.clientWidth;
  if (d.documentElement.scrollWidth > vw + 1) r.wider = d.documentElement.scrollWidth + ' > ' + vw;
  const name = e => e.tagName.toLowerCase() + (e.id ? '#' + e.id : '') + (e.className && e.className.baseVal === undefined && e.className ? '.' + e.className.split(' ').join('.') : '');
  for (const e of d.body.querySelectorAll('*')) {
    if (e.closest('svg')) continue;
    const s = w.getComputedStyle(e);
    if (s.display === 'inline' || e.clientWidth === 0) continue;
    const clips = s.overflowX !== 'visible';
    if (!clips && e.scrollWidth > e.clientWidth + 1)
      r.overflow.push(name(e) + ': ' + e.scrollWidth + ' > ' + e.clientWidth + ' "' + e.textContent.trim().slice(0, 60) + '"');
  }
  for (const fig of d.querySelectorAll('figure')) {
    r.figures++;
    const svg = fig.querySelector('svg');
    const why = [];
    if (!svg) why.push('no svg');
    else {
      const b = svg.getBoundingClientRect();
      if (b.width < 100 || b.height < 50) why.push('drawn ' + b.width + ' x ' + b.height);
      if (svg.querySelectorAll('path, line, rect, circle, polyline, polygon, text').length < 20) why.push('under 20 marks');
      const ids = (svg.getAttribute('aria-labelledby') || '').split(' ').filter(x => x);
      if (svg.getAttribute('role') !== 'img' || ids.length < 2) why.push('no role/labels');
      for (const id of ids) { const t = d.getElementById(id); if (!t || !t.textContent.trim()) why.push('empty ' + id); }
    }
    if (!fig.querySelector('figcaption') || !fig.querySelector('figcaption').textContent.trim()) why.push('no caption');
    if (why.length) r.empty_figures.push((fig.id || '?') + ': ' + why.join(', '));
  }
  r.sections = d.querySelectorAll('section.sensor').length;
  for (const e of w.performance.getEntriesByType('resource')) r.fetched.push(e.name);
  const out = document.createElement('pre');
  out.id = 'result';
  out.textContent = JSON.stringify(r);
  document.body.appendChild(out);
});
"#;

/// What the checks found.
#[derive(Debug, Default)]
struct Found {
    wider: Option<String>,
    overflow: Vec<String>,
    empty_figures: Vec<String>,
    fetched: Vec<String>,
    console: Vec<String>,
    figures: u64,
    sections: u64,
}

impl Found {
    fn clean(&self) -> bool {
        self.wider.is_none()
            && self.overflow.is_empty()
            && self.empty_figures.is_empty()
            && self.fetched.is_empty()
            && self.console.is_empty()
    }
}

/// Text escaped for an HTML attribute value.
fn attr(s: &str) -> String {
    s.replace('&', "&amp;").replace('"', "&quot;")
}

/// `html` checked at `width` px (a viewport `height` px high), its
/// screenshot written to `shot` where given.
fn check(html: &str, width: u32, height: u32, shot: Option<&Path>) -> Found {
    check_in(html, width, height, shot, false)
}

/// [`check`], in the reader's dark colour scheme where `dark`.
fn check_in(html: &str, width: u32, height: u32, shot: Option<&Path>, dark: bool) -> Found {
    let dir = tempdir();
    let harness = dir.join("harness.html");
    std::fs::write(
        &harness,
        format!(
            "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><style>html,body{{margin:0;padding:0}}iframe{{border:0;display:block}}</style></head><body><iframe id=\"page\" width=\"{width}\" height=\"{height}\" srcdoc=\"{}\"></iframe><script>{CHECKS}</script></body></html>",
            attr(html)
        ),
    )
    .expect("harness written");
    let url = format!("file://{}", harness.display());
    // Laid out at least 500 px wide, shot at `width`: the iframe at the
    // left is what the screenshot shows.
    let window = format!("--window-size={width},{height}");
    let scheme = format!("--blink-settings=preferredColorScheme={}", if dark { 0 } else { 1 });
    let (dom, log) = run_chromium(
        &url,
        &[
            window.clone(),
            scheme.clone(),
            "--virtual-time-budget=20000".into(),
            "--dump-dom".into(),
        ],
        &dir.join("profile"),
    );
    let json = dom
        .split("<pre id=\"result\">")
        .nth(1)
        .and_then(|s| s.split("</pre>").next())
        .unwrap_or_else(|| panic!("the checks ran: {}\n{log}", &dom[..dom.len().min(400)]))
        .replace("&quot;", "\"")
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let v: serde_json::Value = serde_json::from_str(&json).expect("the checks' JSON");
    let list = |k: &str| -> Vec<String> {
        v[k].as_array()
            .map(|a| a.iter().map(|x| x.as_str().unwrap_or_default().to_string()).collect())
            .unwrap_or_default()
    };
    let found = Found {
        wider: v["wider"].as_str().map(String::from),
        overflow: list("overflow"),
        empty_figures: list("empty_figures"),
        fetched: list("fetched"),
        // Chromium logs every console message of the page (the harness
        // itself writes none) as CONSOLE.
        console: log
            .lines()
            .filter(|l| l.contains(":CONSOLE"))
            .map(String::from)
            .collect(),
        figures: v["figures"].as_u64().unwrap_or(0),
        sections: v["sections"].as_u64().unwrap_or(0),
    };
    if let Some(path) = shot {
        let (_, log) = run_chromium(
            &url,
            &[
                window,
                scheme,
                "--virtual-time-budget=20000".into(),
                format!("--screenshot={}", path.display()),
            ],
            &dir.join("profile"),
        );
        let png = std::fs::read(path).unwrap_or_else(|_| panic!("no screenshot: {log}"));
        // A PNG `width` wide (its header's IHDR).
        let w = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
        assert_eq!(w, width, "{}", path.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
    found
}

/// A fresh folder for one browser run.
fn tempdir() -> PathBuf {
    use std::sync::atomic::{AtomicU32, Ordering};
    static N: AtomicU32 = AtomicU32::new(0);
    let d = std::env::temp_dir().join(format!(
        "imucheck-browser-{}-{}",
        std::process::id(),
        N.fetch_add(1, Ordering::Relaxed)
    ));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

/// `html` printed to PDF on `paper` ("A4" or "Letter"): its pages and
/// their size in points.
fn print(html: &str, paper: &str, out: &Path) -> (usize, String) {
    let dir = tempdir();
    let file = dir.join("page.html");
    std::fs::write(
        &file,
        html.replacen(
            "</head>",
            &format!("<style>@page {{ size: {paper}; }}</style></head>"),
            1,
        ),
    )
    .expect("page written");
    let (_, log) = run_chromium(
        &format!("file://{}", file.display()),
        &[
            "--no-pdf-header-footer".into(),
            format!("--print-to-pdf={}", out.display()),
        ],
        &dir.join("profile"),
    );
    let pdf = std::fs::read(out).unwrap_or_else(|_| panic!("no PDF: {log}"));
    let text = String::from_utf8_lossy(&pdf);
    let pages = text.matches("/Type /Page\n").count() + text.matches("/Type /Page ").count();
    let media = text
        .split("/MediaBox [")
        .nth(1)
        .and_then(|s| s.split(']').next())
        .unwrap_or_default()
        .to_string();
    let _ = std::fs::remove_dir_all(&dir);
    (pages, media)
}

fn assert_clean(what: &str, f: &Found) {
    assert!(f.clean(), "{what}: {f:#?}");
}

#[test]
#[cfg_attr(
    not(chromium),
    ignore = "no headless Chromium on this machine (Debian's chromium package: .ci/run installs it; or set IMUCHECK_CHROMIUM and touch build.rs)"
)]
fn the_review_pages_render_in_chromium_clean_at_1280_and_360_px_and_print_on_a4_and_letter() {
    let out = pack();
    let update = std::env::var_os("IMUCHECK_UPDATE_FIGURES").is_some();
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/figures");
    for (name, args, sections) in [
        ("mpu9150", &["datasheets/mpu9150.yaml", "--array", "1,4,64"][..], 3),
        ("icm42688p", &["datasheets/icm42688p.yaml"][..], 1),
    ] {
        let html = page(args);
        std::fs::write(out.join(format!("{name}.html")), &html).expect("page kept");
        // Self-contained: no script, no style sheet or font fetched.
        for bad in ["<script", "<link", "src=\"http", "url(http", "@import"] {
            assert!(!html.contains(bad), "{name}: `{bad}` in the page");
        }
        for (width, height, dark) in [(1280, 1000, false), (360, 780, false), (1280, 1000, true)] {
            let tag = format!("{width}{}", if dark { "-dark" } else { "" });
            let shot = out.join(format!("{name}-{tag}.png"));
            let f = check_in(&html, width, height, Some(&shot), dark);
            assert_clean(&format!("{name} at {tag} px"), &f);
            assert_eq!(f.sections, sections, "{name}: a section per sensor and array");
            // A map per profile with a table (car and quadcopter), a
            // ladder per limit, a trace per profile: at least 5 a section.
            assert!(f.figures >= 5 * sections, "{name}: {} figures", f.figures);
            let for_readme = [("mpu9150", "1280"), ("mpu9150", "360"), ("icm42688p", "1280-dark")];
            if update && for_readme.contains(&(name, tag.as_str())) {
                std::fs::copy(&shot, figures.join(format!("review-{name}-{tag}.png"))).expect("docs/figures");
            }
        }
        // ISO 216 A4 is 210 x 297 mm, US Letter 8.5 x 11 in: in points.
        for (paper, media) in [("A4", [595.3, 841.9]), ("Letter", [612.0, 792.0])] {
            let pdf = out.join(format!("{name}-{paper}.pdf"));
            let (pages, size) = print(&html, paper, &pdf);
            let v: Vec<f64> = size.split_whitespace().filter_map(|x| x.parse().ok()).collect();
            assert!(
                v.len() == 4 && (v[2] - media[0]).abs() < 1.0 && (v[3] - media[1]).abs() < 1.0,
                "{name} on {paper}: MediaBox {size}"
            );
            // Each sensor starts a page, after the headlines' page.
            assert!(pages > sections as usize, "{name} on {paper}: {pages} pages");
        }
    }
}

#[test]
#[cfg_attr(
    not(chromium),
    ignore = "no headless Chromium on this machine (Debian's chromium package: .ci/run installs it; or set IMUCHECK_CHROMIUM and touch build.rs)"
)]
fn the_browser_check_catches_a_planted_overflow_a_wide_page_an_empty_figure_a_fetch_and_a_console_error() {
    let html = page(&["datasheets/icm42688p.yaml", "--no-advice"]);
    let plant = |what: &str| html.replacen("<main>", &format!("<main>{what}"), 1);
    let overflow = check(
        &plant(
            "<p id=\"planted\" style=\"width:120px;white-space:nowrap\">an-overflowing-unbreakable-word-planted-in-a-narrow-box</p>",
        ),
        360,
        600,
        None,
    );
    assert!(
        overflow.overflow.iter().any(|o| o.starts_with("p#planted")),
        "{overflow:#?}"
    );
    let wide = check(&plant("<div style=\"width:900px;height:4px\"></div>"), 360, 600, None);
    assert!(wide.wider.is_some(), "{wide:#?}");
    let empty = check(
        &plant(
            "<figure id=\"planted\"><div class=\"fig\"><svg role=\"img\" width=\"10\" height=\"10\"></svg></div><figcaption>x</figcaption></figure>",
        ),
        1280,
        600,
        None,
    );
    assert!(
        empty.empty_figures.iter().any(|e| e.starts_with("planted:")),
        "{empty:#?}"
    );
    let fetch = check(
        &plant("<img alt=\"\" src=\"http://127.0.0.1:9/planted.png\">"),
        1280,
        600,
        None,
    );
    assert!(!fetch.fetched.is_empty() || !fetch.console.is_empty(), "{fetch:#?}");
    let console = check(&plant("<script>console.error('planted')</script>"), 1280, 600, None);
    assert!(console.console.iter().any(|l| l.contains("planted")), "{console:#?}");
    // The page as it is passes the same checks.
    assert_clean("ICM-42688-P verdicts only", &check(&html, 360, 600, None));
}
