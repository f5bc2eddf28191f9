//! Re-running the `imucheck simulate` commands the reports print (JSON
//! `rerun`, a retuning's `simulate`): split as a POSIX shell would, run
//! from the repository root, the JSON it prints.

use std::process::Command;

/// Split a command line as a POSIX shell would for single-quoted words.
pub fn shell_words(cmd: &str) -> Vec<String> {
    let (mut words, mut cur, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    for c in cmd.chars() {
        match c {
            '\'' => {
                quoted = !quoted;
                any = true;
            }
            ' ' if !quoted => {
                if any {
                    words.push(std::mem::take(&mut cur));
                    any = false;
                }
            }
            c => {
                cur.push(c);
                any = true;
            }
        }
    }
    if any {
        words.push(cur);
    }
    words
}

/// Run `cmd` (an `imucheck ...` line as a report prints it) with
/// `--format json` and read what it prints.
pub fn rerun_json(cmd: &str) -> serde_json::Value {
    let words = shell_words(cmd);
    assert_eq!(words.first().map(String::as_str), Some("imucheck"), "{cmd}");
    let out = Command::new(env!("CARGO_BIN_EXE_imucheck"))
        .args(&words[1..])
        .args(["--format", "json"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("{cmd}: {e}: {}", String::from_utf8_lossy(&out.stderr)))
}
