//! Every rejection of docs/semantics.md §5: the CLI exits with code 2, the message names the key (or the
//! line), nothing is written to stdout, and nothing panics. Plus the assumption-(v) warning.

use crate::common;

use std::path::PathBuf;
use swarmseg::swarmseg_sim::Scene;

#[derive(Clone, Copy)]
struct Parts<'a> {
    top: &'a str,
    curve: &'a str,
    groups: &'a str,
    rest: &'a str,
}

const DEFAULT: Parts<'static> = Parts {
    top: "dim = 2\nsteps = 10\ndt = 0.01",
    curve: "kind = \"line\"",
    groups: "sizes = [2, 3]",
    rest: "",
};

fn text(p: &Parts<'_>) -> String {
    format!(
        "{}\n[curve]\n{}\n[groups]\n{}\n{}\n",
        p.top, p.curve, p.groups, p.rest
    )
}

fn write_temp(name: &str, body: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swarmseg-scene-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, body).unwrap();
    path
}

/// Asserts both `check` and `run --json` reject `body` with exit 2 and every `needles` in the
/// message.
fn rejected(case: &str, body: &str, needles: &[&str]) {
    let path = write_temp(case, body);
    let p = path.to_str().unwrap();
    for args in [vec!["check", p], vec!["run", p, "--json"]] {
        let (code, out, err) = common::cli(&args);
        assert_eq!(code, 2, "{case}: exit code for {args:?}; stderr: {err}");
        assert!(out.is_empty(), "{case}: nothing on stdout, got {out}");
        for needle in needles {
            assert!(
                err.contains(needle),
                "{case}: message should contain {needle:?}: {err}"
            );
        }
        assert!(!err.contains("panicked"), "{case}: {err}");
    }
}

#[test]
fn unknown_keys() {
    let top = format!("{}\ncolour = 3", DEFAULT.top);
    rejected(
        "unknown-top",
        &text(&Parts {
            top: &top,
            ..DEFAULT
        }),
        &["colour", "line"],
    );
    rejected(
        "unknown-nested",
        &text(&Parts {
            rest: "[controller]\ncc = 1.0",
            ..DEFAULT
        }),
        &["cc", "line"],
    );
    rejected(
        "unknown-table",
        &text(&Parts {
            rest: "[physic]\nfriction = 0.1",
            ..DEFAULT
        }),
        &["physic"],
    );
}

#[test]
fn wrong_types() {
    rejected(
        "type-dt",
        &text(&Parts {
            top: "dim = 2\ndt = \"fast\"",
            ..DEFAULT
        }),
        &["dt", "line 2"],
    );
    rejected(
        "type-dim",
        &text(&Parts {
            top: "dim = 2.5",
            ..DEFAULT
        }),
        &["dim", "line 1"],
    );
    rejected(
        "type-sizes",
        &text(&Parts {
            groups: "sizes = \"3\"",
            ..DEFAULT
        }),
        &["sizes"],
    );
}

#[test]
fn non_finite_numbers() {
    rejected(
        "nan-c",
        &text(&Parts {
            rest: "[controller]\nc = nan",
            ..DEFAULT
        }),
        &["controller.c", "finite"],
    );
    rejected(
        "inf-dt",
        &text(&Parts {
            top: "dim = 2\ndt = inf",
            ..DEFAULT
        }),
        &["dt", "finite"],
    );
    rejected(
        "inf-center",
        &text(&Parts {
            rest: "[init]\ncenter = [0.0, -inf]",
            ..DEFAULT
        }),
        &["init.center[1]", "finite"],
    );
}

#[test]
fn dim_and_vector_lengths() {
    rejected(
        "dim-4",
        &text(&Parts {
            top: "dim = 4",
            ..DEFAULT
        }),
        &["dim", "2 or 3"],
    );
    rejected(
        "dim-missing",
        &text(&Parts {
            top: "steps = 10",
            ..DEFAULT
        }),
        &["dim", "required"],
    );
    rejected(
        "center-len",
        &text(&Parts {
            rest: "[init]\ncenter = [0.0, 0.0, 0.0]",
            ..DEFAULT
        }),
        &["init.center", "2 components"],
    );
    rejected(
        "explicit-len",
        &text(&Parts {
            groups: "sizes = [1, 1]",
            rest: "[init]\nkind = \"explicit\"\npositions = [[0.0, 0.0], [1.0]]",
            ..DEFAULT
        }),
        &["init.positions[1]"],
    );
    rejected(
        "explicit-count",
        &text(&Parts {
            rest: "[init]\nkind = \"explicit\"\npositions = [[0.0, 0.0]]",
            ..DEFAULT
        }),
        &["init.positions", "5 robots"],
    );
    rejected(
        "curve-dim",
        &text(&Parts {
            curve: "kind = \"helicoid\"",
            ..DEFAULT
        }),
        &["curve.kind", "3D"],
    );
}

