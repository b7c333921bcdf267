//! The numbers the study docs' readings quote, recomputed from the data they read.
//!
//! tests/docs.rs checks that each study doc's *tables* are what the code's report makes of the
//! `runs.csv` beside it. The prose around a table quotes numbers of its own: sums over cells,
//! ranges across cells, ratios, a percentile. Each test here recomputes such numbers from the
//! checked-in `runs.csv` (or `steps.csv`) and builds the phrase the doc must contain with them,
//! so a reading that drifts from its data, or data regenerated under a reading that no longer
//! holds, fails here with the phrase the data makes now.
//!
//! Phrases are compared with runs of whitespace collapsed (a doc's line breaks fall anywhere).
//! A claim is listed here with the doc's words around it; to change a reading, change both.

use crate::claims;

use std::collections::BTreeMap;

use claims::*;
use swarmseg::swarmseg_study::stats;

#[test]
fn robustness_reading_is_its_runs() {
    let all = rows("robustness", "runs.csv");
    let on = |backend: &str, axis: &str, value: &str| {
        select(&all, &[("backend", backend), ("axis", axis), (axis, value)])
    };
    let noise = |b: &str, v: &str| d2(fraction(&on(b, "faults.position_noise", v)));
    let rapier = select(&all, &[("backend", "rapier")]);
    let touching = rapier.iter().filter(|r| num(r, "contacts") > 0.0).count();
    // Each fault axis's own point without its fault: value 0 on the three fault axes.
    let fault_free = |b: &str| -> Vec<&Row> {
        select(&all, &[("backend", b)])
            .into_iter()
            .filter(|r| r["axis"] != "robot.max_force" && num(r, &r["axis"]) == 0.0)
            .collect()
    };
    let (ff_ideal, ff_rapier) = (fault_free("ideal"), fault_free("rapier"));
    assert_eq!(ff_ideal.len(), ff_rapier.len());
    let seg = |rows: &[&Row]| rows.iter().filter(|r| segregated(r)).count();
    let force = |b: &str, f: &str, column: &str| d0(sum(&on(b, "robot.max_force", f), column));
    says(
        "robustness.md",
        &[
            format!(
                "now {} → {} (ideal) and {} → {} (rapier)",
                noise("ideal", "0.05"),
                noise("ideal", "0.1"),
                noise("rapier", "0.05"),
                noise("rapier", "0.1")
            ),
            format!(
                "at σ = 0.02 m {} (ideal) and {} (rapier)",
                noise("ideal", "0.02"),
                noise("rapier", "0.02")
            ),
            format!(
                "only rapier rows with contacts move, {touching} of {}",
                rapier.len()
            ),
            format!(
                "{} runs, of which {} (ideal) and {} (rapier) segregated",
                ff_ideal.len(),
                seg(&ff_ideal),
                seg(&ff_rapier)
            ),
            format!(
                "{} collision onsets per 20 runs at 5 N, {} at 0.5 N, {} at 0.1 N",
                force("ideal", "5.0", "collisions"),
                force("ideal", "0.5", "collisions"),
                force("ideal", "0.1", "collisions")
            ),
            format!(
                "contacts grow the same way ({} → {})",
                force("rapier", "5.0", "contacts"),
                force("rapier", "0.05", "contacts")
            ),
        ],
    );
}

/// The lower median of the runs' steps to segregation ("never" ranked last), as the tables
/// read before issue 45.
fn lower_median(rows: &[&Row]) -> Option<f64> {
    let v = ranked(rows, "steps_to_segregation");
    v[(v.len() - 1) / 2]
}

