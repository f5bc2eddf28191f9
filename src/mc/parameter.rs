//! The parameter axes of an error point: the seven figures a limit, a
//! margin or a boundary table is taken along, each with how it reads from
//! and scales an [`ErrorSds`] (method.md §4). Here, below the boundary
//! tables and the advisor, because both take their points along them.

use crate::mc::point::ErrorSds;
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// The parameters advice is given for (interface.md), in remedy order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameter {
    GyroBias,
    AccelBias,
    AccelHigherOrder,
    GyroGSensitivity,
    GyroHigherOrder,
    GyroNoise,
    AccelNoise,
}

impl Parameter {
    pub const ALL: [Parameter; 7] = [
        Parameter::GyroBias,
        Parameter::AccelBias,
        Parameter::AccelHigherOrder,
        Parameter::GyroGSensitivity,
        Parameter::GyroHigherOrder,
        Parameter::GyroNoise,
        Parameter::AccelNoise,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Parameter::GyroBias => "gyro_bias",
            Parameter::AccelBias => "accel_bias",
            Parameter::AccelHigherOrder => "accel_higher_order",
            Parameter::GyroGSensitivity => "gyro_g_sensitivity",
            Parameter::GyroHigherOrder => "gyro_higher_order",
            Parameter::GyroNoise => "gyro_noise",
            Parameter::AccelNoise => "accel_noise",
        }
    }

    /// The datasheet field whose unit the parameter is shown in.
    pub fn datasheet_field(self) -> &'static str {
        match self {
            Parameter::GyroBias => "gyroscope.bias",
            Parameter::AccelBias => "accelerometer.bias",
            Parameter::AccelHigherOrder => "accelerometer.scale_factor",
            Parameter::GyroGSensitivity => "gyroscope.g_sensitivity",
            Parameter::GyroHigherOrder => "gyroscope.scale_factor",
            Parameter::GyroNoise => "gyroscope.noise",
            Parameter::AccelNoise => "accelerometer.noise",
        }
    }

    /// In words, for reports.
    pub fn words(self) -> &'static str {
        match self {
            Parameter::GyroBias => "gyro bias",
            Parameter::AccelBias => "accelerometer bias",
            Parameter::AccelHigherOrder => "accelerometer scale factor and cross-axis",
            Parameter::GyroGSensitivity => "gyro g-sensitivity",
            Parameter::GyroHigherOrder => "gyro scale factor and cross-axis",
            Parameter::GyroNoise => "gyro noise",
            Parameter::AccelNoise => "accelerometer noise",
        }
    }

    /// Display unit and SI-to-display factor.
    pub fn unit(self) -> (&'static str, f64) {
        match self {
            Parameter::GyroBias => ("deg/s", 1.0 / DEG_TO_RAD),
            Parameter::AccelBias => ("mg", 1e3 / G_0),
            Parameter::AccelHigherOrder | Parameter::GyroHigherOrder => ("%", 100.0),
            Parameter::GyroGSensitivity => ("deg/s/g", G_0 / DEG_TO_RAD),
            Parameter::GyroNoise => ("deg/s/rtHz", 1.0 / DEG_TO_RAD),
            Parameter::AccelNoise => ("ug/rtHz", 1e6 / G_0),
        }
    }

    /// The parameter's current value (SI): the largest axis for biases,
    /// the larger of scale factor and cross-axis for higher-order errors.
    pub fn value(self, s: &ErrorSds) -> f64 {
        match self {
            Parameter::GyroBias => s.gyro_bias.max(),
            Parameter::AccelBias => s.accel_bias.max(),
            Parameter::AccelHigherOrder => s.accel_ho.scale_factor.max(s.accel_ho.cross_axis),
            Parameter::GyroHigherOrder => s.gyro_ho.scale_factor.max(s.gyro_ho.cross_axis),
            Parameter::GyroGSensitivity => s.gyro_ho.g_sensitivity,
            Parameter::GyroNoise => s.gyro_noise,
            Parameter::AccelNoise => s.accel_noise,
        }
    }

    /// `s` with this parameter multiplied by `k` (a sensor's scale factor
    /// and cross-axis move together; the gyro g-sensitivity, whose remedy
    /// differs, on its own).
    pub fn scaled(self, s: &ErrorSds, k: f64) -> ErrorSds {
        let mut o = *s;
        match self {
            Parameter::GyroBias => o.gyro_bias *= k,
            Parameter::AccelBias => o.accel_bias *= k,
            Parameter::AccelHigherOrder => {
                o.accel_ho.scale_factor *= k;
                o.accel_ho.cross_axis *= k;
            }
            Parameter::GyroHigherOrder => {
                o.gyro_ho.scale_factor *= k;
                o.gyro_ho.cross_axis *= k;
            }
            Parameter::GyroGSensitivity => o.gyro_ho.g_sensitivity *= k,
            Parameter::GyroNoise => o.gyro_noise *= k,
            Parameter::AccelNoise => o.accel_noise *= k,
        }
        o
    }

    /// The largest value (SI) a margin is sought up to: past it the
    /// figure has no physical sense for an IMU the method describes (its
    /// small-error filter would not apply): 1 g of accelerometer bias,
    /// 100 deg/s of gyro bias, 10 % scale factor or cross-axis, 1 deg/s/g,
    /// 10 mg/rtHz, 1 deg/s/rtHz. An engineering choice (interface.md,
    /// `capped_by: "physical limit"`): each is past every sensor class the
    /// shipped datasheets span by an order of magnitude or more.
    pub fn physical_max(self) -> f64 {
        match self {
            Parameter::AccelBias => G_0,
            Parameter::GyroBias => 100.0 * DEG_TO_RAD,
            Parameter::AccelHigherOrder | Parameter::GyroHigherOrder => 0.1,
            Parameter::GyroGSensitivity => DEG_TO_RAD / G_0,
            Parameter::AccelNoise => 1e-2 * G_0,
            Parameter::GyroNoise => DEG_TO_RAD,
        }
    }
}
