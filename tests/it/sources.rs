//! Every number in `src/` has a source: a numeric constant
//! cites where it comes from (a section of docs/method.md or
//! interface.md, Groves, a record under `boundary/` or `docs/`, the tests,
//! or says it is an engineering choice), and the constants a record backs
//! are checked against the record.

use std::path::Path;

use imucheck::datasheet::{Datasheet, Grade};

/// Words that name a source.
const SOURCES: [&str; 14] = [
    "method.md",
    "interface.md",
    "Groves",
    "boundary/",
    "docs/",
    "tests/",
    "datasheets/",
    "oracle",
    "Engineering choice",
    "engineering choice",
    "measured",
    "Marsaglia",
    "IEEE 754",
    // A unit's size (1 mg = 1e-3 g): the unit is its own source.
    "by definition",
];

/// A comment says what and why in the present: it cites docs, never an
/// issue (which no file of the repository defines) or an earlier state
/// of the code (git log and CHANGELOG.md hold the history).
#[test]
fn no_source_file_names_an_issue() {
    // The library, its tests, benches and examples.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths = Vec::new();
    for dir in ["src", "tests", "benches", "examples"] {
        rust_files(&root.join(dir), &mut paths);
    }
    let files: Vec<(String, String)> = paths
        .iter()
        .map(|f| {
            let name = f.strip_prefix(root).unwrap().display().to_string();
            (name, std::fs::read_to_string(f).unwrap())
        })
        .collect();
    let mut bad = Vec::new();
    for (name, text) in &files {
        for (i, line) in text.lines().enumerate() {
            let lower = line.to_lowercase();
            let named = ["issue ", "issues "].iter().any(|w| {
                lower
                    .match_indices(w)
                    .any(|(at, _)| lower[at + w.len()..].starts_with(|c: char| c.is_ascii_digit()))
            });
            if named {
                bad.push(format!("{name}:{}: {}", i + 1, line.trim()));
            }
        }
    }
    assert!(
        files.len() > 50,
        "only {} files found: is the scan broken?",
        files.len()
    );
    assert!(bad.is_empty(), "source lines naming an issue:\n{}", bad.join("\n"));
}