#[test]
fn robustness_medians_are_its_runs() {
    let all = rows("robustness", "runs.csv");
    let on = |backend: &str, axis: &str, value: &str| {
        select(&all, &[("backend", backend), ("axis", axis), (axis, value)])
    };
    let free = |b: &str| {
        [
            ("faults.message_loss", "0.0"),
            ("faults.position_noise", "0.0"),
            ("faults.random_failures", "0"),
        ]
        .map(|(axis, v)| median_ci(&on(b, axis, v)))
    };
    let forces = ["5.0", "1.0", "0.5", "0.2", "0.1", "0.05"];
    let saturated = |b: &str| forces.map(|f| median_ci(&on(b, "robot.max_force", f)));
    let w = |x: Option<f64>| x.map_or("never".to_string(), thousands);
    let full = |(m, lo, hi): (Option<f64>, Option<f64>, Option<f64>)| {
        format!("{} [{}, {}]", w(m), w(lo), w(hi))
    };
    let ideal_free = free("ideal");
    let inf = |x: Option<f64>| x.unwrap_or(f64::INFINITY);
    // Pairs of a saturated and a fault-free cell of one backend whose intervals overlap, and
    // by how much at most.
    let (mut pairs, mut overlapping, mut most) = (0, 0, 0.0f64);
    for b in ["ideal", "rapier"] {
        for s in saturated(b) {
            for f in free(b) {
                pairs += 1;
                let overlap = inf(s.2).min(inf(f.2)) - inf(s.1).max(inf(f.1));
                if overlap >= 0.0 {
                    overlapping += 1;
                    most = most.max(overlap);
                }
            }
        }
    }
    let meds = |v: &[(Option<f64>, Option<f64>, Option<f64>)]| {
        span(v.iter().map(|m| m.0.expect("a median")), thousands)
    };
    let sat_all: Vec<_> = [saturated("ideal"), saturated("rapier")].concat();
    let within = (
        sat_all
            .iter()
            .map(|m| inf(m.1))
            .fold(f64::INFINITY, f64::min),
        sat_all.iter().map(|m| inf(m.2)).fold(0.0, f64::max),
    );
    assert!(most < 1_100.0, "the doc says under 1,100 steps; {most}");
    let loss =
        ["0.1", "0.3", "0.5", "0.7"].map(|v| median_ci(&on("ideal", "faults.message_loss", v)));
    says(
        "robustness.md",
        &[
            format!(
                "the usual median (the mean of the 10th and 11th of 20 runs) in place of the \
                 lower median the tables used before. The unsaturated medians moved most (ideal \
                 without message loss: {} → {} steps)",
                w(lower_median(&on("ideal", "faults.message_loss", "0.0"))),
                w(ideal_free[0].0)
            ),
            format!(
                "seeds, read {}, {} and {} on `ideal`",
                full(ideal_free[0]),
                full(ideal_free[1]),
                full(ideal_free[2])
            ),
            format!(
                "(medians {} steps, intervals within [{}, {}], against {} on `ideal` and {} on \
                 `rapier` for the fault-free cells: of the {pairs} pairs of a saturated and a \
                 fault-free cell of one backend, {} differ",
                meds(&sat_all),
                thousands(within.0),
                thousands(within.1),
                meds(&free("ideal")),
                meds(&free("rapier")),
                pairs - overlapping
            ),
            "the four that overlap do so by under 1,100 steps".to_string(),
            format!(
                "nor do the medians ({} steps on `ideal` from 10% to 70%",
                meds(&loss)
            ),
        ],
    );
    assert_eq!(overlapping, 4, "the doc says four pairs overlap");
}

