//! What every filter's lockstep epoch does once P is propagated, written
//! once for N states (15 for the basic filter, 21, 33 or 42 for the richer
//! ones): the measurement (Groves (14.115)), the gain (3.21) through the
//! innovation covariance's Cholesky factor, the innovation (14.102), the
//! update (3.24), (3.25), the closed-loop correction of the navigation
//! state and the bias estimates (14.7)-(14.9), and the checks that P+ is
//! still a covariance. Both kernels (`kf::lc_kf_epoch_lanes`,
//! `ext_lanes::lc_kf_epoch_ext_lanes`) call these, so one run's numbers
//! are the same whichever computed them; `kf_ext::lc_kf_epoch_ext` is the
//! reference they are tested against.
//!
//! P is column-major per lane: `p[j][i][l]` is lane l's P(i, j). Every
//! function is `#[inline(always)]`: it is compiled into each SIMD copy of
//! its caller (`lanes::simd_copies!`).

use super::lanes::{Aligned, NavLanes, fma, rows_not_lanes};

/// State offsets (Groves' order): attitude error, velocity error, position
/// error (ECEF), accelerometer bias, gyro bias (body); a richer filter's
/// extra states follow (`kf_ext::offsets`).
pub const ATT: usize = 0;
pub const VEL: usize = 3;
pub const POS: usize = 6;
pub const BA: usize = 9;
pub const BG: usize = 12;

/// What one filter epoch takes besides the state, per lane: the GNSS fix,
/// the single current (bias-corrected) specific force and the latitude of
/// the previous IMU epoch's solution (as the reference).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct KfInput<const L: usize> {
    pub r_ea_e: [[f64; L]; 3],
    pub v_ea_e: [[f64; L]; 3],
    pub meas_f_ib_b: [[f64; L]; 3],
    /// Geocentric radius at the surface (Groves (2.137)) at the latitude
    /// of the previous IMU epoch's solution (the reference's est_L_b), m.
    pub est_r_es_old: [f64; L],
    /// Whether to check that the updated P is still positive definite (a
    /// Cholesky factorization per lane, a third of the 15-state epoch's
    /// cost: the driver asks every `kf::CHECK_PD_EVERY` epochs and at the
    /// last); otherwise only its diagonal is checked.
    pub check_positive_definite: bool,
}

/// Why an epoch could not be processed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum KfError {
    /// The innovation covariance H P H' + R is not positive definite.
    SingularInnovation,
    /// The propagated covariance, or the updated one, is not finite.
    NonFinite,
    /// The updated covariance is not positive definite.
    NotPositiveDefinite,
}

/// The measurement noise R's diagonal per lane, (14.115)'s order: the
/// position and the velocity variances (m^2, m^2/s^2).
pub struct MeasurementNoise<const L: usize> {
    pub pos_var: [f64; L],
    pub vel_var: [f64; L],
}

/// The working arrays of a measurement update: P-'s position and velocity
/// columns (P- H' = -w) and the gain, N x 6 by columns.
pub struct UpdateScratch<'a, const N: usize, const L: usize> {
    pub w: &'a mut [[[f64; L]; N]; 6],
    pub gain: &'a mut [[[f64; L]; N]; 6],
}

/// A measurement update's outcome per lane: the state correction x, and
/// whether the innovation covariance was finite and positive definite
/// (where not, x is not to be applied).
pub struct Update<const N: usize, const L: usize> {
    pub x: Aligned<[[f64; L]; N]>,
    pub finite: [bool; L],
    pub spd: [bool; L],
}

impl<const N: usize, const L: usize> Update<N, L> {
    /// The lanes whose correction may be applied.
    pub fn ok(&self) -> [bool; L] {
        std::array::from_fn(|l| self.finite[l] && self.spd[l])
    }
}

