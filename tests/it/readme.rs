//! README.md keeps its promises to a newcomer: every command it shows is
//! one the command line accepts, on files that exist; its sample report
//! is what the first check prints (a golden test: regenerate the sample
//! with `COLUMNS=100 imucheck datasheets/mpu9150.yaml | cat`); every time it
//! quotes names the record (benches/results/) it was measured in.

use std::path::Path;

use clap::Parser;

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap()
}

/// The lines of every code block of `lang`.
fn blocks(text: &str, lang: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let mut current: Option<Vec<String>> = None;
    for line in text.lines() {
        match (&mut current, line.trim_start().strip_prefix("```")) {
            (None, Some(l)) if l == lang => current = Some(Vec::new()),
            (Some(_), Some("")) => out.extend(current.take()),
            (Some(b), _) => b.push(line.to_string()),
            _ => {}
        }
    }
    out
}

/// A shell line's words, its comment and redirection dropped and
/// `datasheets/*.yaml` expanded.
fn words(line: &str) -> Vec<String> {
    let line = line.split(" #").next().unwrap();
    let line = line.split(" > ").next().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    for w in line.split_whitespace() {
        if w == "datasheets/*.yaml" {
            let mut sheets: Vec<String> = std::fs::read_dir(root.join("datasheets"))
                .unwrap()
                .map(|e| format!("datasheets/{}", e.unwrap().file_name().to_string_lossy()))
                .filter(|f| f.ends_with(".yaml"))
                .collect();
            sheets.sort();
            out.extend(sheets);
        } else {
            out.push(w.to_string());
        }
    }
    out
}

#[test]
fn every_command_the_readme_shows_is_accepted_on_files_that_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut checked = 0;
    for block in blocks(&readme(), "sh") {
        for line in block {
            let w = words(&line);
            // `cargo run --release -- ARGS` is `imucheck ARGS`.
            let args: Vec<String> = match w.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
                ["imucheck", ..] => w.clone(),
                ["cargo", "run", "--release", "--", ..] => std::iter::once("imucheck".to_string())
                    .chain(w[4..].iter().cloned())
                    .collect(),
                ["cargo", ..] => continue,
                _ => panic!("README shows a command that is neither imucheck nor cargo: {line}"),
            };
            if let Err(e) = imucheck::cli::Cli::try_parse_from(&args) {
                panic!("README's `{line}` is refused:\n{e}");
            }
            // Every file it names exists (a motion list's items too).
            for a in args.iter().skip(1).flat_map(|a| a.split(',')) {
                if a.ends_with(".yaml") || a.ends_with(".csv") {
                    assert!(
                        root.join(a).is_file(),
                        "README's `{line}` names {a}, which does not exist"
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked >= 8, "only {checked} commands found: is the scan broken?");
}

#[test]
fn golden_the_readme_sample_is_what_the_first_check_prints() {
    let sample = blocks(&readme(), "text")
        .into_iter()
        .find(|b| b.first().is_some_and(|l| l.starts_with("imucheck ")))
        .expect("README shows the first check's report");
    let out = crate::imucheck()
        .args(["datasheets/mpu9150.yaml"])
        .env("COLUMNS", "100")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = String::from_utf8_lossy(&out.stdout);
    let printed: Vec<&str> = printed.lines().collect();
    assert_eq!(
        printed,
        sample.iter().map(String::as_str).collect::<Vec<_>>(),
        "README's sample differs from `imucheck datasheets/mpu9150.yaml` (regenerate it: the module doc)"
    );
}

#[test]
fn every_time_the_readme_quotes_names_its_record() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = readme();
    let mut prose = String::new();
    let mut in_block = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            in_block = !in_block;
        } else if !in_block {
            prose.push_str(line);
            prose.push('\n');
        }
    }
    let mut quoted = 0;
    for paragraph in prose.split("\n\n") {
        let p = paragraph.replace('\n', " ");
        let times = p.split_whitespace().collect::<Vec<_>>().windows(2).any(|w| {
            w[0].trim_start_matches('(').parse::<f64>().is_ok()
                && ["s", "s,", "s;", "s)", "minutes", "minutes)", "min"].contains(&w[1])
        });
        if !times {
            continue;
        }
        quoted += 1;
        let record = p
            .split(|c: char| c.is_whitespace() || c == '(' || c == ')' || c == ',' || c == ';' || c == '`')
            .find(|w| w.starts_with("benches/results/"))
            .unwrap_or_else(|| panic!("README quotes a time without its record (benches/results/...): {p}"));
        let record = record.trim_end_matches(['.', ':']);
        assert!(
            root.join(record).is_file(),
            "README cites {record}, which does not exist"
        );
    }
    assert!(quoted >= 1, "README quotes no time: is the scan broken?");
}
