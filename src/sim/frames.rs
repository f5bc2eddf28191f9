//! Frames and attitude: skew matrices, Euler angles <-> DCM, NED <-> ECEF,
//! and the NED error definitions of Groves' `Calculate_errors_NED`.
//!
//! Conventions (crate-wide): `c_b_e` maps body to ECEF; `c_n_b` maps NED to
//! body. Errors are estimate minus truth.

use nalgebra::{Matrix3, Vector3};

use crate::sim::earth::{E2, R_0, radii_of_curvature};

/// Skew-symmetric matrix `[a x]`, so that `skew(a) * b = a.cross(b)`. Groves (2.50).
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Euler angles (roll, pitch, yaw; z-y-x sequence) to the NED-to-body
/// matrix **C_n_b**. Groves (2.22).
pub fn euler_to_ctm(eul: &Vector3<f64>) -> Matrix3<f64> {
    let (sin_phi, cos_phi) = eul.x.sin_cos();
    let (sin_theta, cos_theta) = eul.y.sin_cos();
    let (sin_psi, cos_psi) = eul.z.sin_cos();
    Matrix3::new(
        cos_theta * cos_psi,
        cos_theta * sin_psi,
        -sin_theta,
        -cos_phi * sin_psi + sin_phi * sin_theta * cos_psi,
        cos_phi * cos_psi + sin_phi * sin_theta * sin_psi,
        sin_phi * cos_theta,
        sin_phi * sin_psi + cos_phi * sin_theta * cos_psi,
        -sin_phi * cos_psi + cos_phi * sin_theta * sin_psi,
        cos_phi * cos_theta,
    )
}

/// NED-to-body matrix C_n_b to Euler angles (roll, pitch, yaw). Groves (2.23).
pub fn ctm_to_euler(c: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        c[(1, 2)].atan2(c[(2, 2)]),
        -c[(0, 2)].asin(),
        c[(0, 1)].atan2(c[(0, 0)]),
    )
}

/// ECEF-to-NED matrix C_e_n at latitude `lat`, longitude `lon`. Groves (2.150).
pub fn c_e_n(lat: f64, lon: f64) -> Matrix3<f64> {
    let (sin_lat, cos_lat) = lat.sin_cos();
    let (sin_lon, cos_lon) = lon.sin_cos();
    Matrix3::new(
        -sin_lat * cos_lon,
        -sin_lat * sin_lon,
        cos_lat,
        -sin_lon,
        cos_lon,
        0.0,
        -cos_lat * cos_lon,
        -cos_lat * sin_lon,
        -sin_lat,
    )
}

/// Curvilinear position to ECEF: `r_eb_e`. Groves (2.112).
pub fn llh_to_ecef(lat: f64, lon: f64, h: f64) -> Vector3<f64> {
    let (_, r_e) = radii_of_curvature(lat);
    let (sin_lat, cos_lat) = lat.sin_cos();
    let (sin_lon, cos_lon) = lon.sin_cos();
    Vector3::new(
        (r_e + h) * cos_lat * cos_lon,
        (r_e + h) * cos_lat * sin_lon,
        ((1.0 - E2) * r_e + h) * sin_lat,
    )
}

/// Groves' `NED_to_ECEF`: position, velocity and attitude. Groves (2.112),
/// (2.150), (2.73), (2.15).
pub fn ned_to_ecef(
    lat: f64,
    lon: f64,
    h: f64,
    v_eb_n: &Vector3<f64>,
    c_b_n: &Matrix3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
    // llh_to_ecef and c_e_n, sharing the sines and cosines.
    let (_, r_e) = radii_of_curvature(lat);
    let (sin_lat, cos_lat) = lat.sin_cos();
    let (sin_lon, cos_lon) = lon.sin_cos();
    let r_eb_e = Vector3::new(
        (r_e + h) * cos_lat * cos_lon,
        (r_e + h) * cos_lat * sin_lon,
        ((1.0 - E2) * r_e + h) * sin_lat,
    );
    #[rustfmt::skip]
    let c_n_e = Matrix3::new(
        -sin_lat * cos_lon, -sin_lon, -cos_lat * cos_lon,
        -sin_lat * sin_lon, cos_lon, -cos_lat * sin_lon,
        cos_lat, 0.0, -sin_lat,
    );
    (r_eb_e, c_n_e * v_eb_n, c_n_e * c_b_n)
}

