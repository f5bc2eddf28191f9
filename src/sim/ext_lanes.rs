//! The richer filters ([`super::kf_ext`], method.md §1 "Richer filters") for `L` runs in
//! lockstep, structure of arrays as [`super::lanes`] and the 15-state
//! [`super::kf::lc_kf_epoch_lanes`]: one IMU step (outputs, corrections for
//! the estimated biases and M_a, M_g, G_g, navigation equations, the
//! higher-order blocks summed) and one filter epoch of N states, every
//! step across the lanes so that the SIMD copies handle several runs per
//! instruction. Each lane's arithmetic is the same whatever `L` is (and in
//! every copy: products and sums fused with `f64::mul_add`), so a run's
//! numbers do not depend on the group it ran in. The one-run driver of
//! the Monte Carlo is this with one lane; [`super::kf_ext::lc_kf_epoch_ext`]
//! (nalgebra, the equations as written) is the reference it is tested
//! against (tests/it/ext_lanes.rs).
//!
//! P is N x N per lane, column-major (`p[j][i][l]` = lane l's P(i, j)),
//! kept on the heap (42 x 42 x 8 lanes is 113 KB). The transition is
//! Phi = I + D with D non-zero in the attitude, velocity and position rows
//! only (Groves (14.50), the higher-order columns of
//! [`super::kf_terms::HigherOrderBlocks`]), so that
//! Phi M Phi' = M + D M + (D M)' + D M D' changes only those 9 rows and
//! columns of M = P+ + Q/2: 9 N^2 products for D M, with D applied to each
//! column as in the 15-state epoch.

use nalgebra::{Matrix3, SMatrix, Vector3};

use super::kf::{ATT, BA, BG, ImuBias, KfConfig, KfError, KfInput, POS, VEL};
use super::kf_ext::{HigherOrderConfig, HigherOrderEstimates, initialize_p_ext, offsets};
use super::kf_terms::{FilterVariant, HigherOrderBlocks};
use super::kf_update::{self, Carried, MeasurementNoise, UpdateScratch};
use super::lanes::{ImuLanes, NavLanes, fma, nav_equations_lanes, rows_not_lanes, simd_copies};

/// A 3 x 9 block per lane: `[row][column][lane]`.
pub type Block39<const L: usize> = [[[f64; L]; 9]; 3];

/// [`HigherOrderBlocks`] of `L` runs: column 3 i + j of each block is the
/// sum over the interval's IMU steps of C_b_e e_i x_j tau_i.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct HigherOrderBlocksLanes<const L: usize> {
    pub vel_m_a: Block39<L>,
    pub att_m_g: Block39<L>,
    pub att_g_g: Block39<L>,
}

impl<const L: usize> Default for HigherOrderBlocksLanes<L> {
    fn default() -> Self {
        HigherOrderBlocksLanes {
            vel_m_a: [[[0.0; L]; 9]; 3],
            att_m_g: [[[0.0; L]; 9]; 3],
            att_g_g: [[[0.0; L]; 9]; 3],
        }
    }
}

impl<const L: usize> HigherOrderBlocksLanes<L> {
    /// Lane `l`'s blocks.
    pub fn get(&self, l: usize) -> HigherOrderBlocks {
        let m = |b: &Block39<L>| SMatrix::<f64, 3, 9>::from_fn(|r, c| b[r][c][l]);
        HigherOrderBlocks {
            vel_m_a: m(&self.vel_m_a),
            att_m_g: m(&self.att_m_g),
            att_g_g: m(&self.att_g_g),
        }
    }
}

/// The filter's running estimates of `L` runs: biases (body) and M_a,
/// M_g, G_g row-major (zero where the variant does not estimate them).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct EstimatesLanes<const L: usize> {
    pub b_a: [[f64; L]; 3],
    pub b_g: [[f64; L]; 3],
    pub m_a: [[f64; L]; 9],
    pub m_g: [[f64; L]; 9],
    pub g_g: [[f64; L]; 9],
}

impl<const L: usize> EstimatesLanes<L> {
    /// Lane `l`'s bias estimates.
    pub fn bias(&self, l: usize) -> ImuBias {
        ImuBias {
            b_a: Vector3::new(self.b_a[0][l], self.b_a[1][l], self.b_a[2][l]),
            b_g: Vector3::new(self.b_g[0][l], self.b_g[1][l], self.b_g[2][l]),
        }
    }