/// Steps 5-10 of the epoch on the propagated, symmetric P-: H = [0 0 -I3
/// 0 ...; 0 -I3 0 0 ...] (14.115), so P- H' = -W with W P-'s position and
/// velocity columns and H P- H' + R = W(sel, :) + R; the gain (3.21)
/// K = -W inv(S) through S's Cholesky factor; the innovation (14.102),
/// zero lever arm; x = K dz and P+ = (I - K H) P- = P- + K W' (3.24),
/// (3.25). DEVIATION from Groves (3.25): P+ is symmetric, so only its lower
/// triangle is computed and mirrored (half the work; the reference's
/// product differs from its own transpose by roundoff only).
#[inline(always)]
pub fn measurement_update<const N: usize, const L: usize>(
    p: &mut [[[f64; L]; N]; N],
    scratch: UpdateScratch<'_, N, L>,
    nav: &NavLanes<L>,
    input: &KfInput<L>,
    r: &MeasurementNoise<L>,
) -> Update<N, L> {
    let UpdateScratch { w, gain } = scratch;
    let sel = [POS, POS + 1, POS + 2, VEL, VEL + 1, VEL + 2];
    for (c, &j) in sel.iter().enumerate() {
        w[c] = p[j];
    }
    let mut s = Aligned([[0.0; L]; 36]);
    for c in 0..6 {
        for (row, &i) in sel.iter().enumerate() {
            s[row + 6 * c] = w[c][i];
        }
    }
    for i in 0..3 {
        for l in 0..L {
            s[i * 7][l] += r.pos_var[l];
            s[(3 + i) * 7][l] += r.vel_var[l];
        }
    }
    // 7. Gain: S is symmetric positive definite; a failure of its
    // Cholesky factor means the filter has lost positive definiteness.
    let mut finite = [true; L];
    for x in s.iter() {
        rows_not_lanes();
        for l in 0..L {
            finite[l] &= x[l].is_finite();
        }
    }
    let mut spd = finite;
    let s_inv = inverse_spd6_lanes(&s, &mut spd);
    // K(:, c) = -sum_r W(:, r) S^-1(r, c).
    for (c, kc) in gain.iter_mut().enumerate() {
        *kc = [[0.0; L]; N];
        for (row, wr) in w.iter().enumerate() {
            let coef = s_inv[row + 6 * c];
            for (k, wi) in kc.iter_mut().zip(wr) {
                rows_not_lanes();
                for l in 0..L {
                    k[l] = fma(-wi[l], coef[l], k[l]);
                }
            }
        }
    }
    // 8. Innovation.
    let dz: [[f64; L]; 6] = std::array::from_fn(|c| {
        std::array::from_fn(|l| {
            if c < 3 {
                input.r_ea_e[c][l] - nav.r[c][l]
            } else {
                input.v_ea_e[c - 3][l] - nav.v[c - 3][l]
            }
        })
    });
    // 9-10. Update.
    let mut x = Aligned([[0.0; L]; N]);
    for (kc, dzc) in gain.iter().zip(&dz) {
        for (xi, ki) in x.iter_mut().zip(kc) {
            rows_not_lanes();
            for l in 0..L {
                xi[l] = fma(ki[l], dzc[l], xi[l]);
            }
        }
    }
    for (j, col) in p.iter_mut().enumerate() {
        for (kc, wc) in gain.iter().zip(w.iter()) {
            let wj = wc[j];
            for (pi, ki) in col[j..].iter_mut().zip(&kc[j..]) {
                rows_not_lanes();
                for l in 0..L {
                    pi[l] = fma(ki[l], wj[l], pi[l]);
                }
            }
        }
    }
    mirror_lower(p);
    Update { x, finite, spd }
}

/// Copy the lower triangle of each lane's N x N `p` onto its upper.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
pub fn mirror_lower<const N: usize, const L: usize>(p: &mut [[[f64; L]; N]; N]) {
    for j in 0..N {
        for i in (j + 1)..N {
            rows_not_lanes();
            p[i][j] = p[j][i];
        }
    }
}

/// Closed-loop correction, Groves (14.7)-(14.9), of the lanes `ok` names:
/// the attitude by I - [dpsi x] (from `c_b_e`, the attitude before it),
/// velocity and position less their errors, the bias estimates plus
/// theirs. Lanes not named keep their navigation state and estimates.
#[inline(always)]
pub fn correct<const N: usize, const L: usize>(
    nav: &mut NavLanes<L>,
    c_b_e: &[[f64; L]; 9],
    (b_a, b_g): (&mut [[f64; L]; 3], &mut [[f64; L]; 3]),
    x: &[[f64; L]; N],
    ok: &[bool; L],
) {
    for l in 0..L {
        if !ok[l] {
            continue;
        }
        let (d0, d1, d2) = (x[ATT][l], x[ATT + 1][l], x[ATT + 2][l]);
        // I - [dpsi x]
        let m = [1.0, d2, -d1, -d2, 1.0, d0, d1, -d0, 1.0];
        for i in 0..3 {
            for j in 0..3 {
                nav.c[3 * i + j][l] =
                    m[3 * i] * c_b_e[j][l] + m[3 * i + 1] * c_b_e[3 + j][l] + m[3 * i + 2] * c_b_e[6 + j][l];
            }
            nav.v[i][l] -= x[VEL + i][l];
            nav.r[i][l] -= x[POS + i][l];
            b_a[i][l] += x[BA + i][l];
            b_g[i][l] += x[BG + i][l];
        }
    }
}

