//! The review page (`--format html`) states the numbers the JSON report
//! states: every headline, verdict, score and its interval, runs, limit,
//! plan factor, plan score, array size and re-run command, held against
//! the JSON of the same check (the same seed, so the same answers). The
//! page is read as text: its rows carry the sensor, array, profile and
//! parameter they are of (`data-` attributes), the numbers are read back
//! from the cells a reader sees.

use serde_json::Value;

/// The report of `args` in `format`, with a result cache of its own
/// (shared by the two formats, which must not change a report).
fn report(args: &[&str], format: &str, cache: &std::path::Path) -> String {
    crate::check_report(
        args,
        format,
        &[
            ("IMUCHECK_CACHE", "on".as_ref()),
            ("IMUCHECK_CACHE_DIR", cache.as_os_str()),
        ],
    )
}

/// HTML character references back to text (those the page writes).
fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&amp;", "&")
}

/// `html` without its tags.
fn strip_tags(html: &str) -> String {
    let mut out = String::new();
    let mut inside = false;
    for c in html.chars() {
        match c {
            '<' => inside = true,
            '>' => inside = false,
            c if !inside => out.push(c),
            _ => {}
        }
    }
    out
}

/// The numbers in `text`, in order (a '-' between two numbers is a
/// range, not a sign).
fn numbers(text: &str) -> Vec<f64> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let flush = |cur: &mut String, out: &mut Vec<f64>| {
        if let Ok(v) = cur.trim_end_matches(['.', 'e']).parse::<f64>() {
            out.push(v);
        }
        cur.clear();
    };
    for c in text.chars() {
        let digit = c.is_ascii_digit() || (c == '.' && !cur.is_empty());
        let exponent =
            (c == 'e' && !cur.is_empty() && !cur.contains('e')) || ((c == '-' || c == '+') && cur.ends_with('e'));
        if digit || exponent {
            cur.push(c);
        } else {
            flush(&mut cur, &mut out);
        }
    }
    flush(&mut cur, &mut out);
    out
}

/// Whether `shown` is `value` printed to `digits` significant digits.
fn shows(shown: f64, value: f64, digits: i32) -> bool {
    let scale = 10f64.powi(value.abs().log10().floor() as i32 - digits + 1);
    (shown - value).abs() <= 0.5 * scale * (1.0 + 1e-9)
}

/// The cells of every row `<tr ATTRS>` in `html`: (data-label, text)
/// each.
fn row_cells(html: &str, attrs: &str) -> Vec<Vec<(String, String)>> {
    html.match_indices(&format!("<tr {attrs}>"))
        .map(|(at, _)| {
            let row = &html[at..];
            let row = &row[..row.find("</tr>").expect("a closed row")];
            row.split("<td data-label=\"")
                .skip(1)
                .map(|c| {
                    let label = c.split('"').next().unwrap_or_default().to_string();
                    let text = c.split_once('>').map(|x| x.1).unwrap_or_default();
                    let text = text.split("</td>").next().unwrap_or_default();
                    (label, unescape(&strip_tags(text)))
                })
                .collect()
        })
        .collect()
}

fn cell<'a>(cells: &'a [(String, String)], label: &str) -> &'a str {
    cells
        .iter()
        .find(|(l, _)| l.starts_with(label))
        .map(|(_, t)| t.as_str())
        .unwrap_or_else(|| panic!("no `{label}` cell in {cells:?}"))
}

/// The sensor section of `name` (escaped) at `array`.
fn section<'a>(html: &'a str, name: &str, array: u64) -> &'a str {
    let start = html
        .match_indices("<section class=\"sensor\"")
        .map(|(i, _)| i)
        .find(|&i| {
            let head = &html[i..i + html[i..].find('>').unwrap_or(0)];
            head.contains(&format!("data-sensor=\"{name}\"")) && head.contains(&format!("data-array=\"{array}\""))
        })
        .unwrap_or_else(|| panic!("no section for {name} x{array}"));
    let end = html[start..].find("</section>").map_or(html.len(), |e| start + e);
    &html[start..end]
}

