//! Where a loosely-coupled run gets its GNSS fixes.
//!
//! [`SimulatedGnss`] is Groves' chain, step by step: range biases drawn at
//! t = 0, pseudo-ranges and rates generated with the Sagnac correction, an
//! iterated least-squares solution seeded with the previous fix. It is what
//! `trace` uses, and what the oracle checks.
//!
//! [`LinearizedGnss`] is the same least-squares solution computed to first
//! order about the truth, with everything that does not depend on the run
//! (satellite geometry, the solution matrix G = inv(H'H) H', the position
//! sensitivity of the range rates) computed once per profile. With the
//! rotated (exact) line of sight and no range biases, the iterated solution
//! converges to truth + G noise to within |dr|^2 / range ~ 1e-7 m; the test
//! `linearized_fix_equals_iterated_least_squares` bounds the difference.
//! The Monte Carlo engine uses it: same random draws, same fixes, ~50x less
//! work per epoch.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::motion::truth::Truth;
use crate::sim::earth::omega_ie_e;
use crate::sim::frames::{c_e_n, skew};
use crate::sim::gnss::measurements::{UserTruth, generate_gnss_measurements, initialize_gnss_biases, sagnac_matrix};
use crate::sim::gnss::{
    GnssConfig, GnssFix, GnssMeasurement, MAX_SATS, gnss_ls_position_velocity, satellite_positions_and_velocities,
};

/// A fix, or why none could be made (the run then fails: method.md §2).
pub type FixResult = Result<GnssFix, String>;

/// A supplier of GNSS fixes to the filter driver.
pub trait GnssSource {
    /// The fix at t = 0 (truth epoch 0), drawing any per-run errors.
    fn initial_fix<R: Rng + ?Sized>(&mut self, truth: &Truth, rng: &mut R) -> FixResult;
    /// The fix at truth epoch `k`, given the previous one.
    fn fix<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, prev: &GnssFix, rng: &mut R) -> FixResult;
}

impl<G: GnssSource> GnssSource for &mut G {
    fn initial_fix<R: Rng + ?Sized>(&mut self, truth: &Truth, rng: &mut R) -> FixResult {
        (**self).initial_fix(truth, rng)
    }
    fn fix<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, prev: &GnssFix, rng: &mut R) -> FixResult {
        (**self).fix(truth, k, prev, rng)
    }
}

/// Groves' full chain (groves-model.md §7).
pub struct SimulatedGnss {
    config: GnssConfig,
    biases: [f64; MAX_SATS],
    meas: [GnssMeasurement; MAX_SATS],
}

impl SimulatedGnss {
    pub fn new(config: GnssConfig) -> Self {
        SimulatedGnss {
            config,
            biases: [0.0; MAX_SATS],
            meas: [GnssMeasurement::default(); MAX_SATS],
        }
    }
}

impl SimulatedGnss {
    /// Generate the measurements of truth epoch `k` (drawing the range
    /// biases first at k = 0); returns how many.
    fn measure<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, rng: &mut R) -> usize {
        let te = &truth.epochs[k];
        let sats = satellite_positions_and_velocities(te.t, &self.config);
        if k == 0 {
            self.biases = initialize_gnss_biases(&sats, &te.nav.r_eb_e, te.ned.lat, te.ned.lon, &self.config, rng);
        }
        let user = UserTruth {
            r_ea_e: te.nav.r_eb_e,
            v_ea_e: te.nav.v_eb_e,
            lat: te.ned.lat,
            lon: te.ned.lon,
        };
        generate_gnss_measurements(te.t, &sats, &user, &self.biases, &self.config, rng, &mut self.meas)
    }
}

impl GnssSource for SimulatedGnss {
    fn initial_fix<R: Rng + ?Sized>(&mut self, truth: &Truth, rng: &mut R) -> FixResult {
        let n = self.measure(truth, 0, rng);
        gnss_ls_position_velocity(&self.meas, n, &self.config.init_est_r_ea_e, &Vector3::zeros())
            .map_err(|e| format!("initial GNSS fix: {e}"))
    }

    fn fix<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, prev: &GnssFix, rng: &mut R) -> FixResult {
        let n = self.measure(truth, k, rng);
        gnss_ls_position_velocity(&self.meas, n, &prev.r_ea_e, &prev.v_ea_e).map_err(|e| format!("GNSS fix: {e}"))
    }
}