/// Whether each lane's P is finite everywhere (all lanes in one pass,
/// without branches: x * 0 is 0 for a finite x and NaN otherwise).
#[inline(always)]
pub fn finite_lanes<const N: usize, const L: usize>(p: &[[[f64; L]; N]; N]) -> [bool; L] {
    let mut acc = [0.0f64; L];
    for col in p.iter() {
        for v in col {
            rows_not_lanes();
            for l in 0..L {
                acc[l] += v[l] * 0.0;
            }
        }
    }
    acc.map(|a| a == 0.0)
}

/// Which states a positive-definiteness check counts: all of them (the
/// basic filter: each of its 15 states carries uncertainty by design, so
/// a zero variance there is a lost covariance, method.md §2), or only
/// those it carries (a richer filter: an extra state tuned out has a zero
/// row and column, counted with unit variance, as the reference
/// `kf_ext::lc_kf_epoch_ext` counts it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Carried {
    Every,
    Uncertain,
}

/// Whether each lane's symmetric N x N `p` is positive definite on the
/// states `carried` names: its Cholesky factorization succeeds with every
/// pivot > 0 (false for NaN too). All lanes at once; a failing lane
/// carries on with pivot 1, so it cannot disturb the others. `lo` is the
/// factor's working space.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
pub fn positive_definite_lanes<const N: usize, const L: usize>(
    p: &[[[f64; L]; N]; N],
    lo: &mut [[[f64; L]; N]; N],
    carried: Carried,
) -> [bool; L] {
    let mut ok = [true; L];
    for j in 0..N {
        let mut d = p[j][j];
        if carried == Carried::Uncertain {
            for l in 0..L {
                if d[l] == 0.0 && (0..N).all(|i| p[i][j][l] == 0.0) {
                    d[l] = 1.0;
                }
            }
        }
        for k in 0..j {
            rows_not_lanes();
            for l in 0..L {
                d[l] = fma(-lo[j][k][l], lo[j][k][l], d[l]);
            }
        }
        let mut inv = [0.0; L];
        for l in 0..L {
            let good = d[l] > 0.0;
            ok[l] &= good;
            let ljj = if good { d[l].sqrt() } else { 1.0 };
            lo[j][j][l] = ljj;
            inv[l] = 1.0 / ljj;
        }
        for i in (j + 1)..N {
            rows_not_lanes();
            let mut v = p[j][i];
            for k in 0..j {
                rows_not_lanes();
                for l in 0..L {
                    v[l] = fma(-lo[i][k][l], lo[j][k][l], v[l]);
                }
            }
            for l in 0..L {
                lo[i][j][l] = v[l] * inv[l];
            }
        }
    }
    ok
}

/// The necessary condition checked between the full checks: every
/// variance positive, or (where `carried` allows) zero only on a state
/// with no uncertainty.
#[inline(always)]
pub fn diagonal_admissible<const N: usize, const L: usize>(p: &[[[f64; L]; N]; N], carried: Carried) -> [bool; L] {
    let untuned = |i: usize, l: usize| carried == Carried::Uncertain && (0..N).all(|j| p[i][j][l] == 0.0);
    std::array::from_fn(|l| (0..N).all(|i| p[i][i][l] > 0.0 || (p[i][i][l] == 0.0 && untuned(i, l))))
}

/// Each lane's outcome: the first failure of its innovation covariance
/// (not finite, not positive definite) or of its updated P (not finite,
/// not positive definite).
#[inline(always)]
pub fn outcomes<const L: usize>(
    update_finite: &[bool; L],
    spd: &[bool; L],
    p_finite: &[bool; L],
    p_pd: &[bool; L],
) -> [Result<(), KfError>; L] {
    std::array::from_fn(|l| {
        if !update_finite[l] || !p_finite[l] {
            Err(KfError::NonFinite)
        } else if !spd[l] {
            Err(KfError::SingularInnovation)
        } else if !p_pd[l] {
            Err(KfError::NotPositiveDefinite)
        } else {
            Ok(())
        }
    })
}

