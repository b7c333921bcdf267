//! The real `swarmseg` binary: exit codes and streams as a shell sees them.

use std::process::Command;

fn swarmseg() -> Command {
    Command::new(env!("CARGO_BIN_EXE_swarmseg"))
}

#[test]
fn bad_scene_exits_2_without_panic() {
    let dir = std::env::temp_dir().join(format!("swarmseg-bin-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "dim = 2\n[curve]\nkind = \"line\"\n[groups]\nsizes = [2]\n[controller]\nc_in = 0.5\n",
    )
    .unwrap();
    let out = swarmseg()
        .args(["run", path.to_str().unwrap(), "--json"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("controller.c_in"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn default_run_succeeds_and_prints_json() {
    let out = swarmseg()
        .args(["run", "--steps", "200", "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.trim_start().starts_with('{') && text.contains("\"scene\": \"curve-a\""),
        "{text}"
    );
    // Not a terminal: no progress bar on stderr.
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
