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

/// A value on a 64-byte boundary: lane arrays of 8 or 16 doubles then
/// start on a cache line, so no vector load or store of them splits one.
#[derive(Clone, Copy, Debug, Default)]
#[repr(C, align(64))]
pub struct Aligned<T>(pub T);

impl<T> std::ops::Deref for Aligned<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T> std::ops::DerefMut for Aligned<T> {
    fn deref_mut(&mut self) -> &mut T {
        &mut self.0
    }
}

/// Called at the top of a loop over rows whose body loops over lanes:
/// keeps the compiler from vectorizing across the rows (with gathers and
/// scatters, which AVX-512 offers and which are far slower than the
/// contiguous lane-wise vectors it should use). An empty assembly block
/// that touches no memory: it costs nothing, but a loop holding one cannot
/// be widened, while the lane loop inside it still can.
#[inline(always)]
pub(crate) fn rows_not_lanes() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: an empty instruction sequence with no operands, no memory
    // access, no stack use and no flags changed.
    unsafe {
        std::arch::asm!("", options(nomem, nostack, preserves_flags));
    }
}

/// `L` navigation solutions: r, v (3 x L), C_b_e row-major (9 x L).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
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
/// results (fused multiply-adds are spelled out with `f64::mul_add`, which
/// the portable copy computes with a correctly rounded library call); the
/// wider ones handle more lanes per instruction (two with SSE2, four with
/// AVX2, eight with AVX-512).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Simd {
    Portable,
    Avx2,
    Avx512,
}

impl Simd {
    /// The copy to run on this CPU (checked once): the widest it has
    /// (AVX-512 with VL and DQ, else AVX2, each with FMA, else portable).
    /// `IMUCHECK_SIMD=portable` or `avx2` caps the choice (for comparisons).
    pub fn detect() -> Simd {
        static LEVEL: std::sync::OnceLock<Simd> = std::sync::OnceLock::new();
        *LEVEL.get_or_init(|| {
            let asked = std::env::var("IMUCHECK_SIMD").unwrap_or_default();
            let widest = Simd::available().pop().unwrap_or(Simd::Portable);
            match asked.as_str() {
                "portable" => Simd::Portable,
                "avx2" if widest == Simd::Avx512 => Simd::Avx2,
                _ => widest,
            }
        })
    }