/// Borkowski closed-form ECEF to curvilinear position (lat, lon, h).
/// Groves (2.113). Not iterative; singular only at z = 0.
pub fn ecef_to_llh(r_eb_e: &Vector3<f64>) -> (f64, f64, f64) {
    let lon = r_eb_e.y.atan2(r_eb_e.x);
    // MATLAB's x^(1/3) is pow(x, 1/3), not cbrt: keep it for bit-level agreement.
    let (beta, t_, sqrt_1me2) = borkowski(r_eb_e, |x| x.powf(1.0 / 3.0));
    let sign_z = matlab_sign(r_eb_e.z);
    let lat = sign_z * ((1.0 - t_ * t_) / (2.0 * t_ * sqrt_1me2)).atan();
    let h = (beta - R_0 * t_) * lat.cos() + (r_eb_e.z - sign_z * R_0 * sqrt_1me2) * lat.sin();
    (lat, lon, h)
}

/// The geocentric radius at the surface (Groves (2.137)) at the geodetic
/// latitude of `r_eb_e`, which the filter needs at every epoch: Borkowski's
/// solution (2.113) up to tan(lat), then (2.137) through sin^2 = tan^2 /
/// (1 + tan^2) and cos^2 = 1 / (1 + tan^2), with cube roots for the
/// reference's x^(1/3): no arctangent, sine or cosine. Agrees with
/// `geocentric_radius(ecef_to_llh(r).0)` to roundoff (tested).
pub fn geocentric_radius_below(r_eb_e: &Vector3<f64>) -> f64 {
    let (_, t_, sqrt_1me2) = borkowski(r_eb_e, f64::cbrt);
    let tan_lat = (1.0 - t_ * t_) / (2.0 * t_ * sqrt_1me2);
    let tan2 = tan_lat * tan_lat;
    let (sin2, cos2) = (tan2 / (1.0 + tan2), 1.0 / (1.0 + tan2));
    R_0 / (1.0 - E2 * sin2).sqrt() * (cos2 + (1.0 - E2) * (1.0 - E2) * sin2).sqrt()
}

/// Groves (2.113) up to t (tan(lat) = (1 - t^2) / (2 t sqrt(1 - e^2))):
/// (beta = |r_xy|, t, sqrt(1 - e^2)), with `cube_root` for x^(1/3).
#[inline]
fn borkowski(r_eb_e: &Vector3<f64>, cube_root: impl Fn(f64) -> f64) -> (f64, f64, f64) {
    let sqrt_1me2 = (1.0 - E2).sqrt();
    let k1 = sqrt_1me2 * r_eb_e.z.abs();
    let k2 = E2 * R_0;
    let beta = (r_eb_e.x * r_eb_e.x + r_eb_e.y * r_eb_e.y).sqrt();
    let e_ = (k1 - k2) / beta;
    let f_ = (k1 + k2) / beta;
    let p_ = 4.0 / 3.0 * (e_ * f_ + 1.0);
    let q_ = 2.0 * (e_ * e_ - f_ * f_);
    let d_ = p_.powi(3) + q_ * q_;
    let v_ = cube_root(d_.sqrt() - q_) - cube_root(d_.sqrt() + q_);
    let g_ = 0.5 * ((e_ * e_ + v_).sqrt() + e_);
    let t_ = (g_ * g_ + (f_ - v_ * g_) / (2.0 * g_ - e_)).sqrt() - g_;
    (beta, t_, sqrt_1me2)
}

/// MATLAB `sign`: -1, 0 or 1.
fn matlab_sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// A navigation solution in curvilinear/NED form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NedSolution {
    pub lat: f64,
    pub lon: f64,
    pub h: f64,
    pub v_eb_n: Vector3<f64>,
    pub c_b_n: Matrix3<f64>,
}

