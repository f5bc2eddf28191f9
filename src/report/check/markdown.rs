//! The design-review report (Markdown): how the verdicts were made, the
//! results table, then per sensor its figures as read, headline, advice,
//! plans, confirmation, assumptions and the commands that re-run each
//! result; prose wrapped at 100 columns.

use super::Renderer;
use super::lines::wrap;
use super::view::{CheckView, RESULT_COLUMNS, TYPICAL_COLUMN, TableView};
use crate::error::Result;

pub struct Markdown;

/// interface.md (reports wrap at 100 columns).
const WIDTH: usize = 100;

/// A Markdown table's header, rule and rows.
fn table<const N: usize>(t: &TableView<N>) -> String {
    let mut out = format!("| {} |\n|{}\n", t.header.join(" | "), "---|".repeat(N));
    for row in &t.rows {
        out.push_str(&format!("| {} |\n", row.join(" | ")));
    }
    out
}

/// A table under its introduction, set off by a blank line.
fn introduced<const N: usize>(t: &TableView<N>) -> String {
    format!("\n{}\n\n{}", wrap(&t.intro, WIDTH, ""), table(t))
}

/// A paragraph set off by blank lines.
fn block(text: &str) -> String {
    format!("\n{}\n", wrap(text, WIDTH, ""))
}

impl Renderer for Markdown {
    fn render(&self, v: &CheckView) -> Result<String> {
        let mut out = String::from("# imucheck: in-run calibration verdicts\n\n");
        out.push_str(&wrap(
            "Method: Martin, Groves & Newman, NAVIGATION 63(2) 2016, on Groves' loosely-coupled INS/GNSS filter (docs/method.md in the imucheck repository).",
            WIDTH,
            "",
        ));
        out.push_str("\n\n");
        for l in &v.header {
            out.push_str(&wrap(&format!("- {l}"), WIDTH, "  "));
            out.push('\n');
        }
        let columns: Vec<&str> = RESULT_COLUMNS
            .into_iter()
            .chain(v.any_typical.then_some(TYPICAL_COLUMN))
            .collect();
        out.push_str(&format!(
            "\n| {} |\n|{}\n",
            columns.join(" | "),
            "---|".repeat(columns.len())
        ));
        for r in &v.results {
            out.push_str(&format!("| {} |", r.cells().join(" | ")));
            if let Some(t) = &r.typical {
                out.push_str(&format!(" {t} |"));
            }
            out.push('\n');
        }
        for s in &v.sensors {
            out.push_str(&format!("\n## {}: {}\n\n", s.title, s.headline));
            out.push_str(&wrap(&format!("Source: {}", s.source), WIDTH, ""));
            out.push_str("\n\n");
            if let Some(l) = &s.headline_basis {
                out.push_str(&wrap(l, WIDTH, ""));
                out.push_str("\n\n");
            }
            out.push_str(&format!(
                "{}\n\n| figure | 1σ as used | given or assumed |\n|---|---|---|\n",
                s.figures_intro
            ));
            for row in &s.figures {
                out.push_str(&format!("| {} |\n", row.join(" | ")));
            }
            out.push('\n');
            if let Some(l) = &s.array_note {
                out.push_str(&wrap(l, WIDTH, ""));
                out.push_str("\n\n");
            }
            if !s.retuning.is_empty() {
                for l in &s.retuning {
                    out.push_str(&wrap(&format!("- {l}"), WIDTH, "  "));
                    out.push('\n');
                }
                out.push('\n');
            }
            if !s.only_if.is_empty() {
                out.push_str(if s.only_if_without_retuning {
                    "Without that retuning it passes only if (each measured by the test named):\n\n"
                } else {
                    "It passes only if (each measured by the test named):\n\n"
                });
                for (l, how) in s.only_if.iter().zip(&s.only_if_how) {
                    out.push_str(&wrap(&format!("- {l}; measured by {how}"), WIDTH, "  "));
                    out.push('\n');
                }
                out.push('\n');
            }
            if let Some(a) = &s.advice {
                out.push_str(&table(a));
            }
            if let Some(plan) = &s.plan {
                out.push_str(&introduced(plan));
                if let Some(l) = &s.limiting_state {
                    out.push_str(&block(l));
                }
            }
            for l in [&s.no_plan, &s.array_line].into_iter().flatten() {
                out.push_str(&block(l));
            }
            if let Some(f) = &s.filters {
                out.push_str(&introduced(f));
            }
            if let Some(plan) = &s.typical_plan {
                out.push_str(&introduced(plan));
            }
            if let Some(l) = &s.no_typical_plan {
                out.push_str(&block(l));
            }
            if let Some(l) = &s.confirmation {
                out.push_str(&block(&format!("{}{}", l[..1].to_uppercase(), &l[1..])));
            }
            out.push_str("\nAssumptions and notes:\n");
            for line in &s.assumptions {
                out.push_str(&wrap(&format!("- {line}"), WIDTH, "  "));
                out.push('\n');
            }
            out.push_str("\nRe-run each result bit for bit:\n\n```sh\n");
            for c in &s.reruns {
                out.push_str(c);
                out.push('\n');
            }
            out.push_str("```\n");
        }
        out.push('\n');
        out.push_str(&wrap(v.caveats, WIDTH, ""));
        out.push('\n');
        Ok(out)
    }
}
