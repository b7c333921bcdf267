//! The Robotarium scene's reading in docs/robot-models.md, recomputed from the runs it reads
//! (docs/robot-models/runs.csv, the traces of tools/robotarium-trace beside it, and
//! docs/robot-models-levers/runs.csv); the way tests/doc_claims.rs checks the other readings.

use crate::claims;

use claims::*;
use std::collections::BTreeSet;
use swarmseg::swarmseg_study::stats;

/// The Robotarium scene's control period, s.
const DT: f64 = 0.033;

/// How many of `rows` were first segregated by 78 s, the paper's run's time.
fn first_by_78(rows: &[&Row]) -> usize {
    rows.iter()
        .filter(|r| {
            r["steps_to_first_segregation"]
                .parse::<f64>()
                .is_ok_and(|s| s * DT <= 78.0)
        })
        .count()
}

#[test]
fn robot_models_robotarium_reading_is_its_runs() {
    let all = rows("robot-models", "runs.csv");
    let cell = |case: &str, backend: &str| select(&all, &[("case", case), ("backend", backend)]);
    let both = |case: &str| {
        let (i, r) = (
            fraction_ci(&cell(case, "ideal")),
            fraction_ci(&cell(case, "rapier")),
        );
        assert_eq!(
            i, r,
            "the doc gives {case}'s fraction once for both backends"
        );
        i
    };
    let secs = |case: &str, backend: &str| {
        let m = median_steps(&cell(case, backend)).expect("a median time");
        d0(m * DT)
    };
    let by_78 = |rows: &[&Row]| share_ci(first_by_78(rows), rows.len());
    let gathered: Vec<&Row> = select(&all, &[("case", "unicycle gathered")]);
    let ok = |backend: &str| {
        only(&gathered, "backend", backend)
            .iter()
            .filter(|r| r["robotarium_ok"] == "true")
            .count()
    };
    let stuck: Vec<&Row> = gathered
        .iter()
        .copied()
        .filter(|r| num(r, "safety_infeasible") > 0.0)
        .collect();
    assert_eq!(stuck.len(), 1, "the doc says one run had infeasible QPs");
    assert_eq!(stuck[0]["backend"], "rapier");
    let g_ideal = by_78(&only(&gathered, "backend", "ideal"));
    assert_eq!(g_ideal, by_78(&only(&gathered, "backend", "rapier")));
    // tools/robotarium-trace's rows: the same runs, from their seeds.
    let traced = |file: &str, case: &str| {
        let t = rows("robot-models", file);
        for r in &t {
            let run = select(
                &all,
                &[
                    ("case", case),
                    ("backend", &r["backend"]),
                    ("seed", &r["seed"]),
                ],
            );
            assert_eq!(
                run.len(),
                1,
                "{file}: seed {} on {}",
                r["seed"],
                r["backend"]
            );
            assert_eq!(
                segregated(run[0]),
                r["segregated"] == "True",
                "{file} and runs.csv disagree on seed {}: regenerate the trace",
                r["seed"]
            );
        }
        assert_eq!(t.len(), 40, "{file}: both backends' 20 runs");
        t
    };
    let as_run = traced("trace-as-run.csv", "unicycle as run");
    let fixed = traced("trace-gathered.csv", "unicycle gathered");
    let split = |t: &[Row], seg: bool| -> Vec<Row> {
        t.iter()
            .filter(|r| (r["segregated"] == "True") == seg)
            .cloned()
            .collect()
    };
    let med = |t: &[Row], col: &str| median_of(t.iter().map(|r| num(r, col)).collect());
    let most = |t: &[Row], col: &str| t.iter().map(|r| num(r, col)).fold(0.0, f64::max);
    let outside = |t: &[Row]| t.iter().filter(|r| num(r, "places_outside") > 0.0).count();
    let (failed, held) = (split(&as_run, false), split(&as_run, true));
    let fixed_held = split(&fixed, true);
    says(
        "robot-models.md",
        &[
            format!(
                "GRITSbots segregate in {} of the runs on the ideal backend and {} on rapier",
                fraction_ci(&cell("unicycle as run", "ideal")),
                fraction_ci(&cell("unicycle as run", "rapier"))
            ),
            format!(
                "the failed runs of the experiment as run end with a median `b` of {}, the \
                 segregated ones with {}",
                d2(med(&failed, "b_mean")),
                d2(med(&held, "b_mean"))
            ),
            format!(
                "in {} of the {} failed runs (both backends) some robot's place lies outside the \
                 box its centre can reach (by a median of {} m, at most {} m), against {} of the \
                 {} segregated runs (at most {} m)",
                outside(&failed),
                failed.len(),
                d2(med(&failed, "most_outside")),
                d2(most(&failed, "most_outside")),
                outside(&held),
                held.len(),
                d2(most(&held, "most_outside"))
            ),
            format!(
                "The unicycles then segregate in {} of the runs on both backends",
                both("unicycle gathered")
            ),
            format!(
                "in a median of {} s / {} s",
                secs("unicycle gathered", "ideal"),
                secs("unicycle gathered", "rapier")
            ),
            format!(
                "`b` ends lower (a median of {} over the {} runs, against {} as run) and the \
                 formation fits where it did not ({} segregated runs of {}, {} of them with a \
                 place outside, at most {} m; `b` ends at a median of {} in them)",
                d2(med(&fixed, "b_mean")),
                fixed.len(),
                d2(med(&as_run, "b_mean")),
                fixed_held.len(),
                fixed.len(),
                outside(&fixed_held),
                d2(most(&fixed_held, "most_outside")),
                d2(med(&fixed_held, "b_mean"))
            ),
            format!(
                "({} of 20 on both backends; one rapier run had {} steps in which",
                ok("ideal").min(ok("rapier")),
                d0(num(stuck[0], "safety_infeasible") / num(stuck[0], "robots"))
            ),
            format!("First segregated by 78 s, the paper's run's time: {g_ideal} on both backends"),
        ],
    );
    assert_eq!(
        ok("ideal"),
        ok("rapier"),
        "the doc gives one count for both"
    );
    assert_eq!(ok("ideal"), 20, "the README says every run passes");
    let as_run_rows = select(&all, &[("case", "unicycle as run")]);
    assert!(
        as_run_rows
            .iter()
            .all(|r| num(r, "robotarium_actuator") > 0.0),
        "the README says every run as run exceeds a wheel's limit somewhere"
    );
    let holonomic = ["ideal", "rapier"].map(|b| fraction(&cell("holonomic", b)));
    says(
        "../README.md",
        &[
            format!(
                "the GRITSbots segregate in {} (ideal) and {} (rapier) of 20 runs",
                fraction_ci(&cell("unicycle as run", "ideal")),
                fraction_ci(&cell("unicycle as run", "rapier"))
            ),
            format!(
                "every run exceeds a wheel's limit somewhere, where holonomic robots segregate \
                 in {}.",
                span(holonomic, d2)
            ),
            format!(
                "{} on both backends, in a median of {} s / {} s, every run passing the \
                 Robotarium's three checks",
                both("unicycle gathered"),
                secs("unicycle gathered", "ideal"),
                secs("unicycle gathered", "rapier")
            ),
        ],
    );
    robotarium_levers_reading_is_their_runs();
}

