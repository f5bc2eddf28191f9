//! The Monte Carlo engine: verdicts with known answers, reproducibility,
//! common random numbers, and the statistics of the error draws.

use imucheck::mc::montecarlo::{LANES, PointSpec, PreparedProfile, run_point, run_rng, simulate_run, simulate_runs};
use imucheck::mc::point::{BiasPsdTuning, ErrorVariates, Level};
use imucheck::sim::earth::DEG_TO_RAD;

use crate::mc_reference::sds;

fn prepared(name: &str) -> PreparedProfile {
    let m = imucheck::motion::builtin::builtin(name).unwrap();
    PreparedProfile::new(name, &m.render()).unwrap()
}

fn spec(accel_bias_mg: f64, gyro_bias_dph: f64, runs: usize, seed: u64) -> PointSpec {
    PointSpec {
        sds: sds(accel_bias_mg, gyro_bias_dph, Level::Tactical, Level::Tactical),
        tuning: BiasPsdTuning::default(),
        runs,
        seed,
        filter: imucheck::sim::kf_terms::FilterVariant::Basic,
    }
}

#[test]
fn a_consistent_filter_scores_well_under_2_on_both_profiles() {
    for name in ["car", "quadcopter"] {
        let r = run_point(&prepared(name), &spec(1.0, 10.0, 100, 1));
        assert!(
            r.pass && r.score < 1.5,
            "{name}: tactical point scored {:.3} on {}",
            r.score,
            r.worst.name
        );
        assert_eq!(r.diverged_runs, 0);
    }
}

#[test]
fn a_20_deg_per_s_gyro_bias_fails_on_both_profiles() {
    for name in ["car", "quadcopter"] {
        let r = run_point(&prepared(name), &spec(1.0, 20.0 * 3600.0, 100, 1));
        assert!(
            !r.pass && r.score > 5.0,
            "{name}: 20 deg/s scored {:.3} on {}",
            r.score,
            r.worst.name
        );
    }
}

#[test]
fn lane_widths_1_4_8_and_16_give_each_run_exactly_its_numbers() {
    // The grouping of runs into lockstep lanes changes no run's
    // numbers, bit for bit (every width runs the widest SIMD copy the CPU
    // has; the next test compares the copies).
    let prep = prepared("car");
    let s = spec(10.0, 300.0, 8, 5);
    let runs: [usize; 8] = std::array::from_fn(|l| 3 + 2 * l);
    let eight = simulate_runs::<8>(&prep, &s, runs);
    let four: Vec<_> = [0, 4]
        .into_iter()
        .flat_map(|o| simulate_runs::<4>(&prep, &s, std::array::from_fn(|l| runs[o + l])))
        .collect();
    for (l, (e, f)) in eight.iter().zip(&four).enumerate() {
        let single = simulate_run(&prep, &s, runs[l]);
        assert_eq!(single.errors.len(), prep.filter_epochs());
        for (name, g) in [("8 lanes", e), ("4 lanes", f)] {
            assert_eq!(g.errors, single.errors, "run {} in {name}", runs[l]);
            assert_eq!(g.sigmas, single.sigmas, "run {} in {name}", runs[l]);
            assert_eq!(g.diverged, single.diverged, "run {} in {name}", runs[l]);
        }
    }
    assert_eq!(LANES, 16);
    let sixteen = simulate_runs::<16>(
        &prep,
        &s,
        std::array::from_fn(|l| if l < 8 { runs[l] } else { 100 + l }),
    );
    for (l, g) in sixteen.iter().take(8).enumerate() {
        assert_eq!(g.errors, eight[l].errors, "run {} in 16 lanes", runs[l]);
        assert_eq!(g.sigmas, eight[l].sigmas, "run {} in 16 lanes", runs[l]);
    }
}