#[test]
fn radii_order() {
    rejected(
        "c_in-ge-c_out",
        &text(&Parts {
            rest: "[controller]\nc_in = 0.2\nc_out = 0.15",
            ..DEFAULT
        }),
        &["controller.c_in", "c_out"],
    );
    rejected(
        "c_out-ge-c",
        &text(&Parts {
            rest: "[controller]\nc = 0.15\nc_out = 0.15\nc_in = 0.1",
            ..DEFAULT
        }),
        &["controller.c_out"],
    );
    rejected(
        "radius",
        &text(&Parts {
            rest: "[robot]\nradius = 0.06",
            ..DEFAULT
        }),
        &["robot.radius", "c_in"],
    );
}

#[test]
fn time_step() {
    rejected(
        "dt-zero",
        &text(&Parts {
            top: "dim = 2\ndt = 0.0",
            ..DEFAULT
        }),
        &["dt", "greater than 0"],
    );
    rejected(
        "dt-negative",
        &text(&Parts {
            top: "dim = 2\ndt = -0.01",
            ..DEFAULT
        }),
        &["dt"],
    );
    rejected(
        "substeps-zero",
        &text(&Parts {
            top: "dim = 2\nsubsteps = 0",
            ..DEFAULT
        }),
        &["substeps"],
    );
}

#[test]
fn groups() {
    rejected(
        "empty-groups",
        &text(&Parts {
            groups: "sizes = []",
            ..DEFAULT
        }),
        &["groups.sizes", "at least one"],
    );
    rejected(
        "zero-size",
        &text(&Parts {
            groups: "sizes = [2, 0]",
            ..DEFAULT
        }),
        &["groups.sizes[1]"],
    );
    rejected(
        "repeated-order",
        &text(&Parts {
            groups: "sizes = [2, 3, 1]\norder = [4, 1, 4]",
            ..DEFAULT
        }),
        &["groups.order", "repeated"],
    );
    rejected(
        "names-count",
        &text(&Parts {
            groups: "sizes = [2, 3]\nnames = [\"a\"]",
            ..DEFAULT
        }),
        &["groups.names"],
    );
}

#[test]
fn expressions() {
    rejected(
        "expr-parse",
        &text(&Parts {
            curve: "kind = \"expr\"\nx = \"5*d*cos(\"\ny = \"d\"",
            ..DEFAULT
        }),
        &["curve.x", "parse"],
    );
    rejected(
        "expr-infinite",
        &text(&Parts {
            curve: "kind = \"expr\"\nx = \"d\"\ny = \"1/d\"",
            ..DEFAULT
        }),
        &["curve.y", "not finite at d = 0"],
    );
    rejected(
        "expr-missing",
        &text(&Parts {
            curve: "kind = \"expr\"\nx = \"d\"",
            ..DEFAULT
        }),
        &["curve.y", "required"],
    );
    rejected(
        "expr-variable",
        &text(&Parts {
            curve: "kind = \"expr\"\nx = \"t\"\ny = \"d\"",
            ..DEFAULT
        }),
        &["curve.x", "`t`"],
    );
    rejected(
        "curve-unknown",
        &text(&Parts {
            curve: "kind = \"spiral\"",
            ..DEFAULT
        }),
        &["curve.kind", "spiral"],
    );
}

#[test]
fn placement_and_consensus() {
    rejected(
        "box-too-small",
        &text(&Parts {
            groups: "sizes = [50, 50]",
            rest: "[init]\nhalf_extent = [0.3, 0.3]",
            ..DEFAULT
        }),
        &["init.half_extent", "too small"],
    );
    rejected(
        "unstable-consensus",
        &text(&Parts {
            rest: "[controller]\nk_b = 30.0\n[topology]\nkind = \"complete\"",
            ..DEFAULT
        }),
        &["controller.k_b", "unstable consensus"],
    );
    rejected(
        "too-many-extra-edges",
        &text(&Parts {
            rest: "[topology]\nextra_edges = 100",
            ..DEFAULT
        }),
        &["topology.extra_edges"],
    );
}

#[test]
fn neighbor_search_settings() {
    for (case, rest, needles) in [
        (
            "method",
            "[neighbors]\nmethod = \"octree\"",
            &["neighbors.method", "octree"][..],
        ),
        (
            "skin-negative",
            "[neighbors]\nskin = -0.1",
            &["neighbors.skin"],
        ),
        (
            "skin-huge",
            "[neighbors]\nskin = 50.0",
            &["neighbors.skin", "10·c"],
        ),
        ("skin-type", "[neighbors]\nskin = \"wide\"", &["skin"]),
    ] {
        rejected(
            &format!("neighbors-{case}"),
            &text(&Parts { rest, ..DEFAULT }),
            needles,
        );
    }
}