#[test]
fn robot_models_curve_a_reading_is_its_runs() {
    let all = rows("robot-models-curve-a", "runs.csv");
    let cells = |drive: &str, force: &str| {
        select(&all, &[("robot.drive", drive), ("robot.max_force", force)])
    };
    let unlimited = cells("unicycle", "1000000000.0");
    let failed: Vec<&Row> = unlimited
        .iter()
        .copied()
        .filter(|r| !segregated(r))
        .collect();
    let wheels = |rows: &[&Row]| {
        span(
            per_cell(rows, |c| {
                100.0 * mean(c.iter().map(|r| num(r, "wheel_saturation")))
            }),
            d1,
        )
    };
    // The walled rapier cell apart from the other three unlimited unicycle cells.
    let walled = |r: &&Row| r["backend"] == "rapier" && r["arena.kind"] == "box";
    let (walled_seg, open_seg): (Vec<&Row>, Vec<&Row>) = unlimited
        .iter()
        .copied()
        .filter(|r| segregated(r))
        .partition(walled);
    let open_counts = per_cell(&open_seg, |c| c.len() as f64);
    assert_eq!(open_counts.len(), 3, "{open_counts:?}");
    assert!(
        open_counts.iter().all(|&n| n == 2.0 || n == 3.0),
        "{open_counts:?}"
    );
    assert_eq!(
        walled_seg.len(),
        7,
        "the doc says 'the seven of the walled rapier cell'"
    );
    let holonomic = per_cell(&select(&all, &[("robot.drive", "holonomic")]), |c| {
        fraction(c)
    });
    let (lo, hi) = stats::wilson(20, 20);
    assert!(holonomic.iter().all(|&f| f == 1.0), "{holonomic:?}");
    says(
        "robot-models.md",
        &[
            format!(
                "{}% of robot-steps saturate a wheel, and {} of the runs segregate",
                span(
                    per_cell(&unlimited, |c| 100.0
                        * mean(c.iter().map(|r| num(r, "wheel_saturation")))),
                    d0
                ),
                span(per_cell(&unlimited, fraction), d2)
            ),
            format!("against 1.00 [{lo:.2}, {hi:.2}] for holonomic robots in every cell"),
            format!(
                "({} on average a cell)",
                span(
                    per_cell(&failed, |c| mean(c.iter().map(|r| num(r, "mixed_pairs")))),
                    d1
                )
            ),
            format!(
                "mean `b` {} in the failed runs; {} in the two or three runs a cell that \
                 segregated, and {} in the seven of the walled rapier cell",
                span(failed.iter().map(|r| num(r, "b_mean")), d1),
                span(
                    per_cell(&open_seg, |c| mean(c.iter().map(|r| num(r, "b_mean")))),
                    d1
                ),
                span(walled_seg.iter().map(|r| num(r, "b_mean")), d1)
            ),
            format!(
                "the wheels saturate in {}% or {}% of robot-steps",
                wheels(&cells("unicycle", "1.0")),
                wheels(&cells("unicycle", "0.3"))
            ),
        ],
    );
}

