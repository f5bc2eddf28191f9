//! The layers of `src/` (docs/architecture.md), kept by a test rather than
//! by convention: a module imports only modules of a lower layer or of its
//! own folder, no file reaches itself again through the imports of others
//! (a circle within a folder or across folders), and each file's unit-test
//! module comes last.
//!
//! Why a test and not a Cargo workspace whose crates are the layers: the
//! project is one crate by the user's choice (library and binary). (A
//! second, unmeasured reason: the lockstep kernels are generic and would
//! still inline across crates, but the non-generic helpers the hot loop
//! calls would need `#[inline]` to, in the test profile without LTO.) The
//! test reads
//! every production line of `src/` (comments, strings and the trailing
//! `#[cfg(test)]` module left out), resolves each `crate::` and `super::`
//! path to the file it names, and fails with the file, the line and the
//! import that breaks a rule.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first; a module may import from its own layer's
/// module and from any lower layer, never from a higher one or from
/// another module of its own layer.
const LAYERS: [&[&str]; 11] = [
    &["error", "fmt"],
    &["sim"],
    &["units", "yaml", "files"],
    &["motion"],
    &["mc"],
    &["datasheet"],
    &["boundary"],
    &["advisor"],
    &["report"],
    &["cli"],
    // Test hooks over every parser (doc-hidden): the top.
    &["fuzzing"],
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file below `src/`: `advisor/search.rs` ->
/// [advisor, search]; `advisor/mod.rs` -> [advisor]; `lib.rs` -> [].
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" && stem != "main" {
        parts.push(stem.to_owned());
    }
    parts
}

/// The text with comments, string and char literals blanked (newlines
/// kept, so line numbers hold) and everything from the unit-test module
/// (`#[cfg(test)]` then `mod`) on dropped: it sits at the end of a file,
/// after the code.
fn production_text(src: &str) -> String {
    blanked(&src[..test_module_start(src)])
}

