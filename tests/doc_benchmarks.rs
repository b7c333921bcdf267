//! docs/benchmarks.md and the README's benchmark numbers, held to their data.
//!
//! * This version's quick-bench tables are what `swarmseg bench table` makes of the `--csv`
//!   files checked in beside the doc (docs/benchmarks/quick/), and the readings of them (our
//!   share of a rapier step, against the bare step, on two threads; the barrier's cost) are
//!   recomputed from those files.
//! * The contact defaults' cost against rapier's (README, the rapier module docs) is
//!   docs/contact-scale/defaults-cost.csv's, which `tools/contact-defaults-cost` wrote.
//! * The set-up times (README, docs/python.md) are docs/setup-times.csv's, which
//!   `tools/setup-times` wrote.
//! * Each study's "N runs in T s" is the `time.csv` its sweep wrote, checked in beside its
//!   `runs.csv` (docs/<study>/).
//! * The doc keeps, beside its tables, the verbatim output of quick benches run at earlier
//!   commits (the ```text blocks, each after the command that printed it). They cannot be
//!   re-run here (the builds and machines are gone), but they can be checked for what a hand
//!   edit would break: every ratio column and every ratio line below a table must be what the
//!   block's own means and medians give.

use crate::claims;
use crate::common;

use claims::*;

/// The quick-bench files the doc's tables are made of, one table a list: the default build
/// (our share and the crowd, the safety layer, the unicycle), then the `parallel` build on 1
/// and 2 rapier threads.
const QUICK_TABLES: [&[&str]; 4] = [
    &["step-2d.csv", "step-3d.csv"],
    &["safety-2d.csv"],
    &["unicycle-2d.csv"],
    &[
        "step-2d-parallel-1.csv",
        "step-2d-parallel-2.csv",
        "step-3d-parallel-1.csv",
        "step-3d-parallel-2.csv",
    ],
];

/// The rows of docs/benchmarks/quick/`file`.
fn quick(file: &str) -> Vec<Row> {
    rows("benchmarks/quick", file)
}

/// The mean of `method` at `n` robots in `rows`.
fn mean_at(rows: &[Row], n: &str, method: &str) -> Option<f64> {
    select(rows, &[("n", n), ("method", method)])
        .first()
        .map(|r| num(r, "mean_s"))
}

/// `a`'s mean over `b`'s at every size of `rows` that timed both.
fn ratios(rows: &[Row], a: &str, b: &str) -> Vec<f64> {
    let found: Vec<f64> = select(rows, &[("method", a)])
        .iter()
        .filter_map(|r| Some(num(r, "mean_s") / mean_at(rows, &r["n"], b)?))
        .collect();
    assert!(!found.is_empty(), "no {a} beside {b}");
    found
}

/// Two decimals with a minus sign (`−0.01`), as the README writes a signed ratio.
fn signed(x: f64) -> String {
    d2(x).replace('-', "−")
}

/// The shares a file holds (on its `rapier-step` rows), by size in the file's order.
fn shares(file: &str) -> Vec<f64> {
    select(&quick(file), &[("method", "rapier-step")])
        .iter()
        .map(|r| num(r, "share"))
        .collect()
}

/// The share at 10⁴, as the doc writes it.
fn share_at_10k(file: &str) -> String {
    let rows = quick(file);
    let row = select(&rows, &[("method", "rapier-step"), ("n", "10000")]);
    d2(num(
        row.first().unwrap_or_else(|| panic!("{file}: no 10⁴ row")),
        "share",
    ))
}

#[test]
fn benchmarks_doc_quotes_its_quick_runs() {
    let dir = common::root().join("docs/benchmarks/quick");
    let mut tables = Vec::new();
    for files in QUICK_TABLES {
        let paths: Vec<String> = files
            .iter()
            .map(|f| dir.join(f).to_str().unwrap().to_string())
            .collect();
        let mut args = vec!["bench", "table"];
        args.extend(paths.iter().map(String::as_str));
        let (code, table, err) = common::cli(&args);
        assert_eq!(code, 0, "{err}");
        tables.push(table);
    }
    says("benchmarks.md", &tables);

    // Our share, in the README and the doc: the default build's range over 2D and 3D, 10³, 10⁴.
    let all: Vec<f64> = QUICK_TABLES[0].iter().flat_map(|f| shares(f)).collect();
    assert_eq!(all.len(), 4, "a share for each of 2D and 3D at 10³ and 10⁴");
    let share = format!("**{}× rapier's own time**", span(all, d2));
    says("../README.md", std::slice::from_ref(&share));
    says("benchmarks.md", &[share]);

    // Against the bare step, the README's lower bound.
    let bare: Vec<f64> = QUICK_TABLES[0]
        .iter()
        .flat_map(|f| ratios(&quick(f), "rapier-step", "rapier-bare-step"))
        .map(|r| r - 1.0)
        .collect();
    // What the barrier certificates cost.
    let safety = quick("safety-2d.csv");
    let range = |a: &str, b: &str| format!("{}×", span(ratios(&safety, a, b), d1));
    says(
        "../README.md",
        &[
            format!(
                "against the bare rapier step it reads {}",
                span(bare, signed).replace('–', " to ")
            ),
            format!(
                "The barrier certificates cost {} a rapier step and {} an ideal one",
                range("rapier-barrier-step", "rapier-step"),
                range("ideal-barrier-step", "ideal-step")
            ),
        ],
    );

    // The share on rapier's threads at 10⁴, as the doc reads it.
    says(
        "benchmarks.md",
        &[format!(
            "on 2 threads at 10⁴ our share is {} (2D) and {} (3D), against the 0.25 issue 43 \
             asks for. The same share on 1 thread reads {} and {} here and {} and {} in the \
             default build's run",
            share_at_10k("step-2d-parallel-2.csv"),
            share_at_10k("step-3d-parallel-2.csv"),
            share_at_10k("step-2d-parallel-1.csv"),
            share_at_10k("step-3d-parallel-1.csv"),
            share_at_10k("step-2d.csv"),
            share_at_10k("step-3d.csv"),
        )],
    );
}

