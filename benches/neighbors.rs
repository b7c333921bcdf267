//! The all-pairs neighbour query ("every pair closer than r") in 2D and 3D, N = 10³ … 10⁶ at
//! about 10 neighbours per robot, by every method of `swarmseg_bench::Method`. Before timing a
//! size, every method's pair set is checked equal to the first's.
//!
//! `cargo bench -p swarmseg --no-default-features --bench neighbors`; limit the sizes with
//! `SWARMSEG_BENCH_SIZES=1000,10000`, the methods with criterion's filter (e.g. `-- grid`).
//! `swarmseg bench report` turns the results into docs/benchmarks.md's table and plot.

mod common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use swarmseg::swarmseg_bench::{canonical, cloud, moved, Method};

fn neighbors<const D: usize>(c: &mut Criterion)
where
    Dim<D>: SimDim<D>,
{
    for n in common::sizes(&[1_000, 10_000, 100_000, 1_000_000]) {
        let cl = cloud::<D>(n, 1);
        let next = moved(&cl.points, 0.01, 2);
        let r = cl.r;
        let want = canonical(Method::BvhRebuild.build::<D>().pairs(&cl.points, r));
        let mut group = c.benchmark_group(format!("neighbors-{D}d"));
        common::configure(&mut group, n);
        group.throughput(Throughput::Elements(n as u64));
        for m in Method::ALL.into_iter().filter(|m| m.runs_at(n)) {
            let mut q = m.build::<D>();
            assert_eq!(
                canonical(q.pairs(&cl.points, r)),
                want,
                "{} returned a different pair set at N = {n} ({D}D)",
                m.name()
            );
            let mut flip = false;
            group.bench_function(BenchmarkId::new(m.name(), n), |b| {
                b.iter(|| {
                    flip = !flip;
                    let p = if flip && m.incremental() {
                        &next
                    } else {
                        &cl.points
                    };
                    black_box(q.pairs(p, r))
                })
            });
        }
        group.finish();
    }
}

criterion_group!(benches, neighbors::<2>, neighbors::<3>);
criterion_main!(benches);
