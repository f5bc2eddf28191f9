//! Verdicts on one point: the [`Judge`] trait, its fresh Monte Carlo
//! implementation ([`MonteCarloJudge`]) and the boundary tables'
//! ([`TableJudge`], with a Monte Carlo where a table is unsure), so the
//! searches in [`super::search`] work on either.
//!
//! In parts: `judgement` (a verdict and what a run knows of the biases),
//! `fresh` (the trait and the Monte Carlo behind every judge), `table`
//! (the tables' judge), `key` (what a verdict depends on), `cache_text`
//! (a verdict as the result cache stores it), `record` (the answers a judge
//! gave) and `ledger` (a judge that records them, and the ladders read
//! from them).

mod cache_text;
mod fresh;
mod judgement;
mod key;
mod ledger;
mod record;
mod table;

pub use fresh::{Judge, MonteCarloJudge, ProfileSlot, enter};
pub use judgement::{BiasKnowledge, Judgement, Method};
pub use key::PointKey;
pub use ledger::{Ledger, ladder};
pub use record::{Asked, Entry, Record, Rung};
pub use table::{TableAnswers, TableJudge};