#[test]
fn robot_models_curve_a_cars_and_walls_are_their_runs() {
    let all = rows("robot-models-curve-a", "runs.csv");
    let dt = 0.01;
    let drive = |d: &str| select(&all, &[("robot.drive", d)]);
    let unlimited = |d: &str| only(&drive(d), "robot.max_force", "1000000000.0");
    let limited = |d: &str| -> Vec<&Row> {
        drive(d)
            .into_iter()
            .filter(|r| r["robot.max_force"] != "1000000000.0")
            .collect()
    };
    let first = |rows: &[&Row]| -> f64 {
        stats::median(&ranked(rows, "steps_to_first_segregation")).expect("a median") * dt
    };
    let open_cars: Vec<&Row> = only(&unlimited("bicycle"), "arena.kind", "none");
    let open = per_cell(&open_cars, fraction);
    assert_eq!(
        open[0], open[1],
        "the doc gives one open-plane fraction for both backends"
    );
    let open_ci = fraction_ci(&only(&open_cars, "backend", "ideal"));
    let skid = |rows: &[&Row]| {
        rows.iter()
            .map(|r| num(r, "max_skid_speed"))
            .fold(0.0, f64::max)
    };
    fn rapier(rows: Vec<&Row>) -> Vec<&Row> {
        only(&rows, "backend", "rapier")
    }
    fn boxed(rows: Vec<&Row>) -> Vec<&Row> {
        only(&rows, "arena.kind", "box")
    }
    let walls = |rows: Vec<&Row>| {
        per_cell(&boxed(rows), |c| {
            mean(c.iter().map(|r| num(r, "wall_contacts")))
        })
    };
    assert!(walls(drive("holonomic")).iter().all(|&w| w == 0.0));
    says(
        "robot-models.md",
        &[
            format!(
                "{} of the runs segregate ({open_ci} on both backends in the open plane), \
                 differing from the unicycles' {}",
                span(per_cell(&unlimited("bicycle"), fraction), d2),
                span(per_cell(&unlimited("unicycle"), fraction), d2)
            ),
            format!(
                "only its steering saturates ({}% of robot-steps)",
                span(
                    per_cell(&unlimited("bicycle"), |c| 100.0
                        * mean(c.iter().map(|r| num(r, "steering_saturation")))),
                    d0
                )
            ),
            format!(
                "they segregate in {} of the runs, first in a median of {} s (for good in {} s)",
                span(per_cell(&limited("bicycle"), fraction), d2),
                span(per_cell(&limited("bicycle"), first), d0),
                span(
                    per_cell(&limited("bicycle"), |c| median_steps(c).expect("a median")
                        * dt),
                    d0
                )
            ),
            format!(
                "skid at up to {} m/s ({} m/s under a limit)",
                d1(skid(&rapier(unlimited("bicycle")))),
                d2(skid(&rapier(limited("bicycle"))))
            ),
            format!(
                "touched {} times a run by unicycles",
                span(walls(drive("unicycle")), |x| if x < 10.0 {
                    d1(x)
                } else {
                    d0(x)
                })
            ),
            format!(
                "skids (up to {} cm/s)",
                d1(100.0 * skid(&rapier(drive("unicycle"))))
            ),
        ],
    );
    // The first paragraph's times: limited unicycles against holonomic robots.
    let secs = |d: &str, f: &str| -> Vec<f64> {
        per_cell(&only(&drive(d), "robot.max_force", f), |c| {
            median_steps(c).expect("a median") * dt
        })
    };
    let limited_secs = |d: &str| [secs(d, "1.0"), secs(d, "0.3")].concat();
    let open_03 = |d: &str, b: &str| {
        let rows = select(
            &all,
            &[
                ("robot.drive", d),
                ("robot.max_force", "0.3"),
                ("arena.kind", "none"),
                ("backend", b),
            ],
        );
        median_secs_ci(&rows, dt)
    };
    let asked = unlimited("unicycle")
        .iter()
        .map(|r| num(r, "max_applied"))
        .fold(0.0, f64::max);
    says(
        "robot-models.md",
        &[
            format!(
                "the controller asks for up to ~{} N (`max_applied`)",
                d0(asked)
            ),
            format!(
                "the velocity command `v + dt·u` jumps by up to {} m/s a step",
                d1(asked * dt)
            ),
            format!(
                "in a median of {} s against {} s",
                span(limited_secs("unicycle"), d0),
                span(limited_secs("holonomic"), d0)
            ),
            format!(
                "({} against {} s ideal, {} against {} s rapier, open plane",
                open_03("unicycle", "ideal"),
                open_03("holonomic", "ideal"),
                open_03("unicycle", "rapier"),
                open_03("holonomic", "rapier")
            ),
        ],
    );
}

