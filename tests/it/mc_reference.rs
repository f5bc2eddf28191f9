//! The Monte Carlo engine against `oracle/mc-reference.md`: scores of an
//! independent implementation on Profile_2. Its random numbers differ from
//! ours, so it states the spread to expect (about 10 % on a score, more
//! above 5; measured here 4-14 %); the verdicts must agree, and each score
//! lie within a bound set by the scores' own standard errors (below).

use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::sim::earth::{DEG_TO_RAD, G_0};

use crate::oracle::profile;

pub fn sds(accel_bias_mg: f64, gyro_bias_dph: f64, accel: Level, gyro: Level) -> ErrorSds {
    ErrorSds::from_levels(
        accel_bias_mg * 1e-3 * G_0,
        gyro_bias_dph * DEG_TO_RAD / 3600.0,
        100e-6 * G_0,
        0.01 * DEG_TO_RAD / 60.0,
        accel,
        gyro,
    )
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn profile_2_points_match_the_independent_implementation() {
    use Level::*;
    let profile_2 = profile("Profile_2.csv");
    let prep = PreparedProfile::new("Profile_2", &profile_2).unwrap();
    assert_eq!(prep.filter_epochs(), 350);
    let table: [(f64, f64, Level, Level, bool, f64, &str); 10] = [
        (1.0, 10.0, Tactical, Tactical, true, 0.98, "bg_x"),
        (1.0, 300.0, Tactical, Tactical, true, 0.92, "bg_z"),
        (1.0, 1000.0, Tactical, Tactical, true, 0.92, "bg_z"),
        (1.0, 10000.0, Tactical, Tactical, false, 45.0, "att_y"),
        (10.0, 30.0, Tactical, Tactical, true, 0.97, "ba_y"),
        (10.0, 300.0, Tactical, Tactical, true, 0.97, "ba_y"),
        (10.0, 30.0, Tactical, VeryHigh, false, 19.8, "ba_x"),
        (10.0, 300.0, Tactical, VeryHigh, false, 19.8, "ba_x"),
        (1.0, 300.0, VeryHigh, Tactical, false, 10.2, "att_y"),
        (100.0, 300.0, VeryHigh, Tactical, false, 10.3, "att_y"),
    ];
    for (ab, gb, ah, gh, pass, score, worst) in table {
        let spec = PointSpec {
            sds: sds(ab, gb, ah, gh),
            tuning: BiasPsdTuning::demo(),
            runs: 100,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        };
        let r = run_point(&prep, &spec);
        let what = format!("{ab} mg, {gb} deg/h, {}/{}", ah.name(), gh.name());
        println!(
            "mc-reference {what}: score {:.3} on {} vs {score} on {worst} ({:+.1} %)",
            r.score,
            r.worst.name,
            100.0 * (r.score / score - 1.0)
        );
        assert_eq!(
            r.pass, pass,
            "{what}: verdict (score {:.3} on {})",
            r.score, r.worst.name
        );
        assert_eq!(r.diverged_runs, 0, "{what}");
        // The spread expected between two implementations whose random
        // numbers differ: each score's own standard error (the grouped
        // jackknife's, relative, in ln), the reference's taken as ours
        // (the same runs and criterion), so the difference of the two ln
        // scores has SD sqrt(2) se. Beyond Z of those fails: two-sided
        // 0.1 % a point under a normal difference, at most 1 % for the
        // ten points.
        const Z: f64 = 3.29;
        let se = r.score_se.expect("a score of completed runs has a standard error") / r.score;
        let tol = Z * std::f64::consts::SQRT_2 * se;
        println!(
            "  ln deviation {:.3}, tolerance {tol:.3} (se {se:.3})",
            (r.score / score).ln()
        );
        assert!(
            (r.score / score).ln().abs() <= tol,
            "{what}: score {:.3} vs reference {score}: {:.1} standard errors",
            r.score,
            (r.score / score).ln().abs() / (std::f64::consts::SQRT_2 * se)
        );
        // Where the reference fails, the state it names fails here too.
        let theirs = r.states.iter().find(|s| s.name == worst).unwrap();
        if !pass {
            assert!(
                theirs.score > 2.0 && (theirs.score / score).ln().abs() <= tol,
                "{what}: {worst} scores {:.3}",
                theirs.score
            );
        }
    }
}
