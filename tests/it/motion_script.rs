//! Motion scripts: the built-ins render as their definitions in
//! code did before they were scripts, bit for bit; closed forms of the
//! renderer; k_f and k_w of motions with known answers; gnss-ins-sim
//! motion definitions; every refusal of a bad motion names its file, line
//! and what is wrong.

use std::path::Path;

use imucheck::motion::builtin::{MotionSpec, Segment, Vehicle};
use imucheck::motion::script::parse_script;
use imucheck::motion::stats::MotionStats;
use imucheck::motion::truth::Truth;
use imucheck::sim::earth::DEG_TO_RAD;

// The car and quadcopter exactly as `src/motion/builtin.rs` defined them in
// code before motion scripts (commit 1bab138), kept here as the reference the
// shipped scripts must render identically to.

fn car_as_coded() -> MotionSpec {
    let v = 0.2; // speed-change ramp (s)
    let fast = 0.08; // ramp of the 1 rad/s turns, as Profile_2
    let slow = 0.03; // ramp of the 0.1 rad/s turns, as Profile_2
    MotionSpec {
        name: "car".into(),
        lat: 50.425 * DEG_TO_RAD,
        lon: -3.595_833_3 * DEG_TO_RAD,
        h: 50.0,
        speed: 10.0,
        heading: 90.0 * DEG_TO_RAD,
        climb: 0.0,
        vehicle: Vehicle::Car,
        rate_hz: 100.0,
        segments: vec![
            Segment::hold(10.0),
            Segment::speed(10.0, 10.0, v),
            Segment::hold(10.0),
            Segment::speed(10.0, -10.0, v),
            Segment::turn(1.66, 90.0, fast),
            Segment::speed(10.0, 10.0, v),
            Segment::hold(10.01),
            Segment::turn(5.27, -30.0, slow),
            Segment::hold(10.01),
            Segment::speed(10.0, 10.0, v),
            Segment::hold(10.0),
            Segment::turn(5.27, 30.0, slow),
            Segment::hold(10.0),
            Segment::speed(15.0, -25.0, v),
            Segment::turn(1.66, -90.0, fast),
            Segment::speed(5.0, -5.0, v),
            Segment::hold(41.12),
        ],
    }
}

fn quadcopter_as_coded() -> MotionSpec {
    let r = 1.0; // ramp of speed changes (s): gentle pitch changes
    let c = 1.5; // ramp of climb-rate changes (s)
    let t = 0.8; // ramp of turn-rate changes (s)
    MotionSpec {
        name: "quadcopter".into(),
        lat: 50.425 * DEG_TO_RAD,
        lon: -3.595_833_3 * DEG_TO_RAD,
        h: 30.0,
        speed: 0.0,
        heading: 0.0,
        climb: 0.0,
        vehicle: Vehicle::Multirotor { drag: 0.3 },
        rate_hz: 100.0,
        segments: vec![
            Segment::hold(1.5),
            Segment::speed(2.0, 0.0, c).climbing(3.4),
            Segment::speed(2.0, 0.0, c).climbing(-3.4),
            Segment::speed(5.5, 10.0, r).climbing(2.3),
            Segment::speed(2.0, 0.0, c).climbing(-2.3),
            Segment::hold(2.25),
            Segment::turn(6.6, 90.0, t),
            Segment::hold(3.8),
            Segment::turn(6.6, -90.0, t),
            Segment::speed(1.5, 0.0, c).climbing(-3.4),
            Segment::hold(2.25),
            Segment::speed(1.5, 0.0, c).climbing(3.4),
            Segment::speed(3.3, -6.0, r),
            Segment::turn(6.0, 180.0, t),
            Segment::speed(3.3, 6.0, r),
            Segment::hold(2.25),
            Segment::speed(1.5, 0.0, c).climbing(3.4),
            Segment::hold(1.5),
            Segment::speed(1.5, 0.0, c).climbing(-3.4),
            Segment::turn(6.6, 120.0, t),
            Segment::hold(3.0),
            Segment::speed(4.4, -10.0, r).climbing(-2.3),
            Segment::speed(2.0, 0.0, c).climbing(2.3),
            Segment::hold(3.0),
            Segment::speed(4.4, 8.0, r).climbing(2.9),
            Segment::speed(1.5, 0.0, c).climbing(-2.9),
            Segment::turn(6.6, -90.0, t),
            Segment::hold(3.0),
            Segment::speed(1.5, 0.0, c).climbing(-3.4),
            Segment::speed(1.5, 0.0, c).climbing(3.4),
            Segment::turn(6.6, 90.0, t),
            Segment::hold(2.25),
            Segment::speed(4.4, -8.0, r),
            Segment::speed(2.0, 0.0, c).climbing(-2.3),
            Segment::speed(2.0, 0.0, c).climbing(2.3),
            Segment::hold(0.75),
            Segment::speed(1.5, 0.0, c).climbing(-3.4),
            Segment::speed(1.5, 0.0, c).climbing(3.4),
            Segment::hold(0.75),
            Segment::speed(1.5, 0.0, c).climbing(3.4),
            Segment::speed(1.5, 0.0, c).climbing(-3.4),
            Segment::hold(0.9),
        ],
    }
}

