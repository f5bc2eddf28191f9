//! imucheck: can a basic INS/GNSS Kalman filter calibrate this MEMS IMU
//! in-run, or what must be pre-calibrated first?
//!
//! The simulation follows P. D. Groves, *Principles of GNSS, Inertial, and
//! Multisensor Integrated Navigation Systems*, 2nd ed. (2013), and his
//! MATLAB reference code, step for step; the method is that of Martin,
//! Groves & Newman, "In-run calibration limits of inertial sensors",
//! NAVIGATION 63(2), 2016. `docs/method.md` is the method as implemented
//! (the code cites it as `method.md §N`, the book as `Groves (N.NN)`);
//! `docs/interface.md` the command-line, file and JSON contracts.
//!
//! Conventions: SI units inside (rad, m, s); quantities named in Groves'
//! notation (`c_b_e` body-to-ECEF, `v_eb_e` velocity of b w.r.t. e resolved
//! in e, `f_ib_b`, `omega_ib_b`); errors (`delta_*`) are **estimate minus
//! truth**.

// The folders in the order of their layers (docs/architecture.md): the
// simulation (sim, motion, mc), the datasheet read and converted, the
// verdict's table (boundary), the advice (advisor, with the judge), the
// report (report), the command line (cli); error and fmt below all, units
// and yaml above sim. A module imports only from lower layers;
// tests/it/layers.rs fails on an upward import and on any circle of
// imports between files.
pub mod advisor;
pub mod boundary;
pub mod cli;
pub mod datasheet;
pub mod mc;
pub mod motion;
pub mod report;
pub mod sim;

pub mod error;
pub mod files;
pub mod fmt;
#[doc(hidden)]
pub mod fuzzing;
pub mod units;
pub mod yaml;

pub use error::{Error, Result};
