//! The project's own reference, docs/semantics.md, is what its code and documents cite: every
//! `docs/semantics.md §N` (or `§N.M`) in the repository names a section the document has, and
//! nothing cites the contract it was written from, which a user's clone does not have.

use crate::common;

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

/// The block of docs/semantics.md between `start` and `end` (markers excluded).
fn block<'a>(text: &'a str, start: &str, end: &str) -> &'a str {
    let from = text.find(start).expect("the start marker") + start.len();
    let to = from + text[from..].find(end).expect("the end marker");
    text[from..to].trim_matches('\n')
}

/// docs/semantics.md §5.1 is the code's table of scene keys, as `swarmseg keys` prints it
/// (regenerate it with `tools/scene-keys`).
#[test]
fn the_scene_key_table_is_the_codes() {
    let text = std::fs::read_to_string(common::root().join("docs/semantics.md")).unwrap();
    let doc = block(
        &text,
        "from crates/swarmseg-sim/src/scene/keys.rs -->",
        "<!-- end of scene keys -->",
    );
    let code = swarmseg::swarmseg_sim::scene::keys::markdown_table();
    assert_eq!(
        doc,
        code.trim_end(),
        "docs/semantics.md §5.1 differs from the code's keys: run tools/scene-keys"
    );
}

/// The spec structs' field docs that state a default (`(default: `X`)`, as rapier's
/// `IntegrationParameters` does) state the key table's: the spec type's table and field map
/// to a scene key (fields named otherwise are listed).
#[test]
fn spec_field_defaults_are_the_key_tables() {
    use swarmseg::swarmseg_sim::scene::keys::{key, Fallback};
    let renamed = [
        ("BarrierSpec.distance", "controller.safety_distance"),
        ("BarrierSpec.gain", "controller.barrier_gain"),
        ("BarrierSpec.solver", "controller.safety_solver"),
        ("RobotariumSpec.gain", "controller.barrier_gain"),
        ("RobotariumSpec.safety_radius", "controller.safety_distance"),
    ];
    let table_of = |ty: &str| match ty {
        "RobotSpec" | "Unicycle" | "BicycleSpec" => Some("robot"),
        "PhysicsSpec" => Some("physics"),
        "FaultSpec" => Some("faults"),
        "BarrierSpec" | "RobotariumSpec" => Some("controller"),
        _ => None,
    };
    let mut checked = 0;
    let dir = common::root().join("crates/swarmseg-sim/src/spec");
    for file in std::fs::read_dir(&dir).unwrap() {
        let text = std::fs::read_to_string(file.unwrap().path()).unwrap();
        let (mut ty, mut doc) = (String::new(), String::new());
        for line in text.lines().map(str::trim) {
            if let Some(rest) = line.strip_prefix("pub struct ") {
                ty = rest.split([' ', '<', '{']).next().unwrap().to_string();
                doc.clear();
            } else if let Some(d) = line.strip_prefix("///") {
                doc.push_str(d);
                doc.push(' ');
            } else if let Some(field) = line.strip_prefix("pub ").and_then(|l| l.split_once(':')) {
                // The default as stated: the first `code` between "(default: " and ")", or
                // the words there.
                let stated = doc.split("(default: ").nth(1).map(|d| {
                    let span = d.split(')').next().unwrap_or(d);
                    match span.split('`').nth(1) {
                        Some(code) => code.to_string(),
                        None => span.trim().to_string(),
                    }
                });
                let stated = stated.as_deref();
                let name = format!("{ty}.{}", field.0);
                let scene_key = renamed
                    .iter()
                    .find(|(f, _)| *f == name)
                    .map(|(_, k)| k.to_string())
                    .or_else(|| table_of(&ty).map(|t| format!("{t}.{}", field.0)));
                if let (Some(stated), Some(scene_key)) = (stated, scene_key) {
                    let k = key(&scene_key);
                    let table = match k.default {
                        Fallback::Num(x) | Fallback::Named(x, _) => x.to_string(),
                        Fallback::Int(n) => n.to_string(),
                        Fallback::Bool(b) => b.to_string(),
                        Fallback::Word(w) => w.to_string(),
                        _ => k.default_text(),
                    };
                    let same = stated == table
                        || stated.parse::<f64>().ok() == table.parse::<f64>().ok()
                            && stated.parse::<f64>().is_ok()
                        || k.default_text().contains(stated)
                        || matches!(k.default, Fallback::Named(_, name) if name == stated);
                    assert!(
                        same,
                        "{name}: its doc says (default: {stated}), {scene_key} is {table}"
                    );
                    checked += 1;
                }
                doc.clear();
            } else if !line.starts_with("#[") {
                doc.clear();
            }
        }
    }
    assert!(checked >= 20, "{checked} defaults checked");
}
