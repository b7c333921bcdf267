//! Any bytes as a shard folder (`manifest.json`, `runs.csv`, `series.csv` separated by
//! `swarmseg_study::replay::SEPARATOR`): merged and reported, it must succeed or fail with an
//! error — never panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = std::env::temp_dir().join(format!("swarmseg-fuzz-merge-{}", std::process::id()));
    let _ = swarmseg_study::replay::merge_inputs(data, &dir);
});
