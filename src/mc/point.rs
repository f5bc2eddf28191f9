//! A Monte Carlo point: the SDs of every IMU error (method.md §1, §3), the
//! filter tuning a designer who knows those SDs would choose (method.md §1
//! "Tuning"), and the per-run draw of the errors.

use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::mc::run::InitErrors;
use crate::motion::stats::{MotionStats, T_U};
use crate::sim::earth::{DEG_TO_RAD, G_0};
use crate::sim::imu::ImuErrors;
use crate::sim::kf::KfConfig;

/// T_b of the bias random-walk rule S_b = SD_b^2 / T_b, the default
/// (method.md §1).
pub const DEFAULT_BIAS_PSD_TIME: f64 = 1000.0;
/// Groves' demo bias random-walk PSDs (INS_GNSS_Demo_3): the rule at his
/// tactical IMU, and the fixed values of `oracle/mc-reference.md`.
pub const DEMO_ACCEL_BIAS_PSD: f64 = 1e-7;
pub const DEMO_GYRO_BIAS_PSD: f64 = 2e-12;
/// Accelerometer and gyro quantization levels (method.md §1).
pub const ACCEL_QUANT: f64 = 0.01;
pub const GYRO_QUANT: f64 = 0.0002;
/// Attitude initialization error SD per NED Euler angle (method.md §1).
pub const INIT_ATT_SD: f64 = 0.5 * DEG_TO_RAD;
/// t_a = 10 t_u (method.md §1).
pub const T_A: f64 = 10.0 * T_U;

/// The higher-order ("unestimated") error levels of method.md §3, and
/// one beyond the study's: `Extreme`, the figures uncalibrated consumer
/// datasheets print (3-4 % scale factor, 2 % cross-axis, 0.1 deg/s/g),
/// so that the boundary table takes them in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    Tactical,
    Low,
    Medium,
    High,
    VeryHigh,
    Extreme,
}

impl Level {
    pub const ALL: [Level; 6] = [
        Level::Tactical,
        Level::Low,
        Level::Medium,
        Level::High,
        Level::VeryHigh,
        Level::Extreme,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Level::Tactical => "tactical",
            Level::Low => "low",
            Level::Medium => "medium",
            Level::High => "high",
            Level::VeryHigh => "very-high",
            Level::Extreme => "extreme",
        }
    }

    pub fn parse(s: &str) -> Option<Level> {
        Level::ALL
            .into_iter()
            .find(|l| l.name() == s || (s == "very_high" && *l == Level::VeryHigh))
    }

    /// Accelerometer (scale factor, cross-axis) SDs. method.md §3
    pub fn accel(self) -> AccelHigherOrder {
        let (sf, cross) = match self {
            Level::Tactical => (0.06, 0.025),
            Level::Low => (0.5, 0.25),
            Level::Medium => (1.0, 0.5),
            Level::High => (2.0, 0.75),
            Level::VeryHigh => (3.0, 1.0),
            Level::Extreme => (4.0, 2.0),
        };
        AccelHigherOrder {
            scale_factor: sf * 1e-2,
            cross_axis: cross * 1e-2,
        }
    }

    /// Gyro (scale factor, cross-axis, g-dependent) SDs. method.md §3
    pub fn gyro(self) -> GyroHigherOrder {
        let (sf, cross, g) = match self {
            Level::Tactical => (0.03, 0.02, 1.0),
            Level::Low => (0.3, 0.2, 5.0),
            Level::Medium => (1.0, 1.0, 10.0),
            Level::High => (2.0, 1.5, 50.0),
            Level::VeryHigh => (3.0, 2.0, 100.0),
            Level::Extreme => (4.0, 2.0, 360.0),
        };
        GyroHigherOrder {
            scale_factor: sf * 1e-2,
            cross_axis: cross * 1e-2,
            g_sensitivity: g * DEG_TO_RAD / 3600.0 / G_0,
        }
    }
}

/// Accelerometer scale-factor and cross-axis SDs (unitless).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelHigherOrder {
    pub scale_factor: f64,
    pub cross_axis: f64,
}

/// Gyro scale-factor, cross-axis (unitless) and g-dependent (rad s/m) SDs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GyroHigherOrder {
    pub scale_factor: f64,
    pub cross_axis: f64,
    pub g_sensitivity: f64,
}

/// The SDs of one point, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorSds {
    /// Accelerometer bias SD per body axis (m/s^2).
    pub accel_bias: Vector3<f64>,
    /// Gyro bias SD per body axis (rad/s).
    pub gyro_bias: Vector3<f64>,
    /// Accelerometer noise root-PSD (m s^-1.5).
    pub accel_noise: f64,
    /// Gyro noise root-PSD (rad s^-0.5).
    pub gyro_noise: f64,
    pub accel_ho: AccelHigherOrder,
    pub gyro_ho: GyroHigherOrder,
    /// Quantization levels (fixed, not random).
    pub accel_quant: f64,
    pub gyro_quant: f64,
}

