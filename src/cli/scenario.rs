//! The `trace` scenario file: one deterministic run with fixed IMU errors,
//! for checking the simulation against Groves' reference outputs
//! (docs/interface.md, "imucheck trace"; tests/oracle).
//!
//! Numbers are SI (rad, m, s); keys follow Groves' configuration names.
//! `profile`, `mode` and `imu` are required. Within `imu`, an omitted
//! error is zero (an error-free sensor). `init`, `gnss` and `kf` default,
//! key by key, to Groves' INS_GNSS_Demo_3 values (docs/guide.md, "`trace` scenario files").

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::mc::point::{DEMO_ACCEL_BIAS_PSD, DEMO_GYRO_BIAS_PSD};
use crate::mc::run::InitErrors;
pub use crate::motion::source::ProfileSource;
use crate::sim::earth::DEG_TO_RAD;
use crate::sim::gnss::{GnssConfig, MAX_SATS, RangeRateLos};
use crate::sim::imu::ImuErrors;
use crate::sim::kf::KfConfig;

/// Aided or unaided navigation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Loosely-coupled INS/GNSS.
    Lc,
    /// Inertial navigation only.
    Ins,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    profile: String,
    mode: Mode,
    #[serde(default)]
    seed: Option<u64>,
    imu: RawImu,
    #[serde(default)]
    init: RawInit,
    #[serde(default)]
    gnss: RawGnss,
    #[serde(default)]
    kf: RawKf,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawImu {
    b_a: Option<[f64; 3]>,
    b_g: Option<[f64; 3]>,
    #[serde(rename = "M_a")]
    m_a: Option<[[f64; 3]; 3]>,
    #[serde(rename = "M_g")]
    m_g: Option<[[f64; 3]; 3]>,
    #[serde(rename = "G_g")]
    g_g: Option<[[f64; 3]; 3]>,
    accel_noise_root_psd: Option<f64>,
    gyro_noise_root_psd: Option<f64>,
    accel_quant_level: Option<f64>,
    gyro_quant_level: Option<f64>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawInit {
    delta_r_eb_n: Option<[f64; 3]>,
    delta_v_eb_n: Option<[f64; 3]>,
    delta_eul_nb_n: Option<[f64; 3]>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawGnss {
    epoch_interval: Option<f64>,
    init_est_r_ea_e: Option<[f64; 3]>,
    no_sat: Option<u32>,
    r_os: Option<f64>,
    inclination_deg: Option<f64>,
    const_delta_lambda_deg: Option<f64>,
    const_delta_t: Option<f64>,
    mask_angle_deg: Option<f64>,
    sis_err_sd: Option<f64>,
    zenith_iono_err_sd: Option<f64>,
    zenith_trop_err_sd: Option<f64>,
    code_track_err_sd: Option<f64>,
    rate_track_err_sd: Option<f64>,
    rx_clock_offset: Option<f64>,
    rx_clock_drift: Option<f64>,
    range_rate_los: Option<RawLos>,
}

#[derive(Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum RawLos {
    Unrotated,
    Rotated,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct RawKf {
    init_att_unc: Option<f64>,
    init_vel_unc: Option<f64>,
    init_pos_unc: Option<f64>,
    init_b_a_unc: Option<f64>,
    init_b_g_unc: Option<f64>,
    gyro_noise_psd: Option<f64>,
    accel_noise_psd: Option<f64>,
    accel_bias_psd: Option<f64>,
    gyro_bias_psd: Option<f64>,
    pos_meas_sd: Option<f64>,
    vel_meas_sd: Option<f64>,
}

/// A validated scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Scenario {
    pub profile: ProfileSource,
    pub mode: Mode,
    pub seed: u64,
    pub imu: ImuErrors,
    pub init: InitErrors,
    pub gnss: GnssConfig,
    pub kf: KfConfig,
}

/// Groves' INS_GNSS_Demo_3 filter tuning (groves-model.md §8.3, §8.7).
pub fn demo3_kf_config() -> KfConfig {
    let d2r = crate::sim::earth::DEG_TO_RAD_GROVES;
    let ug = 9.80665e-6;
    KfConfig {
        init_att_unc: DEG_TO_RAD,
        init_vel_unc: 0.1,
        init_pos_unc: 10.0,
        init_b_a_unc: Vector3::repeat(1000.0 * ug),
        init_b_g_unc: Vector3::repeat(10.0 * d2r / 3600.0),
        gyro_noise_psd: (0.02 * d2r / 60.0f64).powi(2),
        accel_noise_psd: (200.0 * ug).powi(2),
        accel_bias_psd: Vector3::repeat(DEMO_ACCEL_BIAS_PSD),
        gyro_bias_psd: Vector3::repeat(DEMO_GYRO_BIAS_PSD),
        pos_meas_sd: 2.5,
        vel_meas_sd: 0.1,
    }
}

struct Check<'a> {
    path: &'a Path,
}

