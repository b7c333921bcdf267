//! The `swarmseg` command end to end (in-process): run on the default scene, `--json` fields,
//! overrides, `check` round-trips, `--help` everywhere.

mod common;

use swarmseg::swarmseg_sim::Scene;

const SPEC_FIELDS: [&str; 20] = [
    "scene",
    "backend",
    "dim",
    "robots",
    "groups",
    "steps",
    "dt",
    "segregated",
    "cohesive",
    "steps_to_segregation",
    "segregation_error",
    "mixed_pairs",
    "ranks_correct",
    "b_mean",
    "b_spread",
    "min_distance",
    "collisions",
    "contacts",
    "max_applied",
    "wall_s",
];

#[test]
fn run_default_scene_human_summary() {
    let (code, out, err) = common::cli(&["run", "--steps", "300"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("curve-a [ideal, 2D, 13 robots in 3 groups, 300 steps"),
        "{out}"
    );
}

#[test]
fn robotarium_json_is_segregated_without_collisions() {
    let path = common::root().join("scenes/robotarium-holonomic.toml");
    let (code, out, err) = common::cli(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON object");
    for f in SPEC_FIELDS {
        assert!(v.get(f).is_some(), "missing field {f}");
    }
    assert_eq!(v["segregated"], true);
    assert_eq!(v["collisions"], 0);
    assert_eq!(v["robots"], 11);
    assert_eq!(v["groups"], 6);
}

/// The summary fields of walls and wheels appear where they apply and nowhere else
/// (docs/semantics.md §6): the unicycle Robotarium scene has `wall_contacts` and
/// `wheel_saturation`, on rapier `max_skid_speed` too; its holonomic twin only
/// `wall_contacts`; curve A none of the three.
#[test]
fn wall_and_wheel_fields_only_where_they_apply() {
    let json = |scene: &str, backend: &str| -> serde_json::Value {
        let path = common::root().join(format!("scenes/{scene}.toml"));
        let args = [
            "run",
            path.to_str().unwrap(),
            "--json",
            "--steps",
            "300",
            "--backend",
            backend,
        ];
        let (code, out, err) = common::cli(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let has = |v: &serde_json::Value| {
        ["wall_contacts", "wheel_saturation", "max_skid_speed"].map(|f| v.get(f).is_some())
    };
    let ideal = json("robotarium", "ideal");
    assert_eq!(has(&ideal), [true, true, false]);
    let w = ideal["wheel_saturation"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&w), "a fraction: {w}");
    assert_eq!(has(&json("robotarium", "rapier")), [true, true, true]);
    assert_eq!(
        has(&json("robotarium-holonomic", "rapier")),
        [true, false, false]
    );
    assert_eq!(has(&json("curve-a", "ideal")), [false, false, false]);
}

#[test]
fn same_seed_same_numbers_other_seed_other_numbers() {
    let run = |seed: &str| {
        let (code, out, _) = common::cli(&["run", "--steps", "2000", "--seed", seed, "--json"]);
        assert_eq!(code, 0);
        let mut v: serde_json::Value = serde_json::from_str(&out).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    assert_eq!(run("3"), run("3"));
    assert_ne!(run("3"), run("4"));
}

#[test]
fn check_prints_a_resolved_scene_that_parses_back() {
    let path = common::root().join("scenes/helicoid-3d.toml");
    let (code, out, err) = common::cli(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("# OK: 3D scene \"helicoid-3d\": 41 robots in 7 groups"),
        "{out}"
    );
    let again = Scene::from_toml_str(&out).expect("resolved scene parses");
    assert_eq!(again, common::shipped("helicoid-3d"));
}

#[test]
fn help_on_every_command() {
    for args in [
        vec!["--help"],
        vec!["run", "--help"],
        vec!["check", "--help"],
    ] {
        let (code, out, _) = common::cli(&args);
        assert_eq!(code, 0);
        assert!(out.contains("Usage"), "{args:?}: {out}");
    }
    let (code, _, err) = common::cli(&["run", "--steps", "many"]);
    assert_eq!(code, 2);
    assert!(err.contains("--steps"), "{err}");
    let (code, _, err) = common::cli(&["run", "--seed", "18446744073709551615"]);
    assert_eq!(
        code, 2,
        "a seed beyond TOML's integers is bad input, not a panic"
    );
    assert!(err.contains("--seed"), "{err}");
    let (code, _, err) = common::cli(&["run", "--steps", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("steps"), "{err}");
}

#[test]
fn a_curve_that_turns_nan_later_stops_the_run_naming_robot_step_and_d() {
    // sqrt(0.001 − d) is finite at d = 0 (so the scene is valid) and NaN once r·b > 0.001.
    let dir = std::env::temp_dir().join(format!("swarmseg-nan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("nan.toml");
    std::fs::write(
        &path,
        "dim = 2\nsteps = 5000\n[curve]\nkind = \"expr\"\nx = \"d\"\ny = \"sqrt(0.001 - d)\"\n\
         [groups]\nsizes = [3, 3]\n[init]\nhalf_extent = [0.6, 0.6]\n",
    )
    .unwrap();
    let (code, out, err) = common::cli(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 1, "{err}");
    assert!(out.is_empty(), "no garbage summary: {out}");
    assert!(
        err.contains("the curve s(d) is not finite at d = ")
            && err.contains("robot")
            && err.contains("step")
            && err.contains("curve.y"),
        "{err}"
    );
}

#[test]
fn bench_neighbors_prints_a_table_with_ratios() {
    let (code, out, err) = common::cli(&[
        "bench",
        "neighbors",
        "--n",
        "500",
        "--dim",
        "3",
        "--only",
        "auto,bvh-refit,grid,brute-force",
        "--workload",
        "uniform,clumped",
        "--budget",
        "0.05",
        "--interleave",
        "--warmup",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("3D, N = 500, uniform"), "{out}");
    assert!(out.contains("3D, N = 500, clumped"), "{out}");
    for m in ["auto", "bvh-refit", "grid", "brute-force", "× auto"] {
        assert!(out.contains(m), "{m} missing from\n{out}");
    }
    // A short step bench of 200 robots, with `extra` arguments.
    let step = |extra: &[&str]| {
        let mut args = vec!["bench", "step", "--n", "200", "--budget", "0.05"];
        args.extend_from_slice(extra);
        common::cli(&args)
    };
    let (code, out, err) = step(&[]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("ideal-step") && out.contains("rapier-bare-step"),
        "{out}"
    );
    // Interleaved, the rapier step beside the bare one: below the table, our share of the
    // rapier step from its own steps, and the old measure against the bare step, labelled as
    // the bound it is.
    let (code, out, err) = step(&[
        "--only",
        "rapier-step,rapier-bare-step",
        "--interleave",
        "--warmup",
        "2",
    ]);
    assert_eq!(code, 0, "{err}");
    let ours = "ours / rapier's, (rapier-step − rapier-physics) / rapier-physics: ";
    let bare = "(rapier-step − rapier-bare-step) / rapier-bare-step: ";
    // The numbers after `prefix` on its line, up to the first `;` or `over`.
    let numbers = |out: &str, prefix: &str| -> Vec<f64> {
        let line = out.lines().find(|l| l.starts_with(prefix));
        line.unwrap_or_else(|| panic!("no {prefix:?} line in\n{out}"))
            .trim_start_matches(prefix)
            .split(';')
            .next()
            .unwrap()
            .split(", ")
            .filter_map(|v| v.split_whitespace().next()?.parse().ok())
            .collect()
    };
    let shares = numbers(&out, bare);
    assert!(
        shares.len() == 2 && shares.iter().all(|v| v.is_finite() && *v > -1.0),
        "{out}"
    );
    assert!(out.contains("a lower bound on our share"), "{out}");
    let share = numbers(&out, ours);
    assert!(share.len() == 1 && share[0] > 0.0, "{out}");
    assert!(out.contains("broad-phase rebuilds among them"), "{out}");
    // rapier-physics is made from rapier-step's steps: asked alone, rapier-step comes too.
    let (code, out, err) = step(&["--only", "rapier-physics"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("rapier-step") && out.contains(ours) && !out.contains(bare),
        "{out}"
    );
}

#[test]
fn bench_csv_keeps_the_rows_and_bench_table_remakes_the_doc_table() {
    let dir = std::env::temp_dir().join(format!("swarmseg-bench-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("rows.csv");
    let (code, out, err) = common::cli(&[
        "bench",
        "step",
        "--n",
        "200",
        "--budget",
        "0.05",
        "--only",
        "rapier-step,rapier-physics,rapier-crowd-step",
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote "), "{out}");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("bench,dim,n,workload,method,"), "{text}");
    assert_eq!(text.lines().count(), 4, "a header and three rows:\n{text}");
    let (code, table, err) = common::cli(&["bench", "table", csv.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for row in [
        "| | 2D, 200 |",
        "| `rapier-step` (mean) | ",
        "| `rapier-physics` (mean) | ",
        "| **ours / rapier's**, (step − own) / own | **",
        "| contacts a robot, crowd | ",
        "| deepest overlap, crowd (% of R) | ",
    ] {
        assert!(table.contains(row), "{row:?} missing from\n{table}");
    }
    // The share the table shows is the one the bench printed.
    let printed = out
        .lines()
        .find_map(|l| {
            l.strip_prefix("ours / rapier's, (rapier-step − rapier-physics) / rapier-physics: ")
        })
        .and_then(|rest| rest.split(',').next())
        .unwrap_or_else(|| panic!("no share line in\n{out}"));
    assert!(
        table.contains(&format!("**{printed}**")),
        "{printed}\n{table}"
    );

    // Bad input: exit 2, nothing timed, nothing written.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, "bench,dim\nstep,two\n").unwrap();
    let missing_dir = dir.join("no-such-folder").join("rows.csv");
    for args in [
        vec![
            "bench",
            "step",
            "--n",
            "200",
            "--csv",
            missing_dir.to_str().unwrap(),
        ],
        vec![
            "bench",
            "neighbors",
            "--n",
            "200",
            "--csv",
            dir.to_str().unwrap(),
        ],
        vec!["bench", "table"],
        vec!["bench", "table", bad.to_str().unwrap()],
        vec!["bench", "table", dir.join("absent.csv").to_str().unwrap()],
    ] {
        let (code, out, err) = common::cli(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}: {out}");
        assert!(
            err.contains("csv") || err.contains("files"),
            "{args:?}: {err}"
        );
    }
    assert!(!missing_dir.exists());
    let (_, _, err) = common::cli(&["bench", "table", bad.to_str().unwrap()]);
    assert!(err.contains("bad.csv") && err.contains("line 2"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bench_rejects_bad_arguments_with_exit_2() {
    let cases: [&[&str]; 9] = [
        &["bench", "neighbors", "--n", "1"],
        &["bench", "step", "--workload", "clumped"],
        &["bench", "step", "--warmup", "1000000"],
        &["bench", "neighbors", "--warmup", "1000000"],
        &["bench", "neighbors", "--workload", "galaxy"],
        &["bench", "step", "--n", "1000,100000000000"],
        &["bench", "neighbors", "--only", "octree"],
        &["bench", "step", "--budget", "-1"],
        &[
            "bench",
            "report",
            "--criterion",
            "/nonexistent/criterion",
            "--out",
            "/tmp/x",
        ],
    ];
    for args in cases {
        let (code, out, err) = common::cli(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?}");
    }
    let (_, _, err) = common::cli(&["bench", "neighbors", "--only", "octree"]);
    assert!(err.contains("octree") && err.contains("bvh-refit"), "{err}");
}

#[test]
fn bench_report_fits_exponents_and_draws() {
    let dir = std::env::temp_dir().join(format!("swarmseg-report-{}", std::process::id()));
    let crit = dir.join("criterion");
    for (method, n, ns) in [
        ("grid", 1000, 1.0e5),
        ("grid", 10000, 1.0e6),
        ("auto", 1000, 2.0e5),
        ("auto", 10000, 4.0e6),
    ] {
        let d = crit
            .join("neighbors-2d")
            .join(method)
            .join(n.to_string())
            .join("new");
        std::fs::create_dir_all(&d).unwrap();
        std::fs::write(
            d.join("estimates.json"),
            format!(r#"{{"mean": {{"point_estimate": {ns}}}}}"#),
        )
        .unwrap();
    }
    let out_dir = dir.join("out");
    let (code, _, err) = common::cli(&[
        "bench",
        "report",
        "--criterion",
        crit.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let md = std::fs::read_to_string(out_dir.join("benchmarks-tables.md")).unwrap();
    // grid: ×10 time for ×10 robots (exponent 1.00), ratio 0.50 then 0.25 to auto (×20: 1.30).
    assert!(
        md.contains("| grid | 100.0 µs (0.50) | 1.000 ms (0.25) | 1.00 |"),
        "{md}"
    );
    assert!(
        md.contains("| auto | 200.0 µs (1.00) | 4.000 ms (1.00) | 1.30 |"),
        "{md}"
    );
    assert!(out_dir.join("neighbors-2d.png").exists());
    // Its results.csv gives the same report again (how docs/benchmarks.md is checked).
    let again = dir.join("again");
    let csv = out_dir.join("results.csv");
    let (code, _, err) = common::cli(&[
        "bench",
        "report",
        "--results",
        csv.to_str().unwrap(),
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        std::fs::read_to_string(again.join("benchmarks-tables.md")).unwrap(),
        md
    );
    // A bad results.csv: exit 2, the file and line named, nothing written.
    for (text, names) in [
        (
            "group,method,n,mean_s\nneighbors-2d,grid,1000\n",
            ":2: expected 4 fields",
        ),
        (
            "group,method,n,mean_s\nneighbors-2d,grid,ten,1e-3\n",
            ":2: n:",
        ),
        (
            "group,method,n,mean_s\nneighbors-2d,grid,10,1e-3\nneighbors-2d,grid,10,-1\n",
            ":3: mean_s",
        ),
        (
            "group,method,n,mean_s\nneighbors-2d,grid,10,1e-3\nneighbors-2d,grid,10,2e-3\n",
            ":3: neighbors-2d grid at n = 10 given twice",
        ),
        ("g,m,n\n", ":1: expected the header"),
        (
            "group,method,n,mean_s\nfig2,grid,10,1e-3\n",
            ":2: expected a neighbors-* or step-* group",
        ),
    ] {
        let bad = dir.join("bad.csv");
        std::fs::write(&bad, text).unwrap();
        let nowhere = dir.join("nowhere");
        let (code, out, err) = common::cli(&[
            "bench",
            "report",
            "--results",
            bad.to_str().unwrap(),
            "--out",
            nowhere.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{text:?}: {err}");
        assert!(
            out.is_empty() && err.contains("bad.csv") && err.contains(names),
            "{text:?}: {err}"
        );
        assert!(!nowhere.exists(), "{text:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// In a build without the `rerun` feature (`--no-default-features`, as the benches build),
/// `--rerun` is refused with exit code 2 before anything runs. `.ci/run` runs this test so.
#[cfg(not(feature = "rerun"))]
#[test]
fn a_build_without_rerun_refuses_the_option() {
    let (code, out, err) = common::cli(&["run", "--steps", "10", "--rerun", "spawn"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty());
    assert!(err.contains("without Rerun support"), "{err}");
}