/// Seconds from a printed time: `189.349 ms`, `1.198 s`, `574.6 µs`.
fn seconds(value: &str, unit: &str) -> Option<f64> {
    let v: f64 = value.parse().ok()?;
    Some(match unit {
        "s" => v,
        "ms" => v * 1e-3,
        "µs" => v * 1e-6,
        _ => return None,
    })
}

/// One row of a transcript: name, mean and median seconds, and the ratio column (`None` for `—`).
struct Printed {
    name: String,
    mean: f64,
    median: f64,
    ratio: Option<f64>,
}

fn printed(line: &str) -> Option<Printed> {
    let f: Vec<&str> = line.split_whitespace().collect();
    if f.len() != 8 {
        return None;
    }
    Some(Printed {
        name: f[0].to_string(),
        mean: seconds(f[2], f[3])?,
        median: seconds(f[4], f[5])?,
        ratio: if f[6] == "—" {
            None
        } else {
            Some(f[6].parse().ok()?)
        },
    })
}

/// The ```text blocks of a Markdown file.
fn text_blocks(text: &str) -> Vec<String> {
    text.split("```text\n")
        .skip(1)
        .filter_map(|b| b.split("\n```").next().map(str::to_string))
        .collect()
}

/// Two printed ratios agree when they differ by no more than the rounding of the times they
/// come from (four significant digits each) and of the ratio itself (two decimals).
fn agrees(printed: f64, computed: f64) -> bool {
    (printed - computed).abs() <= 0.005 + 1e-3 * computed.abs() + 1e-9
}

#[test]
fn benchmark_transcripts_are_consistent_with_their_own_times() {
    let path = common::root().join("docs/benchmarks.md");
    let text = std::fs::read_to_string(&path).unwrap();
    let (mut tables, mut ratios, mut lines_checked) = (0, 0, 0);
    for block in text_blocks(&text) {
        let mut rows: Vec<Printed> = Vec::new();
        let mut base: Option<String> = None;
        let check_table = |rows: &[Printed], base: &Option<String>, ratios: &mut usize| {
            let Some(b) = base
                .as_ref()
                .and_then(|b| rows.iter().find(|r| &r.name == b))
            else {
                return;
            };
            for r in rows {
                if let Some(printed) = r.ratio {
                    let computed = r.mean / b.mean;
                    assert!(
                        agrees(printed, computed),
                        "docs/benchmarks.md: {}'s × {} reads {printed}, its means give \
                         {computed:.3}:\n{block}",
                        r.name,
                        b.name
                    );
                    *ratios += 1;
                }
            }
        };
        for line in block.lines() {
            if line.starts_with("method ") {
                check_table(&rows, &base, &mut ratios);
                rows.clear();
                base = line
                    .split('×')
                    .nth(1)
                    .and_then(|s| s.split_whitespace().next())
                    .map(str::to_string);
                tables += 1;
            } else if let Some(r) = printed(line) {
                rows.push(r);
            } else if let Some((pair, rest)) = line.split_once(": ") {
                // `a / b: 1.43 (means), 1.53 (medians)`
                let Some((a, b)) = pair.split_once(" / ") else {
                    continue;
                };
                let (Some(ra), Some(rb)) = (
                    rows.iter().find(|r| r.name == a),
                    rows.iter().find(|r| r.name == b),
                ) else {
                    continue;
                };
                let v: Vec<f64> = rest
                    .split(", ")
                    .filter_map(|p| p.split_whitespace().next()?.parse().ok())
                    .collect();
                assert_eq!(v.len(), 2, "{line}");
                assert!(
                    agrees(v[0], ra.mean / rb.mean) && agrees(v[1], ra.median / rb.median),
                    "docs/benchmarks.md: {line:?} is not what the rows above it give \
                     ({:.3}, {:.3})",
                    ra.mean / rb.mean,
                    ra.median / rb.median
                );
                lines_checked += 1;
            }
        }
        check_table(&rows, &base, &mut ratios);
    }
    // The doc holds 34 such tables with 168 ratios (the 10⁶ blocks, 2D and 3D, the 10⁶ step and
    // the unicycle runs among them) and four ratio lines.
    assert!(
        tables >= 30 && ratios >= 160 && lines_checked >= 4,
        "{tables} tables, {ratios} ratios, {lines_checked} ratio lines checked"
    );
}

