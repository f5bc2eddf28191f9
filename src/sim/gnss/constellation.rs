//! Circular, evenly spaced satellite orbits. Groves'
//! `Satellite_positions_and_velocities`: (8.8), (8.14), (8.16), (8.19), (8.25), (8.26).

use nalgebra::Vector3;

use super::{GnssConfig, MAX_SATS};
use crate::sim::earth::{MU, OMEGA_IE};

/// ECEF positions and velocities of every satellite at one time.
#[derive(Clone, Copy, Debug)]
pub struct SatelliteStates {
    pub n: usize,
    pub r_es_e: [Vector3<f64>; MAX_SATS],
    pub v_es_e: [Vector3<f64>; MAX_SATS],
}

/// Satellite states at time `t` (s).
pub fn satellite_positions_and_velocities(t: f64, config: &GnssConfig) -> SatelliteStates {
    let n = config.no_sat.min(MAX_SATS);
    let mut out = SatelliteStates {
        n,
        r_es_e: [Vector3::zeros(); MAX_SATS],
        v_es_e: [Vector3::zeros(); MAX_SATS],
    };
    // Groves (8.8): orbital angular rate.
    let omega_is = (MU / config.r_os.powi(3)).sqrt();
    let time = t + config.const_delta_t;
    let (sin_i, cos_i) = config.inclination.sin_cos();
    for j in 1..=n {
        // Groves (8.14): argument of latitude and orbital-frame position.
        let u_os_o = 2.0 * std::f64::consts::PI * (j - 1) as f64 / n as f64 + omega_is * time;
        let (sin_u, cos_u) = u_os_o.sin_cos();
        let r_os_o = [config.r_os * cos_u, config.r_os * sin_u];
        // Groves (8.16): longitude of the ascending node; six planes.
        let omega = std::f64::consts::PI * (j % 6) as f64 / 3.0 + config.const_delta_lambda - OMEGA_IE * time;
        let (sin_o, cos_o) = omega.sin_cos();
        // Groves (8.19)
        let r = Vector3::new(
            r_os_o[0] * cos_o - r_os_o[1] * cos_i * sin_o,
            r_os_o[0] * sin_o + r_os_o[1] * cos_i * cos_o,
            r_os_o[1] * sin_i,
        );
        // Groves (8.25), (8.26)
        let v_os_o = [-config.r_os * omega_is * sin_u, config.r_os * omega_is * cos_u];
        let v = Vector3::new(
            v_os_o[0] * cos_o - v_os_o[1] * cos_i * sin_o + OMEGA_IE * r.y,
            v_os_o[0] * sin_o + v_os_o[1] * cos_i * cos_o - OMEGA_IE * r.x,
            v_os_o[1] * sin_i,
        );
        out.r_es_e[j - 1] = r;
        out.v_es_e[j - 1] = v;
    }
    out
}
