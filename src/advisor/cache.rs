//! A result cache on disk: Monte Carlo verdicts already computed, read
//! back instead of simulated again, across processes (interface.md "The
//! result cache").
//!
//! An entry is keyed by everything its result depends on: the engine
//! (a hash of the crate's sources at build time, so any change of the
//! code invalidates every entry), the motion (a built-in's name, a user
//! motion's fingerprint), the filter, the tuning, every figure, the seed
//! and the run schedule ([`super::judge`]'s point key). One file per
//! entry, named by a hash of its key, holding the key itself, the value
//! (every float as its bits: read back exactly, so a report is
//! byte-identical with and without the cache) and a checksum of both. A
//! file that does not parse, whose checksum or key does not match, is
//! ignored (and overwritten when the point is simulated again): never
//! trusted. Written to a temporary file and renamed into place, so two
//! checks running at once each see a whole entry or none. Bounded in
//! size: past the bound the least recently used entries are removed.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The engine revision: FNV-1a 64 of every source file (build.rs).
pub const ENGINE: &str = env!("IMUCHECK_ENGINE");

/// The entry format's first line.
const MAGIC: &str = "imucheck-cache 1";

/// The size bound when `IMUCHECK_CACHE_MAX_MB` is not set: about 200,000
/// entries of 0.5 kB. Engineering choice (interface.md).
pub const DEFAULT_MAX_BYTES: u64 = 100 << 20;

/// Trimmed to this fraction of the bound when over it, so that trimming
/// is rare. Engineering choice.
const TRIM_TO: f64 = 0.8;

/// Entries a process writes before it first lists the folder to learn
/// its size (a listing of 200,000 entries takes a few tenths of a
/// second: a small check should not pay it, and overshoots the bound by
/// at most this many entries, trimmed by the next large one); from then
/// on the size is tracked as written. Engineering choice.
const CHECK_AFTER: u64 = 256;

/// The cache folder and its bound.
#[derive(Debug)]
pub struct DiskCache {
    dir: PathBuf,
    max_bytes: u64,
    writes: AtomicU64,
    /// The folder's size as last listed plus what this process wrote
    /// since (an overestimate where entries were overwritten).
    size: std::sync::Mutex<Option<u64>>,
    /// Entries read back and entries written, this process.
    hits: AtomicU64,
    stored: AtomicU64,
    /// Entries found damaged (ignored) this process.
    damaged: AtomicU64,
}

/// Where the cache lives: `$IMUCHECK_CACHE_DIR`, else
/// `$XDG_CACHE_HOME/imucheck`, else `~/.cache/imucheck`; None where
/// `IMUCHECK_CACHE=off` or no home is known. An `IMUCHECK_CACHE` that is
/// neither on nor off is an error for the caller to report.
pub fn default_dir() -> Result<Option<PathBuf>, String> {
    match std::env::var("IMUCHECK_CACHE").map(|v| v.trim().to_ascii_lowercase()) {
        Ok(v) if ["off", "0", "no", "false"].contains(&v.as_str()) => return Ok(None),
        Ok(v) if !["", "on", "1", "yes", "true"].contains(&v.as_str()) => {
            return Err(format!("IMUCHECK_CACHE is `{v}`; allowed: on or off"));
        }
        _ => {}
    }
    let nonempty = |k: &str| std::env::var_os(k).filter(|v| !v.is_empty()).map(PathBuf::from);
    Ok(nonempty("IMUCHECK_CACHE_DIR")
        .or_else(|| nonempty("XDG_CACHE_HOME").map(|d| d.join("imucheck")))
        .or_else(|| nonempty("HOME").map(|d| d.join(".cache").join("imucheck"))))
}

/// The size bound: `IMUCHECK_CACHE_MAX_MB` (a number of megabytes), else
/// [`DEFAULT_MAX_BYTES`]; an unreadable value is an error for the caller
/// to report.
pub fn max_bytes() -> Result<u64, String> {
    match std::env::var("IMUCHECK_CACHE_MAX_MB") {
        Err(_) => Ok(DEFAULT_MAX_BYTES),
        Ok(v) => match v.trim().parse::<f64>() {
            Ok(mb) if mb.is_finite() && mb >= 0.0 => Ok((mb * (1 << 20) as f64) as u64),
            _ => Err(format!(
                "IMUCHECK_CACHE_MAX_MB is `{v}`; allowed: a size in megabytes, e.g. 100"
            )),
        },
    }
}

fn fnv(bytes: &[u8]) -> u64 {
    crate::boundary::table::checksum(bytes)
}