    /// Lane `l`'s higher-order estimates.
    pub fn higher_order(&self, l: usize) -> HigherOrderEstimates {
        let m = |a: &[[f64; L]; 9]| Matrix3::from_fn(|i, j| a[3 * i + j][l]);
        HigherOrderEstimates {
            m_a: m(&self.m_a),
            m_g: m(&self.m_g),
            g_g: m(&self.g_g),
        }
    }
}

/// A `[T; N]` of `v` made on the heap, never on the stack (a large P need
/// not fit a thread's stack).
fn boxed<T: Copy, const N: usize>(v: T) -> Box<[T; N]> {
    match vec![v; N].into_boxed_slice().try_into() {
        Ok(b) => b,
        Err(_) => unreachable!("a vector of N elements is an array of N"),
    }
}

/// The working arrays of one epoch, allocated once per group of runs.
struct Scratch<const N: usize, const L: usize> {
    /// D M, 9 x N: `dm[r][c]`.
    dm: Box<[[[f64; L]; N]; 9]>,
    /// P-'s position and velocity columns (P- H' = -w).
    w: Box<[[[f64; L]; N]; 6]>,
    /// The gain, N x 6 by columns.
    gain: Box<[[[f64; L]; N]; 6]>,
    /// The Cholesky factor of the positive-definiteness check, by rows.
    chol: Box<[[[f64; L]; N]; N]>,
}

/// The state of `L` runs of one richer filter in lockstep: P and the
/// estimates.
pub struct KfExtLanes<const N: usize, const L: usize> {
    variant: FilterVariant,
    /// Column-major: `p[j][i][l]` is lane l's P(i, j).
    p: Box<[[[f64; L]; N]; N]>,
    pub est: EstimatesLanes<L>,
    scratch: Scratch<N, L>,
}

impl<const N: usize, const L: usize> KfExtLanes<N, L> {
    /// P0 of each lane's tuning ([`initialize_p_ext`]), zero estimates.
    pub fn new(variant: FilterVariant, kf: &[KfConfig; L], ho: &[HigherOrderConfig; L]) -> Self {
        assert_eq!(N, variant.n_states(), "the matrix size is the variant's");
        let mut p = boxed::<[[f64; L]; N], N>([[0.0; L]; N]);
        for l in 0..L {
            let p0 = initialize_p_ext::<N>(variant, &kf[l], &ho[l]);
            for (j, col) in p.iter_mut().enumerate() {
                for (i, v) in col.iter_mut().enumerate() {
                    v[l] = p0[(i, j)];
                }
            }
        }
        KfExtLanes {
            variant,
            p,
            est: EstimatesLanes {
                b_a: [[0.0; L]; 3],
                b_g: [[0.0; L]; 3],
                m_a: [[0.0; L]; 9],
                m_g: [[0.0; L]; 9],
                g_g: [[0.0; L]; 9],
            },
            scratch: Scratch {
                dm: boxed([[0.0; L]; N]),
                w: boxed([[0.0; L]; N]),
                gain: boxed([[0.0; L]; N]),
                chol: boxed([[0.0; L]; N]),
            },
        }
    }

    pub fn variant(&self) -> FilterVariant {
        self.variant
    }

    /// Lane `l`'s P(i, j).
    #[inline]
    pub fn p_entry(&self, i: usize, j: usize, l: usize) -> f64 {
        self.p[j][i][l]
    }

    /// Lane `l`'s P.
    pub fn p(&self, l: usize) -> SMatrix<f64, N, N> {
        SMatrix::from_fn(|i, j| self.p[j][i][l])
    }

    /// Whether each lane's P is finite everywhere.
    #[inline(always)]
    fn finite_lanes(&self) -> [bool; L] {
        kf_update::finite_lanes(&self.p)
    }
}