#[test]
fn baselines_reading_is_its_runs() {
    let paper = rows("santos2014-paper", "runs.csv");
    let ten = select(&paper, &[("cell", "10 types")]);
    let mut steps: Vec<f64> = ten.iter().map(|r| num(r, "steps_to_segregation")).collect();
    steps.sort_by(f64::total_cmp);
    let k = steps.len() * 95 / 100;
    // Iteration k of the paper is the state after k − 1 steps.
    let iteration = |s: f64| d0(s + 1.0);
    let per_step = rows("santos2014-paper", "steps.csv");
    let from_300: Vec<&Row> = per_step
        .iter()
        .filter(|r| r["cell"] == "5 types" && num(r, "step") >= 299.0)
        .collect();
    // The figure's M is half of docs/semantics.md §3's ordered-pair sum.
    let m: Vec<f64> = from_300
        .iter()
        .map(|r| num(r, "segregation_error_mean") / 2.0)
        .collect();
    let (m_lo, m_hi) = (
        m.iter().copied().fold(f64::INFINITY, f64::min),
        m.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let pairs = span(from_300.iter().map(|r| num(r, "mixed_pairs_mean")), d1);
    let at_500 = per_step
        .iter()
        .find(|r| r["cell"] == "15 types" && r["step"] == "499");
    let m_500 = num(
        at_500.expect("step 499 of 15 types"),
        "segregation_error_mean",
    ) / 2.0;
    let fifteen = select(&paper, &[("cell", "15 types")]);
    let share = |column: &str| {
        d0(
            100.0 * fifteen.iter().filter(|r| r[column] == "true").count() as f64
                / fifteen.len() as f64,
        )
    };
    let onsets = |cell: &str| d0(sum(&select(&paper, &[("cell", cell)]), "collisions"));

    let faults = rows("baselines", "runs.csv");
    let fault_free = |case: &str, backend: &str| {
        let rows = select(
            &faults,
            &[
                ("case", case),
                ("backend", backend),
                ("axis", "faults.message_loss"),
                ("faults.message_loss", "0.0"),
            ],
        );
        median_steps(&rows).expect("a fault-free median")
    };
    let (base_i, base_r) = (
        fault_free("santos2014", "ideal"),
        fault_free("santos2014", "rapier"),
    );
    let (curve_i, curve_r) = (fault_free("curve", "ideal"), fault_free("curve", "rapier"));
    says(
        "baselines.md",
        &[
            format!(
                "With 10 types every run is segregated by iteration {}, {k} of {} by iteration {}",
                iteration(steps[steps.len() - 1]),
                steps.len(),
                iteration(steps[k - 1])
            ),
            format!(
                "the mean M stays between {} and {} from iteration 300 on ({pairs} mixed pairs",
                d2(m_lo),
                d2(m_hi)
            ),
            format!("With 15 types M is {} at iteration 500", d1(m_500)),
            format!(
                "({}% segregated, {}% cohesive)",
                share("segregated"),
                share("cohesive")
            ),
            format!(
                "({} overlap onsets in 100 runs, where 10 and 15 types have {} and {})",
                thousands(sum(&select(&paper, &[("cell", "5 types")]), "collisions")),
                onsets("10 types"),
                onsets("15 types")
            ),
            format!(
                "a median of {} (`ideal`) and {} (`rapier`) steps fault-free, against {} (`ideal`) \
                 and {} (`rapier`) for the curve controller ({:.0}× and {:.0}×)",
                thousands(base_i),
                thousands(base_r),
                thousands(curve_i),
                thousands(curve_r),
                curve_i / base_i,
                curve_r / base_r
            ),
        ],
    );
}

#[test]
fn contact_scale_reading_is_its_runs() {
    let all = rows("contact-scale", "runs.csv");
    let cells = |n: &str, backend: &str, safety: &str| {
        select(
            &all,
            &[
                ("robots", n),
                ("backend", backend),
                ("controller.safety", safety),
            ],
        )
    };
    let deepest_mm = |n: &str| {
        span(
            per_cell(&cells(n, "rapier", "none"), |c| {
                1e3 * c
                    .iter()
                    .map(|r| num(r, "max_penetration"))
                    .fold(0.0, f64::max)
            }),
            sig2,
        )
    };
    let mixed = |rows: &[&Row]| mean(rows.iter().map(|r| num(r, "mixed_pairs")));
    let ratio = |backend: &str, curve: Option<&str>| {
        let on = |safety: &str| -> Vec<&Row> {
            cells("1000", backend, safety)
                .into_iter()
                .filter(|r| curve.is_none_or(|c| r["curve.kind"] == c))
                .collect()
        };
        mixed(&on("barrier")) / mixed(&on("none"))
    };
    // Cell by cell (curve × force limit), both backends.
    let per_curve = |curve: &str| {
        let mut v = Vec::new();
        for backend in ["ideal", "rapier"] {
            let pick = |safety: &str| -> Vec<&Row> {
                cells("1000", backend, safety)
                    .into_iter()
                    .filter(|r| r["curve.kind"] == curve)
                    .collect()
            };
            let (with, without) = (pick("barrier"), pick("none"));
            for force in ["1.0", "0.3", "0.1"] {
                let (a, b) = (
                    only(&with, "robot.max_force", force),
                    only(&without, "robot.max_force", force),
                );
                v.push(mixed(&a) / mixed(&b));
            }
        }
        span(v, sig2)
    };
    // The deepest overlap of rapier's cells without barriers, by (N, curve), in the order of
    // the force limits 1, 0.3 and 0.1 N.
    let by_force = |n: &str, curve: &str| -> Vec<f64> {
        let rows: Vec<&Row> = cells(n, "rapier", "none")
            .into_iter()
            .filter(|r| r["curve.kind"] == curve)
            .collect();
        ["1.0", "0.3", "0.1"]
            .iter()
            .map(|f| {
                only(&rows, "robot.max_force", f)
                    .iter()
                    .map(|r| 1e3 * num(r, "max_penetration"))
                    .fold(0.0, f64::max)
            })
            .collect()
    };
    // "What is left grows ... at N ≥ 1,000, with the force limit"; "At N = 100 it does not".
    for n in ["1000", "10000"] {
        for curve in ["line", "sqrt-spiral"] {
            let v = by_force(n, curve);
            assert!(
                v[0] > v[1] && v[1] > v[2],
                "N = {n}, {curve}: {v:?} mm at 1, 0.3, 0.1 N"
            );
        }
    }
    let line_100 = by_force("100", "line");
    assert!(line_100[0] < line_100[1], "N = 100, line: {line_100:?}");
    let at_10k = |force: usize| {
        span(
            ["line", "sqrt-spiral"].map(|c| by_force("10000", c)[force]),
            sig2,
        )
    };
    // The deepest overlap of any force-limited rapier cell without barriers, by N, in mm;
    // within the targets the README states (5% of R_b = 5 cm at N = 100 and 1,000, 10% at 10⁴).
    let most_mm = |n: &str| {
        1e3 * cells(n, "rapier", "none")
            .iter()
            .map(|r| num(r, "max_penetration"))
            .fold(0.0, f64::max)
    };
    let most = ["100", "1000", "10000"].map(most_mm);
    assert!(
        most[0] <= 2.5 && most[1] <= 2.5 && most[2] <= 5.0,
        "{most:?} mm"
    );
    let most = most.map(sig2);
    says(
        "../README.md",
        &[format!(
            "the deepest overlap is {}, {} and {} mm (`docs/contact-scale/runs.csv`)",
            most[0], most[1], most[2]
        )],
    );
    says(
        "contact-scale.md",
        &[
            format!(
                "growth (at most {}, {} and {} mm) with the force limit",
                most[0], most[1], most[2]
            ),
            format!(
                "at N = 10,000, 0.1 N leaves {} mm where 1 N leaves {} mm. At N = 100 it does \
                 not ({:.3} mm on the line at 1 N, {} mm at 0.3 N)",
                at_10k(2),
                span(["line", "sqrt-spiral"].map(|c| by_force("10000", c)[0]), d0),
                line_100[0],
                sig2(line_100[1])
            ),
            format!(
                "rapier's deepest overlap is {} mm at N = 100, {} mm at N = 1,000 and {} mm at N = 10,000",
                deepest_mm("100"),
                deepest_mm("1000"),
                deepest_mm("10000")
            ),
            format!(
                "with both curves pooled ({}× rapier, {}× ideal) — {}× on the line and {}× on the spiral",
                sig2(ratio("rapier", None)),
                sig2(ratio("ideal", None)),
                per_curve("line"),
                per_curve("sqrt-spiral")
            ),
        ],
    );
}

#[test]
fn fig2_reading_is_its_runs() {
    let all = rows("fig2", "runs.csv");
    let curve = |c: &str| median_steps_ci(&select(&all, &[("curve.kind", c)]));
    says(
        "fig2.md",
        &[format!(
            "(median {} vs {}: the intervals overlap, so no difference is shown; the spiral's {} \
             overlaps both too)",
            curve("lissajous"),
            curve("line"),
            curve("sqrt-spiral")
        )],
    );
}

/// tools/python-bench's timings (docs/benchmarks/python-<backend>.csv, its `--csv`): each
/// variant's wall times over the repeats, and the NumPy callback's time inside the callable.
struct PythonBench {
    steps: f64,
    repeats: usize,
    walls: BTreeMap<String, Vec<f64>>,
    inside: Vec<f64>,
}

impl PythonBench {
    fn load(backend: &str) -> Self {
        let rows = rows("benchmarks", &format!("python-{backend}.csv"));
        let mut walls: BTreeMap<String, Vec<f64>> = BTreeMap::new();
        let mut inside = Vec::new();
        for r in &rows {
            walls
                .entry(r["variant"].clone())
                .or_default()
                .push(num(r, "wall_s"));
            if r["variant"] == "santos2014 numpy callback" {
                inside.push(num(r, "inside_s"));
            }
        }
        let repeats = walls.values().map(Vec::len).max().unwrap_or(0);
        Self {
            steps: num(&rows[0], "steps"),
            repeats,
            walls,
            inside,
        }
    }

    fn median(&self, variant: &str) -> f64 {
        median_of(self.walls[variant].clone())
    }

    /// `0.477 s (0.446–0.488)`: the median and the spread over the repeats.
    fn cell(&self, variant: &str) -> String {
        let v = &self.walls[variant];
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        format!("{:.3} s ({lo:.3}–{hi:.3})", self.median(variant))
    }

    fn ratio(&self) -> f64 {
        self.median("python step(1) loop") / self.median("cli")
    }

    /// Milliseconds a step of a variant's median.
    fn per_step_ms(&self, variant: &str) -> f64 {
        1e3 * self.median(variant) / self.steps
    }
}

#[test]
fn python_speed_is_its_timings() {
    let (ideal, rapier) = (PythonBench::load("ideal"), PythonBench::load("rapier"));
    let row = |b: &PythonBench, name: &str| {
        format!(
            "| {name}, {} steps, {} repeats | {} | {} | {} | **{:.2}** |",
            b.steps,
            b.repeats,
            b.cell("cli"),
            b.cell("python step(1) loop"),
            b.cell("python run()"),
            b.ratio()
        )
    };
    let builtin = ideal.per_step_ms("santos2014 built-in");
    let callback = ideal.per_step_ms("santos2014 numpy callback");
    let numpy = 1e3 * median_of(ideal.inside.clone()) / ideal.steps;
    let at_rest = ideal.per_step_ms("at rest, built-in");
    let own = ideal.per_step_ms("at rest, zeros callback") - at_rest;
    says(
        "benchmarks.md",
        &[
            row(&ideal, "ideal"),
            row(&rapier, "rapier"),
            format!("**+{own:.3} ms a step** over the {at_rest:.3} ms step"),
            format!(
                "{builtin:.3} ms a step against {callback:.3} ms, of which {numpy:.3} ms inside \
                 the callable (NumPy) and {:.3} ms around it",
                callback - builtin - numpy
            ),
        ],
    );
    says(
        "python.md",
        &[
            format!(
                "costs {:.2}× (ideal) and {:.2}× (rapier) the CLI's run of the same scene",
                ideal.ratio(),
                rapier.ratio()
            ),
            format!("adds {own:.3} ms a step of its own"),
            format!("to a {at_rest:.3} ms step"),
            format!(
                "{numpy:.1} ms a step inside the callable against {builtin:.1} ms for the whole \
                 built-in step"
            ),
        ],
    );
}
