//! `imucheck cache stats|clear`, and the result cache every check opens
//! (interface.md "The result cache").

use std::path::Path;

use super::output::Status;
use crate::error::{Error, Result};

/// `imucheck cache ...`.
#[derive(Clone, Copy, Debug, clap::ValueEnum, PartialEq, Eq)]
pub enum CacheAction {
    /// Where the cache is, its entries and size, and its bound.
    Stats,
    /// Remove every entry.
    Clear,
}

/// The result cache of this environment (interface.md "The result
/// cache"), or None where it is off; an unreadable size bound is an
/// error.
pub fn open_cache() -> Result<Option<std::sync::Arc<crate::advisor::cache::DiskCache>>> {
    let env = |e: String| Error::new("<environment>", e);
    let max = crate::advisor::cache::max_bytes().map_err(env)?;
    Ok(crate::advisor::cache::default_dir()
        .map_err(env)?
        .map(|d| std::sync::Arc::new(crate::advisor::cache::DiskCache::new(&d, max))))
}

pub fn cmd_cache(action: CacheAction) -> Result<Status> {
    let Some(cache) = open_cache()? else {
        crate::outln!("the result cache is off (IMUCHECK_CACHE=off, or no home folder known)");
        return Ok(0);
    };
    let dir = cache.dir().display().to_string();
    match action {
        CacheAction::Stats => {
            let s = cache.stats();
            crate::outln!("folder   {dir}");
            crate::outln!("entries  {}", s.entries);
            crate::outln!("size     {:.1} MB", s.bytes as f64 / (1 << 20) as f64);
            crate::outln!(
                "bound    {:.1} MB (IMUCHECK_CACHE_MAX_MB; the least recently used go first)",
                crate::advisor::cache::max_bytes().unwrap_or(0) as f64 / (1 << 20) as f64
            );
            crate::outln!("engine   {}", crate::advisor::cache::ENGINE);
        }
        CacheAction::Clear => {
            let n = cache.clear().map_err(|e| Error::io(Path::new(&dir), &e))?;
            crate::outln!("removed {n} entries from {dir}");
        }
    }
    Ok(0)
}