simd_copies! {
    /// One IMU epoch of `L` runs of `variant`'s filter: the IMU outputs
    /// ([`ImuLanes::sample`]) less the estimated biases and corrected for
    /// the estimated M_a, M_g, G_g (second order, Groves (4.16), (4.17)
    /// inverted, as [`HigherOrderEstimates::correct`]) into `f`, `w`; the
    /// navigation equations with them ([`nav_equations_lanes`]); and the
    /// step added to `blocks` at the step's mean attitude (the columns the
    /// variant uses only, as [`HigherOrderBlocks::add_for`]).
    pub fn imu_nav_epoch_ext<const L: usize>(
        imu: &mut ImuLanes<L>,
        tau_i: f64,
        true_f_ib_b: &Vector3<f64>,
        true_omega_ib_b: &Vector3<f64>,
        z: &[[f64; L]; 6],
        est: &EstimatesLanes<L>,
        nav: &mut NavLanes<L>,
        f: &mut [[f64; L]; 3],
        w: &mut [[f64; L]; 3],
        blocks: &mut HigherOrderBlocksLanes<L>,
        variant: FilterVariant,
    ) {
        imu.sample(tau_i, true_f_ib_b, true_omega_ib_b, z, f, w);
        // (Loops, not `std::array::from_fn`: its closures are compiled
        // outside the SIMD copy, and `mul_add` there is a library call.)
        for l in 0..L {
            let (mut fb, mut wb, mut fc) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            for i in 0..3 {
                fb[i] = f[i][l] - est.b_a[i][l];
                wb[i] = w[i][l] - est.b_g[i][l];
            }
            let row = |m: &[[f64; L]; 9], i: usize, v: &[f64; 3]| {
                fma(m[3 * i][l], v[0], fma(m[3 * i + 1][l], v[1], m[3 * i + 2][l] * v[2]))
            };
            // Second order, as [`HigherOrderEstimates::correct`].
            let (mut f1, mut v, mut w1) = ([0.0; 3], [0.0; 3], [0.0; 3]);
            for i in 0..3 {
                f1[i] = fb[i] - row(&est.m_a, i, &fb);
            }
            for i in 0..3 {
                fc[i] = fb[i] - row(&est.m_a, i, &f1);
            }
            for i in 0..3 {
                v[i] = wb[i] - row(&est.g_g, i, &fc);
            }
            for i in 0..3 {
                w1[i] = v[i] - row(&est.m_g, i, &v);
            }
            for i in 0..3 {
                f[i][l] = fc[i];
                w[i][l] = v[i] - row(&est.m_g, i, &w1);
            }
        }
        let old_c = nav.c;
        nav_equations_lanes(tau_i, nav, f, w);
        let half_tau = 0.5 * tau_i;
        // Column i of the mean C_b_e times tau_i: ct[3 r + i].
        let mut ct = [[0.0; L]; 9];
        for k in 0..9 {
            for l in 0..L {
                ct[k][l] = (old_c[k][l] + nav.c[k][l]) * half_tau;
            }
        }
        for &(i, j) in variant.m_elements() {
            let k = 3 * i + j;
            for r in 0..3 {
                for l in 0..L {
                    let c = ct[3 * r + i][l];
                    blocks.vel_m_a[r][k][l] = fma(c, f[j][l], blocks.vel_m_a[r][k][l]);
                    blocks.att_m_g[r][k][l] = fma(c, w[j][l], blocks.att_m_g[r][k][l]);
                }
            }
        }
        if variant.estimates_g_dependence() {
            for k in 0..9 {
                let (i, j) = (k / 3, k % 3);
                for r in 0..3 {
                    for l in 0..L {
                        blocks.att_g_g[r][k][l] = fma(ct[3 * r + i][l], f[j][l], blocks.att_g_g[r][k][l]);
                    }
                }
            }
        }
    }
    /// [`imu_nav_epoch_ext`] through the copy for `simd`.
    dispatch pub fn imu_nav_epoch_ext_dispatch
}

/// D of Phi = I + D for one epoch (Groves (14.50)), the 15 states' blocks
/// per lane (the constant Earth-rate blocks shared) and the interval's
/// higher-order blocks.
struct Transition<'a, const L: usize> {
    /// The basic filter's blocks (attitude, velocity and position rows).
    base: super::kf::Transition<L>,
    blocks: &'a HigherOrderBlocksLanes<L>,
    variant: FilterVariant,
}

