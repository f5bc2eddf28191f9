//! The shipped tables, compiled into the binary (`boundary/*.tsv`), so a
//! check answers from them without files beside it. They are read at each
//! run (tens of milliseconds) and only when a check can use them.

use std::path::Path;

use super::lookup::Table;
#[cfg(test)]
use super::table::parse_table;
use super::table::{Depth, parse_table_at};
use crate::error::Result;

/// The table text of a built-in profile, as committed.
pub fn text(profile: &str) -> Option<&'static str> {
    match profile {
        "car" => Some(include_str!("../../boundary/car.tsv")),
        "quadcopter" => Some(include_str!("../../boundary/quadcopter.tsv")),
        _ => None,
    }
}

/// The embedded table of `profile`, read against the shipped spec.
pub fn table(profile: &str) -> Result<Option<Table>> {
    let (Some(text), Ok(spec)) = (text(profile), super::table_spec(profile)) else {
        return Ok(None);
    };
    let path = format!("<embedded boundary/{profile}.tsv>");
    let file = parse_table_at(text, Path::new(&path), &spec, Depth::Index)?;
    let mut t = Table::indexed(spec, text, &file);
    t.origin = format!("embedded boundary/{profile}.tsv");
    Ok(Some(t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_embedded_row_parses_and_reads_the_same_lazily() {
        // The lazy reader trusts the embedded text: here it is read in
        // full, every cell checked, and each row compared with the one
        // the lazy reader gives.
        for profile in ["car", "quadcopter"] {
            let spec = crate::boundary::table_spec(profile).unwrap();
            let full = parse_table(text(profile).unwrap(), Path::new(profile), &spec).unwrap();
            let lazy = table(profile).unwrap().unwrap();
            assert_eq!(lazy.coverage().0, full.rows.len(), "{profile}");
            for r in &full.rows {
                assert_eq!(lazy.row(r.index), Some(r), "{profile} point {}", r.index);
            }
            let eager = Table::new(spec, full.clone());
            for &lower in full
                .refined
                .iter()
                .map(|r| &r.row.index)
                .collect::<std::collections::BTreeSet<_>>()
            {
                assert_eq!(lazy.ladder(lower), eager.ladder(lower), "{profile} rungs above {lower}");
            }
        }
    }
}
