//! Any bytes fed to the scene parser: it must return a scene or an error, never panic, and a
//! scene it accepts must print (`to_toml`) to TOML that parses back to the same scene.
#![no_main]

use libfuzzer_sys::fuzz_target;
use swarmseg_sim::Scene;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(scene) = Scene::from_toml_str(text) {
        let again = Scene::from_toml_str(&scene.to_toml()).expect("to_toml parses back");
        assert_eq!(scene, again, "to_toml round trip");
    }
});
