//! GNSS simulation: the circular-orbit constellation, range-type
//! measurements with the Sagnac correction, their error model, and the
//! iterated least-squares position/velocity solution (groves-model.md §7).

pub mod config;
pub mod constellation;
pub mod least_squares;
pub mod measurements;

pub use config::{GnssConfig, MAX_SATS, RangeRateLos};
pub use constellation::{SatelliteStates, satellite_positions_and_velocities};
pub use least_squares::{GnssFix, LsError, gnss_ls_position_velocity};
pub use measurements::{GnssMeasurement, UserTruth, generate_gnss_measurements, initialize_gnss_biases};
