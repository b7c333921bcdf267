//! The `santos2014` baseline in the harness: it segregates curve A's swarm on both backends
//! (the balanced case), its summary has nulls where the curve controller's estimates would be,
//! a sweep over `controller.kind` runs both controllers on one base scene, and mixed or bad
//! parameters are refused by key.

use crate::common;

use swarmseg::swarmseg_core::{ControllerKind, Neighbourhood};
use swarmseg::swarmseg_sim::scene::MAX_GLOBAL_ROBOTS;
use swarmseg::swarmseg_sim::{run_scene, BackendKind, Scene};
use swarmseg::swarmseg_study::Sweep;

#[test]
fn segregates_curve_a_swarm_on_both_backends() {
    let scene = common::shipped("santos2014-curve-a")
        .with_steps(4000)
        .unwrap();
    for backend in [BackendKind::Ideal, BackendKind::Rapier] {
        let s = run_scene(&scene.with_backend(backend).unwrap()).unwrap();
        assert!(
            s.segregated && s.cohesive && s.mixed_pairs == 0,
            "{backend:?}: {s:?}"
        );
        let from = s.steps_to_segregation.expect("segregated to the end");
        assert!(from < 4000, "{backend:?}: {s:?}");
        assert_eq!(s.collisions, 0, "{backend:?}: {s:?}");
        // No ranks, no segregation distance: null, not a made-up value.
        assert_eq!((s.ranks_correct, s.b_mean, s.b_spread), (None, None, None));
    }
}

#[test]
fn the_2014_setting_follows_its_paper_s_time_course() {
    // The paper's set-up (150 robots, 5 types, d_AA = 2, d_AB = 5, a 10 m start) with the
    // fitted α = 24: one run's M, in the paper's convention (half the ordered-pair sum), starts
    // near the paper's 590, is within docs/baselines.md's target of the paper's 100 at
    // iteration 100 and of its ≈ 1 at iteration 300 (the mean over 100 runs is the doc's).
    let scene = common::shipped("santos2014-paper");
    let mut sim = swarmseg::swarmseg_sim::Simulation::<2>::new(&scene).unwrap();
    let m = |sim: &swarmseg::swarmseg_sim::Simulation<2>| sim.summary(0.0).segregation_error / 2.0;
    let start = m(&sim);
    let mut at = Vec::new();
    for step in 1..=299 {
        sim.step().unwrap();
        if step == 99 || step == 299 {
            at.push(m(&sim));
        }
    }
    println!(
        "M: {start:.1} at the start, {:.1} at iteration 100, {:.1} at 300",
        at[0], at[1]
    );
    assert!((start - 590.0).abs() <= 0.25 * 590.0, "{start}");
    // One run spreads more than the mean (its sd is ~50 at iteration 100).
    assert!(at[0] < 300.0 && at[0] < 0.5 * start, "{at:?}");
    assert!(at[1] <= 15.0, "{at:?}");
}