    /// Every copy this CPU can run, narrowest first (for tests).
    pub fn available() -> Vec<Simd> {
        let mut v = vec![Simd::Portable];
        #[cfg(target_arch = "x86_64")]
        {
            use std::arch::is_x86_feature_detected as has;
            if has!("avx2") && has!("fma") {
                v.push(Simd::Avx2);
                if has!("avx512f") && has!("avx512vl") && has!("avx512dq") {
                    v.push(Simd::Avx512);
                }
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
/// [`Simd::detect`] (or [`Simd::available`]), so the CPU has it. The
/// kernel's const generics (`L`, and `N` for the richer filters' epoch)
/// are the copies' too.
macro_rules! simd_copies {
    ($(#[$meta:meta])* $vis:vis fn $name:ident<$(const $g:ident: usize),+>($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $kernel:path) => {
        $(#[$meta])*
        #[inline]
        #[allow(clippy::too_many_arguments)]
        $vis fn $name<$(const $g: usize),+>(simd: $crate::sim::lanes::Simd, $($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx2,fma")]
                #[allow(clippy::too_many_arguments)]
                fn avx2<$(const $g: usize),+>($($arg: $ty),*) $(-> $ret)? {
                    $kernel($($arg),*)
                }
                #[target_feature(enable = "avx512f,avx512vl,avx512dq,fma")]
                #[allow(clippy::too_many_arguments)]
                fn avx512<$(const $g: usize),+>($($arg: $ty),*) $(-> $ret)? {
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
    // The kernel defined here too (`#[inline(always)]`), then its dispatch
    // `$name`: one parameter list for both.
    ($(#[$kmeta:meta])* $kvis:vis fn $kernel:ident<$(const $g:ident: usize),+>($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? $body:block
     $(#[$meta:meta])* dispatch $vis:vis fn $name:ident) => {
        $(#[$kmeta])*
        #[inline(always)]
        #[allow(clippy::too_many_arguments)]
        $kvis fn $kernel<$(const $g: usize),+>($($arg: $ty),*) $(-> $ret)? $body

        $crate::sim::lanes::simd_copies! {
            $(#[$meta])*
            $vis fn $name<$(const $g: usize),+>($($arg: $ty),*) $(-> $ret)? => $kernel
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
    /// One IMU epoch of `L` runs in one kernel: the IMU outputs
    /// ([`ImuLanes::sample`]), less the filter's bias estimates `b_a`, `b_g`,
    /// into `f`, `w`, and the navigation equations with them
    /// ([`nav_equations_lanes`]).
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
    /// [`imu_nav_epoch`] through the copy for `simd`.
    dispatch pub fn imu_nav_epoch_dispatch
}

/// `a * b + c` with one rounding (`f64::mul_add`): one instruction in the
/// AVX2 and AVX-512 copies, a correctly rounded library call in the
/// portable one, so every copy gives the same bits.
#[inline(always)]
pub(crate) fn fma(a: f64, b: f64, c: f64) -> f64 {
    a.mul_add(b, c)
}

/// Groves' `Nav_equations_ECEF` for `L` runs over the same interval
/// `tau_i`, with per-lane specific force `f` and angular rate `w` (body,
/// bias-corrected). Written in stages, each across all lanes, so the
/// long-latency steps (the square root and division of the gravity model)
/// of every lane are in flight together; products and sums are fused.
#[inline(always)]
pub fn nav_equations_lanes<const L: usize>(tau_i: f64, nav: &mut NavLanes<L>, f: &[[f64; L]; 3], w: &[[f64; L]; 3]) {
    let alpha_ie = OMEGA_IE * tau_i;
    let ce = crate::sim::kinematics::c_earth(alpha_ie);
    let (ce0, se0) = (ce[(0, 0)], ce[(0, 1)]);
    let half_alpha = 0.5 * alpha_ie;
    let half_tau = 0.5 * tau_i;
    /// Groves (2.142).
    const K_J2: f64 = 1.5 * J_2 * (R_0 * R_0);
    const W2: f64 = OMEGA_IE * OMEGA_IE;
    const TWO_OMEGA: f64 = 2.0 * OMEGA_IE;

    // Gravity at the old position, Groves (2.142), (2.133).
    let mut g = Aligned([[0.0; L]; 3]);
    for l in 0..L {
        let (rx, ry, rz) = (nav.r[0][l], nav.r[1][l], nav.r[2][l]);
        let rz2 = rz * rz;
        let mag2 = fma(rx, rx, fma(ry, ry, rz2));
        let inv_r = 1.0 / mag2.sqrt();
        let inv_r2 = inv_r * inv_r;
        let z_scale = 5.0 * rz2 * inv_r2;
        let k = K_J2 * inv_r2;
        let mu_r3 = -MU * inv_r2 * inv_r;
        let k_xy = fma(-k, z_scale, k); // k (1 - z_scale)
        let k_z = fma(-k, z_scale, 3.0 * k); // k (3 - z_scale)
        g[0][l] = fma(mu_r3, fma(k_xy, rx, rx), W2 * rx);
        g[1][l] = fma(mu_r3, fma(k_xy, ry, ry), W2 * ry);
        g[2][l] = mu_r3 * fma(k_z, rz, rz);
    }

    // Rotation coefficients: the series for every lane at once (as
    // rotation_coefficients computes them); then the closed form, lane by
    // lane, where a lane's rotation exceeds the series' range (rare:
    // > 2 rad/s at 100 Hz).
    let mut a = Aligned([[0.0; L]; 3]);
    let mut m2s = Aligned([0.0; L]);
    let mut cs = Aligned([[0.0; L]; 3]);
    for l in 0..L {
        let (ax, ay, az) = (w[0][l] * tau_i, w[1][l] * tau_i, w[2][l] * tau_i);
        let m2 = fma(ax, ax, fma(ay, ay, az * az));
        (a[0][l], a[1][l], a[2][l], m2s[l]) = (ax, ay, az, m2);
        let (c1, c2, c3) = rotation_series(m2);
        (cs[0][l], cs[1][l], cs[2][l]) = (c1, c2, c3);
    }
    if m2s.iter().any(|&m2| m2 >= SERIES_LIMIT) {
        for l in 0..L {
            if m2s[l] >= SERIES_LIMIT {
                (cs[0][l], cs[1][l], cs[2][l]) = rotation_coefficients(m2s[l]);
            }
        }
    }

    for l in 0..L {
        let (ax, ay, az) = (a[0][l], a[1][l], a[2][l]);
        let (c1, c2, c3, m2) = (cs[0][l], cs[1][l], cs[2][l], m2s[l]);
        // Groves (5.73): C_new_old = I + c1 [a x] + c2 [a x]^2, [a x]^2 = a a' - m2 I
        let n = [
            fma(c2, fma(ax, ax, -m2), 1.0),
            fma(c2, ax * ay, -c1 * az),
            fma(c2, ax * az, c1 * ay),
            fma(c2, ay * ax, c1 * az),
            fma(c2, fma(ay, ay, -m2), 1.0),
            fma(c2, ay * az, -c1 * ax),
            fma(c2, az * ax, -c1 * ay),
            fma(c2, az * ay, c1 * ax),
            fma(c2, fma(az, az, -m2), 1.0),
        ];
        let o: [f64; 9] = std::array::from_fn(|k| nav.c[k][l]);
        // T = C_old C_new_old
        let t: [f64; 9] = std::array::from_fn(|k| {
            let (i, j) = (k / 3, k % 3);
            fma(o[3 * i], n[j], fma(o[3 * i + 1], n[3 + j], o[3 * i + 2] * n[6 + j]))
        });
        // Groves (5.75): C = C_Earth T, C_Earth = [c s 0; -s c 0; 0 0 1] (2.145)
        for j in 0..3 {
            nav.c[j][l] = fma(ce0, t[j], se0 * t[3 + j]);
            nav.c[3 + j][l] = fma(-se0, t[j], ce0 * t[3 + j]);
            nav.c[6 + j][l] = t[6 + j];
        }
        // Groves (5.84), (5.85): f_e = C_old (f + c2 a x f + c3 a x (a x f)) - alpha_ie/2 [z x] C_old f
        let (fx, fy, fz) = (f[0][l], f[1][l], f[2][l]);
        let (bx, by, bz) = (fma(ay, fz, -az * fy), fma(az, fx, -ax * fz), fma(ax, fy, -ay * fx));
        let (dx, dy, dz) = (fma(ay, bz, -az * by), fma(az, bx, -ax * bz), fma(ax, by, -ay * bx));
        let (gx, gy, gz) = (
            fma(c3, dx, fma(c2, bx, fx)),
            fma(c3, dy, fma(c2, by, fy)),
            fma(c3, dz, fma(c2, bz, fz)),
        );
        let cfx = fma(o[0], fx, fma(o[1], fy, o[2] * fz));
        let cfy = fma(o[3], fx, fma(o[4], fy, o[5] * fz));
        let fex = fma(o[0], gx, fma(o[1], gy, fma(o[2], gz, half_alpha * cfy)));
        let fey = fma(o[3], gx, fma(o[4], gy, fma(o[5], gz, -half_alpha * cfx)));
        let fez = fma(o[6], gx, fma(o[7], gy, o[8] * gz));
        // Groves (5.36) and (5.38)
        let (vx, vy, vz) = (nav.v[0][l], nav.v[1][l], nav.v[2][l]);
        let nvx = fma(tau_i, fma(TWO_OMEGA, vy, fex + g[0][l]), vx);
        let nvy = fma(tau_i, fma(-TWO_OMEGA, vx, fey + g[1][l]), vy);
        let nvz = fma(tau_i, fez + g[2][l], vz);
        nav.r[0][l] = fma(nvx + vx, half_tau, nav.r[0][l]);
        nav.r[1][l] = fma(nvy + vy, half_tau, nav.r[1][l]);
        nav.r[2][l] = fma(nvz + vz, half_tau, nav.r[2][l]);
        nav.v[0][l] = nvx;
        nav.v[1][l] = nvy;
        nav.v[2][l] = nvz;
    }
}

/// Per-lane IMU errors in structure-of-arrays form, with the constants
/// of [`crate::sim::imu::imu_model`] precomputed.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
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
    /// force, angular rate) into `f`, `w`. The scalar model's operations,
    /// including its reciprocal-of-q quantization, with products and sums
    /// fused; the SIMD copies run in [`imu_nav_epoch_dispatch`].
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
                let row = |m: &[[f64; L]; 9], v: &Vector3<f64>| {
                    fma(m[3 * i][l], v.x, fma(m[3 * i + 1][l], v.y, m[3 * i + 2][l] * v.z))
                };
                let (ma, mg, gg) = (row(&self.m_a, tf), row(&self.m_g, tw), row(&self.g_g, tf));
                f[i][l] = fma(z[i][l], sa, self.b_a[i][l] + (tf[i] + ma));
                w[i][l] = fma(z[3 + i][l], sg, self.b_g[i][l] + (tw[i] + mg) + gg);
            }
            for (i, (fi, wi)) in f.iter_mut().zip(w.iter_mut()).enumerate() {
                fi[l] = quantize_one(fi[l], &mut self.res[i][l], self.accel_q[l], self.accel_inv_q[l]);
                wi[l] = quantize_one(wi[l], &mut self.res[3 + i][l], self.gyro_q[l], self.gyro_inv_q[l]);
            }
        }
    }
}

/// One quantized output with its carried residual (as `imu::quantize`).
/// `f64::round` is MATLAB's round (halves away from zero), as
/// `imu::matlab_round`, bit for bit; in the AVX2 and AVX-512 copies it is
/// a few vector instructions (the portable copy calls the library).
#[inline(always)]
fn quantize_one(x_u: f64, res: &mut f64, q: f64, inv_q: f64) -> f64 {
    if q > 0.0 {
        let x = x_u + *res;
        let out = q * (x * inv_q).round();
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
                // Equal up to the roundings the fused operations save (the
                // quantized outputs, multiples of q, are equal outright
                // unless a value lies within an ulp of a half level).
                for i in 0..3 {
                    assert!(
                        (f[i][l] - s.f_ib_b[i]).abs() <= 1e-14 * s.f_ib_b[i].abs().max(1.0),
                        "k {k} lane {l}"
                    );
                    assert!(
                        (w[i][l] - s.omega_ib_b[i]).abs() <= 1e-14 * s.omega_ib_b[i].abs().max(1.0),
                        "k {k} lane {l}"
                    );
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
