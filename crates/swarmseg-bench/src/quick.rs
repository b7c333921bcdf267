//! Criterion-free timing for `swarmseg bench`: the median and mean of repeated calls within a
//! time budget, and the pair-set check across methods.

use crate::canonical;
use crate::methods::Method;
use crate::steps::{Crowd, Share, StepKind, Workload};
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

impl Row {
    /// The row of `samples` (not empty): their median, mean and count.
    fn of(
        name: &str,
        multi_threaded: bool,
        dim: usize,
        n: usize,
        samples: Vec<Duration>,
        pairs: Option<usize>,
    ) -> Self {
        let (median, mean, samples) = summary(samples);
        Row {
            name: name.to_string(),
            multi_threaded,
            dim,
            n,
            median,
            mean,
            samples,
            pairs,
        }
    }
}

/// How `swarmseg bench neighbors` times its methods.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Order {
    /// One method after the other, each for its budget: one method's structures in memory
    /// at a time.
    #[default]
    InTurn,
    /// Round-robin, one query of each method per round (the first method of a round moving
    /// on by one each round), for as many rounds as the methods' budgets add up to: every
    /// method's structures are in memory at once, but a machine that slows for a minute slows
    /// every method alike, so the ratios are side by side in time as well as in one run.
    Interleaved,
}

/// How [`neighbors`] times each method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// Calls timed at least.
    pub min_samples: usize,
    /// Time per method (interleaved: the methods' budgets added up, for all of them).
    pub budget: Duration,
    /// Calls made after the pair-set check and before the timed ones, untimed. With `auto`
    /// these hold the Verlet list's first build, which a run of thousands of steps spreads over
    /// all of them and a handful of timed calls cannot.
    pub warmup: usize,
    /// In turn or interleaved.
    pub order: Order,
}

/// One method being timed: its query, its own copy of the moving swarm and its times.
struct Timed<const D: usize> {
    method: Method,
    query: Box<dyn crate::PairQuery<D>>,
    motion: crate::Motion<D>,
}

impl<const D: usize> Timed<D> {
    /// Times the method's next query of its moving swarm.
    fn sample(&mut self) -> Duration {
        let r = self.motion.r;
        let p = self.motion.next_positions();
        let t = Instant::now();
        std::hint::black_box(self.query.pairs(p, r));
        t.elapsed()
    }
}

