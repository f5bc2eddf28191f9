//! WGS-84 constants and the Earth model: gravity, radii of curvature.
//!
//! One home for every Earth constant (Groves redefines them per function;
//! we do not). Values are those of Groves' MATLAB code (groves-model.md §1).

use nalgebra::Vector3;

/// WGS-84 equatorial radius R_0 (m). Groves (2.1), NIMA TR8350.2 table 3.1.
pub const R_0: f64 = 6_378_137.0;
/// WGS-84 eccentricity e. Groves (2.2).
pub const ECCENTRICITY: f64 = 0.081_819_190_842_5;
/// e^2, computed as the reference code does (`e^2`), Groves (2.2).
pub const E2: f64 = ECCENTRICITY * ECCENTRICITY;
/// WGS-84 Earth gravitational constant mu (m^3/s^2). Groves (2.140).
pub const MU: f64 = 3.986_004_418e14;
/// Second zonal harmonic J_2. Groves (2.142).
pub const J_2: f64 = 1.082_627e-3;
/// Earth rotation rate omega_ie (rad/s). Groves (2.74).
pub const OMEGA_IE: f64 = 7.292_115e-5;
/// Speed of light in vacuum (m/s), for the Sagnac correction. Groves (8.36).
pub const C_LIGHT: f64 = 299_792_458.0;
/// Standard gravity (m/s^2): the `g` in micro-g and deg/h/g.
/// The standard value (CGPM 1901), as Groves' reference code.
pub const G_0: f64 = 9.806_65;

/// Groves' truncated degree-to-radian constant, used by `Read_profile`,
/// `Write_profile` and the demos (groves-model.md §1). Profile I/O uses it
/// both ways so files round-trip and match the oracle.
pub const DEG_TO_RAD_GROVES: f64 = 0.017_453_292_52;
/// Exact pi/180, as MATLAB's `degtorad` in Groves' reference code.
pub const DEG_TO_RAD: f64 = std::f64::consts::PI / 180.0;

/// Earth-rotation vector omega_ie^e = [0, 0, omega_ie].
#[inline]
pub fn omega_ie_e() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, OMEGA_IE)
}

/// Acceleration due to gravity (gravitation plus centrifugal), resolved in
/// ECEF, at ECEF position `r_eb_e`. Groves (2.142) and (2.133).
#[inline]
pub fn gravity_ecef(r_eb_e: &Vector3<f64>) -> Vector3<f64> {
    let mag_r = r_eb_e.norm();
    if mag_r == 0.0 {
        return Vector3::zeros();
    }
    // Groves (2.142): gravitational acceleration with the J2 term.
    let inv_r = 1.0 / mag_r;
    let inv_r2 = inv_r * inv_r;
    let z_scale = 5.0 * (r_eb_e.z * r_eb_e.z) * inv_r2;
    let k = 1.5 * J_2 * (R_0 * R_0) * inv_r2;
    let term = Vector3::new(
        (1.0 - z_scale) * r_eb_e.x,
        (1.0 - z_scale) * r_eb_e.y,
        (3.0 - z_scale) * r_eb_e.z,
    );
    let gamma = (-MU * inv_r2 * inv_r) * (r_eb_e + k * term);
    // Groves (2.133): add the centrifugal acceleration.
    Vector3::new(
        gamma.x + OMEGA_IE * OMEGA_IE * r_eb_e.x,
        gamma.y + OMEGA_IE * OMEGA_IE * r_eb_e.y,
        gamma.z,
    )
}

/// Meridian and transverse radii of curvature (R_N, R_E) at latitude `lat`.
/// Groves (2.105), (2.106).
pub fn radii_of_curvature(lat: f64) -> (f64, f64) {
    let temp = 1.0 - (ECCENTRICITY * lat.sin()).powi(2);
    // temp^1.5 as temp sqrt(temp) (the reference's power, without a pow call)
    let r_n = R_0 * (1.0 - E2) / (temp * temp.sqrt());
    let r_e = R_0 / temp.sqrt();
    (r_n, r_e)
}

/// Geocentric radius at the surface, r_eS^e, at latitude `lat`. Groves (2.137).
pub fn geocentric_radius(lat: f64) -> f64 {
    R_0 / (1.0 - (ECCENTRICITY * lat.sin()).powi(2)).sqrt()
        * (lat.cos().powi(2) + (1.0 - E2).powi(2) * lat.sin().powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gravity_at_pole_and_equator_matches_normal_gravity_to_2e_4() {
        // Closed form check: WGS-84 normal gravity is 9.7803253 m/s^2 at the
        // equator and 9.8321849 at the poles (NIMA TR8350.2 table 3.4); the
        // J2-only model agrees to 2e-4 m/s^2 (the truncation is largest at the poles).
        let g_eq = gravity_ecef(&Vector3::new(R_0, 0.0, 0.0));
        let r_p = R_0 * (1.0 - E2).sqrt();
        let g_pole = gravity_ecef(&Vector3::new(0.0, 0.0, r_p));
        assert!((g_eq.norm() - 9.780_325_3).abs() < 2e-4, "{}", g_eq.norm());
        assert!((g_pole.norm() - 9.832_184_9).abs() < 2e-4, "{}", g_pole.norm());
        assert_eq!(gravity_ecef(&Vector3::zeros()), Vector3::zeros());
    }

    #[test]
    fn geocentric_radius_limits() {
        assert!((geocentric_radius(0.0) - R_0).abs() < 1e-9);
        let b = R_0 * (1.0 - E2).sqrt();
        assert!((geocentric_radius(std::f64::consts::FRAC_PI_2) - b).abs() < 1e-6);
    }
}
