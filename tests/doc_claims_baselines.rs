//! The baselines reading's medians with their intervals (docs/baselines.md, "Speed"),
//! recomputed from docs/baselines/runs.csv; the way tests/doc_claims.rs checks the rest.

mod claims;
mod common;

use claims::*;
use swarmseg::swarmseg_study::stats;

/// `median [lo, hi]` of the runs' steps to segregation, or only `[lo, hi]`.
fn median_ci(rows: &[&Row], with_median: bool) -> String {
    let mut v: Vec<Option<f64>> = rows
        .iter()
        .map(|r| r["steps_to_segregation"].parse().ok())
        .collect();
    v.sort_by(|a, b| {
        a.unwrap_or(f64::INFINITY)
            .total_cmp(&b.unwrap_or(f64::INFINITY))
    });
    let w = |x: Option<f64>| x.map_or("never".to_string(), thousands);
    let (lo, hi) = stats::median_interval(&v).expect("enough runs for an interval");
    let interval = format!("[{}, {}]", w(lo), w(hi));
    if with_median {
        format!("{} {interval}", w(stats::median(&v)))
    } else {
        interval
    }
}

#[test]
fn baselines_speed_intervals_are_their_runs() {
    let all = rows("baselines", "runs.csv");
    let cell = |case: &str, loss: &str| {
        select(
            &all,
            &[
                ("case", case),
                ("backend", "ideal"),
                ("axis", "faults.message_loss"),
                ("faults.message_loss", loss),
            ],
        )
    };
    let base = cell("santos2014", "0.0");
    let never = base.iter().filter(|r| !segregated(r)).count();
    says(
        "baselines.md",
        &[
            format!(
                "The intervals overlap all the same ({} against {}): {never} of the baseline's {} \
                 runs never segregate",
                median_ci(&base, false),
                median_ci(&cell("curve", "0.0"), false),
                base.len()
            ),
            format!(
                "With 90% of messages lost the medians do differ ({} against {} on `ideal`)",
                median_ci(&cell("santos2014", "0.9"), true),
                median_ci(&cell("curve", "0.9"), true)
            ),
        ],
    );
}
