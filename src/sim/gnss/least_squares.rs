//! Iterated, unweighted least-squares GNSS position/clock and
//! velocity/drift solution. Groves' `GNSS_LS_position_velocity`:
//! (9.35)/(9.141), (9.143), (9.144).

use nalgebra::{Matrix4, SMatrix, Vector3, Vector4};

use super::measurements::sagnac_matrix;
use super::{GnssMeasurement, MAX_SATS};
use crate::sim::earth::omega_ie_e;
use crate::sim::frames::skew;

/// Convergence threshold on |dx| (m, m/s), as the reference.
/// Groves' reference (groves-model.md, GNSS_LS_position_velocity), tests/oracle.
const TOLERANCE: f64 = 1e-4;
/// Iteration cap: the reference loops unbounded; we stop and report.
/// Engineering choice: far above what the oracle's fixes take (tests/oracle).
pub const MAX_ITERATIONS: usize = 50;

/// A GNSS least-squares fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GnssFix {
    pub r_ea_e: Vector3<f64>,
    pub v_ea_e: Vector3<f64>,
    /// Receiver clock offset (m) and drift (m/s).
    pub clock: [f64; 2],
}

/// Why a fix could not be computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LsError {
    /// Fewer than four satellites above the mask.
    TooFewSatellites(usize),
    /// The geometry matrix H'H is singular or the update non-finite.
    Singular,
    /// The iteration did not converge within [`MAX_ITERATIONS`].
    NotConverged,
}

impl std::fmt::Display for LsError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LsError::TooFewSatellites(n) => {
                write!(f, "only {n} satellites above the mask (need 4)")
            }
            LsError::Singular => write!(f, "singular least-squares geometry"),
            LsError::NotConverged => write!(f, "least squares did not converge in {MAX_ITERATIONS} iterations"),
        }
    }
}

/// One Gauss-Newton step x += inv(H'H) H' dz over `n` rows.
fn ls_step(h: &SMatrix<f64, MAX_SATS, 4>, dz: &SMatrix<f64, MAX_SATS, 1>, n: usize) -> Result<Vector4<f64>, LsError> {
    let mut hth = Matrix4::zeros();
    let mut htz = Vector4::zeros();
    for j in 0..n {
        let row = h.fixed_view::<1, 4>(j, 0);
        hth += row.transpose() * row;
        htz += row.transpose() * dz[j];
    }
    let dx = hth.try_inverse().ok_or(LsError::Singular)? * htz;
    if dx.iter().all(|v| v.is_finite()) {
        Ok(dx)
    } else {
        Err(LsError::Singular)
    }
}

/// Gauss-Newton from `x0` until |dx| <= 1e-4 (the last update kept), at
/// most [`MAX_ITERATIONS`] times. `row(x, j)` gives measurement j's
/// residual z - h(x) and its row of H = dh/dx.
fn iterate(
    x0: Vector4<f64>,
    n: usize,
    mut row: impl FnMut(&Vector4<f64>, usize) -> (f64, Vector4<f64>),
) -> Result<Vector4<f64>, LsError> {
    let mut h = SMatrix::<f64, MAX_SATS, 4>::zeros();
    let mut dz = SMatrix::<f64, MAX_SATS, 1>::zeros();
    let mut x = x0;
    for _ in 0..MAX_ITERATIONS {
        for j in 0..n {
            let (resid, h_row) = row(&x, j);
            dz[j] = resid;
            h.set_row(j, &h_row.transpose());
        }
        let dx = ls_step(&h, &dz, n)?;
        x += dx;
        if dx.norm() <= TOLERANCE {
            return Ok(x);
        }
    }
    Err(LsError::NotConverged)
}

/// Solve for position+clock offset, then velocity+clock drift, from the
/// first `n` measurements, starting from the predictions (the clock terms
/// restart from 0 each epoch, as in the reference).
pub fn gnss_ls_position_velocity(
    meas: &[GnssMeasurement; MAX_SATS],
    n: usize,
    predicted_r_ea_e: &Vector3<f64>,
    predicted_v_ea_e: &Vector3<f64>,
) -> Result<GnssFix, LsError> {
    if n < 4 {
        return Err(LsError::TooFewSatellites(n));
    }
    let omega_ie = skew(&omega_ie_e());

    // Position and clock offset: Groves (9.35)/(9.141), (9.143).
    let x0 = Vector4::new(predicted_r_ea_e.x, predicted_r_ea_e.y, predicted_r_ea_e.z, 0.0);
    let x_r = iterate(x0, n, |x, j| {
        let r = x.xyz();
        let approx_range = (meas[j].r_es_e - r).norm();
        let delta_r = sagnac_matrix(approx_range) * meas[j].r_es_e - r;
        let range = delta_r.norm();
        let u = -delta_r / range;
        (meas[j].pseudo_range - (range + x[3]), Vector4::new(u.x, u.y, u.z, 1.0))
    })?;
    let r_ea_e = x_r.xyz();

    // Velocity and clock drift: Groves (9.144), rotated LOS.
    let x0 = Vector4::new(predicted_v_ea_e.x, predicted_v_ea_e.y, predicted_v_ea_e.z, 0.0);
    let x_v = iterate(x0, n, |x, j| {
        let approx_range = (meas[j].r_es_e - r_ea_e).norm();
        let c_e_i = sagnac_matrix(approx_range);
        let delta_r = c_e_i * meas[j].r_es_e - r_ea_e;
        let u_as_e = delta_r / delta_r.norm();
        let range_rate =
            u_as_e.dot(&(c_e_i * (meas[j].v_es_e + omega_ie * meas[j].r_es_e) - (x.xyz() + omega_ie * r_ea_e)));
        (
            meas[j].pseudo_range_rate - (range_rate + x[3]),
            Vector4::new(-u_as_e.x, -u_as_e.y, -u_as_e.z, 1.0),
        )
    })?;
    Ok(GnssFix {
        r_ea_e,
        v_ea_e: x_v.xyz(),
        clock: [x_r[3], x_v[3]],
    })
}