/// Geometry of one GNSS epoch, from the truth.
#[derive(Clone, Debug)]
struct EpochGeometry {
    /// Truth epoch index.
    k: usize,
    /// Column j: the change of (r, clock offset) per metre of satellite j's
    /// pseudo-range error; also of (v, drift) per m/s of its rate error.
    g: Vec<Vector4<f64>>,
    /// Row j: d(predicted range rate of j)/d(user position), 1/s.
    j_rate_r: Vec<Vector3<f64>>,
    /// True clock offset (m) and drift (m/s).
    clock: [f64; 2],
}

/// Precomputed least-squares geometry for every GNSS epoch of a profile
/// (the epochs the driver's `>=` test will pick).
#[derive(Clone, Debug)]
pub struct GnssGeometry {
    config: GnssConfig,
    epochs: Vec<EpochGeometry>,
}

/// Why the geometry cannot support a fix.
fn epoch_geometry(truth: &Truth, k: usize, config: &GnssConfig) -> Result<EpochGeometry, String> {
    let te = &truth.epochs[k];
    let sats = satellite_positions_and_velocities(te.t, config);
    let c = c_e_n(te.ned.lat, te.ned.lon);
    let omega_ie = skew(&omega_ie_e());
    let r = te.nav.r_eb_e;
    let v = te.nav.v_eb_e;
    let mut rows = Vec::new();
    let mut j_rate_r = Vec::new();
    for j in 0..sats.n {
        let delta = sats.r_es_e[j] - r;
        let approx_range = delta.norm();
        let u0 = delta / approx_range;
        // Groves (8.57) masking with the unrotated LOS, as the generator.
        if -(c.row(2) * u0)[0].asin() < config.mask_angle {
            continue;
        }
        let c_e_i = sagnac_matrix(approx_range);
        let d = c_e_i * sats.r_es_e[j] - r;
        let range = d.norm();
        let u = d / range;
        rows.push(u);
        // d/dr of u'(w_s - v - Omega r): -w'(I - u u')/range - u' Omega
        let w = c_e_i * (sats.v_es_e[j] + omega_ie * sats.r_es_e[j]) - (v + omega_ie * r);
        let proj = Matrix3::identity() - u * u.transpose();
        let jr = -(proj * w) / range - omega_ie.transpose() * u;
        j_rate_r.push(jr);
    }
    if rows.len() < 4 {
        return Err(format!(
            "only {} satellites above the mask at t = {} s (need 4)",
            rows.len(),
            te.t
        ));
    }
    // H row j = [-u_j', 1]; G = inv(H'H) H'. Groves (9.35), (9.144)
    let mut hth = Matrix4::zeros();
    for u in &rows {
        let h = Vector4::new(-u.x, -u.y, -u.z, 1.0);
        hth += h * h.transpose();
    }
    let inv = hth
        .try_inverse()
        .ok_or_else(|| format!("singular GNSS geometry at t = {} s", te.t))?;
    let g = rows.iter().map(|u| inv * Vector4::new(-u.x, -u.y, -u.z, 1.0)).collect();
    Ok(EpochGeometry {
        k,
        g,
        j_rate_r,
        clock: [
            config.rx_clock_offset + config.rx_clock_drift * te.t,
            config.rx_clock_drift,
        ],
    })
}

impl GnssGeometry {
    /// Geometry at t = 0 and every epoch the driver will pick. The
    /// configuration's range biases must be zero (the linear solution
    /// models tracking noise only).
    pub fn new(truth: &Truth, config: &GnssConfig) -> Result<GnssGeometry, String> {
        if config.sis_err_sd != 0.0 || config.zenith_iono_err_sd != 0.0 || config.zenith_trop_err_sd != 0.0 {
            return Err("the linearized GNSS solution models tracking noise only: range-bias SDs must be 0".into());
        }
        let mut epochs = vec![epoch_geometry(truth, 0, config)?];
        let mut time_last = truth.epochs[0].t;
        for k in 1..truth.len() {
            let t = truth.epochs[k].t;
            if t - time_last >= config.epoch_interval {
                time_last = t;
                epochs.push(epoch_geometry(truth, k, config)?);
            }
        }
        Ok(GnssGeometry {
            config: *config,
            epochs,
        })
    }

    /// Number of GNSS epochs, t = 0 included.
    pub fn len(&self) -> usize {
        self.epochs.len()
    }

    /// True if there are no epochs.
    pub fn is_empty(&self) -> bool {
        self.epochs.is_empty()
    }

