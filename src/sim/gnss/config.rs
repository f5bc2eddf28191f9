//! The GNSS simulation's configuration (Groves' `GNSS_config`), shared by
//! the constellation, the measurements and the least squares.

use crate::sim::earth::DEG_TO_RAD;

/// Which line of sight the generator uses in the range-rate model (8.44).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RangeRateLos {
    /// Groves' generator: the unrotated LOS of the masking step. The least
    /// squares uses the rotated one, a built-in ~1.6 mm/s mismatch that the
    /// oracle reproduces.
    Unrotated,
    /// The exact model: the Sagnac-rotated LOS, consistent with the solver.
    Rotated,
}

/// Maximum satellites a constellation may have (fixed-size storage).
/// Engineering choice: above Groves' 30-satellite constellation (method.md §1).
pub const MAX_SATS: usize = 64;

/// GNSS configuration, SI units (angles in rad). Names follow Groves'
/// `GNSS_config`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssConfig {
    /// Interval between GNSS epochs (s).
    pub epoch_interval: f64,
    /// Position prediction for the first least-squares fix (m, ECEF).
    pub init_est_r_ea_e: nalgebra::Vector3<f64>,
    /// Number of satellites (<= [`MAX_SATS`]).
    pub no_sat: usize,
    /// Orbital radius (m).
    pub r_os: f64,
    /// Inclination (rad).
    pub inclination: f64,
    /// Constellation longitude offset (rad).
    pub const_delta_lambda: f64,
    /// Constellation timing offset (s).
    pub const_delta_t: f64,
    /// Elevation mask (rad).
    pub mask_angle: f64,
    /// Signal-in-space range error SD (m).
    pub sis_err_sd: f64,
    /// Zenith ionosphere error SD (m).
    pub zenith_iono_err_sd: f64,
    /// Zenith troposphere error SD (m).
    pub zenith_trop_err_sd: f64,
    /// Code tracking noise SD (m).
    pub code_track_err_sd: f64,
    /// Range-rate tracking noise SD (m/s).
    pub rate_track_err_sd: f64,
    /// Receiver clock offset at t = 0 (m).
    pub rx_clock_offset: f64,
    /// Receiver clock drift (m/s).
    pub rx_clock_drift: f64,
    /// Line of sight used to generate range rates.
    pub range_rate_los: RangeRateLos,
}

impl GnssConfig {
    /// Groves' demo configuration (INS_GNSS_Demo_3).
    pub fn groves_demo() -> Self {
        GnssConfig {
            epoch_interval: 0.5,
            init_est_r_ea_e: nalgebra::Vector3::zeros(),
            no_sat: 30,
            r_os: 2.656175e7,
            inclination: 55.0 * DEG_TO_RAD,
            const_delta_lambda: 0.0,
            const_delta_t: 0.0,
            mask_angle: 10.0 * DEG_TO_RAD,
            sis_err_sd: 1.0,
            zenith_iono_err_sd: 2.0,
            zenith_trop_err_sd: 0.2,
            code_track_err_sd: 1.0,
            rate_track_err_sd: 0.02,
            rx_clock_offset: 10000.0,
            rx_clock_drift: 100.0,
            range_rate_los: RangeRateLos::Unrotated,
        }
    }
}