#[test]
fn contact_defaults_cost_is_its_run() {
    let runs = rows("contact-scale", "defaults-cost.csv");
    let setting = |s: &str| *select(&runs, &[("setting", s)]).first().expect(s);
    let (ours, theirs) = (setting("ours"), setting("rapier's defaults"));
    assert_eq!(ours["robots"], "10000", "the yardstick is the 10⁴ crowd");
    assert_eq!(ours["steps"], "5000");
    let ratio = num(ours, "wall_s") / num(theirs, "wall_s");
    let mm = |r: &Row| d1(1000.0 * num(r, "max_penetration_m"));
    says(
        "../README.md",
        &[format!(
            "runs in {}× the wall time it takes with rapier's defaults, under which it overlaps \
             {} mm",
            d2(ratio),
            mm(theirs)
        )],
    );
    let module = common::root().join("crates/swarmseg-sim/src/backend/rapier/mod.rs");
    let text = std::fs::read_to_string(&module).unwrap();
    for (label, r, times) in [
        ("the defaults", ours, d2(ratio)),
        ("rapier's defaults", theirs, "1".to_string()),
    ] {
        let line = format!(
            "//! | {label} | {} mm ({}% of `R_b`) | {} s | {times} |",
            mm(r),
            r["max_penetration_pct_r"],
            d1(num(r, "wall_s"))
        );
        assert!(
            text.contains(&line),
            "the rapier module docs should read {line:?}"
        );
    }
}

/// `14 min 44 s`, `4 min 19 s`, `38 s`: seconds as the README writes a wait.
fn wait(seconds: f64) -> String {
    let s = seconds.round() as u64;
    if s < 60 {
        format!("{s} s")
    } else {
        format!("{} min {} s", s / 60, s % 60)
    }
}

#[test]
fn set_up_times_are_their_measurement() {
    let runs = rows(".", "setup-times.csv");
    let step = |s: &str| *select(&runs, &[("step", s)]).first().expect(s);
    let first = num(step("first command"), "seconds");
    let second = num(step("second command's build"), "seconds");
    let tests = num(step("second command's tests"), "seconds");
    let pip = num(step("pip install"), "seconds");
    let commit = &step("first command")["commit"];
    says(
        "../README.md",
        &[
            format!(
                "The first build takes a while: **{}** on 2 cores from a fresh clone",
                wait(first)
            ),
            format!("**{}** more before the first test runs", wait(second)),
            format!("the tests then took {}", wait(tests)),
            format!(
                "`pip install ./python` after those two takes **{}** into a fresh virtual",
                wait(pip)
            ),
            format!("on a fresh clone (commit {commit})"),
        ],
    );
    says(
        "python.md",
        &[format!(
            "./python` into a fresh virtual environment took {} after the README's two commands \
             ({} and {} of build",
            wait(pip),
            wait(first),
            wait(second)
        )],
    );
}

/// The studies whose docs say how long their sweep took, and the doc that says it.
const STUDY_TIMES: [(&str, &str); 9] = [
    ("fig2.md", "fig2"),
    ("baselines.md", "santos2014-fit"),
    ("baselines.md", "santos2014-paper"),
    ("baselines.md", "baselines"),
    ("baselines.md", "baselines-failures"),
    ("robot-models.md", "robot-models"),
    ("robot-models.md", "robot-models-curve-a"),
    ("robot-models.md", "robot-models-levers"),
    ("robustness.md", "robustness"),
];

#[test]
fn study_times_are_their_sweeps_time_csv() {
    for (doc, dir) in STUDY_TIMES {
        let time = rows(dir, "time.csv");
        assert_eq!(time.len(), 1, "docs/{dir}/time.csv: one sweep, one row");
        let t = &time[0];
        let runs = rows(dir, "runs.csv").len();
        assert_eq!(t["shard"], "all", "docs/{dir}/time.csv is of a whole sweep");
        assert_eq!(
            (num(t, "runs"), num(t, "sweep_runs")),
            (runs as f64, runs as f64),
            "docs/{dir}/time.csv times the sweep of its runs.csv"
        );
        says(
            doc,
            &[format!(
                "{} runs in {} s on {} threads (`docs/{dir}/time.csv`",
                thousands(runs as f64),
                thousands(num(t, "seconds").round()),
                t["threads"]
            )],
        );
    }
}
