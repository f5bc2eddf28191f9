//! A Monte Carlo point: the SDs of every IMU error (method.md §1, §3), the
//! filter tuning a designer who knows those SDs would choose (method.md §1
//! "Tuning"), and the per-run draw of the errors.
//!
//! Over 500 lines on purpose: the point is one specification (its SDs,
//! their levels, the tuning derived from them and the draw that uses
//! both), and the tuning rule and the draw read the same fields; split,
//! each half would restate the other's.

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

/// The largest array of sensors a check averages or searches
/// (interface.md: an array size is 1 to 1024; `array_needed` is null if
/// none up to it passes). An engineering bound: at 1024 the SDs shrink by
/// 32x, past any array built of MEMS parts.
pub const MAX_ARRAY: u32 = 1024;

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

    /// The 15 figures in a fixed order (accel bias x y z, gyro bias x y z,
    /// accel noise, gyro noise, accel scale factor, cross-axis, gyro scale
    /// factor, cross-axis, g-sensitivity, accel and gyro quantization): a
    /// point's identity, as the judge's memo and the measurement records
    /// key it. [`ErrorSds::from_figures`] is the inverse.
    pub fn figures(&self) -> [f64; 15] {
        [
            self.accel_bias.x,
            self.accel_bias.y,
            self.accel_bias.z,
            self.gyro_bias.x,
            self.gyro_bias.y,
            self.gyro_bias.z,
            self.accel_noise,
            self.gyro_noise,
            self.accel_ho.scale_factor,
            self.accel_ho.cross_axis,
            self.gyro_ho.scale_factor,
            self.gyro_ho.cross_axis,
            self.gyro_ho.g_sensitivity,
            self.accel_quant,
            self.gyro_quant,
        ]
    }

    /// The point of [`ErrorSds::figures`].
    pub fn from_figures(v: [f64; 15]) -> ErrorSds {
        ErrorSds {
            accel_bias: Vector3::new(v[0], v[1], v[2]),
            gyro_bias: Vector3::new(v[3], v[4], v[5]),
            accel_noise: v[6],
            gyro_noise: v[7],
            accel_ho: AccelHigherOrder {
                scale_factor: v[8],
                cross_axis: v[9],
            },
            gyro_ho: GyroHigherOrder {
                scale_factor: v[10],
                cross_axis: v[11],
                g_sensitivity: v[12],
            },
            accel_quant: v[13],
            gyro_quant: v[14],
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

/// Which rule tunes the filter's bias states from the SDs (method.md §1
/// "Tuning").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TuningRule {
    /// imucheck's (the default, the headline): one bias-state sigma per
    /// sensor for both P0 and the random walk, sigma = RSS(bias SD, the
    /// bias-like share of the higher-order errors) of its largest axis, on
    /// every axis, never below the
    /// study's least figures (1 mg, 10 deg/h); S_b = sigma^2 / T_b.
    #[default]
    Designer,
    /// The study's (method.md §1 "Tuning"): P0 from the RSS, the
    /// random walk S_b = (bias SD)^2 / T_b from the bias SD alone, no floor.
    /// It makes smaller biases fail (the study's "low-bias corner").
    Study,
}

impl TuningRule {
    pub fn name(self) -> &'static str {
        match self {
            TuningRule::Designer => "designer",
            TuningRule::Study => "study",
        }
    }

    pub fn parse(s: &str) -> Option<TuningRule> {
        [TuningRule::Designer, TuningRule::Study]
            .into_iter()
            .find(|r| r.name() == s.trim())
    }
}

/// The floors of the designer rule's bias-state sigma: the study's least
/// figures, 1 mg and 10 deg/h (method.md §1 "Tuning" says why).
pub const ACCEL_BIAS_SIGMA_FLOOR: f64 = 1e-3 * G_0;
pub const GYRO_BIAS_SIGMA_FLOOR: f64 = 10.0 * DEG_TO_RAD / 3600.0;

