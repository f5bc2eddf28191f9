//! The table's edge rules and the measurement behind each (boundary/README.md).
//!
//! Where the table reads a sensor somewhere it did not compute (a noise,
//! bias or higher-order figure below the grid's least, a finer
//! quantization, biases that differ by axis, a point between grid
//! points or between higher-order levels), the true score may differ
//! from the one read. Each [`Rule`]'s [`Spread`] is the range of
//! true / read that a Monte Carlo measured, recorded row by row in
//! `boundary/edge-rules.tsv` (`examples/table_rules.rs`, the grid's edge
//! rules) and `boundary/table-error.tsv` (`examples/table_error.rs`,
//! interpolation and placement against the shipped tables), widened by
//! 1 % each way and rounded outward to 0.01. A test (`tests/it/boundary.rs`)
//! recomputes each range from the record, checks each constant against
//! it and re-runs rows of the record.

use crate::mc::point::ErrorSds;

/// How far the true score may lie from the one read, as a range of
/// ratios (true / read).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    pub lo: f64,
    pub hi: f64,
}

impl Spread {
    pub const NONE: Spread = Spread { lo: 1.0, hi: 1.0 };

    /// Both rules at once: the ranges multiply.
    pub fn and(self, o: Spread) -> Spread {
        Spread {
            lo: self.lo * o.lo,
            hi: self.hi * o.hi,
        }
    }

    /// The spread a measured range of ratios gives: widened by 1 % each
    /// way, rounded outward to 0.01.
    pub fn from_measured(lo: f64, hi: f64) -> Spread {
        Spread {
            lo: (lo / 1.01 * 100.0).floor() / 100.0,
            hi: (hi * 1.01 * 100.0).ceil() / 100.0,
        }
    }
}

/// One way of reading a sensor the table did not compute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Rule {
    /// Accelerometer noise below the grid's least, read at the least.
    LowAccelNoise,
    /// Gyro noise below the grid's least, read at the least.
    LowGyroNoise,
    /// A quantization finer than the table's (an array's), read at the
    /// table's.
    FinerQuant,
    /// Higher-order figures below tactical, read at tactical.
    BelowTactical,
    /// Accelerometer bias below the grid's least, read at the least.
    LowAccelBias,
    /// Gyro bias below the grid's least, read at the least.
    LowGyroBias,
    /// Biases that differ by axis, read as isotropic at the largest.
    PerAxisBias,
    /// A point between grid points, interpolated in the logs.
    Interpolation,
    /// Higher-order figures between levels whose answers agree, read as
    /// the best guess between them.
    BetweenLevels,
}

impl Rule {
    pub const ALL: [Rule; 9] = [
        Rule::LowAccelNoise,
        Rule::LowGyroNoise,
        Rule::FinerQuant,
        Rule::BelowTactical,
        Rule::LowAccelBias,
        Rule::LowGyroBias,
        Rule::PerAxisBias,
        Rule::Interpolation,
        Rule::BetweenLevels,
    ];

    /// The name in the measurement files.
    pub fn name(self) -> &'static str {
        match self {
            Rule::LowAccelNoise => "low_accel_noise",
            Rule::LowGyroNoise => "low_gyro_noise",
            Rule::FinerQuant => "finer_quant",
            Rule::BelowTactical => "below_tactical",
            Rule::LowAccelBias => "low_accel_bias",
            Rule::LowGyroBias => "low_gyro_bias",
            Rule::PerAxisBias => "per_axis_bias",
            Rule::Interpolation => "interpolation",
            Rule::BetweenLevels => "between_levels",
        }
    }

    pub fn parse(s: &str) -> Option<Rule> {
        Rule::ALL.into_iter().find(|r| r.name() == s)
    }

    /// Whether the rule is measured and applied per profile: the
    /// table's own reading (interpolation, placement between levels)
    /// errs as far as its profile's scores are irregular, the
    /// quadcopter's more than the car's.
    pub fn per_profile(self) -> bool {
        matches!(self, Rule::Interpolation | Rule::BetweenLevels)
    }

    /// The spread the lookup uses on a table of `profile`: the measured
    /// range ([`MEASURED`]; for a per-profile rule, that profile's rows),
    /// widened by 1 % and rounded outward. A table of another motion gets
    /// the wider of the two.
    pub fn spread(self, profile: &str) -> Spread {
        Spreads::SHIPPED.of(self, profile)
    }

    /// The measurement file a rule's rows are recorded in.
    pub fn record(self) -> &'static str {
        self.measurement().record
    }

    /// Its entry in [`MEASURED`].
    pub fn measurement(self) -> &'static Measurement {
        MEASURED
            .iter()
            .find(|m| m.rule == self)
            .expect("every rule is measured")
    }
}

