//! Where a sensor sits on the grid: its higher-order errors on the six
//! levels (the level at or above, at or below, and its fractional place
//! on the ladder), its continuous coordinates in the grid's units and
//! where they fall on an axis, and how far a parameter may grow before
//! it leaves the grid (the searches' headroom).

use super::Table;
use crate::mc::parameter::Parameter;
use crate::mc::point::{ErrorSds, Level};
use crate::sim::earth::{DEG_TO_RAD, G_0};

/// Relative slack within which a higher-order figure counts as at a
/// level's value: the float noise of a datasheet's unit round trip is
/// about 1e-16 relative (an engineering choice, far above that and far
/// below the levels' spacing of 2x and more, method.md §3).
pub const FLOAT_SLACK: f64 = 1e-12;
/// Relative slack within which a continuous coordinate counts as on a
/// grid value (the grid's values are printed to 6-7 digits in the table
/// header: an engineering choice above that rounding).
pub const AXIS_SLACK: f64 = 1e-9;

/// Which level [`level_bound`] finds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The least level whose figures are all at least the sensor's
    /// (None: above the extreme level).
    AtLeast,
    /// The greatest level whose figures are all at most the sensor's
    /// (None: some figure below tactical's).
    AtMost,
}

/// A sensor's higher-order figures with each one's value at a level:
/// the gyro's three (scale factor, cross-axis, g-sensitivity) or the
/// accelerometer's two (the third unused), and how many.
type LevelFigures = ([(f64, fn(&Level) -> f64); 3], usize);

fn figures(s: &ErrorSds, gyro: bool) -> LevelFigures {
    if gyro {
        (
            [
                (s.gyro_ho.scale_factor, |l| l.gyro().scale_factor),
                (s.gyro_ho.cross_axis, |l| l.gyro().cross_axis),
                (s.gyro_ho.g_sensitivity, |l| l.gyro().g_sensitivity),
            ],
            3,
        )
    } else {
        (
            [
                (s.accel_ho.scale_factor, |l| l.accel().scale_factor),
                (s.accel_ho.cross_axis, |l| l.accel().cross_axis),
                (0.0, |_| 0.0),
            ],
            2,
        )
    }
}

/// The level of one sensor's higher-order errors (the gyro's with `gyro`,
/// else the accelerometer's) on the side `bound` says.
pub fn level_bound(s: &ErrorSds, gyro: bool, bound: Bound) -> Option<usize> {
    let (f, n) = figures(s, gyro);
    let holds = |l: &Level| {
        f[..n].iter().all(|(x, at)| match bound {
            Bound::AtLeast => *x <= at(l) * (1.0 + FLOAT_SLACK),
            Bound::AtMost => *x >= at(l) * (1.0 - FLOAT_SLACK),
        })
    };
    match bound {
        Bound::AtLeast => Level::ALL.iter().position(holds),
        Bound::AtMost => Level::ALL.iter().rposition(holds),
    }
}

/// [`level_bound`] at least.
pub fn level_at_least(s: &ErrorSds, gyro: bool) -> Option<usize> {
    level_bound(s, gyro, Bound::AtLeast)
}

/// A sensor's place on the level ladder of one sensor (accelerometer, or
/// gyro with `gyro`): per figure, the level index it reaches, fractional
/// between two levels (log scale), 0 at or below tactical; the mean over
/// its figures. A best guess for a sensor whose figures sit at different
/// levels (a g-sensitivity at "high" with scale factors at "low"): the
/// confident answers keep the conservative rule of [`super::lookup`]. None
/// above the extreme level.
pub fn level_position(s: &ErrorSds, gyro: bool) -> Option<f64> {
    let (f, n) = figures(s, gyro);
    let sum = f[..n].iter().try_fold(0.0f64, |sum, (x, at)| {
        // Fixed-size (searches call this at every step).
        let l: [f64; 6] = Level::ALL.map(|l| at(&l));
        let i = l.iter().position(|&v| *x <= v * (1.0 + FLOAT_SLACK))?;
        let p = if i == 0 {
            0.0
        } else {
            (i - 1) as f64 + ((x / l[i - 1]).ln() / (l[i] / l[i - 1]).ln()).clamp(0.0, 1.0)
        };
        Some(sum + p)
    })?;
    Some(sum / n as f64)
}

/// Where `x` falls on an ascending axis: (lower index, fraction in log
/// space), or None outside it.
pub(super) fn bracket(values: &[f64], x: f64) -> Option<(usize, f64)> {
    let (first, last) = (values[0], values[values.len() - 1]);
    if !(first * (1.0 - AXIS_SLACK)..=last * (1.0 + AXIS_SLACK)).contains(&x) {
        return None;
    }
    if values.len() == 1 {
        return Some((0, 0.0));
    }
    let x = x.clamp(first, last);
    let i = values.windows(2).position(|w| x <= w[1]).unwrap_or(values.len() - 2);
    let t = (x.ln() - values[i].ln()) / (values[i + 1].ln() - values[i].ln());
    Some((i, t.clamp(0.0, 1.0)))
}

/// The sensor's coordinates in the grid's display units:
/// (accel noise, gyro noise, accel bias, gyro bias).
pub(super) fn place(s: &ErrorSds) -> [f64; 4] {
    [
        s.accel_noise / (1e-6 * G_0),
        s.gyro_noise / (DEG_TO_RAD / 60.0),
        s.accel_bias.max() / (1e-3 * G_0),
        s.gyro_bias.max() / (DEG_TO_RAD / 3600.0),
    ]
}

/// How far `param` may be multiplied at `s` before the sensor leaves the
/// table's grid upward (its top noise or bias, its highest higher-order
/// level): the edge of what the table can answer. None where the
/// parameter is zero (no edge to reach). Below 1 where the sensor is past
/// the edge already.
pub fn headroom(table: &Table, s: &ErrorSds, param: Parameter) -> Option<f64> {
    let grid = &table.spec.grid;
    let top = |axis: usize| grid.axes[axis].values[grid.axes[axis].values.len() - 1];
    let x = place(s);
    let level = |axis: usize| Level::ALL[top(axis) as usize];
    let ratio = |edge: f64, now: f64| (now > 0.0).then(|| edge / now);
    let min = |a: Option<f64>, b: Option<f64>| match (a, b) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    };
    match param {
        Parameter::AccelNoise => ratio(top(2), x[0]),
        Parameter::GyroNoise => ratio(top(3), x[1]),
        Parameter::AccelBias => ratio(top(4), x[2]),
        Parameter::GyroBias => ratio(top(5), x[3]),
        Parameter::AccelHigherOrder => {
            let a = level(0).accel();
            min(
                ratio(a.scale_factor, s.accel_ho.scale_factor),
                ratio(a.cross_axis, s.accel_ho.cross_axis),
            )
        }
        Parameter::GyroHigherOrder => {
            let g = level(1).gyro();
            min(
                ratio(g.scale_factor, s.gyro_ho.scale_factor),
                ratio(g.cross_axis, s.gyro_ho.cross_axis),
            )
        }
        Parameter::GyroGSensitivity => ratio(level(1).gyro().g_sensitivity, s.gyro_ho.g_sensitivity),
    }
}
