//! Docs that quote results cannot drift from the code.
//!
//! * docs/fig2.md: its table is what a fresh `swarmseg sweep scenes/sweeps/fig2.toml` writes
//!   to `summary.md` — the sweep is rerun here (150 runs; under a minute on 2 cores).
//! * docs/robustness.md, docs/contact-scale.md, docs/baselines.md and docs/robot-models.md:
//!   their tables are what
//!   the code's report (`swarmseg_study::cell_stats` + `summary_table`) makes of the `runs.csv`
//!   checked in beside them (docs/robustness/, docs/contact-scale/, docs/baselines/,
//!   docs/santos2014-paper/), and those files are what their sweep writes (byte-identical on
//!   every run; the command is in each doc). The sweeps themselves take minutes to most of an
//!   hour, too long for `cargo test`.
//! * And those `runs.csv` are still what the code makes: one shard of each study's sweep
//!   (`--shard k/n`, a few runs of cheap cells, both backends where the study has both) is
//!   rerun here, and every row it writes must equal, field for field as written, the row of the
//!   same run in the checked-in file. A change that moves a study fails here until the study is
//!   regenerated.
//! * docs/benchmarks.md: the tables it quotes are what `swarmseg bench report` makes of the
//!   criterion means checked in beside it (docs/benchmarks/results.csv), and
//!   docs/benchmarks/benchmarks-tables.md is that report. Timings cannot be rerun in a test;
//!   the report from them can. (Its quick benches' tables, and that every table has its data:
//!   tests/doc_benchmarks.rs.)
//! * docs/baselines.md's table of the 2014 reproduction over iterations is made here from the
//!   `steps.csv` and `runs.csv` of docs/santos2014-paper/ (the test prints it when it differs).

use crate::common;

use swarmseg::swarmseg_study::report::read_manifest;
use swarmseg::swarmseg_study::{cell_stats, robot_table, summary_table};