/// One edge rule's measured spread, as data: the record its rows are in
/// (and the script that wrote it) and the range on each built-in profile
/// (the same on both where the rule is not [`Rule::per_profile`]).
#[derive(Clone, Copy, Debug)]
pub struct Measurement {
    pub rule: Rule,
    pub record: &'static str,
    pub car: Spread,
    pub quadcopter: Spread,
}

/// The spreads a lookup applies, one [`Measurement`] per rule: the
/// shipped ones ([`Spreads::SHIPPED`]), or others fitted on part of a
/// record, to test how well a fit carries to the points it was not
/// fitted on.
#[derive(Clone, Copy, Debug)]
pub struct Spreads<'a>(pub &'a [Measurement]);

impl Spreads<'_> {
    /// The spreads measured on the records ([`MEASURED`]).
    pub const SHIPPED: Spreads<'static> = Spreads(&MEASURED);

    /// `rule`'s spread on a table of `profile` (the wider of the two
    /// built-in profiles' on another motion's).
    pub fn of(&self, rule: Rule, profile: &str) -> Spread {
        let m = self.0.iter().find(|m| m.rule == rule).expect("every rule is measured");
        match profile {
            "car" => m.car,
            "quadcopter" => m.quadcopter,
            _ => Spread {
                lo: m.car.lo.min(m.quadcopter.lo),
                hi: m.car.hi.max(m.quadcopter.hi),
            },
        }
    }
}

const EDGE_RULES: &str = "boundary/edge-rules.tsv (examples/table_rules.rs)";
const TABLE_ERROR: &str = "boundary/table-error.tsv (examples/table_error.rs)";

const fn both(lo: f64, hi: f64) -> (Spread, Spread) {
    (Spread { lo, hi }, Spread { lo, hi })
}

const fn measured(rule: Rule, record: &'static str, (car, quadcopter): (Spread, Spread)) -> Measurement {
    Measurement {
        rule,
        record,
        car,
        quadcopter,
    }
}

/// Every rule's measured spread; `tests/it/boundary.rs` recomputes each
/// from its record.
pub const MEASURED: [Measurement; 9] = [
    measured(Rule::LowAccelNoise, EDGE_RULES, both(0.96, 1.05)),
    measured(Rule::LowGyroNoise, EDGE_RULES, both(0.98, 1.02)),
    measured(Rule::FinerQuant, EDGE_RULES, both(0.98, 1.05)),
    measured(Rule::BelowTactical, EDGE_RULES, both(0.65, 1.15)),
    measured(Rule::LowAccelBias, EDGE_RULES, both(0.96, 1.04)),
    measured(Rule::LowGyroBias, EDGE_RULES, both(0.98, 1.02)),
    measured(Rule::PerAxisBias, EDGE_RULES, both(0.16, 1.16)),
    measured(
        Rule::Interpolation,
        TABLE_ERROR,
        (Spread { lo: 0.68, hi: 1.18 }, Spread { lo: 0.37, hi: 1.16 }),
    ),
    measured(
        Rule::BetweenLevels,
        TABLE_ERROR,
        (Spread { lo: 0.52, hi: 2.09 }, Spread { lo: 0.35, hi: 2.98 }),
    ),
];

