//! IMU error model: biases, scale-factor and cross-coupling, gyro
//! g-dependence, white noise and quantization with carried residuals.
//! Groves' `IMU_model`, (4.16) and (4.17) (groves-model.md §5).

use nalgebra::{Matrix3, Vector3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// Fixed (per-run) IMU errors, SI units.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ImuErrors {
    /// Accelerometer biases b_a (m/s^2), body axes.
    pub b_a: Vector3<f64>,
    /// Gyro biases b_g (rad/s), body axes.
    pub b_g: Vector3<f64>,
    /// Accelerometer scale-factor and cross-coupling matrix M_a (unitless).
    pub m_a: Matrix3<f64>,
    /// Gyro scale-factor and cross-coupling matrix M_g (unitless).
    pub m_g: Matrix3<f64>,
    /// Gyro g-dependent bias matrix G_g (rad s / m).
    pub g_g: Matrix3<f64>,
    /// Accelerometer noise root-PSD (m s^-1.5).
    pub accel_noise_root_psd: f64,
    /// Gyro noise root-PSD (rad s^-0.5).
    pub gyro_noise_root_psd: f64,
    /// Accelerometer quantization level (m/s^2), 0 for none.
    pub accel_quant_level: f64,
    /// Gyro quantization level (rad/s), 0 for none.
    pub gyro_quant_level: f64,
}

/// One IMU output sample (averaged over the IMU interval).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuSample {
    pub f_ib_b: Vector3<f64>,
    pub omega_ib_b: Vector3<f64>,
}

/// The IMU's evolving state: the quantization residuals carried from one
/// sample to the next (Groves (4.17) discussion), initially zero.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuantResiduals {
    pub accel: Vector3<f64>,
    pub gyro: Vector3<f64>,
}

/// MATLAB `round` (halves away from zero, as `f64::round`) without a libm
/// call or an integer conversion, so that it vectorizes: floor via the
/// 2^52 rounding trick (exact for |x| < 2^52), then half up.
#[inline]
pub fn matlab_round(x: f64) -> f64 {
    /// IEEE 754 binary64: 2^52 is where the spacing of doubles reaches 1.
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let a = x.abs();
    if a.is_nan() || a >= TWO_52 {
        return x; // already an integer (or NaN)
    }
    let r = (a + TWO_52) - TWO_52; // a rounded to nearest, exactly
    let t = if r > a { r - 1.0 } else { r }; // floor(a)
    let up = if a - t >= 0.5 { 1.0 } else { 0.0 };
    (t + up).copysign(x)
}

#[inline]
fn quantize(x_u: &Vector3<f64>, res: &mut Vector3<f64>, q: f64) -> Vector3<f64> {
    if q > 0.0 {
        // DEVIATION from Groves' IMU_model: x * (1/q) instead of x / q (one
        // division, not three). The two differ only when x/q lies within an
        // ulp of a half-integer (probability ~1e-16 a sample).
        let inv_q = 1.0 / q;
        let mut out = Vector3::zeros();
        for i in 0..3 {
            let x = x_u[i] + res[i];
            out[i] = q * matlab_round(x * inv_q);
            res[i] = x - out[i];
        }
        out
    } else {
        *res = Vector3::zeros();
        *x_u
    }
}

/// Unit normal draws for one IMU sample's noise, accelerometer first,
/// then gyro, as Groves' `IMU_model` consumes them.
#[inline]
pub fn draw_imu_noise<R: Rng + ?Sized>(rng: &mut R) -> (Vector3<f64>, Vector3<f64>) {
    let mut z = [0.0; 6];
    for v in &mut z {
        *v = StandardNormal.sample(rng);
    }
    (Vector3::new(z[0], z[1], z[2]), Vector3::new(z[3], z[4], z[5]))
}

/// Simulated IMU output for true mean `f_ib_b`, `omega_ib_b` over `tau_i`,
/// given unit-normal draws `z_a`, `z_g` for the noise. Groves (4.16), (4.17);
/// G_g multiplies the *true* specific force.
#[inline]
pub fn imu_model(
    tau_i: f64,
    true_f_ib_b: &Vector3<f64>,
    true_omega_ib_b: &Vector3<f64>,
    errors: &ImuErrors,
    z_a: &Vector3<f64>,
    z_g: &Vector3<f64>,
    residuals: &mut QuantResiduals,
) -> ImuSample {
    let (n_a, n_g) = if tau_i > 0.0 {
        let inv_s = 1.0 / tau_i.sqrt();
        (
            z_a * (errors.accel_noise_root_psd * inv_s),
            z_g * (errors.gyro_noise_root_psd * inv_s),
        )
    } else {
        (Vector3::zeros(), Vector3::zeros())
    };
    // Groves (4.16): b_a + (I + M_a) f + n_a
    let f_u = errors.b_a + (true_f_ib_b + errors.m_a * true_f_ib_b) + n_a;
    // Groves (4.17): b_g + (I + M_g) omega + G_g f + n_g
    let w_u = errors.b_g + (true_omega_ib_b + errors.m_g * true_omega_ib_b) + errors.g_g * true_f_ib_b + n_g;
    ImuSample {
        f_ib_b: quantize(&f_u, &mut residuals.accel, errors.accel_quant_level),
        omega_ib_b: quantize(&w_u, &mut residuals.gyro, errors.gyro_quant_level),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantization_residual_preserves_the_integral() {
        // The sum of quantized outputs differs from the sum of inputs by the
        // final residual only, which is bounded by half a level.
        let mut res = Vector3::zeros();
        let q = 0.01;
        let mut sum_in = Vector3::zeros();
        let mut sum_out = Vector3::zeros();
        for k in 0..1000 {
            let x = Vector3::new(0.0123 * k as f64, -0.00377, 9.80665);
            sum_in += x;
            sum_out += quantize(&x, &mut res, q);
        }
        assert!((sum_in - sum_out - res).norm() < 1e-9);
        assert!(res.amax() <= 0.5 * q + 1e-12);
    }

    #[test]
    fn matlab_round_is_half_away_from_zero() {
        for x in [
            2.5,
            -2.5,
            0.5,
            -0.5,
            0.49999999999999994,
            1.4999999,
            -7.5000001,
            3.0,
            0.0,
            -0.0,
            1e17,
            -4.5e15 + 0.5,
        ] {
            assert_eq!(matlab_round(x).to_bits(), x.round().to_bits(), "{x}");
        }
    }
}
