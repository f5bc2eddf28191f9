//! How a point's runs are grouped into lockstep lanes for the threads:
//! the widths measured cheapest per run, and the grouping that finishes
//! soonest on the threads there are. A run's numbers do not depend on its
//! group (tests/it/montecarlo.rs), so the grouping is free to choose.

use crate::sim::kf_terms::FilterVariant;

/// The widest lockstep group (see [`crate::sim::lanes`]): sixteen runs,
/// two AVX-512 registers per quantity, so that two independent chains of
/// arithmetic overlap (measured 5-10 % faster per run than eight).
pub const LANES: usize = 16;

/// Cost per run of a lockstep group by width (16, 8, 4, 1 lanes), in
/// ms: measured (benches/README.md, `cargo bench` on 2026-12-17:
/// `mc_runs_car_lanes/16`, `/8`, `/4`, `mc_run_car`). Only their ratios
/// matter: they choose the grouping in [`lane_groups`].
pub const LANE_COST: [(usize, f64); 4] = [(LANES, 0.63), (8, 0.70), (4, 1.24), (1, 2.11)];

/// The richer filters' cost per run by width (8, 4, 1 lanes), in ms:
/// measured side by side (`cargo bench` on 2026-12-17,
/// `mc_runs_car_variant_lanes/8`, `/4` and `mc_run_car_variant`). Their
/// groups are at most eight wide: sixteen lanes cost the same per run
/// (1.02, 1.58, 2.31 ms) with twice the memory (`full`'s P alone is 226 KB
/// at 16 lanes).
#[allow(clippy::approx_constant)] // 3.14 ms is a measurement, not pi
pub const VARIANT_LANE_COST: [(FilterVariant, [(usize, f64); 3]); 3] = [
    (FilterVariant::Sf, [(8, 1.04), (4, 1.44), (1, 3.14)]),
    (FilterVariant::Sfc, [(8, 1.74), (4, 1.99), (1, 3.99)]),
    (FilterVariant::Full, [(8, 2.29), (4, 2.64), (1, 5.39)]),
];

/// The widths a filter's runs are grouped in, widest first, with their
/// cost per run ([`LANE_COST`], [`VARIANT_LANE_COST`]).
fn lane_cost(filter: FilterVariant) -> &'static [(usize, f64)] {
    VARIANT_LANE_COST
        .iter()
        .find(|(f, _)| *f == filter)
        .map_or(&LANE_COST[..], |(_, c)| &c[..])
}

/// [`lane_groups_for`] the basic filter.
pub fn lane_groups(runs: usize, threads: usize) -> Vec<(usize, usize)> {
    lane_groups_for(runs, threads, FilterVariant::Basic)
}

/// The lockstep groups of `runs` runs of `filter` on `threads` threads, in
/// run order: (first run, width). For each widest width (for the basic
/// filter 16, 8 or 4; for a richer one 8 or 4), groups of it and narrower
/// ones for the remainder; of those, the grouping whose groups, dealt
/// longest first to the least loaded thread, finish first at the
/// filter's cost per width ([`LANE_COST`], [`VARIANT_LANE_COST`]; ties to
/// the wider). A 100-run point of the basic filter on two threads: six
/// groups of 16 and one of 4 (measured 9 % faster than twelve of 8); the
/// small batches of runs that adapt (`mc::sequential`): 16 runs two of 8,
/// 32 two of 16, 36 (64 to 100) 16 + 16 + 4, where four-lane groups would
/// cost twice as much a run. Any grouping gives every run the same
/// numbers (tested), and runs are aggregated in run order, so the thread
/// count changes nothing in the results.
pub fn lane_groups_for(runs: usize, threads: usize, filter: FilterVariant) -> Vec<(usize, usize)> {
    let table = lane_cost(filter);
    let threads = threads.max(1);
    let grouping = |widest: usize| {
        let mut groups = Vec::new();
        let mut first = 0;
        for &(width, _) in table {
            if width > widest {
                continue;
            }
            while runs - first >= width {
                groups.push((first, width));
                first += width;
            }
        }
        groups
    };
    let cost = |width: usize| table.iter().find(|(w, _)| *w == width).map_or(f64::INFINITY, |c| c.1) * width as f64;
    // Longest first to the least loaded thread (groups are already longest first).
    let makespan = |groups: &[(usize, usize)]| {
        let mut load = vec![0.0f64; threads];
        for &(_, w) in groups {
            let least = (0..threads).min_by(|&a, &b| load[a].total_cmp(&load[b])).unwrap_or(0);
            load[least] += cost(w);
        }
        load.into_iter().fold(0.0, f64::max)
    };
    let mut best = grouping(table[0].0);
    let mut best_time = makespan(&best);
    for &(widest, _) in &table[1..] {
        if widest == 1 {
            continue;
        }
        let g = grouping(widest);
        let t = makespan(&g);
        if t < best_time {
            (best, best_time) = (g, t);
        }
    }
    best
}
