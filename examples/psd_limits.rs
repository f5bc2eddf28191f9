//! The README's table of gyro-bias limits under the two bias-PSD tunings
//! ("Filter tuning"): the largest passing gyro-bias SD (deg/h) at
//! tactical higher-order errors, 100 ug/rtHz and 0.01 deg/rth, with an
//! accelerometer bias of 1 and 100 mg, on each profile, for seeds 1, 2 and
//! 3, by the advisor's own search (log-space bisection to 10 %, 100 runs).
//!
//!     cargo run --release --example psd_limits
use imucheck::advisor::{Judge, MonteCarloJudge, Parameter, limit_factor};
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::{BiasPsdTuning, ErrorSds, Level};
use imucheck::motion::builtin;

const G_0: f64 = 9.80665;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// `x` (here always above 100) to three significant digits, as the
/// README prints limits (the search resolves 10 %).
fn three_digits(x: f64) -> String {
    let scale = 10f64.powi(x.log10().floor() as i32 - 2);
    format!("{:.0}", (x / scale).round() * scale)
}

fn main() {
    let t0 = std::time::Instant::now();
    println!("| profile | accel bias | rule SD^2/T_b (default) | fixed demo PSDs |");
    println!("|---|---|---|---|");
    for (name, spec) in [("car", builtin::car()), ("quadcopter", builtin::quadcopter())] {
        let profile = spec.render();
        for accel_mg in [1.0, 100.0] {
            let mut cells = Vec::new();
            for tuning in [BiasPsdTuning::default(), BiasPsdTuning::demo()] {
                let limits: Vec<String> = (1..=3)
                    .map(|seed| {
                        let prep = PreparedProfile::new(name, &profile).expect("a built-in profile");
                        let judge = MonteCarloJudge::new(vec![prep], 100, seed, tuning);
                        let start = 1000.0 * DEG / 3600.0;
                        let s = ErrorSds::from_levels(
                            accel_mg * 1e-3 * G_0,
                            start,
                            100e-6 * G_0,
                            0.01 * DEG / 60.0,
                            Level::Tactical,
                            Level::Tactical,
                        );
                        let pass = judge.judge(name, &s).pass;
                        let k = limit_factor(&judge, &judge.profiles(), &s, Parameter::GyroBias, pass);
                        k.map_or("none".into(), |k| three_digits(start * k * 3600.0 / DEG))
                    })
                    .collect();
                cells.push(limits.join(" / "));
            }
            println!("| {name} | {accel_mg} mg | {} | {} |", cells[0], cells[1]);
        }
    }
    eprintln!("{:.1} s", t0.elapsed().as_secs_f64());
}
