//! The corpora of the fuzz targets `sweep_file` and `merge_inputs` (`fuzz/corpus/…`: seeds,
//! the cases of issue 15, and what `cargo fuzz` found and minimised), replayed exactly as the
//! targets run them ([`swarmseg_study::replay`]): no input panics, and the known bad inputs
//! are refused with an error.

use crate::common;

use std::path::PathBuf;
use swarmseg::swarmseg_study::replay;

fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let dir = common::root().join("fuzz/corpus").join(target);
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            (name, std::fs::read(&path).unwrap())
        })
        .collect();
    files.sort();
    files
}

#[test]
fn sweep_file_corpus_plans_or_fails_without_panic() {
    let base = common::root().join("scenes/curve-a.toml");
    let files = corpus("sweep_file");
    assert!(files.len() >= 5, "corpus has {} files", files.len());
    let mut planned = 0;
    for (name, bytes) in &files {
        let Ok(text) = std::str::from_utf8(bytes) else {
            continue;
        };
        let result = std::panic::catch_unwind(|| replay::sweep_file(text, &base))
            .unwrap_or_else(|_| panic!("{name}: planning panicked"));
        match (name.as_str(), &result) {
            ("set-groups-with-draw" | "draw-huge" | "complete-huge", Ok(n)) => {
                panic!("{name} must be refused, planned {n} runs")
            }
            (_, Ok(_)) => planned += 1,
            (_, Err(e)) => assert!(!e.to_string().is_empty(), "{name}: empty error"),
        }
    }
    assert!(planned >= 2, "the seeds plan ({planned} did)");
}

#[test]
fn merge_inputs_corpus_merges_or_fails_without_panic() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("swarmseg-fuzz-replay-{}", std::process::id()));
    let files = corpus("merge_inputs");
    assert!(files.len() >= 3, "corpus has {} files", files.len());
    for (name, bytes) in &files {
        let result = std::panic::catch_unwind(|| replay::merge_inputs(bytes, &dir))
            .unwrap_or_else(|_| panic!("{name}: merging panicked"));
        match (name.as_str(), &result) {
            ("seed-two-runs", r) => assert!(r.is_ok(), "{name}: the seed merges: {r:?}"),
            ("truncated-series", r) => {
                let e = r.as_ref().expect_err("a truncated series.csv is refused");
                let e = e.to_string();
                assert!(e.contains("series.csv") && e.contains("line"), "{e}");
            }
            ("huge-total", r) => {
                let e = r
                    .as_ref()
                    .expect_err("an absurd total_runs is refused")
                    .to_string();
                assert!(e.contains("total_runs"), "{e}");
            }
            _ => {}
        }
    }
}
