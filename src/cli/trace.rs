//! `imucheck trace`: one deterministic run written as CSV files with the
//! headers, units and row timing of Groves' reference outputs
//! (docs/interface.md; a copy in tests/oracle).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Vector3;
use rand_xoshiro::Xoshiro256PlusPlus;
use rand_xoshiro::rand_core::SeedableRng;

use crate::cli::output::Status;
use crate::cli::scenario::{Mode, Scenario};
use crate::error::{Error, Result};
use crate::fmt::fmt_g;
use crate::mc::run::{InitErrors, KfEpoch, LcConfig, Observer, RunOutcome, run_ins, run_lc};
use crate::motion::source::load_profile;
use crate::motion::truth::{Truth, TruthEpoch};
use crate::sim::frames::{ctm_to_euler, ecef_to_ned, errors_ned};
use crate::sim::nav::NavState;

const ERRORS_HEADER: &str = "time_s,dr_N_m,dr_E_m,dr_D_m,dv_N_mps,dv_E_mps,dv_D_mps,datt_N_rad,datt_E_rad,datt_D_rad";
const PROFILE_HEADER: &str = "time_s,lat_rad,lon_rad,h_m,vN_mps,vE_mps,vD_mps,roll_rad,pitch_rad,yaw_rad";
const BIAS_HEADER: &str = "time_s,ba_x_mps2,ba_y_mps2,ba_z_mps2,bg_x_radps,bg_y_radps,bg_z_radps";
const SD_HEADER: &str = "time_s,sd_att_x_rad,sd_att_y_rad,sd_att_z_rad,sd_v_x_mps,sd_v_y_mps,sd_v_z_mps,sd_r_x_m,sd_r_y_m,sd_r_z_m,sd_ba_x_mps2,sd_ba_y_mps2,sd_ba_z_mps2,sd_bg_x_radps,sd_bg_y_radps,sd_bg_z_radps";
const CLOCK_HEADER: &str = "time_s,clock_offset_m,clock_drift_mps";

/// Collects the trace files' rows in memory.
#[derive(Default)]
pub struct TraceRecorder {
    pub errors: String,
    pub profile: String,
    pub bias: String,
    pub kf_sd: String,
    pub clock: String,
    /// The latest position error (m, NED).
    pub last_delta_r_eb_n: Vector3<f64>,
}

fn row(out: &mut String, t: f64, vals: impl IntoIterator<Item = f64>) {
    let _ = write!(out, "{}", fmt_g(t));
    for v in vals {
        let _ = write!(out, ",{}", fmt_g(v));
    }
    out.push('\n');
}

impl TraceRecorder {
    fn nav_rows(&mut self, nav: &NavState, truth: &TruthEpoch, init: Option<&InitErrors>) {
        let est = ecef_to_ned(&nav.r_eb_e, &nav.v_eb_e, &nav.c_b_e);
        let (dr, dv, datt) = match init {
            Some(i) => (i.delta_r_eb_n, i.delta_v_eb_n, i.delta_eul_nb_n),
            None => errors_ned(&est, &truth.ned),
        };
        self.last_delta_r_eb_n = dr;
        row(
            &mut self.errors,
            truth.t,
            dr.iter().chain(dv.iter()).chain(datt.iter()).copied(),
        );
        let eul = ctm_to_euler(&est.c_b_n.transpose());
        let p = [est.lat, est.lon, est.h];
        row(
            &mut self.profile,
            truth.t,
            p.into_iter()
                .chain(est.v_eb_n.iter().copied())
                .chain(eul.iter().copied()),
        );
    }
}

impl Observer for TraceRecorder {
    fn initial(&mut self, nav: &NavState, truth: &TruthEpoch, init: Option<&InitErrors>) {
        self.nav_rows(nav, truth, init);
    }
    fn imu_epoch(&mut self, _k: usize, nav: &NavState, truth: &TruthEpoch) {
        self.nav_rows(nav, truth, None);
    }
    fn kf_epoch(&mut self, e: &KfEpoch<'_>) {
        let t = e.truth.t;
        row(&mut self.bias, t, e.bias.b_a.iter().chain(e.bias.b_g.iter()).copied());
        row(&mut self.kf_sd, t, (0..15).map(|i| e.p_diag[i].sqrt()));
        row(&mut self.clock, t, e.fix.clock);
    }
}

/// What a trace produced.
#[derive(Clone, Debug, PartialEq)]
pub struct TraceSummary {
    pub outcome: RunOutcome,
    pub epochs: usize,
    pub final_delta_r_eb_n: Vector3<f64>,
}

/// Run `scenario` on `truth` and write its files into `dir`.
pub fn write_trace(scenario: &Scenario, truth: &Truth, dir: &Path) -> Result<TraceSummary> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(scenario.seed);
    let mut rec = TraceRecorder::default();
    let outcome = match scenario.mode {
        Mode::Ins => run_ins(truth, &scenario.imu, &scenario.init, &mut rng, &mut rec),
        Mode::Lc => {
            let cfg = LcConfig {
                imu: scenario.imu,
                init: scenario.init,
                gnss: scenario.gnss,
                kf: scenario.kf,
            };
            run_lc(truth, &cfg, &mut rng, &mut rec)
        }
    };
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, &e))?;
    let write = |name: &str, header: &str, body: &str| -> Result<()> {
        let p = dir.join(name);
        crate::files::replace_file(&p, &format!("{header}\n{body}"))
    };
    write("errors.csv", ERRORS_HEADER, &rec.errors)?;
    write("profile.csv", PROFILE_HEADER, &rec.profile)?;
    if scenario.mode == Mode::Lc {
        write("imu_bias_est.csv", BIAS_HEADER, &rec.bias)?;
        write("kf_sd.csv", SD_HEADER, &rec.kf_sd)?;
        write("clock.csv", CLOCK_HEADER, &rec.clock)?;
    }
    Ok(TraceSummary {
        outcome,
        epochs: rec.errors.lines().count(),
        final_delta_r_eb_n: rec.last_delta_r_eb_n,
    })
}
/// `imucheck trace`: one deterministic run written as oracle-format CSV
/// files; exit 0, or 1 where the run diverged.
pub fn cmd_trace(scenario_path: &Path, out: &Path) -> Result<Status> {
    let scenario = Scenario::read(scenario_path)?;
    let profile = load_profile(&scenario.profile).map_err(|mut e| {
        if e.file == Path::new("<profile>") {
            e.file = scenario_path.to_path_buf();
            e.field = Some("profile".into());
        }
        e
    })?;
    let truth = Truth::from_profile(&profile);
    let summary = crate::cli::trace::write_trace(&scenario, &truth, out)?;
    let d = summary.final_delta_r_eb_n;
    match summary.outcome {
        RunOutcome::Completed => {
            crate::outln!(
                "trace: {} epochs written to {}; final position error N {:.6} E {:.6} D {:.6} m",
                summary.epochs,
                out.display(),
                d.x,
                d.y,
                d.z
            );
            Ok(0)
        }
        RunOutcome::Diverged { t, reason } => {
            crate::outln!(
                "trace: run diverged at t = {t} s ({reason}); {} epochs written to {}",
                summary.epochs,
                out.display()
            );
            Ok(1)
        }
    }
}
