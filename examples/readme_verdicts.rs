//! docs/guide.md's table of the shipped sensors' verdicts, regenerated from
//! the default mode (`--mode auto`, the embedded tables with a fresh
//! Monte Carlo where they are unsure): runs the release binary on
//! `datasheets/*.yaml --array 1,4,64 --format json` and prints the
//! Markdown table, then the combined plans, as docs/guide.md carries them.
//!
//!     cargo build --release && cargo run --release --example readme_verdicts
//!
//! `-- --json FILE` reads that report instead (one made with `--verbose`,
//! whose `run.cost.elapsed_s` is the time printed), e.g. the one a timing
//! run of the same command left.
use serde_json::Value;

fn score(r: &Value) -> String {
    let v = r["verdict"].as_str().unwrap_or("?");
    let s = r["surviving_score"]
        .as_f64()
        .or(r["score"].as_f64())
        .unwrap_or(f64::NAN);
    let mut out = format!("{v} {}", imucheck::fmt::fmt_g(sig3(s)));
    if let (Some(lo), Some(hi)) = (r["score_low"].as_f64(), r["score_high"].as_f64()) {
        out.push_str(&format!(
            " ({}-{})",
            imucheck::fmt::fmt_g(sig3(lo)),
            imucheck::fmt::fmt_g(sig3(hi))
        ));
    }
    if let Some(d) = r["diverged_runs"].as_u64().filter(|&d| d > 0) {
        out.push_str(&format!(" ({d} div)"));
    }
    // The runs a Monte Carlo used where not 100 (stopped early or grown).
    if r["method"].as_str() == Some("monte-carlo")
        && let Some(n) = r["runs"].as_u64().filter(|&n| n != 100)
    {
        out.push_str(&format!(" [{n}]"));
    }
    if r["marginal"].as_bool() == Some(true) {
        out.push_str(" m");
    }
    if r["method"].as_str() == Some("table") {
        out.push_str(" t");
    }
    out
}