/// How the filter's bias states are tuned (method.md §1): the rule, T_b of
/// the random walk, optionally a sensor's fixed PSD, and optionally the
/// bias SDs the filter is tuned *for* in place of the truth's (a retuning:
/// the filter set up as for a worse sensor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasPsdTuning {
    pub rule: TuningRule,
    /// T_b (s), > 0.
    pub time: f64,
    /// A fixed accelerometer PSD (m^2/s^5) instead of the rule.
    pub accel: Option<f64>,
    /// A fixed gyro PSD (rad^2/s^3) instead of the rule.
    pub gyro: Option<f64>,
    /// The accelerometer bias SD per axis (m/s^2) the filter is tuned for,
    /// instead of the truth's.
    pub tune_accel_bias: Option<Vector3<f64>>,
    /// The gyro bias SD per axis (rad/s) the filter is tuned for.
    pub tune_gyro_bias: Option<Vector3<f64>>,
    /// The designer rule's floors on the bias-state sigma, accelerometer
    /// (m/s^2) and gyro (rad/s): [`ACCEL_BIAS_SIGMA_FLOOR`] and
    /// [`GYRO_BIAS_SIGMA_FLOOR`] unless a study of the rule changes them.
    pub sigma_floor: [f64; 2],
    /// A richer filter's extra states (M_a, M_g, G_g) get a random walk
    /// of SD^2 / T_b (method.md §1 "Richer filters"); false leaves them
    /// constant, to see what the walk hides (a study, never a verdict's).
    pub extra_walk: bool,
}

impl Default for BiasPsdTuning {
    fn default() -> Self {
        BiasPsdTuning {
            rule: TuningRule::Designer,
            time: DEFAULT_BIAS_PSD_TIME,
            accel: None,
            gyro: None,
            tune_accel_bias: None,
            tune_gyro_bias: None,
            sigma_floor: [ACCEL_BIAS_SIGMA_FLOOR, GYRO_BIAS_SIGMA_FLOOR],
            extra_walk: true,
        }
    }
}

impl BiasPsdTuning {
    /// The study's rule (method.md §1), otherwise the defaults.
    pub fn study() -> Self {
        BiasPsdTuning {
            rule: TuningRule::Study,
            ..Default::default()
        }
    }

    /// Both PSDs fixed (as Groves' demos and `oracle/mc-reference.md`),
    /// P0 as the study's rule gives it.
    pub fn fixed(accel: f64, gyro: f64) -> Self {
        BiasPsdTuning {
            accel: Some(accel),
            gyro: Some(gyro),
            ..Self::study()
        }
    }

    /// Groves' demo values, fixed.
    pub fn demo() -> Self {
        Self::fixed(DEMO_ACCEL_BIAS_PSD, DEMO_GYRO_BIAS_PSD)
    }

    /// This tuning, set up as for bias SDs `accel`, `gyro` (per axis, SI)
    /// instead of the truth's: a retuning.
    pub fn tuned_for(&self, accel: Vector3<f64>, gyro: Vector3<f64>) -> Self {
        BiasPsdTuning {
            tune_accel_bias: Some(accel),
            tune_gyro_bias: Some(gyro),
            ..*self
        }
    }

    /// Whether the filter is tuned for other biases than the truth's.
    pub fn is_retuned(&self) -> bool {
        self.tune_accel_bias.is_some() || self.tune_gyro_bias.is_some()
    }

    /// The SDs the filter is tuned from: the truth's, with the biases
    /// replaced where a retuning gives them.
    pub fn tuning_sds(&self, sds: &ErrorSds) -> ErrorSds {
        ErrorSds {
            accel_bias: self.tune_accel_bias.unwrap_or(sds.accel_bias),
            gyro_bias: self.tune_gyro_bias.unwrap_or(sds.gyro_bias),
            ..*sds
        }
    }

    /// The bias-state sigmas per axis (P0's accelerometer and gyro bias
    /// SDs) at the point `sds`. method.md §1
    pub fn bias_sigmas(&self, sds: &ErrorSds) -> (Vector3<f64>, Vector3<f64>) {
        let t = self.tuning_sds(sds);
        let (a, g) = rss_bias_sds(&t);
        match self.rule {
            // The largest axis's on every axis: a sensor whose biases
            // differ by axis is tuned as for the largest, so that a
            // smaller bias on one axis never tightens the filter there
            // (per axis, the score rose up to 3.5x: boundary/README.md,
            // "Edges of the grid").
            TuningRule::Designer => (
                Vector3::repeat(a.max().max(self.sigma_floor[0])),
                Vector3::repeat(g.max().max(self.sigma_floor[1])),
            ),
            TuningRule::Study => (a, g),
        }
    }