impl ErrorSds {
    /// A point of method.md §3's search space: isotropic biases and noise,
    /// higher-order errors by level, the fixed quantization levels.
    pub fn from_levels(
        accel_bias: f64,
        gyro_bias: f64,
        accel_noise: f64,
        gyro_noise: f64,
        accel: Level,
        gyro: Level,
    ) -> ErrorSds {
        ErrorSds {
            accel_bias: Vector3::repeat(accel_bias),
            gyro_bias: Vector3::repeat(gyro_bias),
            accel_noise,
            gyro_noise,
            accel_ho: accel.accel(),
            gyro_ho: gyro.gyro(),
            accel_quant: ACCEL_QUANT,
            gyro_quant: GYRO_QUANT,
        }
    }

    /// Every systematic-error SD and noise root-PSD divided by sqrt(n):
    /// an array of n independent triads, averaged (method.md §4). The
    /// quantization level is divided by sqrt(n) too: the average of n
    /// independently quantized outputs has sqrt(n) times smaller rounding
    /// error, which acts as noise (without this, quantization the filter is
    /// not tuned for would dominate large arrays).
    pub fn array(&self, n: u32) -> ErrorSds {
        let k = 1.0 / f64::from(n).sqrt();
        ErrorSds {
            accel_bias: self.accel_bias * k,
            gyro_bias: self.gyro_bias * k,
            accel_noise: self.accel_noise * k,
            gyro_noise: self.gyro_noise * k,
            accel_ho: AccelHigherOrder {
                scale_factor: self.accel_ho.scale_factor * k,
                cross_axis: self.accel_ho.cross_axis * k,
            },
            gyro_ho: GyroHigherOrder {
                scale_factor: self.gyro_ho.scale_factor * k,
                cross_axis: self.gyro_ho.cross_axis * k,
                g_sensitivity: self.gyro_ho.g_sensitivity * k,
            },
            accel_quant: self.accel_quant * k,
            gyro_quant: self.gyro_quant * k,
        }
    }
}

/// How the filter's bias random-walk PSDs are chosen (method.md §1): per
/// axis S_b = SD_b^2 / T_b from the point's own bias SDs, unless a sensor's
/// PSD is fixed. A designer who knows the bias SDs tunes this way; Groves'
/// demo values are the rule at his tactical IMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasPsdTuning {
    /// T_b (s), > 0.
    pub time: f64,
    /// A fixed accelerometer PSD (m^2/s^5) instead of the rule.
    pub accel: Option<f64>,
    /// A fixed gyro PSD (rad^2/s^3) instead of the rule.
    pub gyro: Option<f64>,
}

impl Default for BiasPsdTuning {
    fn default() -> Self {
        BiasPsdTuning {
            time: DEFAULT_BIAS_PSD_TIME,
            accel: None,
            gyro: None,
        }
    }
}

impl BiasPsdTuning {
    /// Both PSDs fixed (as Groves' demos and `oracle/mc-reference.md`).
    pub fn fixed(accel: f64, gyro: f64) -> Self {
        BiasPsdTuning {
            accel: Some(accel),
            gyro: Some(gyro),
            ..Default::default()
        }
    }

    /// Groves' demo values, fixed.
    pub fn demo() -> Self {
        Self::fixed(DEMO_ACCEL_BIAS_PSD, DEMO_GYRO_BIAS_PSD)
    }

    /// The PSDs at the point `sds`, per body axis. method.md §1
    pub fn psds(&self, sds: &ErrorSds) -> BiasPsds {
        let rule = |sd: &Vector3<f64>| sd.map(|s| s * s / self.time);
        BiasPsds {
            accel: self.accel.map_or_else(|| rule(&sds.accel_bias), Vector3::repeat),
            gyro: self.gyro.map_or_else(|| rule(&sds.gyro_bias), Vector3::repeat),
        }
    }

    /// Whether any sensor's PSD follows the rule (so T_b matters).
    pub fn uses_rule(&self) -> bool {
        self.accel.is_none() || self.gyro.is_none()
    }

    /// The rule in words, as the reports state it: `sd^2/T`, `fixed`, or
    /// which sensor is fixed.
    pub fn rule_name(&self) -> &'static str {
        match (self.accel.is_some(), self.gyro.is_some()) {
            (false, false) => "sd^2/T",
            (true, true) => "fixed",
            (true, false) => "accel fixed, gyro sd^2/T",
            (false, true) => "accel sd^2/T, gyro fixed",
        }
    }

    /// The rule in words, e.g. "(bias SD)^2 / T_b per axis, T_b = 1000 s".
    pub fn rule_text(&self) -> String {
        let rule = format!("(bias SD)^2 / T_b per axis, T_b = {} s", crate::fmt::fmt_g(self.time));
        match (self.accel, self.gyro) {
            (None, None) => rule,
            (Some(a), Some(w)) => format!("fixed: accel {a:e} m^2/s^5, gyro {w:e} rad^2/s^3"),
            (Some(a), None) => format!("accel fixed at {a:e} m^2/s^5; gyro {rule}"),
            (None, Some(w)) => format!("gyro fixed at {w:e} rad^2/s^3; accel {rule}"),
        }
    }
}

