//! `tools/rrd-analysis`, the Python reader of recordings, as an independent oracle for the
//! segregation error: it loads a fresh `.rrd` with Rerun's dataframe API and recomputes `M`
//! from the logged positions with scipy + shapely on every logged step. A recording whose
//! logged `M` is wrong must make it fail, so the check can tell.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;
use swarmseg::swarmseg_rerun::rerun;

/// The Python that has the analysis packages, or `None` (skipped; a failure under CI).
fn python(test: &str) -> Option<PathBuf> {
    common::outside_tool(
        test,
        "python3",
        "SWARMSEG_PYTHON",
        &["-c", "import rerun, shapely, scipy, pandas, datafusion"],
        common::PYTHON_TOOLS,
    )
}

fn analysis(python: &Path, args: &[&Path]) -> (i32, String, String) {
    let out = Command::new(python)
        .arg(common::root().join("tools/rrd-analysis"))
        .args(args)
        .env("RERUN_ANALYTICS", "0")
        .output()
        .expect("python runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swarmseg-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn logged_segregation_error_agrees_with_shapely_on_every_logged_step() {
    let Some(python) = python("rrd-analysis --check (shapely oracle)") else {
        return;
    };
    // curve-c: 5 groups, hulls overlapping a lot at first and not at all at the end.
    let dir = temp_dir("rrd-analysis");
    let rrd = dir.join("curve-c.rrd");
    let scene = common::root().join("scenes/curve-c.toml");
    let (code, _, err) = common::cli(&[
        "run",
        scene.to_str().unwrap(),
        "--steps",
        "6000",
        "--rerun",
        "save",
        rrd.to_str().unwrap(),
        "--log-every",
        "10",
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = dir.join("csv");
    let (code, out, err) = analysis(
        &python,
        &[&rrd, Path::new("--check"), Path::new("--csv"), &csv],
    );
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("601 logged steps") && out.contains("25 robots in 5 groups"),
        "{out}"
    );
    assert!(
        out.contains("segregation error on 601 logged steps"),
        "{out}"
    );
    // The tables it writes: one row per robot per logged step, one per step.
    let robots = std::fs::read_to_string(csv.join("robots.csv")).unwrap();
    assert!(robots.starts_with("step,robot,group,x,y\n"), "{robots:.80}");
    assert_eq!(robots.lines().count(), 1 + 601 * 25);
    let metrics = std::fs::read_to_string(csv.join("metrics.csv")).unwrap();
    assert!(metrics
        .lines()
        .next()
        .unwrap()
        .contains("segregation/segregation_error"));
    assert_eq!(metrics.lines().count(), 1 + 601);
}

#[test]
fn a_wrong_logged_segregation_error_fails_the_check() {
    let Some(python) = python("rrd-analysis --check (negative control)") else {
        return;
    };
    // Two groups of three whose triangles overlap in a unit square... logged with M = 0.
    let dir = temp_dir("rrd-analysis-bad");
    let rrd = dir.join("wrong.rrd");
    let rec = rerun::RecordingStreamBuilder::new("swarmseg")
        .save(&rrd)
        .unwrap();
    rec.set_time_sequence("step", 0);
    let pts = [
        (0.0, 0.0),
        (2.0, 0.0),
        (0.0, 2.0),
        (1.0, 1.0),
        (-1.0, 1.0),
        (1.0, -1.0),
    ];
    rec.log(
        "swarm/robots",
        &rerun::Points2D::new(pts).with_class_ids([0u16, 0, 0, 1, 1, 1]),
    )
    .unwrap();
    rec.log(
        "metrics/segregation/segregation_error",
        &rerun::Scalars::single(0.0),
    )
    .unwrap();
    rec.flush_blocking().unwrap();
    drop(rec);
    let (code, out, err) = analysis(&python, &[&rrd, Path::new("--check")]);
    assert_eq!(code, 1, "the check must fail:\n{out}\n{err}");
    assert!(err.contains("step 0: logged 0"), "{err}");
    // A file that is not a recording: exit 2, named.
    let junk = dir.join("junk.rrd");
    std::fs::write(&junk, b"not a recording").unwrap();
    let (code, _, err) = analysis(&python, &[&junk]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("junk.rrd"), "{err}");
}
