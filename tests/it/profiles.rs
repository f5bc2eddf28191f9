//! The built-in truth scenarios: statistics against method.md's figures,
//! smoothness, and the k_f / k_w computation against Profile_2's
//! published values.

use imucheck::motion::stats::MotionStats;
use imucheck::motion::truth::Truth;

use crate::oracle::profile;

fn stats(p: &imucheck::motion::profile::Profile) -> MotionStats {
    MotionStats::of(&Truth::from_profile(p))
}

#[track_caller]
fn within(x: f64, target: f64, frac: f64, what: &str) {
    assert!(
        (x - target).abs() <= frac * target,
        "{what} = {x}, target {target} +- {}%",
        frac * 100.0
    );
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn profile_2_statistics_match_method_md() {
    // method.md §1: Profile_2 gives k_f = 0.1054 and k_w = 0.00822 with
    // centred moving averages (trailing windows would give ~60% more).
    let profile_2 = profile("Profile_2.csv");
    let s = stats(&profile_2);
    within(s.k_f, 0.1054, 0.005, "Profile_2 k_f");
    within(s.k_w, 0.00822, 0.005, "Profile_2 k_w");
}

#[test]
fn car_matches_the_published_statistics() {
    let car = imucheck::motion::builtin::car().render();
    let s = stats(&car);
    // The motion is deterministic: each tolerance is the measured
    // departure from the published figure (0.1038, -1.9 %; 0.008220,
    // -0.1 %) rounded up, so a change that takes the car further from the
    // study's fails.
    within(s.k_f, 0.1058, 0.025, "car k_f");
    within(s.k_w, 0.008228, 0.005, "car k_w");
    assert_eq!(car.rows.len(), 17_501);
    assert!((s.speed_max - 30.0).abs() < 1e-6 && s.speed_min.abs() < 1e-9);
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn car_follows_profile_2() {
    // Same speed and heading history as Profile_2, to its 1 mm/s rounding
    // and the smoothed turn/speed transitions (< 0.3 m/s, 1.5 deg there).
    let car = imucheck::motion::builtin::car().render();
    let p2 = profile("Profile_2.csv");
    let mut worst_v = 0.0f64;
    for (a, b) in car.rows.iter().zip(&p2.rows) {
        worst_v = worst_v.max((a.v_eb_n - b.v_eb_n).norm());
    }
    assert!(worst_v < 0.3, "velocity departs from Profile_2 by {worst_v} m/s");
    let end = (car.rows.last().unwrap(), p2.rows.last().unwrap());
    let dist = imucheck::sim::frames::llh_to_ecef(end.0.lat, end.0.lon, end.0.h)
        - imucheck::sim::frames::llh_to_ecef(end.1.lat, end.1.lon, end.1.h);
    assert!(dist.norm() < 5.0, "car ends {} m from Profile_2's end", dist.norm());
}

#[test]
fn quadcopter_matches_the_published_statistics() {
    let q = imucheck::motion::builtin::quadcopter().render();
    let s = stats(&q);
    // As for the car: the measured departures (0.2319, +0.7 %; 0.04298,
    // +2.2 %) rounded up.
    within(s.k_f, 0.2302, 0.01, "quadcopter k_f");
    within(s.k_w, 0.042038, 0.03, "quadcopter k_w");
    assert_eq!(q.rows.len(), 12_001);
    let horiz = q.rows.iter().map(|r| r.v_eb_n.xy().norm()).fold(0.0, f64::max);
    assert!((horiz - 10.0).abs() < 1e-6, "top horizontal speed {horiz}");
    // Pitch tied to speed (nose down in forward flight), banked turns.
    let max_roll = q.rows.iter().map(|r| r.eul_nb.x.abs()).fold(0.0, f64::max).to_degrees();
    let min_pitch = q.rows.iter().map(|r| r.eul_nb.y).fold(0.0, f64::min).to_degrees();
    assert!(max_roll > 15.0, "max bank {max_roll} deg");
    assert!(min_pitch < -15.0, "most nose-down pitch {min_pitch} deg");
    let climb = q.rows.iter().map(|r| -r.v_eb_n.z).fold(0.0, f64::max);
    let sink = q.rows.iter().map(|r| r.v_eb_n.z).fold(0.0, f64::max);
    assert!(climb > 1.0 && sink > 1.0, "climbs {climb} and descents {sink} m/s");
}

/// Largest second difference over largest first difference, per axis.
/// A sampled signal with a continuous derivative has second differences
/// well below its first ones (about pi/n for an n-sample ramp); a jump or
/// rounding jitter makes them as large or larger (up to 2).
fn roughness(series: &[nalgebra::Vector3<f64>]) -> f64 {
    (0..3)
        .map(|axis| {
            let d1 = series
                .windows(2)
                .map(|w| (w[1][axis] - w[0][axis]).abs())
                .fold(0.0, f64::max);
            let d2 = series
                .windows(3)
                .map(|w| (w[2][axis] - 2.0 * w[1][axis] + w[0][axis]).abs())
                .fold(0.0, f64::max);
            if d1 > 0.0 { d2 / d1 } else { 0.0 }
        })
        .fold(0.0, f64::max)
}

#[test]
fn built_in_profiles_have_continuous_specific_force_and_angular_rate() {
    for m in [
        imucheck::motion::builtin::car(),
        imucheck::motion::builtin::quadcopter(),
    ] {
        let t = Truth::from_profile(&m.render());
        let (rf, rw) = (roughness(&t.f_ib_b[1..]), roughness(&t.omega_ib_b[1..]));
        assert!(rf < 0.6 && rw < 0.6, "{}: roughness f {rf}, omega {rw}", m.name);
    }
}

#[test]
#[cfg_attr(
    not(groves_profiles),
    ignore = "needs Groves' Profile_N.csv: see tests/oracle/README.md"
)]
fn profile_2_fails_the_continuity_check() {
    // Groves' own Profile_2 (velocities rounded to 1 mm/s) fails the test
    // the built-in profiles pass: the check can tell.
    let profile_2 = profile("Profile_2.csv");
    let p2 = Truth::from_profile(&profile_2);
    let r = roughness(&p2.f_ib_b[1..]);
    assert!(r > 1.0, "Profile_2 roughness {r}");
}

#[test]
fn exported_profile_reads_back_identically() {
    let q = imucheck::motion::builtin::quadcopter().render();
    let back = imucheck::motion::profile::Profile::parse_csv(&q.to_csv(), std::path::Path::new("q.csv")).unwrap();
    assert_eq!(back.rows.len(), q.rows.len());
    for (a, b) in q.rows.iter().zip(&back.rows) {
        assert!(
            (a.lat - b.lat).abs() < 1e-15 && (a.eul_nb - b.eul_nb).amax() < 1e-15 && a.v_eb_n == b.v_eb_n && a.t == b.t
        );
    }
}