/// The inverse of each lane's symmetric positive-definite 6 x 6 `s`
/// (column-major) through its Cholesky factor; `ok[l]` false where lane
/// l's is not positive definite.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // triangular index ranges read clearest as indices
pub(crate) fn inverse_spd6_lanes<const L: usize>(s: &[[f64; L]; 36], ok: &mut [bool; L]) -> [[f64; L]; 36] {
    let mut lo = [[[0.0f64; L]; 6]; 6];
    for j in 0..6 {
        let mut d = s[j + 6 * j];
        for k in 0..j {
            for l in 0..L {
                d[l] = fma(-lo[j][k][l], lo[j][k][l], d[l]);
            }
        }
        let mut ljj = [0.0; L];
        for l in 0..L {
            // A lane that is not positive definite carries on with 1 (its
            // result is discarded), so it cannot disturb the others.
            let good = d[l] > 0.0;
            ok[l] &= good;
            ljj[l] = if good { d[l].sqrt() } else { 1.0 };
        }
        lo[j][j] = ljj;
        for i in (j + 1)..6 {
            let mut v = s[i + 6 * j];
            for k in 0..j {
                for l in 0..L {
                    v[l] = fma(-lo[i][k][l], lo[j][k][l], v[l]);
                }
            }
            for l in 0..L {
                lo[i][j][l] = v[l] / ljj[l];
            }
        }
    }
    // inv(L) by forward substitution, then inv(S) = inv(L)' inv(L).
    let mut li = [[[0.0f64; L]; 6]; 6];
    for j in 0..6 {
        for l in 0..L {
            li[j][j][l] = 1.0 / lo[j][j][l];
        }
        for i in (j + 1)..6 {
            let mut v = [0.0; L];
            for k in j..i {
                for l in 0..L {
                    v[l] = fma(-lo[i][k][l], li[k][j][l], v[l]);
                }
            }
            for l in 0..L {
                li[i][j][l] = v[l] / lo[i][i][l];
            }
        }
    }
    let mut out = [[0.0; L]; 36];
    for i in 0..6 {
        for j in 0..=i {
            let mut v = [0.0; L];
            for k in i..6 {
                for l in 0..L {
                    v[l] = fma(li[k][i][l], li[k][j][l], v[l]);
                }
            }
            out[i + 6 * j] = v;
            out[j + 6 * i] = v;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use nalgebra::{SMatrix, SVector};

    use super::*;

    type Mat6 = SMatrix<f64, 6, 6>;
    type Mat15 = SMatrix<f64, 15, 15>;

    #[test]
    fn spd6_inverse_is_an_inverse_and_refuses_indefinite() {
        let a = Mat6::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let s = a * a.transpose() + Mat6::identity() * 0.5;
        let mut bad = s;
        bad[(3, 3)] = -1.0;
        // Lane 0 good, lane 1 indefinite: each lane on its own.
        let lanes: [[f64; 2]; 36] = std::array::from_fn(|k| [s.as_slice()[k], bad.as_slice()[k]]);
        let mut ok = [true; 2];
        let inv = inverse_spd6_lanes(&lanes, &mut ok);
        assert_eq!(ok, [true, false]);
        let inv0 = Mat6::from_fn(|i, j| inv[i + 6 * j][0]);
        assert!((s * inv0 - Mat6::identity()).amax() < 1e-12);
    }

    #[test]
    fn positive_definiteness_agrees_with_nalgebras_cholesky_lane_by_lane() {
        // A well-conditioned SPD matrix; one made indefinite by subtracting
        // v v' just past the point where it stops being PD (v' inv(M) v = 1);
        // the first with a NaN pair; the identity.
        let a = Mat15::from_fn(|i, j| (((i * 7 + j * 3) % 11) as f64 - 5.0) / 5.0);
        let good = a * a.transpose() + Mat15::identity() * 0.1;
        let v = SVector::<f64, 15>::from_fn(|i, _| 1.0 + i as f64 * 0.1);
        let lambda = (v.transpose() * good.try_inverse().unwrap() * v)[0];
        let indefinite = good - v * v.transpose() * (1.01 / lambda);
        let mut nan = good;
        nan[(4, 2)] = f64::NAN;
        nan[(2, 4)] = f64::NAN;
        let cases = [good, indefinite, nan, Mat15::identity()];
        let lanes: [[[f64; 4]; 15]; 15] = std::array::from_fn(|j| std::array::from_fn(|i| cases.map(|m| m[(i, j)])));
        let got = positive_definite_lanes(&lanes, &mut [[[0.0; 4]; 15]; 15], Carried::Every);
        let want = cases.map(|m| m.cholesky().is_some() && m.iter().all(|x| x.is_finite()));
        assert_eq!(want, [true, false, false, true], "the cases are what they claim");
        assert_eq!(got, want);
    }

    #[test]
    fn a_state_without_uncertainty_counts_only_where_the_filter_carries_it() {
        // The identity with state 3 zeroed (row and column): not positive
        // definite on every state (the basic filter: a lost covariance),
        // positive definite on the states it carries (a richer filter's
        // extra state tuned out).
        let mut m = Mat15::identity();
        m[(3, 3)] = 0.0;
        let lanes: [[[f64; 1]; 15]; 15] = std::array::from_fn(|j| std::array::from_fn(|i| [m[(i, j)]]));
        let mut lo = [[[0.0; 1]; 15]; 15];
        assert_eq!(positive_definite_lanes(&lanes, &mut lo, Carried::Every), [false]);
        assert_eq!(positive_definite_lanes(&lanes, &mut lo, Carried::Uncertain), [true]);
        assert_eq!(diagonal_admissible(&lanes, Carried::Every), [false]);
        assert_eq!(diagonal_admissible(&lanes, Carried::Uncertain), [true]);
    }
}
