//! The reports of `imucheck check`: terminal table, Markdown for a design
//! review, JSON and YAML (interface.md), and the HTML review page, all
//! rendered from the advisor's [`SensorReport`] values.
//!
//! As hyperfine exports: a view model ([`view::CheckView`]) is built once
//! from the reports (values in the units the datasheet wrote, rounded as
//! printed, every cell and sentence with its flags), and one [`Renderer`]
//! per format lays it out: [`terminal`], [`markdown`], [`json`] (JSON and
//! YAML, the only place with serde structs). A new format is a new
//! renderer over the same view.
//!
//! What a reader needs to not misread a verdict is in every format: how it
//! was made (tool version, runs, seed, mode, profiles, filter tuning), what
//! the score means, its spread, whether it is marginal, what was assumed
//! and how the verdict changes at typical values of what was assumed.
//! Limits and targets are printed to two significant digits (the searches
//! resolve 10 %) and rounded down (towards passing); values per sensor, in
//! the unit the datasheet used.

pub mod cost;
mod filters;
pub mod html;
pub mod json;
mod lines;
pub mod markdown;
mod notes;
mod run_info;
pub mod terminal;
pub mod view;
mod written;

use crate::advisor::SensorReport;
use crate::error::Result;
pub use cost::Cost;
pub use run_info::{MotionInfo, RunInfo};
pub use view::{CheckView, Renderer};

/// The renderer of a `--format`.
pub fn renderer(format: crate::report::ReportFormat) -> &'static dyn Renderer {
    use crate::report::ReportFormat as F;
    match format {
        F::Table => &terminal::Terminal,
        F::Markdown => &markdown::Markdown,
        F::Json => &json::Json,
        F::Yaml => &json::Yaml,
        F::Html => &html::Html,
    }
}

/// The report of `reports` in `format`; the HTML page with `figures`
/// where given.
pub fn render(
    format: crate::report::ReportFormat,
    reports: &[SensorReport],
    info: &RunInfo,
    figures: Option<&crate::report::review::ReviewFigures>,
) -> Result<String> {
    let view = CheckView::new(reports, info);
    match (format, figures) {
        (crate::report::ReportFormat::Html, Some(f)) => Ok(html::page(&view, Some(f))),
        _ => renderer(format).render(&view),
    }
}
