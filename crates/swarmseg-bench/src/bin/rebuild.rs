//! The neighbour pass of a run three ways, timed at 10⁵ robots (or the first argument) on the
//! uniform and clumped clouds, 2D and 3D, one thread and all: the pass re-testing a kept Verlet
//! list (`keep`), the pass that rebuilds it (`rebuild`: the call after nine untimed ones at
//! positions 0.2 m away, so the skin stays on and this call's list is new) and the pass without
//! a skin (`fresh`). Medians of 15 calls.
//!
//! `cargo run --release -p swarmseg-bench --bin rebuild [N]`

use std::time::Instant;
use swarmseg_bench::workload::{cloud, clumped};
use swarmseg_core::{Dim, Vector};
use swarmseg_geometry::{NeighborSearch, ProximityPass, Radii, SearchMethod};
use swarmseg_sim::SimDim;

const CALLS: usize = 15;

/// The median time of the timed calls of `mode` at `points`, ms.
fn median<const D: usize>(points: &[Vector<D>], mode: &str, threads: bool) -> f64
where
    Dim<D>: SimDim<D>,
{
    let skin = if mode == "fresh" { 0.0 } else { 0.3 };
    let mut search = NeighborSearch::<D>::new(SearchMethod::Grid).skin(skin);
    if threads {
        search = search.parallel_from(0);
    }
    let radii = Radii {
        c: 1.0,
        c_out: 0.5,
        link: 1.0,
    };
    let mut pass = ProximityPass::default();
    let shifted: Vec<Vector<D>> = points.iter().map(|p| p.add_scalar(0.2)).collect();
    let mut times = Vec::with_capacity(CALLS);
    for call in 0..CALLS {
        let (now, before) = match (mode, call % 2) {
            ("keep", _) | (_, 0) => (points, &shifted[..]),
            _ => (&shifted[..], points),
        };
        if mode == "rebuild" {
            for _ in 0..9 {
                search.pass_into(before, radii, &mut pass);
            }
        }
        let start = Instant::now();
        search.pass_into(now, radii, &mut pass);
        times.push(start.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    times[CALLS / 2]
}

fn row<const D: usize>(name: &str, points: &[Vector<D>])
where
    Dim<D>: SimDim<D>,
{
    for threads in [false, true] {
        let [keep, rebuild, fresh] =
            ["keep", "rebuild", "fresh"].map(|m| median(points, m, threads));
        let t = if threads { "all" } else { "1" };
        println!("{name:<12} {t:>7} {keep:>9.2} {rebuild:>9.2} {fresh:>9.2}");
    }
}

fn main() {
    let n: usize = match std::env::args().nth(1).map(|a| a.parse()) {
        None => 100_000,
        Some(Ok(n)) if n >= 2 => n,
        Some(_) => {
            eprintln!("error: the argument is the number of robots (at least 2)");
            std::process::exit(2);
        }
    };
    println!("{n} robots; the pass's median, ms");
    println!(
        "{:<12} {:>7} {:>9} {:>9} {:>9}",
        "workload", "threads", "keep", "rebuild", "fresh"
    );
    row::<2>("2D uniform", &cloud::<2>(n, 1).points);
    row::<2>("2D clumped", &clumped::<2>(n, 1));
    row::<3>("3D uniform", &cloud::<3>(n, 1).points);
    row::<3>("3D clumped", &clumped::<3>(n, 1));
}