/// The text of an entry: magic, key, value, checksum of the three.
fn entry_text(key: &str, value: &str) -> String {
    let body = format!("{MAGIC}\nkey {key}\nvalue {value}\n");
    format!("{body}check {:016x}\n", fnv(body.as_bytes()))
}

/// The value of an entry's text, where it is whole and for `key`.
fn read_entry<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    let (body, check) = text.rsplit_once("check ")?;
    if u64::from_str_radix(check.trim_end_matches('\n'), 16).ok()? != fnv(body.as_bytes()) {
        return None;
    }
    let mut lines = body.lines();
    if lines.next()? != MAGIC || lines.next()?.strip_prefix("key ")? != key {
        return None;
    }
    lines.next()?.strip_prefix("value ")
}

/// The size and count of a cache's entries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    pub entries: u64,
    pub bytes: u64,
}

impl DiskCache {
    /// The cache in `dir` (created when first written), bounded to
    /// `max_bytes`.
    pub fn new(dir: &Path, max_bytes: u64) -> DiskCache {
        DiskCache {
            dir: dir.to_path_buf(),
            max_bytes,
            writes: AtomicU64::new(0),
            size: std::sync::Mutex::new(None),
            hits: AtomicU64::new(0),
            stored: AtomicU64::new(0),
            damaged: AtomicU64::new(0),
        }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// This process's (entries read back, written, found damaged).
    pub fn traffic(&self) -> (u64, u64, u64) {
        let get = |n: &AtomicU64| n.load(Ordering::Relaxed);
        (get(&self.hits), get(&self.stored), get(&self.damaged))
    }

    /// The entries' folder (one per entry format).
    fn entries(&self) -> PathBuf {
        self.dir.join("v1")
    }

    fn path(&self, key: &str) -> PathBuf {
        let h = format!("{:016x}", fnv(key.as_bytes()));
        self.entries().join(&h[..2]).join(h)
    }

    /// The value stored for `key` (one line of text), if its entry is
    /// whole and `valid` reads it. Reading marks it recently used.
    pub fn get<T>(&self, key: &str, valid: impl Fn(&str) -> Option<T>) -> Option<T> {
        let path = self.path(key);
        let text = std::fs::read_to_string(&path).ok()?;
        match read_entry(&text, key).and_then(valid) {
            Some(v) => {
                self.hits.fetch_add(1, Ordering::Relaxed);
                if let Ok(f) = std::fs::File::options().append(true).open(&path) {
                    let _ = f.set_modified(std::time::SystemTime::now());
                }
                Some(v)
            }
            None => {
                // Damaged, or another key with the same hash: not trusted;
                // the point is simulated and its entry written over it.
                self.damaged.fetch_add(1, Ordering::Relaxed);
                None
            }
        }
    }

    /// Store `value` (one line of text) for `key`, atomically: a
    /// temporary file renamed into place. Errors are ignored: a cache that
    /// cannot be written is a cache that does not help, not a failed
    /// check.
    pub fn put(&self, key: &str, value: &str) {
        debug_assert!(!value.contains('\n'));
        let path = self.path(key);
        let Some(folder) = path.parent() else {
            return;
        };
        if std::fs::create_dir_all(folder).is_err() {
            return;
        }
        static NEXT: AtomicU64 = AtomicU64::new(0);
        let tmp = folder.join(format!(
            ".tmp-{}-{}",
            std::process::id(),
            NEXT.fetch_add(1, Ordering::Relaxed)
        ));
        let text = entry_text(key, value);
        if std::fs::write(&tmp, &text).is_ok() && std::fs::rename(&tmp, &path).is_ok() {
            self.stored.fetch_add(1, Ordering::Relaxed);
        } else {
            let _ = std::fs::remove_file(&tmp);
            return;
        }
        let written = self.writes.fetch_add(1, Ordering::Relaxed) + 1;
        if written < CHECK_AFTER {
            return;
        }
        let Ok(mut size) = self.size.lock() else {
            return;
        };
        let known = match *size {
            Some(s) => s + text.len() as u64,
            None => self.stats().bytes,
        };
        *size = Some(if known > self.max_bytes {
            self.trim_listed().1
        } else {
            known
        });
    }

    /// Every entry file with its size and last use.
    fn files(&self) -> Vec<(PathBuf, u64, std::time::SystemTime)> {
        let mut out = Vec::new();
        let Ok(folders) = std::fs::read_dir(self.entries()) else {
            return out;
        };
        for folder in folders.flatten() {
            let Ok(files) = std::fs::read_dir(folder.path()) else {
                continue;
            };
            for f in files.flatten() {
                if let Some(m) = f.metadata().ok().filter(|m| m.is_file()) {
                    let used = m.modified().unwrap_or(std::time::UNIX_EPOCH);
                    out.push((f.path(), m.len(), used));
                }
            }
        }
        out
    }

    /// The entries' count and size.
    pub fn stats(&self) -> Stats {
        let files = self.files();
        Stats {
            entries: files.len() as u64,
            bytes: files.iter().map(|f| f.1).sum(),
        }
    }

    /// Over the bound: the least recently used entries removed until the
    /// rest fill [`TRIM_TO`] of it. Returns the entries removed.
    pub fn trim(&self) -> u64 {
        self.trim_listed().0
    }

    /// [`DiskCache::trim`], and the size left.
    fn trim_listed(&self) -> (u64, u64) {
        let mut files = self.files();
        let mut total: u64 = files.iter().map(|f| f.1).sum();
        if total <= self.max_bytes {
            return (0, total);
        }
        files.sort_by_key(|f| f.2);
        let goal = (self.max_bytes as f64 * TRIM_TO) as u64;
        let mut removed = 0;
        for (path, len, _) in files {
            if total <= goal {
                break;
            }
            if std::fs::remove_file(&path).is_ok() {
                total -= len;
                removed += 1;
            }
        }
        (removed, total)
    }

    /// Remove every entry (`imucheck cache clear`). Returns how many.
    pub fn clear(&self) -> std::io::Result<u64> {
        let n = self.files().len() as u64;
        match std::fs::remove_dir_all(self.entries()) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(e),
            _ => Ok(n),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const VALUE: &str = "1 3ff3c0ca428c59fb - 32 some words";

    #[test]
    fn an_entry_reads_back_whole_and_a_damaged_one_not_at_all() {
        let text = entry_text("k1", VALUE);
        assert_eq!(read_entry(&text, "k1"), Some(VALUE));
        // Another key with the same file: not its entry.
        assert!(read_entry(&text, "k2").is_none());
        // Any byte changed, or the file cut short: not trusted.
        for at in [0, text.len() / 3, text.len() / 2, text.len() - 3] {
            let mut b = text.clone().into_bytes();
            b[at] = if b[at] == b'0' { b'1' } else { b'0' };
            assert!(read_entry(&String::from_utf8_lossy(&b), "k1").is_none(), "byte {at}");
        }
        assert!(read_entry(&text[..text.len() - 5], "k1").is_none());
    }

    #[test]
    fn the_least_recently_used_go_first_past_the_bound() {
        let dir = std::env::temp_dir().join(format!("imucheck-cache-unit-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let read = |v: &str| Some(v.to_string());
        let one = entry_text("key 10", VALUE).len() as u64;
        // Room for ten entries and a half.
        let cache = DiskCache::new(&dir, 10 * one + one / 2);
        let hour_ago = std::time::SystemTime::now() - std::time::Duration::from_secs(3600);
        for i in 10..22 {
            let key = format!("key {i}");
            cache.put(&key, VALUE);
            // Entries 10-15 last used an hour ago, 10 first.
            if i < 16 {
                let f = std::fs::File::options().append(true).open(cache.path(&key)).unwrap();
                f.set_modified(hour_ago + std::time::Duration::from_secs(i)).unwrap();
            }
        }
        // Reading entry 10 makes it recent again.
        assert!(cache.get("key 10", read).is_some());
        assert_eq!(cache.stats().entries, 12);
        // Over the bound: down to 80 % of it, 8 entries, the four least
        // recently used removed.
        assert_eq!(cache.trim(), 4);
        assert_eq!(cache.stats().entries, 8);
        for i in 11..15 {
            assert!(cache.get(&format!("key {i}"), read).is_none(), "key {i} stays");
        }
        for i in [10, 15, 16, 21] {
            assert!(cache.get(&format!("key {i}"), read).is_some(), "key {i} goes");
        }
        assert_eq!(cache.clear().unwrap(), 8);
        assert_eq!(cache.stats().entries, 0);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn writing_past_the_bound_trims_as_it_goes() {
        let dir = std::env::temp_dir().join(format!("imucheck-cache-bound-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let one = entry_text("key 100", VALUE).len() as u64;
        let cache = DiskCache::new(&dir, 20 * one);
        for i in 100..(100 + CHECK_AFTER + 50) {
            cache.put(&format!("key {i}"), VALUE);
        }
        let s = cache.stats();
        assert!(s.bytes <= 20 * one, "{s:?}");
        // Trimmed to 80 % of the bound at most each time, then filled again
        // (which of equally old entries goes depends on the file system).
        assert!(s.entries >= 16, "{s:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
