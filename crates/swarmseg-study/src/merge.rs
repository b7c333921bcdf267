//! `swarmseg sweep-merge`: the shard folders of one sweep into what one unsharded run writes.

use crate::execute::{write_folder, Manifest};
use crate::plan::MAX_RUNS;
use crate::table::{csv_text, read_runs, read_series, rows_text};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Merges shard folders into `out`: the union of their rows, in run order, checked to be one
/// complete sweep (one fingerprint, every run once, rows that parse). The result is
/// byte-identical to an unsharded run's `runs.csv`, `series.csv` and `manifest.json`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<(), String> {
    let mut fingerprint: Option<String> = None;
    let mut total = 0;
    let mut header: Option<csv::StringRecord> = None;
    let mut rows = BTreeMap::new();
    let mut series: BTreeMap<usize, Vec<_>> = BTreeMap::new();
    for d in dirs {
        let path = d.join("manifest.json");
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let m: Manifest =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        if m.total_runs > MAX_RUNS {
            return Err(format!(
                "{}: total_runs is {}; a sweep plans at most {MAX_RUNS} runs",
                path.display(),
                m.total_runs
            ));
        }
        match &fingerprint {
            None => {
                fingerprint = Some(m.fingerprint.clone());
                total = m.total_runs;
            }
            Some(f) if *f != m.fingerprint => {
                return Err(format!(
                    "{} holds a different sweep (fingerprint {} ≠ {f} of {})",
                    d.display(),
                    m.fingerprint,
                    dirs[0].display()
                ))
            }
            Some(_) if total != m.total_runs => {
                return Err(format!(
                    "{}: total_runs is {}, {} says {total}: edited, or from another version",
                    path.display(),
                    m.total_runs,
                    dirs[0].display()
                ))
            }
            _ => {}
        }
        if let Some(run) = m.runs.iter().find(|&&r| r >= total) {
            return Err(format!(
                "{}: run {run} is not below total_runs = {total}",
                path.display()
            ));
        }
        let theirs: BTreeSet<usize> = m.runs.iter().copied().collect();
        let table = read_runs(&d.join("runs.csv"))?;
        if header.get_or_insert_with(|| table.header.clone()) != &table.header {
            return Err(format!("{}: runs.csv has another header", d.display()));
        }
        for (run, record, _) in table.rows {
            if run >= total || !theirs.contains(&run) {
                return Err(format!(
                    "{}: run {run} is not one of this folder's runs (manifest.json)",
                    d.display()
                ));
            }
            if rows.insert(run, record).is_some() {
                return Err(format!("run {run} appears in more than one shard"));
            }
        }
        for row in read_series(&d.join("series.csv"))? {
            if !theirs.contains(&row.run) {
                return Err(format!(
                    "{}: series.csv has a row of run {}, not one of this folder's runs",
                    d.display(),
                    row.run
                ));
            }
            series.entry(row.run).or_default().push(row);
        }
    }
    if rows.len() < total {
        let first = (0..total).find(|i| !rows.contains_key(i)).unwrap_or(0);
        return Err(format!(
            "{} of {total} runs are missing (first: run {first}); merge every shard",
            total - rows.len()
        ));
    }
    if dirs.is_empty() {
        return Err("no shard folders to merge".into());
    }
    let header: Vec<String> = header
        .unwrap_or_default()
        .iter()
        .map(str::to_string)
        .collect();
    let manifest = Manifest {
        fingerprint: fingerprint.unwrap_or_default(),
        total_runs: total,
        runs: (0..total).collect(),
    };
    write_folder(
        out,
        &csv_text(&header, rows.values()),
        &rows_text(series.values().flatten()),
        &manifest,
    )
}
