//! The modules of each crate form a graph without cycles (docs/architecture.md): at every
//! level, among the children of one module, a reference from child A's code to child B's is an
//! edge A → B, and no chain of edges comes back to where it started. A module and its own
//! submodules are one unit to the level above, so a child may use its parent's items.
//!
//! References are the paths the code writes: `crate::a::b`, `super::x` (and `use` groups of
//! them). Comments and doc links are not code, and neither are unit tests (`#[cfg(test)] mod
//! tests`, which may reach anywhere), so both are left out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use crate::common;

/// A module path, `["scene", "robot"]` for `crate::scene::robot` (empty: the crate root).
type ModPath = Vec<String>;

/// Every `.rs` file under `src` with its module path.
fn modules(src: &Path) -> Vec<(ModPath, PathBuf)> {
    let mut out = Vec::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(src).unwrap();
            let mut parts: ModPath = rel
                .iter()
                .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
                .collect();
            if matches!(
                parts.last().map(String::as_str),
                Some("mod" | "lib" | "main")
            ) {
                parts.pop();
            }
            out.push((parts, path));
        }
    }
    out.sort();
    out
}

/// The file's code: comments dropped, unit tests cut off.
fn code(text: &str) -> String {
    let text = match text.find("#[cfg(test)]\nmod tests") {
        Some(at) => &text[..at],
        None => text,
    };
    text.lines()
        .map(|line| match line.find("//") {
            // `//` after a `:` is a URL in a string, not a comment.
            Some(at) if !line[..at].ends_with(':') => &line[..at],
            _ => line,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn ident_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// The paths of a `use` tree starting at `s` (after a `crate::` or `super::` prefix): `a::b`,
/// `a::{b, c::d}`, `{a, b}`; each as its segments.
fn tree(s: &str) -> Vec<Vec<String>> {
    let s = s.trim_start();
    if let Some(rest) = s.strip_prefix('{') {
        // The group up to its matching brace, split at top-level commas.
        let (mut depth, mut end) = (1, rest.len());
        for (k, c) in rest.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k;
                        break;
                    }
                }
                _ => {}
            }
        }
        let inner = &rest[..end];
        let (mut items, mut depth, mut from) = (Vec::new(), 0, 0);
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    items.push(&inner[from..k]);
                    from = k + 1;
                }
                _ => {}
            }
        }
        items.push(&inner[from..]);
        return items
            .into_iter()
            .filter(|i| !i.trim().is_empty())
            .flat_map(tree)
            .collect();
    }
    let word: String = s.chars().take_while(|&c| ident_char(c)).collect();
    if word.is_empty() {
        return vec![Vec::new()];
    }
    let rest = &s[word.len()..];
    match rest.strip_prefix("::") {
        Some(rest) => tree(rest)
            .into_iter()
            .map(|mut p| {
                p.insert(0, word.clone());
                p
            })
            .collect(),
        None => vec![vec![word]],
    }
}

/// The module paths `code` (of the module `here`) refers to, resolved against `known`.
fn references(code: &str, here: &ModPath, known: &BTreeSet<ModPath>) -> BTreeSet<ModPath> {
    let mut out = BTreeSet::new();
    let bytes: Vec<char> = code.chars().collect();
    let text: String = bytes.iter().collect();
    let mut at = 0;
    while at < text.len() {
        let rest = &text[at..];
        let before = text[..at].chars().last();
        let starts_path = before.is_none_or(|c| !ident_char(c) && c != ':');
        let (base, after) = if starts_path && rest.starts_with("crate::") {
            (Vec::new(), &rest["crate::".len()..])
        } else if starts_path && rest.starts_with("super::") {
            let mut base = here.clone();
            let mut after = rest;
            while let Some(r) = after.strip_prefix("super::") {
                base.pop();
                after = r;
            }
            (base, after)
        } else {
            at += rest.chars().next().map_or(1, char::len_utf8);
            continue;
        };
        for path in tree(after) {
            let mut full = base.clone();
            full.extend(path);
            // The longest prefix that is a module (the rest names items in it).
            while !known.contains(&full) && !full.is_empty() {
                full.pop();
            }
            out.insert(full);
        }
        at += rest.len() - after.len();
    }
    out
}

