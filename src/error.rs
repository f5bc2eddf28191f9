//! The crate's error type: bad input, named by file, line and field.
//!
//! Every user-facing refusal is an [`Error`] whose message names the
//! offending file, where in it (line, field), what was found and what is
//! allowed. The binary maps every `Error` to exit status 2.

use std::fmt;
use std::path::{Path, PathBuf};

/// A refusal of user input, or an I/O failure on a named file.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    /// The file (or `<command line>`) the problem is in.
    pub file: PathBuf,
    /// 1-based line, where known.
    pub line: Option<usize>,
    /// The field or column, where known.
    pub field: Option<String>,
    /// What was found and what is allowed.
    pub message: String,
    /// Further problems found in the same input, in file order (a file's
    /// errors are reported at once, not one per run).
    pub also: Vec<Error>,
}

impl Error {
    pub fn new(file: impl AsRef<Path>, message: impl Into<String>) -> Self {
        Error {
            file: file.as_ref().to_path_buf(),
            line: None,
            field: None,
            message: message.into(),
            also: Vec::new(),
        }
    }
    /// All of `errors` as one (the first, then the others, each followed
    /// by those it carries: one flat list); None if empty.
    pub fn all(errors: Vec<Error>) -> Option<Error> {
        let mut flat = errors.into_iter().flat_map(|mut e| {
            let also = std::mem::take(&mut e.also);
            std::iter::once(e).chain(also)
        });
        let mut first = flat.next()?;
        first.also.extend(flat);
        Some(first)
    }
    /// This error and every one in `also`, in order.
    pub fn each(&self) -> impl Iterator<Item = &Error> {
        std::iter::once(self).chain(self.also.iter())
    }
    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }
    pub fn in_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
    /// A refusal of command-line option `flag`.
    pub fn flag(flag: &str, message: impl Into<String>) -> Self {
        Error::new("<command line>", message).in_field(flag)
    }
    /// An I/O error on `file`.
    pub fn io(file: impl AsRef<Path>, e: &std::io::Error) -> Self {
        Error::new(file, e.to_string())
    }
}

impl Error {
    /// This error alone on one line: file, line, field, message.
    pub fn headline(&self) -> String {
        let mut s = self.file.display().to_string();
        if let Some(line) = self.line {
            s.push_str(&format!(":{line}"));
        }
        if let Some(field) = &self.field {
            if field.starts_with("--") {
                s.push_str(&format!(": option `{field}`"));
            } else {
                s.push_str(&format!(": field `{field}`"));
            }
        }
        s.push_str(&format!(": {}", self.message));
        bounded_echo(&s)
    }
}

/// The most characters of the user's input one message quotes.
/// Engineering choice (interface.md, error messages): one terminal line.
pub const ECHO_CHARS: usize = 80;

/// A message made safe to print: every character that would not show
/// (controls but tab and newline, zero-width and bidi marks, soft hyphen,
/// byte-order mark) written as `\u{XXXX}`, and each quoted stretch (between
/// backticks) of more than [`ECHO_CHARS`] characters cut to that with an
/// ellipsis, so that no input puts more than a line of itself on stderr.
pub fn bounded_echo(s: &str) -> String {
    let mut out = String::with_capacity(s.len().min(4096));
    let mut quoted = false;
    let mut run = 0usize;
    for c in s.chars() {
        if c == '`' {
            if quoted && run > ECHO_CHARS {
                out.push_str("...");
            }
            quoted = !quoted;
            run = 0;
            out.push(c);
            continue;
        }
        if quoted {
            run += 1;
            if run > ECHO_CHARS {
                continue;
            }
        }
        if invisible(c) {
            out.push_str(&format!("\\u{{{:04x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    if quoted && run > ECHO_CHARS {
        out.push_str("...");
    }
    out
}

/// A character that prints as nothing (or moves the text): controls other
/// than tab and newline, and Unicode's format characters in common use.
fn invisible(c: char) -> bool {
    (c.is_control() && c != '\t' && c != '\n')
        || matches!(c, '\u{ad}' | '\u{200b}'..='\u{200f}' | '\u{2028}'..='\u{202e}' | '\u{2060}'..='\u{2064}' | '\u{2066}'..='\u{2069}' | '\u{feff}')
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.headline())?;
        for e in &self.also {
            write!(f, "\n{}", e.headline())?;
        }
        Ok(())
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// A file's text, read only if it is a regular file of at most `limit`
/// bytes (`what` names the kind in the message): a device or a pipe
/// (`/dev/zero`, `/dev/stdin`) would never end, and a size checked
/// before reading could grow while read, so at most `limit + 1` bytes are
/// ever read.
pub fn read_bounded(path: &Path, limit: u64, what: &str) -> Result<String> {
    use std::io::Read;
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, &e))?;
    if !meta.is_file() {
        return Err(Error::new(path, format!("not a regular file; {what} must be files")));
    }
    let too_big = |n: u64| Error::new(path, format!("file is {n} bytes; {what} are limited to {limit}"));
    if meta.len() > limit {
        return Err(too_big(meta.len()));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(|e| Error::io(path, &e))?
        .take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(path, &e))?;
    if bytes.len() as u64 > limit {
        return Err(too_big(bytes.len() as u64));
    }
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line_start = b[..at].iter().rposition(|&c| c == b'\n').map_or(0, |i| i + 1);
        let column = String::from_utf8_lossy(&b[line_start..at]).chars().count() + 1;
        Error::new(
            path,
            format!(
                "byte {at} (0x{:02x}, column {column}) is not UTF-8: {what} are UTF-8 text",
                b[at]
            ),
        )
        .at_line(b[..at].iter().filter(|&&c| c == b'\n').count() + 1)
    })
}