/// The filter's bias random-walk PSDs actually used at one point, per body
/// axis, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasPsds {
    /// m^2/s^5.
    pub accel: Vector3<f64>,
    /// rad^2/s^3.
    pub gyro: Vector3<f64>,
}

fn rss(a: f64, b: f64) -> f64 {
    a.hypot(b)
}

/// The filter tuned from the SDs and the profile's k_f, k_w (method.md §1
/// "Tuning"). Per-axis bias SDs give per-axis initial bias uncertainties.
pub fn tune(sds: &ErrorSds, stats: &MotionStats, tuning: &BiasPsdTuning) -> KfConfig {
    let psds = tuning.psds(sds);
    let (b_a0, b_g0) = initial_bias_sds(sds);
    let a = &sds.accel_ho;
    let g = &sds.gyro_ho;
    let m_a = a.cross_axis.max(a.scale_factor);
    let m_g = g.cross_axis.max(g.scale_factor);
    KfConfig {
        // P0: 2 x the initialization error SDs (method.md §1).
        init_att_unc: 2.0 * INIT_ATT_SD,
        init_vel_unc: 0.2,
        init_pos_unc: 5.0,
        init_b_a_unc: b_a0,
        init_b_g_unc: b_g0,
        // S_g = 2^2 S_g,IMU + (max(SD_m_g, SD_s_g) k_w)^2 t_a + (SD_G_g k_f)^2 t_a
        gyro_noise_psd: 4.0 * sds.gyro_noise.powi(2)
            + (m_g * stats.k_w).powi(2) * T_A
            + (g.g_sensitivity * stats.k_f).powi(2) * T_A,
        // S_a = 2^2 S_a,IMU + (max(SD_m_a, SD_s_a) k_f)^2 t_a
        accel_noise_psd: 4.0 * sds.accel_noise.powi(2) + (m_a * stats.k_f).powi(2) * T_A,
        accel_bias_psd: psds.accel,
        gyro_bias_psd: psds.gyro,
        pos_meas_sd: 2.5,
        vel_meas_sd: 0.1,
    }
}

/// Initial bias SDs per axis: RSS(SD_b_a, g max(SD_s_a, SD_m_a)) and
/// RSS(SD_b_g, g SD_G_g) (method.md §1).
pub fn initial_bias_sds(sds: &ErrorSds) -> (Vector3<f64>, Vector3<f64>) {
    let m_a = sds.accel_ho.cross_axis.max(sds.accel_ho.scale_factor);
    let b_a0 = sds.accel_bias.map(|b| rss(b, G_0 * m_a));
    let b_g0 = sds.gyro_bias.map(|b| rss(b, G_0 * sds.gyro_ho.g_sensitivity));
    (b_a0, b_g0)
}

/// Unit normal variates of one run's systematic errors, drawn first from
/// the run's stream in a fixed order so that run i sees the same variates
/// at every point (common random numbers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorVariates {
    pub b_a: Vector3<f64>,
    pub b_g: Vector3<f64>,
    pub m_a: Matrix3<f64>,
    pub m_g: Matrix3<f64>,
    pub g_g: Matrix3<f64>,
    pub att: Vector3<f64>,
}

fn normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    StandardNormal.sample(rng)
}

impl ErrorVariates {
    /// 36 draws: b_a, b_g, M_a, M_g, G_g (each column-major), attitude.
    pub fn draw<R: Rng + ?Sized>(rng: &mut R) -> Self {
        let v3 = |r: &mut R| Vector3::new(normal(r), normal(r), normal(r));
        let m3 = |r: &mut R| Matrix3::from_fn(|_, _| normal(r));
        let b_a = v3(rng);
        let b_g = v3(rng);
        let m_a = m3(rng);
        let m_g = m3(rng);
        let g_g = m3(rng);
        let att = v3(rng);
        ErrorVariates {
            b_a,
            b_g,
            m_a,
            m_g,
            g_g,
            att,
        }
    }

    /// The run's IMU errors and initialization errors at SDs `sds`.
    pub fn scale(&self, sds: &ErrorSds) -> (ImuErrors, InitErrors) {
        let sf_cross = |z: &Matrix3<f64>, sf: f64, cross: f64| {
            Matrix3::from_fn(|i, j| z[(i, j)] * if i == j { sf } else { cross })
        };
        let imu = ImuErrors {
            b_a: self.b_a.component_mul(&sds.accel_bias),
            b_g: self.b_g.component_mul(&sds.gyro_bias),
            m_a: sf_cross(&self.m_a, sds.accel_ho.scale_factor, sds.accel_ho.cross_axis),
            m_g: sf_cross(&self.m_g, sds.gyro_ho.scale_factor, sds.gyro_ho.cross_axis),
            g_g: self.g_g * sds.gyro_ho.g_sensitivity,
            accel_noise_root_psd: sds.accel_noise,
            gyro_noise_root_psd: sds.gyro_noise,
            accel_quant_level: sds.accel_quant,
            gyro_quant_level: sds.gyro_quant,
        };
        let init = InitErrors {
            delta_eul_nb_n: self.att * INIT_ATT_SD,
            ..Default::default()
        };
        (imu, init)
    }
}
