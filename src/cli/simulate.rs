//! `imucheck simulate`: one Monte Carlo point with every parameter
//! explicit (interface.md). Arguments are parsed here, with their units,
//! into a validated [`PointSpec`]; output as a table or JSON.

use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, ValueEnum};
use nalgebra::Vector3;

use crate::cli::options::{RunOptions, level, quantity};
use crate::error::{Error, Result};
use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use crate::mc::point::{AccelHigherOrder, ErrorSds, GyroHigherOrder};
use crate::motion::source::ProfileSource;
use crate::report::point::{JsonPoint, table};
use crate::units::Dimension;

/// Output format of `simulate`.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum SimFormat {
    Table,
    Json,
}

/// The options of `imucheck simulate` ("low": strings as typed).
#[derive(Args, Debug, Clone)]
#[command(after_help = crate::units::UNITS_HELP)]
pub struct SimulateArgs {
    /// Truth motion: a built-in one (car, quadcopter, robot, fixed-wing) or a motion file
    /// (motion script, gnss-ins-sim definition, Groves CSV).
    #[arg(long, default_value = "car")]
    pub profile: String,
    #[command(flatten)]
    pub run: RunOptions,
    /// Accelerometer bias SD, e.g. `1 mg`, or per axis `1 mg,1 mg,2 mg`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_bias: Option<String>,
    /// Gyro bias SD, e.g. `10 deg/h`, or per axis `[10 deg/h, 10 deg/h, 20 deg/h]`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_bias: Option<String>,
    /// Accelerometer noise root-PSD, e.g. `100 ug/rtHz`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_noise: Option<String>,
    /// Gyro noise root-PSD, e.g. `0.01 deg/rth`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_noise: Option<String>,
    /// Accelerometer higher-order level: tactical, low, medium, high, very-high, extreme.
    #[arg(long)]
    pub accel_ho: Option<String>,
    /// Accelerometer scale-factor SD, e.g. `0.06 %` (with --accel-cross, instead of --accel-ho).
    #[arg(long, allow_hyphen_values = true)]
    pub accel_sf: Option<String>,
    /// Accelerometer cross-axis SD, e.g. `0.025 %` or `0.1 deg`.
    #[arg(long, allow_hyphen_values = true)]
    pub accel_cross: Option<String>,
    /// Gyro higher-order level: tactical, low, medium, high, very-high, extreme.
    #[arg(long)]
    pub gyro_ho: Option<String>,
    /// Gyro scale-factor SD (with --gyro-cross and --gyro-g, instead of --gyro-ho).
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_sf: Option<String>,
    /// Gyro cross-axis SD.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_cross: Option<String>,
    /// Gyro g-dependent bias SD, e.g. `1 deg/h/g`.
    #[arg(long, allow_hyphen_values = true)]
    pub gyro_g: Option<String>,
    /// Accelerometer quantization level (0 for none).
    #[arg(long, default_value = "0.01 m/s^2", allow_hyphen_values = true)]
    pub accel_quant: String,
    /// Gyro quantization level (0 for none).
    #[arg(long, default_value = "2e-4 rad/s", allow_hyphen_values = true)]
    pub gyro_quant: String,
    /// Tune the filter as for this accelerometer bias SD (a retuning: P0 and random walk as for
    /// a worse sensor), per axis as --accel-bias; the truth stays --accel-bias. For an array, the
    /// SD of the averaged output.
    #[arg(long, allow_hyphen_values = true)]
    pub tune_accel_bias: Option<String>,
    /// Tune the filter as for this gyro bias SD (see --tune-accel-bias).
    #[arg(long, allow_hyphen_values = true)]
    pub tune_gyro_bias: Option<String>,
    /// Average N identical triads: every SD, noise root-PSD and the
    /// quantization levels divided by sqrt(N), as `check --array`.
    #[arg(long, default_value = "1")]
    pub array: String,
    /// Output format.
    #[arg(long, value_enum, default_value = "table")]
    pub format: SimFormat,
    /// Also draw the worst state's RMSE, 2 sigma and a few runs to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// The filter: basic (the study's 15 states), sf (21: + scale factors), sfc (33: + the full
    /// scale-factor and cross-coupling matrices), full (42: + the gyro g-dependence); scored on
    /// the 15 basic states, a richer filter's bias states as the observable combinations
    /// (docs/method.md §1 "Richer filters").
    #[arg(long, default_value = "basic")]
    pub filter: String,
}

