//! Build script: sets the cfgs that mark tests `#[ignore]` with the reason
//! where what they need is missing, so that `cargo test` counts them as
//! ignored instead of passing them silently: `groves_profiles` when
//! Groves' truth profiles (`Profile_1.csv`, `Profile_2.csv`, from his code
//! release, not shipped) are found (tests/oracle/README.md),
//! `several_simd_copies` where the kernels have a copy beside the portable
//! one, `chromium` where a headless browser is installed ([`chromium`]).
//! It also sets `IMUCHECK_ENGINE`, the code's revision ([`engine_revision`]).
//!
//! The profiles are looked for, in order: `$IMUCHECK_PROFILES`, `$IMUCHECK_ORACLE/profiles`,
//! `../shared/oracle/profiles` beside the checkout (the same places as
//! `tests/it/oracle.rs`). Cargo reruns this script when either variable
//! changes or a profile it found changes or goes; a folder that appears
//! later is noticed by setting `IMUCHECK_PROFILES` (or `touch build.rs`):
//! watching the checkout's parent would make Cargo scan it on every build.
//! Two checkouts building into one target folder share this script's
//! output (Cargo's hash for it leaves the path out): the one that ran it
//! last decides, and `the_profiles_found_at_build_time_are_the_ones_found_now`
//! fails, saying to `touch build.rs`, where that is the wrong one.

use std::path::PathBuf;

const PROFILES: [&str; 2] = ["Profile_1.csv", "Profile_2.csv"];

fn main() {
    println!("cargo::rustc-check-cfg=cfg(groves_profiles)");
    println!("cargo::rustc-check-cfg=cfg(several_simd_copies)");
    println!("cargo::rustc-check-cfg=cfg(chromium)");
    println!("cargo::rerun-if-env-changed=IMUCHECK_CHROMIUM");
    if let Some(c) = chromium() {
        println!("cargo::rerun-if-changed={}", c.display());
        println!("cargo::rustc-cfg=chromium");
    }
    if several_simd_copies() {
        println!("cargo::rustc-cfg=several_simd_copies");
    }
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-env-changed=IMUCHECK_PROFILES");
    println!("cargo::rerun-if-env-changed=IMUCHECK_ORACLE");
    engine_revision();
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let candidates = [
        std::env::var_os("IMUCHECK_PROFILES").map(PathBuf::from),
        std::env::var_os("IMUCHECK_ORACLE").map(|d| PathBuf::from(d).join("profiles")),
        Some(manifest.join("../shared/oracle/profiles")),
    ];
    let found = candidates
        .into_iter()
        .flatten()
        .find(|d| PROFILES.iter().all(|f| d.join(f).is_file()));
    if let Some(dir) = found {
        for f in PROFILES {
            println!("cargo::rerun-if-changed={}", dir.join(f).display());
        }
        println!("cargo::rustc-cfg=groves_profiles");
    }
}

/// The headless browser the review page's tests render in:
/// `$IMUCHECK_CHROMIUM`, else Debian's `/usr/bin/chromium` (the package
/// `.ci/run` installs). Where there is none, those tests are ignored with
/// that reason and counted (tests/it/browser.rs); a browser installed
/// later is noticed by `touch build.rs` (watching /usr/bin would make
/// Cargo scan it on every build).
fn chromium() -> Option<PathBuf> {
    std::env::var_os("IMUCHECK_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| Some(PathBuf::from("/usr/bin/chromium")))
        .filter(|p| p.is_file())
}

/// Whether the machine building (and, built for itself, running the
/// tests) has a copy of the kernels beside the portable one (AVX2 with
/// FMA on x86_64, as `sim::lanes::Simd::available` picks): the tests that
/// compare copies are ignored, with that reason and counted, where it has
/// only the portable one.
fn several_simd_copies() -> bool {
    let native = std::env::var("HOST").ok() == std::env::var("TARGET").ok();
    #[cfg(target_arch = "x86_64")]
    {
        native && std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = native;
        false
    }
}

/// `IMUCHECK_ENGINE`: FNV-1a 64 of every file under `src/` (paths and
/// contents, in path order) and of `Cargo.lock`, the revision the result
/// cache keys its entries by (src/advisor/cache.rs): any change of the
/// code or its dependencies invalidates every entry.
fn engine_revision() {
    println!("cargo::rerun-if-changed=src");
    println!("cargo::rerun-if-changed=Cargo.lock");
    fn walk(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(&p, out);
            } else {
                out.push(p);
            }
        }
    }
    let manifest = PathBuf::from(std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default());
    let mut files = Vec::new();
    walk(&manifest.join("src"), &mut files);
    files.push(manifest.join("Cargo.lock"));
    files.sort();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |bytes: &[u8]| {
        for &b in bytes {
            h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
        }
    };
    for f in &files {
        eat(f.strip_prefix(&manifest).unwrap_or(f).to_string_lossy().as_bytes());
        eat(&std::fs::read(f).unwrap_or_default());
    }
    println!("cargo::rustc-env=IMUCHECK_ENGINE={h:016x}");
}
