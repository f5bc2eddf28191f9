//! The higher-order IMU errors as filter states (method.md §1 "Richer filters"):
//! the filter variants and the system-matrix blocks their extra states add
//! to Groves' error-state formulation (docs/method.md §1 "Richer
//! filters").
//!
//! The IMU model (Groves (4.16), (4.17)): f~ = b_a + (I + M_a) f + w_a and
//! omega~ = b_g + (I + M_g) omega + G_g f + w_g. With the residual errors
//! dM_a, dM_g, dG_g as states, the corrected specific force and angular
//! rate err by dM_a f and dM_g omega + dG_g f, and Groves' (14.48)-(14.49)
//! gain the terms
//!
//! d(dv_eb_e)/dt += C_b_e dM_a f_ib_b,   d(psi_eb_e)/dt += C_b_e (dM_g omega_ib_b + dG_g f_ib_b):
//!
//! the column of element (i, j) of M is C_b_e's column i times the j-th
//! component of f (or omega). A filter interval spans many IMU steps over
//! which f and C_b_e change (on Profile_2 f jitters by ~0.66 m/s^2 a
//! sample), so the blocks of the first-order transition matrix are the
//! sums over those steps of C_b_e e_i x_j tau_i ([`HigherOrderBlocks`]),
//! not one sample times tau_s. Checked against a finite-difference
//! linearisation of the navigation equations (tests/it/kf_terms.rs).

use nalgebra::{Matrix3, SMatrix, Vector3};

/// Which errors the filter estimates as states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FilterVariant {
    /// The 15 states of Groves' loosely-coupled filter (the study's).
    Basic,
    /// 21: + the accelerometer and gyro scale factors (M's diagonals).
    Sf,
    /// 33: + the full scale-factor-and-cross-coupling matrices M_a, M_g.
    Sfc,
    /// 42: + the gyro g-dependence G_g.
    Full,
}

impl FilterVariant {
    /// Every variant, smallest first.
    pub const ALL: [FilterVariant; 4] = [
        FilterVariant::Basic,
        FilterVariant::Sf,
        FilterVariant::Sfc,
        FilterVariant::Full,
    ];

    /// The variant's name as options and reports spell it.
    pub fn name(self) -> &'static str {
        match self {
            FilterVariant::Basic => "basic",
            FilterVariant::Sf => "sf",
            FilterVariant::Sfc => "sfc",
            FilterVariant::Full => "full",
        }
    }

    /// The variant named `name`, if there is one.
    pub fn parse(name: &str) -> Option<FilterVariant> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }

    /// The number of states: 15, plus 3 + 3 scale factors, or 9 + 9
    /// matrix elements, plus 9 g-dependence elements (docs/method.md §1).
    pub fn n_states(self) -> usize {
        match self {
            FilterVariant::Basic => 15,
            FilterVariant::Sf => 21,
            FilterVariant::Sfc => 33,
            FilterVariant::Full => 42,
        }
    }

    /// The elements (i, j) of M_a (and of M_g) the variant estimates, in
    /// state order: none, the diagonal, or all nine row by row.
    pub fn m_elements(self) -> &'static [(usize, usize)] {
        const DIAGONAL: [(usize, usize); 3] = [(0, 0), (1, 1), (2, 2)];
        const ALL: [(usize, usize); 9] = [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (2, 2)];
        match self {
            FilterVariant::Basic => &[],
            FilterVariant::Sf => &DIAGONAL,
            FilterVariant::Sfc | FilterVariant::Full => &ALL,
        }
    }

    /// The extra states' names, in state order: `sa_x`.. and `sg_x`.. for
    /// the scale factors; `ma_xy`, `mg_xy`, `gg_xy` for elements (x, y) of
    /// M_a, M_g, G_g.
    pub fn extra_state_names(self) -> Vec<String> {
        const AXES: [char; 3] = ['x', 'y', 'z'];
        let m = self.m_elements();
        let name = |prefix: &str, (i, j): (usize, usize)| {
            if m.len() == 3 {
                format!("s{prefix}_{}", AXES[i])
            } else {
                format!("m{prefix}_{}{}", AXES[i], AXES[j])
            }
        };
        let mut out: Vec<String> = m.iter().map(|&e| name("a", e)).collect();
        out.extend(m.iter().map(|&e| name("g", e)));
        if self.estimates_g_dependence() {
            out.extend((0..9).map(|k| format!("gg_{}{}", AXES[k / 3], AXES[k % 3])));
        }
        out
    }

    /// Whether the variant estimates the gyro g-dependence G_g.
    pub fn estimates_g_dependence(self) -> bool {
        self == FilterVariant::Full
    }
}

/// The system-matrix blocks of the higher-order error states over one
/// filter interval, integrated over its IMU steps: column 3 i + j of each
/// is sum over steps of C_b_e e_i x_j tau_i, with x the specific force
/// (velocity row, M_a; attitude row, G_g) or the angular rate (attitude
/// row, M_g). These are the blocks of Phi - I (first order, as Groves
/// (14.50) takes the others).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HigherOrderBlocks {
    /// d(dv_eb_e) / d(dM_a) (s).
    pub vel_m_a: SMatrix<f64, 3, 9>,
    /// d(psi_eb_e) / d(dM_g) (s).
    pub att_m_g: SMatrix<f64, 3, 9>,
    /// d(psi_eb_e) / d(dG_g) (m/s).
    pub att_g_g: SMatrix<f64, 3, 9>,
}

impl Default for HigherOrderBlocks {
    fn default() -> Self {
        HigherOrderBlocks {
            vel_m_a: SMatrix::zeros(),
            att_m_g: SMatrix::zeros(),
            att_g_g: SMatrix::zeros(),
        }
    }
}

impl HigherOrderBlocks {
    /// Add one IMU step of `tau_i` with attitude `c_b_e`, specific force
    /// `f_ib_b` and angular rate `omega_ib_b` (the step's means).
    pub fn add(&mut self, tau_i: f64, c_b_e: &Matrix3<f64>, f_ib_b: &Vector3<f64>, omega_ib_b: &Vector3<f64>) {
        self.add_for(FilterVariant::Full, tau_i, c_b_e, f_ib_b, omega_ib_b);
    }

    /// [`HigherOrderBlocks::add`] for the columns `variant`'s states use
    /// only (its [`FilterVariant::m_elements`], and G_g's for `full`): the
    /// others stay zero. Per IMU step this is the richer filters' largest
    /// cost after the navigation equations: `sf` needs 6 of the 27 columns.
    pub fn add_for(
        &mut self,
        variant: FilterVariant,
        tau_i: f64,
        c_b_e: &Matrix3<f64>,
        f_ib_b: &Vector3<f64>,
        omega_ib_b: &Vector3<f64>,
    ) {
        let cols: [Vector3<f64>; 3] = std::array::from_fn(|i| c_b_e.column(i) * tau_i);
        for &(i, j) in variant.m_elements() {
            let k = 3 * i + j;
            for (r, c) in cols[i].iter().enumerate() {
                self.vel_m_a[(r, k)] += c * f_ib_b[j];
                self.att_m_g[(r, k)] += c * omega_ib_b[j];
            }
        }
        if variant.estimates_g_dependence() {
            for (i, col) in cols.iter().enumerate() {
                for (j, f_j) in f_ib_b.iter().enumerate() {
                    for (r, c) in col.iter().enumerate() {
                        self.att_g_g[(r, 3 * i + j)] += c * f_j;
                    }
                }
            }
        }
    }
}
