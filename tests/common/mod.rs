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

/// True under CI: the environment variable `CI` is set to anything but empty, `0` or `false`
/// (`.ci/run` sets `CI=true`). There a test that needs an outside tool fails when the tool is
/// missing, so nothing silently stops being tested.
pub fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

/// An outside program a test needs (the Rerun CLI, a Python with the analysis packages), found
/// the way a user's shell finds it: the path in the environment variable `override_var` if
/// set, else the first `name` on `PATH`. It must answer `probe` (e.g. `--version`) with
/// success. When it is missing or broken: under CI ([`under_ci`]) the test fails; elsewhere
/// the test says so on the terminal (past the test harness's output capture) and is skipped,
/// by returning `None`.
pub fn outside_tool(
    test: &str,
    name: &str,
    override_var: &str,
    probe: &[&str],
    install: &str,
) -> Option<PathBuf> {
    let found = std::env::var_os(override_var)
        .map(PathBuf::from)
        .or_else(|| {
            std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
                .map(|dir| dir.join(name))
                .find(|p| p.is_file())
        });
    let problem = match &found {
        None => format!("`{name}` is not on PATH (nor given in {override_var})"),
        Some(path) => match std::process::Command::new(path)
            .args(probe)
            .env("RERUN_ANALYTICS", "0")
            .output()
        {
            Ok(out) if out.status.success() => return found,
            Ok(out) => format!(
                "`{} {}` failed: {}",
                path.display(),
                probe.join(" "),
                String::from_utf8_lossy(&out.stderr).trim()
            ),
            Err(e) => format!("cannot run {}: {e}", path.display()),
        },
    };
    if under_ci() {
        panic!("{test}: {problem}; CI must install it ({install})");
    }
    use std::io::Write;
    // Straight to the terminal: the harness captures only print!/eprint!.
    let _ = writeln!(
        std::io::stderr(),
        "\n*** SKIPPED {test}: {problem}.\n*** Install it to run this test: {install}\n*** (under CI=true this is a failure)"
    );
    None
}

/// How to install every Python tool the tests use (pinned).
pub const PYTHON_TOOLS: &str = "python3 -m pip install -r tools/requirements.txt";

/// A sweep file over curve-a with `body`, written into `dir`, refused by `swarmseg sweep`: exit
/// 2, the message holds every needle, nothing printed and the output folder not created.
pub fn sweep_refused(dir: &std::path::Path, body: &str, needles: &[&str]) {
    let spec = dir.join("sweep.toml");
    let base = root().join("scenes/curve-a.toml");
    std::fs::write(
        &spec,
        format!("base = {:?}\n{body}", base.to_str().unwrap()),
    )
    .unwrap();
    let out = dir.join("never");
    let (code, stdout, err) = cli(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{body}: {err}");
    for needle in needles {
        assert!(
            err.contains(needle),
            "{body}: should name {needle:?}: {err}"
        );
    }
    assert!(
        stdout.is_empty() && !out.exists(),
        "{body}: nothing written"
    );
}
