//! imucheck's integration tests: one binary, one module per concern.
// Oracle values are quoted to the 17 digits the oracle prints.
#![allow(clippy::excessive_precision)]

mod adaptive;
mod advice;
mod advisor;
mod bias_psd;
mod boundary;
mod browser;
mod cache;
mod cli;
mod cost;
mod datasheet_input;
mod ext_lanes;
mod filters;
mod fuzz_corpus;
mod gnss_linear;
mod hardening;
mod invariants;
mod kf_terms;
mod layers;
mod mc_reference;
mod montecarlo;
mod motion_script;
mod oracle;
mod oracle_stochastic;
mod oracle_trace;
mod oracle_units;
mod profiles;
mod readme;
mod rerun;
mod review;
mod slurm;
mod sources;
mod tuning;

/// The binary under test with the result cache off: a test sees what
/// this build computes, never a point an earlier check left behind
/// (tests/it/cache.rs turns it on in a folder of its own).
pub fn imucheck() -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_imucheck"));
    c.env("IMUCHECK_CACHE", "off");
    c
}

/// The report of `imucheck ARGS --format FORMAT`, run in the checkout
/// with `env` set; it must end with one of `check`'s statuses (0-5).
pub fn check_report(args: &[&str], format: &str, env: &[(&str, &std::ffi::OsStr)]) -> String {
    let mut c = imucheck();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .args(["--format", format]);
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("imucheck runs");
    assert!(
        matches!(out.status.code(), Some(0..=5)),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}
