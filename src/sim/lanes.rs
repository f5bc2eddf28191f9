//! The per-IMU-epoch work of `L` independent runs in lockstep, structure
//! of arrays: every quantity is `[f64; L]` (one value per run), so the
//! loops over lanes vectorize and the runs' dependency chains (attitude,
//! velocity -> gravity -> position) overlap instead of waiting on each
//! other. Each lane's arithmetic is the same whatever `L` is, so results
//! do not depend on how runs are grouped; `L = 1` is the scalar driver.
//!
//! The equations are those of [`crate::sim::nav::nav_equations_ecef`] (Groves
//! (2.145), (5.73), (5.75), (5.84), (5.85), (5.36), (5.38)) and
//! [`crate::sim::imu::imu_model`] ((4.16), (4.17)), written out per component.

use nalgebra::{Matrix3, Vector3};

use crate::sim::earth::{J_2, MU, OMEGA_IE, R_0};
use crate::sim::imu::ImuErrors;
use crate::sim::kinematics::{SERIES_LIMIT, rotation_coefficients, rotation_series};
use crate::sim::nav::NavState;

/// `L` navigation solutions: r, v (3 x L), C_b_e row-major (9 x L).
#[derive(Clone, Copy, Debug)]
pub struct NavLanes<const L: usize> {
    pub r: [[f64; L]; 3],
    pub v: [[f64; L]; 3],
    pub c: [[f64; L]; 9],
}

impl<const L: usize> NavLanes<L> {
    pub fn from_states(states: &[NavState; L]) -> Self {
        let mut n = NavLanes {
            r: [[0.0; L]; 3],
            v: [[0.0; L]; 3],
            c: [[0.0; L]; 9],
        };
        for (l, s) in states.iter().enumerate() {
            n.set(l, s);
        }
        n
    }

    /// Lane `l` as a [`NavState`].
    pub fn get(&self, l: usize) -> NavState {
        NavState {
            r_eb_e: Vector3::new(self.r[0][l], self.r[1][l], self.r[2][l]),
            v_eb_e: Vector3::new(self.v[0][l], self.v[1][l], self.v[2][l]),
            c_b_e: Matrix3::from_fn(|i, j| self.c[3 * i + j][l]),
        }
    }

    /// Overwrite lane `l`.
    pub fn set(&mut self, l: usize, s: &NavState) {
        for i in 0..3 {
            self.r[i][l] = s.r_eb_e[i];
            self.v[i][l] = s.v_eb_e[i];
            for j in 0..3 {
                self.c[3 * i + j][l] = s.c_b_e[(i, j)];
            }
        }
    }
}

/// Which compiled copy of the lane kernels runs. Rust neither fuses nor
/// reorders floating-point operations, so every copy gives bit-identical
/// results; the wider ones handle more lanes per instruction (two with
/// SSE2, four with AVX2, eight with AVX-512).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simd {
    Portable,
    Avx2,
    Avx512,
}

impl Simd {
    /// The copy to run on this CPU (checked once): the widest it has
    /// (AVX-512 with VL and DQ, else AVX2, else portable).
    /// `IMUCHECK_SIMD=portable` or `avx2` caps the choice (for comparisons).
    pub fn detect() -> Simd {
        #[cfg(target_arch = "x86_64")]
        {
            static LEVEL: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
            *LEVEL.get_or_init(|| {
                let asked = std::env::var("IMUCHECK_SIMD").unwrap_or_default();
                if asked != "portable"
                    && asked != "avx2"
                    && std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx512dq")
                {
                    Simd::Avx512
                } else if asked != "portable" && std::arch::is_x86_feature_detected!("avx2") {
                    Simd::Avx2
                } else {
                    Simd::Portable
                }
            })
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Simd::Portable
        }
    }

    /// The copy for the filter epoch: its AVX-512 copy measured about twice
    /// as slow as its AVX2 one on this project's Xeon VMs (the IMU model's
    /// runs three times as fast): there the compiler vectorizes the
    /// filter's row loops with gathers and scatters instead of across
    /// lanes. So the filter stays on AVX2.
    pub fn filter(self) -> Simd {
        match self {
            Simd::Avx512 => Simd::Avx2,
            s => s,
        }
    }

