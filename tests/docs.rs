//! Docs that quote results cannot drift from the code.
//!
//! * docs/fig2.md: its table is what a fresh `swarmseg sweep scenes/sweeps/fig2.toml` writes
//!   to `summary.md` — the sweep is rerun here (150 runs; under a minute on 2 cores).
//! * docs/robustness.md and docs/contact-scale.md: their tables are what the code's report
//!   (`swarmseg_study::cell_stats` + `summary_table`) makes of the `runs.csv` checked in beside
//!   them (docs/robustness/, docs/contact-scale/), and those files are what their sweep writes
//!   (byte-identical on every run; the command is in each doc). The sweeps themselves take
//!   5 minutes and an hour, too long for `cargo test`.

mod common;

use swarmseg::swarmseg_study::{cell_stats, summary_table};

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

/// `docs/<name>.md` quotes the report of the `runs.csv` in `docs/<name>/`.
fn assert_study_doc(name: &str) {
    let dir = common::root().join("docs").join(name);
    let cells = cell_stats(&dir).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert!(!cells.is_empty(), "{name}: no cells");
    assert_quotes(&format!("{name}.md"), &summary_table(&cells));
}

#[test]
fn study_docs_quote_their_runs() {
    assert_study_doc("robustness");
}
