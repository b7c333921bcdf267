//! A checked-in corpus of malformed scenes (`tests/corpus/malformed-scenes/`): each is
//! rejected with an error, through the library and the CLI (exit 2), and none panics.

use crate::common;

#[test]
fn every_malformed_scene_is_rejected_without_panic() {
    let dir = common::root().join("tests/corpus/malformed-scenes");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.display().to_string();
        let lib = std::panic::catch_unwind(|| swarmseg::swarmseg_sim::Scene::load(&path));
        let result = lib.unwrap_or_else(|_| panic!("{name}: Scene::load panicked"));
        assert!(result.is_err(), "{name} should be rejected");
        let (code, out, err) = common::cli(&["check", &name]);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(out.is_empty() && err.starts_with("error:"), "{name}: {err}");
        seen += 1;
    }
    assert!(seen >= 10, "corpus has {seen} files");
}

/// The fuzz target's corpus (`fuzz/corpus/scene_parser/`, seeds plus what `cargo fuzz` found
/// and minimised), replayed as the target does: no input panics, and every accepted scene prints
/// back to TOML that parses to the same scene.
#[test]
fn fuzz_corpus_replays_without_panic() {
    let dir = common::root().join("fuzz/corpus/scene_parser");
    let mut seen = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let name = path.display().to_string();
        let replay = std::panic::catch_unwind(|| {
            let Ok(text) = std::str::from_utf8(&bytes) else {
                return;
            };
            if let Ok(scene) = swarmseg::swarmseg_sim::Scene::from_toml_str(text) {
                let again = swarmseg::swarmseg_sim::Scene::from_toml_str(&scene.to_toml())
                    .expect("to_toml parses back");
                assert_eq!(scene, again, "to_toml round trip");
            }
        });
        assert!(replay.is_ok(), "{name} panicked");
        seen += 1;
    }
    assert!(seen >= 20, "fuzz corpus has {seen} files");
}
