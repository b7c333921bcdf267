//! What the tests of the study docs' readings share (tests/doc_claims.rs,
//! tests/doc_claims_robotarium.rs): the checked-in runs read as rows, the numbers written as
//! the docs write them, and `says`, which fails with every phrase a doc no longer says.
#![allow(dead_code)]

use std::collections::BTreeMap;

use swarmseg::swarmseg_study::stats;

use crate::common;

/// One run: its fields by column name (the first of equal names: `backend` is both a
/// parameter and a summary field, with the same value).
pub type Row = BTreeMap<String, String>;

/// The rows of `docs/<dir>/<file>`.
pub fn rows(dir: &str, file: &str) -> Vec<Row> {
    let path = common::root().join("docs").join(dir).join(file);
    let mut reader = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{dir}/{file}: {e}"));
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    reader
        .records()
        .map(|r| {
            let mut row = Row::new();
            for (k, v) in header.iter().zip(r.unwrap().iter()) {
                row.entry(k.clone()).or_insert_with(|| v.to_string());
            }
            row
        })
        .collect()
}

/// The rows whose every `(column, value)` in `keys` matches as written.
pub fn select<'a>(rows: &'a [Row], keys: &[(&str, &str)]) -> Vec<&'a Row> {
    rows.iter()
        .filter(|r| {
            keys.iter()
                .all(|(k, v)| r.get(*k).map(String::as_str) == Some(*v))
        })
        .collect()
}

/// The rows among `rows` whose `column` is `value` as written.
pub fn only<'a>(rows: &[&'a Row], column: &str, value: &str) -> Vec<&'a Row> {
    rows.iter()
        .copied()
        .filter(|r| r[column] == value)
        .collect()
}

pub fn num(row: &Row, column: &str) -> f64 {
    row[column]
        .parse()
        .unwrap_or_else(|_| panic!("{column} = {:?} is not a number", row[column]))
}

pub fn segregated(row: &Row) -> bool {
    row["segregated"] == "true"
}

pub fn fraction(rows: &[&Row]) -> f64 {
    assert!(!rows.is_empty(), "no rows selected");
    rows.iter().filter(|r| segregated(r)).count() as f64 / rows.len() as f64
}

pub fn mean(values: impl IntoIterator<Item = f64>) -> f64 {
    let v: Vec<f64> = values.into_iter().collect();
    assert!(!v.is_empty(), "mean of nothing");
    v.iter().sum::<f64>() / v.len() as f64
}

pub fn sum(rows: &[&Row], column: &str) -> f64 {
    rows.iter().map(|r| num(r, column)).sum()
}

/// `lo–hi` of `values`, each written by `fmt`; one value where both write the same.
pub fn span(values: impl IntoIterator<Item = f64>, fmt: fn(f64) -> String) -> String {
    let v: Vec<f64> = values.into_iter().collect();
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = (fmt(lo), fmt(hi));
    if lo == hi {
        lo
    } else {
        format!("{lo}–{hi}")
    }
}

pub fn d0(x: f64) -> String {
    format!("{x:.0}")
}
pub fn d1(x: f64) -> String {
    format!("{x:.1}")
}
pub fn d2(x: f64) -> String {
    format!("{x:.2}")
}

/// Two significant digits, as the readings write measured sizes (0.0020, 0.11, 2.3, 26).
pub fn sig2(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let digits = (1 - x.abs().log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// A count with thousands separators (39,724).
pub fn thousands(x: f64) -> String {
    let s = format!("{x:.0}");
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The runs' `column` (a step, or empty for "never"), sorted with "never" last: the order in
/// which the tables take their medians (docs/semantics.md §6 "Study tables").
pub fn ranked(rows: &[&Row], column: &str) -> Vec<Option<f64>> {
    let mut v: Vec<Option<f64>> = rows.iter().map(|r| r[column].parse().ok()).collect();
    v.sort_by(|a, b| {
        a.unwrap_or(f64::INFINITY)
            .total_cmp(&b.unwrap_or(f64::INFINITY))
    });
    v
}

/// The usual median of the runs' `steps_to_segregation`, "never" ranked last (the tables'
/// median); `None` for "never".
pub fn median_steps(rows: &[&Row]) -> Option<f64> {
    stats::median(&ranked(rows, "steps_to_segregation"))
}

/// The median of the runs' steps to segregation and its 95% interval, "never" as `None`.
pub fn median_ci(rows: &[&Row]) -> (Option<f64>, Option<f64>, Option<f64>) {
    let v = ranked(rows, "steps_to_segregation");
    let (lo, hi) = stats::median_interval(&v).expect("enough runs for an interval");
    (stats::median(&v), lo, hi)
}

/// `median [lo, hi]` of the runs' steps to segregation, each written by `w`.
pub fn median_ci_with(rows: &[&Row], w: impl Fn(Option<f64>) -> String) -> String {
    let (m, lo, hi) = median_ci(rows);
    format!("{} [{}, {}]", w(m), w(lo), w(hi))
}

/// `median [lo, hi]` of the runs' time to segregation in whole seconds (`dt` a step), "never"
/// where the tables write it.
pub fn median_secs_ci(rows: &[&Row], dt: f64) -> String {
    median_ci_with(rows, |x| x.map_or("never".to_string(), |x| d0(x * dt)))
}

/// `median [lo, hi]` of the runs' steps to segregation, with thousands separators ("never"
/// where the tables write it).
pub fn median_steps_ci(rows: &[&Row]) -> String {
    median_ci_with(rows, |x| x.map_or("never".to_string(), thousands))
}

/// `f` of the rows of each cell (by the `cell` column) among `rows`, in the cells' order.
pub fn per_cell(rows: &[&Row], f: impl Fn(&[&Row]) -> f64) -> Vec<f64> {
    let mut cells: BTreeMap<&str, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        cells.entry(r["cell"].as_str()).or_default().push(r);
    }
    cells.values().map(|c| f(c)).collect()
}

pub fn squash(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `docs/<name>` says each of `phrases` (whitespace collapsed); the failure lists every phrase
/// it does not say, as the data makes it now.
pub fn says(name: &str, phrases: &[String]) {
    let path = common::root().join("docs").join(name);
    let text = squash(&std::fs::read_to_string(&path).unwrap());
    let missing: Vec<&String> = phrases
        .iter()
        .filter(|p| !text.contains(&squash(p)))
        .collect();
    assert!(
        missing.is_empty(),
        "docs/{name} no longer says what its data makes of these (recomputed now):\n{}",
        missing
            .iter()
            .map(|p| format!("  {p}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}

/// `k` of `n` as the tables write a fraction: `0.40 [0.22, 0.61]`, with its Wilson interval.
pub fn share_ci(k: usize, n: usize) -> String {
    let (lo, hi) = stats::wilson(k, n);
    format!("{:.2} [{lo:.2}, {hi:.2}]", k as f64 / n as f64)
}

/// The fraction of `rows` segregated, as the tables write it ([`share_ci`]).
pub fn fraction_ci(rows: &[&Row]) -> String {
    share_ci(rows.iter().filter(|r| segregated(r)).count(), rows.len())
}

/// The median of `v` (the mean of the two middle values for an even count), as Python's
/// `statistics.median` that tools/python-bench reports.
pub fn median_of(mut v: Vec<f64>) -> f64 {
    assert!(!v.is_empty(), "median of nothing");
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}