/// The text with comments, string and char literals blanked (newlines
/// kept).
fn blanked(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == b'/' && b.get(i + 1) == Some(&b'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == b'\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == b'r' && (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#')) && !ident_byte(b, i) {
            // Raw string r"..." or r#"..."#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                out.push(c as char);
                i += 1;
                continue;
            }
            j += 1;
            let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
            while j < b.len() && !b[j..].starts_with(&close) {
                if b[j] == b'\n' {
                    out.push('\n');
                }
                j += 1;
            }
            i = j + close.len();
            out.push_str("\"\"");
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == b'\'' {
            // A char literal ('x', '\n', '\u{..}') or a lifetime ('a).
            let end = if b.get(i + 1) == Some(&b'\\') {
                b[i + 2..].iter().position(|&x| x == b'\'').map(|p| i + 2 + p)
            } else if b.get(i + 2) == Some(&b'\'') {
                Some(i + 2)
            } else {
                None
            };
            match end {
                Some(e) => {
                    out.push_str("' '");
                    i = e + 1;
                }
                None => {
                    out.push('\'');
                    i += 1;
                }
            }
        } else {
            // Keep multi-byte characters whole.
            let ch = src[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// Where a file's unit-test module begins (its length if it has none).
pub fn test_module_start(src: &str) -> usize {
    test_module_at(src).unwrap_or(src.len())
}

/// Where a file's unit-test module (`#[cfg(test)]` then `mod`) begins.
fn test_module_at(src: &str) -> Option<usize> {
    let mut from = 0;
    while let Some(i) = src[from..].find("#[cfg(test)]") {
        let at = from + i;
        let rest = src[at + "#[cfg(test)]".len()..].trim_start();
        if rest.starts_with("mod ") {
            return Some(at);
        }
        from = at + 1;
    }
    None
}

fn ident_byte(b: &[u8], i: usize) -> bool {
    i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
}

/// Every path (as segments) the text names starting at `crate::` or
/// `super::`, with its line; `use` groups `{a, b::{c}}` expanded.
fn paths(text: &str) -> Vec<(usize, Vec<String>)> {
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let at_word = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == ':');
        let rest: String = chars[i..chars.len().min(i + 7)].iter().collect();
        if at_word && (rest.starts_with("crate::") || rest.starts_with("super::")) {
            let line = chars[..i].iter().filter(|&&c| c == '\n').count() + 1;
            let mut j = i;
            let mut trees = Vec::new();
            tree(&chars, &mut j, Vec::new(), &mut trees);
            for t in trees {
                found.push((line, t));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    found
}

fn skip_ws(c: &[char], j: &mut usize) {
    while *j < c.len() && c[*j].is_whitespace() {
        *j += 1;
    }
}

/// In a folder's `mod.rs` (or `lib.rs`), the paths that start with a
/// child module it declares (`json::Json` beside `mod json;`), as
/// `self::` paths: a folder's own use of its children, which the
/// `crate::`/`super::` scan does not see.
fn child_paths(text: &str) -> Vec<(usize, Vec<String>)> {
    let children: Vec<String> = text
        .lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l.strip_prefix("pub ").unwrap_or(l);
            l.strip_prefix("mod ")?.strip_suffix(';').map(str::to_owned)
        })
        .collect();
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let at_word = i == 0 || !(chars[i - 1].is_alphanumeric() || chars[i - 1] == '_' || chars[i - 1] == ':');
        let hit = at_word
            && children.iter().any(|c| {
                let n = c.chars().count();
                chars[i..].iter().take(n).copied().eq(c.chars())
                    && chars.get(i + n) == Some(&':')
                    && chars.get(i + n + 1) == Some(&':')
            });
        if hit {
            let line = chars[..i].iter().filter(|&&c| c == '\n').count() + 1;
            let mut j = i;
            let mut trees = Vec::new();
            tree(&chars, &mut j, vec!["self".to_owned()], &mut trees);
            for t in trees {
                found.push((line, t));
            }
            i = j.max(i + 1);
        } else {
            i += 1;
        }
    }
    found
}

/// Reads `a::b::{c, d::e}` at `j` into full paths below `prefix`.
fn tree(c: &[char], j: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    let mut path = prefix;
    loop {
        skip_ws(c, j);
        if *j < c.len() && c[*j] == '{' {
            *j += 1;
            loop {
                skip_ws(c, j);
                if *j >= c.len() || c[*j] == '}' {
                    *j += 1;
                    return;
                }
                tree(c, j, path.clone(), out);
                skip_ws(c, j);
                if *j < c.len() && c[*j] == ',' {
                    *j += 1;
                }
            }
        }
        let start = *j;
        while *j < c.len() && (c[*j].is_alphanumeric() || c[*j] == '_') {
            *j += 1;
        }
        if *j == start {
            // `*` or the end of the path.
            if *j < c.len() && c[*j] == '*' {
                *j += 1;
            }
            out.push(path);
            return;
        }
        path.push(c[start..*j].iter().collect());
        skip_ws(c, j);
        if c.get(*j) == Some(&':') && c.get(*j + 1) == Some(&':') {
            *j += 2;
        } else {
            // `as name`, `;`, `(`, `,`, `}`: the path ends here.
            out.push(path);
            return;
        }
    }
}

/// The file a path names: the longest prefix of its segments that is a
/// file or folder below `src/` (`None` for the crate root's own items).
fn target_file(files: &BTreeSet<Vec<String>>, from: &[String], path: &[String]) -> Option<Vec<String>> {
    let abs = absolute(from, path);
    (0..=abs.len())
        .rev()
        .map(|n| abs[..n].to_vec())
        .find(|p| files.contains(p))
}

/// A path's segments from the crate root.
fn absolute(from: &[String], path: &[String]) -> Vec<String> {
    let mut abs: Vec<String> = Vec::new();
    let mut rest = path;
    if rest.first().map(String::as_str) == Some("crate") {
        rest = &rest[1..];
    } else if rest.first().map(String::as_str) == Some("self") {
        // `self::` (also a folder's relative path to a child it
        // declares, [`child_paths`]).
        abs = from.to_vec();
        rest = &rest[1..];
    } else {
        abs = from.to_vec();
        while rest.first().map(String::as_str) == Some("super") {
            abs.pop();
            rest = &rest[1..];
        }
    }
    abs.extend(rest.iter().cloned());
    abs
}

/// A module's path from the crate root.
type Module = Vec<String>;

struct Source {
    rel: PathBuf,
    module: Vec<String>,
    /// (line, path as written, the file it names)
    imports: Vec<(usize, String, Vec<String>)>,
}

fn sources() -> Vec<Source> {
    let src = src_dir();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let modules: BTreeSet<Vec<String>> = files
        .iter()
        .map(|f| module_path(f.strip_prefix(&src).unwrap()))
        .collect();
    // Macros exported at the crate root (`crate::out!`) belong to the
    // module that defines them.
    let mut macros: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for f in &files {
        let text = fs::read_to_string(f).unwrap();
        for l in text.lines() {
            if let Some(name) = l.trim().strip_prefix("macro_rules! ") {
                let name = name.trim_end_matches(|c: char| !c.is_alphanumeric() && c != '_');
                macros.insert(name.to_owned(), module_path(f.strip_prefix(&src).unwrap()));
            }
        }
    }
    // A folder's re-exports (`pub use search::{Advice, ...}` in
    // advisor/mod.rs): a path through the folder names the file behind.
    let mut reexports: BTreeMap<(Vec<String>, String), Vec<String>> = BTreeMap::new();
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        if rel.file_name().is_some_and(|n| n == "mod.rs" || n == "lib.rs") {
            let module = module_path(rel);
            let text = production_text(&fs::read_to_string(f).unwrap());
            let mut rest = text.as_str();
            while let Some(at) = rest.find("pub use ") {
                let chars: Vec<char> = rest[at + 8..].chars().collect();
                let mut trees = Vec::new();
                tree(&chars, &mut 0, Vec::new(), &mut trees);
                for t in trees {
                    let mut full = if t.first().is_some_and(|s| s == "crate" || s == "super") {
                        t.clone()
                    } else {
                        let mut m = vec!["crate".to_owned()];
                        m.extend(module.iter().cloned());
                        m.extend(t.iter().cloned());
                        m
                    };
                    if let (Some(name), Some(file)) = (full.pop(), target_file(&modules, &[], &full)) {
                        reexports.insert((module.clone(), name), file);
                    }
                }
                rest = &rest[at + 8..];
            }
        }
    }
    let resolve = |module: &[String], p: &[String]| -> Option<Vec<String>> {
        let file = target_file(&modules, module, p)?;
        // The segment after the folder, if the folder re-exports it.
        let abs = absolute(module, p);
        match abs.get(file.len()) {
            Some(name) => Some(reexports.get(&(file.clone(), name.clone())).cloned().unwrap_or(file)),
            None => Some(file),
        }
    };
    files
        .iter()
        .map(|f| {
            let rel = f.strip_prefix(&src).unwrap().to_path_buf();
            let module = module_path(&rel);
            let text = production_text(&fs::read_to_string(f).unwrap());
            let own_children = if rel.file_name().is_some_and(|n| n == "mod.rs" || n == "lib.rs") {
                child_paths(&text)
            } else {
                Vec::new()
            };
            let imports = paths(&text)
                .into_iter()
                .chain(own_children)
                .filter_map(|(line, p)| {
                    let shown = p.join("::");
                    let target = if p.len() == 2 && p[0] == "crate" && macros.contains_key(&p[1]) {
                        Some(macros[&p[1]].clone())
                    } else {
                        resolve(&module, &p)
                    };
                    target.map(|t| (line, shown, t))
                })
                .collect();
            Source { rel, module, imports }
        })
        .collect()
}

#[test]
fn every_module_of_src_is_in_a_layer() {
    let missing: BTreeSet<String> = sources()
        .iter()
        .filter_map(|s| s.module.first().cloned())
        .filter(|m| rank(m).is_none())
        .collect();
    assert!(
        missing.is_empty(),
        "modules in no layer of tests/it/layers.rs: {missing:?}"
    );
}

/// The rule itself, as a function so that the test below can show it
/// catches an upward import.
fn upward_imports(sources: &[Source]) -> Vec<String> {
    let mut bad = Vec::new();
    for s in sources {
        let Some(from) = s.module.first() else { continue };
        let Some(r) = rank(from) else { continue };
        for (line, shown, to) in &s.imports {
            let Some(target) = to.first() else { continue };
            if target == from {
                continue;
            }
            match rank(target) {
                Some(t) if t < r => {}
                _ => bad.push(format!(
                    "src/{}:{line}: `{shown}`: {from} (layer {r}) imports {target} (layer {}), not a lower layer",
                    s.rel.display(),
                    rank(target).map_or("none".to_owned(), |t| t.to_string())
                )),
            }
        }
    }
    bad
}

#[test]
fn no_module_imports_from_a_higher_or_equal_layer() {
    let bad = upward_imports(&sources());
    assert!(
        bad.is_empty(),
        "upward imports (docs/architecture.md):\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_layer_rule_catches_a_deliberate_upward_import() {
    let text = production_text("use crate::sim::earth::G_0;\nfn f() { crate::cli::check::g(1.0); }\n");
    let imports = paths(&text);
    assert_eq!(imports.len(), 2);
    let modules: BTreeSet<Vec<String>> = [
        vec!["sim".to_owned(), "earth".to_owned()],
        vec!["cli".to_owned(), "check".to_owned()],
    ]
    .into();
    let from = vec!["motion".to_owned(), "builtin".to_owned()];
    let s = Source {
        rel: PathBuf::from("motion/builtin.rs"),
        imports: imports
            .into_iter()
            .map(|(l, p)| (l, p.join("::"), target_file(&modules, &from, &p).unwrap()))
            .collect(),
        module: from,
    };
    let bad = upward_imports(&[s]);
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert!(
        bad[0].starts_with("src/motion/builtin.rs:2: `crate::cli::check::g`"),
        "{}",
        bad[0]
    );
}

/// The circles in the import graph of `sources`, each as `file:line
/// import` steps. Edges run between files, a folder's `mod.rs`
/// among them (a path through it to what it re-exports names the file
/// behind; its `mod` declarations are no imports).
fn circles(sources: &[Source]) -> Vec<String> {
    let mut edges: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    let mut lines: BTreeMap<(Module, Module), (PathBuf, usize, String)> = BTreeMap::new();
    for s in sources {
        for (line, shown, to) in &s.imports {
            if *to != s.module && !to.is_empty() {
                edges.entry(s.module.clone()).or_default().insert(to.clone());
                lines
                    .entry((s.module.clone(), to.clone()))
                    .or_insert((s.rel.clone(), *line, shown.clone()));
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit(
        n: &Module,
        edges: &BTreeMap<Module, BTreeSet<Module>>,
        state: &mut BTreeMap<Module, u8>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        state.insert(n.clone(), 1);
        stack.push(n.clone());
        for m in edges.get(n).into_iter().flatten() {
            match state.get(m) {
                Some(1) => {
                    let at = stack.iter().position(|x| x == m).unwrap();
                    let mut circle = stack[at..].to_vec();
                    circle.push(m.clone());
                    return Some(circle);
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(m, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(n.clone(), 2);
        None
    }
    // Each circle found is reported and broken at its first import, until
    // none is left (so that every circle shows, not only the first).
    let mut found = Vec::new();
    'search: loop {
        let mut state = BTreeMap::new();
        let keys: Vec<Module> = edges.keys().cloned().collect();
        for n in &keys {
            if !state.contains_key(n)
                && let Some(circle) = visit(n, &edges, &mut state, &mut Vec::new())
            {
                let steps: Vec<String> = circle
                    .windows(2)
                    .map(|w| {
                        let (file, line, shown) = &lines[&(w[0].clone(), w[1].clone())];
                        format!("src/{}:{line} `{shown}`", file.display())
                    })
                    .collect();
                found.push(steps.join(" -> "));
                if let Some(e) = edges.get_mut(&circle[0]) {
                    e.remove(&circle[1]);
                }
                continue 'search;
            }
        }
        return found;
    }
}

#[test]
fn no_file_imports_itself_through_others_within_or_across_folders() {
    let c = circles(&sources());
    assert!(c.is_empty(), "circles of imports:\n{}", c.join("\n"));
}

#[test]
fn the_circle_check_catches_one_across_folders() {
    // cli/check.rs -> report/check/view.rs -> cli/check.rs: two folders.
    let m = |p: &[&str]| p.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let src = |rel: &str, module: Vec<String>, to: Vec<String>| Source {
        rel: PathBuf::from(rel),
        module,
        imports: vec![(3, "crate::x".to_owned(), to)],
    };
    let planted = [
        src("cli/check.rs", m(&["cli", "check"]), m(&["report", "check", "view"])),
        src(
            "report/check/view.rs",
            m(&["report", "check", "view"]),
            m(&["cli", "check"]),
        ),
    ];
    assert_eq!(
        circles(&planted),
        ["src/cli/check.rs:3 `crate::x` -> src/report/check/view.rs:3 `crate::x`"]
    );
    assert!(circles(&planted[..1]).is_empty());
}

/// Files whose unit-test module is followed by more code: the module's
/// line, and the first line of code after it.
fn code_after_test_module(rel: &str, text: &str) -> Option<String> {
    let at = test_module_at(text)?;
    // The module's end: its braces balanced (strings and comments blanked
    // first, so braces inside them do not count).
    let blank = blanked(&text[at..]);
    let open = blank.find('{')?;
    let mut depth = 0;
    let mut end = None;
    for (i, c) in blank[open..].char_indices() {
        match c {
            '{' => depth += 1,
            '}' => {
                depth -= 1;
                if depth == 0 {
                    end = Some(open + i + 1);
                    break;
                }
            }
            _ => {}
        }
    }
    let end = end?;
    let rest = &blank[end..];
    let code = rest.lines().position(|l| !l.trim().is_empty())?;
    // Lines counted in the blanked text, which keeps every newline.
    let module_line = text[..at].matches('\n').count() + 1;
    let end_line = module_line + blank[..end].matches('\n').count();
    Some(format!(
        "src/{rel}:{}: code after the unit-test module (line {module_line})",
        end_line + code
    ))
}

#[test]
fn each_unit_test_module_comes_last_in_its_file() {
    let src = src_dir();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let bad: Vec<String> = files
        .iter()
        .filter_map(|f| {
            let rel = f.strip_prefix(&src).unwrap().display().to_string();
            code_after_test_module(&rel, &fs::read_to_string(f).unwrap())
        })
        .collect();
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn code_after_a_test_module_is_found() {
    let text = "fn a() {}\n#[cfg(test)]\nmod tests {\n    fn b() { let s = \"}\"; }\n}\n\nfn c() {}\n";
    assert_eq!(
        code_after_test_module("x.rs", text).as_deref(),
        Some("src/x.rs:7: code after the unit-test module (line 2)")
    );
    assert_eq!(
        code_after_test_module("x.rs", &text[..text.find("\n\nfn c").unwrap() + 1]),
        None
    );
}
