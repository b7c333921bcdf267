//! The quick benches' rows as data: `swarmseg bench neighbors|step --csv FILE` writes every row
//! its tables print (and the share and crowd lines below them) to `FILE`, and `swarmseg bench
//! table FILE…` turns such files back into the Markdown table docs/benchmarks.md quotes, one
//! column per dimension, size and rapier thread count. The doc's tables are remade from the
//! checked-in files by a test, so a number in them is always one a run wrote.
//!
//! The file is written whole at the end, through a temporary file renamed into place, so a
//! bench that fails or is interrupted leaves no half-written table.

use crate::Failure;
use anyhow::Context;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use swarmseg_bench::quick::{Row, StepTable};
use swarmseg_bench::StepKind;

/// One row of a quick bench, as `--csv` writes it. The share columns are filled on the
/// `rapier-step` row (they are of its steps), the crowd columns on `rapier-crowd-step`'s.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// `neighbors` or `step`.
    pub bench: String,
    /// Dimension.
    pub dim: usize,
    /// Robots.
    pub n: usize,
    /// The swarm queried (`neighbors`); empty for `step`.
    pub workload: String,
    /// Method (`neighbors`) or workload (`step`).
    pub method: String,
    /// `1` or `all` (rayon's threads).
    pub threads: String,
    /// The threads rapier's own step ran on (`--rapier-threads`).
    pub rapier_threads: u32,
    /// Mean seconds a call.
    pub mean_s: f64,
    /// Median seconds a call.
    pub median_s: f64,
    /// Calls timed.
    pub samples: usize,
    /// Unordered pairs found (`neighbors`).
    pub pairs: Option<usize>,
    /// `(rapier-step − rapier-physics) / rapier-physics` over the same steps.
    pub share: Option<f64>,
    /// The steps that share is of.
    pub share_steps: Option<u64>,
    /// Broad-phase rebuilds among them.
    pub rebuilds: Option<u64>,
    /// The share's part that is the step's own loops, timed by stage in the same steps (files
    /// written before it was added lack the column).
    #[serde(default)]
    pub share_loops: Option<f64>,
    /// The backend's bookkeeping around rapier's step, µs a step, timed by stage likewise.
    #[serde(default)]
    pub bookkeeping_us: Option<f64>,
    /// The jammed crowd's robot-steps a second, from its mean step.
    pub crowd_robot_steps_per_s: Option<f64>,
    /// Its contacts a robot, averaged over its steps.
    pub crowd_contacts_per_robot: Option<f64>,
    /// The deepest overlap its steps ended with, in % of a robot's radius.
    pub crowd_deepest_pct_r: Option<f64>,
}

impl Record {
    fn of(bench: &str, workload: &str, rapier_threads: u32, r: &Row) -> Record {
        Record {
            bench: bench.to_string(),
            dim: r.dim,
            n: r.n,
            workload: workload.to_string(),
            method: r.name.clone(),
            threads: if r.multi_threaded { "all" } else { "1" }.to_string(),
            rapier_threads,
            mean_s: r.mean.as_secs_f64(),
            median_s: r.median.as_secs_f64(),
            samples: r.samples,
            pairs: r.pairs,
            ..Record::default()
        }
    }

    /// The records of one `neighbors` table.
    pub fn of_neighbors(workload: &str, rows: &[Row]) -> Vec<Record> {
        rows.iter()
            .map(|r| Record::of("neighbors", workload, 1, r))
            .collect()
    }

    /// The records of one `step` table, the share and crowd lines on their rows.
    pub fn of_steps(table: &StepTable, rapier_threads: u32) -> Vec<Record> {
        let mut records: Vec<Record> = table
            .rows
            .iter()
            .map(|r| Record::of("step", "", rapier_threads, r))
            .collect();
        for rec in &mut records {
            if rec.method == StepKind::Rapier.name() {
                if let Some(s) = &table.share {
                    rec.share = Some(s.ours_over_rapier());
                    rec.share_steps = Some(s.steps);
                    rec.rebuilds = Some(s.rebuilds);
                    rec.share_loops = Some(s.split().0);
                    rec.bookkeeping_us = Some(s.stages.per_step_us(s.stages.backend));
                }
            }
            if rec.method == StepKind::RapierCrowd.name() {
                if let Some(c) = &table.crowd {
                    rec.crowd_robot_steps_per_s = Some(c.robot_steps_per_s(rec.mean_s));
                    rec.crowd_contacts_per_robot = Some(c.contacts_per_robot());
                    rec.crowd_deepest_pct_r = Some(100.0 * c.deepest);
                }
            }
        }
        records
    }
}

