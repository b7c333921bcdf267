//! Holonomic robots in the open plane run exactly as they did before differential drives and
//! arenas existed: every shipped holonomic scene, on both backends, gives the summary (every
//! field but `wall_s`) that the build before that change printed, bit for bit.
//!
//! `tests/golden/holonomic.json` holds those summaries, made by the release binary of commit
//! 83354b4 (`swarmseg run FILE --json --steps N --backend B`, the steps in each entry; short
//! runs, so the test stays quick, and long enough that every scene's robots meet and, on
//! rapier, touch). `tests/golden/robotarium-open.toml` is the Robotarium scene as it was then
//! (holonomic discs in the open plane); `scenes/robotarium.toml` is now the experiment as run,
//! with unicycles and walls; `tests/golden/santos2014-paper-alpha1.toml` is the 2014 baseline's
//! scene as it was then (its α since fitted to the paper's figure).
//!
//! The rapier backend's contact defaults changed after that build (issue 35: stiffer contacts,
//! more solver iterations, a prediction distance that follows the bodies' speed), so the rapier
//! entries run with the old settings written out in the scene's `[physics]` table
//! ([`OLD_PHYSICS`]): what must not have changed is everything else.

use crate::common;

use serde_json::Value;

/// The summary's fields that build did not have (docs/semantics.md §6).
const ADDED_FIELDS: [&str; 1] = ["steps_to_first_segregation"];

/// The `[physics]` defaults of commit 83354b4 (rapier's own, its contact recycling included).
const OLD_PHYSICS: &str = "adaptive_prediction = false\ncontact_frequency = 30.0\n\
                           solver_iterations = 4\ncontact_recycling = \"rapier\"\n";

/// `file` with [`OLD_PHYSICS`] in its `[physics]` table, written beside the test's other
/// outputs; the path to run.
fn with_old_physics(file: &std::path::Path) -> std::path::PathBuf {
    let text = std::fs::read_to_string(file).unwrap();
    let text = match text.find("\n[physics]\n") {
        Some(at) => {
            let cut = at + "\n[physics]\n".len();
            format!("{}{OLD_PHYSICS}{}", &text[..cut], &text[cut..])
        }
        None => format!("{text}\n[physics]\n{OLD_PHYSICS}"),
    };
    let dir = common::root().join("target/holonomic-golden");
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join(file.file_name().unwrap());
    std::fs::write(&out, text).unwrap();
    out
}

#[test]
fn holonomic_summaries_are_bit_identical_to_before_drives_and_walls() {
    let path = common::root().join("tests/golden/holonomic.json");
    let golden: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert!(golden.len() >= 20, "{} entries", golden.len());
    let mut checked = 0;
    for entry in &golden {
        let file = entry["file"].as_str().unwrap();
        let backend = entry["backend"].as_str().unwrap();
        let steps = entry["steps"].as_u64().unwrap().to_string();
        let scene = common::root().join(file);
        if !scene.exists() {
            panic!("{file} is gone: update tests/golden/holonomic.json's list");
        }
        let scene = if backend == "rapier" {
            with_old_physics(&scene)
        } else {
            scene
        };
        let (code, out, err) = common::cli(&[
            "run",
            scene.to_str().unwrap(),
            "--json",
            "--steps",
            &steps,
            "--backend",
            backend,
        ]);
        assert_eq!(code, 0, "{file} on {backend}: {err}");
        let mut now: Value = serde_json::from_str(&out).unwrap();
        let now = now.as_object_mut().unwrap();
        now.remove("wall_s");
        // Fields added to the summary since that build: every other must be as it was.
        for added in ADDED_FIELDS {
            assert!(now.remove(added).is_some(), "{file}: no `{added}`");
        }
        assert_eq!(
            &Value::Object(now.clone()),
            &entry["summary"],
            "{file} on {backend} ({steps} steps) no longer gives the summary it gave before"
        );
        checked += 1;
    }
    assert_eq!(checked, golden.len());
}
