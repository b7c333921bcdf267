//! The project's own reference, docs/semantics.md, is what its code and documents cite: every
//! `docs/semantics.md §N` (or `§N.M`) in the repository names a section the document has, and
//! nothing cites the contract it was written from, which a user's clone does not have.

mod common;

use std::path::{Path, PathBuf};

/// The section numbers docs/semantics.md has: `## N.` and `### N.M` headings.
fn sections() -> Vec<String> {
    let text = std::fs::read_to_string(common::root().join("docs/semantics.md")).unwrap();
    text.lines()
        .filter_map(|l| {
            let rest = l.strip_prefix("### ").or_else(|| l.strip_prefix("## "))?;
            let number = rest.split_whitespace().next()?;
            Some(number.trim_end_matches('.').to_string())
        })
        .filter(|n| n.chars().all(|c| c.is_ascii_digit() || c == '.'))
        .collect()
}

/// The project's text files: source, tests, scenes, docs, tools, the README.
fn project_files() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if path.is_dir() {
                if !matches!(name.as_str(), "target" | ".git" | "corpus") {
                    walk(&path, out);
                }
            } else if ["rs", "md", "toml", "py"].iter().any(|e| name.ends_with(e))
                || path.parent().is_some_and(|p| p.ends_with("tools"))
            {
                out.push(path);
            }
        }
    }
    let root = common::root();
    let mut files = vec![root.join("README.md")];
    for dir in [
        "crates", "src", "tests", "benches", "scenes", "docs", "tools", "fuzz",
    ] {
        walk(&root.join(dir), &mut files);
    }
    files
}

/// Every section a text cites after `semantics.md`: `§2.7`, and lists like `§2.6, §2.7` or
/// `§1 and §5`.
fn citations(text: &str) -> Vec<String> {
    let mut cited = Vec::new();
    for (at, _) in text.match_indices("semantics.md") {
        let mut rest = &text[at + "semantics.md".len()..];
        loop {
            let trimmed = rest
                .trim_start_matches([' ', ',', '\n'])
                .trim_start_matches("and ");
            let Some(after) = trimmed.strip_prefix('§') else {
                break;
            };
            let number: String = after
                .chars()
                .take_while(|c| c.is_ascii_digit() || *c == '.')
                .collect();
            let number = number.trim_end_matches('.').to_string();
            if number.is_empty() {
                break;
            }
            rest = &after[number.len()..];
            cited.push(number);
        }
    }
    cited
}

#[test]
fn every_cited_section_exists() {
    let have = sections();
    for s in [
        "1", "2", "2.5", "2.6", "2.7", "2.8", "3", "4", "5", "6", "7",
    ] {
        assert!(
            have.iter().any(|h| h == s),
            "docs/semantics.md has no §{s}: {have:?}"
        );
    }
    let mut count = 0;
    for path in project_files() {
        if path.ends_with("tests/semantics.rs") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        for number in citations(&text) {
            assert!(
                have.contains(&number),
                "{} cites docs/semantics.md §{number}, which it does not have ({have:?})",
                path.display()
            );
            count += 1;
        }
    }
    assert!(
        count >= 60,
        "only {count} citations found: is the scan looking?"
    );
}

#[test]
fn nothing_cites_the_outside_contract() {
    for path in project_files() {
        if path.ends_with("tests/semantics.rs") {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        for needle in ["SPEC §", "SPEC.md", "shared/SPEC"] {
            assert!(
                !text.contains(needle),
                "{} still cites {needle:?}: the project's reference is docs/semantics.md",
                path.display()
            );
        }
    }
}

#[test]
fn citations_are_read_as_written() {
    assert_eq!(
        citations("see docs/semantics.md §2.6, §2.7 and §8. Then (docs/semantics.md §3)."),
        ["2.6", "2.7", "8", "3"]
    );
}
