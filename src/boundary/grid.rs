//! The grid of the boundary table: the study's six-dimensional search
//! space (method.md §3) as a subset, extended outward so that the shipped
//! datasheets and their 4- and 64-sensor arrays fall inside.
//!
//! Points are numbered in a fixed order with gyro bias varying fastest
//! (neighbours along gyro bias are consecutive rows, as the refinement
//! along gyro bias wants), then accel bias, gyro noise, accel noise, gyro
//! higher-order level, accel higher-order level.

use crate::mc::point::{ErrorSds, Level};
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// One axis: its name (with the display unit), values in that unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: &'static str,
    pub values: Vec<f64>,
}

/// The six axes, in the order of [`Grid::axes`].
pub const AXIS_NAMES: [&str; 6] = [
    "accel_ho",
    "gyro_ho",
    "accel_noise_ug_rthz",
    "gyro_noise_deg_rth",
    "accel_bias_mg",
    "gyro_bias_deg_h",
];

/// A product grid over the six dimensions.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// accel_ho and gyro_ho hold level indices 0..=5 (tactical ..
    /// extreme); the others values in their display unit.
    pub axes: [Axis; 6],
}

/// `v` rounded to 4 significant digits, so that grid and ladder values
/// read the same in every file and on every machine.
fn four_digits(v: f64) -> f64 {
    format!("{v:.3e}").parse().unwrap_or(v)
}

/// `a * r^k` for k in `ks`, to 4 significant digits.
fn geometric(a: f64, r: f64, ks: std::ops::RangeInclusive<i32>) -> Vec<f64> {
    ks.map(|k| four_digits(a * r.powi(k))).collect()
}

/// The refinement ladder's ratio: 10 % steps in gyro bias, as the study
/// located its edges (method.md §3).
pub const LADDER_RATIO: f64 = 1.1;

/// The most values one axis of a grid may hold.
/// Engineering choice (boundary/README.md, a grid of one's own): about six times the shipped
/// grid's longest axis (11 values).
pub const MAX_AXIS_VALUES: usize = 64;

/// The most points a grid may hold: about 4x the shipped grid (a build at
/// the shipped speed takes days), and few enough that a table over it is
/// held in memory in well under 100 MB.
/// Engineering choice (boundary/README.md).
pub const MAX_GRID_POINTS: usize = 500_000;

