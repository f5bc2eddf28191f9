//! Re-running the `imucheck simulate` commands the reports print (JSON
//! `rerun`, a retuning's `simulate`): split as a POSIX shell would, run
//! from the repository root, the JSON it prints.

pub use crate::advice::checker::shell_words;

/// Run `cmd` (an `imucheck ...` line as a report prints it) with
/// `--format json` and read what it prints.
pub fn rerun_json(cmd: &str) -> serde_json::Value {
    let words = shell_words(cmd);
    assert_eq!(words.first().map(String::as_str), Some("imucheck"), "{cmd}");
    let out = crate::imucheck()
        .args(&words[1..])
        .args(["--format", "json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{cmd}: {e}: {}", String::from_utf8_lossy(&out.stderr)))
}
