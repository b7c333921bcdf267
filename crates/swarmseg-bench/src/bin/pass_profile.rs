//! Where the time of the run loop's neighbour pass goes along the first steps of the step
//! bench's run: rebuilds of the Verlet list against re-tests, per step.
//!
//! `cargo run --release -p swarmseg-bench --bin pass_profile -- N DIM SKIN`
use std::time::Instant;
use swarmseg_bench::step_scene;
use swarmseg_core::Dim;
use swarmseg_geometry::{NeighborSearch, ProximityPass, Radii};
use swarmseg_sim::{BackendKind, SimDim, Simulation};

fn run<const D: usize>(n: usize, skin: f64)
where
    Dim<D>: SimDim<D>,
{
    let scene = step_scene(
        n,
        D,
        BackendKind::Ideal,
        swarmseg_bench::workload::Robots::Plain,
    )
    .edit(|r| r.neighbors.skin = Some(skin))
    .unwrap();
    let mut sim = Simulation::<D>::new(&scene).unwrap();
    let c = scene.controller();
    let radii = Radii {
        c: c.c,
        c_out: c.c_out,
        link: c.c,
    };
    let mut search = NeighborSearch::<D>::new(scene.neighbors().method).skin(skin);
    let mut pass = ProximityPass::default();
    let mut last = sim.positions().to_vec();
    let (mut steps, mut passes) = (Vec::new(), Vec::new());
    for step in 1..=50 {
        let t = Instant::now();
        sim.step().unwrap();
        let step_time = t.elapsed();
        let moved = sim
            .positions()
            .iter()
            .zip(&last)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        last = sim.positions().to_vec();
        let before = search.rebuilds();
        let t = Instant::now();
        search.pass_into(sim.positions(), radii, &mut pass);
        let pass_time = t.elapsed();
        steps.push(step_time);
        passes.push(pass_time);
        println!(
            "step {step:3}: step {step_time:>10.3?}  pass {pass_time:>10.3?}  rebuilt {} (skin {:.2})  max move {moved:.4} m  comm {}",
            search.rebuilds() > before,
            search.active_skin(),
            pass.comm.pair_count()
        );
    }
    let mean = |v: &[std::time::Duration]| v.iter().sum::<std::time::Duration>() / v.len() as u32;
    println!(
        "{D}D N = {n}, skin {skin}: mean step {:?}, mean pass {:?}, {} rebuilds in 50 steps",
        mean(&steps),
        mean(&passes),
        search.rebuilds()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let dim: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(2);
    let skin: f64 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(0.3);
    if dim == 3 {
        run::<3>(n, skin)
    } else {
        run::<2>(n, skin)
    }
}
