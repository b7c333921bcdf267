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
//! * docs/benchmarks.md: the tables it quotes are what `swarmseg bench report` makes of the
//!   criterion means checked in beside it (docs/benchmarks/results.csv), and
//!   docs/benchmarks/benchmarks-tables.md is that report. Timings cannot be rerun in a test;
//!   the report from them can.
//! * docs/baselines.md's table of the 2014 reproduction over iterations is made here from the
//!   `steps.csv` and `runs.csv` of docs/santos2014-paper/ (the test prints it when it differs).

mod common;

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
    if let Some(robot) = robot_table(&cells) {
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
    ] {
        assert_study_doc(dir, doc);
    }
}

/// The iterations docs/baselines.md tabulates the 2014 reproduction at.
const ITERATIONS: [u64; 14] = [
    0, 10, 20, 50, 100, 150, 200, 500, 1000, 2000, 3000, 4000, 6000, 8000,
];

/// Mean `M` (± its standard deviation), mean mixed pairs and the fraction of runs segregated
/// for good by then, at [`ITERATIONS`], from the sweep's `steps.csv` (per-step means over the
/// runs, as the sweep writes it) and `runs.csv` (`steps_to_segregation`) in `dir`.
fn iteration_table(dir: &std::path::Path) -> String {
    let text = std::fs::read_to_string(dir.join("steps.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (step, mean, std, mixed) = (
        col("step"),
        col("segregation_error_mean"),
        col("segregation_error_std"),
        col("mixed_pairs_mean"),
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let cells = cell_stats(dir).unwrap();
    assert_eq!(cells.len(), 1, "one cell: the paper's setting");
    // The segregated runs' steps to segregation; the others never count.
    let (reached, runs) = (&cells[0].steps_to_segregation, cells[0].runs);
    let mut md = String::from(
        "| iteration | mean M | std of M | mean mixed pairs | runs segregated for good by then |\n\
         |---|---|---|---|---|\n",
    );
    for it in ITERATIONS {
        let r = rows
            .iter()
            .find(|r| r[step].parse::<u64>().unwrap() == it)
            .unwrap_or_else(|| panic!("no recorded step {it}"));
        let by_then = reached.iter().filter(|&&s| s <= it).count();
        md += &format!(
            "| {it} | {:.1} | {:.1} | {:.1} | {:.2} |\n",
            r[mean].parse::<f64>().unwrap(),
            r[std].parse::<f64>().unwrap(),
            r[mixed].parse::<f64>().unwrap(),
            by_then as f64 / runs as f64
        );
    }
    md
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
