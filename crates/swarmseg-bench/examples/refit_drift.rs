//! The refit policy over a real run: 10,000 robots in 2D dispersing from a crowded start, the
//! neighbour pass of the run loop's search (refit mode) against a tree built from scratch, every
//! 10 steps. Before the rebuild-on-drift rule, the refitted tree's pass took 48 / 107 / 142 ms
//! at steps 20 / 30 / 40 against 5–8 ms rebuilt; with it the two stay level.
//!
//! `cargo run --release -p swarmseg-bench --example refit_drift`
use std::time::Instant;
use swarmseg_bench::step_scene;
use swarmseg_geometry::{BvhMode, NeighborSearch};
use swarmseg_sim::{BackendKind, Simulation};
fn main() {
    let scene = step_scene(10_000, 2, BackendKind::Ideal);
    let mut sim = Simulation::<2>::new(&scene).unwrap();
    let mut refit = NeighborSearch::<2>::new(BvhMode::Refit);
    for k in 0..=60 {
        if k % 10 == 0 {
            let q = sim.positions();
            let t = Instant::now();
            let a = refit.pass(q, 1.0, 0.15);
            let tr = t.elapsed();
            let t = Instant::now();
            let _b = NeighborSearch::<2>::new(BvhMode::Rebuild).pass(q, 1.0, 0.15);
            let tb = t.elapsed();
            println!(
                "step {k}: pairs {} refit {:?} rebuild {:?}",
                a.comm.pair_count(),
                tr,
                tb
            );
        } else {
            refit.pass(sim.positions(), 1.0, 0.15);
        }
        sim.step().unwrap();
    }
}
