//! Motion statistics of a truth profile: k_f and k_w of method.md §1
//! ("Tuning"), the mean specific force and angular rate (for the effective
//! bias of method.md §2), and the speed range.
//!
//! k_f = mean |M(f_ib_b, t_u) - M(f_ib_b, 10 t_u)| over all IMU epochs and
//! three body axes, M a *centred* moving average whose window shrinks at
//! the ends (MATLAB `movmean`); k_w likewise for omega_ib_b.

use nalgebra::Vector3;

use crate::motion::truth::Truth;

/// Filter update interval t_u (s). method.md §1.
pub const T_U: f64 = 0.5;

/// Statistics of one truth trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionStats {
    pub duration: f64,
    pub speed_min: f64,
    pub speed_max: f64,
    /// k_f (m/s^2).
    pub k_f: f64,
    /// k_w (rad/s).
    pub k_w: f64,
    /// k_f per body axis (their mean is k_f).
    pub k_f_axes: Vector3<f64>,
    /// k_w per body axis (their mean is k_w).
    pub k_w_axes: Vector3<f64>,
    /// Mean true specific force over the profile, body axes (m/s^2).
    pub f_mean: Vector3<f64>,
    /// Mean true angular rate over the profile, body axes (rad/s).
    pub w_mean: Vector3<f64>,
}

/// MATLAB `movmean(x, w)`: centred window of `w` samples (for even `w`,
/// w/2 before and w/2 - 1 after), shrinking at the ends.
pub fn movmean(x: &[f64], w: usize) -> Vec<f64> {
    let n = x.len();
    let w = w.max(1);
    let (kb, kf) = if w % 2 == 1 {
        ((w - 1) / 2, (w - 1) / 2)
    } else {
        (w / 2, w / 2 - 1)
    };
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + x[i];
    }
    // Full windows (all but the ends) multiply by one reciprocal.
    let inv_w = 1.0 / (kb + kf + 1) as f64;
    (0..n)
        .map(|i| {
            let lo = i.saturating_sub(kb);
            let hi = (i + kf + 1).min(n);
            let sum = prefix[hi] - prefix[lo];
            if hi - lo == kb + kf + 1 {
                sum * inv_w
            } else {
                sum / (hi - lo) as f64
            }
        })
        .collect()
}

/// mean |M(x, w1) - M(x, w2)| over samples, per body axis.
/// The axes are independent and computed in parallel (each the same at
/// any thread count).
fn k_stat(series: &[Vector3<f64>], w1: usize, w2: usize) -> Vector3<f64> {
    use rayon::prelude::*;
    let axes: Vec<f64> = (0..3)
        .into_par_iter()
        .map(|axis| {
            let x: Vec<f64> = series.iter().map(|v| v[axis]).collect();
            let a = movmean(&x, w1);
            let b = movmean(&x, w2);
            a.iter().zip(&b).map(|(p, q)| (p - q).abs()).sum::<f64>() / series.len() as f64
        })
        .collect();
    Vector3::new(axes[0], axes[1], axes[2])
}

impl MotionStats {
    /// Statistics of `truth` (IMU epochs 1..N, as the kinematics produce them).
    pub fn of(truth: &Truth) -> MotionStats {
        let f = &truth.f_ib_b[1..];
        let w = &truth.omega_ib_b[1..];
        let n = f.len().max(1);
        let duration = truth.epochs.last().map_or(0.0, |e| e.t) - truth.epochs[0].t;
        let dt = duration / n as f64;
        let w1 = (T_U / dt).round() as usize;
        let w2 = (10.0 * T_U / dt).round() as usize;
        let speeds = truth.epochs.iter().map(|e| e.ned.v_eb_n.norm());
        let (speed_min, speed_max) = speeds.fold((f64::INFINITY, 0.0f64), |(lo, hi), s| (lo.min(s), hi.max(s)));
        let (k_f_axes, k_w_axes) = rayon::join(|| k_stat(f, w1, w2), || k_stat(w, w1, w2));
        MotionStats {
            duration,
            speed_min,
            speed_max,
            k_f: k_f_axes.mean(),
            k_w: k_w_axes.mean(),
            k_f_axes,
            k_w_axes,
            f_mean: f.iter().sum::<Vector3<f64>>() / n as f64,
            w_mean: w.iter().sum::<Vector3<f64>>() / n as f64,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::movmean;

    #[test]
    fn movmean_matches_matlab_semantics() {
        // MATLAB documents movmean(1:6, 4) with windows [1 2], [1 2 3],
        // [1..4], [2..5], [3..6], [4 5 6] (2 before, 1 after, shrinking).
        let x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let m = movmean(&x, 4);
        assert_eq!(m, vec![1.5, 2.0, 2.5, 3.5, 4.5, 5.0]);
        let m3 = movmean(&x, 3);
        assert_eq!(m3, vec![1.5, 2.0, 3.0, 4.0, 5.0, 5.5]);
    }
}
