//! The grade policy: the class of a sensor, inferred from its gyro bias
//! where the file names none, and the typical higher-order figures of each
//! class, at which a figure the datasheet leaves out is judged too.

use crate::mc::point::{AccelHigherOrder, GyroHigherOrder, Level};
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// The class of a sensor, which sets the typical value assumed for a
/// figure its datasheet leaves out (the unfavourable end of the range the
/// verdict is judged over).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Grade {
    /// Uncalibrated consumer MEMS (phone, drone, hobby parts).
    Consumer,
    /// Factory-calibrated MEMS IMU modules.
    Industrial,
    /// Tactical and navigation grade (the study's tactical level).
    Tactical,
}

/// Gyro bias SD at or above which an undeclared grade is taken as consumer.
/// Engineering choice, checked against the shipped datasheets (tests/it/sources.rs): every
/// uncalibrated consumer part there prints a turn-on gyro bias of at least 0.1 deg/s, every
/// tactical or navigation one less.
pub const CONSUMER_GYRO_BIAS: f64 = 0.1 * DEG_TO_RAD;
/// Gyro bias SD at or above which an undeclared grade is industrial: the study's least gyro
/// bias, 10 deg/h (method.md §1 "Tuning", the designer rule's floor). Engineering choice: a
/// sensor at the study's tactical level (10 deg/h) or Groves' demo figures (13 deg/h on the worst
/// axis), which both call tactical, is inferred industrial, the less favourable grade; `grade:`
/// says otherwise (both shipped files do).
pub const INDUSTRIAL_GYRO_BIAS: f64 = 10.0 * DEG_TO_RAD / 3600.0;

impl Grade {
    pub fn name(self) -> &'static str {
        match self {
            Grade::Consumer => "consumer",
            Grade::Industrial => "industrial",
            Grade::Tactical => "tactical",
        }
    }

    pub(super) fn parse(s: &str) -> Option<Grade> {
        match s.trim().to_lowercase().as_str() {
            "consumer" => Some(Grade::Consumer),
            "industrial" => Some(Grade::Industrial),
            "tactical" | "navigation" => Some(Grade::Tactical),
            _ => None,
        }
    }

    /// The grade a gyro bias SD suggests when the file names none.
    pub fn from_gyro_bias(sd: f64) -> Grade {
        if sd >= CONSUMER_GYRO_BIAS {
            Grade::Consumer
        } else if sd >= INDUSTRIAL_GYRO_BIAS {
            Grade::Industrial
        } else {
            Grade::Tactical
        }
    }

    /// Typical higher-order figures of the grade (SI, 1 sigma), the values
    /// a missing figure is also judged at.
    /// - consumer: 0.5 % scale factor and 1 % cross-axis for both sensors,
    ///   0.1 deg/s/g: the typical figures printed by the consumer parts of
    ///   shipped datasheets (`datasheets/`; ICM-20948 and ICM-42688-P sensitivity
    ///   tolerance ±0.5 %, LSM6DSOX ±0.5 % to MPU-6050 ±2 % cross-axis,
    ///   MPU-6050 family 0.1 º/s/g);
    /// - industrial: the study's "low" level (method.md §3);
    /// - tactical: the study's tactical level (the favourable values).
    pub fn typical(self) -> (AccelHigherOrder, GyroHigherOrder) {
        match self {
            Grade::Consumer => (
                AccelHigherOrder {
                    scale_factor: 0.005,
                    cross_axis: 0.01,
                },
                GyroHigherOrder {
                    scale_factor: 0.005,
                    cross_axis: 0.01,
                    g_sensitivity: 0.1 * DEG_TO_RAD / G_0,
                },
            ),
            Grade::Industrial => (Level::Low.accel(), Level::Low.gyro()),
            Grade::Tactical => (Level::Tactical.accel(), Level::Tactical.gyro()),
        }
    }
    /// The grade of a sensor and whether the file gave it: `grade:`, else
    /// `calibrated:` (true: industrial, false: consumer), else inferred
    /// from the gyro bias SD ([`Grade::from_gyro_bias`]).
    pub fn resolve(grade: Option<Grade>, calibrated: Option<bool>, gyro_bias_sd: f64) -> (Grade, bool) {
        let given = grade.is_some() || calibrated.is_some();
        let g = grade.unwrap_or(match calibrated {
            Some(true) => Grade::Industrial,
            Some(false) => Grade::Consumer,
            None => Grade::from_gyro_bias(gyro_bias_sd),
        });
        (g, given)
    }
}