/// Times the all-pairs query of every method in `methods` on the workload `shape` of `n`
/// robots in `D` dimensions, after checking that all of them return the same pair set.
/// Each method answers the same sequence of queries of the moving swarm ([`Motion`]): its
/// [`Row::mean`] is the cost per query with the rebuilds that motion causes. `timing` says
/// how many calls, for how long, after how many untimed ones, in turn or interleaved.
/// `progress` is told each method before it runs (interleaved: before its pair set is
/// checked, and then once for all).
///
/// [`Motion`]: crate::Motion
pub fn neighbors<const D: usize>(
    n: usize,
    shape: Shape,
    methods: &[Method],
    timing: Timing,
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<Row>, String>
where
    Dim<D>: SimDim<D>,
{
    let Timing {
        min_samples,
        budget,
        warmup,
        order,
    } = timing;
    let mut reference: Option<(Method, Vec<(u32, u32)>)> = None;
    let mut timed = Vec::new();
    let mut rows = Vec::new();
    let row = |m: Method, samples: Vec<Duration>, pairs: Option<usize>| {
        Row::of(m.name(), m.multi_threaded(), D, n, samples, pairs)
    };
    for &m in methods.iter().filter(|m| m.runs_at(n)) {
        progress(m.name());
        let motion = motion::<D>(shape, n);
        let mut query = m.build::<D>();
        let got = canonical(query.pairs(motion.first(), motion.r));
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
        let mut t = Timed {
            method: m,
            query,
            motion,
        };
        match order {
            Order::InTurn => {
                for _ in 0..warmup {
                    t.sample();
                }
                let samples = time_calls(|| t.sample(), min_samples, budget);
                rows.push(row(m, samples, reference.as_ref().map(|(_, p)| p.len())));
            }
            Order::Interleaved => timed.push(t),
        }
    }
    if !timed.is_empty() {
        progress("all methods, interleaved");
        let times = interleaved(
            &mut timed,
            Timed::sample,
            warmup,
            min_samples,
            budget,
            None,
            |_| true,
        );
        let pairs = reference.as_ref().map(|(_, p)| p.len());
        rows = timed
            .into_iter()
            .zip(times)
            .map(|(t, samples)| row(t.method, samples, pairs))
            .collect();
    }
    Ok(rows)
}

/// The most calls a method (or step workload) is timed.
const MAX_SAMPLES: usize = 1000;

/// The median and the mean of `samples`, and how many.
fn summary(mut samples: Vec<Duration>) -> (Duration, Duration, usize) {
    let mean = samples.iter().sum::<Duration>() / samples.len() as u32;
    samples.sort_unstable();
    (samples[samples.len() / 2], mean, samples.len())
}

/// Calls `sample` (which times one call) at least `min_samples` times and while `budget`
/// lasts (at most [`MAX_SAMPLES`]): the times.
fn time_calls(
    mut sample: impl FnMut() -> Duration,
    min_samples: usize,
    budget: Duration,
) -> Vec<Duration> {
    let start = Instant::now();
    let mut samples = Vec::new();
    while samples.len() < min_samples || (start.elapsed() < budget && samples.len() < MAX_SAMPLES) {
        samples.push(sample());
    }
    samples
}

/// Times `items` round-robin (the first of a round moving on by one each round): `warmup`
/// rounds of one untimed call each, then rounds while `budget` per item lasts (at least
/// `min_samples` of them, and until every item has [`MAX_SAMPLES`] times). Each item's times,
/// in order.
///
/// Without `turn`, a round is one timed call of each. With it, an item's turn is one untimed
/// call, which brings its data back into the caches the others' turns took, then timed calls
/// until their times add up to `turn` (or [`MAX_SAMPLES`] calls): what a run of one swarm
/// sees, where one call at a time would time every call cold (at 10⁴ robots, 1.7× slower).
///
/// Then each item for which `finished` is false is called (timed) until it is.
fn interleaved<T>(
    items: &mut [T],
    mut sample: impl FnMut(&mut T) -> Duration,
    warmup: usize,
    min_samples: usize,
    budget: Duration,
    turn: Option<Duration>,
    finished: impl Fn(&T) -> bool,
) -> Vec<Vec<Duration>> {
    let k = items.len();
    let mut times = vec![Vec::new(); k];
    let mut round_robin = |round: usize, mut times: Option<&mut [Vec<Duration>]>| {
        for i in 0..k {
            let j = (round + i) % k;
            let item = &mut items[j];
            match (turn, times.as_deref_mut()) {
                (Some(turn), Some(times)) => {
                    sample(item);
                    let (mut spent, mut calls) = (Duration::ZERO, 0);
                    while spent < turn && calls < MAX_SAMPLES {
                        let d = sample(item);
                        (spent, calls) = (spent + d, calls + 1);
                        times[j].push(d);
                    }
                }
                // One call: a timed round without turns, or a warm-up round.
                (_, times) => {
                    let d = sample(item);
                    if let Some(times) = times {
                        times[j].push(d);
                    }
                }
            }
        }
    };
    for round in 0..warmup {
        round_robin(round, None);
    }
    let start = Instant::now();
    let total = budget * k as u32;
    let mut round = 0;
    let more = |times: &[Vec<Duration>]| times.iter().any(|t| t.len() < MAX_SAMPLES);
    while round < min_samples || (start.elapsed() < total && more(&times)) {
        round_robin(round, Some(&mut times));
        round += 1;
    }
    for (item, times) in items.iter_mut().zip(&mut times) {
        while !finished(item) {
            times.push(sample(item));
        }
    }
    times
}

/// An item's turn in [`steps`]' interleaved rounds: long enough that the untimed call that
/// starts it is a small share of the time, short enough that every workload gets several turns
/// within a slow minute of the machine.
const STEP_TURN: Duration = Duration::from_millis(100);

/// The rows of [`steps`], and what `rapier-step`'s own steps spent when it was timed.
#[derive(Clone, Debug, PartialEq)]
pub struct StepTable {
    /// One row per workload asked for, in that order (`rapier-step` added before
    /// `rapier-physics` when only the latter was asked for).
    pub rows: Vec<Row>,
    /// Every step of the `rapier-step` workload, whole and rapier's part.
    pub share: Option<Share>,
    /// What the steps of `rapier-crowd-step` met, when it was timed.
    pub crowd: Option<Crowd>,
}

/// Times each workload of `kinds` for `n` robots in `D` dimensions, after one untimed call of
/// each (and `timing.warmup` more), in turn or interleaved; each workload's timing ends with
/// a window of steps ([`Workload::window_done`]), so all of them cover whole windows but the
/// first calls. `rapier-physics` is not a workload of its own here: it is rapier's part of
/// `rapier-step`'s steps (every one of them, timed inside the backend), so the two come from
/// the same steps.
pub fn steps<const D: usize>(
    n: usize,
    rapier_threads: u32,
    kinds: &[StepKind],
    timing: Timing,
    progress: &mut dyn FnMut(&str),
) -> StepTable
where
    Dim<D>: SimDim<D>,
{
    let mut asked: Vec<StepKind> = Vec::new();
    for &k in kinds {
        if k == StepKind::RapierPhysics && !kinds.contains(&StepKind::Rapier) {
            asked.push(StepKind::Rapier);
        }
        asked.push(k);
    }
    let timed: Vec<StepKind> = asked
        .iter()
        .copied()
        .filter(|&k| k != StepKind::RapierPhysics)
        .collect();
    let (times, share, crowd) = time_steps::<D>(n, rapier_threads, &timed, timing, progress);
    let row = |k: StepKind, samples: Vec<Duration>| Row::of(k.name(), false, D, n, samples, None);
    let mut times: Vec<Option<Vec<Duration>>> = times.into_iter().map(Some).collect();
    let rows = asked
        .iter()
        .map(|&k| match k {
            StepKind::RapierPhysics => {
                let share = share.as_ref().expect("rapier-step was timed");
                row(k, share.physics.clone())
            }
            _ => {
                let at = timed.iter().position(|&t| t == k).expect("timed");
                row(k, times[at].take().expect("one row per workload"))
            }
        })
        .collect();
    StepTable { rows, share, crowd }
}

/// The samples of each of `kinds`, `rapier-step`'s [`Share`] and `rapier-crowd-step`'s
/// [`Crowd`] when they are among them.
fn time_steps<const D: usize>(
    n: usize,
    rapier_threads: u32,
    kinds: &[StepKind],
    timing: Timing,
    progress: &mut dyn FnMut(&str),
) -> (Vec<Vec<Duration>>, Option<Share>, Option<Crowd>)
where
    Dim<D>: SimDim<D>,
{
    let share_of =
        |k: StepKind, w: &Workload<D>| (k == StepKind::Rapier).then(|| w.share().clone());
    let crowd_of =
        |k: StepKind, w: &Workload<D>| (k == StepKind::RapierCrowd).then(|| w.crowd().clone());
    let mut set_up = |k: StepKind| {
        progress(k.name());
        let mut w = Workload::<D>::with_rapier_threads(k, n, rapier_threads);
        w.sample(); // warm-up
        w
    };
    match timing.order {
        Order::InTurn => {
            let (mut share, mut crowd) = (None, None);
            let times = kinds
                .iter()
                .map(|&k| {
                    let mut w = set_up(k);
                    for _ in 0..timing.warmup {
                        w.sample();
                    }
                    let mut times = time_calls(|| w.sample(), timing.min_samples, timing.budget);
                    while !w.window_done() {
                        times.push(w.sample());
                    }
                    share = share.take().or_else(|| share_of(k, &w));
                    crowd = crowd.take().or_else(|| crowd_of(k, &w));
                    times
                })
                .collect();
            (times, share, crowd)
        }
        Order::Interleaved => {
            let mut all: Vec<_> = kinds.iter().map(|&k| set_up(k)).collect();
            progress("all workloads, interleaved");
            let times = interleaved(
                &mut all,
                Workload::sample,
                timing.warmup,
                timing.min_samples,
                timing.budget,
                Some(STEP_TURN),
                Workload::window_done,
            );
            let share = kinds.iter().zip(&all).find_map(|(&k, w)| share_of(k, w));
            let crowd = kinds.iter().zip(&all).find_map(|(&k, w)| crowd_of(k, w));
            (times, share, crowd)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interleaved_methods_are_timed_in_whole_rounds_and_agree() {
        let methods = [Method::Auto, Method::Grid, Method::BruteForce];
        let budget = Duration::from_millis(30);
        for order in [Order::InTurn, Order::Interleaved] {
            let timing = Timing {
                min_samples: 5,
                budget,
                warmup: 3,
                order,
            };
            let rows = neighbors::<2>(400, Shape::Clumped, &methods, timing, &mut |_| {})
                .expect("every method finds the brute force's pairs");
            let names: Vec<_> = rows.iter().map(|r| r.name.as_str()).collect();
            assert_eq!(names, ["auto", "grid", "brute-force"], "{order:?}");
            assert!(rows.iter().all(|r| r.samples >= 5), "{order:?}: {rows:?}");
            assert!(rows
                .iter()
                .all(|r| r.pairs == rows[0].pairs && r.pairs > Some(0)));
            if order == Order::Interleaved {
                // One query of each method a round: as many of each.
                assert!(
                    rows.iter().all(|r| r.samples == rows[0].samples),
                    "{rows:?}"
                );
            }
        }
    }

    #[test]
    fn interleaved_step_workloads_are_timed_in_warm_turns() {
        let kinds = [
            StepKind::Ideal,
            StepKind::Rapier,
            StepKind::RapierPhysics,
            StepKind::RapierBare,
        ];
        for order in [Order::InTurn, Order::Interleaved] {
            let timing = Timing {
                min_samples: 4,
                budget: Duration::from_millis(20),
                warmup: 2,
                order,
            };
            let mut told = Vec::new();
            let table = steps::<2>(300, 1, &kinds, timing, &mut |m| told.push(m.to_string()));
            let rows = &table.rows;
            let names: Vec<_> = rows.iter().map(|r| r.name.as_str()).collect();
            assert_eq!(
                names,
                [
                    "ideal-step",
                    "rapier-step",
                    "rapier-physics",
                    "rapier-bare-step"
                ]
            );
            // rapier-physics is rapier's part of rapier-step's own steps, every one of them.
            let share = table.share.as_ref().expect("rapier-step was timed");
            assert_eq!(share.physics.len() as u64, share.steps);
            assert_eq!(rows[2].samples as u64, share.steps);
            assert!(share.steps as usize > rows[1].samples, "{share:?}");
            let physics: Duration = share.physics.iter().sum();
            assert!(
                physics > Duration::ZERO && physics < share.total,
                "{share:?}"
            );
            assert!(share.ours_over_rapier() > 0.0);
            // The stage clock ran in the same steps: every one counted, rapier's part the
            // same as the share's, every stage within the step's whole time, and the split's
            // two parts adding up to the share.
            let st = &share.stages;
            assert_eq!(st.steps, share.steps, "{st:?}");
            assert_eq!(st.physics, physics, "{st:?}");
            assert!(st.total() <= share.total, "{st:?} {share:?}");
            assert!(
                st.loops() > Duration::ZERO && st.backend > Duration::ZERO,
                "{st:?}"
            );
            let (loops, rest) = share.split();
            assert!(loops > 0.0 && rest > 0.0, "{loops} {rest}");
            assert!((loops + rest - share.ours_over_rapier()).abs() < 1e-12);
            assert!(rows.iter().all(|r| r.samples >= 4), "{order:?}: {rows:?}");
            assert!(rows.iter().all(|r| r.mean > Duration::ZERO), "{rows:?}");
            if order == Order::InTurn {
                // Whole windows: the untimed calls (1 + 2) and the timed ones end one.
                for (r, k) in rows.iter().zip(kinds) {
                    if k != StepKind::RapierPhysics {
                        let window = k.window() as usize;
                        assert_eq!((r.samples + 3) % window, 0, "{rows:?}");
                    }
                }
            } else {
                assert_eq!(
                    told.last().map(String::as_str),
                    Some("all workloads, interleaved")
                );
            }
        }
    }

    /// Turns: one untimed call, then timed calls until their times reach the turn; without a
    /// turn, one timed call of each a round; then calls until each item is `finished`. Fake
    /// calls of 10 and 40 ms (no clock involved but the budget's, which 0 ends at
    /// `min_samples` rounds), each counting its calls.
    #[test]
    fn a_turn_starts_untimed_and_lasts_its_time() {
        let ms = Duration::from_millis;
        let fake = |item: &mut (Duration, usize)| {
            item.1 += 1;
            item.0
        };
        let mut items = [(ms(10), 0), (ms(40), 0)];
        let times = interleaved(&mut items, fake, 1, 3, ms(0), Some(ms(50)), |_| true);
        // 1 warm-up call, then 3 rounds: the 10 ms item 1 + 5 calls a turn, the 40 ms 1 + 2.
        assert_eq!(times[0], vec![ms(10); 15]);
        assert_eq!(times[1], vec![ms(40); 6]);
        assert_eq!(items.map(|i| i.1), [1 + 3 * 6, 1 + 3 * 3]);
        let mut items = [(ms(10), 0), (ms(40), 0)];
        let times = interleaved(&mut items, fake, 1, 3, ms(0), None, |_| true);
        assert_eq!(times, [vec![ms(10); 3], vec![ms(40); 3]]);
        assert_eq!(items.map(|i| i.1), [4, 4]);
        // Finished at a multiple of 7 calls: 19 → 21 and 10 → 14, the extra calls timed.
        let mut items = [(ms(10), 0), (ms(40), 0)];
        let whole = |item: &(Duration, usize)| item.1 % 7 == 0;
        let times = interleaved(&mut items, fake, 1, 3, ms(0), Some(ms(50)), whole);
        assert_eq!(items.map(|i| i.1), [21, 14]);
        assert_eq!((times[0].len(), times[1].len()), (17, 10));
    }
}