#[test]
fn golden_the_shipped_scripts_render_the_built_ins_bit_for_bit() {
    for (name, coded) in [("car", car_as_coded()), ("quadcopter", quadcopter_as_coded())] {
        let scripted = imucheck::motion::builtin::builtin(name).unwrap();
        assert_eq!(scripted, coded, "{name}: the script's segments differ from the code's");
        assert_eq!(
            scripted.render(),
            coded.render(),
            "{name}: the rendered profiles differ"
        );
    }
}

fn script(text: &str) -> MotionSpec {
    parse_script(text, Path::new("test.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

const START: &str = "start: {latitude: 50 deg, longitude: 1 deg, height: 10 m, heading: 0 deg}\n";

/// North and east distance (m) between two profile rows.
fn moved(a: &imucheck::motion::profile::ProfileRow, b: &imucheck::motion::profile::ProfileRow) -> (f64, f64) {
    let (r_n, r_e) = imucheck::sim::earth::radii_of_curvature(0.5 * (a.lat + b.lat));
    // East at the end point's latitude: the tests move east after moving north.
    (
        (b.lat - a.lat) * (r_n + a.h),
        (b.lon - a.lon) * (r_e + a.h) * b.lat.cos(),
    )
}

#[test]
fn constant_acceleration_gives_the_closed_form_speed_and_distance() {
    // v = a t, s = a t^2 / 2 with square corners; with raised-cosine
    // corners the speed change is the same and, the acceleration being
    // symmetric in time, the distance is dv T / 2 (T the segment).
    for (ramp, duration) in [(0.0, 10.0), (0.5, 10.5)] {
        let m = script(&format!(
            "vehicle: ground\n{START}segments:\n  - accelerate: {{to: 10 m/s, at: 1 m/s^2, ramp: {ramp} s}}\n  - wait: 60 s\n"
        ));
        assert!((m.segments[0].duration - duration).abs() < 1e-12, "{:?}", m.segments[0]);
        let p = m.render();
        let end = (duration * 100.0).round() as usize;
        let speed = p.rows[end].v_eb_n.norm();
        assert!((speed - 10.0).abs() < 1e-9, "ramp {ramp}: speed {speed}");
        let (north, east) = moved(&p.rows[0], &p.rows[end]);
        let expected = 10.0 * duration / 2.0;
        assert!(
            (north - expected).abs() < 1e-6 && east.abs() < 1e-9,
            "ramp {ramp}: {north} m north, {east} east"
        );
        if ramp == 0.0 {
            // Mid-way: v = a t, s = a t^2 / 2.
            let (s, _) = moved(&p.rows[0], &p.rows[400]);
            assert!(
                (p.rows[400].v_eb_n.x - 4.0).abs() < 1e-9 && (s - 8.0).abs() < 1e-6,
                "{s}"
            );
        }
        // Then 60 s at 10 m/s: 600 m more.
        let (n2, _) = moved(&p.rows[end], p.rows.last().unwrap());
        assert!((n2 - 600.0).abs() < 1e-5, "{n2}");
    }
}

#[test]
fn a_turn_at_a_constant_rate_gives_the_expected_heading_and_circle() {
    // 90 deg at 0.3 rad/s: pi/2 / 0.3 s; the heading grows as 0.3 t; at
    // 10 m/s the vehicle flies a quarter circle of radius 10 / 0.3 m.
    let m = script(
        "vehicle: ground\nstart: {latitude: 50 deg, longitude: 1 deg, height: 10 m, speed: 10 m/s, heading: 0 deg}\nsegments:\n  - turn: {by: 90 deg, rate: 0.3 rad/s, ramp: 0 s}\n  - wait: 60 s\n",
    );
    let t_turn = std::f64::consts::FRAC_PI_2 / 0.3;
    assert!((m.segments[0].duration - t_turn).abs() < 1e-12);
    let p = m.render();
    let yaw_at_2s = p.rows[200].eul_nb.z;
    assert!((yaw_at_2s - 0.6).abs() < 1e-12, "{yaw_at_2s}");
    let last = p.rows.last().unwrap();
    assert!((last.eul_nb.z - 90.0 * DEG_TO_RAD).abs() < 1e-12, "{}", last.eul_nb.z);
    // Quarter circle, then 600 m east.
    let r = 10.0 / 0.3;
    let (north, east) = moved(&p.rows[0], last);
    assert!((north - r).abs() < 1e-3, "{north} vs {r}");
    assert!(
        (east - (r + 600.0 + 10.0 * (last.t - t_turn - 60.0))).abs() < 1e-3,
        "{east}"
    );
}

#[test]
fn k_f_and_k_w_of_steps_in_acceleration_and_turn_rate_have_a_closed_form() {
    // A step of height r in a series, far (> 2.5 s) from the ends and from
    // other steps: the moving means over W1 = 0.5 s and W2 = 5 s are ramps
    // of those widths, and the integral of |M1 - M2| is r (W2 - W1) / 4 =
    // 1.125 r s. A segment with square corners has two steps, so the
    // per-axis statistic is 2.25 r / T over a motion of T seconds
    // (method.md §1).
    let m = script(
        "vehicle: ground\nstart: {latitude: 50 deg, longitude: 1 deg, height: 10 m, heading: 0 deg}\nsegments:\n  - wait: 30 s\n  - turn: {by: 90 deg, rate: 0.3 rad/s, ramp: 0 s}\n  - wait: 30 s\n  - accelerate: {to: 1.2 m/s, at: 0.2 m/s^2, ramp: 0 s}\n  - wait: 30 s\n",
    );
    let truth = Truth::from_profile(&m.render());
    let s = MotionStats::of(&truth);
    let t = m.duration();
    let k_w_z = 2.25 * 0.3 / t;
    let k_f_x = 2.25 * 0.2 / t;
    assert!(
        (s.k_w_axes.z / k_w_z - 1.0).abs() < 0.01,
        "k_w z {} vs {k_w_z}",
        s.k_w_axes.z
    );
    assert!(
        (s.k_f_axes.x / k_f_x - 1.0).abs() < 0.01,
        "k_f x {} vs {k_f_x}",
        s.k_f_axes.x
    );
    // The other axes see only the Earth's rate and Coriolis terms turning.
    assert!(
        s.k_w_axes.x < 1e-4 * k_w_z * 100.0 && s.k_w_axes.y < 1e-2 * k_w_z,
        "{:?}",
        s.k_w_axes
    );
    // k_w is the three axes' mean.
    assert!((s.k_w - s.k_w_axes.mean()).abs() < 1e-15);
}

#[test]
fn the_new_built_ins_move_as_their_sources_say() {
    // The robot: at most 1.5 m/s (Neobotix MP-500), accelerations of 0.5
    // m/s^2; the fixed wing: 22-25 m/s, never slower than its stall-safe
    // cruise, banked at most 30 deg in its turns.
    let robot = imucheck::motion::builtin::builtin("robot").unwrap().render();
    let vmax = robot.rows.iter().map(|r| r.v_eb_n.norm()).fold(0.0, f64::max);
    assert!((vmax - 1.5).abs() < 1e-9, "{vmax}");
    let peak = imucheck::motion::validate::peak_acceleration(&robot);
    assert!(peak <= 0.5 + 1e-9, "{peak}");
    let fw = imucheck::motion::builtin::builtin("fixed-wing").unwrap().render();
    let speeds = fw.rows.iter().map(|r| (r.v_eb_n.x.hypot(r.v_eb_n.y), r.eul_nb.x.abs()));
    let (lo, hi, bank) = speeds.fold((f64::INFINITY, 0.0f64, 0.0f64), |(lo, hi, b), (v, roll)| {
        (lo.min(v), hi.max(v), b.max(roll))
    });
    assert!((lo - 22.0).abs() < 1e-9 && (hi - 25.0).abs() < 1e-9, "{lo}-{hi}");
    let bank_deg = bank / DEG_TO_RAD;
    assert!((bank_deg - 30.0).abs() < 0.05, "{bank_deg}");
}

fn motion_file(name: &str, text: &str) -> std::path::PathBuf {
    let d = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("motions");
    std::fs::create_dir_all(&d).unwrap();
    let p = d.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The refusal of `path`: its message, line and field.
#[track_caller]
fn refused(path: &Path) -> imucheck::error::Error {
    match imucheck::motion::source::read_motion(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => {
            assert_eq!(e.file, path, "{e}");
            e
        }
    }
}

/// A Groves CSV of a 70 s drive at 10 m/s north with a turn, as
/// `imucheck profile` writes it.
fn good_csv() -> String {
    script("vehicle: ground\nstart: {latitude: 50 deg, longitude: 1 deg, height: 10 m, speed: 10 m/s, heading: 0 deg}\nsegments:\n  - wait: 30 s\n  - turn: {by: 90 deg, in: 10 s}\n  - wait: 30 s\n")
        .render()
        .to_csv()
}

/// `good_csv` with line `line` (1-based) rewritten by `edit`.
fn edited(line: usize, edit: impl Fn(&mut Vec<String>)) -> String {
    let text = good_csv();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<String> = lines[line - 1].split(',').map(str::to_string).collect();
    edit(&mut cells);
    lines[line - 1] = cells.join(",");
    lines.join("\n") + "\n"
}

#[test]
fn bad_groves_profiles_are_refused_with_the_line_and_what_is_wrong() {
    assert!(imucheck::motion::source::read_motion(&motion_file("good.csv", &good_csv())).is_ok());
    // Time running backwards, then an irregular step.
    let e = refused(&motion_file("back.csv", &edited(100, |c| c[0] = "0.5".into())));
    assert_eq!(e.line, Some(100), "{e}");
    assert!(e.message.contains("strictly increasing"), "{e}");
    let e = refused(&motion_file("irregular.csv", &edited(100, |c| c[0] = "0.9805".into())));
    assert_eq!((e.line, e.field.as_deref()), (Some(100), Some("time")), "{e}");
    assert!(e.message.contains("regular rate"), "{e}");
    // A position jump of ~11 m north in one step at 10 m/s.
    let e = refused(&motion_file(
        "jump.csv",
        &edited(200, |c| c[1] = format!("{}", c[1].parse::<f64>().unwrap() + 1e-4)),
    ));
    assert_eq!(e.line, Some(200), "{e}");
    assert!(
        e.message.contains("position jump inconsistent with the velocity"),
        "{e}"
    );
    // An attitude outside the Euler angles' normal ranges.
    let e = refused(&motion_file("roll.csv", &edited(300, |c| c[7] = "200".into())));
    assert_eq!((e.line, e.field.as_deref()), (Some(300), Some("roll")), "{e}");
    assert!(e.message.contains("not normalised"), "{e}");
    let e = refused(&motion_file("pitch.csv", &edited(300, |c| c[8] = "95".into())));
    assert!(
        e.message.contains("not normalised") && e.field.as_deref() == Some("pitch"),
        "{e}"
    );
    // Too short: the minimum said.
    let short: String = good_csv().lines().take(5001).map(|l| format!("{l}\n")).collect();
    let e = refused(&motion_file("short.csv", &short));
    assert!(e.message.contains("50 s") && e.message.contains("at least 60 s"), "{e}");
}

#[test]
fn a_motion_that_never_accelerates_is_warned_of() {
    // 90 s at a constant 10 m/s, straight: accepted, with the warning that
    // the horizontal accelerometer biases are then unobservable.
    let steady = script(
        "vehicle: ground\nstart: {latitude: 50 deg, longitude: 1 deg, height: 10 m, speed: 10 m/s}\nsegments:\n  - wait: 90 s\n",
    );
    let m = imucheck::motion::source::read_motion(&motion_file("steady.csv", &steady.render().to_csv())).unwrap();
    assert_eq!(m.warnings.len(), 1, "{:?}", m.warnings);
    assert!(m.warnings[0].contains("never accelerates") && m.warnings[0].contains("cannot be told from tilt"));
    // The built-ins all accelerate.
    for name in imucheck::motion::builtin::BUILTIN_NAMES {
        assert!(
            imucheck::motion::source::load_motion(name).unwrap().warnings.is_empty(),
            "{name}"
        );
    }
}

#[test]
fn bad_motion_scripts_are_refused_with_the_line_and_field() {
    let bad = |name: &str, text: &str| refused(&motion_file(name, text));
    // A negative duration.
    let e = bad(
        "neg.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - wait: 10 s\n  - wait: -5 s\n"),
    );
    assert_eq!((e.line, e.field.as_deref()), (Some(5), Some("segments[2].wait")), "{e}");
    assert!(e.message.contains("negative"), "{e}");
    let e = bad(
        "neg2.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - {{for: -3 s, speed: +1 m/s}}\n"),
    );
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.message.contains("must be positive"), "{e}");
    // A misspelt command, with the near one suggested.
    let e = bad(
        "typo.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - wiat: 10 s\n"),
    );
    assert!(e.message.contains("did you mean `wait`"), "{e}");
    assert_eq!(e.line, Some(4), "{e}");
    // A bare number where a unit is needed.
    let e = bad(
        "unit.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - wait: 10\n"),
    );
    assert!(e.message.contains("bare number"), "{e}");
    // Driving at rest, stopping at rest, speeds below zero.
    let e = bad(
        "rest.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - drive: 100 m\n"),
    );
    assert!(e.message.contains("at rest"), "{e}");
    let e = bad(
        "reverse.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - {{for: 5 s, speed: -1 m/s}}\n"),
    );
    assert!(e.message.contains("not negative"), "{e}");
    // Too short, and a vehicle that is not one.
    let e = bad(
        "short.yaml",
        &format!("vehicle: ground\n{START}segments:\n  - wait: 30 s\n"),
    );
    assert!(e.message.contains("at least 60 s"), "{e}");
    let e = bad(
        "boat.yaml",
        &format!("vehicle: boat\n{START}segments:\n  - wait: 90 s\n"),
    );
    assert_eq!((e.line, e.field.as_deref()), (Some(1), Some("vehicle")), "{e}");
    // A heading that is not normalised.
    let e = bad(
        "heading.yaml",
        "vehicle: ground\nstart: {latitude: 50 deg, longitude: 1 deg, height: 10 m, heading: 400 deg}\nsegments:\n  - wait: 90 s\n",
    );
    assert!(e.message.contains("normalised"), "{e}");
    // A built-in's name taken.
    let e = bad(
        "car.yaml",
        &format!("name: car\nvehicle: ground\n{START}segments:\n  - wait: 90 s\n"),
    );
    assert!(e.message.contains("built-in motion's name"), "{e}");
}

