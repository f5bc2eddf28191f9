//! The datasheet file (docs/interface.md, "The datasheet file"): an
//! IMU described as its datasheet prints it, values with units, converted
//! here (once) to the SDs of a Monte Carlo point.
//!
//! In stages, one file each: [`schema`] (the keys, their synonyms, example
//! values and physical limits), `reader` (one value checked: a figure
//! with its unit, a ratio, sigma, the array), `sections` (the file's
//! structure: its sections and which bias figure stands for the turn-on
//! bias), [`convert`] (the figures as read to 1-sigma SDs, the figures
//! left out and what is assumed for them) and [`grade`] (the grade policy
//! that sets the typical values of figures left out).
//!
//! A '±' figure is `sigma` SDs (1 unless the datasheet says otherwise);
//! noise densities are RMS figures and are not divided. Figures the
//! datasheet does not give (scale factor, cross-axis, g-sensitivity) may be
//! left out: they are then judged twice, at the tactical-grade value of
//! method.md §3 (the most favourable) and at a typical value for the
//! sensor's grade ([`Grade`]), and the report says which verdict holds
//! where.
//!
//! The file is read as a tree and checked field by field, so that every
//! problem in it is reported at once, in file order, each with its line,
//! the field as written, what was found and how to fix it.

pub mod convert;
pub mod grade;
mod reader;
pub mod schema;
mod sections;
mod sheet;

use std::path::Path;

pub use grade::Grade;
pub use schema::{MAX_ARRAY, beyond_physical, physical_limit};
pub use sheet::{Datasheet, LeftOut, Missing, Written};

use crate::error::Result;

impl Datasheet {
    /// Read and validate a datasheet file.
    pub fn read(path: &Path) -> Result<Datasheet> {
        let tree = crate::yaml::read_tree(path)?;
        Datasheet::from_tree(&tree, path)
    }

    /// Parse and validate datasheet text; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Datasheet> {
        let tree = crate::yaml::parse_tree(text, path)?;
        Datasheet::from_tree(&tree, path)
    }

    fn from_tree(tree: &crate::yaml::Spanned, path: &Path) -> Result<Datasheet> {
        let figures = sections::read_figures(tree, path)?;
        Ok(convert::to_datasheet(figures, path))
    }
}