    /// Every copy this CPU can run, narrowest first (for tests).
    pub fn available() -> Vec<Simd> {
        let mut v = vec![Simd::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                v.push(Simd::Avx2);
            }
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                v.push(Simd::Avx512);
            }
        }
        v
    }
}

/// Defines `$name`, which runs the `#[inline(always)]` kernel `$kernel`
/// with the same arguments through a copy compiled for the instruction set
/// a [`Simd`] names. Each copy is a function of its own with the kernel's
/// parameters (so the compiler keeps knowing that `&mut` arguments do not
/// alias, which vectorization needs). The caller's `Simd` comes from
/// [`Simd::detect`] (or [`Simd::available`]), so the CPU has it.
macro_rules! simd_copies {
    ($(#[$meta:meta])* $vis:vis fn $name:ident<const L: usize>($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $kernel:path) => {
        $(#[$meta])*
        #[inline]
        #[allow(clippy::too_many_arguments)]
        $vis fn $name<const L: usize>(simd: $crate::sim::lanes::Simd, $($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                fn avx2<const L: usize>($($arg: $ty),*) $(-> $ret)? {
                    $kernel($($arg),*)
                }
                #[target_feature(enable = "avx512f,avx512vl,avx512dq")]
                #[allow(clippy::too_many_arguments)]
                fn avx512<const L: usize>($($arg: $ty),*) $(-> $ret)? {
                    $kernel($($arg),*)
                }
                match simd {
                    // SAFETY: the CPU has the instruction set (Simd::detect).
                    $crate::sim::lanes::Simd::Avx512 => unsafe { avx512($($arg),*) },
                    // SAFETY: as above.
                    $crate::sim::lanes::Simd::Avx2 => unsafe { avx2($($arg),*) },
                    $crate::sim::lanes::Simd::Portable => $kernel($($arg),*),
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                let _ = simd;
                $kernel($($arg),*)
            }
        }
    };
}
pub(crate) use simd_copies;

simd_copies! {
    /// [`nav_equations_lanes`] through the copy for `simd`.
    pub fn nav_equations_lanes_dispatch<const L: usize>(
        tau_i: f64,
        nav: &mut NavLanes<L>,
        f: &[[f64; L]; 3],
        w: &[[f64; L]; 3],
    ) => nav_equations_lanes
}

simd_copies! {
    /// [`imu_nav_epoch`] through the copy for `simd`.
    pub fn imu_nav_epoch_dispatch<const L: usize>(
        imu: &mut ImuLanes<L>,
        tau_i: f64,
        true_f_ib_b: &Vector3<f64>,
        true_omega_ib_b: &Vector3<f64>,
        z: &[[f64; L]; 6],
        b_a: &[[f64; L]; 3],
        b_g: &[[f64; L]; 3],
        nav: &mut NavLanes<L>,
        f: &mut [[f64; L]; 3],
        w: &mut [[f64; L]; 3],
    ) => imu_nav_epoch
}

/// One IMU epoch of `L` runs in one kernel: the IMU outputs
/// ([`ImuLanes::sample`]), less the filter's bias estimates `b_a`, `b_g`,
/// into `f`, `w`, and the navigation equations with them
/// ([`nav_equations_lanes`]).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn imu_nav_epoch<const L: usize>(
    imu: &mut ImuLanes<L>,
    tau_i: f64,
    true_f_ib_b: &Vector3<f64>,
    true_omega_ib_b: &Vector3<f64>,
    z: &[[f64; L]; 6],
    b_a: &[[f64; L]; 3],
    b_g: &[[f64; L]; 3],
    nav: &mut NavLanes<L>,
    f: &mut [[f64; L]; 3],
    w: &mut [[f64; L]; 3],
) {
    imu.sample(tau_i, true_f_ib_b, true_omega_ib_b, z, f, w);
    for i in 0..3 {
        for l in 0..L {
            f[i][l] -= b_a[i][l];
            w[i][l] -= b_g[i][l];
        }
    }
    nav_equations_lanes(tau_i, nav, f, w);
}

/// Groves' `Nav_equations_ECEF` for `L` runs over the same interval
/// `tau_i`, with per-lane specific force `f` and angular rate `w` (body,
/// bias-corrected).
#[inline(always)]
pub fn nav_equations_lanes<const L: usize>(tau_i: f64, nav: &mut NavLanes<L>, f: &[[f64; L]; 3], w: &[[f64; L]; 3]) {
    let alpha_ie = OMEGA_IE * tau_i;
    let ce = crate::sim::kinematics::c_earth(alpha_ie);
    let (ce0, se0) = (ce[(0, 0)], ce[(0, 1)]);
    let mut m2s = [0.0; L];
    for l in 0..L {
        let (ax, ay, az) = (w[0][l] * tau_i, w[1][l] * tau_i, w[2][l] * tau_i);
        m2s[l] = ax * ax + ay * ay + az * az;
    }
    // Series coefficients for every lane at once (as rotation_coefficients
    // computes them); then the closed form, lane by lane, where a lane's
    // rotation exceeds the series' range (rare: > 2 rad/s at 100 Hz).
    let mut cs = [[0.0; L]; 3];
    for l in 0..L {
        let (c1, c2, c3) = rotation_series(m2s[l]);
        cs[0][l] = c1;
        cs[1][l] = c2;
        cs[2][l] = c3;
    }
    if m2s.iter().any(|&m2| m2 >= SERIES_LIMIT) {
        for l in 0..L {
            if m2s[l] >= SERIES_LIMIT {
                let (c1, c2, c3) = rotation_coefficients(m2s[l]);
                cs[0][l] = c1;
                cs[1][l] = c2;
                cs[2][l] = c3;
            }
        }
    }
    for l in 0..L {
        let (ax, ay, az) = (w[0][l] * tau_i, w[1][l] * tau_i, w[2][l] * tau_i);
        let (c1, c2, c3, m2) = (cs[0][l], cs[1][l], cs[2][l], m2s[l]);
        // Groves (5.73): C_new_old = I + c1 [a x] + c2 [a x]^2, [a x]^2 = a a' - m2 I
        let n = [
            1.0 + c2 * (ax * ax - m2),
            -c1 * az + c2 * (ax * ay),
            c1 * ay + c2 * (ax * az),
            c1 * az + c2 * (ay * ax),
            1.0 + c2 * (ay * ay - m2),
            -c1 * ax + c2 * (ay * az),
            -c1 * ay + c2 * (az * ax),
            c1 * ax + c2 * (az * ay),
            1.0 + c2 * (az * az - m2),
        ];
        let o = [
            nav.c[0][l],
            nav.c[1][l],
            nav.c[2][l],
            nav.c[3][l],
            nav.c[4][l],
            nav.c[5][l],
            nav.c[6][l],
            nav.c[7][l],
            nav.c[8][l],
        ];
        // T = C_old C_new_old
        let mut t = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                t[3 * i + j] = o[3 * i] * n[j] + o[3 * i + 1] * n[3 + j] + o[3 * i + 2] * n[6 + j];
            }
        }
        // Groves (5.75): C = C_Earth T, C_Earth = [c s 0; -s c 0; 0 0 1] (2.145)
        for j in 0..3 {
            nav.c[j][l] = ce0 * t[j] + se0 * t[3 + j];
            nav.c[3 + j][l] = -se0 * t[j] + ce0 * t[3 + j];
            nav.c[6 + j][l] = t[6 + j];
        }
        // Groves (5.84), (5.85): f_e = C_old (f + c2 a x f + c3 a x (a x f)) - alpha_ie/2 [z x] C_old f
        let (fx, fy, fz) = (f[0][l], f[1][l], f[2][l]);
        let (bx, by, bz) = (ay * fz - az * fy, az * fx - ax * fz, ax * fy - ay * fx);
        let (dx, dy, dz) = (ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx);
        let (gx, gy, gz) = (fx + c2 * bx + c3 * dx, fy + c2 * by + c3 * dy, fz + c2 * bz + c3 * dz);
        let cfx = o[0] * fx + o[1] * fy + o[2] * fz;
        let cfy = o[3] * fx + o[4] * fy + o[5] * fz;
        let fex = o[0] * gx + o[1] * gy + o[2] * gz + 0.5 * alpha_ie * cfy;
        let fey = o[3] * gx + o[4] * gy + o[5] * gz - 0.5 * alpha_ie * cfx;
        let fez = o[6] * gx + o[7] * gy + o[8] * gz;
        // Gravity at the old position, Groves (2.142), (2.133)
        let (rx, ry, rz) = (nav.r[0][l], nav.r[1][l], nav.r[2][l]);
        let mag2 = rx * rx + ry * ry + rz * rz;
        let inv_r = 1.0 / mag2.sqrt();
        let inv_r2 = inv_r * inv_r;
        let z_scale = 5.0 * (rz * rz) * inv_r2;
        let k = 1.5 * J_2 * (R_0 * R_0) * inv_r2;
        let mu_r3 = -MU * inv_r2 * inv_r;
        let w2 = OMEGA_IE * OMEGA_IE;
        let grx = mu_r3 * (rx + k * (1.0 - z_scale) * rx) + w2 * rx;
        let gry = mu_r3 * (ry + k * (1.0 - z_scale) * ry) + w2 * ry;
        let grz = mu_r3 * (rz + k * (3.0 - z_scale) * rz);
        // Groves (5.36) and (5.38)
        let (vx, vy, vz) = (nav.v[0][l], nav.v[1][l], nav.v[2][l]);
        let nvx = vx + tau_i * (fex + grx + 2.0 * OMEGA_IE * vy);
        let nvy = vy + tau_i * (fey + gry - 2.0 * OMEGA_IE * vx);
        let nvz = vz + tau_i * (fez + grz);
        nav.r[0][l] = rx + (nvx + vx) * 0.5 * tau_i;
        nav.r[1][l] = ry + (nvy + vy) * 0.5 * tau_i;
        nav.r[2][l] = rz + (nvz + vz) * 0.5 * tau_i;
        nav.v[0][l] = nvx;
        nav.v[1][l] = nvy;
        nav.v[2][l] = nvz;
    }
}

