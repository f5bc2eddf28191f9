//! Every report consistent with itself, on random datasheets
//! (docs/method.md §5 "What a report promises"): generates plausible
//! datasheets (tests/support/advice_invariants.rs), runs the real binary
//! on each and counts, per invariant, the sensors whose report breaks it.
//! One JSON line per sensor is appended to `OUT/results.jsonl` as it
//! finishes, so a killed run resumes where it stopped.
//!
//!     cargo build --release
//!     cargo run --release --example advice_invariants -- \
//!         --bin target/release/imucheck --out docs/advice-invariants/both --count 300 [--motion both]
//!     cargo run --release --example advice_invariants -- --summary docs/advice-invariants/*/results.jsonl
//!
//! `--motion` is `both` (the study's two), `robot`, `fixed-wing` or `user`
//! (a delivery robot's motion script); `--filters-every K` runs `--filter
//! all` on every K-th sensor (minutes each; 0: never); `--seed` draws
//! another set of sensors; `--plain` writes no sigma beside a figure (a
//! set a build without that syntax reads too); `--only N,N` checks those
//! sensors of the set alone; `--label L` writes L (the build checked) on
//! every result.
#[path = "../tests/support/advice_invariants.rs"]
#[allow(dead_code)]
mod checker;

use checker::{Checker, Generator, INVARIANTS};
use rand::SeedableRng;
use std::io::Write;
use std::path::PathBuf;

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1).cloned())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(i) = args.iter().position(|a| a == "--summary") {
        summary(&args[i + 1..]);
        return;
    }
    let bin = PathBuf::from(arg(&args, "--bin").unwrap_or_else(|| "target/release/imucheck".into()));
    let out = PathBuf::from(arg(&args, "--out").expect("--out DIR"));
    let count: usize = arg(&args, "--count").map_or(300, |s| s.parse().expect("--count N"));
    let seed: u64 = arg(&args, "--seed").map_or(1, |s| s.parse().expect("--seed S"));
    let motion = arg(&args, "--motion").unwrap_or_else(|| "both".into());
    // `--only 11,20`: those sensors of the set alone.
    let only: Option<Vec<usize>> =
        arg(&args, "--only").map(|s| s.split(',').map(|x| x.trim().parse().expect("--only N,N")).collect());
    // `--label L`: written on every result (the build checked, e.g. its
    // commit), so results of several builds in one file stay apart.
    let label = arg(&args, "--label");
    let filters_every: usize = arg(&args, "--filters-every").map_or(10, |s| s.parse().expect("--filters-every K"));
    std::fs::create_dir_all(&out).expect("create --out");
    let results = out.join("results.jsonl");
    // The datasheets and motions it writes go to a scratch folder; only
    // the results are kept (each sensor is drawn again from its seed).
    let scratch = std::env::temp_dir().join(format!("imucheck-invariants-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).expect("create a scratch folder");
    let done: std::collections::BTreeSet<usize> = std::fs::read_to_string(&results)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| v["index"].as_u64().map(|i| i as usize))
        .collect();
    let profiles = match motion.as_str() {
        "both" => vec![],
        "user" => vec![checker::user_motion(&scratch).display().to_string()],
        m => vec![m.to_string()],
    };
    let mut generator = Generator::new(seed);
    // `--plain`: no sigma beside a figure (what a build before that
    // syntax reads too, for counts before and after on the same sensors).
    generator.printed_syntax = !args.iter().any(|a| a == "--plain");
    let mut better_rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed);
    for index in 0..count {
        // Drawn in order whatever is resumed: sensor `index` is the same.
        let sheet = generator.sheet(index);
        let better = sheet.better(&mut better_rng);
        if args.iter().any(|a| a == "--print") {
            println!("# sensor {index}\n{}", sheet.yaml());
            continue;
        }
        if only.as_ref().is_some_and(|o| !o.contains(&index)) || done.contains(&index) {
            continue;
        }
        let checker = Checker {
            bin: bin.clone(),
            dir: scratch.clone(),
            profiles: profiles.clone(),
            check_opts: vec![],
            runs: Default::default(),
            filters: filters_every > 0 && index % filters_every == 0,
            table: motion == "both",
            log: false,
            sims: Default::default(),
        };
        let o = checker.check(&sheet, &better);
        let line = serde_json::json!({
            "index": index,
            "motion": motion,
            "grade": sheet.grade,
            "status": o.status,
            "headline": o.headline,
            "refused": o.refused,
            "violations": o.violations.iter().map(|v| format!("{}: {}", v.invariant, v.what)).collect::<Vec<_>>(),
            "own_tuning_nonmonotone": o.own_tuning_nonmonotone,
            "filters": checker.filters,
            "seconds": (o.seconds * 10.0).round() / 10.0,
            "simulations": o.sims,
            "label": label,
        });
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&results)
            .expect("open results");
        writeln!(f, "{line}").expect("write a result");
        eprintln!(
            "{index}: {} exit {} {:.0} s, {} violation(s){}",
            sheet.grade,
            o.status,
            o.seconds,
            o.violations.len(),
            o.violations
                .iter()
                .map(|v| format!("\n    {}: {}", v.invariant, v.what))
                .collect::<String>()
        );
    }
}

/// Per invariant and motion: sensors checked, sensors breaking it.
fn summary(files: &[String]) {
    let mut by_motion: std::collections::BTreeMap<String, (usize, usize, usize, [usize; 8], usize)> =
        Default::default();
    for f in files {
        for l in std::fs::read_to_string(f).unwrap_or_default().lines() {
            let Ok(v) = serde_json::from_str::<serde_json::Value>(l) else {
                continue;
            };
            let m = by_motion
                .entry(v["motion"].as_str().unwrap_or("?").to_string())
                .or_default();
            m.0 += 1;
            if !v["refused"].is_null() {
                m.1 += 1;
            }
            if v["filters"] == true {
                m.2 += 1;
            }
            let vs: Vec<String> = v["violations"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|x| x.as_str().map(String::from))
                .collect();
            for (k, (c, _)) in INVARIANTS.iter().enumerate() {
                if vs.iter().any(|x| x.starts_with(&format!("{c}:"))) {
                    m.3[k] += 1;
                }
            }
            if v["own_tuning_nonmonotone"] == true {
                m.4 += 1;
            }
        }
    }
    println!(
        "| motion | sensors | refused (exit 2) | {} | own tuning non-monotone (data) |",
        INVARIANTS
            .iter()
            .map(|(c, _)| format!("({c})"))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    println!("|---|---|---|{}---|", "---|".repeat(INVARIANTS.len()));
    for (m, (n, refused, filters, counts, own)) in &by_motion {
        println!(
            "| {m} | {n} | {refused} | {} | {own} |",
            counts
                .iter()
                .enumerate()
                .map(|(k, c)| if k == 2 {
                    format!("{c} of {filters}")
                } else {
                    c.to_string()
                })
                .collect::<Vec<_>>()
                .join(" | ")
        );
    }
    for (c, what) in INVARIANTS {
        println!("({c}) {what}");
    }
}
