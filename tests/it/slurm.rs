//! The Slurm recipe shipped as a script (boundary/slurm/table.sh), run
//! here as Slurm would run it: `bash -n` reads it; its `shard` step with
//! `SLURM_ARRAY_TASK_ID`/`SLURM_ARRAY_TASK_COUNT` set, once per task, and
//! its `merge` step then give the same bytes as one process building the
//! table; its `submit` step, with a stand-in `sbatch` that records what
//! it is asked, submits the array and a merge job depending on it.
//! (.ci/run also runs shellcheck on it.)

use std::path::{Path, PathBuf};
use std::process::Command;

fn script() -> PathBuf {
    crate::advisor::root().join("boundary/slurm/table.sh")
}

/// A folder of its own for this test.
fn folder(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("imucheck-slurm-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The PATH with the binary under test first (and `extra` before it).
fn path_with(extra: Option<&Path>) -> String {
    let bin = Path::new(env!("CARGO_BIN_EXE_imucheck"))
        .parent()
        .unwrap()
        .display()
        .to_string();
    let mut p = format!("{bin}:{}", std::env::var("PATH").unwrap_or_default());
    if let Some(e) = extra {
        p = format!("{}:{p}", e.display());
    }
    p
}

/// Run the script in `dir` with `env` and `args`: (status, stdout, stderr).
fn run(dir: &Path, env: &[(&str, String)], args: &[&str], extra_path: Option<&Path>) -> (i32, String, String) {
    let mut c = Command::new("bash");
    c.arg(script()).args(args).current_dir(dir);
    c.env("PATH", path_with(extra_path)).env("IMUCHECK_CACHE", "off");
    for (k, v) in env {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn the_slurm_script_reads_and_its_steps_build_the_table_a_single_process_builds() {
    let o = Command::new("bash").arg("-n").arg(script()).output().unwrap();
    assert!(o.status.success(), "bash -n: {}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(script()).unwrap();
    assert!(text.starts_with("#!/bin/bash\n"), "sbatch needs the #! line");
    for directive in [
        "#SBATCH --cpus-per-task=",
        "#SBATCH --time=",
        "RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK",
    ] {
        assert!(text.contains(directive), "{directive}");
    }
    let dir = folder("build");
    let robot = std::fs::read_to_string(crate::advisor::root().join("tests/data/motions/delivery-robot.yaml")).unwrap();
    std::fs::write(dir.join("robot.yaml"), robot).unwrap();
    std::fs::write(
        dir.join("robot.grid"),
        "# grid accel_ho: 0\n# grid gyro_ho: 0\n# grid accel_noise_ug_rthz: 100\n# grid gyro_noise_deg_rth: 0.01\n# grid accel_bias_mg: 1 100\n# grid gyro_bias_deg_h: 10 1000 30000\n",
    )
    .unwrap();
    let opts = ["--grid", "robot.grid"];
    // Three array tasks, as Slurm runs them (in any order: last first).
    for k in [3, 1, 2] {
        let env = [
            ("SLURM_ARRAY_TASK_ID", k.to_string()),
            ("SLURM_ARRAY_TASK_COUNT", "3".to_string()),
            ("SLURM_CPUS_PER_TASK", "1".to_string()),
        ];
        let (code, _, err) = run(
            &dir,
            &env,
            &[&["shard", "robot.yaml", "robot.tsv", "3"][..], &opts].concat(),
            None,
        );
        assert_eq!(code, 0, "task {k}: {err}");
        assert!(err.contains(&format!("(shard {k}/3;")), "task {k}: {err}");
    }
    let (code, _, err) = run(
        &dir,
        &[],
        &[&["merge", "robot.yaml", "robot.tsv", "3"][..], &opts].concat(),
        None,
    );
    assert_eq!(code, 0, "merge: {err}");
    // Run again (a requeued merge job): the merge is done, the refinement
    // resumed, nothing changes.
    let merged = std::fs::read(dir.join("robot.tsv")).unwrap();
    let (code, _, err) = run(
        &dir,
        &[],
        &[&["merge", "robot.yaml", "robot.tsv", "3"][..], &opts].concat(),
        None,
    );
    assert_eq!(code, 0, "merge again: {err}");
    assert_eq!(std::fs::read(dir.join("robot.tsv")).unwrap(), merged);
    // One process, the same bytes.
    let single = crate::imucheck()
        .current_dir(&dir)
        .args([
            "boundary",
            "build",
            "--profile",
            "robot.yaml",
            "--grid",
            "robot.grid",
            "--out",
            "single.tsv",
        ])
        .output()
        .unwrap();
    assert!(single.status.success(), "{}", String::from_utf8_lossy(&single.stderr));
    assert_eq!(
        merged,
        std::fs::read(dir.join("single.tsv")).unwrap(),
        "sharded = single"
    );
    // A shard step outside an array is refused, saying why.
    let (code, _, err) = run(&dir, &[], &["shard", "robot.yaml", "x.tsv", "3"], None);
    assert_ne!(code, 0);
    assert!(err.contains("job array"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_slurm_script_submits_the_array_and_a_merge_job_that_waits_for_it() {
    let dir = folder("submit");
    let fake = dir.join("bin");
    std::fs::create_dir_all(&fake).unwrap();
    // A stand-in sbatch: records each call's arguments, answers a job id.
    std::fs::write(
        fake.join("sbatch"),
        "#!/bin/bash\necho \"$*\" >> \"$SBATCH_LOG\"\nn=$(wc -l < \"$SBATCH_LOG\")\necho \"$((1000 + n));cluster\"\n",
    )
    .unwrap();
    Command::new("chmod")
        .arg("+x")
        .arg(fake.join("sbatch"))
        .status()
        .unwrap();
    let log = dir.join("sbatch.log");
    let env = [("SBATCH_LOG", log.display().to_string())];
    let (code, out, err) = run(
        &dir,
        &env,
        &["submit", "my-robot.yaml", "my-robot.tsv", "32", "--filter", "sf"],
        Some(&fake),
    );
    assert_eq!(code, 0, "{err}");
    let calls: Vec<String> = std::fs::read_to_string(&log)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(calls.len(), 2, "{calls:?}");
    let s = script().display().to_string();
    assert_eq!(
        calls[0],
        format!("--parsable --array=1-32 {s} shard my-robot.yaml my-robot.tsv 32 --filter sf")
    );
    assert!(
        calls[1].starts_with("--parsable --dependency=afterok:1001 --time=04:00:00 --job-name=imucheck-table-merge")
            && calls[1].ends_with(&format!("{s} merge my-robot.yaml my-robot.tsv 32 --filter sf")),
        "{}",
        calls[1]
    );
    assert!(
        out.contains("job array 1001 (32 tasks)") && out.contains("job 1002"),
        "{out}"
    );
    // A shard count that is not one is refused with exit status 2.
    let (code, _, err) = run(&dir, &env, &["submit", "my-robot.yaml", "t.tsv", "many"], Some(&fake));
    assert_eq!(code, 2);
    assert!(err.contains("SHARDS is `many`"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
