//! Truth kinematics: the mean specific force and angular rate over an IMU
//! interval that carry one truth epoch to the next. Groves' `Kinematics_ECEF`
//! (groves-model.md §4), built as the exact inverse of the navigation
//! equations in [`crate::sim::nav`].

use nalgebra::{Matrix3, Vector3};

use crate::sim::earth::{OMEGA_IE, gravity_ecef, omega_ie_e};
use crate::sim::frames::skew;

/// Earth rotation over an interval `tau`: C_Earth = C_I^e(t+tau) C_e^I(t). Groves (2.145).
#[inline]
pub fn c_earth(alpha_ie: f64) -> Matrix3<f64> {
    // For IMU intervals alpha_ie ~ 7e-7 rad: the series is exact in double.
    let (s, c) = if alpha_ie.abs() < 1e-3 {
        let a2 = alpha_ie * alpha_ie;
        (
            alpha_ie * (1.0 - a2 * (1.0 / 6.0) * (1.0 - a2 * (1.0 / 20.0))),
            1.0 - a2 * 0.5 * (1.0 - a2 * (1.0 / 12.0)),
        )
    } else {
        alpha_ie.sin_cos()
    };
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

/// The attitude-increment coefficients of Groves (5.73) and (5.84) for a
/// rotation of angle m = sqrt(`m2`): (sin m / m, (1 - cos m) / m^2,
/// (1 - sin m / m) / m^2). Below m = 0.02 rad (every IMU interval of the
/// shipped profiles) the Taylor series to m^8 is exact in double and avoids
/// the cancellation of the closed forms.
#[inline]
pub fn rotation_coefficients(m2: f64) -> (f64, f64, f64) {
    if m2 < SERIES_LIMIT {
        rotation_series(m2)
    } else {
        let m = m2.sqrt();
        let (s, c) = m.sin_cos();
        (s / m, (1.0 - c) / m2, (1.0 - s / m) / m2)
    }
}

/// Below this m^2 (m = 0.02 rad) [`rotation_coefficients`] uses the series.
/// Engineering choice: below it the closed form loses digits to cancellation, the series'
/// truncation error is below a double's; the oracle tests (tests/oracle) hold at 1e-8 m.
pub const SERIES_LIMIT: f64 = 4e-4;

/// The series branch of [`rotation_coefficients`].
#[inline(always)]
pub fn rotation_series(m2: f64) -> (f64, f64, f64) {
    // Horner forms of the Maclaurin series; reciprocals are compile-time constants.
    const K1: [f64; 5] = [1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0];
    const K2: [f64; 5] = [0.5, -1.0 / 24.0, 1.0 / 720.0, -1.0 / 40_320.0, 1.0 / 3_628_800.0];
    const K3: [f64; 5] = [
        1.0 / 6.0,
        -1.0 / 120.0,
        1.0 / 5040.0,
        -1.0 / 362_880.0,
        1.0 / 39_916_800.0,
    ];
    let h = |k: &[f64; 5]| k[0] + m2 * (k[1] + m2 * (k[2] + m2 * (k[3] + m2 * k[4])));
    (h(&K1), h(&K2), h(&K3))
}

/// Mean body-to-ECEF matrix over an interval with attitude increment
/// `alpha_ib_b` and Earth rotation angle `alpha_ie`. Groves (5.84), (5.85).
#[inline]
pub fn ave_c_b_e(old_c_b_e: &Matrix3<f64>, alpha_ib_b: &Vector3<f64>, alpha_ie: f64) -> Matrix3<f64> {
    let mag_alpha = alpha_ib_b.norm();
    let earth = 0.5 * skew(&Vector3::new(0.0, 0.0, alpha_ie)) * old_c_b_e;
    if mag_alpha > 1e-8 {
        let a = skew(alpha_ib_b);
        let m2 = mag_alpha * mag_alpha;
        let bracket =
            Matrix3::identity() + (1.0 - mag_alpha.cos()) / m2 * a + (1.0 - mag_alpha.sin() / mag_alpha) / m2 * (a * a);
        old_c_b_e * bracket - earth
    } else {
        old_c_b_e - earth
    }
}

/// True mean specific force `f_ib_b` and angular rate `omega_ib_b` over
/// `tau_i` from two successive truth epochs (ECEF). Returns zeros if
/// `tau_i <= 0`. Groves' `Kinematics_ECEF`: (2.145), (5.36), (5.81), (5.84).
pub fn kinematics_ecef(
    tau_i: f64,
    c_b_e: &Matrix3<f64>,
    old_c_b_e: &Matrix3<f64>,
    v_eb_e: &Vector3<f64>,
    old_v_eb_e: &Vector3<f64>,
    old_r_eb_e: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    if tau_i <= 0.0 {
        return (Vector3::zeros(), Vector3::zeros());
    }
    let alpha_ie = OMEGA_IE * tau_i;
    // Groves (2.145): attitude change relative to inertial axes.
    let c_old_new = c_b_e.transpose() * c_earth(alpha_ie) * old_c_b_e;
    let mut alpha_ib_b = 0.5
        * Vector3::new(
            c_old_new[(1, 2)] - c_old_new[(2, 1)],
            c_old_new[(2, 0)] - c_old_new[(0, 2)],
            c_old_new[(0, 1)] - c_old_new[(1, 0)],
        );
    // Exact-angle rescaling. Octave returns a complex acos (real part 0) when
    // roundoff pushes the argument past 1: equivalent to "no scaling" here.
    let cos_arg = 0.5 * (c_old_new.trace() - 1.0);
    if cos_arg <= 1.0 {
        let theta = cos_arg.max(-1.0).acos();
        if theta > 2e-5 {
            alpha_ib_b *= theta / theta.sin();
        }
    }
    let omega_ib_b = alpha_ib_b / tau_i;
    // Groves (5.36) inverted: gravity at the old position, Coriolis from the old velocity.
    let f_ib_e = (v_eb_e - old_v_eb_e) / tau_i - gravity_ecef(old_r_eb_e) + 2.0 * skew(&omega_ie_e()) * old_v_eb_e;
    // Groves (5.81): f_ib_b = inv(ave_C_b_e) f_ib_e; ave_C_b_e is not orthogonal.
    let ave = ave_c_b_e(old_c_b_e, &alpha_ib_b, alpha_ie);
    let f_ib_b = solve3(&ave, &f_ib_e).unwrap_or_else(Vector3::zeros);
    (f_ib_b, omega_ib_b)
}

/// Solve the 3 x 3 system `a x = b` by Gaussian elimination with partial
/// pivoting (the LU factorization the reference's `\` uses), None if `a` is
/// singular. Written out for 3 x 3: the generic LU was a third of the truth
/// preparation's time.
#[inline]
#[allow(clippy::needless_range_loop)] // row operations read clearest as indices
pub fn solve3(a: &Matrix3<f64>, b: &Vector3<f64>) -> Option<Vector3<f64>> {
    let mut m = [
        [a[(0, 0)], a[(0, 1)], a[(0, 2)]],
        [a[(1, 0)], a[(1, 1)], a[(1, 2)]],
        [a[(2, 0)], a[(2, 1)], a[(2, 2)]],
    ];
    let mut x = [b[0], b[1], b[2]];
    for i in 0..3 {
        // The row with the largest |entry| in column i becomes the pivot.
        let p = (i..3).fold(i, |best, r| if m[r][i].abs() > m[best][i].abs() { r } else { best });
        if m[p][i] == 0.0 {
            return None;
        }
        m.swap(i, p);
        x.swap(i, p);
        for r in (i + 1)..3 {
            let coeff = m[r][i] / m[i][i];
            for c in i..3 {
                m[r][c] -= coeff * m[i][c];
            }
            x[r] -= coeff * x[i];
        }
    }
    for i in (0..3).rev() {
        let mut v = x[i];
        for c in (i + 1)..3 {
            v -= m[i][c] * x[c];
        }
        x[i] = v / m[i][i];
    }
    Some(Vector3::new(x[0], x[1], x[2]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve3_matches_lu_and_refuses_singular() {
        let mut compared = 0;
        for k in 0..50 {
            let a = Matrix3::from_fn(|i, j| ((k * 7 + i * 3 + j * 5) % 11) as f64 - 5.0 + f64::from(i == j) * 0.1);
            let b = Vector3::new(1.0, -2.0 + k as f64, 0.5);
            let (Some(x), Some(y)) = (solve3(&a, &b), a.lu().solve(&b)) else {
                continue;
            };
            assert!((x - y).amax() <= 1e-12 * y.amax().max(1.0), "case {k}: {x} vs {y}");
            assert!((a * x - b).amax() < 1e-9, "case {k}");
            compared += 1;
        }
        assert!(compared > 40, "only {compared} regular cases compared");
        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert_eq!(solve3(&singular, &Vector3::new(1.0, 2.0, 3.0)), None, "rank 2");
        assert_eq!(solve3(&Matrix3::zeros(), &Vector3::new(1.0, 2.0, 3.0)), None);
    }
}
