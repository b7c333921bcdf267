//! The baselines reading's medians with their intervals (docs/baselines.md, "Speed"),
//! recomputed from docs/baselines/runs.csv; the way tests/doc_claims.rs checks the rest.

use crate::claims;

use claims::*;

/// `[lo, hi]` of the runs' steps to segregation, with thousands separators.
fn interval(rows: &[&Row]) -> String {
    let w = |x: Option<f64>| x.map_or("never".to_string(), thousands);
    let (_, lo, hi) = median_ci(rows);
    format!("[{}, {}]", w(lo), w(hi))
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
                interval(&base),
                interval(&cell("curve", "0.0")),
                base.len()
            ),
            format!(
                "With 90% of messages lost the medians do differ ({} against {} on `ideal`)",
                median_steps_ci(&cell("santos2014", "0.9")),
                median_steps_ci(&cell("curve", "0.9"))
            ),
        ],
    );
}
