//! Rendering of results for people and for tools: tables, Markdown, JSON
//! and YAML. The simulation and the advisor hand over values; only this
//! layer formats text.

pub mod check;
pub mod point;

pub fn verdict(pass: bool) -> &'static str {
    if pass { "pass" } else { "fail" }
}

pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Four significant digits, plain where readable.
pub fn g(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-3..5).contains(&mag) {
        return format!("{v:.3e}");
    }
    let decimals = (3 - mag).max(0) as usize;
    let t = format!("{v:.decimals$}");
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}
