//! Holonomic robots in the open plane run exactly as they did before differential drives and
//! arenas existed: every shipped holonomic scene, on both backends, gives the summary (every
//! field but `wall_s`) that the build before that change printed, bit for bit.
//!
//! `tests/golden/holonomic.json` holds those summaries, made by the release binary of commit
//! 83354b4 (`swarmseg run FILE --json --steps N --backend B`, the steps in each entry; short
//! runs, so the test stays quick, and long enough that every scene's robots meet and, on
//! rapier, touch). `tests/golden/robotarium-open.toml` is the Robotarium scene as it was then
//! (holonomic discs in the open plane); `scenes/robotarium.toml` is now the experiment as run,
//! with unicycles and walls.

mod common;

use serde_json::Value;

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
        now.as_object_mut().unwrap().remove("wall_s");
        assert_eq!(
            now, entry["summary"],
            "{file} on {backend} ({steps} steps) no longer gives the summary it gave before"
        );
        checked += 1;
    }
    assert_eq!(checked, golden.len());
}
