//! What a table says in numbers: coverage, pass fraction along each axis,
//! and the study's headline figures (the largest passing gyro-bias SD for
//! each accel-bias SD at tactical higher-order errors and the least
//! noises).

use super::lookup::Table;

/// Pass fraction of the computed points at each value of one axis.
#[derive(Clone, Debug, PartialEq)]
pub struct Slice {
    pub axis: &'static str,
    /// (value, computed points, passing points).
    pub values: Vec<(f64, usize, usize)>,
}

/// A table's summary.
#[derive(Clone, Debug, PartialEq)]
pub struct Summary {
    pub computed: usize,
    pub total: usize,
    pub passing: usize,
    pub diverged: usize,
    pub slices: Vec<Slice>,
    /// Per accel-bias value (mg): the largest gyro bias (deg/h) that passes
    /// at tactical levels and the least noises: the top passing grid value,
    /// or the last passing rung of its refined edge (smaller ones need not
    /// all pass: at tiny biases the filter's bias random walks shrink with
    /// them); None if none passes or one is not computed.
    pub headline: Vec<(f64, Option<f64>)>,
}

pub fn summarize(t: &Table) -> Summary {
    let g = &t.spec.grid;
    let mut slices: Vec<Slice> = g
        .axes
        .iter()
        .map(|a| Slice {
            axis: a.name,
            values: a.values.iter().map(|&v| (v, 0, 0)).collect(),
        })
        .collect();
    let (mut computed, mut passing, mut diverged) = (0, 0, 0);
    for row in t.computed() {
        computed += 1;
        passing += usize::from(row.pass());
        diverged += usize::from(row.diverged_runs > 0);
        let c = g.coords(row.index);
        for (s, &ci) in slices.iter_mut().zip(&c) {
            s.values[ci].1 += 1;
            s.values[ci].2 += usize::from(row.pass());
        }
    }
    let headline = (0..g.axes[4].values.len())
        .map(|ia| {
            let rows: Option<Vec<&super::table::Row>> = (0..g.axes[5].values.len())
                .map(|ig| t.row(g.index(&[0, 0, 0, 0, ia, ig])))
                .collect();
            let best = rows.and_then(|rows| {
                let top = rows.iter().rposition(|r| r.pass())?;
                let lower = g.index(&[0, 0, 0, 0, ia, top]);
                Some(t.edge(lower).map_or(g.axes[5].values[top], |(last, _)| last))
            });
            (g.axes[4].values[ia], best)
        })
        .collect();
    Summary {
        computed,
        total: g.len(),
        passing,
        diverged,
        slices,
        headline,
    }
}