impl Check<'_> {
    fn finite(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(Error::new(self.path, format!("found {v}; a finite number is required")).in_field(field))
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        let v = self.finite(field, v)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(Error::new(self.path, format!("found {v}; must be >= 0")).in_field(field))
        }
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64> {
        let v = self.finite(field, v)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(Error::new(self.path, format!("found {v}; must be > 0")).in_field(field))
        }
    }
    fn vec3(&self, field: &str, v: Option<[f64; 3]>, default: Vector3<f64>) -> Result<Vector3<f64>> {
        match v {
            None => Ok(default),
            Some(a) => {
                for x in a {
                    self.finite(field, x)?;
                }
                Ok(Vector3::from(a))
            }
        }
    }
    fn mat3(&self, field: &str, v: Option<[[f64; 3]; 3]>) -> Result<Matrix3<f64>> {
        match v {
            None => Ok(Matrix3::zeros()),
            Some(rows) => {
                let mut m = Matrix3::zeros();
                for (i, r) in rows.iter().enumerate() {
                    for (j, x) in r.iter().enumerate() {
                        m[(i, j)] = self.finite(field, *x)?;
                    }
                }
                Ok(m)
            }
        }
    }
}

impl Scenario {
    /// Read and validate a scenario file.
    pub fn read(path: &Path) -> Result<Scenario> {
        let raw: RawScenario = crate::yaml::read_yaml(path)?;
        Scenario::from_raw(raw, path)
    }

    /// Parse and validate scenario text; `path` names it in errors and
    /// anchors a relative profile path (tried against the working
    /// directory first, then the scenario's folder).
    pub fn parse(text: &str, path: &Path) -> Result<Scenario> {
        let raw: RawScenario = crate::yaml::parse_yaml(text, path)?;
        Scenario::from_raw(raw, path)
    }

