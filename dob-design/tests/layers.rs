//! The house drawing of `src/lib.rs` ("# Layers"), checked against the source: every
//! top-level module is drawn once, and none imports (`crate::X`, or `super::` up to the crate
//! root, outside comments) a module on its own line or above it.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

/// The drawing's lines, bottom first: each line's modules (the words before the `|` that
/// starts its description).
fn layers(lib: &str) -> Vec<Vec<String>> {
    let doc: Vec<&str> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//!"))
        .map(|l| l.strip_prefix(' ').unwrap_or(l))
        .collect();
    let start = doc
        .iter()
        .position(|l| *l == "# Layers")
        .expect("lib.rs has # Layers");
    let fence = start
        + doc[start..]
            .iter()
            .position(|l| *l == "```text")
            .expect("a drawing");
    let mut rows: Vec<Vec<String>> = doc[fence + 1..]
        .iter()
        .take_while(|l| **l != "```")
        .map(|l| {
            let modules = l.split('|').next().unwrap_or("");
            modules.split_whitespace().map(str::to_string).collect()
        })
        .collect();
    rows.reverse();
    rows
}

/// The top-level modules lib.rs declares.
fn declared(lib: &str) -> Vec<String> {
    lib.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .filter_map(|l| {
            let words: Vec<&str> = l.split_whitespace().collect();
            let at = words.iter().position(|w| *w == "mod")?;
            words.get(at + 1)?.strip_suffix(';').map(str::to_string)
        })
        .collect()
}

/// Every `.rs` file of the top-level module `name`, with its module depth below the crate
/// root (`name.rs` and `name/mod.rs` are 1, `name/x.rs` is 2, …).
fn files(name: &str) -> Vec<(PathBuf, usize)> {
    let mut out = Vec::new();
    let file = src().join(format!("{name}.rs"));
    if file.is_file() {
        out.push((file, 1));
    }
    let dir = src().join(name);
    if dir.is_dir() {
        walk(&dir, 2, &mut out);
    }
    out
}

fn walk(dir: &Path, depth: usize, out: &mut Vec<(PathBuf, usize)>) {
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            walk(&path, depth + 1, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            let own = if path.file_name().is_some_and(|f| f == "mod.rs") {
                depth - 1
            } else {
                depth
            };
            out.push((path, own));
        }
    }
}

/// The top-level modules one line of code names: after `crate::`, and after a chain of
/// `super::` at least as long as the file's depth (which reaches the crate root).
fn imports(line: &str, depth: usize) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for (at, _) in line.match_indices("crate::") {
        let before = line[..at].chars().last();
        if !before.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_') {
            out.push(ident(&line[at + "crate::".len()..]));
        }
    }
    let mut rest = line;
    while let Some(at) = rest.find("super::") {
        let mut tail = &rest[at..];
        let mut ups = 0;
        while let Some(t) = tail.strip_prefix("super::") {
            ups += 1;
            tail = t;
        }
        if ups >= depth {
            out.push(ident(tail));
        }
        rest = tail;
    }
    out
}

/// For each top-level module, the other top-level modules its code imports, with a file and
/// line for each.
fn edges(modules: &[String]) -> BTreeMap<(String, String), String> {
    let mut found = BTreeMap::new();
    for from in modules {
        for (path, depth) in files(from) {
            let text = fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                if line.trim_start().starts_with("//") {
                    continue;
                }
                for to in imports(line, depth) {
                    if &to != from && modules.contains(&to) {
                        let file = path.strip_prefix(src()).unwrap_or(&path);
                        let at = format!("src/{}:{}", file.display(), n + 1);
                        found.entry((from.clone(), to)).or_insert(at);
                    }
                }
            }
        }
    }
    found
}

#[test]
fn every_module_is_drawn_once() {
    let lib = fs::read_to_string(src().join("lib.rs")).unwrap();
    let mut drawn: Vec<String> = layers(&lib).concat();
    let mut declared = declared(&lib);
    drawn.sort();
    declared.sort();
    assert_eq!(drawn, declared, "the modules of the drawing and of lib.rs");
}

#[test]
fn no_module_imports_its_own_line_or_above() {
    let lib = fs::read_to_string(src().join("lib.rs")).unwrap();
    let layers = layers(&lib);
    let line_of = |m: &str| layers.iter().position(|l| l.iter().any(|x| x == m));
    let modules: Vec<String> = layers.concat();
    let upward: Vec<String> = edges(&modules)
        .into_iter()
        .filter(|((from, to), _)| line_of(to) >= line_of(from))
        .map(|((from, to), at)| format!("{from} imports {to} ({at})"))
        .collect();
    assert!(
        upward.is_empty(),
        "imports that are not downward:\n{}",
        upward.join("\n")
    );
}
