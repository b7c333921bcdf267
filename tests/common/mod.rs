//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use std::path::PathBuf;
use swarmseg::swarmseg_sim::Scene;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped scene `scenes/NAME.toml`.
pub fn shipped(name: &str) -> Scene {
    Scene::load(&root().join("scenes").join(format!("{name}.toml")))
        .expect("shipped scene is valid")
}

/// Runs the CLI in-process: (exit code, stdout, stderr).
pub fn cli(args: &[&str]) -> (i32, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let mut argv = vec!["swarmseg"];
    argv.extend_from_slice(args);
    let code = swarmseg::swarmseg_cli::main_with(argv, &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

/// A minimal valid 2D scene to mutate in tests.
pub const BASE_SCENE: &str = r#"
name = "base"
dim = 2
seed = 1
steps = 100
dt = 0.01

[curve]
kind = "line"

[groups]
sizes = [2, 3]
"#;