/// Per-lane IMU errors in structure-of-arrays form, with the constants
/// of [`crate::sim::imu::imu_model`] precomputed.
#[derive(Clone, Copy, Debug)]
pub struct ImuLanes<const L: usize> {
    b_a: [[f64; L]; 3],
    b_g: [[f64; L]; 3],
    /// M_a, M_g, G_g row-major.
    m_a: [[f64; L]; 9],
    m_g: [[f64; L]; 9],
    g_g: [[f64; L]; 9],
    accel_noise: [f64; L],
    gyro_noise: [f64; L],
    accel_q: [f64; L],
    gyro_q: [f64; L],
    /// 1 / q, computed once (the kernel multiplies by it, as `imu::quantize`).
    accel_inv_q: [f64; L],
    gyro_inv_q: [f64; L],
    /// Quantization residuals carried between samples, accelerometer then gyro.
    res: [[f64; L]; 6],
}

impl<const L: usize> ImuLanes<L> {
    pub fn new(errors: &[ImuErrors; L]) -> Self {
        let v = |f: &dyn Fn(&ImuErrors) -> Vector3<f64>| -> [[f64; L]; 3] {
            std::array::from_fn(|i| std::array::from_fn(|l| f(&errors[l])[i]))
        };
        let m = |f: &dyn Fn(&ImuErrors) -> Matrix3<f64>| -> [[f64; L]; 9] {
            std::array::from_fn(|k| std::array::from_fn(|l| f(&errors[l])[(k / 3, k % 3)]))
        };
        ImuLanes {
            b_a: v(&|e| e.b_a),
            b_g: v(&|e| e.b_g),
            m_a: m(&|e| e.m_a),
            m_g: m(&|e| e.m_g),
            g_g: m(&|e| e.g_g),
            accel_noise: std::array::from_fn(|l| errors[l].accel_noise_root_psd),
            gyro_noise: std::array::from_fn(|l| errors[l].gyro_noise_root_psd),
            accel_q: std::array::from_fn(|l| errors[l].accel_quant_level),
            gyro_q: std::array::from_fn(|l| errors[l].gyro_quant_level),
            accel_inv_q: std::array::from_fn(|l| 1.0 / errors[l].accel_quant_level),
            gyro_inv_q: std::array::from_fn(|l| 1.0 / errors[l].gyro_quant_level),
            res: [[0.0; L]; 6],
        }
    }