fn doc(name: &str) -> String {
    let path = common::root().join("docs").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The doc quotes `table` verbatim, as one block of lines.
fn assert_quotes(name: &str, table: &str) {
    let text = doc(name);
    assert!(
        text.contains(table.trim_end()),
        "docs/{name} does not quote the table the code makes now; regenerate it (the command \
         is in the doc). Now:\n{table}"
    );
}

#[test]
fn fig2_doc_quotes_a_fresh_sweep() {
    let out = std::env::temp_dir().join(format!("swarmseg-docs-fig2-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let spec = common::root().join("scenes/sweeps/fig2.toml");
    let (code, _, err) = common::cli(&[
        "sweep",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert_quotes("fig2.md", &summary);
}

/// `docs/<doc>` quotes the report of the `runs.csv` in `docs/<dir>/`.
fn assert_study_doc(dir: &str, doc: &str) {
    let path = common::root().join("docs").join(dir);
    let cells = cell_stats(&path).unwrap_or_else(|e| panic!("{dir}: {e}"));
    assert!(!cells.is_empty(), "{dir}: no cells");
    assert_quotes(doc, &summary_table(&cells));
    let by = read_manifest(&path)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .report_by;
    if let Some(robot) = robot_table(&cells, by) {
        assert_quotes(doc, &robot);
    }
}

#[test]
fn study_docs_quote_their_runs() {
    for (dir, doc) in [
        ("robustness", "robustness.md"),
        ("contact-scale", "contact-scale.md"),
        ("baselines", "baselines.md"),
        ("baselines-failures", "baselines.md"),
        ("santos2014-paper", "baselines.md"),
        ("robot-models", "robot-models.md"),
        ("robot-models-curve-a", "robot-models.md"),
        ("robot-models-levers", "robot-models.md"),
    ] {
        assert_study_doc(dir, doc);
    }
}

/// The rows of a `runs.csv`: its header and, by run index (the first column), each row's
/// fields as written.
fn runs_by_index(path: &std::path::Path) -> (Vec<String>, Vec<(u64, Vec<String>)>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            let fields: Vec<String> = rec.iter().map(str::to_string).collect();
            (fields[0].parse().unwrap(), fields)
        })
        .collect();
    (header, rows)
}

/// Reruns `--shard {shard}` of `scenes/sweeps/{sweep}.toml` and checks its rows against those
/// of the same runs in `docs/{dir}/runs.csv`: every column the shard writes equal as written
/// (columns are matched by position among equal names, as `backend` is both a parameter and
/// a summary field), and a column only the full sweep has empty in those rows (a summary
/// field that none of the shard's runs has). Returns how many rows and which backends.
fn shard_matches(sweep: &str, dir: &str, shard: &str) -> (usize, Vec<String>) {
    let out = std::env::temp_dir().join(format!(
        "swarmseg-docs-shard-{sweep}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let spec = common::root().join(format!("scenes/sweeps/{sweep}.toml"));
    let (code, _, err) = common::cli(&[
        "sweep",
        spec.to_str().unwrap(),
        "--shard",
        shard,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{sweep} --shard {shard}: {err}");
    let (fresh_header, fresh) = runs_by_index(&out.join("runs.csv"));
    let (header, checked) = runs_by_index(&common::root().join("docs").join(dir).join("runs.csv"));
    // The k-th column named `name` in `h`.
    let nth = |h: &[String], name: &str, k: usize| {
        h.iter()
            .enumerate()
            .filter(|(_, c)| *c == name)
            .nth(k)
            .map(|(i, _)| i)
    };
    let occurrence = |h: &[String], i: usize| h[..i].iter().filter(|c| **c == h[i]).count();
    let mut backends = Vec::new();
    for (run, row) in &fresh {
        let (_, old) = checked
            .iter()
            .find(|(r, _)| r == run)
            .unwrap_or_else(|| panic!("{dir}: no run {run} in the checked-in runs.csv"));
        for (i, name) in header.iter().enumerate() {
            let was = &old[i];
            let now = nth(&fresh_header, name, occurrence(&header, i)).map(|j| &row[j]);
            assert!(
                now.map_or(was.is_empty(), |now| now == was),
                "docs/{dir}/runs.csv, run {run}, column {name}: checked in {was:?}, a fresh                  run gives {now:?}; regenerate the study (its command is in its doc)"
            );
        }
        let backend = &row[nth(&fresh_header, "backend", 0).unwrap()];
        if !backends.contains(backend) {
            backends.push(backend.clone());
        }
    }
    std::fs::remove_dir_all(&out).ok();
    (fresh.len(), backends)
}

#[test]
fn study_runs_are_what_the_code_makes_now() {
    // (sweep, its folder in docs/, the shard rerun, the backends it must hold)
    let shards: [(&str, &str, &str, &[&str]); 9] = [
        ("robustness", "robustness", "1/176", &["ideal", "rapier"]),
        ("santos2014-fit", "santos2014-fit", "1/300", &["ideal"]),
        (
            "robot-models-levers",
            "robot-models-levers",
            "1/45",
            &["ideal"],
        ),
        ("baselines", "baselines", "1/176", &["ideal", "rapier"]),
        (
            "baselines-failures",
            "baselines-failures",
            "1/32",
            &["ideal", "rapier"],
        ),
        ("santos2014-paper", "santos2014-paper", "1/100", &["ideal"]),
        ("robot-models", "robot-models", "1/32", &["ideal", "rapier"]),
        (
            "robot-models-curve-a",
            "robot-models-curve-a",
            "1/96",
            &["ideal", "rapier"],
        ),
        (
            "contact-scale",
            "contact-scale",
            CONTACT_SCALE_SHARD,
            &["ideal", "rapier"],
        ),
    ];
    for (sweep, dir, shard, want) in shards {
        let start = std::time::Instant::now();
        let (rows, backends) = shard_matches(sweep, dir, shard);
        println!(
            "{sweep} --shard {shard}: {rows} runs match, backends {backends:?} ({:.1} s)",
            start.elapsed().as_secs_f64()
        );
        assert!(rows >= 2, "{sweep}: {rows} runs");
        for b in want {
            assert!(
                backends.iter().any(|x| x == b),
                "{sweep}: no {b} run in {backends:?}"
            );
        }
    }
}

/// The contact-scale shard: two of the N = 100 runs, runs 0 (ideal, no barrier) and 150
/// (rapier, barriers); the sweep lists its cases in order and deals runs round-robin, and the
/// N = 100 runs are indices 0–191 (the larger swarms would take minutes here).
const CONTACT_SCALE_SHARD: &str = "1/150";

/// One curve of the paper's figure: `(iteration, M)` at the iterations it is read at.
type PaperCurve = [(u64, Option<f64>); 11];

/// The 2014 paper's figure of mean M over 100 runs (each unordered pair of types once), read
/// from its vector data: `(iteration, M)` for 5, 10 and 15 types; `None` where the paper's
/// curve has left the plot.
const PAPER: [(&str, PaperCurve); 3] = [
    (
        "5 types",
        [
            (1, Some(590.0)),
            (2, Some(516.0)),
            (5, Some(361.0)),
            (10, Some(310.0)),
            (20, Some(297.0)),
            (50, Some(243.0)),
            (100, Some(100.0)),
            (150, Some(16.0)),
            (200, Some(2.4)),
            (300, Some(1.0)),
            (500, None),
        ],
    ),
    (
        "10 types",
        [
            (1, Some(1820.0)),
            (2, Some(1635.0)),
            (5, Some(1235.0)),
            (10, Some(1090.0)),
            (20, Some(1045.0)),
            (50, Some(910.0)),
            (100, Some(634.0)),
            (150, Some(363.0)),
            (200, Some(168.0)),
            (300, Some(18.0)),
            (500, Some(1.0)),
        ],
    ),
    (
        "15 types",
        [
            (1, Some(2954.0)),
            (2, Some(2680.0)),
            (5, Some(2085.0)),
            (10, Some(1864.0)),
            (20, Some(1790.0)),
            (50, Some(1583.0)),
            (100, Some(1234.0)),
            (150, Some(886.0)),
            (200, Some(591.0)),
            (300, Some(204.0)),
            (500, Some(10.0)),
        ],
    ),
];

/// For each type count, the paper's M beside ours at the paper's iterations (its iteration k
/// is the state after k − 1 steps), ours in the figure's convention (half of docs/semantics.md
/// §3's ordered-pair sum) ± its standard deviation and in §3's, whether it is within the target
/// (25% of the paper's value or 15, from iteration 5 on), the mean mixed pairs and the
/// fraction of runs segregated for good by then; from the sweep's `steps.csv` (per-step means
/// over the runs, as the sweep writes it) and `runs.csv` (`steps_to_segregation`) in `dir`.
fn iteration_table(dir: &std::path::Path) -> String {
    let text = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (cell, step, mean, std, mixed) = (
        col("cell"),
        col("step"),
        col("segregation_error_mean"),
        col("segregation_error_std"),
        col("mixed_pairs_mean"),
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let cells = cell_stats(dir).unwrap();
    assert_eq!(cells.len(), PAPER.len(), "one cell per type count");
    let mut md = String::from(
        "| types | iteration | paper's M | our M (± sd) | our M, ordered pairs | within target | \
         mean mixed pairs | runs segregated for good by then |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for (name, paper) in PAPER {
        let stats = cells
            .iter()
            .find(|c| c.cell == name)
            .unwrap_or_else(|| panic!("no cell {name}"));
        let (reached, runs) = (&stats.steps_to_segregation, stats.runs);
        for (it, value) in paper {
            let r = rows
                .iter()
                .find(|r| r[cell] == name && r[step].parse::<u64>().unwrap() == it - 1)
                .unwrap_or_else(|| panic!("{name}: no recorded step {}", it - 1));
            let m = r[mean].parse::<f64>().unwrap();
            let ours = m / 2.0;
            let within = match value {
                Some(p) if it >= 5 => {
                    if (ours - p).abs() <= (0.25 * p).max(15.0) {
                        "yes"
                    } else {
                        "**no**"
                    }
                }
                _ => "–",
            };
            let by_then = reached.iter().filter(|&&s| s < it).count();
            md += &format!(
                "| {} | {it} | {} | {ours:.1} ± {:.1} | {m:.1} | {within} | {:.1} | {:.2} |\n",
                name.trim_end_matches(" types"),
                value.map_or("–".to_string(), |p| format!("{p}")),
                r[std].parse::<f64>().unwrap() / 2.0,
                r[mixed].parse::<f64>().unwrap(),
                by_then as f64 / runs as f64
            );
        }
    }
    md
}

/// The fit of `α` (docs/baselines.md, "One fitted parameter"): for each `α` of
/// `docs/santos2014-fit/steps.csv`, the largest error of the 5-type mean M (the figure's
/// convention) over the paper's iterations from 5 on, each a fraction of its target (25% of
/// the paper's value or 15, whichever is larger), in the sweep's order; the best in bold.
fn fit_scores(dir: &std::path::Path) -> String {
    let text = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers().unwrap().clone();
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (cell, step, mean) = (col("cell"), col("step"), col("segregation_error_mean"));
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let paper = PAPER[0].1;
    let mut cells: Vec<String> = Vec::new();
    for r in &rows {
        if !cells.iter().any(|c| c == &r[cell]) {
            cells.push(r[cell].to_string());
        }
    }
    let scores: Vec<f64> = cells
        .iter()
        .map(|name| {
            paper
                .iter()
                .filter(|(it, _)| *it >= 5)
                .filter_map(|(it, value)| value.map(|p| (*it, p)))
                .map(|(it, p)| {
                    let r = rows
                        .iter()
                        .find(|r| &r[cell] == name && r[step].parse::<u64>().unwrap() == it - 1)
                        .unwrap_or_else(|| panic!("{name}: no recorded step {}", it - 1));
                    let ours = r[mean].parse::<f64>().unwrap() / 2.0;
                    (ours - p).abs() / (0.25 * p).max(15.0)
                })
                .fold(0.0, f64::max)
        })
        .collect();
    let best = scores
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
        .0;
    scores
        .iter()
        .enumerate()
        .map(|(k, s)| {
            if k == best {
                format!("**{s:.2}**")
            } else {
                format!("{s:.2}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn baselines_doc_quotes_the_fit_of_alpha() {
    let scores = fit_scores(&common::root().join("docs/santos2014-fit"));
    let doc = std::fs::read_to_string(common::root().join("docs/baselines.md")).unwrap();
    assert!(
        doc.contains(&format!("whichever is larger): {scores}.")),
        "docs/baselines.md's fit scores are not what docs/santos2014-fit/steps.csv gives: {scores}"
    );
}

#[test]
fn baselines_doc_quotes_the_2014_reproduction() {
    let table = iteration_table(&common::root().join("docs/santos2014-paper"));
    assert_quotes("baselines.md", &table);
}

#[test]
fn benchmarks_doc_quotes_its_criterion_run() {
    let out = std::env::temp_dir().join(format!("swarmseg-docs-bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let results = common::root().join("docs/benchmarks/results.csv");
    let (code, _, err) = common::cli(&[
        "bench",
        "report",
        "--results",
        results.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let tables = std::fs::read_to_string(out.join("benchmarks-tables.md")).unwrap();
    assert_eq!(
        doc("benchmarks/benchmarks-tables.md"),
        tables,
        "docs/benchmarks/benchmarks-tables.md is not the report of docs/benchmarks/results.csv"
    );
    // Every table the doc shows is one of the report's, verbatim.
    let text = doc("benchmarks.md");
    let mut quoted = 0;
    for block in tables.split("### ").skip(1) {
        let heading = block.lines().next().unwrap_or_default();
        if text.contains(&format!("### {heading}\n")) {
            assert_quotes("benchmarks.md", &format!("### {block}"));
            quoted += 1;
        }
    }
    assert!(
        quoted >= 4,
        "docs/benchmarks.md quotes {quoted} of the report's tables"
    );
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(
        csv,
        std::fs::read_to_string(&results).unwrap(),
        "results.csv round-trips"
    );
    let _ = std::fs::remove_dir_all(&out);
}