#[test]
#[cfg_attr(
    not(several_simd_copies),
    ignore = "this CPU has only the portable copy of the kernels: no other to compare it with"
)]
fn every_simd_copy_gives_the_same_bits() {
    // The portable, AVX2 and AVX-512 copies of the kernels (picked
    // at run time; IMUCHECK_SIMD caps the pick) give bit-identical results.
    // A 68-run point on one thread (four lockstep groups of 16 and one of
    // 4) through each copy the CPU has: the JSON reports agree byte for
    // byte, timing aside, down to every state's score.
    let run = |simd: &str| {
        let out = crate::imucheck()
            .args([
                "simulate",
                "--profile",
                "car",
                "--runs",
                "68",
                "--seed",
                "3",
                "--format",
                "json",
            ])
            .args([
                "--accel-bias",
                "3 mg",
                "--gyro-bias",
                "100 deg/h",
                "--accel-noise",
                "200 ug/rtHz",
            ])
            .args([
                "--gyro-noise",
                "0.1 deg/rth",
                "--accel-ho",
                "medium",
                "--gyro-ho",
                "tactical",
            ])
            .env("RAYON_NUM_THREADS", "1")
            .env("IMUCHECK_SIMD", simd)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let mut json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        json.as_object_mut()
            .unwrap()
            .remove("elapsed_s")
            .expect("a timing field");
        json.to_string()
    };
    // Each copy narrower than the widest against the widest (the default
    // pick): never a copy against itself.
    let copies = imucheck::sim::lanes::Simd::available();
    let widest = run("");
    assert!(widest.contains("\"states\""), "{widest}");
    let narrower: Vec<(imucheck::sim::lanes::Simd, &str)> = [
        (imucheck::sim::lanes::Simd::Portable, "portable"),
        (imucheck::sim::lanes::Simd::Avx2, "avx2"),
    ]
    .into_iter()
    .filter(|(simd, _)| copies.contains(simd) && copies.last() != Some(simd))
    .collect();
    assert!(!narrower.is_empty(), "several copies, {copies:?}");
    for (_, name) in narrower {
        assert_eq!(
            run(name),
            widest,
            "IMUCHECK_SIMD={name} against the widest copy, {copies:?}"
        );
    }
}

#[test]
fn lane_groups_cover_every_run_once_in_order() {
    use imucheck::mc::montecarlo::lane_groups;
    for (runs, threads) in [(100, 1), (100, 2), (100, 8), (7, 2), (1, 1), (1000, 2), (33, 1)] {
        let g = lane_groups(runs, threads);
        let mut next = 0;
        for &(first, width) in &g {
            assert_eq!(first, next, "{runs} runs, {threads} threads: {g:?}");
            assert!([1, 4, 8, 16].contains(&width));
            next += width;
        }
        assert_eq!(next, runs);
    }
    // One thread: the widest groups; two: still three groups per thread,
    // of 16 for 100 runs, of 8 for 48.
    assert_eq!(lane_groups(100, 1)[0].1, 16);
    assert_eq!(lane_groups(100, 2)[0].1, 16);
    assert!(lane_groups(100, 2).len() >= 6);
    assert_eq!(lane_groups(48, 2)[0].1, 8);
    // Small batches (runs that adapt): every thread one group, the widest
    // that does: 16 runs on two threads two of 8, 32 two of 16, 36 (64 to
    // 100) 16 + 16 + 4.
    assert_eq!(lane_groups(16, 2), vec![(0, 8), (8, 8)]);
    assert_eq!(lane_groups(32, 2), vec![(0, 16), (16, 16)]);
    assert_eq!(lane_groups(36, 2), vec![(0, 16), (16, 16), (32, 4)]);
    // A richer filter's groups are at most eight wide: 100 runs
    // on two threads twelve of 8 and one of 4; 16 runs two of 8.
    use imucheck::mc::montecarlo::lane_groups_for;
    use imucheck::sim::kf_terms::FilterVariant;
    for f in [FilterVariant::Sf, FilterVariant::Sfc, FilterVariant::Full] {
        for (runs, threads) in [(100, 1), (100, 2), (7, 2), (1, 1), (33, 2)] {
            let g = lane_groups_for(runs, threads, f);
            assert!(g.iter().all(|&(_, w)| [1, 4, 8].contains(&w)), "{f:?}: {g:?}");
            assert_eq!(g.iter().map(|&(_, w)| w).sum::<usize>(), runs);
        }
        let g = lane_groups_for(100, 2, f);
        assert_eq!((g.len(), g[0].1, g[12]), (13, 8, (96, 4)), "{f:?}: {g:?}");
        assert_eq!(lane_groups_for(16, 2, f), vec![(0, 8), (8, 8)]);
    }
}