    fn from_raw(raw: RawScenario, path: &Path) -> Result<Scenario> {
        let c = Check { path };
        let profile = match crate::motion::source::source_of(&raw.profile) {
            b @ ProfileSource::BuiltIn(_) => b,
            ProfileSource::File(p) => {
                // Tried against the working directory, then the scenario's folder.
                let beside = path.parent().filter(|d| !d.as_os_str().is_empty()).map(|d| d.join(&p));
                let resolved = if p.exists() {
                    p
                } else if let Some(q) = beside.as_ref().filter(|q| p.is_relative() && q.exists()) {
                    q.clone()
                } else {
                    let tried = match (&beside, p.is_relative()) {
                        (Some(q), true) => format!(
                            "tried `{}` (from the working directory {}) and `{}` (beside the scenario)",
                            p.display(),
                            std::env::current_dir().map_or("?".into(), |d| d.display().to_string()),
                            q.display()
                        ),
                        _ => format!("`{}` does not exist", p.display()),
                    };
                    return Err(Error::new(
                        path,
                        format!(
                            "the profile file `{}` is not found: {tried}; give a path relative to either, an absolute path, or a built-in motion ({})",
                            p.display(),
                            crate::motion::source::builtin_names_text()
                        ),
                    )
                    .in_field("profile"));
                };
                ProfileSource::File(resolved)
            }
        };
        let i = &raw.imu;
        let imu = ImuErrors {
            b_a: c.vec3("imu.b_a", i.b_a, Vector3::zeros())?,
            b_g: c.vec3("imu.b_g", i.b_g, Vector3::zeros())?,
            m_a: c.mat3("imu.M_a", i.m_a)?,
            m_g: c.mat3("imu.M_g", i.m_g)?,
            g_g: c.mat3("imu.G_g", i.g_g)?,
            accel_noise_root_psd: c.non_negative("imu.accel_noise_root_psd", i.accel_noise_root_psd.unwrap_or(0.0))?,
            gyro_noise_root_psd: c.non_negative("imu.gyro_noise_root_psd", i.gyro_noise_root_psd.unwrap_or(0.0))?,
            accel_quant_level: c.non_negative("imu.accel_quant_level", i.accel_quant_level.unwrap_or(0.0))?,
            gyro_quant_level: c.non_negative("imu.gyro_quant_level", i.gyro_quant_level.unwrap_or(0.0))?,
        };
        let init = InitErrors {
            delta_r_eb_n: c.vec3("init.delta_r_eb_n", raw.init.delta_r_eb_n, Vector3::zeros())?,
            delta_v_eb_n: c.vec3("init.delta_v_eb_n", raw.init.delta_v_eb_n, Vector3::zeros())?,
            delta_eul_nb_n: c.vec3("init.delta_eul_nb_n", raw.init.delta_eul_nb_n, Vector3::zeros())?,
        };
        let d = GnssConfig::groves_demo();
        let g = &raw.gnss;
        let no_sat = g.no_sat.map_or(d.no_sat, |n| n as usize);
        if !(4..=MAX_SATS).contains(&no_sat) {
            return Err(Error::new(path, format!("found {no_sat}; allowed 4 to {MAX_SATS}")).in_field("gnss.no_sat"));
        }
        let deg = |field: &str, v: Option<f64>, dflt: f64| -> Result<f64> {
            v.map_or(Ok(dflt), |x| c.finite(field, x).map(|x| x * DEG_TO_RAD))
        };
        // A field given, else the demo's, checked.
        let nn = |field: &str, v: Option<f64>, dflt: f64| c.non_negative(field, v.unwrap_or(dflt));
        let fin = |field: &str, v: Option<f64>, dflt: f64| c.finite(field, v.unwrap_or(dflt));
        let gnss = GnssConfig {
            epoch_interval: c.positive("gnss.epoch_interval", g.epoch_interval.unwrap_or(d.epoch_interval))?,
            init_est_r_ea_e: c.vec3("gnss.init_est_r_ea_e", g.init_est_r_ea_e, d.init_est_r_ea_e)?,
            no_sat,
            r_os: c.positive("gnss.r_os", g.r_os.unwrap_or(d.r_os))?,
            inclination: deg("gnss.inclination_deg", g.inclination_deg, d.inclination)?,
            const_delta_lambda: deg(
                "gnss.const_delta_lambda_deg",
                g.const_delta_lambda_deg,
                d.const_delta_lambda,
            )?,
            const_delta_t: fin("gnss.const_delta_t", g.const_delta_t, d.const_delta_t)?,
            mask_angle: deg("gnss.mask_angle_deg", g.mask_angle_deg, d.mask_angle)?,
            sis_err_sd: nn("gnss.sis_err_sd", g.sis_err_sd, d.sis_err_sd)?,
            zenith_iono_err_sd: nn("gnss.zenith_iono_err_sd", g.zenith_iono_err_sd, d.zenith_iono_err_sd)?,
            zenith_trop_err_sd: nn("gnss.zenith_trop_err_sd", g.zenith_trop_err_sd, d.zenith_trop_err_sd)?,
            code_track_err_sd: nn("gnss.code_track_err_sd", g.code_track_err_sd, d.code_track_err_sd)?,
            rate_track_err_sd: nn("gnss.rate_track_err_sd", g.rate_track_err_sd, d.rate_track_err_sd)?,
            rx_clock_offset: fin("gnss.rx_clock_offset", g.rx_clock_offset, d.rx_clock_offset)?,
            rx_clock_drift: fin("gnss.rx_clock_drift", g.rx_clock_drift, d.rx_clock_drift)?,
            range_rate_los: match g.range_rate_los {
                None | Some(RawLos::Unrotated) => RangeRateLos::Unrotated,
                Some(RawLos::Rotated) => RangeRateLos::Rotated,
            },
        };
        let dk = demo3_kf_config();
        let k = &raw.kf;
        let kf = KfConfig {
            init_att_unc: c.positive("kf.init_att_unc", k.init_att_unc.unwrap_or(dk.init_att_unc))?,
            init_vel_unc: c.positive("kf.init_vel_unc", k.init_vel_unc.unwrap_or(dk.init_vel_unc))?,
            init_pos_unc: c.positive("kf.init_pos_unc", k.init_pos_unc.unwrap_or(dk.init_pos_unc))?,
            init_b_a_unc: k.init_b_a_unc.map_or(Ok(dk.init_b_a_unc), |v| {
                c.positive("kf.init_b_a_unc", v).map(Vector3::repeat)
            })?,
            init_b_g_unc: k.init_b_g_unc.map_or(Ok(dk.init_b_g_unc), |v| {
                c.positive("kf.init_b_g_unc", v).map(Vector3::repeat)
            })?,
            gyro_noise_psd: c.non_negative("kf.gyro_noise_psd", k.gyro_noise_psd.unwrap_or(dk.gyro_noise_psd))?,
            accel_noise_psd: c.non_negative("kf.accel_noise_psd", k.accel_noise_psd.unwrap_or(dk.accel_noise_psd))?,
            accel_bias_psd: match k.accel_bias_psd {
                Some(v) => Vector3::repeat(c.non_negative("kf.accel_bias_psd", v)?),
                None => dk.accel_bias_psd,
            },
            gyro_bias_psd: match k.gyro_bias_psd {
                Some(v) => Vector3::repeat(c.non_negative("kf.gyro_bias_psd", v)?),
                None => dk.gyro_bias_psd,
            },
            pos_meas_sd: c.positive("kf.pos_meas_sd", k.pos_meas_sd.unwrap_or(dk.pos_meas_sd))?,
            vel_meas_sd: c.positive("kf.vel_meas_sd", k.vel_meas_sd.unwrap_or(dk.vel_meas_sd))?,
        };
        Ok(Scenario {
            profile,
            mode: raw.mode,
            seed: raw.seed.unwrap_or(1),
            imu,
            init,
            gnss,
            kf,
        })
    }
}