/// Refuses, before anything is timed, a `--csv` path that could not be written at the end: a
/// folder, or a file in a folder that does not exist.
pub fn check_target(path: &Path) -> Result<(), Failure> {
    if path.is_dir() {
        return Err(Failure::bad(format!(
            "--csv {}: is a folder; give a file name",
            path.display()
        )));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(Failure::bad(format!(
            "--csv {}: the folder {} does not exist",
            path.display(),
            parent.display()
        )));
    }
    Ok(())
}

/// Reads a file `--csv` wrote; a missing column, a bad value or an empty file is an error
/// naming the file and the line (exit 2).
pub fn read(path: &Path) -> Result<Vec<Record>, Failure> {
    let mut reader = csv::Reader::from_path(path)
        .map_err(|e| Failure::bad(format!("{}: cannot be read: {e}", path.display())))?;
    let mut records = Vec::new();
    for (i, rec) in reader.deserialize::<Record>().enumerate() {
        let rec =
            rec.map_err(|e| Failure::bad(format!("{}: line {}: {e}", path.display(), i + 2)))?;
        if !(rec.mean_s.is_finite() && rec.mean_s > 0.0) {
            return Err(Failure::bad(format!(
                "{}: line {}: mean_s must be a positive number of seconds, got {}",
                path.display(),
                i + 2,
                rec.mean_s
            )));
        }
        records.push(rec);
    }
    if records.is_empty() {
        return Err(Failure::bad(format!("{}: no rows", path.display())));
    }
    Ok(records)
}

/// A table's column: one dimension, size, swarm and rapier thread count.
type Column = (usize, usize, String, u32);

fn column(r: &Record) -> Column {
    (r.dim, r.n, r.workload.clone(), r.rapier_threads)
}

/// `10³` for a power of ten, else the number with thousands separators.
fn size(n: usize) -> String {
    let digits = n.to_string();
    if n >= 10 && digits[1..].bytes().all(|b| b == b'0') && digits.starts_with('1') {
        return format!("10{}", superscript(&(digits.len() - 1).to_string()));
    }
    thousands(n as u64)
}

/// An exponent's digits (and sign) as superscripts: `-5` → `⁻⁵`.
fn superscript(exp: &str) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    exp.chars()
        .map(|c| match c.to_digit(10) {
            Some(d) => SUP[d as usize],
            None if c == '-' => '⁻',
            None => c,
        })
        .collect()
}

fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// `2.93·10⁵`: three significant digits and a power of ten.
fn scientific(x: f64) -> String {
    let text = format!("{x:.2e}");
    let (mantissa, exp) = text.split_once('e').unwrap_or((&text, "0"));
    format!("{mantissa}·10{}", superscript(exp))
}

/// The Markdown table of `records` (from one or more files): a column per dimension, size,
/// swarm and rapier thread count in the order first met; a row per method's mean, then the
/// share, bare-step and crowd lines where their rows were timed. A cell a column lacks is `—`.
pub fn markdown(records: &[Record]) -> String {
    let mut columns: Vec<Column> = Vec::new();
    let mut methods: Vec<String> = Vec::new();
    for r in records {
        if !columns.contains(&column(r)) {
            columns.push(column(r));
        }
        if !methods.contains(&r.method) {
            methods.push(r.method.clone());
        }
    }
    let threaded = columns.iter().any(|c| c.3 != 1);
    let find = |c: &Column, m: &str| records.iter().find(|r| &column(r) == c && r.method == m);
    let mut out = String::from("|");
    for c in &columns {
        out += &format!(" | {}D, {}", c.0, size(c.1));
        if !c.2.is_empty() {
            out += &format!(", {}", c.2);
        }
        if threaded {
            let t = if c.3 == 1 { "thread" } else { "threads" };
            out += &format!(", {} {t}", c.3);
        }
    }
    out += " |\n|---|";
    out += &"---:|".repeat(columns.len());
    out += "\n";
    let mut line = |label: &str, cell: &dyn Fn(&Column) -> Option<String>| {
        let cells: Vec<String> = columns
            .iter()
            .map(|c| cell(c).unwrap_or_else(|| "—".to_string()))
            .collect();
        if cells.iter().any(|s| s != "—") {
            out += &format!("| {label} | {} |\n", cells.join(" | "));
        }
    };
    for m in &methods {
        let secs = |c: &Column| find(c, m).map(|r| human(r.mean_s));
        line(&format!("`{m}` (mean)"), &secs);
    }
    let rapier = StepKind::Rapier.name();
    let crowd = StepKind::RapierCrowd.name();
    line("steps measured (broad-phase rebuilds among them)", &|c| {
        let r = find(c, rapier)?;
        Some(format!(
            "{} ({})",
            thousands(r.share_steps?),
            thousands(r.rebuilds?)
        ))
    });
    line("**ours / rapier's**, (step − own) / own", &|c| {
        Some(format!("**{:.2}**", find(c, rapier)?.share?))
    });
    line("(step − bare) / bare (a lower bound on ours)", &|c| {
        let (step, bare) = (find(c, rapier)?, find(c, StepKind::RapierBare.name())?);
        Some(format!("{:.2}", (step.mean_s - bare.mean_s) / bare.mean_s))
    });
    for (model, plain) in [
        (StepKind::IdealUnicycle, StepKind::Ideal),
        (StepKind::RapierUnicycle, StepKind::Rapier),
        (StepKind::IdealBarrier, StepKind::Ideal),
        (StepKind::RapierBarrier, StepKind::Rapier),
    ] {
        let label = format!("`{}` / `{}` (means)", model.name(), plain.name());
        line(&label, &|c| {
            let (m, p) = (find(c, model.name())?, find(c, plain.name())?);
            Some(format!("{:.2}", m.mean_s / p.mean_s))
        });
    }
    line("robot-steps a second, crowd", &|c| {
        Some(scientific(find(c, crowd)?.crowd_robot_steps_per_s?))
    });
    line("contacts a robot, crowd", &|c| {
        Some(format!("{:.2}", find(c, crowd)?.crowd_contacts_per_robot?))
    });
    line("deepest overlap, crowd (% of R)", &|c| {
        Some(format!("{:.2}", find(c, crowd)?.crowd_deepest_pct_r?))
    });
    out
}

