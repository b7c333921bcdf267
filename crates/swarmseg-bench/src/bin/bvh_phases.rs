//! Where the time of swarmseg's BVH query goes: tree update (refit), traversal, exact test.
//!
//! `cargo run --release -p swarmseg-bench --bin bvh_phases -- N DIM`
use std::time::{Duration, Instant};
use swarmseg_bench::{cloud, moved};
use swarmseg_geometry::{BvhMode, NeighborSearch, SearchMethod};

fn run<const D: usize>(n: usize)
where
    swarmseg_core::Dim<D>: swarmseg_geometry::Space<D>,
{
    let c = cloud::<D>(n, 1);
    let next = moved(&c.points, 0.01, 2);
    let mut s = NeighborSearch::<D>::new(SearchMethod::Bvh(BvhMode::Refit));
    s.pairs_unsorted(&c.points, c.r);
    let (mut update, mut traverse, mut total) = (Vec::new(), Vec::new(), Vec::new());
    let mut counts = (0, 0);
    for k in 0..11 {
        let p = if k % 2 == 0 { &next } else { &c.points };
        let (u, t, cands) = s.profile_phases(p, c.r);
        let start = Instant::now();
        let pairs = s.pairs_unsorted(p, c.r).len();
        total.push(start.elapsed());
        update.push(u);
        traverse.push(t);
        counts = (cands, pairs);
    }
    let median = |v: &mut Vec<Duration>| {
        v.sort();
        v[v.len() / 2]
    };
    println!(
        "{D}D N = {n}: whole query {:?}; tree update {:?}, traversal {:?}, the rest (exact test \
         of {} candidates, {} pairs) ≈ {:?}",
        median(&mut total),
        median(&mut update),
        median(&mut traverse),
        counts.0,
        counts.1,
        median(&mut total).saturating_sub(median(&mut update) + median(&mut traverse))
    );
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n = args.next().map_or(100_000, |s| s.parse().expect("N"));
    match args.next().as_deref() {
        Some("3") => run::<3>(n),
        _ => run::<2>(n),
    }
}
