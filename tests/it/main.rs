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
