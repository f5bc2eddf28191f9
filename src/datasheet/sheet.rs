//! A datasheet as read: the SDs, what was left out and at what values,
//! and how the user wrote each figure.

use std::path::PathBuf;

use super::Grade;
use crate::mc::point::{AccelHigherOrder, ErrorSds, GyroHigherOrder, Level};
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// How the user wrote one figure: the unit as typed and SI per unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Written {
    /// The datasheet field, e.g. `gyroscope.noise`.
    pub field: &'static str,
    pub unit: String,
    pub to_si: f64,
    /// Written as an alignment angle (a cross-axis figure in degrees),
    /// which is read as its sine (units.rs `RatioOrAngle`).
    pub angle: bool,
}

impl Written {
    /// An SI value in the unit written: a ratio back to the angle whose
    /// sine it is, where the figure was written as an angle.
    pub fn from_si(&self, si: f64) -> f64 {
        if self.angle {
            si.clamp(-1.0, 1.0).asin() / self.to_si
        } else {
            si / self.to_si
        }
    }
}

/// The figures a datasheet may leave out: the higher-order errors
/// (method.md §3), in the order reports list them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeftOut {
    AccelScaleFactor,
    AccelCrossAxis,
    GyroScaleFactor,
    GyroCrossAxis,
    GyroGSensitivity,
}

impl LeftOut {
    pub const ALL: [LeftOut; 5] = [
        LeftOut::AccelScaleFactor,
        LeftOut::AccelCrossAxis,
        LeftOut::GyroScaleFactor,
        LeftOut::GyroCrossAxis,
        LeftOut::GyroGSensitivity,
    ];

    /// The datasheet field.
    pub fn field(self) -> &'static str {
        match self {
            LeftOut::AccelScaleFactor => "accelerometer.scale_factor",
            LeftOut::AccelCrossAxis => "accelerometer.cross_axis",
            LeftOut::GyroScaleFactor => "gyroscope.scale_factor",
            LeftOut::GyroCrossAxis => "gyroscope.cross_axis",
            LeftOut::GyroGSensitivity => "gyroscope.g_sensitivity",
        }
    }

    /// What its figure is read as (docs/interface.md, "The datasheet
    /// file"): a ratio; a cross-axis error may be an angle.
    pub fn dimension(self) -> crate::units::Dimension {
        use crate::units::Dimension;
        match self {
            LeftOut::AccelScaleFactor | LeftOut::GyroScaleFactor => Dimension::Ratio,
            LeftOut::AccelCrossAxis | LeftOut::GyroCrossAxis => Dimension::RatioOrAngle,
            LeftOut::GyroGSensitivity => Dimension::GSensitivity,
        }
    }

    /// Its value (SI) in a pair of higher-order SDs.
    pub fn of(self, a: &AccelHigherOrder, g: &GyroHigherOrder) -> f64 {
        match self {
            LeftOut::AccelScaleFactor => a.scale_factor,
            LeftOut::AccelCrossAxis => a.cross_axis,
            LeftOut::GyroScaleFactor => g.scale_factor,
            LeftOut::GyroCrossAxis => g.cross_axis,
            LeftOut::GyroGSensitivity => g.g_sensitivity,
        }
    }

    /// `s` with this figure set to `v` (SI).
    pub fn set(self, s: &mut ErrorSds, v: f64) {
        match self {
            LeftOut::AccelScaleFactor => s.accel_ho.scale_factor = v,
            LeftOut::AccelCrossAxis => s.accel_ho.cross_axis = v,
            LeftOut::GyroScaleFactor => s.gyro_ho.scale_factor = v,
            LeftOut::GyroCrossAxis => s.gyro_ho.cross_axis = v,
            LeftOut::GyroGSensitivity => s.gyro_ho.g_sensitivity = v,
        }
    }

    /// The tactical-grade value (method.md §3), the most favourable.
    pub fn tactical(self) -> f64 {
        self.of(&Level::Tactical.accel(), &Level::Tactical.gyro())
    }

    /// A value (SI) as text for people: a ratio in %, a g-sensitivity in
    /// deg/h/g below 0.01 deg/s/g, else deg/s/g.
    pub fn text(self, v: f64) -> String {
        match self {
            LeftOut::GyroGSensitivity => {
                let dps_g = v / DEG_TO_RAD * G_0;
                if dps_g < 0.01 {
                    format!("{} deg/h/g", crate::fmt::g(dps_g * 3600.0))
                } else {
                    format!("{} deg/s/g", crate::fmt::g(dps_g))
                }
            }
            _ => format!("{} %", crate::fmt::g(v * 100.0)),
        }
    }
}

/// A figure the datasheet leaves out.
#[derive(Clone, Debug, PartialEq, Copy)]
pub struct Missing {
    pub figure: LeftOut,
    /// The favourable value assumed (SI): the tactical grade's.
    pub favourable: f64,
    /// The grade's typical value (SI).
    pub typical: f64,
}

impl Missing {
    pub fn field(&self) -> &'static str {
        self.figure.field()
    }

    pub fn favourable_text(&self) -> String {
        self.figure.text(self.favourable)
    }

    pub fn typical_text(&self) -> String {
        self.figure.text(self.typical)
    }
}

/// A validated datasheet, SI, 1-sigma.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    pub file: PathBuf,
    pub name: String,
    pub source: String,
    /// How many SDs a '±' figure is.
    pub sigma: f64,
    /// The single-triad SDs (before any array averaging), missing figures
    /// at their favourable values.
    pub sds: ErrorSds,
    /// Triads averaged (1 = a single sensor).
    pub array: u32,
    /// The sensor's grade, and whether the file named it (`grade:`, or
    /// `calibrated:`; else inferred from the gyro bias).
    pub grade: Grade,
    pub grade_given: bool,
    /// `calibrated:` as the file says it (a factory-calibrated module).
    pub calibrated: Option<bool>,
    /// Figures the datasheet does not give.
    pub missing: Vec<Missing>,
    /// What was assumed where the datasheet is silent (empty if nothing).
    pub assumptions: Vec<String>,
    /// How figures were read that the method takes otherwise than printed
    /// (which bias figure stands for the turn-on bias, bounds, `%FS`,
    /// zeros), each with its reason (docs/method.md §4).
    pub notes: Vec<String>,
    /// Units as written, for reports.
    pub written: Vec<Written>,
}

impl Datasheet {
    /// The single-triad SDs with every missing figure at its grade's
    /// typical value; None when nothing is missing or the typical values
    /// are the favourable ones.
    pub fn typical_sds(&self) -> Option<ErrorSds> {
        self.missing
            .iter()
            .any(|m| m.typical != m.favourable)
            .then(|| self.sds_with_missing(1.0))
    }

    /// The single-triad SDs with every missing figure a fraction `t` of
    /// the way (in log space) from its favourable (0) to its typical (1)
    /// value.
    pub fn sds_with_missing(&self, t: f64) -> ErrorSds {
        let mut s = self.sds;
        for m in &self.missing {
            m.figure.set(&mut s, self.missing_at(m, t));
        }
        s
    }

    /// A missing figure's value a fraction `t` of the way from favourable
    /// to typical (log space).
    pub fn missing_at(&self, m: &Missing, t: f64) -> f64 {
        m.favourable * (m.typical / m.favourable).powf(t)
    }

    /// The unit the user wrote `field` in.
    pub fn written(&self, field: &str) -> Option<&Written> {
        self.written.iter().find(|w| w.field == field)
    }
}