    /// Groves' `IMU_model` ((4.16), (4.17)) for every lane: the shared true
    /// `f_ib_b`, `omega_ib_b` over `tau_i`, per-lane unit normals `z`
    /// (accelerometer x, y, z, gyro x, y, z). Writes the outputs (specific
    /// force, angular rate) into `f`, `w`. Same operations as the scalar
    /// model, including its reciprocal-of-q quantization; the SIMD copies
    /// run in [`imu_nav_epoch_dispatch`].
    #[inline(always)]
    pub fn sample(
        &mut self,
        tau_i: f64,
        true_f_ib_b: &Vector3<f64>,
        true_omega_ib_b: &Vector3<f64>,
        z: &[[f64; L]; 6],
        f: &mut [[f64; L]; 3],
        w: &mut [[f64; L]; 3],
    ) {
        let inv_s = if tau_i > 0.0 { 1.0 / tau_i.sqrt() } else { 0.0 };
        let (tf, tw) = (true_f_ib_b, true_omega_ib_b);
        for l in 0..L {
            let (sa, sg) = (self.accel_noise[l] * inv_s, self.gyro_noise[l] * inv_s);
            for i in 0..3 {
                let ma = self.m_a[3 * i][l] * tf.x + self.m_a[3 * i + 1][l] * tf.y + self.m_a[3 * i + 2][l] * tf.z;
                let mg = self.m_g[3 * i][l] * tw.x + self.m_g[3 * i + 1][l] * tw.y + self.m_g[3 * i + 2][l] * tw.z;
                let gg = self.g_g[3 * i][l] * tf.x + self.g_g[3 * i + 1][l] * tf.y + self.g_g[3 * i + 2][l] * tf.z;
                f[i][l] = self.b_a[i][l] + (tf[i] + ma) + z[i][l] * sa;
                w[i][l] = self.b_g[i][l] + (tw[i] + mg) + gg + z[3 + i][l] * sg;
            }
            for (i, (fi, wi)) in f.iter_mut().zip(w.iter_mut()).enumerate() {
                fi[l] = quantize_one(fi[l], &mut self.res[i][l], self.accel_q[l], self.accel_inv_q[l]);
                wi[l] = quantize_one(wi[l], &mut self.res[3 + i][l], self.gyro_q[l], self.gyro_inv_q[l]);
            }
        }
    }
}