fn drive_csv() -> std::path::PathBuf {
    crate::advisor::root().join("tests/data/motions/gnss-ins-sim-drive.csv")
}

#[test]
fn a_gnss_ins_sim_motion_definition_renders_as_its_commands_say() {
    // tests/data/motions/gnss-ins-sim-drive.csv, written as gnss-ins-sim's
    // documentation describes: 10 s at rest, type 5 to 10 m/s, type 3 a
    // 90 deg turn, type 1 rates, type 2 absolute targets, type 4.
    let m = imucheck::motion::source::read_motion(&drive_csv()).unwrap();
    assert_eq!(m.kind, imucheck::motion::source::MotionKind::GnssInsSim);
    assert!(m.warnings.is_empty(), "{:?}", m.warnings);
    let p = &m.profile;
    let at = |t: f64| &p.rows[(t * 100.0).round() as usize];
    // At rest for the first 10 s.
    assert!(at(9.9).v_eb_n.norm() < 1e-12);
    // Type 1 for 10 s at +0.5 m/s^2 after a 90 deg turn at 10 m/s: rates
    // pass gnss-ins-sim's command filter, so the speed change is 5 m/s
    // less the filter's lag (0.9 per step: 9 steps of 0.5 m/s^2 at the
    // start, returned at the end).
    let v_max = p.rows.iter().map(|r| r.v_eb_n.norm()).fold(0.0, f64::max);
    assert!((v_max - 15.0).abs() < 0.06, "{v_max}");
    // The last command (type 4) turns to an absolute yaw of 180 deg and
    // slows by 5 m/s: it ends at rest facing south.
    let last = p.rows.last().unwrap();
    assert!(last.v_eb_n.norm() < 1e-3, "{:?}", last.v_eb_n);
    assert!(
        (last.eul_nb.z.abs() - std::f64::consts::PI).abs() < 1e-3,
        "{}",
        last.eul_nb.z
    );
    // Types 2-5 end when done: shorter than the sum of the durations.
    assert!(p.duration() < 235.0 && p.duration() > 100.0, "{}", p.duration());
}