/// The sensor's 15 figures (SI) as one comma-separated field of the
/// measurement files: accel bias x y z, gyro bias x y z, accel noise,
/// gyro noise, accel scale factor, cross-axis, gyro scale factor,
/// cross-axis, g-sensitivity, accel and gyro quantization. Shortest
/// round-trip decimals, so a row re-runs exactly.
pub fn sensor_field(s: &ErrorSds) -> String {
    s.figures().map(|x| format!("{x:?}")).join(",")
}

/// The sensor of a [`sensor_field`] (None: not 15 finite numbers >= 0).
pub fn parse_sensor_field(f: &str) -> Option<ErrorSds> {
    let v: Vec<f64> = f.split(',').map(|x| x.parse().ok()).collect::<Option<_>>()?;
    let v: [f64; 15] = v.try_into().ok()?;
    (v.iter().all(|x| x.is_finite() && *x >= 0.0)).then(|| ErrorSds::from_figures(v))
}

/// One row of a measurement file: the rule, the profile, the score read
/// and the true one (infinite: some run diverged), and the sensor.
#[derive(Clone, Debug)]
pub struct Measured {
    pub rule: Rule,
    pub profile: String,
    /// What the rule reads: the grid point's score (`reference`, the
    /// grid index it was computed at) or the table's answer.
    pub read: f64,
    pub reference: Option<usize>,
    pub truth: f64,
    pub sensor: ErrorSds,
}

impl Measured {
    /// The header line of a measurement file's rows.
    pub const HEADER: &'static str = "rule\tprofile\treference\tread\ttrue\tratio\tsensor";

    /// true / read (infinite where the true runs diverged).
    pub fn ratio(&self) -> f64 {
        self.truth / self.read
    }

    /// The row as a line of the file.
    pub fn line(&self) -> String {
        format!(
            "{}\t{}\t{}\t{}\t{}\t{:.4}\t{}",
            self.rule.name(),
            self.profile,
            self.reference.map_or("-".into(), |i| i.to_string()),
            self.read,
            self.truth,
            self.ratio(),
            sensor_field(&self.sensor)
        )
    }

    /// The rows of a measurement file (`#` lines and the header skipped);
    /// Err names the line that does not parse.
    pub fn read_all(text: &str) -> Result<Vec<Measured>, String> {
        let mut out = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.starts_with('#') || line == Self::HEADER || line.is_empty() {
                continue;
            }
            let bad = || format!("line {}: not a measurement row: `{line}`", n + 1);
            let f: Vec<&str> = line.split('\t').collect();
            if f.len() != 7 {
                return Err(bad());
            }
            let score = |x: &str| x.parse::<f64>().ok().filter(|v| *v > 0.0);
            out.push(Measured {
                rule: Rule::parse(f[0]).ok_or_else(bad)?,
                profile: f[1].to_string(),
                reference: if f[2] == "-" {
                    None
                } else {
                    Some(f[2].parse().map_err(|_| bad())?)
                },
                read: score(f[3]).filter(|v| v.is_finite()).ok_or_else(bad)?,
                truth: score(f[4]).ok_or_else(bad)?,
                sensor: parse_sensor_field(f[6]).ok_or_else(bad)?,
            });
        }
        Ok(out)
    }
}

/// The measured range of true / read over `rows` of `rule`: (least,
/// greatest, rows, rows whose true runs diverged). The diverged rows are
/// counted, not ranged: a rule whose cut sensor diverges is reported so.
/// `profile`: that profile's rows only (None: every row).
pub fn measured_range(rows: &[Measured], rule: Rule, profile: Option<&str>) -> (f64, f64, usize, usize) {
    let mut lo = f64::INFINITY;
    let mut hi = 0.0f64;
    let (mut n, mut diverged) = (0, 0);
    for r in rows
        .iter()
        .filter(|r| r.rule == rule && profile.is_none_or(|p| r.profile == p))
    {
        n += 1;
        let x = r.ratio();
        if x.is_finite() {
            lo = lo.min(x);
            hi = hi.max(x);
        } else {
            diverged += 1;
        }
    }
    (lo, hi, n, diverged)
}