/// Whether two cells' Wilson intervals are apart (the docs' "differs").
fn differ(a: &[&Row], b: &[&Row]) -> bool {
    let k = |rows: &[&Row]| rows.iter().filter(|r| segregated(r)).count();
    let (alo, ahi) = stats::wilson(k(a), a.len());
    let (blo, bhi) = stats::wilson(k(b), b.len());
    ahi < blo || bhi < alo
}

#[test]
fn robot_models_robotarium_cases_are_their_runs() {
    let all = rows("robot-models", "runs.csv");
    let cell = |case: &str, backend: &str| select(&all, &[("case", case), ("backend", backend)]);
    let pair = |case: &str| {
        format!(
            "{} / {}",
            d2(fraction(&cell(case, "ideal"))),
            d2(fraction(&cell(case, "rapier")))
        )
    };
    let cases: BTreeSet<&str> = all.iter().map(|r| r["case"].as_str()).collect();
    // "On no case do the two backends differ".
    for c in &cases {
        assert!(
            !differ(&cell(c, "ideal"), &cell(c, "rapier")),
            "the doc says no case's backends differ; {c}'s do"
        );
    }
    // As run: every failed run has no segregation error and is not cohesive; most have no mixed
    // pair; every run fails the actuator check.
    let as_run = select(&all, &[("case", "unicycle as run")]);
    let failed: Vec<&Row> = as_run.iter().copied().filter(|r| !segregated(r)).collect();
    assert!(failed
        .iter()
        .all(|r| num(r, "segregation_error") == 0.0 && r["cohesive"] == "false"));
    let unmixed = failed
        .iter()
        .filter(|r| num(r, "mixed_pairs") == 0.0)
        .count();
    assert!(2 * unmixed > failed.len(), "{unmixed} of {}", failed.len());
    let by_78 = |rows: &[&Row]| first_by_78(rows) as f64 / rows.len() as f64;
    let holo = |b: &str| cell("holonomic", b);
    for b in ["ideal", "rapier"] {
        assert!(differ(&cell("unicycle as run", b), &holo(b)));
        assert!(differ(&cell("bicycle", b), &holo(b)));
        assert!(differ(&cell("bicycle", b), &cell("unicycle gathered", b)));
    }
    let walls = |case: &str| {
        ["ideal", "rapier"].map(|b| mean(cell(case, b).iter().map(|r| num(r, "wall_contacts"))))
    };
    let steering = ["bicycle", "bicycle+barrier"]
        .iter()
        .flat_map(|c| {
            ["ideal", "rapier"]
                .map(|b| 100.0 * mean(cell(c, b).iter().map(|r| num(r, "steering_saturation"))))
        })
        .collect::<Vec<f64>>();
    assert!(differ(
        &cell("holonomic+barrier", "rapier"),
        &holo("rapier")
    ));
    assert!(!differ(&cell("holonomic+barrier", "ideal"), &holo("ideal")));
    says(
        "robot-models.md",
        &[
            format!(
                "and only {} were first segregated by 78 s",
                span(
                    ["ideal", "rapier"].map(|b| by_78(&cell("unicycle as run", b))),
                    d2
                )
            ),
            format!(
                "Holonomic discs in the same arena segregate in {} / {} (ideal / rapier), in a \
                 median of {} s / {} s",
                fraction_ci(&holo("ideal")),
                fraction_ci(&holo("rapier")),
                d0(median_steps(&holo("ideal")).unwrap() * DT),
                d0(median_steps(&holo("rapier")).unwrap() * DT)
            ),
            format!(
                "Without the certificate the unicycles segregate as often on the ideal backend \
                 ({}) and less on rapier ({})",
                d2(fraction(&cell("unicycle unfiltered", "ideal"))),
                fraction_ci(&cell("unicycle unfiltered", "rapier"))
            ),
            format!(
                "({} wall contacts a run against {})",
                span(walls("unicycle unfiltered"), d0),
                span(walls("unicycle as run"), d1)
            ),
            format!(
                "Our barrier filter in its place gives {}.",
                pair("unicycle+barrier")
            ),
            format!(
                "Kinematic bicycles segregate in {} of the runs ({} behind the barrier filter)",
                pair("bicycle"),
                pair("bicycle+barrier")
            ),
            format!(
                "they saturate their steering in {}% of robot-steps and touch the walls {} times \
                 a run unfiltered",
                span(steering, d0),
                span(walls("bicycle"), d0)
            ),
            format!(
                "The barrier filter costs holonomic discs on rapier ({} → {}, differs) but not on \
                 the ideal backend ({})",
                d2(fraction(&holo("rapier"))),
                fraction_ci(&cell("holonomic+barrier", "rapier")),
                d2(fraction(&cell("holonomic+barrier", "ideal")))
            ),
        ],
    );
}

/// The levers behind *unicycle gathered*, one at a time (docs/robot-models-levers/runs.csv).
fn robotarium_levers_reading_is_their_runs() {
    let all = rows("robot-models-levers", "runs.csv");
    let case = |c: &str| select(&all, &[("case", c)]);
    let f = |c: &str| d2(fraction(&case(c)));
    says(
        "robot-models.md",
        &[
            format!(
                "projection at 2 / 4 / 5 cm segregates in {} / {} / {}, `δ_b` halved in {}, the \
                 certificate's speed limit at 0.2 m/s in {}, no offsets (`delta_w = 0`) in {}, \
                 none of them differing from the gathered settings' {}",
                f("projection 2 cm"),
                f("projection 4 cm"),
                f("projection 5 cm"),
                f("delta_b halved"),
                f("magnitude 0.2"),
                f("no offsets"),
                fraction_ci(&case("gathered"))
            ),
            format!(
                "the default barrier gain (100) gives {} and is slower, {} s against {} s",
                fraction_ci(&case("barrier gain 100")),
                median_secs_ci(&case("barrier gain 100"), DT),
                median_secs_ci(&case("gathered"), DT)
            ),
        ],
    );
}