/// One quantized output with its carried residual (as `imu::quantize`).
#[inline]
fn quantize_one(x_u: f64, res: &mut f64, q: f64, inv_q: f64) -> f64 {
    if q > 0.0 {
        let x = x_u + *res;
        let out = q * crate::sim::imu::matlab_round(x * inv_q);
        *res = x - out;
        out
    } else {
        *res = 0.0;
        x_u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::nav::nav_equations_ecef;

    #[test]
    fn imu_lanes_match_the_scalar_imu_model() {
        use crate::sim::imu::{QuantResiduals, imu_model};
        let mk = |k: f64| ImuErrors {
            b_a: Vector3::new(0.01, -0.02, 0.03) * k,
            b_g: Vector3::new(1e-4, 2e-4, -3e-4) * k,
            m_a: Matrix3::from_fn(|i, j| 1e-3 * (1.0 + i as f64 - 2.0 * j as f64) * k),
            m_g: Matrix3::from_fn(|i, j| 2e-3 * (1.0 - i as f64 + j as f64) * k),
            g_g: Matrix3::from_fn(|i, j| 1e-6 * (i as f64 + 0.5 * j as f64) * k),
            accel_noise_root_psd: 1e-3 * k,
            gyro_noise_root_psd: 1e-5 * k,
            accel_quant_level: 0.01,
            gyro_quant_level: 2e-4,
        };
        let errs = [mk(1.0), mk(-2.0)];
        let mut lanes = ImuLanes::new(&errs);
        let mut res = [QuantResiduals::default(); 2];
        for k in 0..500 {
            let t = k as f64 * 0.01;
            let tf = Vector3::new(t.sin(), 0.3 * t.cos(), -9.8 + 0.1 * t);
            let tw = Vector3::new(0.1 * t.cos(), -0.05, 0.2 * (2.0 * t).sin());
            let z: [[f64; 2]; 6] = std::array::from_fn(|i| [((k * 7 + i) as f64).sin(), ((k * 3 + i) as f64).cos()]);
            let (mut f, mut w) = ([[0.0; 2]; 3], [[0.0; 2]; 3]);
            lanes.sample(0.01, &tf, &tw, &z, &mut f, &mut w);
            for l in 0..2 {
                let za = Vector3::new(z[0][l], z[1][l], z[2][l]);
                let zg = Vector3::new(z[3][l], z[4][l], z[5][l]);
                let s = imu_model(0.01, &tf, &tw, &errs[l], &za, &zg, &mut res[l]);
                for i in 0..3 {
                    assert_eq!(f[i][l], s.f_ib_b[i], "k {k} lane {l}");
                    assert_eq!(w[i][l], s.omega_ib_b[i], "k {k} lane {l}");
                }
            }
        }
    }

    #[test]
    fn every_simd_copy_of_the_navigation_kernel_is_bit_identical() {
        let c = crate::sim::frames::euler_to_ctm(&Vector3::new(0.3, -0.1, 1.0)).transpose();
        let s0 = NavState {
            r_eb_e: Vector3::new(4_022_036.9, -120.0, 4_933_552.4),
            v_eb_e: Vector3::new(1.0, 20.0, -0.3),
            c_b_e: crate::sim::frames::c_e_n(0.89, 0.0).transpose() * c,
        };
        let f: [[f64; 8]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|l| 0.1 * (i + l) as f64 - 9.8 * f64::from(i == 2)));
        let w: [[f64; 8]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|l| 0.01 * (i as f64 - l as f64) + 0.7 * f64::from(l == 3)));
        let run = |simd: Simd| {
            let mut a = NavLanes::<8>::from_states(&[s0; 8]);
            for _ in 0..2000 {
                nav_equations_lanes_dispatch(simd, 0.01, &mut a, &f, &w);
            }
            a
        };
        let portable = run(Simd::Portable);
        for simd in Simd::available() {
            let a = run(simd);
            assert_eq!((a.r, a.v, a.c), (portable.r, portable.v, portable.c), "{simd:?}");
        }
    }

    #[test]
    fn lanes_match_the_scalar_navigation_equations() {
        let c = crate::sim::frames::euler_to_ctm(&Vector3::new(0.1, -0.2, 2.0)).transpose();
        let s0 = NavState {
            r_eb_e: Vector3::new(4_022_036.9, -120.0, 4_933_552.4),
            v_eb_e: Vector3::new(1.0, 20.0, -0.3),
            c_b_e: crate::sim::frames::c_e_n(0.89, 0.0).transpose() * c,
        };
        let cases = [
            (Vector3::new(0.1, -0.2, -9.8), Vector3::new(0.01, -0.02, 0.3)),
            (Vector3::new(-3.0, 5.0, -12.0), Vector3::new(2.5, 1.0, -1.5)), // beyond the series' range
            (Vector3::new(0.0, 0.0, -9.81), Vector3::zeros()),
        ];
        let mut lanes = NavLanes::<3>::from_states(&[s0; 3]);
        let mut f = [[0.0; 3]; 3];
        let mut w = [[0.0; 3]; 3];
        for (l, (fl, wl)) in cases.iter().enumerate() {
            for i in 0..3 {
                f[i][l] = fl[i];
                w[i][l] = wl[i];
            }
        }
        let mut scalar = [s0; 3];
        for _ in 0..1000 {
            nav_equations_lanes(0.01, &mut lanes, &f, &w);
            for (l, (fl, wl)) in cases.iter().enumerate() {
                scalar[l] = nav_equations_ecef(0.01, &scalar[l], fl, wl);
            }
        }
        for (l, b) in scalar.iter().enumerate() {
            let a = lanes.get(l);
            assert!(
                (a.r_eb_e - b.r_eb_e).norm() < 1e-7,
                "lane {l}: {}",
                (a.r_eb_e - b.r_eb_e).norm()
            );
            assert!((a.v_eb_e - b.v_eb_e).norm() < 1e-9, "lane {l}");
            assert!((a.c_b_e - b.c_b_e).amax() < 1e-12, "lane {l}");
        }
    }
}
