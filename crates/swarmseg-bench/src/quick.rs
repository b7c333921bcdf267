//! Criterion-free timing for `swarmseg bench`: a median over repeated calls, within a time
//! budget, and the pair-set check across methods.

use crate::canonical;
use crate::methods::Method;
use crate::steps::{StepKind, Workload};
use crate::workload::{cloud, moved};
use std::time::{Duration, Instant};
use swarmseg_core::Dim;
use swarmseg_sim::SimDim;

/// The median of the times `sample` returns, after one untimed warm-up call: at least
/// `min_samples` calls, more while the budget lasts (at most 1000).
pub fn median_of(
    mut sample: impl FnMut() -> Duration,
    min_samples: usize,
    budget: Duration,
) -> (Duration, usize) {
    sample();
    let start = Instant::now();
    let mut samples = Vec::new();
    while samples.len() < min_samples || (start.elapsed() < budget && samples.len() < 1000) {
        samples.push(sample());
    }
    samples.sort_unstable();
    (samples[samples.len() / 2], samples.len())
}

/// The median time of one call of `f` (see [`median_of`]).
pub fn median_time(mut f: impl FnMut(), min_samples: usize, budget: Duration) -> (Duration, usize) {
    median_of(
        || {
            let t = Instant::now();
            f();
            t.elapsed()
        },
        min_samples,
        budget,
    )
}

/// One row of a `swarmseg bench` table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// Method or workload name.
    pub name: String,
    /// Uses all threads.
    pub multi_threaded: bool,
    /// Dimension.
    pub dim: usize,
    /// Robots.
    pub n: usize,
    /// Median time of one call.
    pub median: Duration,
    /// Calls timed.
    pub samples: usize,
    /// Unordered pairs found (neighbour queries only).
    pub pairs: Option<usize>,
}

/// Times the all-pairs query of every method in `methods` on a cloud of `n` robots in `D`
/// dimensions, after checking that all of them return the same pair set. `progress` is told
/// each method before it runs.
pub fn neighbors<const D: usize>(
    n: usize,
    methods: &[Method],
    min_samples: usize,
    budget: Duration,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Row>, String>
where
    Dim<D>: SimDim<D>,
{
    let c = cloud::<D>(n, 1);
    let next = moved(&c.points, 0.01, 2);
    let r = c.r;
    let mut reference: Option<(Method, Vec<(u32, u32)>)> = None;
    let mut rows = Vec::new();
    for &m in methods.iter().filter(|m| m.runs_at(n)) {
        progress(m.name());
        let mut q = m.build::<D>();
        let got = canonical(q.pairs(&c.points, r));
        match &reference {
            None => reference = Some((m, got)),
            Some((first, want)) if *want != got => {
                return Err(format!(
                    "{} and {} disagree at N = {n} ({D}D): {} vs {} pairs",
                    first.name(),
                    m.name(),
                    want.len(),
                    got.len()
                ))
            }
            Some(_) => {}
        }
        let mut flip = false;
        let (median, samples) = median_time(
            || {
                flip = !flip;
                let p = if flip && m.incremental() {
                    &next
                } else {
                    &c.points
                };
                std::hint::black_box(q.pairs(p, r));
            },
            min_samples,
            budget,
        );
        rows.push(Row {
            name: m.name().to_string(),
            multi_threaded: m.multi_threaded(),
            dim: D,
            n,
            median,
            samples,
            pairs: reference.as_ref().map(|(_, p)| p.len()),
        });
    }
    Ok(rows)
}

/// Times each workload of `kinds` for `n` robots in `D` dimensions.
pub fn steps<const D: usize>(
    n: usize,
    kinds: &[StepKind],
    min_samples: usize,
    budget: Duration,
    progress: &mut dyn FnMut(&str),
) -> Vec<Row>
where
    Dim<D>: SimDim<D>,
{
    kinds
        .iter()
        .map(|&k| {
            progress(k.name());
            let mut w = Workload::<D>::new(k, n);
            let (median, samples) = median_of(|| w.sample(), min_samples, budget);
            Row {
                name: k.name().to_string(),
                multi_threaded: false,
                dim: D,
                n,
                median,
                samples,
                pairs: None,
            }
        })
        .collect()
}
