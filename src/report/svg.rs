//! The SVG both figure writers share (the boundary slice and a point's
//! trace): a document written as plain text, line by line, with no font
//! or graphics library, its text escaped once here.

use std::fmt::Write as _;

/// Text escaped for SVG or HTML character data and (double-quoted)
/// attribute values.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The plot area of a figure, in SVG user units: its top-left corner and
/// size.
#[derive(Clone, Copy, Debug)]
pub struct Area {
    pub left: f64,
    pub top: f64,
    pub width: f64,
    pub height: f64,
}

impl Area {
    pub fn right(&self) -> f64 {
        self.left + self.width
    }

    pub fn bottom(&self) -> f64 {
        self.top + self.height
    }
}

/// An SVG document being written.
pub struct Svg {
    s: String,
}

impl Svg {
    /// A `w` x `h` document in sans-serif 13, `background` (the element
    /// that paints it, as the figure writes it) first.
    pub fn new(w: f64, h: f64, background: &str) -> Svg {
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
        );
        let _ = writeln!(s, "{background}");
        Svg { s }
    }

    /// One element, as written (its text already escaped).
    pub fn line(&mut self, element: impl std::fmt::Display) {
        let _ = writeln!(self.s, "{element}");
    }

    /// The document, closed.
    pub fn finish(mut self) -> String {
        self.s.push_str("</svg>\n");
        self.s
    }
}

/// Refuse a plot path before any simulation: an `.svg` file in a folder
/// that exists (the plot is SVG, whatever the name says).
pub fn check_plot_path(flag: &str, path: &std::path::Path) -> crate::error::Result<()> {
    use crate::error::Error;
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_lowercase);
    if ext.as_deref() != Some("svg") {
        return Err(Error::flag(
            flag,
            format!(
                "`{}`: the plot is written as SVG; give a name ending in .svg",
                path.display()
            ),
        ));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        return Err(Error::flag(
            flag,
            format!("`{}`: the folder `{}` does not exist", path.display(), parent.display()),
        ));
    }
    if path.is_dir() {
        return Err(Error::flag(
            flag,
            format!("`{}` is a folder; give a file name", path.display()),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_in_text_is_escaped() {
        assert_eq!(esc("a < b & c > d"), "a &lt; b &amp; c &gt; d");
        assert_eq!(esc(r#"the "best" one"#), "the &quot;best&quot; one");
    }

    #[test]
    fn a_document_is_opened_and_closed_once() {
        let mut s = Svg::new(10.0, 20.0, r#"<rect width="10" height="20" fill="white"/>"#);
        s.line("<circle/>");
        let text = s.finish();
        assert!(
            text.starts_with(r#"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="20" viewBox="0 0 10 20""#)
        );
        assert_eq!(text.matches("<svg").count(), 1);
        assert!(text.ends_with("<circle/>\n</svg>\n"));
    }
}