impl SimulateArgs {
    /// The validated point and its profile source ("high" layer, SI).
    pub fn validate(&self) -> Result<(ProfileSource, PointSpec)> {
        let (runs, seed, mut tuning) = self.run.validate()?;
        if self.tune_accel_bias.is_some() {
            tuning.tune_accel_bias = Some(per_axis(
                "--tune-accel-bias",
                &self.tune_accel_bias,
                Dimension::Acceleration,
                "1 mg",
            )?);
        }
        if self.tune_gyro_bias.is_some() {
            tuning.tune_gyro_bias = Some(per_axis(
                "--tune-gyro-bias",
                &self.tune_gyro_bias,
                Dimension::AngularRate,
                "10 deg/h",
            )?);
        }
        let accel_ho = match (&self.accel_ho, &self.accel_sf, &self.accel_cross) {
            (Some(l), None, None) => level("--accel-ho", l)?.accel(),
            (None, sf @ Some(_), cross @ Some(_)) => AccelHigherOrder {
                scale_factor: quantity("--accel-sf", sf, Dimension::Ratio, "0.06 %")?,
                cross_axis: quantity("--accel-cross", cross, Dimension::RatioOrAngle, "0.025 %")?,
            },
            (Some(_), _, _) => {
                return Err(Error::flag(
                    "--accel-ho",
                    "give either --accel-ho or --accel-sf with --accel-cross, not both",
                ));
            }
            (None, None, None) => {
                return Err(Error::flag(
                    "--accel-ho",
                    "is required (or --accel-sf with --accel-cross): tactical, low, medium, high, very-high, extreme",
                ));
            }
            (None, None, Some(_)) => return Err(Error::flag("--accel-sf", "is required with --accel-cross")),
            (None, Some(_), None) => return Err(Error::flag("--accel-cross", "is required with --accel-sf")),
        };
        let gyro_ho = match (&self.gyro_ho, &self.gyro_sf, &self.gyro_cross, &self.gyro_g) {
            (Some(l), None, None, None) => level("--gyro-ho", l)?.gyro(),
            (None, Some(_), Some(_), Some(_)) => GyroHigherOrder {
                scale_factor: quantity("--gyro-sf", &self.gyro_sf, Dimension::Ratio, "0.03 %")?,
                cross_axis: quantity("--gyro-cross", &self.gyro_cross, Dimension::RatioOrAngle, "0.02 %")?,
                g_sensitivity: quantity("--gyro-g", &self.gyro_g, Dimension::GSensitivity, "1 deg/h/g")?,
            },
            (Some(_), _, _, _) => {
                return Err(Error::flag(
                    "--gyro-ho",
                    "give either --gyro-ho or --gyro-sf, --gyro-cross and --gyro-g, not both",
                ));
            }
            (None, None, None, None) => {
                return Err(Error::flag(
                    "--gyro-ho",
                    "is required (or --gyro-sf, --gyro-cross and --gyro-g): tactical, low, medium, high, very-high, extreme",
                ));
            }
            (None, sf, cross, _) => {
                let missing = if sf.is_none() {
                    "--gyro-sf"
                } else if cross.is_none() {
                    "--gyro-cross"
                } else {
                    "--gyro-g"
                };
                return Err(Error::flag(
                    missing,
                    "is required with the other explicit gyro higher-order options",
                ));
            }
        };
        let quant = |flag: &str, text: &str, dim: Dimension, example: &str| {
            if text.trim() == "0" {
                Ok(0.0)
            } else {
                quantity(flag, &Some(text.to_string()), dim, example)
            }
        };
        let array = crate::cli::options::array_size(&self.array)?;
        let typed = ErrorSds {
            accel_bias: per_axis("--accel-bias", &self.accel_bias, Dimension::Acceleration, "1 mg")?,
            gyro_bias: per_axis("--gyro-bias", &self.gyro_bias, Dimension::AngularRate, "10 deg/h")?,
            accel_noise: quantity("--accel-noise", &self.accel_noise, Dimension::AccelNoise, "100 ug/rtHz")?,
            gyro_noise: quantity("--gyro-noise", &self.gyro_noise, Dimension::RateNoise, "0.01 deg/rth")?,
            accel_ho,
            gyro_ho,
            accel_quant: quant(
                "--accel-quant",
                &self.accel_quant,
                Dimension::Acceleration,
                "0.01 m/s^2",
            )?,
            gyro_quant: quant("--gyro-quant", &self.gyro_quant, Dimension::AngularRate, "2e-4 rad/s")?,
        };
        // The datasheets' physical limits, flag by flag.
        for (flag, field, x, text) in [
            (
                "--accel-bias",
                "accelerometer.bias",
                typed.accel_bias.max(),
                &self.accel_bias,
            ),
            ("--gyro-bias", "gyroscope.bias", typed.gyro_bias.max(), &self.gyro_bias),
            (
                "--accel-noise",
                "accelerometer.noise",
                typed.accel_noise,
                &self.accel_noise,
            ),
            ("--gyro-noise", "gyroscope.noise", typed.gyro_noise, &self.gyro_noise),
            (
                "--accel-sf",
                "accelerometer.scale_factor",
                typed.accel_ho.scale_factor,
                &self.accel_sf,
            ),
            (
                "--accel-cross",
                "accelerometer.cross_axis",
                typed.accel_ho.cross_axis,
                &self.accel_cross,
            ),
            (
                "--gyro-sf",
                "gyroscope.scale_factor",
                typed.gyro_ho.scale_factor,
                &self.gyro_sf,
            ),
            (
                "--gyro-cross",
                "gyroscope.cross_axis",
                typed.gyro_ho.cross_axis,
                &self.gyro_cross,
            ),
            (
                "--gyro-g",
                "gyroscope.g_sensitivity",
                typed.gyro_ho.g_sensitivity,
                &self.gyro_g,
            ),
        ] {
            if let Some(why) = crate::datasheet::beyond_physical(field, x) {
                let text = text.as_deref().unwrap_or("");
                return Err(Error::flag(flag, format!("found `{text}`, which {why}")));
            }
        }
        let sds = typed.array(array);
        if let Some(p) = &self.plot {
            crate::report::svg::check_plot_path("--plot", p)?;
        }
        let source = crate::motion::source::source_of(&self.profile);
        Ok((
            source,
            PointSpec {
                sds,
                tuning,
                runs,
                seed,
                filter: crate::cli::options::filter_variant(&self.filter)?,
            },
        ))
    }
}

