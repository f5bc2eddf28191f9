//! The book's physics and filter, one module per step of Groves' reference
//! code: Earth model, frame conversions, kinematics, IMU model, navigation
//! equations, GNSS constellation, measurements and least squares, the
//! 15-state loosely-coupled filter epoch and the richer filters' (`kf_ext`),
//! and the same steps for runs in lockstep (`lanes`, `ext_lanes`). Nothing here knows a trajectory, a Monte Carlo point
//! or a datasheet: every function takes the state of one step and returns
//! the next.

pub mod earth;
pub mod ext_lanes;
pub mod frames;
pub mod gnss;
pub mod imu;
pub mod kf;
pub mod kf_ext;
pub mod kf_terms;
pub mod kf_update;
pub mod kinematics;
pub mod lanes;
pub mod nav;
