//! YAML input with errors that name the file, line and field.
//!
//! serde-saphyr (maintained, panic-free, budgeted against alias bombs)
//! deserializes straight into typed structs with `deny_unknown_fields`;
//! duplicate keys are errors by default. Inputs over 1 MB are refused
//! before parsing.

use std::path::Path;

use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// Largest YAML input accepted (bytes).
/// Engineering choice (interface.md, input limits).
pub const MAX_YAML_BYTES: usize = 1024 * 1024;

/// Read and deserialize a YAML file.
pub fn read_yaml<T: DeserializeOwned>(path: &Path) -> Result<T> {
    parse_yaml(&read_text(path)?, path)
}

/// A YAML file's text: a regular file of at most [`MAX_YAML_BYTES`].
fn read_text(path: &Path) -> Result<String> {
    crate::error::read_bounded(path, MAX_YAML_BYTES as u64, "YAML inputs")
}

/// Refuse text over [`MAX_YAML_BYTES`].
fn check_size(text: &str, path: &Path) -> Result<()> {
    if text.len() > MAX_YAML_BYTES {
        return Err(Error::new(
            path,
            format!(
                "input is {} bytes; YAML inputs are limited to {MAX_YAML_BYTES}",
                text.len()
            ),
        ));
    }
    Ok(())
}

/// The parser's budget for imucheck's inputs: a datasheet or scenario
/// has tens of nodes, so 20,000 nodes and 1,000 aliases leave room for any
/// real file while an alias bomb is refused after a few milliseconds (the
/// library's defaults, 250,000 nodes, took over a second under the
/// fuzzer's instrumentation).
fn budget() -> Option<serde_saphyr::Budget> {
    serde_saphyr::budget! {
        max_nodes: 20_000,
        max_aliases: 1_000,
    }
}

/// Deserialize YAML text; `path` names the source in errors.
pub fn parse_yaml<T: DeserializeOwned>(text: &str, path: &Path) -> Result<T> {
    check_size(text, path)?;
    let options = serde_saphyr::options! {
        budget: budget(),
    };
    serde_saphyr::from_str_with_options::<T>(text, options).map_err(|e| yaml_error(e, path))
}

/// A YAML document as a tree with line numbers, for inputs validated by
/// hand (all errors at once, "did you mean", duplicate keys with both
/// lines) rather than by a derived struct that stops at the first.
#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Null,
    Bool(bool),
    Number(f64),
    Str(String),
    Seq(Vec<Spanned>),
    /// Entries in file order, duplicates kept.
    Map(Vec<(Spanned, Spanned)>),
}

/// A node and the 1-based line it starts on (0 if unknown).
#[derive(Clone, Debug, PartialEq)]
pub struct Spanned {
    pub node: Node,
    pub line: usize,
}

impl Node {
    /// A scalar as text (keys are compared and shown as text).
    pub fn text(&self) -> String {
        match self {
            Node::Null => "null".into(),
            Node::Bool(b) => b.to_string(),
            Node::Number(x) => crate::fmt::fmt_g(*x),
            Node::Str(s) => s.clone(),
            Node::Seq(_) => "a list".into(),
            Node::Map(_) => "a mapping".into(),
        }
    }
    /// What kind of value this is, for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Node::Null => "nothing (an empty value)",
            Node::Bool(_) => "a true/false value",
            Node::Number(_) => "a bare number",
            Node::Str(_) => "text",
            Node::Seq(_) => "a list",
            Node::Map(_) => "a mapping (sub-keys)",
        }
    }
}

impl<'de> serde::Deserialize<'de> for Spanned {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let s = serde_saphyr::Spanned::<Node>::deserialize(d)?;
        Ok(Spanned {
            node: s.value,
            line: s.referenced.line() as usize,
        })
    }
}

struct NodeVisitor;

impl<'de> serde::de::Visitor<'de> for NodeVisitor {
    type Value = Node;
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("a YAML value")
    }
    fn visit_bool<E>(self, v: bool) -> std::result::Result<Node, E> {
        Ok(Node::Bool(v))
    }
    fn visit_i64<E>(self, v: i64) -> std::result::Result<Node, E> {
        Ok(Node::Number(v as f64))
    }
    fn visit_u64<E>(self, v: u64) -> std::result::Result<Node, E> {
        Ok(Node::Number(v as f64))
    }
    fn visit_f64<E>(self, v: f64) -> std::result::Result<Node, E> {
        Ok(Node::Number(v))
    }
    fn visit_str<E>(self, v: &str) -> std::result::Result<Node, E> {
        Ok(Node::Str(v.to_string()))
    }
    fn visit_string<E>(self, v: String) -> std::result::Result<Node, E> {
        Ok(Node::Str(v))
    }
    fn visit_unit<E>(self) -> std::result::Result<Node, E> {
        Ok(Node::Null)
    }
    fn visit_none<E>(self) -> std::result::Result<Node, E> {
        Ok(Node::Null)
    }
    fn visit_some<D: serde::Deserializer<'de>>(self, d: D) -> std::result::Result<Node, D::Error> {
        serde::Deserialize::deserialize(d)
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Node, A::Error> {
        let mut v = Vec::new();
        while let Some(x) = seq.next_element::<Spanned>()? {
            v.push(x);
        }
        Ok(Node::Seq(v))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> std::result::Result<Node, A::Error> {
        let mut v = Vec::new();
        while let Some(k) = map.next_key::<Spanned>()? {
            let val = map.next_value::<Spanned>()?;
            v.push((k, val));
        }
        Ok(Node::Map(v))
    }
}

impl<'de> serde::Deserialize<'de> for Node {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        d.deserialize_any(NodeVisitor)
    }
}

/// Read a YAML file as a [`Spanned`] tree (size-limited like [`read_yaml`]).
pub fn read_tree(path: &Path) -> Result<Spanned> {
    parse_tree(&read_text(path)?, path)
}

/// Parse YAML text as a [`Spanned`] tree; duplicate keys are kept (the
/// caller names them with both lines).
pub fn parse_tree(text: &str, path: &Path) -> Result<Spanned> {
    check_size(text, path)?;
    let options = serde_saphyr::options! {
        duplicate_keys: serde_saphyr::DuplicateKeyPolicy::PassThrough,
        budget: budget(),
    };
    serde_saphyr::from_str_with_options::<Spanned>(text, options).map_err(|e| yaml_error(e, path))
}

/// A YAML syntax error as an [`Error`] with its line.
fn yaml_error(e: serde_saphyr::Error, path: &Path) -> Error {
    let plain = e.without_snippet().to_string();
    let mut msg = plain.trim_start_matches("error: ").to_string();
    if msg.starts_with("line ")
        && let Some((_, rest)) = msg.split_once(": ")
    {
        msg = rest.to_string();
    }
    if let Some(i) = msg.rfind(" at line ") {
        msg.truncate(i);
    }
    if msg.starts_with("budget breached") {
        // An alias bomb or a document too large once aliases are expanded.
        msg = "the document expands to too many YAML nodes (aliases are limited: an alias bomb?)".into();
    } else if let Some(rest) = msg.strip_prefix("duplicate mapping key") {
        // The library's advice (a policy option) is for programmers.
        let key = rest.split(", set ").next().unwrap_or("").trim_start_matches(':').trim();
        msg = if key.is_empty() {
            "a key is given twice in the same mapping (a duplicate key); keep one".into()
        } else {
            format!("`{key}` is given twice in the same mapping (a duplicate key); keep one")
        };
    }
    let mut err = Error::new(path, msg);
    if let Some(loc) = e.location() {
        err = err.at_line(loc.line() as usize);
    }
    err
}