/// A bias SD for all axes, or x, y, z (`a,b,c` or `[a, b, c]`).
fn per_axis(flag: &str, v: &Option<String>, dim: Dimension, example: &str) -> Result<Vector3<f64>> {
    let Some(text) = v else {
        return quantity(flag, v, dim, example).map(Vector3::repeat);
    };
    let inner = text.trim().trim_start_matches('[').trim_end_matches(']');
    let parts: Vec<&str> = inner.split(',').collect();
    match parts.len() {
        1 => quantity(flag, &Some(inner.to_string()), dim, example).map(Vector3::repeat),
        3 => {
            let q = |i: usize| quantity(flag, &Some(parts[i].trim().to_string()), dim, example);
            Ok(Vector3::new(q(0)?, q(1)?, q(2)?))
        }
        n => Err(Error::flag(
            flag,
            format!("`{text}` has {n} values; give one, or three for x, y, z (e.g. `{example},{example},{example}`)"),
        )),
    }
}

/// Run `simulate`: print the result; exit status 0 pass, 1 fail.
pub fn cmd_simulate(args: &SimulateArgs) -> Result<i32> {
    let (source, spec) = args.validate()?;
    // A verdict's motion: long enough for the filter to settle.
    let motion = match &source {
        ProfileSource::BuiltIn(n) => crate::motion::source::load_motion(n)?,
        ProfileSource::File(p) => crate::motion::source::read_motion(p)?,
    };
    for w in &motion.warnings {
        eprintln!("imucheck: warning: {}: {w}", motion.name);
    }
    let profile = motion.profile;
    let name = match &source {
        ProfileSource::BuiltIn(n) => n.clone(),
        ProfileSource::File(p) => p.display().to_string(),
    };
    let prep = PreparedProfile::new(&name, &profile)?;
    let start = Instant::now();
    let result = run_point(&prep, &spec);
    let elapsed = start.elapsed().as_secs_f64();
    match args.format {
        SimFormat::Table => crate::out!("{}", table(&result, elapsed)),
        SimFormat::Json => {
            let json = serde_json::to_string_pretty(&JsonPoint::new(&result, elapsed))
                .map_err(|e| Error::new("<stdout>", e.to_string()))?;
            crate::outln!("{json}");
        }
    }
    if let Some(path) = &args.plot {
        crate::files::replace_file(path, &crate::report::trace_plot::point_svg(&result))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(if result.pass { 0 } else { 1 })
}
