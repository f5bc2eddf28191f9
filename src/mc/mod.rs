//! A Monte Carlo point: one run's driver along a truth (Groves' timing),
//! the GNSS fixes a run receives, the point's SDs, tuning and per-run
//! draws, the runs in lockstep and their aggregation, and the failure
//! criterion.

pub mod gnss_source;
pub mod lane_groups;
pub mod lockstep;
pub mod montecarlo;
pub mod noise;
pub mod parameter;
pub mod point;
pub mod run;
pub mod run_state;
pub mod score;
pub mod sequential;
pub mod tally;
pub mod variant;
