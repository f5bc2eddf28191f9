//! Truth motion: profiles in Groves' CSV format, the built-in `car` and
//! `quadcopter` generators, the truth kinematics a run flies along (ECEF
//! states, true specific force and angular rate), and the motion
//! statistics k_f, k_w the filter is tuned with.

pub mod builtin;
pub mod profile;
pub mod source;
pub mod stats;
pub mod truth;