#[test]
fn every_problem_of_a_motion_script_is_reported_at_once_in_the_order_of_its_lines() {
    // Four problems: a rate, a ramp, segment 2, segment 4 (segment 3 is
    // sound and reads on from segment 1's speed).
    let e = refused(&motion_file(
        "many.yaml",
        &format!(
            "vehicle: ground\nrate: fast\nramp: -2 s\n{START}segments:\n  - wait: 10 s\n  - wiat: 5 s\n  - wait: 5 s\n  - wait: -1 s\n"
        ),
    ));
    let all: Vec<(Option<usize>, Option<&str>)> = std::iter::once(&e)
        .chain(&e.also)
        .map(|x| (x.line, x.field.as_deref()))
        .collect();
    assert_eq!(
        all,
        vec![
            (Some(2), Some("rate")),
            (Some(3), Some("ramp")),
            (Some(7), Some("wiat")),
            (Some(9), Some("segments[4].wait")),
        ],
        "{e}"
    );
    // As printed: one line each.
    let text = e.to_string();
    assert!(
        text.contains("did you mean `wait`") && text.contains("negative"),
        "{text}"
    );
}

#[test]
fn bad_gnss_ins_sim_definitions_are_refused_with_the_line() {
    let text = std::fs::read_to_string(drive_csv()).unwrap();
    let with = |line: usize, row: &str| {
        let mut l: Vec<&str> = text.lines().collect();
        l[line - 1] = row;
        l.join("\n")
    };
    let e = refused(&motion_file("neg.csv", &with(6, "1,0,0,0,0,0,0,-20,1")));
    assert_eq!(
        (e.line, e.field.as_deref()),
        (Some(6), Some("command duration (s)")),
        "{e}"
    );
    assert!(e.message.contains("negative"), "{e}");
    let e = refused(&motion_file("type.csv", &with(7, "7,0,0,0,0,0,0,20,1")));
    assert_eq!(e.line, Some(7), "{e}");
    assert!(e.message.contains("command type 7"), "{e}");
    let e = refused(&motion_file("cols.csv", &with(5, "5,0,0,0,10,0,0,30")));
    assert!(e.message.contains("8 columns"), "{e}");
    // GPS visibility 0: accepted, warned that outages are not modelled.
    let m = imucheck::motion::source::read_motion(&motion_file("nogps.csv", &with(6, "1,0,0,0,0,0,0,20,0"))).unwrap();
    assert!(
        m.warnings
            .iter()
            .any(|w| w.contains("GPS visibility 0") && w.contains("line")),
        "{:?}",
        m.warnings
    );
}