    /// Truth epoch index of each GNSS epoch (t = 0 first).
    pub fn epoch_indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.epochs.iter().map(|e| e.k)
    }
}

/// Fixes from a [`GnssGeometry`] plus this run's tracking noise.
pub struct LinearizedGnss<'a> {
    geometry: &'a GnssGeometry,
    next: usize,
}

impl<'a> LinearizedGnss<'a> {
    pub fn new(geometry: &'a GnssGeometry) -> Self {
        LinearizedGnss { geometry, next: 0 }
    }

    fn solve<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, rng: &mut R) -> FixResult {
        let e = self
            .geometry
            .epochs
            .get(self.next)
            .ok_or("GNSS epoch beyond the precomputed geometry")?;
        if e.k != k {
            return Err(format!("GNSS epoch at truth index {k}, geometry expected {}", e.k));
        }
        self.next += 1;
        let cfg = &self.geometry.config;
        let mut dx_r = Vector4::zeros();
        let mut rate_noise = [0.0; MAX_SATS];
        // Draw code then rate per satellite, in satellite order, as Groves.
        for (j, g) in e.g.iter().enumerate() {
            let z_code: f64 = StandardNormal.sample(rng);
            let z_rate: f64 = StandardNormal.sample(rng);
            dx_r += g * (cfg.code_track_err_sd * z_code);
            rate_noise[j] = cfg.rate_track_err_sd * z_rate;
        }
        let dr = dx_r.xyz();
        let mut dx_v = Vector4::zeros();
        for (j, (g, jr)) in e.g.iter().zip(&e.j_rate_r).enumerate() {
            dx_v += g * (rate_noise[j] - jr.dot(&dr));
        }
        let te = &truth.epochs[k];
        Ok(GnssFix {
            r_ea_e: te.nav.r_eb_e + dr,
            v_ea_e: te.nav.v_eb_e + dx_v.xyz(),
            clock: [e.clock[0] + dx_r[3], e.clock[1] + dx_v[3]],
        })
    }
}

impl GnssSource for LinearizedGnss<'_> {
    fn initial_fix<R: Rng + ?Sized>(&mut self, truth: &Truth, rng: &mut R) -> FixResult {
        self.next = 0;
        self.solve(truth, 0, rng)
    }

    fn fix<R: Rng + ?Sized>(&mut self, truth: &Truth, k: usize, _prev: &GnssFix, rng: &mut R) -> FixResult {
        self.solve(truth, k, rng)
    }
}

#[cfg(test)]
mod tests {
    //! A non-finite GNSS fix makes every run diverged and the point fail:
    //! never a panic, never a pass (method.md §2, diverged runs).
    use super::*;
    use crate::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
    use crate::mc::point::{BiasPsdTuning, ErrorSds, Level};
    use crate::sim::earth::{DEG_TO_RAD, G_0};

    /// Every fix of GNSS epoch `epoch` (0 = the initial fix) carries
    /// `value` in its clock offset and in its position through the
    /// solution's first column.
    fn inject_fault(g: &mut GnssGeometry, epoch: usize, value: f64) {
        let e = &mut g.epochs[epoch];
        e.clock[0] = value;
        e.g[0] = Vector4::repeat(value);
    }

    #[test]
    fn non_finite_gnss_fixes_fail_the_point() {
        let tactical = ErrorSds::from_levels(
            1e-3 * G_0,
            10.0 * DEG_TO_RAD / 3600.0,
            100e-6 * G_0,
            0.01 * DEG_TO_RAD / 60.0,
            Level::Tactical,
            Level::Tactical,
        );
        for bad in [f64::NAN, f64::INFINITY] {
            for epoch in [0, 1, 200] {
                let mut prep = PreparedProfile::new("car", &crate::motion::builtin::car().render()).unwrap();
                inject_fault(&mut prep.geometry, epoch, bad);
                let r = run_point(
                    &prep,
                    &PointSpec {
                        sds: tactical,
                        tuning: BiasPsdTuning::default(),
                        runs: 16,
                        seed: 1,
                        filter: crate::sim::kf_terms::FilterVariant::Basic,
                    },
                );
                assert!(
                    !r.pass && r.diverged_runs == 16,
                    "GNSS epoch {epoch} {bad}: pass {} diverged {}",
                    r.pass,
                    r.diverged_runs
                );
            }
        }
    }
}