#[test]
fn json_summary_has_nulls_for_what_does_not_apply() {
    let path = common::root().join("scenes/santos2014-curve-a.toml");
    let (code, out, err) = common::cli(&["run", path.to_str().unwrap(), "--steps", "50", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for key in ["ranks_correct", "b_mean", "b_spread"] {
        assert!(v[key].is_null(), "{key}: {}", v[key]);
    }
    assert!(v["segregation_error"].is_number());
    // The text summary leaves them out rather than printing 0.
    let (code, out, _) = common::cli(&["run", path.to_str().unwrap(), "--steps", "50"]);
    assert_eq!(code, 0);
    assert!(
        !out.contains("ranks correct") && !out.contains("b mean"),
        "{out}"
    );
    let (code, out, _) = common::cli(&["check", path.to_str().unwrap()]);
    assert_eq!(code, 0);
    assert!(out.contains("controller santos2014"), "{out}");
}

#[test]
fn compiled_scene_prints_back_to_itself() {
    let scene = common::shipped("santos2014-curve-a");
    let again = Scene::from_toml_str(&scene.to_toml()).unwrap();
    assert_eq!(scene, again);
    match scene.controller_kind() {
        ControllerKind::Santos2014(p) => {
            assert_eq!((p.alpha, p.d_same, p.d_other), (1.0, 0.4, 1.6));
            assert_eq!(p.neighbourhood, Neighbourhood::Global);
        }
        other => panic!("{other:?}"),
    }
    // A curve scene does not grow baseline keys.
    let curve = common::shipped("curve-a");
    assert!(!curve.to_toml().contains("d_same"));
    assert!(curve.controller_kind().is_curve());
}

const SANTOS: &str = r#"
name = "s"
dim = 2
steps = 10
[controller]
kind = "santos2014"
[groups]
sizes = [2, 3]
"#;

fn refused(text: &str, key: &str, needle: &str) {
    let e = Scene::from_toml_str(text).expect_err(text);
    assert_eq!(e.key.as_deref(), Some(key), "{e}");
    assert!(e.to_string().contains(needle), "{e}");
}

#[test]
fn bad_and_mixed_parameters_are_named() {
    Scene::from_toml_str(SANTOS).expect("defaults are valid");
    let with = |line: &str| {
        SANTOS.replace(
            "kind = \"santos2014\"",
            &format!("kind = \"santos2014\"\n{line}"),
        )
    };
    refused(
        &with("d_same = 5.0"),
        "controller.d_same",
        "smaller than d_other",
    );
    refused(
        &with("d_same = 2.0\nd_other = 2.0"),
        "controller.d_same",
        "smaller than d_other",
    );
    refused(&with("alpha = -1.0"), "controller.alpha", "");
    refused(&with("d_other = 0.0"), "controller.d_other", "");
    refused(
        &with("neighbourhood = \"everyone\""),
        "controller.neighbourhood",
        "global",
    );
    // Keys of the curve controller.
    for key in [
        "gamma", "q_col", "delta_b", "k_b", "c_in", "u_max", "delta_w",
    ] {
        refused(
            &with(&format!("{key} = 1.0")),
            &format!("controller.{key}"),
            "santos2014",
        );
    }
    refused(
        &format!("{SANTOS}\n[curve]\nkind = \"line\"\n"),
        "curve",
        "santos2014",
    );
    refused(
        &format!("{SANTOS}\n[topology]\nkind = \"ring\"\n"),
        "topology",
        "santos2014",
    );
    // Keys of the baseline on the curve controller.
    let curve = format!("{}\n[controller]\nd_same = 0.5\n", common::BASE_SCENE);
    refused(&curve, "controller.d_same", "santos2014");
    refused(
        &SANTOS.replace("santos2014", "santos"),
        "controller.kind",
        "expected \"curve\" or \"santos2014\"",
    );
    // The global sums are O(N²): a stated bound, and the way out named.
    let big = SANTOS.replace(
        "sizes = [2, 3]",
        &format!("sizes = [{}, 1]", MAX_GLOBAL_ROBOTS),
    );
    refused(&big, "controller.neighbourhood", "local");
    let local = big.replace(
        "kind = \"santos2014\"",
        "kind = \"santos2014\"\nneighbourhood = \"local\"",
    );
    Scene::from_toml_str(&local.replace(
        "steps = 10",
        "steps = 10\n[init]\nhalf_extent = [60.0, 60.0]",
    ))
    .expect("local has no such bound");
    // Below √3/9 the potential is not convex: a warning, not an error.
    let soft = Scene::from_toml_str(&with("d_same = 0.1")).unwrap();
    assert!(
        soft.warnings()
            .iter()
            .any(|w| w.contains("d_same") && w.contains("convex")),
        "{:?}",
        soft.warnings()
    );
    // Through the CLI: exit 2, the key named.
    let dir = std::env::temp_dir().join(format!("swarmseg-santos-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("bad.toml");
    std::fs::write(&file, with("gamma = 3.0")).unwrap();
    let (code, _, err) = common::cli(&["run", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("controller.gamma"), "{err}");
}

#[test]
fn a_sweep_over_controller_kind_runs_both_on_one_base() {
    let base = common::root().join("scenes/curve-a.toml");
    let text = format!(
        "base = {:?}\nruns = 2\nseed = 3\npaired = true\nsteps = 100\n[vary]\n\"controller.kind\" = [\"curve\", \"santos2014\"]\n",
        base.to_str().unwrap()
    );
    let sweep = Sweep::from_toml_str(&text, &common::root()).unwrap();
    let kinds: Vec<&str> = sweep
        .runs
        .iter()
        .map(|r| r.scene.controller_kind().name())
        .collect();
    assert_eq!(kinds, ["curve", "curve", "santos2014", "santos2014"]);
    // The same swarms in both (paired seeds: the same placement).
    let start = |k: usize| sweep.runs[k].scene.initial_positions().unwrap();
    assert_eq!(start(0), start(2));
    assert_eq!(start(1), start(3));
    // Parameters of the baseline come with its case; a curve gain set for it is refused.
    let cases = format!(
        "base = {:?}\nruns = 1\nsteps = 100\n[[cases]]\nlabel = \"b\"\nset = {{ \"controller.kind\" = \"santos2014\", \"controller.gamma\" = 2.0 }}\n",
        base.to_str().unwrap()
    );
    let e = Sweep::from_toml_str(&cases, &common::root()).expect_err("gamma with santos2014");
    assert!(e.to_string().contains("controller.gamma"), "{e}");
}

#[test]
fn matches_an_independent_numpy_integration() {
    // tools/santos2014-reference integrates the same law with NumPy (and measures M with
    // shapely), sharing nothing with the Rust code: from one start, both must agree on M.
    let Some(python) = common::outside_tool(
        "santos2014::matches_an_independent_numpy_integration",
        "python3",
        "SWARMSEG_PYTHON",
        &["-c", "import numpy, shapely"],
        common::PYTHON_TOOLS,
    ) else {
        return;
    };
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::SmallRng::seed_from_u64(11);
    let (groups, per) = (4usize, 10usize);
    let mut points = Vec::new();
    while points.len() < groups * per {
        let p: [f64; 2] = [rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0)];
        if points
            .iter()
            .all(|q: &[f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]) > 0.1)
        {
            points.push(p);
        }
    }
    let dir = std::env::temp_dir().join(format!("swarmseg-santos-ref-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv: String = points
        .iter()
        .enumerate()
        .map(|(i, p)| format!("{:?},{:?},{}\n", p[0], p[1], i / per))
        .collect();
    std::fs::write(dir.join("start.csv"), csv).unwrap();
    let positions: Vec<String> = points
        .iter()
        .map(|p| format!("[{:?}, {:?}]", p[0], p[1]))
        .collect();
    let scene = Scene::from_toml_str(&format!(
        "dim = 2\nsteps = 10\ndt = 0.01\n[controller]\nkind = \"santos2014\"\nalpha = 1.0\nd_same = 0.8\nd_other = 2.0\n\
         [groups]\nsizes = [{per}, {per}, {per}, {per}]\n[init]\nkind = \"explicit\"\npositions = [{}]\n[robot]\nradius = 0.01\n",
        positions.join(", ")
    ))
    .unwrap();
    let out = std::process::Command::new(&python)
        .arg(common::root().join("tools/santos2014-reference"))
        .args(["--positions", dir.join("start.csv").to_str().unwrap()])
        .args([
            "--steps",
            "300",
            "--integrator",
            "euler",
            "--report",
            "0,100,300",
        ])
        .args(["--alpha", "1", "--d-same", "0.8", "--d-other", "2.0"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    let mut compared = Vec::new();
    // One run, stopped at each reported step (the reference reports them in order).
    let mut sim =
        swarmseg::swarmseg_sim::Simulation::<2>::new(&scene.with_steps(300).unwrap()).unwrap();
    for line in text.lines() {
        let (step, m) = line.split_once(' ').unwrap();
        let (step, m): (u64, f64) = (step.parse().unwrap(), m.parse().unwrap());
        while sim.steps_done() < step {
            sim.step().unwrap();
        }
        let ours = sim.summary(0.0).segregation_error;
        assert!(
            (ours - m).abs() <= 1e-6 * m.max(1.0),
            "step {step}: swarmseg M = {ours}, NumPy/shapely M = {m}"
        );
        compared.push(m);
    }
    assert_eq!(compared.len(), 3, "{text}");
    // The swarm moves and is still mixing at every compared step: a real comparison.
    assert!(compared.iter().all(|&m| m > 0.1), "{text}");
    assert!(compared[0] != compared[2], "{text}");
}

#[test]
fn the_figure_script_draws_the_three_curves_and_refuses_bad_input() {
    let Some(python) = common::outside_tool(
        "santos2014::the_figure_script_draws_the_three_curves_and_refuses_bad_input",
        "python3",
        "SWARMSEG_PYTHON",
        &["-c", "import matplotlib"],
        common::PYTHON_TOOLS,
    ) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("swarmseg-santos-fig-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let script = common::root().join("tools/santos2014-figure");
    let steps = common::root().join("docs/santos2014-paper/steps.csv");
    let png = dir.join("fig.png");
    let run = |args: &[&std::path::Path]| {
        std::process::Command::new(&python)
            .arg(&script)
            .args(args)
            .output()
            .unwrap()
    };
    let out = run(&[&steps, &png]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&png).unwrap();
    assert!(
        bytes.starts_with(b"\x89PNG") && bytes.len() > 20_000,
        "{}",
        bytes.len()
    );
    // A steps.csv without the three type counts (the robustness study's) is refused, exit 2.
    let other = common::root().join("docs/robustness/runs.csv");
    let out = run(&[&other, &dir.join("bad.png")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("santos2014-figure:"), "{err}");
    assert!(!dir.join("bad.png").exists());
}