/// Groves' `ECEF_to_NED`: position (2.113), velocity and attitude (2.73, 2.15).
pub fn ecef_to_ned(r_eb_e: &Vector3<f64>, v_eb_e: &Vector3<f64>, c_b_e: &Matrix3<f64>) -> NedSolution {
    let (lat, lon, h) = ecef_to_llh(r_eb_e);
    let c_e_n = c_e_n(lat, lon);
    NedSolution {
        lat,
        lon,
        h,
        v_eb_n: c_e_n * v_eb_e,
        c_b_n: c_e_n * c_b_e,
    }
}

/// NED errors of an estimate against the truth (estimate minus truth), as
/// Groves' `Calculate_errors_NED`: position (2.119) evaluated with true
/// latitude and height, velocity, and attitude as minus the Euler angles of
/// `c_b_n_est * c_b_n_true'` (5.109, 5.111).
pub fn errors_ned(est: &NedSolution, truth: &NedSolution) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (r_n, r_e) = radii_of_curvature(truth.lat);
    let delta_r_eb_n = Vector3::new(
        (est.lat - truth.lat) * (r_n + truth.h),
        (est.lon - truth.lon) * (r_e + truth.h) * truth.lat.cos(),
        -(est.h - truth.h),
    );
    let delta_v_eb_n = est.v_eb_n - truth.v_eb_n;
    let delta_c_b_n = est.c_b_n * truth.c_b_n.transpose();
    let delta_eul_nb_n = -ctm_to_euler(&delta_c_b_n);
    (delta_r_eb_n, delta_v_eb_n, delta_eul_nb_n)
}

/// The small rotation between an estimated and a true attitude, resolved in
/// the frame of the matrices' reference axes: `psi` with
/// `c_est ~ (I + [psi x]) c_true`, taken exactly as the rotation vector of
/// `c_est * c_true'` (valid for any angle below pi).
pub fn attitude_error_vector(c_est: &Matrix3<f64>, c_true: &Matrix3<f64>) -> Vector3<f64> {
    let d = c_est * c_true.transpose();
    let v = 0.5 * Vector3::new(d[(2, 1)] - d[(1, 2)], d[(0, 2)] - d[(2, 0)], d[(1, 0)] - d[(0, 1)]);
    let cos_theta = (0.5 * (d.trace() - 1.0)).clamp(-1.0, 1.0);
    let theta = cos_theta.acos();
    let s = v.norm();
    if s < 1e-12 || theta < 1e-9 { v } else { v * (theta / s) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_and_orthonormal() {
        let eul = Vector3::new(0.3, -0.7, 2.9);
        let c = euler_to_ctm(&eul);
        assert!((c * c.transpose() - Matrix3::identity()).norm() < 1e-15);
        assert!((ctm_to_euler(&c) - eul).norm() < 1e-14);
    }

    #[test]
    fn geocentric_radius_below_is_the_radius_at_the_latitude() {
        use crate::sim::earth::geocentric_radius;
        for &(lat, lon, h) in &[
            (0.89, 0.0, 10.0),
            (-0.5, 2.0, 10_000.0),
            (1.2, -3.0, -50.0),
            (0.01, 1.0, 300.0),
        ] {
            let r = llh_to_ecef(lat, lon, h);
            let want = geocentric_radius(ecef_to_llh(&r).0);
            let got = geocentric_radius_below(&r);
            assert!((got - want).abs() < 1e-15 * want * 8.0, "lat {lat}: {got} vs {want}");
        }
    }

    #[test]
    fn llh_round_trip() {
        for &(lat, lon, h) in &[(0.89, 0.0, 10.0), (-0.5, 2.0, 10_000.0), (1.2, -3.0, -50.0)] {
            let r = llh_to_ecef(lat, lon, h);
            let (l2, o2, h2) = ecef_to_llh(&r);
            assert!((l2 - lat).abs() < 1e-12 && (o2 - lon).abs() < 1e-12 && (h2 - h).abs() < 1e-6);
        }
    }

    #[test]
    fn attitude_error_is_small_rotation() {
        let psi = Vector3::new(1e-3, -2e-3, 0.5);
        let c_true = euler_to_ctm(&Vector3::new(0.1, 0.2, 0.3)).transpose();
        let rot = nalgebra::Rotation3::new(psi).into_inner();
        let c_est = rot * c_true;
        assert!((attitude_error_vector(&c_est, &c_true) - psi).norm() < 1e-12);
    }
}
