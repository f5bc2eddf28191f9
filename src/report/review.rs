//! The figures of the review report (`--format html`), per sensor and
//! array: where it sits on each profile's pass/fail map (figure 16's
//! slice through its own figures, its arrays marked), what each remedy's
//! search saw (score against the figure along the rungs measured), and
//! how the limiting state's error grew against the filter's sigma in the
//! run each verdict rests on (its `simulate` re-run).

use super::boundary_plot::{Marker, coords_of, slice_svg};
use super::ladder_plot::{Ladder, ladder_svg};
use crate::advisor::judge::{Entry, Rung, ladder};
use crate::advisor::{PlanStep, SensorReport, plan_point};
use crate::boundary::lookup::Table;
use crate::fmt::{fmt_g, sig2_down, sig3};
use crate::mc::montecarlo::PointResult;
use crate::mc::parameter::Parameter;
use crate::mc::point::ErrorSds;

/// How to read the maps.
pub const MAP_KEY: &str = "Green passes, red fails, yellow is where the table is unsure (near 2, or its corners disagree: a fresh Monte Carlo answers there in --mode auto), grey is not computed. Each marker is this sensor at one array size (circle 1, square 4, diamond 64), ringed by the table's verdict at all its own figures, and hollow where it lies off the plot; the map is the slice through this array's own figures, so the other sizes' markers sit on a slice not theirs. The verdict table above is the one to quote.";

/// How to read the ladders of limits and margins.
pub const LADDER_KEY: &str = "What each search saw, the other figures as they are: a mark per rung and profile, its bar the score's 95 % interval, filled where it is a verdict, open where it is a search step's answer (the table's best guess where it is unsure), a cross where a run diverged. The limit offered is the rung that held at the confirmation seeds, which may lie below the edge the search found at the report's seed.";

/// How to read the plan's ladders.
pub const PLAN_KEY: &str = "The rungs the plan's search measured along one target with the plan's other targets held (it moves several figures at once, so few of its points lie on one figure's line): marked as above.";

/// How to read the traces.
pub const TRACE_KEY: &str = "The run each verdict rests on, as its re-run command below computes it: the limiting state's RMSE over the runs against twice the filter's mean sigma; a profile fails where the RMSE is above the 2-sigma line for more than 5 % of the epochs (the score, the 95th percentile of RMSE/sigma, above 2).";

/// One figure: an SVG document with its title, its text alternative and
/// a caption saying what it shows.
pub struct Figure {
    pub title: String,
    pub alt: String,
    pub caption: String,
    pub svg: String,
}

/// The figures of one sensor at one array size.
#[derive(Default)]
pub struct SensorFigures {
    /// A pass/fail map per profile with a boundary table.
    pub slices: Vec<Figure>,
    /// A ladder per limit or margin searched.
    pub limits: Vec<Figure>,
    /// A ladder per plan target.
    pub plan: Vec<Figure>,
    /// The limiting state over time, per profile.
    pub traces: Vec<Figure>,
    /// What could not be drawn, and why.
    pub notes: Vec<String>,
}

/// The figures of a whole report, in the reports' order.
pub struct ReviewFigures {
    pub sensors: Vec<SensorFigures>,
}

/// What the figures are drawn from.
pub struct Sources<'a> {
    /// The boundary tables at hand, by profile.
    pub tables: Vec<&'a Table>,
    /// Every answer the searches were given ([`crate::advisor::Ledger`]).
    pub entries: &'a [Entry],
    /// The Monte Carlo point a report's `simulate` re-run computes: the
    /// profile, the SDs, the runs.
    pub point: &'a (dyn Fn(&str, &ErrorSds, usize) -> Option<PointResult> + Sync),
}

impl ReviewFigures {
    pub fn build(reports: &[SensorReport], src: &Sources) -> ReviewFigures {
        ReviewFigures {
            sensors: reports.iter().map(|r| sensor_figures(r, reports, src)).collect(),
        }
    }
}

