//! One full control step (neighbours + controller + integration + measures) against N on the
//! ideal and rapier backends, the bare rapier step of the same bodies (zero control), and the
//! neighbour pass alone, in 2D and 3D: the controller's share of a step is the difference.
//! Every sample is one of the first `swarmseg_bench::steps::WINDOW` steps of a run from the
//! same start (the simulation starts over, untimed, after that), so all the workloads time
//! the same configurations, though criterion picks how many calls of each, and so which parts
//! of the window: a step's cost moves along it (docs/benchmarks.md). `swarmseg bench step`
//! times whole windows, and `--interleave` side by side.
//!
//! `cargo bench -p swarmseg --no-default-features --bench step`; sizes from
//! `SWARMSEG_BENCH_SIZES` (default 10³, 10⁴, 10⁵).

mod common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::time::Duration;
use swarmseg::swarmseg_bench::{StepKind, Workload};

fn steps<const D: usize>(c: &mut Criterion)
where
    Dim<D>: SimDim<D>,
{
    for n in common::sizes(&[1_000, 10_000, 100_000]) {
        let mut group = c.benchmark_group(format!("step-{D}d"));
        common::configure(&mut group, n);
        group.throughput(Throughput::Elements(n as u64));
        for kind in StepKind::ALL.into_iter().filter(|k| k.runs_in(D)) {
            let mut w = Workload::<D>::new(kind, n);
            group.bench_function(BenchmarkId::new(kind.name(), n), |b| {
                b.iter_custom(|iters| (0..iters).map(|_| w.sample()).sum::<Duration>())
            });
        }
        group.finish();
    }
}

criterion_group!(benches, steps::<2>, steps::<3>);
criterion_main!(benches);
