//! Any text as a sweep file over the shipped scene `scenes/curve-a.toml`: planned (nothing
//! runs), it must plan or fail with an error — never panic, never exhaust memory.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/curve-a.toml");
    let _ = swarmseg_study::replay::sweep_file(text, &base);
});
