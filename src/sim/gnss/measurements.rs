//! Pseudo-range and pseudo-range-rate generation with the Sagnac
//! correction, elevation mask, range-bias and tracking-noise error model.
//! Groves' `Generate_GNSS_measurements` (8.35), (8.36), (8.39), (8.41),
//! (8.44) and `Initialize_GNSS_biases` (9.79), (9.80).

use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use super::{GnssConfig, MAX_SATS, RangeRateLos, SatelliteStates};
use crate::sim::earth::{C_LIGHT, OMEGA_IE, omega_ie_e};
use crate::sim::frames::{c_e_n, skew};

/// One satellite's measurement with the satellite state it came from.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GnssMeasurement {
    pub pseudo_range: f64,
    pub pseudo_range_rate: f64,
    pub r_es_e: Vector3<f64>,
    pub v_es_e: Vector3<f64>,
}

/// Sagnac rotation matrix C_e^I for a signal travelling `range` (8.36).
#[inline]
pub fn sagnac_matrix(range: f64) -> Matrix3<f64> {
    let a = OMEGA_IE * range / C_LIGHT;
    Matrix3::new(1.0, a, 0.0, -a, 1.0, 0.0, 0.0, 0.0, 1.0)
}

/// Elevation of a satellite seen along unit LOS `u_as_e` from a user whose
/// `C_e_n` is given. Groves (8.57).
#[inline]
fn elevation(c_e_n: &Matrix3<f64>, u_as_e: &Vector3<f64>) -> f64 {
    -(c_e_n.row(2) * u_as_e)[0].asin()
}

/// Elevation of every satellite from a user at `r_ea_e`, latitude `lat`,
/// longitude `lon`.
pub fn elevations(sats: &SatelliteStates, r_ea_e: &Vector3<f64>, lat: f64, lon: f64) -> [f64; MAX_SATS] {
    let c = c_e_n(lat, lon);
    let mut el = [0.0; MAX_SATS];
    for (e, r_s) in el.iter_mut().zip(&sats.r_es_e[..sats.n]) {
        let delta_r = r_s - r_ea_e;
        *e = elevation(&c, &(delta_r / delta_r.norm()));
    }
    el
}

/// Elevation-mapped ionosphere and troposphere SDs for elevation `el`
/// (clamped to the mask). Groves (9.79), (9.80).
pub fn iono_trop_sd(el: f64, config: &GnssConfig) -> (f64, f64) {
    let el = el.max(config.mask_angle);
    let c2 = el.cos().powi(2);
    (
        config.zenith_iono_err_sd / (1.0 - 0.899 * c2).sqrt(),
        config.zenith_trop_err_sd / (1.0 - 0.998 * c2).sqrt(),
    )
}

/// Constant per-satellite range biases drawn once at t = 0: signal in
/// space, ionosphere and troposphere, in that order for each satellite.
pub fn initialize_gnss_biases<R: Rng + ?Sized>(
    sats: &SatelliteStates,
    r_ea_e: &Vector3<f64>,
    lat: f64,
    lon: f64,
    config: &GnssConfig,
    rng: &mut R,
) -> [f64; MAX_SATS] {
    let el = elevations(sats, r_ea_e, lat, lon);
    let mut bias = [0.0; MAX_SATS];
    for (b, e) in bias.iter_mut().zip(&el[..sats.n]) {
        let (s_iono, s_trop) = iono_trop_sd(*e, config);
        let z1: f64 = StandardNormal.sample(rng);
        let z2: f64 = StandardNormal.sample(rng);
        let z3: f64 = StandardNormal.sample(rng);
        *b = config.sis_err_sd * z1 + s_iono * z2 + s_trop * z3;
    }
    bias
}

/// The user's true position and velocity (ECEF) and geodetic latitude and
/// longitude at one time (Groves' `Generate_GNSS_measurements` takes them
/// as `r_ea_e`, `L_a`, `lambda_a`, `v_ea_e`).
#[derive(Clone, Copy, Debug)]
pub struct UserTruth {
    pub r_ea_e: Vector3<f64>,
    pub v_ea_e: Vector3<f64>,
    pub lat: f64,
    pub lon: f64,
}

/// Measurements of every satellite above the mask, in satellite order, at
/// time `t` for the `user`. Writes into `out` and returns how many.
pub fn generate_gnss_measurements<R: Rng + ?Sized>(
    t: f64,
    sats: &SatelliteStates,
    user: &UserTruth,
    biases: &[f64; MAX_SATS],
    config: &GnssConfig,
    rng: &mut R,
    out: &mut [GnssMeasurement; MAX_SATS],
) -> usize {
    let (r_ea_e, v_ea_e, lat, lon) = (&user.r_ea_e, &user.v_ea_e, user.lat, user.lon);
    let c = c_e_n(lat, lon);
    let omega_ie = skew(&omega_ie_e());
    let mut n = 0;
    for (j, (&r_s, &v_s)) in sats.r_es_e[..sats.n].iter().zip(&sats.v_es_e[..sats.n]).enumerate() {
        let delta_r = r_s - r_ea_e;
        let approx_range = delta_r.norm();
        let u_as_e = delta_r / approx_range;
        if elevation(&c, &u_as_e) < config.mask_angle {
            continue;
        }
        // Groves (8.36), (8.35)
        let c_e_i = sagnac_matrix(approx_range);
        let delta_r_rot = c_e_i * r_s - r_ea_e;
        let range = delta_r_rot.norm();
        let los = match config.range_rate_los {
            RangeRateLos::Unrotated => u_as_e,
            RangeRateLos::Rotated => delta_r_rot / range,
        };
        // Groves (8.44)
        let range_rate = los.dot(&(c_e_i * (v_s + omega_ie * r_s) - (v_ea_e + omega_ie * r_ea_e)));
        let z_code: f64 = StandardNormal.sample(rng);
        let z_rate: f64 = StandardNormal.sample(rng);
        out[n] = GnssMeasurement {
            pseudo_range: range
                + biases[j]
                + config.rx_clock_offset
                + config.rx_clock_drift * t
                + config.code_track_err_sd * z_code,
            pseudo_range_rate: range_rate + config.rx_clock_drift + config.rate_track_err_sd * z_rate,
            r_es_e: r_s,
            v_es_e: v_s,
        };
        n += 1;
    }
    n
}