/// Every bad `[robot]` drive key, `init.headings`, `[arena]` and `groups.colors`, by name.
#[test]
fn drive_arena_and_colour_keys() {
    const UNI: &str = "[robot]\ndrive = \"unicycle\"";
    let unicycle = |extra: &str| format!("{UNI}\n{extra}");
    let cases: Vec<(&str, Parts<'_>, String, Vec<&str>)> = vec![
        (
            "drive-unknown",
            DEFAULT,
            "[robot]\ndrive = \"tracked\"".into(),
            vec!["robot.drive", "tracked"],
        ),
        (
            "drive-type",
            DEFAULT,
            "[robot]\ndrive = 2".into(),
            vec!["drive"],
        ),
        (
            "drive-3d",
            Parts {
                top: "dim = 3\nsteps = 10\ndt = 0.01",
                curve: "kind = \"line3d\"",
                ..DEFAULT
            },
            UNI.into(),
            vec!["robot.drive", "dim = 2"],
        ),
        (
            "wheel-on-holonomic",
            DEFAULT,
            "[robot]\nwheel_radius = 0.02".into(),
            vec!["robot.wheel_radius", "unicycle"],
        ),
        (
            "traction-on-holonomic",
            DEFAULT,
            "[robot]\ntraction = 0.5".into(),
            vec!["robot.traction"],
        ),
        (
            "wheel-radius-zero",
            DEFAULT,
            unicycle("wheel_radius = 0.0"),
            vec!["robot.wheel_radius"],
        ),
        (
            "axle-negative",
            DEFAULT,
            unicycle("axle_length = -0.1"),
            vec!["robot.axle_length"],
        ),
        (
            "wheel-speed-nan",
            DEFAULT,
            unicycle("max_wheel_speed = nan"),
            vec!["robot.max_wheel_speed"],
        ),
        (
            "traction-zero",
            DEFAULT,
            unicycle("traction = 0.0"),
            vec!["robot.traction"],
        ),
        (
            "mapping-unknown",
            DEFAULT,
            unicycle("mapping = \"pure-pursuit\""),
            vec!["robot.mapping", "pure-pursuit"],
        ),
        (
            "projection-with-robotarium",
            DEFAULT,
            unicycle("projection_distance = 0.05"),
            vec!["robot.projection_distance", "projection"],
        ),
        (
            "gain-with-projection",
            DEFAULT,
            unicycle("mapping = \"projection\"\nangular_gain = 2.0"),
            vec!["robot.angular_gain", "robotarium"],
        ),
        (
            "projection-zero",
            DEFAULT,
            unicycle("mapping = \"projection\"\nprojection_distance = 0.0"),
            vec!["robot.projection_distance"],
        ),
        (
            "chassis-length",
            DEFAULT,
            unicycle("chassis = [0.1]"),
            vec!["robot.chassis", "2 components"],
        ),
        (
            "chassis-negative",
            DEFAULT,
            unicycle("chassis = [0.1, -0.1]"),
            vec!["robot.chassis[1]"],
        ),
        (
            "headings-holonomic",
            DEFAULT,
            "[init]\nheadings = [0.0, 0.0, 0.0, 0.0, 0.0]".into(),
            vec!["init.headings", "unicycle"],
        ),
        (
            "headings-count",
            DEFAULT,
            unicycle("[init]\nheadings = [0.0, 1.0]"),
            vec!["init.headings", "2 headings for 5 robots"],
        ),
        (
            "headings-inf",
            DEFAULT,
            unicycle("[init]\nheadings = [0.0, 1.0, inf, 0.0, 0.0]"),
            vec!["init.headings[2]"],
        ),
        (
            "arena-kind",
            DEFAULT,
            "[arena]\nkind = \"circle\"".into(),
            vec!["arena.kind", "circle"],
        ),
        (
            "arena-missing-max",
            DEFAULT,
            "[arena]\nmin = [-5.0, -5.0]".into(),
            vec!["arena.max", "required"],
        ),
        (
            "arena-length",
            DEFAULT,
            "[arena]\nmin = [-5.0, -5.0, 0.0]\nmax = [5.0, 5.0]".into(),
            vec!["arena.min", "2 components"],
        ),
        (
            "arena-min-max",
            DEFAULT,
            "[arena]\nmin = [-5.0, 5.0]\nmax = [5.0, 5.0]".into(),
            vec!["arena.max[1]", "greater than arena.min[1]"],
        ),
        (
            "arena-too-narrow",
            DEFAULT,
            "[arena]\nmin = [-5.0, 0.0]\nmax = [5.0, 0.08]".into(),
            vec!["arena.max[1]", "cannot hold"],
        ),
        (
            "arena-none-with-box",
            DEFAULT,
            "[arena]\nkind = \"none\"\nmin = [-5.0, -5.0]".into(),
            vec!["arena.min", "none"],
        ),
        (
            "arena-unknown-key",
            DEFAULT,
            "[arena]\nradius = 3.0".into(),
            vec!["radius"],
        ),
        (
            "arena-start-outside",
            DEFAULT,
            "[arena]\nmin = [-1.0, -1.0]\nmax = [1.0, 1.0]".into(),
            vec!["robot", "not wholly inside", "arena."],
        ),
        (
            "safety-kind",
            DEFAULT,
            "[controller]\nsafety = \"cbf\"".into(),
            vec!["controller.safety", "cbf", "barrier"],
        ),
        (
            "safety-distance-without-barrier",
            DEFAULT,
            "[controller]\nsafety_distance = 0.12".into(),
            vec![
                "controller.safety_distance",
                "only for safety = \"barrier\"",
            ],
        ),
        (
            "safety-gain-without-barrier",
            DEFAULT,
            "[controller]\nbarrier_gain = 10.0".into(),
            vec!["controller.barrier_gain", "only for"],
        ),
        (
            "safety-distance-below-bodies",
            DEFAULT,
            "[controller]\nsafety = \"barrier\"\nsafety_distance = 0.05".into(),
            vec!["controller.safety_distance", "at least 2·R_b"],
        ),
        (
            "safety-distance-beyond-c",
            DEFAULT,
            "[controller]\nsafety = \"barrier\"\nsafety_distance = 1.0".into(),
            vec!["controller.safety_distance", "below c"],
        ),
        (
            "safety-gain-zero",
            DEFAULT,
            "[controller]\nsafety = \"barrier\"\nbarrier_gain = 0.0".into(),
            vec!["controller.barrier_gain"],
        ),
        (
            "safety-solver",
            DEFAULT,
            "[controller]\nsafety = \"barrier\"\nsafety_solver = \"osqp\"".into(),
            vec!["controller.safety_solver", "osqp"],
        ),
        (
            "physics-max-parts-zero",
            DEFAULT,
            "[physics]\nmax_parts = 0".into(),
            vec!["physics.max_parts"],
        ),
        (
            "physics-recycling-unknown",
            DEFAULT,
            "[physics]\ncontact_recycling = \"sometimes\"".into(),
            vec!["physics.contact_recycling", "bounded", "sometimes"],
        ),
        (
            "physics-split-unknown",
            DEFAULT,
            "[physics]\nsplit = \"often\"".into(),
            vec!["physics.split", "pairs", "often"],
        ),
        (
            "physics-frequency-negative",
            DEFAULT,
            "[physics]\ncontact_frequency = -1.0".into(),
            vec!["physics.contact_frequency"],
        ),
        (
            "colors-count",
            Parts {
                groups: "sizes = [2, 3]\ncolors = [\"red\"]",
                ..DEFAULT
            },
            String::new(),
            vec!["groups.colors", "1 colours for 2 groups"],
        ),
        (
            "colors-bad",
            Parts {
                groups: "sizes = [2, 3]\ncolors = [\"red\", \"#12345\"]",
                ..DEFAULT
            },
            String::new(),
            vec!["groups.colors[1]", "#rrggbb"],
        ),
    ];
    for (case, parts, rest, needles) in &cases {
        rejected(
            &format!("drive-{case}"),
            &text(&Parts { rest, ..*parts }),
            needles,
        );
    }
}

#[test]
fn unreadable_file_is_bad_input() {
    let (code, out, err) = common::cli(&["run", "/nonexistent/scene.toml"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(err.contains("/nonexistent/scene.toml"), "{err}");
}

#[test]
fn assumption_v_is_a_warning_not_an_error() {
    // c = 0.3: the offset box has side 0.212 and holds 4 robots at spacing 0.15; 6 do not fit.
    let body = text(&Parts {
        groups: "sizes = [6, 2]",
        rest: "[controller]\nc = 0.3\nc_out = 0.15\nc_in = 0.11\n[robot]\nradius = 0.05",
        ..DEFAULT
    });
    let scene = Scene::from_toml_str(&body).unwrap();
    assert_eq!(scene.warnings().len(), 1, "{:?}", scene.warnings());
    assert!(scene.warnings()[0].contains("assumption (v)"));
    let path = write_temp("assumption-v", &body);
    let (code, out, err) = common::cli(&["run", path.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning:") && err.contains("assumption (v)"),
        "{err}"
    );
    assert!(out.contains("\"segregated\""));
    // The default scene fits.
    assert!(common::shipped("curve-a").warnings().is_empty());
}