/// The groups of nodes of `edges` that reach each other (strongly connected, more than one
/// node): each lies on a cycle.
fn tangles(edges: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    let reach = |from: &str| {
        let mut seen = BTreeSet::new();
        let mut todo = vec![from.to_string()];
        while let Some(n) = todo.pop() {
            for next in edges.get(&n).into_iter().flatten() {
                if seen.insert(next.clone()) {
                    todo.push(next.clone());
                }
            }
        }
        seen
    };
    let nodes: BTreeSet<String> = edges
        .iter()
        .flat_map(|(k, v)| std::iter::once(k.clone()).chain(v.iter().cloned()))
        .collect();
    let reaches: BTreeMap<&String, BTreeSet<String>> =
        nodes.iter().map(|n| (n, reach(n))).collect();
    let mut done = BTreeSet::new();
    let mut out = Vec::new();
    for n in &nodes {
        if done.contains(n) || !reaches[n].contains(n) {
            continue;
        }
        let group: Vec<String> = nodes
            .iter()
            .filter(|m| reaches[n].contains(*m) && reaches[*m].contains(n))
            .cloned()
            .collect();
        done.extend(group.iter().cloned());
        out.push(group);
    }
    out
}

/// The cycles of one crate, one line each: the modules under one parent that reach each other
/// (`crate::scene: {a, b}`).
fn cycles(src: &Path) -> Vec<String> {
    let files = modules(src);
    let known: BTreeSet<ModPath> = files.iter().map(|(m, _)| m.clone()).collect();
    // Per parent module, the edges among its children.
    let mut levels: BTreeMap<ModPath, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for (module, path) in &files {
        let text = code(&std::fs::read_to_string(path).unwrap());
        for target in references(&text, module, &known) {
            let common = module
                .iter()
                .zip(&target)
                .take_while(|(a, b)| a == b)
                .count();
            if common < module.len() && common < target.len() {
                levels
                    .entry(module[..common].to_vec())
                    .or_default()
                    .entry(module[common].clone())
                    .or_default()
                    .insert(target[common].clone());
            }
        }
    }
    levels
        .iter()
        .flat_map(|(parent, edges)| {
            tangles(edges)
                .into_iter()
                .map(move |group| format!("crate::{}: {{{}}}", parent.join("::"), group.join(", ")))
        })
        .collect()
}

#[test]
fn no_module_cycles_within_a_crate() {
    let root = common::root();
    let mut crates: Vec<PathBuf> = std::fs::read_dir(root.join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .collect();
    crates.push(root.join("python/src"));
    crates.sort();
    assert!(crates.len() >= 8, "{crates:?}");
    let found: Vec<String> = crates
        .iter()
        .flat_map(|src| {
            let name = src.parent().unwrap().file_name().unwrap().to_string_lossy();
            cycles(src).into_iter().map(move |c| format!("{name}: {c}"))
        })
        .collect();
    assert!(found.is_empty(), "module cycles:\n{}", found.join("\n"));
}

/// The checker sees the cycles it is for: two sibling modules that use each other, through
/// `use` groups and `super::` paths, and not a child using its parent.
#[test]
fn the_checker_finds_a_cycle_and_ignores_parent_links() {
    let dir = common::root().join("target/module-graph-probe/src");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::write(dir.join("lib.rs"), "pub mod a;\npub mod b;\npub mod c;\n").unwrap();
    std::fs::write(
        dir.join("a/mod.rs"),
        "pub mod inner;\nuse crate::{c::X, b::Y};\n// crate::nothing::here\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("a/inner.rs"),
        "use super::super::a::Z; use super::W;\n",
    )
    .unwrap();
    std::fs::write(dir.join("b.rs"), "use crate::a::inner::V;\n").unwrap();
    std::fs::write(
        dir.join("c.rs"),
        "pub struct X;\n#[cfg(test)]\nmod tests { use crate::b::Y; }\n",
    )
    .unwrap();
    let found = cycles(&dir);
    assert_eq!(found, vec!["crate::: {a, b}".to_string()], "{found:?}");
    // Without b's use of a, none.
    std::fs::write(dir.join("b.rs"), "pub struct Y;\n").unwrap();
    assert!(cycles(&dir).is_empty(), "{:?}", cycles(&dir));
}
