//! A record of the answers a judge gave (what the searches saw): each
//! profile, point, how it was asked and the verdict, kept in order as
//! they are given ([`super::Ledger`], [`super::MonteCarloJudge::record`]).

use super::Judgement;
use crate::mc::point::ErrorSds;

/// How the searches asked for an answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Asked {
    /// A search step's ([`Judge::search`]: a table's best guess where it
    /// is unsure).
    Search,
    /// A verdict ([`Judge::judge`]).
    Verdict,
    /// A verdict grown where its interval held 2 ([`Judge::decide`]).
    Decided,
}

/// One answer given.
#[derive(Clone, Debug)]
pub struct Entry {
    pub profile: String,
    pub sds: ErrorSds,
    pub asked: Asked,
    pub judgement: Judgement,
}

/// One rung of a ladder along one parameter: the multiplier of the
/// parameter from the point the ladder runs through, and the answer
/// judged there on `profile` (the most settled one where it was asked
/// more than once).
#[derive(Clone, Debug)]
pub struct Rung {
    pub profile: String,
    pub k: f64,
    pub asked: Asked,
    pub judgement: Judgement,
}

/// A record of answers, shared between a [`Ledger`] and the Monte Carlo
/// judge under it ([`MonteCarloJudge::record`]).
pub type Record = std::sync::Arc<std::sync::Mutex<Vec<Entry>>>;

/// Add an answer to `record`, where there is one.
pub fn keep(record: Option<&Record>, profile: &str, sds: &ErrorSds, asked: Asked, judgement: &Judgement) {
    if let Some(Ok(mut e)) = record.map(|r| r.lock()) {
        e.push(Entry {
            profile: profile.to_string(),
            sds: *sds,
            asked,
            judgement: judgement.clone(),
        });
    }
}