#[test]
fn seeds_matter_and_repeat() {
    let prep = prepared("car");
    let a = run_point(&prep, &spec(1.0, 10.0, 10, 1));
    let b = run_point(&prep, &spec(1.0, 10.0, 10, 1));
    let c = run_point(&prep, &spec(1.0, 10.0, 10, 2));
    assert_eq!(a.rmse, b.rmse);
    assert_eq!(a.score, b.score);
    assert_ne!(a.rmse, c.rmse);
    assert_ne!(a.score, c.score);
}

#[test]
fn common_random_numbers_make_the_score_smooth_between_points() {
    // Run i draws the same variates at every point, so a 1 % change of one
    // SD moves the score by about 1 % or less, while another seed (fresh
    // variates) moves it by its sampling spread.
    let prep = prepared("car");
    let base = run_point(&prep, &spec(10.0, 300.0, 50, 1)).score;
    let nudged = run_point(&prep, &spec(10.0, 303.0, 50, 1)).score;
    let reseeded = run_point(&prep, &spec(10.0, 300.0, 50, 2)).score;
    eprintln!("CRN: base {base:.4}, +1 % gyro bias {nudged:.4}, other seed {reseeded:.4}");
    assert!((nudged / base - 1.0).abs() < 0.01, "{base} -> {nudged}");
    assert!((reseeded / base - 1.0).abs() > (nudged / base - 1.0).abs());
    let v1 = ErrorVariates::draw(&mut run_rng(1, 7));
    let v2 = ErrorVariates::draw(&mut run_rng(1, 7));
    assert_eq!(v1, v2);
}

/// Sample SD of n draws of a N(0, s^2) variable lies within
/// s (1 +- 4.5 / sqrt(2 n)) except with probability ~7e-6 (two-sided
/// 4.5-sigma of the asymptotically normal sample SD); the sample mean
/// within +- 4.5 s / sqrt(n) likewise. With the 72 checks below the
/// family false-alarm probability is below 5e-4.
#[test]
fn error_draws_have_the_requested_sds() {
    let n = 4000;
    let s = sds(2.0, 50.0, Level::High, Level::Medium);
    let mut sum = [[0.0f64; 2]; 36];
    for run in 0..n {
        let v = ErrorVariates::draw(&mut run_rng(99, run));
        let (imu, init) = v.scale(&s);
        let mut vals = Vec::with_capacity(36);
        vals.extend(imu.b_a.iter().zip(s.accel_bias.iter()).map(|(x, sd)| x / sd));
        vals.extend(imu.b_g.iter().zip(s.gyro_bias.iter()).map(|(x, sd)| x / sd));
        for (m, sf, cross) in [
            (&imu.m_a, s.accel_ho.scale_factor, s.accel_ho.cross_axis),
            (&imu.m_g, s.gyro_ho.scale_factor, s.gyro_ho.cross_axis),
        ] {
            for i in 0..3 {
                for j in 0..3 {
                    vals.push(m[(i, j)] / if i == j { sf } else { cross });
                }
            }
        }
        vals.extend(imu.g_g.iter().map(|x| x / s.gyro_ho.g_sensitivity));
        vals.extend(init.delta_eul_nb_n.iter().map(|x| x / (0.5 * DEG_TO_RAD)));
        for (acc, x) in sum.iter_mut().zip(&vals) {
            acc[0] += x;
            acc[1] += x * x;
        }
    }
    let nf = n as f64;
    for (i, [s1, s2]) in sum.iter().enumerate() {
        let mean = s1 / nf;
        let sd = (s2 / nf - mean * mean).sqrt();
        assert!(mean.abs() < 4.5 / nf.sqrt(), "variate {i}: mean {mean}");
        assert!((sd - 1.0).abs() < 4.5 / (2.0 * nf).sqrt(), "variate {i}: SD ratio {sd}");
    }
}

