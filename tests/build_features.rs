//! The README's first command, its test command and `pip install ./python` compile the shared
//! crates once (docs/architecture.md, "One compiled set of crates"): cargo compiles a crate once
//! per feature set, so every crate the three builds share must get the same features in each.
//! `cargo tree` resolves them without compiling anything; a difference names the crate to add
//! to `crates/swarmseg-workspace-hack/Cargo.toml`.

use crate::common;

use std::collections::{BTreeMap, BTreeSet};

/// Each package of a build (`cargo tree` with `args`) and the feature sets cargo resolves it
/// with: a crate that is both a build-time (host) and a run-time dependency can have two.
fn features(args: &[&str]) -> BTreeMap<String, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .current_dir(common::root())
        .args(["tree", "--locked", "--prefix", "none", "-f", "{p}|{f}"])
        .args(args)
        .output()
        .expect("cargo tree runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut found: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let Some((package, features)) = line.trim_end_matches(" (*)").split_once('|') else {
            continue;
        };
        // "name vX.Y.Z (/path)" for a workspace member: the name and version.
        let package = package.split(" (").next().unwrap().trim().to_string();
        found
            .entry(package)
            .or_default()
            .insert(features.trim().to_string());
    }
    found
}

#[test]
fn the_cli_the_tests_and_the_python_module_share_every_compiled_crate() {
    let run = features(&["-p", "swarmseg", "-e", "normal,build"]);
    let test = features(&["--workspace", "--exclude", "swarmseg-python"]);
    let python = features(&["-p", "swarmseg-python", "-e", "normal,build"]);
    assert!(
        run.len() > 100 && run.keys().any(|p| p.starts_with("rapier2d ")),
        "{run:?}"
    );
    let mut differ = Vec::new();
    for (a_name, a, b_name, b) in [
        ("cargo run --release", &run, "cargo test --release", &test),
        ("cargo run --release", &run, "pip install ./python", &python),
        (
            "cargo test --release",
            &test,
            "pip install ./python",
            &python,
        ),
    ] {
        for (package, fa) in a {
            if let Some(fb) = b.get(package) {
                if fa != fb {
                    differ.push(format!(
                        "{package}: {fa:?} in `{a_name}`, {fb:?} in `{b_name}`"
                    ));
                }
            }
        }
    }
    assert!(
        differ.is_empty(),
        "these crates would be compiled twice (add the union of their features to \
         crates/swarmseg-workspace-hack/Cargo.toml):\n{}",
        differ.join("\n")
    );
}

/// With `autotests = false` cargo builds only the test targets the root `Cargo.toml` lists, so
/// a new file in `tests/` that is neither one of them nor a module of `tests/suite/main.rs`
/// would never run: every file is exactly one of the two.
#[test]
fn every_test_file_is_built_once() {
    let root = common::root();
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let suite = std::fs::read_to_string(root.join("tests/suite/main.rs")).unwrap();
    let quoted = |text: &str, before: &str| -> Vec<String> {
        text.split(before)
            .skip(1)
            .map(|rest| rest.split('"').next().unwrap().to_string())
            .collect()
    };
    let mut built: Vec<String> = quoted(&manifest, "path = \"tests/")
        .into_iter()
        .filter(|p| p != "suite/main.rs")
        .chain(
            quoted(&suite, "#[path = \"../")
                .into_iter()
                .filter(|p| !p.ends_with("/mod.rs")),
        )
        .collect();
    built.sort();
    let mut files: Vec<String> = std::fs::read_dir(root.join("tests"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".rs"))
        .collect();
    files.sort();
    assert!(built.len() > 30, "{built:?}");
    assert_eq!(built, files, "the built test files against tests/*.rs");
}
