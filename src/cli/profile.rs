//! `imucheck profile`: a motion rendered, exported in Groves' CSV form, or
//! its statistics (k_f, k_w).

use std::path::Path;

use super::output::Status;
use crate::error::{Error, Result};
use crate::motion::stats::MotionStats;
use crate::motion::truth::Truth;

pub fn cmd_profile(which: &str, script: bool, out: Option<&Path>, stats: bool) -> Result<Status> {
    if script {
        let text = crate::motion::builtin::builtin_script(which).ok_or_else(|| {
            Error::flag(
                "--script",
                format!(
                    "`{which}` is not a built-in motion; built in: {}",
                    crate::motion::source::builtin_names_text()
                ),
            )
        })?;
        crate::out!("{text}");
        return Ok(0);
    }
    let motion = crate::motion::source::load_motion(which)?;
    for w in &motion.warnings {
        eprintln!("imucheck: warning: {}: {w}", motion.name);
    }
    let profile = &motion.profile;
    if let Some(path) = out {
        crate::files::replace_file(path, &profile.to_csv())?;
        eprintln!("wrote {} ({} epochs)", path.display(), profile.rows.len());
    }
    if stats || out.is_none() {
        let s = MotionStats::of(&Truth::from_profile(profile));
        let rate = (profile.rows.len() - 1) as f64 / s.duration.max(f64::MIN_POSITIVE);
        crate::outln!("profile    {} ({})", motion.name, motion.kind.describe());
        crate::outln!(
            "duration   {:.2} s ({} epochs at {} Hz)",
            s.duration,
            profile.rows.len(),
            crate::fmt::fmt_g(rate.round())
        );
        crate::outln!("speed      {:.2} to {:.2} m/s", s.speed_min, s.speed_max);
        let (a, w) = (s.k_f_axes, s.k_w_axes);
        crate::outln!(
            "k_f        {:.4} m/s^2  (x {:.4}, y {:.4}, z {:.4})",
            s.k_f,
            a.x,
            a.y,
            a.z
        );
        crate::outln!(
            "k_w        {:.6} rad/s  (x {:.6}, y {:.6}, z {:.6})",
            s.k_w,
            w.x,
            w.y,
            w.z
        );
        crate::outln!(
            "peak acceleration {:.3} m/s^2 (1 s mean)",
            crate::motion::validate::peak_acceleration(profile)
        );
    }
    Ok(0)
}