    /// The PSDs at the point `sds`, per body axis. method.md §1
    pub fn psds(&self, sds: &ErrorSds) -> BiasPsds {
        let t = self.tuning_sds(sds);
        let rule = |sd: &Vector3<f64>| sd.map(|s| s * s / self.time);
        let (a, g) = match self.rule {
            TuningRule::Designer => {
                let (a, g) = self.bias_sigmas(sds);
                (rule(&a), rule(&g))
            }
            TuningRule::Study => (rule(&t.accel_bias), rule(&t.gyro_bias)),
        };
        BiasPsds {
            accel: self.accel.map_or(a, Vector3::repeat),
            gyro: self.gyro.map_or(g, Vector3::repeat),
        }
    }

    /// Whether any sensor's PSD follows the rule (so T_b matters).
    pub fn uses_rule(&self) -> bool {
        self.accel.is_none() || self.gyro.is_none()
    }

    /// The rule in one word, as the JSON reports state it: `designer`,
    /// `study`, `fixed`, or which sensor is fixed.
    pub fn rule_name(&self) -> &'static str {
        match (self.rule, self.accel.is_some(), self.gyro.is_some()) {
            (_, true, true) => "fixed",
            (TuningRule::Designer, false, false) => "designer",
            (TuningRule::Study, false, false) => "study",
            (TuningRule::Designer, true, false) => "accel fixed, gyro designer",
            (TuningRule::Designer, false, true) => "accel designer, gyro fixed",
            (TuningRule::Study, true, false) => "accel fixed, gyro study",
            (TuningRule::Study, false, true) => "accel study, gyro fixed",
        }
    }

    /// The rule in words, as the reports and the tables' headers state it.
    pub fn rule_text(&self) -> String {
        let time = crate::fmt::fmt_g(self.time);
        let rule = match self.rule {
            TuningRule::Designer => {
                let floor = if self.sigma_floor == [ACCEL_BIAS_SIGMA_FLOOR, GYRO_BIAS_SIGMA_FLOOR] {
                    "1 mg and 10 deg/h".to_string()
                } else {
                    format!(
                        "{} mg and {} deg/h",
                        crate::fmt::fmt_g(self.sigma_floor[0] * 1e3 / G_0),
                        crate::fmt::fmt_g(self.sigma_floor[1] * 3600.0 / DEG_TO_RAD)
                    )
                };
                format!(
                    "designer's rule (method.md §1): bias-state sigma = RSS(bias SD, higher-order share) of the largest axis, on every axis, at least {floor}, for P0 and the random walk sigma^2 / T_b, T_b = {time} s"
                )
            }
            TuningRule::Study => format!(
                "study's rule (method.md §1): P0 RSS(bias SD, higher-order share), random walk (bias SD)^2 / T_b per axis, T_b = {time} s"
            ),
        };
        let mut text = match (self.accel, self.gyro) {
            (None, None) => rule,
            (Some(a), Some(w)) => format!("{rule}; random walk fixed: accel {a:e} m^2/s^5, gyro {w:e} rad^2/s^3"),
            (Some(a), None) => format!("{rule}; accel random walk fixed at {a:e} m^2/s^5"),
            (None, Some(w)) => format!("{rule}; gyro random walk fixed at {w:e} rad^2/s^3"),
        };
        if let Some(a) = self.tune_accel_bias {
            text += &format!("; tuned for accel bias {} mg", fmt_axes(&(a * (1e3 / G_0))));
        }
        if let Some(g) = self.tune_gyro_bias {
            text += &format!("; tuned for gyro bias {} deg/h", fmt_axes(&(g * (3600.0 / DEG_TO_RAD))));
        }
        text
    }
}

fn fmt_axes(v: &Vector3<f64>) -> String {
    use crate::fmt::fmt_g;
    if v.x == v.y && v.y == v.z {
        fmt_g(v.x)
    } else {
        format!("[{}, {}, {}]", fmt_g(v.x), fmt_g(v.y), fmt_g(v.z))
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
/// The higher-order terms of Q always follow the truth's SDs; a retuning
/// moves the bias states only.
pub fn tune(sds: &ErrorSds, stats: &MotionStats, tuning: &BiasPsdTuning) -> KfConfig {
    let psds = tuning.psds(sds);
    let (b_a0, b_g0) = tuning.bias_sigmas(sds);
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

/// The RSS of method.md §1 per axis: RSS(SD_b_a, g max(SD_s_a, SD_m_a))
/// and RSS(SD_b_g, g SD_G_g), before any floor.
pub fn rss_bias_sds(sds: &ErrorSds) -> (Vector3<f64>, Vector3<f64>) {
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