#[test]
fn a_profile_written_out_and_read_back_gives_the_same_verdict() {
    // `imucheck profile FILE --out x.csv` writes the gnss-ins-sim drive as
    // a Groves CSV; the Monte Carlo on it and on the definition agree.
    let out = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("motions/drive-groves.csv");
    std::fs::create_dir_all(out.parent().unwrap()).unwrap();
    let status = crate::imucheck()
        .args(["profile", drive_csv().to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let a = imucheck::motion::source::read_motion(&drive_csv()).unwrap();
    let b = imucheck::motion::source::read_motion(&out).unwrap();
    assert_eq!(b.kind, imucheck::motion::source::MotionKind::GrovesCsv);
    assert_eq!(a.profile.rows.len(), b.profile.rows.len());
    use imucheck::mc::montecarlo::{PointSpec, PreparedProfile, run_point};
    use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
    // A point near the line (the tactical IMU with a 500 deg/h gyro bias)
    // and a clear failure.
    for gyro_bias in [500.0, 5000.0] {
        let spec = PointSpec {
            sds: ErrorSds::from_levels(
                1e-3 * imucheck::sim::earth::G_0,
                gyro_bias * DEG_TO_RAD / 3600.0,
                100e-6 * imucheck::sim::earth::G_0,
                0.01 * DEG_TO_RAD / 60.0,
                Level::Tactical,
                Level::Tactical,
            ),
            tuning: BiasPsdTuning::default(),
            runs: 20,
            seed: 1,
            filter: imucheck::sim::kf_terms::FilterVariant::Basic,
        };
        let ra = run_point(&PreparedProfile::new("a", &a.profile).unwrap(), &spec);
        let rb = run_point(&PreparedProfile::new("b", &b.profile).unwrap(), &spec);
        assert_eq!(ra.pass, rb.pass, "{gyro_bias} deg/h");
        assert!(
            (ra.score / rb.score - 1.0).abs() < 1e-6,
            "{gyro_bias}: {} vs {}",
            ra.score,
            rb.score
        );
    }
}

#[test]
fn a_table_built_on_a_users_motion_answers_for_it_and_no_other() {
    // `boundary build --profile FILE` on a 6-point grid (in two shards,
    // merged and refined as on a cluster), then `check --table` answers
    // the tactical IMU, which sits on a grid point, from it; the same
    // table with the script changed is refused.
    let robot = std::fs::read_to_string(crate::advisor::root().join("tests/data/motions/delivery-robot.yaml")).unwrap();
    let script = motion_file("delivery-robot.yaml", &robot);
    let grid = motion_file(
        "robot.grid",
        "# grid accel_ho: 0\n# grid gyro_ho: 0\n# grid accel_noise_ug_rthz: 100\n# grid gyro_noise_deg_rth: 0.01\n# grid accel_bias_mg: 1 100\n# grid gyro_bias_deg_h: 10 1000 30000\n",
    );
    let dir = script.parent().unwrap().to_path_buf();
    let run = |args: &[&str]| {
        let o = crate::imucheck()
            .args(args)
            .current_dir(crate::advisor::root())
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).into_owned(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (s, g) = (script.to_str().unwrap(), grid.to_str().unwrap());
    let table = dir.join("delivery-robot.tsv");
    let t = table.to_str().unwrap();
    let shards: Vec<String> = (1..=2)
        .map(|k| dir.join(format!("robot.{k}.tsv")).display().to_string())
        .collect();
    for f in shards.iter().map(std::path::PathBuf::from).chain([table.clone()]) {
        let _ = std::fs::remove_file(f);
    }
    for (k, out) in shards.iter().enumerate() {
        let shard = format!("{}/2", k + 1);
        let (code, _, err) = run(&[
            "boundary",
            "build",
            "--profile",
            s,
            "--grid",
            g,
            "--shard",
            &shard,
            "--out",
            out,
        ]);
        assert_eq!(code, Some(0), "{err}");
        assert!(
            err.contains(&format!(
                "points computed (shard {shard}; the refinement runs on the merged table"
            )),
            "{err}"
        );
    }
    // A shard's file cut in the middle of its last line (a kill), resumed:
    // the line is said to be dropped, and computed again.
    let whole = std::fs::read(&shards[0]).unwrap();
    std::fs::write(&shards[0], &whole[..whole.len() - 3]).unwrap();
    let lines = whole.iter().filter(|&&b| b == b'\n').count();
    let (code, _, err) = run(&[
        "boundary",
        "build",
        "--profile",
        s,
        "--grid",
        g,
        "--shard",
        "1/2",
        "--out",
        &shards[0],
        "--resume",
    ]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains(&format!("line {lines} was half-written")), "{err}");
    assert_eq!(std::fs::read(&shards[0]).unwrap(), whole, "the same bytes again");
    let mut merge = vec!["boundary", "merge", "--profile", s, "--grid", g, "--out", t];
    merge.extend(shards.iter().map(String::as_str));
    let (code, _, err) = run(&merge);
    assert_eq!(code, Some(0), "{err}");
    let (code, _, err) = run(&["boundary", "build", "--profile", s, "--grid", g, "--out", t, "--resume"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("0 grid points and ") && err.contains(" refinement rungs computed"),
        "{err}"
    );
    let text = std::fs::read_to_string(&table).unwrap();
    assert!(
        text.contains("# profile: delivery-robot\n# motion: fnv1a-64 "),
        "{}",
        &text[..400]
    );
    assert!(text.contains("# checksum: fnv1a-64 "));
    let (code, out, err) = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        s,
        "--table",
        t,
        "--mode",
        "table",
        "--no-advice",
        "--format",
        "json",
    ]);
    assert_eq!(code, Some(0), "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    let result = &json["sensors"][0]["results"][0];
    assert_eq!(
        (result["profile"].as_str(), result["method"].as_str()),
        (Some("delivery-robot"), Some("table")),
        "{result}"
    );
    assert_eq!(json["run"]["motions"][0]["kind"], "motion script");
    // The script changed (a longer wait): the table no longer answers.
    std::fs::write(&script, robot.replace("wait: 30 s", "wait: 31 s")).unwrap();
    let (code, _, err) = run(&["datasheets/tactical.yaml", "--profile", s, "--table", t, "--no-advice"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("built on another motion named `delivery-robot`") && err.contains(t),
        "{err}"
    );
    // The rebuild command it prints runs as printed: on the table's own
    // grid (its 6 points, not the shipped 118,800), into a new file, and
    // the new table then answers for the changed script.
    let command = err
        .lines()
        .find_map(|l| l.strip_prefix("    imucheck boundary build"))
        .map(|rest| format!("imucheck boundary build{rest}"))
        .unwrap_or_else(|| panic!("no rebuild command: {err}"));
    assert!(
        command.contains("--grid") && command.contains(".rebuilt.tsv"),
        "{command}"
    );
    assert!(err.contains("(6 points, on the table's own grid;"), "{err}");
    let rebuilt = dir.join("delivery-robot.rebuilt.tsv");
    let _ = std::fs::remove_file(&rebuilt);
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_imucheck"))
        .parent()
        .unwrap()
        .display()
        .to_string();
    let o = std::process::Command::new("bash")
        .args(["-c", &command])
        .current_dir(crate::advisor::root())
        .env("PATH", format!("{bin}:{}", std::env::var("PATH").unwrap_or_default()))
        .env("IMUCHECK_CACHE", "off")
        .output()
        .unwrap();
    assert!(o.status.success(), "{command}: {}", String::from_utf8_lossy(&o.stderr));
    let r = rebuilt.to_str().unwrap();
    let (code, _, err) = run(&[
        "datasheets/tactical.yaml",
        "--profile",
        s,
        "--table",
        r,
        "--mode",
        "table",
        "--no-advice",
    ]);
    assert_eq!(code, Some(0), "{err}");
    // A table of a user motion with no --profile naming it.
    let (code, _, err) = run(&["datasheets/tactical.yaml", "--table", t, "--no-advice"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("which no --profile names"), "{err}");
}

#[test]
fn the_check_judges_a_gnss_ins_sim_definition_and_names_every_motion() {
    // Read and judged, with the built-in robot beside it: both named with
    // their k_f and k_w in the report.
    let drive = drive_csv();
    let out = crate::advisor::check(&[
        "datasheets/tactical.yaml",
        "--profile",
        &format!("{},robot", drive.display()),
        "--no-advice",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let motions = json["run"]["motions"].as_array().unwrap();
    assert_eq!(motions.len(), 2);
    assert_eq!(motions[0]["name"], "gnss-ins-sim-drive");
    assert_eq!(motions[0]["kind"], "gnss-ins-sim motion definition");
    assert!(
        (motions[1]["k_f_m_s2"].as_f64().unwrap() - 0.0176).abs() < 1e-4,
        "{}",
        motions[1]
    );
    let results = json["sensors"][0]["results"].as_array().unwrap();
    assert!(
        results
            .iter()
            .all(|r| r["verdict"] == "pass" && r["method"] == "monte-carlo"),
        "{results:?}"
    );
    let text = crate::advisor::check(&[
        "datasheets/tactical.yaml",
        "--profile",
        &drive.display().to_string(),
        "--no-advice",
    ]);
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("motions: gnss-ins-sim-drive (gnss-ins-sim motion definition"),
        "{text}"
    );
}
