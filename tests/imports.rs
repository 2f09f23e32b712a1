//! No import circles between the library's modules (issue 21): records sit below the behaviour
//! that uses them, so no module reaches, through what it names, a module that names it back.
//!
//! Read from the sources' own paths (`crate::…`, `super::…`, and a module's paths into its
//! children), comments and test modules left out. A path into a module that only re-exports an
//! item (`pub use child::Item`, `pub use child::*`) counts as a path into the module that defines
//! it, so a folder's `mod.rs` that gathers its children's names is no circle by itself; a child
//! naming a record its parent defines, while the parent calls the child, is one.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A module: its file's text (comments and test module removed) and the items it defines.
struct Module {
    text: String,
    defines: BTreeSet<String>,
    /// Re-exports: item name (or "*") → the path it names, relative to this module.
    reexports: Vec<(String, String)>,
}

fn strip_comments(text: &str) -> String {
    let text = text.split("#[cfg(test)]\nmod tests").next().unwrap_or(text);
    let mut out = String::new();
    let mut rest = text;
    while !rest.is_empty() {
        if let Some(r) = rest.strip_prefix("/*") {
            rest = r.split_once("*/").map_or("", |(_, after)| after);
        } else if rest.starts_with("//") {
            rest = rest.split_once('\n').map_or("", |(_, after)| after);
            out.push('\n');
        } else if rest.starts_with("'\"'") {
            out.push_str("'\"'");
            rest = &rest[3..];
        } else if let Some(r) = rest.strip_prefix("r#\"") {
            rest = r.split_once("\"#").map_or("", |(_, after)| after);
            out.push_str("\"\"");
        } else if rest.starts_with('"') {
            // String literals may hold `crate::` (messages) or `//` (URLs).
            let mut end = 1;
            let bytes = rest.as_bytes();
            while end < bytes.len() && bytes[end] != b'"' {
                end += if bytes[end] == b'\\' { 2 } else { 1 };
            }
            out.push_str("\"\"");
            rest = rest.get(end + 1..).unwrap_or("");
        } else {
            let c = rest.chars().next().unwrap();
            out.push(c);
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

fn module_name(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let parts: Vec<&str> = parts.iter().map(String::as_str).filter(|p| *p != "mod").collect();
    match parts.as_slice() {
        ["lib"] | ["main"] => "crate".into(),
        p => format!("crate::{}", p.join("::")),
    }
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The paths a text names after `prefix` (`crate::` or `super::`), with `{…}` groups expanded.
fn paths_after(text: &str, prefix: &str) -> Vec<String> {
    let mut out = vec![];
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    for (at, _) in text.match_indices(prefix) {
        if text[..at].chars().next_back().is_some_and(|c| ident(c) || c == ':') {
            continue;
        }
        expand(&text[at + prefix.len()..], String::new(), &mut out);
    }
    out
}

/// Expands the path at the start of `s` (`a::b::{c, d::e}`) onto `base`.
fn expand(s: &str, base: String, out: &mut Vec<String>) {
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut path = base;
    let mut rest = s;
    loop {
        let end = rest.find(|c: char| !ident(c)).unwrap_or(rest.len());
        if end > 0 {
            if !path.is_empty() {
                path.push_str("::");
            }
            path.push_str(&rest[..end]);
            rest = &rest[end..];
        }
        if let Some(r) = rest.strip_prefix("::") {
            if let Some(group) = r.strip_prefix('{') {
                let mut depth = 1;
                let close = group
                    .char_indices()
                    .find(|&(_, c)| {
                        depth += match c {
                            '{' => 1,
                            '}' => -1,
                            _ => 0,
                        };
                        depth == 0
                    })
                    .map_or(group.len(), |(i, _)| i);
                let mut depth = 0;
                let mut start = 0;
                let inner = &group[..close];
                for (i, c) in inner.char_indices().chain(std::iter::once((inner.len(), ','))) {
                    match c {
                        '{' => depth += 1,
                        '}' => depth -= 1,
                        ',' if depth == 0 => {
                            let item = inner[start..i].trim();
                            if !item.is_empty() && item != "self" {
                                expand(item, path.clone(), out);
                            } else if item == "self" {
                                out.push(path.clone());
                            }
                            start = i + 1;
                        }
                        _ => {}
                    }
                }
                return;
            }
            if r.starts_with('*') {
                out.push(format!("{path}::*"));
                return;
            }
            rest = r;
            continue;
        }
        out.push(path);
        return;
    }
}

/// A re-export's target as an absolute path: `crate::…` as it is, `super::…` from the module's
/// parent, anything else from the module itself (a child).
fn absolute(module: &str, target: &str) -> String {
    if target.starts_with("crate::") {
        target.to_string()
    } else if let Some(rest) = target.strip_prefix("super::") {
        format!("{}::{rest}", parent(module))
    } else {
        format!("{module}::{target}")
    }
}

/// The module an absolute path (`crate::a::b::Item`) lands in, following re-exports.
fn resolve(mods: &BTreeMap<String, Module>, path: &str, depth: usize) -> Option<String> {
    let parts: Vec<&str> = path.split("::").collect();
    let (module, item) = (1..=parts.len()).rev().find_map(|n| {
        let m = parts[..n].join("::");
        mods.contains_key(&m).then(|| (m, parts.get(n).copied()))
    })?;
    let Some(item) = item else { return Some(module) };
    let m = &mods[&module];
    if m.defines.contains(item) || depth > 8 {
        return Some(module);
    }
    for (name, target) in &m.reexports {
        if name == item {
            return resolve(mods, &absolute(&module, target), depth + 1).or(Some(module.clone()));
        }
    }
    for (name, target) in &m.reexports {
        if name == "*" {
            let from = absolute(&module, target.trim_end_matches("::*"));
            if let Some(t) = mods.get(&from) {
                if t.defines.contains(item) {
                    return Some(from);
                }
                // A glob over a module that re-exports the item by name: follow it on.
                if t.reexports.iter().any(|(n, _)| n == item) {
                    return resolve(mods, &format!("{from}::{item}"), depth + 1);
                }
            }
        }
    }
    Some(module)
}

fn parent(m: &str) -> &str {
    m.rsplit_once("::").map_or("crate", |(p, _)| p)
}

#[test]
fn no_import_circles_between_modules() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut list = vec![];
    files(&src, &mut list);
    let mut mods = BTreeMap::new();
    for f in &list {
        let text = strip_comments(&std::fs::read_to_string(f).unwrap());
        let defines = defined_items(&text);
        let mut reexports = vec![];
        for line in
            text.lines().map(str::trim).filter(|l| l.starts_with("pub use ") || l.starts_with("pub(crate) use "))
        {
            let body = line.split_once("use ").unwrap().1.trim_end_matches(';');
            let mut expanded = vec![];
            expand(body, String::new(), &mut expanded);
            for p in expanded {
                let name = p.rsplit("::").next().unwrap().to_string();
                reexports.push((name, p));
            }
        }
        mods.insert(module_name(&src, f), Module { text, defines, reexports });
    }
    assert!(mods.len() > 40, "the library's modules ({})", mods.len());
    let names: Vec<String> = mods.keys().cloned().collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for name in &names {
        let m = &mods[name];
        let mut targets = BTreeSet::new();
        for p in paths_after(&m.text, "crate::") {
            targets.extend(resolve(&mods, &format!("crate::{p}"), 0));
        }
        for p in paths_after(&m.text, "super::") {
            // `super` of a folder's mod.rs is the folder's parent, as for a file.
            targets.extend(resolve(&mods, &format!("{}::{p}", parent(name)), 0));
        }
        for p in paths_after(&m.text, "self::") {
            targets.extend(resolve(&mods, &format!("{name}::{p}"), 0));
        }
        // Paths into the module's own children (`child::Item`, `pub use child::…`).
        for child in names.iter().filter(|c| parent(c) == name.as_str()) {
            let short = child.rsplit("::").next().unwrap();
            for p in paths_after(&m.text, &format!("{short}::")) {
                targets.extend(resolve(&mods, &format!("{child}::{p}"), 0));
            }
        }
        targets.remove(name);
        edges.insert(name.clone(), targets);
    }
    let circles = circles(&edges);
    if circles.is_empty() {
        // The structure, for the record (`cargo test --test imports -- --nocapture`).
        let levels = levels(&edges);
        let top = levels.values().max().copied().unwrap_or(0);
        println!(
            "{} modules on {top} levels, {} imports between them",
            levels.len(),
            edges.values().map(BTreeSet::len).sum::<usize>()
        );
        for l in (1..=top).rev() {
            let at: Vec<&str> = levels.iter().filter(|(_, &v)| v == l).map(|(k, _)| k.as_str()).collect();
            println!("  {l:2}: {}", at.join(" "));
        }
    }
    assert!(
        circles.is_empty(),
        "{} import circles (each: modules that reach each other through the paths they name):\n{}",
        circles.len(),
        circles
            .iter()
            .map(|c| {
                let inside: Vec<String> = c
                    .iter()
                    .flat_map(|a| edges[a].iter().filter(|b| c.contains(b)).map(move |b| format!("{a} → {b}")))
                    .collect();
                format!("{}\n    {}", c.join(", "), inside.join("\n    "))
            })
            .collect::<Vec<_>>()
            .join("\n")
    );
}

/// The names of the items a module defines at any level (structs, enums, functions, traits,
/// types, constants, statics, macros).
fn defined_items(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for line in text.lines() {
        let mut words = line.split(|c: char| c.is_whitespace() || c == '(' || c == '<' || c == '{' || c == ':');
        while let Some(w) = words.next() {
            if ["struct", "enum", "fn", "trait", "type", "const", "static", "macro_rules!", "mod", "union"].contains(&w)
            {
                if let Some(name) = words.find(|n| !n.is_empty()) {
                    out.insert(name.trim_end_matches(|c: char| !(c.is_alphanumeric() || c == '_')).to_string());
                }
                break;
            }
        }
    }
    out
}

/// Each module's level: 1 for a module that names no other, else one above the highest it names.
fn levels(edges: &BTreeMap<String, BTreeSet<String>>) -> BTreeMap<String, usize> {
    fn level(v: &str, edges: &BTreeMap<String, BTreeSet<String>>, memo: &mut BTreeMap<String, usize>) -> usize {
        if let Some(&l) = memo.get(v) {
            return l;
        }
        let l = 1 + edges.get(v).into_iter().flatten().map(|w| level(w, edges, memo)).max().unwrap_or(0);
        memo.insert(v.to_string(), l);
        l
    }
    let mut memo = BTreeMap::new();
    for v in edges.keys() {
        level(v, edges, &mut memo);
    }
    memo
}

/// The strongly connected groups of more than one module (Tarjan), each sorted.
fn circles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        edges: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        let i = s.index.len();
        s.index.insert(v, i);
        s.low.insert(v, i);
        s.stack.push(v);
        s.on.insert(v);
        let edges = s.edges;
        for w in edges.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let lw = s.low[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on.contains(w) {
                let iw = s.index[w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut group = vec![];
            loop {
                let w = s.stack.pop().unwrap();
                s.on.remove(w);
                group.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if group.len() > 1 {
                group.sort();
                s.out.push(group);
            }
        }
    }
    let mut s =
        State { edges, index: BTreeMap::new(), low: BTreeMap::new(), stack: vec![], on: BTreeSet::new(), out: vec![] };
    for v in edges.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}
