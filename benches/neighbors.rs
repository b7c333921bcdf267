//! The all-pairs neighbour query ("every pair closer than r") in 2D and 3D, N = 10³ … 10⁶, on
//! every workload of `swarmseg_bench::Shape` (a uniform cloud, a clumped one, three snapshots
//! of a real run), the swarm moving from one query to the next, by every method of
//! `swarmseg_bench::Method`. Before timing a size, every method's pair set is checked equal.
//!
//! `cargo bench -p swarmseg --no-default-features --bench neighbors`; limit the sizes with
//! `SWARMSEG_BENCH_SIZES=1000,10000`, the workloads with `SWARMSEG_BENCH_SHAPES=uniform`, the
//! methods with `SWARMSEG_BENCH_METHODS=auto,grid` (or criterion's filter, e.g. `-- grid`).
//! `swarmseg bench report` turns the results into docs/benchmarks.md's table and plot.

mod common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use swarmseg::swarmseg_bench::{canonical, motion, Method};

fn neighbors<const D: usize>(c: &mut Criterion)
where
    Dim<D>: SimDim<D>,
{
    for shape in common::shapes() {
        for n in common::sizes(&[1_000, 10_000, 100_000, 1_000_000]) {
            let reference = motion::<D>(shape, n);
            let r = reference.r;
            let want = canonical(Method::Grid.build::<D>().pairs(reference.first(), r));
            let mut group = c.benchmark_group(format!("neighbors-{D}d-{}", shape.name()));
            common::configure(&mut group, n);
            group.throughput(Throughput::Elements(n as u64));
            for m in common::methods().into_iter().filter(|m| m.runs_at(n)) {
                let mut q = m.build::<D>();
                let mut moving = motion::<D>(shape, n);
                assert_eq!(
                    canonical(q.pairs(moving.first(), r)),
                    want,
                    "{} returned a different pair set at N = {n} ({D}D, {})",
                    m.name(),
                    shape.name()
                );
                group.bench_function(BenchmarkId::new(m.name(), n), |b| {
                    b.iter(|| black_box(q.pairs(moving.next_positions(), r)))
                });
            }
            group.finish();
        }
    }
}

criterion_group!(benches, neighbors::<2>, neighbors::<3>);
criterion_main!(benches);