/// Text escaped as the page escapes it.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn compare(html: &str, json: &str) -> usize {
    let json: Value = serde_json::from_str(json).expect("JSON");
    let mut checked = 0;
    for s in json["sensors"].as_array().expect("sensors") {
        let name = s["name"].as_str().unwrap_or_default();
        let array = s["array"].as_u64().unwrap_or(0);
        let name_attr = esc(name);
        // The headline.
        let heads = row_cells(html, &format!("data-sensor=\"{name_attr}\" data-array=\"{array}\""));
        let headline = cell(&heads[0], "headline").to_ascii_lowercase();
        assert!(
            headline.starts_with(s["verdict"].as_str().unwrap_or("?")),
            "{name} x{array}: headline `{headline}`, JSON {}",
            s["verdict"]
        );
        let sec = section(html, &name_attr, array);
        for r in s["results"].as_array().expect("results") {
            let profile = r["profile"].as_str().unwrap_or_default();
            // The row in the results table, and again in the section.
            let rows = row_cells(
                html,
                &format!("data-sensor=\"{name_attr}\" data-array=\"{array}\" data-profile=\"{profile}\""),
            );
            assert_eq!(rows.len(), 2, "{name} x{array} {profile}: in both tables");
            for cells in &rows {
                let verdict = cell(cells, "verdict").to_ascii_lowercase();
                assert!(
                    verdict.starts_with(r["verdict"].as_str().unwrap_or("?")),
                    "{name} x{array} {profile}: `{verdict}` against {}",
                    r["verdict"]
                );
                let score = numbers(cell(cells, "score"));
                match (r["score"].as_f64(), r["score_low"].as_f64(), r["score_high"].as_f64()) {
                    (Some(v), Some(lo), Some(hi)) => {
                        assert!(score.len() >= 3, "{name} {profile}: {score:?}");
                        for (shown, value) in score.iter().zip([v, lo, hi]) {
                            assert!(shows(*shown, value, 3), "{name} {profile}: {shown} for {value}");
                        }
                    }
                    (None, ..) => assert!(cell(cells, "score").contains("diverged"), "{cells:?}"),
                    (Some(v), ..) => assert!(shows(score[0], v, 3), "{name} {profile}: {score:?} for {v}"),
                }
                let runs = numbers(cell(cells, "runs"));
                assert_eq!(runs[0], r["runs"].as_f64().unwrap_or(-1.0), "{name} {profile} runs");
                checked += 1;
            }
            // Its re-run command, verbatim.
            let rerun = r["rerun"].as_str().unwrap_or_default();
            assert!(
                sec.contains(&format!("<pre><code>{}</code></pre>", esc(rerun))),
                "{name} x{array} {profile}: re-run command"
            );
            checked += 1;
        }
        for a in s["advice"].as_array().into_iter().flatten() {
            let p = a["parameter"].as_str().unwrap_or_default();
            let rows = row_cells(sec, &format!("data-parameter=\"{p}\""));
            let limit = rows
                .first()
                .map(|c| c.get(2).map(|x| x.1.clone()).unwrap_or_default())
                .unwrap_or_else(|| panic!("{name} x{array}: no advice row for {p}"));
            match a["limit_as_written"].as_f64() {
                Some(v) => assert!(shows(numbers(&limit)[0], v, 2), "{name} {p}: `{limit}` for {v}"),
                None => assert!(limit.starts_with("none"), "{name} {p}: `{limit}`"),
            }
            checked += 1;
        }
        if let Some(plan) = s["plan"].as_array() {
            for step in plan {
                let p = step["parameter"].as_str().unwrap_or_default();
                let rows = row_cells(sec, &format!("data-parameter=\"{p}\""));
                // The advice row comes first, the plan's after it.
                let how = rows.last().map(|c| cell(c, "how").to_string()).unwrap_or_default();
                let factor = step["factor"].as_f64().unwrap_or(0.0);
                if factor > 1.0 {
                    let shown = numbers(how.split("reduce ").nth(1).unwrap_or_default());
                    assert!(shows(shown[0], factor, 2), "{name} {p}: `{how}` for {factor}");
                } else {
                    assert!(how.starts_with("no pre-calibration"), "{name} {p}: `{how}`");
                }
                checked += 1;
            }
            let score = s["plan_score"].as_f64().expect("a plan has its score");
            let intro = sec
                .split("<p>")
                .find(|p| p.contains("combined pre-calibration"))
                .unwrap_or_default();
            assert!(
                numbers(intro).iter().any(|&v| shows(v, score, 3)),
                "{name} x{array}: plan score {score} in `{intro}`"
            );
            checked += 1;
        }
        // The array a failing sensor needs (a passing one needs none said).
        if let Some(n) = s["array_needed"].as_u64().filter(|_| s["verdict_own_tuning"] != "pass") {
            let line = sec.split("<p class=\"array-line\">").nth(1).unwrap_or_default();
            assert!(
                line.contains(&format!("array of {n} ")),
                "{name} x{array}: array {n} in `{line}`"
            );
            checked += 1;
        }
    }
    checked
}

#[test]
fn the_review_page_states_every_number_the_json_states() {
    let cache = std::env::temp_dir().join(format!("imucheck-review-{}", std::process::id()));
    for args in [&["datasheets/mpu9150.yaml"][..], &["datasheets/icm42688p.yaml"][..]] {
        let json = report(args, "json", &cache);
        let html = report(args, "html", &cache);
        let checked = compare(&html, &json);
        // MPU-9150: 2 profiles x (2 rows + a re-run), 7
        // limits, a plan of 5 and its score, an array; the ICM-42688-P
        // at least its 2 profiles' and 7 margins.
        assert!(checked >= 13, "{args:?}: {checked} numbers held");
    }
    let _ = std::fs::remove_dir_all(&cache);
}

#[test]
fn the_number_reader_reads_ranges_and_exponents() {
    assert_eq!(numbers("25.1 (11.4-60.4)"), vec![25.1, 11.4, 60.4]);
    assert_eq!(numbers("1.9 deg/s (edge 2.39-2.63, 95 %)"), vec![1.9, 2.39, 2.63, 95.0]);
    assert_eq!(numbers("2.2475e-3 m^2/s^5"), vec![2.2475e-3, 2.0, 5.0]);
    assert!(shows(25.1, 25.14038, 3) && !shows(25.2, 25.14038, 3));
    assert!(shows(1.9, 1.9, 2) && shows(190.0, 191.4, 2) && !shows(180.0, 191.4, 2));
}