#[test]
fn an_array_divides_every_sd_by_sqrt_n() {
    let s = sds(1.0, 10.0, Level::Low, Level::Low);
    let a = s.array(16);
    assert!((a.accel_bias.x * 4.0 - s.accel_bias.x).abs() < 1e-18);
    assert!((a.gyro_noise * 4.0 - s.gyro_noise).abs() < 1e-18);
    assert!((a.gyro_ho.g_sensitivity * 4.0 - s.gyro_ho.g_sensitivity).abs() < 1e-20);
    assert!(
        (a.accel_quant * 4.0 - s.accel_quant).abs() < 1e-18,
        "averaged quantization error shrinks like noise"
    );
}

#[test]
fn the_score_spread_matches_the_scatter_over_seeds() {
    // The score's standard error (grouped jackknife over runs)
    // must describe how much another seed moves it. 12 seeds of 100 runs
    // at points near the pass line; the SD of the 12 scores against the
    // mean jackknife SE. With 11 degrees of freedom the sample SD lies
    // within [0.5, 2] of the true SD with probability above 99 %; the
    // bound below is that, widened to [0.45, 2.2] for the SE's own scatter.
    //
    // The same 36 cases check the score's 95 % interval
    // (`mc::score::score_interval`, Student's t at 9 degrees of freedom):
    // measured to hold the mean over seeds in 93.8 % of cases
    // (docs/score-coverage.txt). At least 28 of the 36 must hold their
    // point's 12-seed mean; were each case independent with coverage
    // 0.938, fewer than 28 would come with probability 0.005 % (the
    // false-alarm rate); an SE half its true size would cover about 74 %
    // and fail it.
    let mut covered = 0;
    for (name, accel_mg, gyro_dph) in [
        ("car", 10.0, 300.0),
        ("car", 10.0, 5400.0),
        ("quadcopter", 10.0, 6840.0),
    ] {
        let prep = prepared(name);
        let (mut scores, mut ses) = (Vec::new(), Vec::new());
        for seed in 1..=12 {
            let r = run_point(&prep, &spec(accel_mg, gyro_dph, 100, seed));
            assert_eq!(r.diverged_runs, 0);
            scores.push(r.score);
            ses.push(r.score_se.expect("100 runs, none diverged: a spread"));
        }
        let mean = scores.iter().sum::<f64>() / 12.0;
        let sd = (scores.iter().map(|s| (s - mean).powi(2)).sum::<f64>() / 11.0).sqrt();
        let se = ses.iter().sum::<f64>() / 12.0;
        eprintln!(
            "{name}: mean score {mean:.3}, SD over seeds {sd:.4}, mean jackknife SE {se:.4}, ratio {:.2}",
            sd / se
        );
        assert!(
            (0.45..=2.2).contains(&(sd / se)),
            "{name}: SD over seeds {sd} vs jackknife SE {se}"
        );
        covered += scores
            .iter()
            .zip(&ses)
            .filter(|(s, se)| {
                let (lo, hi) = imucheck::mc::score::score_interval(**s, Some(**se)).unwrap();
                lo <= mean && mean <= hi
            })
            .count();
    }
    eprintln!("the score's 95 % interval holds its point's 12-seed mean in {covered} of 36 cases");
    assert!(covered >= 28, "{covered} of 36 intervals hold the mean over seeds");
}