impl Grid {
    /// The shipped grid. The study's values (method.md §3) and the
    /// extension, the least that takes in the shipped datasheets and their
    /// 4- and 64-sensor arrays (0.125 mg, 0.125 deg/h and 3 deg/rth at the
    /// extremes) while the build of both profiles stays near two hours:
    /// - accel bias: the study's 7 log-spaced values 1-100 mg (ratio
    ///   10^(1/3)), one more step up (215 mg), and 0.1 and 0.32 mg below
    ///   (10 values);
    /// - gyro bias: the study's 9 log-spaced values 10 deg/h - 20 deg/s
    ///   (ratio 7200^(1/8)), and 0.1 and 1 deg/h below (11);
    /// - accel noise: the study's 100-500 ug/rtHz in 5 linear steps (a
    ///   lower noise, as the quieter parts and most arrays have, is read
    ///   at the least with its measured spread: see the lookup);
    /// - gyro noise: the study's 5 log-spaced values 0.01-1.8 deg/rth
    ///   (ratio 180^(1/4)) and one more step up, 6.6 deg/rth (6);
    /// - the study's five higher-order levels of each sensor and one
    ///   beyond, `extreme` (4 % scale factor, 2 % cross-axis, 360 deg/h/g),
    ///   which the uncalibrated consumer datasheets need (6).
    pub fn shipped() -> Grid {
        Grid {
            axes: [
                Axis {
                    name: AXIS_NAMES[0],
                    values: (0..6).map(f64::from).collect(),
                },
                Axis {
                    name: AXIS_NAMES[1],
                    values: (0..6).map(f64::from).collect(),
                },
                Axis {
                    name: AXIS_NAMES[2],
                    values: vec![100.0, 200.0, 300.0, 400.0, 500.0],
                },
                Axis {
                    name: AXIS_NAMES[3],
                    values: geometric(0.01, 180f64.powf(0.25), 0..=5),
                },
                Axis {
                    name: AXIS_NAMES[4],
                    values: [vec![0.1, 0.3162], geometric(1.0, 10f64.powf(1.0 / 3.0), 0..=7)].concat(),
                },
                Axis {
                    name: AXIS_NAMES[5],
                    values: [vec![0.1, 1.0], geometric(10.0, 7200f64.powf(0.125), 0..=8)].concat(),
                },
            ],
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.axes.iter().map(|a| a.values.len()).product()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis indices of point `index` (gyro bias fastest).
    pub fn coords(&self, mut index: usize) -> [usize; 6] {
        let mut c = [0; 6];
        for i in (0..6).rev() {
            let n = self.axes[i].values.len();
            c[i] = index % n;
            index /= n;
        }
        c
    }

    /// The index of the point at axis indices `c`.
    pub fn index(&self, c: &[usize; 6]) -> usize {
        c.iter()
            .zip(&self.axes)
            .fold(0, |acc, (&ci, a)| acc * a.values.len() + ci)
    }

    /// The point's values in display units.
    pub fn values(&self, index: usize) -> [f64; 6] {
        let c = self.coords(index);
        std::array::from_fn(|i| self.axes[i].values[c[i]])
    }

    /// The point's SDs (SI): isotropic biases and noises, higher-order
    /// errors by level, the fixed quantization levels (method.md §3).
    pub fn sds(&self, index: usize) -> ErrorSds {
        self.sds_at(index, self.values(index)[5])
    }

    /// The SDs of point `index` with its gyro bias SD set to
    /// `gyro_bias_deg_h` (a refinement point on the ladder above it).
    pub fn sds_at(&self, index: usize, gyro_bias_deg_h: f64) -> ErrorSds {
        let v = self.values(index);
        ErrorSds::from_levels(
            v[4] * 1e-3 * G_0,
            gyro_bias_deg_h * DEG_TO_RAD / 3600.0,
            v[2] * 1e-6 * G_0,
            v[3] * DEG_TO_RAD / 60.0,
            Level::ALL[v[0] as usize],
            Level::ALL[v[1] as usize],
        )
    }

    /// The ladder steps strictly between point `lower` and its neighbour
    /// up the gyro-bias axis: the largest k with lower's bias x 1.1^k
    /// below the neighbour's (0 at the axis' top).
    pub fn ladder_steps(&self, lower: usize) -> u32 {
        let axis = &self.axes[5].values;
        let i = self.coords(lower)[5];
        if i + 1 >= axis.len() {
            return 0;
        }
        let steps = (axis[i + 1] / axis[i]).ln() / LADDER_RATIO.ln();
        let k = steps.floor() as u32;
        // A neighbour exactly on the ladder is not a step of it.
        if self.ladder_value(lower, k) >= axis[i + 1] * (1.0 - 1e-9) {
            k.saturating_sub(1)
        } else {
            k
        }
    }

    /// The gyro bias (deg/h, 4 significant digits) `step` rungs above
    /// point `lower`.
    pub fn ladder_value(&self, lower: usize, step: u32) -> f64 {
        let g = self.axes[5].values[self.coords(lower)[5]];
        if step == 0 {
            g
        } else {
            four_digits(g * LADDER_RATIO.powi(step as i32))
        }
    }

    /// Read a grid back from a table's `# grid NAME: v1 v2 ...` lines,
    /// among the leading `#` lines of `lines` (the six axes in order, each
    /// ascending, levels 0-5, the others finite and > 0), bounded before
    /// anything is allocated for its points: at most [`MAX_AXIS_VALUES`]
    /// values per axis and [`MAX_GRID_POINTS`] points. Err gives the line
    /// (1-based, where one is to blame) and what is wrong with it.
    pub fn from_header<'a>(lines: impl IntoIterator<Item = &'a str>) -> Result<Grid, (Option<usize>, String)> {
        use crate::fmt::clip;
        let mut axes = Vec::new();
        let mut last_line = None;
        for (n, line) in lines.into_iter().enumerate() {
            if !line.starts_with('#') {
                break;
            }
            let Some(rest) = line.strip_prefix("# grid ") else {
                continue;
            };
            let at = Some(n + 1);
            let k = axes.len();
            let (name, vals) = rest
                .split_once(": ")
                .ok_or_else(|| (at, format!("`{}` is not `# grid NAME: v1 v2 ...`", clip(line, 80))))?;
            if k >= 6 || AXIS_NAMES[k] != name {
                let want = AXIS_NAMES
                    .get(k)
                    .map_or("no more axes".to_string(), |a| format!("`{a}`"));
                return Err((
                    at,
                    format!(
                        "axis `{}` where {want} belongs: the six `# grid` lines are {} in that order",
                        clip(name, 40),
                        AXIS_NAMES.join(", ")
                    ),
                ));
            }
            let count = vals.split(' ').count();
            if count > MAX_AXIS_VALUES {
                return Err((at, format!("{count} values on axis {name}: at most {MAX_AXIS_VALUES}")));
            }
            let mut values = Vec::with_capacity(count);
            for v in vals.split(' ') {
                let x: f64 = v
                    .parse()
                    .map_err(|_| (at, format!("`{}` on axis {name} is not a number", clip(v, 40))))?;
                let bad = if k < 2 {
                    (x.fract() != 0.0 || !(0.0..=5.0).contains(&x))
                        .then(|| "levels are 0-5 (tactical, low, medium, high, very-high, extreme)".to_string())
                } else {
                    (!(x.is_finite() && x > 0.0)).then(|| "values are finite and > 0".to_string())
                };
                if let Some(why) = bad {
                    return Err((at, format!("`{}` on axis {name}: {why}", clip(v, 40))));
                }
                if let Some(&prev) = values.last()
                    && x <= prev
                {
                    return Err((
                        at,
                        format!(
                            "`{}` after `{}` on axis {name}: values ascend",
                            clip(v, 40),
                            crate::fmt::fmt_g(prev)
                        ),
                    ));
                }
                values.push(x);
            }
            axes.push(Axis {
                name: AXIS_NAMES[k],
                values,
            });
            last_line = at;
        }
        let k = axes.len();
        let axes: [Axis; 6] = axes.try_into().map_err(|_| {
            (
                None,
                format!(
                    "{k} of the six `# grid NAME: v1 v2 ...` lines (missing `{}`); they are {} in that order",
                    AXIS_NAMES[k],
                    AXIS_NAMES.join(", ")
                ),
            )
        })?;
        let points = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.values.len()));
        match points {
            Some(n) if n <= MAX_GRID_POINTS => Ok(Grid { axes }),
            _ => Err((
                last_line,
                format!(
                    "the grid has {} points: at most {MAX_GRID_POINTS} (the shipped one has {})",
                    axes.iter()
                        .map(|a| a.values.len().to_string())
                        .collect::<Vec<_>>()
                        .join(" x "),
                    Grid::shipped().len()
                ),
            )),
        }
    }

    /// The grid as header lines (`# grid NAME: v1 v2 ...`), the form the
    /// table files record and [`Grid::from_header`] reads back.
    pub fn header_lines(&self) -> Vec<String> {
        self.axes
            .iter()
            .map(|a| {
                let vals: Vec<String> = a.values.iter().map(|&v| crate::fmt::fmt_g(v)).collect();
                format!("# grid {}: {}", a.name, vals.join(" "))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_study_grid_is_a_subset() {
        let g = Grid::shipped();
        let has = |axis: usize, v: f64| g.axes[axis].values.iter().any(|&x| (x - v).abs() <= 1e-3 * v);
        // method.md §3: 7 accel biases 1-100 mg, 9 gyro biases 10 deg/h -
        // 20 deg/s, 5 accel noises 100-500, 5 gyro noises 0.01-1.8.
        for k in 0..7 {
            assert!(has(4, 10f64.powf(k as f64 / 3.0)), "accel bias {k}");
        }
        for k in 0..9 {
            assert!(has(5, 10.0 * 7200f64.powf(k as f64 / 8.0)), "gyro bias {k}");
        }
        assert!(has(5, 72000.0) && has(3, 1.8) && has(3, 0.01));
        for v in [100.0, 200.0, 300.0, 400.0, 500.0] {
            assert!(has(2, v));
        }
        assert_eq!(g.len(), 6 * 6 * 5 * 6 * 10 * 11);
        // Each axis ascends (the lookup's interpolation needs it).
        for a in &g.axes {
            assert!(a.values.windows(2).all(|w| w[0] < w[1]), "{}", a.name);
        }
    }

    #[test]
    fn index_and_coords_are_inverse_and_gyro_bias_runs_fastest() {
        let g = Grid::shipped();
        for i in [0, 1, 10, 11, 999, g.len() - 1] {
            assert_eq!(g.index(&g.coords(i)), i);
        }
        assert_eq!(g.coords(1)[5], 1);
        assert_eq!(g.coords(11)[4], 1);
    }

    #[test]
    fn the_ladder_steps_stay_below_the_upper_neighbour() {
        let g = Grid::shipped();
        // 10 -> 30.37 deg/h: 1.1^11 = 2.85 < 3.037 < 1.1^12.
        let lower = g.index(&[0, 0, 0, 0, 0, 2]);
        assert_eq!(g.ladder_steps(lower), 11);
        assert_eq!(g.ladder_value(lower, 1), 11.0);
        assert!(g.ladder_value(lower, 11) < g.axes[5].values[3]);
        // 0.1 -> 1 deg/h: 1.1^24 = 9.85.
        assert_eq!(g.ladder_steps(g.index(&[0, 0, 0, 0, 0, 0])), 24);
        assert_eq!(g.ladder_steps(g.index(&[0, 0, 0, 0, 0, 10])), 0, "the top has none");
        assert_eq!(Grid::from_header(g.header_lines().iter().map(String::as_str)), Ok(g));
    }
}