impl<const L: usize> Transition<'_, L> {
    /// D x for one N-vector `x` of every lane: its attitude, velocity and
    /// position rows (the other rows of D are zero).
    #[inline(always)]
    fn apply<const N: usize>(&self, x: &[[f64; L]; N]) -> [[f64; L]; 9] {
        let mut out = [[0.0; L]; 9];
        for l in 0..L {
            let v3 = |o: usize| [x[o][l], x[o + 1][l], x[o + 2][l]];
            let (att, vel, pos, ba, bg) = (v3(ATT), v3(VEL), v3(POS), v3(BA), v3(BG));
            for i in 0..3 {
                let r = 3 * i;
                let dot = |acc: f64, m: [f64; 3], v: [f64; 3]| fma(m[0], v[0], fma(m[1], v[1], fma(m[2], v[2], acc)));
                let lane = |b: &[[f64; L]; 9]| [b[r][l], b[r + 1][l], b[r + 2][l]];
                let row = |m: &[f64; 9]| [m[r], m[r + 1], m[r + 2]];
                let t = &self.base;
                out[ATT + i][l] = dot(dot(0.0, lane(&t.c_tau), bg), row(&t.aa), att);
                out[VEL + i][l] = dot(
                    dot(dot(dot(0.0, lane(&t.c_tau), ba), lane(&t.vp), pos), row(&t.vv), vel),
                    lane(&t.va),
                    att,
                );
                out[POS + i][l] = t.tau_s * vel[i];
            }
        }
        let (ma, mg, gg) = offsets(self.variant);
        let b = self.blocks;
        for (k, &(i, j)) in self.variant.m_elements().iter().enumerate() {
            let c = 3 * i + j;
            for r in 0..3 {
                rows_not_lanes();
                for l in 0..L {
                    out[VEL + r][l] = fma(b.vel_m_a[r][c][l], x[ma + k][l], out[VEL + r][l]);
                    out[ATT + r][l] = fma(b.att_m_g[r][c][l], x[mg + k][l], out[ATT + r][l]);
                }
            }
        }
        if let Some(gg) = gg {
            for k in 0..9 {
                for r in 0..3 {
                    rows_not_lanes();
                    for l in 0..L {
                        out[ATT + r][l] = fma(b.att_g_g[r][k][l], x[gg + k][l], out[ATT + r][l]);
                    }
                }
            }
        }
        out
    }
}

/// Half the system noise Q of every lane (Groves (14.82) for the 15
/// states, the extra states' random walks), its diagonal: Q is diagonal.
#[inline(always)]
fn system_noise_half<const N: usize, const L: usize>(
    variant: FilterVariant,
    tau_s: f64,
    config: &[KfConfig; L],
    ho: &[HigherOrderConfig; L],
) -> [[f64; L]; N] {
    let (ma, mg, gg) = offsets(variant);
    let m = variant.m_elements().len();
    let mut q_half = [[0.0; L]; N];
    for (l, (c, h)) in config.iter().zip(ho).enumerate() {
        for i in 0..3 {
            q_half[ATT + i][l] = 0.5 * (c.gyro_noise_psd * tau_s);
            q_half[VEL + i][l] = 0.5 * (c.accel_noise_psd * tau_s);
            q_half[BA + i][l] = 0.5 * (c.accel_bias_psd[i] * tau_s);
            q_half[BG + i][l] = 0.5 * (c.gyro_bias_psd[i] * tau_s);
        }
        for k in 0..m {
            q_half[ma + k][l] = 0.5 * (h.m_a_psd * tau_s);
            q_half[mg + k][l] = 0.5 * (h.m_g_psd * tau_s);
        }
        if let Some(gg) = gg {
            for k in 0..9 {
                q_half[gg + k][l] = 0.5 * (h.g_g_psd * tau_s);
            }
        }
    }

    q_half
}

/// Propagate each lane's P in place, Groves (3.46): P- = Phi M Phi' + Q/2
/// with M = P+ + Q/2 and Phi = I + D, so Phi M Phi' = M + D M + (D M)' +
/// D M D', D M being 9 x N (`dm`, the working space).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // row and lane index ranges read clearest as indices
fn propagate<const N: usize, const L: usize>(
    p: &mut [[[f64; L]; N]; N],
    dm: &mut [[[f64; L]; N]; 9],
    t: &Transition<'_, L>,
    q_half: &[[f64; L]; N],
) {
    for i in 0..N {
        rows_not_lanes();
        for l in 0..L {
            p[i][i][l] += q_half[i][l];
        }
    }
    for c in 0..N {
        rows_not_lanes();
        let col = t.apply(&p[c]);
        for (r, v) in col.iter().enumerate() {
            dm[r][c] = *v;
        }
    }
    // D M D', 9 x 9: column s is D times row s of D M.
    let mut dmd = [[[0.0; L]; 9]; 9];
    for s in 0..9 {
        dmd[s] = t.apply(&dm[s]);
    }
    for r in 0..9 {
        for c in 0..N {
            rows_not_lanes();
            for l in 0..L {
                p[c][r][l] += dm[r][c][l];
            }
        }
    }
    for r in 0..9 {
        for c in 0..N {
            rows_not_lanes();
            for l in 0..L {
                p[r][c][l] += dm[r][c][l];
            }
        }
    }
    // The 9 x 9 block: its lower triangle, mirrored onto the upper (P- is
    // symmetric; outside the block it is so exactly by construction).
    for s in 0..9 {
        for r in s..9 {
            rows_not_lanes();
            for l in 0..L {
                p[s][r][l] += dmd[s][r][l];
            }
        }
        for r in (s + 1)..9 {
            p[r][s] = p[s][r];
        }
    }
    for i in 0..N {
        rows_not_lanes();
        for l in 0..L {
            p[i][i][l] += q_half[i][l];
        }
    }
}

