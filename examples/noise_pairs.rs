//! Along gyro noise, the rebuilt car table holds
//! thousands of adjacent pairs where the quieter sensor fails and the
//! noisier one passes under the filter's own tuning. Does the headline
//! (own tuning, or a confirmed retuning: method.md §5) rescue the quieter
//! one? A seeded sample of such pairs, the car profile, fresh Monte Carlo
//! (100 runs, seed 1).
//!
//!     cargo run --release --example noise_pairs [SAMPLE]
use imucheck::advisor::{Judge, MonteCarloJudge, find_retuning};
use imucheck::boundary::{Grid, embedded};
use imucheck::mc::montecarlo::PreparedProfile;
use imucheck::mc::point::BiasPsdTuning;
use imucheck::motion::builtin;
use rand::{Rng, SeedableRng};

fn main() {
    let sample: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(20);
    let grid = Grid::shipped();
    let table = embedded::table("car").unwrap().expect("the car table");
    let pass = |i: usize| table.row(i).is_some_and(|r| r.pass());
    let n_axis = grid.axes[3].values.len();
    let pairs: Vec<(usize, usize)> = (0..grid.len())
        .filter_map(|i| {
            let mut c = grid.coords(i);
            if c[3] + 1 >= n_axis {
                return None;
            }
            c[3] += 1;
            let j = grid.index(&c);
            (!pass(i) && pass(j)).then_some((i, j))
        })
        .collect();
    println!(
        "{} adjacent gyro-noise pairs: the quieter fails, the noisier passes",
        pairs.len()
    );
    let prep = PreparedProfile::new("car", &builtin::builtin("car").unwrap().render()).unwrap();
    let judge = MonteCarloJudge::new(vec![prep], 100, 1, BiasPsdTuning::default());
    let profiles = judge.profiles();
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(4019);
    let (mut rescued, mut tried) = (0, 0);
    for _ in 0..sample.min(pairs.len()) {
        let (i, j) = pairs[(rng.next_u64() % pairs.len() as u64) as usize];
        let s = grid.sds(i);
        let own = judge.judge("car", &s);
        let t = find_retuning(&judge, &profiles, &s, &[]);
        let ok = own.pass || t.as_ref().is_some_and(|t| t.pass());
        tried += 1;
        rescued += usize::from(ok);
        println!(
            "point {i} ({:?}) fails at {:.3}, {j} passes: headline {}{}",
            grid.values(i),
            own.score,
            if ok { "PASS" } else { "FAIL" },
            t.filter(|t| t.pass())
                .map_or(String::new(), |t| format!(" (retuned: {})", t.tuning.rule_text()))
        );
    }
    println!("{rescued} of {tried} quieter sensors pass by the headline");
}