/// Seconds as the bench's tables print them (`1.234 ms`, `567.8 µs`).
pub fn human(s: f64) -> String {
    if s >= 1.0 {
        format!("{s:.3} s")
    } else if s >= 1e-3 {
        format!("{:.3} ms", s * 1e3)
    } else {
        format!("{:.1} µs", s * 1e6)
    }
}

/// `swarmseg bench table FILE…`: the Markdown table of the files' rows.
pub fn table(files: &[PathBuf], out: &mut dyn std::io::Write) -> Result<(), Failure> {
    if files.is_empty() {
        return Err(Failure::bad(
            "bench table: give one or more files `--csv` wrote".to_string(),
        ));
    }
    let mut records = Vec::new();
    for f in files {
        records.extend(read(f)?);
    }
    out.write_all(markdown(&records).as_bytes())
        .context("writing the table")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(n: usize, method: &str, mean_s: f64) -> Record {
        Record {
            bench: "step".into(),
            dim: 2,
            n,
            workload: String::new(),
            method: method.into(),
            threads: "1".into(),
            rapier_threads: 1,
            mean_s,
            median_s: mean_s,
            samples: 10,
            ..Record::default()
        }
    }

    #[test]
    fn sizes_and_powers_read_as_the_doc_writes_them() {
        assert_eq!(size(1000), "10³");
        assert_eq!(size(100_000), "10⁵");
        assert_eq!(size(2500), "2,500");
        assert_eq!(size(20), "20");
        assert_eq!(scientific(293_000.0), "2.93·10⁵");
        assert_eq!(thousands(1200), "1,200");
    }

    #[test]
    fn a_table_has_a_column_per_size_and_a_dash_where_a_row_was_not_timed() {
        let mut step = rec(1000, "rapier-step", 4e-4);
        step.share = Some(0.8);
        step.share_steps = Some(1200);
        step.rebuilds = Some(8);
        let records = vec![
            step,
            rec(1000, "rapier-physics", 2e-4),
            rec(10_000, "rapier-physics", 3.5e-3),
        ];
        let t = markdown(&records);
        assert!(
            t.starts_with("| | 2D, 10³ | 2D, 10⁴ |\n|---|---:|---:|\n"),
            "{t}"
        );
        assert!(t.contains("| `rapier-step` (mean) | 400.0 µs | — |"), "{t}");
        assert!(
            t.contains("| `rapier-physics` (mean) | 200.0 µs | 3.500 ms |"),
            "{t}"
        );
        assert!(t.contains("| 1,200 (8) | — |"), "{t}");
        assert!(t.contains("| **0.80** | — |"), "{t}");
        assert!(!t.contains("crowd"), "{t}");
    }

    #[test]
    fn written_records_read_back_equal() {
        let dir = std::env::temp_dir().join(format!("swarmseg-bench-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("rows.csv");
        let mut crowd = rec(10_000, "rapier-crowd-step", 0.0553);
        crowd.crowd_robot_steps_per_s = Some(1.81e5);
        crowd.crowd_contacts_per_robot = Some(1.28);
        crowd.crowd_deepest_pct_r = Some(5.27);
        let records = vec![rec(1000, "ideal-step", 1.2e-4), crowd];
        crate::write_csv(&path, &records).unwrap();
        assert_eq!(read(&path).unwrap(), records);
        assert!(!dir.join("rows.csv.partial").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