/// Every source file under `src/`: its path there, and its text.
fn src_files() -> Vec<(String, String)> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files
        .iter()
        .map(|f| {
            let name = f.strip_prefix(&src).unwrap().display().to_string();
            (name, std::fs::read_to_string(f).unwrap())
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// A numeric constant: `const NAME: f64 = ...` (or an integer type), with
/// a literal digit in its value (one computed from other constants only
/// has their sources).
fn numeric_const(line: &str) -> Option<&str> {
    let t = line.trim_start();
    let t = t
        .strip_prefix("pub ")
        .or_else(|| t.strip_prefix("pub(super) "))
        .unwrap_or(t);
    let t = t.strip_prefix("pub(crate) ").unwrap_or(t);
    let rest = t.strip_prefix("const ")?;
    let (name, rest) = rest.split_once(':')?;
    let (ty, value) = rest.split_once('=')?;
    let numeric = ["f64", "usize", "u64", "u32", "u16", "u8", "i64"].contains(&ty.trim());
    // A digit outside identifiers (R_0, J_2 are names).
    let literal = value
        .split(|c: char| !(c.is_alphanumeric() || c == '_' || c == '.'))
        .any(|w| w.starts_with(|c: char| c.is_ascii_digit()));
    (numeric && literal).then_some(name.trim())
}

#[test]
fn every_numeric_constant_in_src_cites_its_source() {
    let mut bad = Vec::new();
    let mut counted = 0;
    for (file, text) in &src_files() {
        // The unit tests at the end of a file are not the product.
        let text = &text[..crate::layers::test_module_start(text)];
        let lines: Vec<&str> = text.lines().collect();
        let end = lines.len();
        for (i, l) in lines[..end].iter().enumerate() {
            let Some(name) = numeric_const(l) else { continue };
            counted += 1;
            // Its comments: the lines above it, over the other constants
            // of its group (one comment may cite for several), and the
            // rest of its own line.
            let mut said = vec![l.to_string()];
            let mut j = i;
            while j > 0 {
                j -= 1;
                let t = lines[j].trim_start();
                if t.starts_with("//") || t.contains("const ") && !t.ends_with('{') || t.starts_with("#[") {
                    said.push(t.to_string());
                } else {
                    break;
                }
            }
            let said = said.join(" ");
            if !SOURCES.iter().any(|s| said.contains(s)) {
                bad.push(format!("{file}:{}: {name}", i + 1));
            }
        }
    }
    assert!(
        counted > 50,
        "only {counted} numeric constants found: is the scan broken?"
    );
    assert!(
        bad.is_empty(),
        "constants without a source (cite method.md §N, Groves (N.NN), a record, or say \"engineering choice\"):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_grade_thresholds_separate_the_shipped_datasheets_as_they_declare() {
    // The thresholds (datasheet/grade.rs) infer a grade where a
    // file names none. Against the shipped datasheets that name one: every
    // consumer part lies at or above the consumer threshold and every
    // tactical one below it, inferred tactical or industrial, never
    // consumer. (The one industrial module, the Xsens
    // MTi-G, prints 1 deg/s: a factory-calibrated module is declared, not
    // inferred; docs/method.md §4.)
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut seen = [0usize; 3];
    let mut tactical_inferred = 0;
    for e in std::fs::read_dir(root.join("datasheets")).unwrap() {
        let p = e.unwrap().path();
        let sheet = Datasheet::read(&p).unwrap();
        if !sheet.grade_given {
            continue;
        }
        let inferred = Grade::from_gyro_bias(sheet.sds.gyro_bias.max());
        match sheet.grade {
            Grade::Consumer => {
                seen[0] += 1;
                assert_eq!(inferred, Grade::Consumer, "{}", p.display());
            }
            Grade::Tactical => {
                seen[2] += 1;
                assert_ne!(inferred, Grade::Consumer, "{}", p.display());
                tactical_inferred += usize::from(inferred == Grade::Tactical);
            }
            Grade::Industrial => seen[1] += 1,
        }
    }
    assert!(seen[0] >= 6 && seen[2] >= 3, "{seen:?}");
    // The HG1700 and HG9900 inferred tactical; the study's tactical level
    // (10 deg/h) and Groves' demo (13 deg/h) sit at or above the industrial
    // threshold: inferred industrial, the less favourable grade.
    assert_eq!(tactical_inferred, seen[2] - 2, "{seen:?}");
}

/// The summary line of `examples/table_agreement` in its record:
/// (points, confident, marginal, agreeing among the confident).
fn agreement_summary(text: &str) -> Option<(usize, usize, usize, usize)> {
    let l = text
        .lines()
        .find(|l| l.contains(" confident, ") && l.contains("agreement among"))?;
    let num = |s: &str| s.trim().parse::<usize>().ok();
    let (points, rest) = l.split_once(" points: ")?;
    let (confident, rest) = rest.split_once(" confident, ")?;
    let (marginal, rest) = rest.split_once(" marginal")?;
    let (_, rest) = rest.split_once("agreement among the confident ")?;
    let (agree, _) = rest.split_once(" of ")?;
    Some((num(points)?, num(confident)?, num(marginal)?, num(agree)?))
}

#[test]
fn the_table_agreement_record_backs_the_readme_and_the_marginal_band() {
    // boundary/table-agreement.txt is the output of
    // `cargo run --release --example table_agreement 150`, kept as it
    // printed. MARGINAL_BAND and the measured spreads (boundary/rules.rs)
    // are what make a table answer "confident": the record shows no
    // confident answer disagreeing with a fresh Monte Carlo, and its counts
    // are the ones boundary/README.md quotes.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let record = std::fs::read_to_string(root.join("boundary/table-agreement.txt")).unwrap();
    let (points, confident, marginal, agree) = agreement_summary(&record).expect("a summary line");
    assert_eq!(points, 300);
    assert_eq!(confident + marginal, points);
    assert_eq!(
        agree, confident,
        "a confident table answer disagrees with the Monte Carlo"
    );
    assert!(!record.contains("disagreement:"), "a disagreement is listed");
    let readme = std::fs::read_to_string(root.join("boundary/README.md")).unwrap();
    let quoted = format!("**{points} points:** {confident} confident answers, all {agree} agreeing");
    assert!(readme.contains(&quoted), "boundary/README.md should say `{quoted}`");
    assert!(readme.contains(&format!("{marginal} marginal")), "{marginal} marginal");
}