fn sig3(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    let p = 10f64.powi(2 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

fn main() {
    let mut files: Vec<String> = std::fs::read_dir("datasheets")
        .expect("run from the repository root")
        .map(|e| e.unwrap().path().display().to_string())
        .filter(|p| p.ends_with(".yaml"))
        .collect();
    files.sort();
    let args: Vec<String> = std::env::args().collect();
    let given = args.iter().position(|a| a == "--json").and_then(|i| args.get(i + 1));
    let (d, secs): (Value, f64) = match given {
        Some(f) => {
            let d: Value = serde_json::from_slice(&std::fs::read(f).expect("--json FILE")).expect("JSON report");
            let secs = d["run"]["cost"]["elapsed_s"].as_f64().unwrap_or(f64::NAN);
            (d, secs)
        }
        None => {
            let start = std::time::Instant::now();
            let out = std::process::Command::new("target/release/imucheck")
                .args(&files)
                .args(["--array", "1,4,64", "--format", "json", "--no-cache"])
                .output()
                .expect("build the release binary first: cargo build --release");
            let secs = start.elapsed().as_secs_f64();
            (serde_json::from_slice(&out.stdout).expect("JSON report"), secs)
        }
    };
    println!(
        "<!-- examples/readme_verdicts.rs: `imucheck datasheets/*.yaml --array 1,4,64 --format json`, mode {}, {:.0} s -->",
        d["run"]["mode"].as_str().unwrap_or("?"),
        secs
    );
    println!(
        "| sensor | car, 1 | car, 4 | car, 64 | quadcopter, 1 | quadcopter, 4 | quadcopter, 64 | headline 1 / 4 / 64 | array_needed | typical values of the figures left out (single sensor; array needed) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let sensors = d["sensors"].as_array().expect("sensors");
    let mut names: Vec<&str> = sensors.iter().filter_map(|s| s["name"].as_str()).collect();
    names.dedup();
    let mut plans = Vec::new();
    for name in names {
        let of: Vec<&Value> = sensors.iter().filter(|s| s["name"].as_str() == Some(name)).collect();
        let by = |n: u64| of.iter().find(|s| s["array"].as_u64() == Some(n)).copied();
        let cell = |n: u64, p: &str| {
            by(n)
                .and_then(|s| s["results"].as_array())
                .and_then(|rs| rs.iter().find(|r| r["profile"].as_str() == Some(p)))
                .map_or("-".to_string(), score)
        };
        let headline: Vec<String> = [1, 4, 64]
            .iter()
            .map(|&n| by(n).and_then(|s| s["verdict"].as_str()).unwrap_or("-").to_string())
            .collect();
        let single = by(1);
        let edge = |s: &Value| match (s["array_edge_low"].as_f64(), s["array_edge_high"].as_f64()) {
            (Some(lo), Some(hi)) => format!(" (edge {}-{})", lo.floor().max(1.0), hi.ceil()),
            _ => String::new(),
        };
        let needed = single
            .and_then(|s| s["array_needed"].as_u64().map(|n| format!("{n}{}", edge(s))))
            .unwrap_or_else(|| "none up to 1024".to_string());
        let typical = single
            .and_then(|s| s["typical"].as_object())
            .map_or("-".to_string(), |t| {
                // Its own tuning's scores, and where a retuning makes the
                // verdict there, "own -> retuned".
                let retuned = t["retuning"]["results"].as_array();
                let scores: Vec<String> = t["results"]
                    .as_array()
                    .map(|rs| {
                        rs.iter()
                            .enumerate()
                            .map(|(i, r)| {
                                let own = imucheck::fmt::fmt_g(sig3(r["surviving_score"].as_f64().unwrap_or(f64::NAN)));
                                let with = retuned
                                    .filter(|_| t["verdict"] != t["verdict_own_tuning"])
                                    .and_then(|v| v.get(i))
                                    .and_then(|x| x["score"].as_f64())
                                    .map_or(String::new(), |x| format!(" -> {}", imucheck::fmt::fmt_g(sig3(x))));
                                format!("{} {own}{with}", r["profile"].as_str().unwrap_or("?"))
                            })
                            .collect()
                    })
                    .unwrap_or_default();
                let verdict = if t["verdict"] != t["verdict_own_tuning"] {
                    format!("{} retuned", t["verdict"].as_str().unwrap_or("?"))
                } else {
                    t["verdict"].as_str().unwrap_or("?").to_string()
                };
                format!(
                    "{verdict} ({}): {}; {}",
                    t["grade"].as_str().unwrap_or("?"),
                    scores.join(", "),
                    t["array_needed"].as_u64().map_or("none".to_string(), |n| format!(
                        "{n}{}",
                        edge(&Value::Object(t.clone()))
                    ))
                )
            });
        println!(
            "| {name} | {} | {} | {} | {} | {} | {} | {} | {needed} | {typical} |",
            cell(1, "car"),
            cell(4, "car"),
            cell(64, "car"),
            cell(1, "quadcopter"),
            cell(4, "quadcopter"),
            cell(64, "quadcopter"),
            headline.join(" / ")
        );
        if let Some(plan) = single.and_then(|s| s["plan"].as_array()) {
            let steps: Vec<String> = plan
                .iter()
                .filter(|p| p["factor"].as_f64().is_some_and(|f| f > 1.0))
                .map(|p| {
                    format!(
                        "{} {} -> {} {}",
                        p["parameter"].as_str().unwrap_or("?"),
                        imucheck::fmt::fmt_g(p["current"].as_f64().unwrap_or(f64::NAN)),
                        imucheck::fmt::fmt_g(p["target"].as_f64().unwrap_or(f64::NAN)),
                        p["unit"].as_str().unwrap_or("")
                    )
                })
                .collect();
            let s = single.unwrap();
            let interval = match (s["plan_score_low"].as_f64(), s["plan_score_high"].as_f64()) {
                (Some(lo), Some(hi)) => format!(
                    " ({}-{})",
                    imucheck::fmt::fmt_g(sig3(lo)),
                    imucheck::fmt::fmt_g(sig3(hi))
                ),
                _ => String::new(),
            };
            plans.push(format!(
                "- {name}: {} (worst score {}{interval})",
                steps.join(", "),
                imucheck::fmt::fmt_g(sig3(s["plan_score"].as_f64().unwrap_or(f64::NAN)))
            ));
        }
    }
    // The limits with their edges, per single sensor that fails.
    println!();
    println!("Limits of the single sensors that fail (edge: where the pass/fail line lies at seed 1, 95 %):");
    for s in sensors
        .iter()
        .filter(|s| s["array"].as_u64() == Some(1) && s["verdict"] == "fail")
    {
        let limits: Vec<String> = s["advice"]
            .as_array()
            .into_iter()
            .flatten()
            .filter(|a| a["sufficient"] == true)
            .map(|a| {
                let edge = match (a["edge_low"].as_f64(), a["edge_high"].as_f64()) {
                    (Some(lo), Some(hi)) => {
                        format!(" (edge {}-{})", imucheck::fmt::fmt_g(lo), imucheck::fmt::fmt_g(hi))
                    }
                    _ => String::new(),
                };
                format!(
                    "{} {} {}{edge}",
                    a["parameter"].as_str().unwrap_or("?"),
                    imucheck::fmt::fmt_g(a["limit"].as_f64().unwrap_or(f64::NAN)),
                    a["unit"].as_str().unwrap_or("")
                )
            })
            .collect();
        if !limits.is_empty() {
            println!("- {}: {}", s["name"].as_str().unwrap_or("?"), limits.join("; "));
        }
    }
    println!();
    println!("Combined plans (single sensor):");
    for p in plans {
        println!("{p}");
    }
}