fn sensor_figures(r: &SensorReport, all: &[SensorReport], src: &Sources) -> SensorFigures {
    let mut f = SensorFigures::default();
    let who = format!("{} x{}", r.sheet.name, r.array);
    // The maps: this sensor at every array size checked.
    let markers: Vec<Marker> = all
        .iter()
        .filter(|o| o.sheet.name == r.sheet.name && o.sheet.file == r.sheet.file)
        .map(|o| Marker {
            label: format!("{} x{}", o.sheet.name, o.array),
            colour: 0,
            array: o.array,
            sds: o.sds(),
        })
        .collect();
    let own = coords_of(&r.sds());
    for (profile, j) in &r.results {
        let Some(table) = src.tables.iter().find(|t| &t.spec.profile == profile) else {
            f.notes.push(format!(
                "{profile}: no pass/fail map: no boundary table was built for this motion with these verdicts' runs, seed, tuning and filter"
            ));
            continue;
        };
        let title = format!("{profile}: the boundary table's pass/fail map through {who}'s own figures");
        f.slices.push(Figure {
            alt: format!(
                "Pass/fail regions of the {profile} table over accelerometer bias (x, mg) and gyro bias (y, deg/h), the other figures at {who}'s own; {who} is marked at {} mg and {} deg/h (its average's); the report's verdict there is {} (score {}).",
                fmt_g(sig3(own[4])),
                fmt_g(sig3(own[5])),
                j.decision().name(),
                crate::report::score_text(j.score, j.diverged_runs)
            ),
            caption: format!(
                "The report's verdict here: {} (score {}, {}).",
                j.decision().name(),
                crate::report::score_text(j.score, j.diverged_runs),
                j.method.name()
            ),
            svg: slice_svg(table, 4, 5, &own, &markers, &title),
            title,
        });
    }
    let profiles: Vec<String> = r.results.iter().map(|(p, _)| p.clone()).collect();
    let base = r.sds();
    for a in &r.advice {
        let rungs = ladder(src.entries, &base, a.parameter);
        let (unit, _) = a.parameter.unit();
        let per = |v: f64| v * f64::from(r.array).sqrt();
        let offered_as = if r.pass() { "margin" } else { "limit" };
        f.limits.push(ladder_figure(
            r,
            &who,
            a.parameter,
            unit,
            LadderAt {
                through: per(a.current),
                current: per(a.current),
                offered: a.limit.map(per),
                offered_as,
                what: if r.pass() {
                    "its margin's search (the figure grown, the others as they are)"
                } else {
                    "its limit's search (the figure reduced, the others as they are)"
                },
            },
            &profiles,
            &rungs,
        ));
    }
    if let Some(plan) = &r.plan {
        f.plan = plan_figures(r, &who, plan, &profiles, src);
    }
    for (profile, j) in &r.results {
        match (src.point)(profile, &base, j.runs) {
            Some(p) => f.traces.push(trace_figure(&who, &p)),
            None => f.notes.push(format!("{profile}: its run could not be simulated here")),
        }
    }
    f
}

/// Where a ladder runs and what is marked on it (per sensor, display
/// unit).
struct LadderAt<'a> {
    through: f64,
    current: f64,
    offered: Option<f64>,
    offered_as: &'a str,
    what: &'a str,
}

fn ladder_figure(
    r: &SensorReport,
    who: &str,
    param: Parameter,
    unit: &str,
    at: LadderAt,
    profiles: &[String],
    rungs: &[Rung],
) -> Figure {
    let words = param.words();
    let offered = at.offered.map_or_else(
        || format!("no {} offered", at.offered_as),
        |v| format!("{} {} {unit}", at.offered_as, fmt_g(sig2_down(v))),
    );
    let passing = rungs.iter().filter(|x| x.judgement.pass).count();
    Figure {
        title: format!("{who}: {words}, as {} saw it", at.what),
        alt: format!(
            "Score on each profile ({}) against {words} per sensor in {unit}, log-log, at the {} rungs {} measured, {passing} passing; the pass line at 2; now {} {unit}; {offered}.",
            profiles.join(", "),
            rungs.len(),
            at.what,
            fmt_g(sig3(at.current))
        ),
        caption: format!(
            "{} rungs, {passing} passing; {offered}{}.",
            rungs.len(),
            if r.array > 1 {
                "; values per sensor of the array"
            } else {
                ""
            }
        ),
        svg: ladder_svg(&Ladder {
            figure: words,
            unit,
            through: at.through,
            current: at.current,
            offered: at.offered,
            offered_as: at.offered_as,
            profiles,
            rungs,
        }),
    }
}

/// A ladder per plan step that pre-calibrates something, through the
/// plan's point.
fn plan_figures(r: &SensorReport, who: &str, plan: &[PlanStep], profiles: &[String], src: &Sources) -> Vec<Figure> {
    let point = plan_point(&r.sds(), plan);
    let per = |v: f64| v * f64::from(r.array).sqrt();
    plan.iter()
        .filter(|s| s.factor > 1.0)
        .filter_map(|s| {
            let rungs = ladder(src.entries, &point, s.parameter);
            if rungs.is_empty() {
                return None;
            }
            let (unit, _) = s.parameter.unit();
            Some(ladder_figure(
                r,
                who,
                s.parameter,
                unit,
                LadderAt {
                    through: per(s.target),
                    current: per(s.current),
                    offered: Some(per(s.target)),
                    offered_as: "target",
                    what: "the plan's search (this figure moved, the other targets held)",
                },
                profiles,
                &rungs,
            ))
        })
        .collect()
}

fn trace_figure(who: &str, p: &PointResult) -> Figure {
    let end = p.times.last().copied().unwrap_or(0.0);
    Figure {
        title: format!("{who} on {}: the limiting state over time", p.profile),
        alt: format!(
            "RMSE of the {} error over {} runs (seed {}) and twice the filter's mean sigma, against time over {} s of the {} motion; score {} ({}), {:.1} % of epochs above 2 sigma.",
            p.worst.name,
            p.runs,
            p.seed,
            fmt_g(end.round()),
            p.profile,
            crate::report::score_text(p.score, p.diverged_runs),
            crate::report::verdict(p.pass),
            100.0 * p.worst.exceed_fraction
        ),
        caption: format!(
            "{} runs, seed {}: score {} ({}).",
            p.runs,
            p.seed,
            crate::report::score_text(p.score, p.diverged_runs),
            crate::report::verdict(p.pass)
        ),
        svg: super::trace_plot::point_svg(p),
    }
}
