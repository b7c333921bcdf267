//! Criterion-free timing for `swarmseg bench`: the median and mean of repeated calls within a
//! time budget, and the pair-set check across methods.

use crate::canonical;
use crate::methods::Method;
use crate::steps::{StepKind, Workload};
use crate::workload::{motion, Shape};
use std::time::{Duration, Instant};
use swarmseg_core::Dim;
use swarmseg_sim::SimDim;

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
    /// Mean time of one call (for a moving swarm: the rebuilds included).
    pub mean: Duration,
    /// Calls timed.
    pub samples: usize,
    /// Unordered pairs found (neighbour queries only).
    pub pairs: Option<usize>,
}

/// Times the all-pairs query of every method in `methods` on the workload `shape` of `n`
/// robots in `D` dimensions, after checking that all of them return the same pair set.
/// Each method answers the same sequence of queries of the moving swarm ([`Motion`]): its
/// [`Row::mean`] is the cost per query with the rebuilds that motion causes. `progress` is
/// told each method before it runs.
pub fn neighbors<const D: usize>(
    n: usize,
    shape: Shape,
    methods: &[Method],
    min_samples: usize,
    budget: Duration,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Row>, String>
where
    Dim<D>: SimDim<D>,
{
    let mut reference: Option<(Method, Vec<(u32, u32)>)> = None;
    let mut rows = Vec::new();
    for &m in methods.iter().filter(|m| m.runs_at(n)) {
        progress(m.name());
        let mut motion = motion::<D>(shape, n);
        let r = motion.r;
        let mut q = m.build::<D>();
        let got = canonical(q.pairs(motion.first(), r));
        match &reference {
            None => reference = Some((m, got)),
            Some((first, want)) if *want != got => {
                return Err(format!(
                    "{} and {} disagree on {} at N = {n} ({D}D): {} vs {} pairs",
                    first.name(),
                    m.name(),
                    shape.name(),
                    want.len(),
                    got.len()
                ))
            }
            Some(_) => {}
        }
        let (median, mean, samples) = time_calls(
            || {
                let p = motion.next_positions();
                let t = Instant::now();
                std::hint::black_box(q.pairs(p, r));
                t.elapsed()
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
            mean,
            samples,
            pairs: reference.as_ref().map(|(_, p)| p.len()),
        });
    }
    Ok(rows)
}

/// Calls `sample` (which times one call) at least `min_samples` times and while `budget`
/// lasts (at most 1000): the median and the mean of the times, and how many.
fn time_calls(
    mut sample: impl FnMut() -> Duration,
    min_samples: usize,
    budget: Duration,
) -> (Duration, Duration, usize) {
    let start = Instant::now();
    let mut samples = Vec::new();
    while samples.len() < min_samples || (start.elapsed() < budget && samples.len() < 1000) {
        samples.push(sample());
    }
    let mean = samples.iter().sum::<Duration>() / samples.len() as u32;
    samples.sort_unstable();
    (samples[samples.len() / 2], mean, samples.len())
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
            w.sample(); // warm-up
            let (median, mean, samples) = time_calls(|| w.sample(), min_samples, budget);
            Row {
                name: k.name().to_string(),
                multi_threaded: false,
                dim: D,
                n,
                median,
                mean,
                samples,
                pairs: None,
            }
        })
        .collect()
}