/// One filter epoch of `L` runs of the richer filter in `kf` over the same
/// `tau_s`: [`super::kf_ext::lc_kf_epoch_ext`] lane by lane (transition
/// (14.50) with the interval's `blocks`, system noise (14.82) and the
/// extra states' random walks, propagation (3.46), measurement (14.115),
/// gain and update (3.21), (3.24), (3.25), closed-loop correction
/// (14.7)-(14.9) and of the estimates). A lane whose innovation covariance
/// is not finite or not positive definite gets its error and keeps its
/// navigation state and estimates; so does one whose updated P is not
/// finite or (where `input` asks, else its diagonal) not positive definite,
/// after its correction, as [`super::kf::lc_kf_epoch_lanes`].
#[inline(always)]
#[allow(clippy::needless_range_loop)] // index ranges over rows and lanes read clearest as indices
pub fn lc_kf_epoch_ext_lanes<const N: usize, const L: usize>(
    tau_s: f64,
    nav: &mut NavLanes<L>,
    kf: &mut KfExtLanes<N, L>,
    input: &KfInput<L>,
    blocks: &HigherOrderBlocksLanes<L>,
    config: &[KfConfig; L],
    ho: &[HigherOrderConfig; L],
) -> [Result<(), KfError>; L] {
    let variant = kf.variant;
    let c_b_e = nav.c;
    // 1. Transition, first order. Groves (14.50), with the higher-order
    // columns of the interval's blocks.
    let t = Transition {
        base: super::kf::Transition::new(tau_s, nav, input),
        blocks,
        variant,
    };

    // 2. System noise, Groves (14.82), and the extra states' random walks.
    let (ma, mg, gg) = offsets(variant);
    let q_half = system_noise_half::<N, L>(variant, tau_s, config, ho);

    // 3-4. Propagate, Groves (3.46).
    let Scratch { dm, w, gain, .. } = &mut kf.scratch;
    let p = &mut *kf.p;
    propagate(p, dm, &t, &q_half);

    // 5-10. Measurement, gain, innovation and update (kf_update).
    let noise = MeasurementNoise {
        pos_var: config.map(|c| c.pos_meas_sd * c.pos_meas_sd),
        vel_var: config.map(|c| c.vel_meas_sd * c.vel_meas_sd),
    };
    let update = kf_update::measurement_update(p, UpdateScratch { w, gain }, nav, input, &noise);

    // Closed-loop correction, Groves (14.7)-(14.9), and of the estimates.
    let ok = update.ok();
    let est = &mut kf.est;
    kf_update::correct(nav, &c_b_e, (&mut est.b_a, &mut est.b_g), &update.x, &ok);
    let x = &update.x;
    for l in (0..L).filter(|&l| ok[l]) {
        for (k, &(i, j)) in variant.m_elements().iter().enumerate() {
            est.m_a[3 * i + j][l] += x[ma + k][l];
            est.m_g[3 * i + j][l] += x[mg + k][l];
        }
        if let Some(gg) = gg {
            for k in 0..9 {
                est.g_g[k][l] += x[gg + k][l];
            }
        }
    }
    let p_finite = kf.finite_lanes();
    let p = &*kf.p;
    let p_pd = if input.check_positive_definite {
        kf_update::positive_definite_lanes(p, &mut kf.scratch.chol, Carried::Uncertain)
    } else {
        kf_update::diagonal_admissible(p, Carried::Uncertain)
    };
    kf_update::outcomes(&update.finite, &update.spd, &p_finite, &p_pd)
}

simd_copies! {
    /// [`lc_kf_epoch_ext_lanes`] through the copy for `simd`.
    pub fn lc_kf_epoch_ext_lanes_dispatch<const N: usize, const L: usize>(
        tau_s: f64,
        nav: &mut NavLanes<L>,
        kf: &mut KfExtLanes<N, L>,
        input: &KfInput<L>,
        blocks: &HigherOrderBlocksLanes<L>,
        config: &[KfConfig; L],
        ho: &[HigherOrderConfig; L],
    ) -> [Result<(), KfError>; L] => lc_kf_epoch_ext_lanes
}
