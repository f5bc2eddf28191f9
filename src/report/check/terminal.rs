//! The terminal report: the results table, then per sensor its headline,
//! advice, plan and notes, prose wrapped at the tables' width.

use super::Renderer;
use super::lines::wrap;
use super::view::{CheckView, TableView};
use crate::error::Result;
use crate::report::{PIPE_WIDTH, text_table};

pub struct Terminal;

/// A table on the terminal (its first `n` columns).
fn table<const N: usize>(t: &TableView<N>, n: usize) -> String {
    let mut out = text_table();
    out.set_header(t.header[..n].to_vec());
    for row in &t.rows {
        out.add_row(row[..n].to_vec());
    }
    format!("{out}\n")
}

impl Renderer for Terminal {
    fn render(&self, v: &CheckView) -> Result<String> {
        let mut out = String::new();
        // Prose wraps at the tables' width, continuation lines indented.
        let width = usize::from(text_table().width().unwrap_or(PIPE_WIDTH));
        let para = |text: &str, first: &str, rest: &str| format!("{}\n", wrap(&format!("{first}{text}"), width, rest));
        for l in &v.header {
            out.push_str(&para(l, "", "  "));
        }
        let mut t = text_table();
        let mut header = vec![
            "sensor",
            "array",
            "profile",
            "verdict",
            "score (95 %)",
            "runs",
            "limiting state",
        ];
        if v.any_typical {
            header.push("at typical values of the figures left out");
        }
        t.set_header(header);
        for r in &v.results {
            let mut row = vec![
                r.sensor.clone(),
                r.array.clone(),
                r.profile.clone(),
                r.verdict.clone(),
                r.score.clone(),
                r.runs.clone(),
                r.state.clone(),
            ];
            row.extend(r.typical.clone());
            t.add_row(row);
        }
        out.push_str(&t.to_string());
        out.push('\n');
        for s in &v.sensors {
            out.push('\n');
            out.push_str(&para(&format!("{}: {}", s.title, s.headline), "", "  "));
            for l in &s.retuning {
                out.push_str(&para(l, "  ", "    "));
            }
            if !s.only_if.is_empty() {
                out.push_str(if s.only_if_without_retuning {
                    "  without that retuning, it passes only if:\n"
                } else {
                    "  it passes only if:\n"
                });
                for l in &s.only_if {
                    out.push_str(&para(l, "    ", "      "));
                }
            }
            if let Some(a) = &s.advice {
                out.push_str(&table(a, 4));
            }
            if let Some(plan) = &s.plan {
                out.push_str(&para(&plan.intro, "", "  "));
                out.push_str(&table(plan, 4));
                if let Some(l) = &s.limiting_state {
                    out.push_str(&para(l, "", "  "));
                }
            }
            for l in [&s.no_plan, &s.array_line].into_iter().flatten() {
                out.push_str(&para(l, "", "  "));
            }
            if let Some(f) = &s.filters {
                out.push_str(&para(&f.intro, "", "  "));
                out.push_str(&table(f, 4));
            }
            if let Some(plan) = &s.typical_plan {
                out.push_str(&para(&plan.intro, "", "  "));
                out.push_str(&table(plan, 4));
            }
            if let Some(l) = &s.no_typical_plan {
                out.push_str(&para(l, "", "  "));
            }
            if let Some(l) = &s.confirmation {
                out.push_str(&para(l, "  ", "    "));
            }
            for line in &s.assumptions {
                out.push_str(&para(line, "  assumption: ", "    "));
            }
        }
        Ok(out)
    }
}
