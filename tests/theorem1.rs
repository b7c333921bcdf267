//! Theorem 1 on randomized small swarms: several seeds, 1–6 groups of 1–6 robots, 2D and 3D.
//! Every step is checked for the invariants of the proof (`r` never decreases, the lowest group
//! keeps `r = 0`, `W ≤ W_max`, `w ∈ [−W, W]^D`); at the end the swarm is segregated, ranks equal
//! hierarchy positions and `b` agrees across robots.

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::SimDim;

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use swarmseg::swarmseg_sim::observer::{Frame, Observer, ObserverError, Observers};
use swarmseg::swarmseg_sim::{Scene, Simulation};

/// Checks the per-step invariants and remembers the previous ranks.
#[derive(Default)]
struct Invariants {
    previous: Vec<u32>,
    steps_checked: u64,
}

impl<const D: usize> Observer<D> for Invariants {
    fn start(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        self.previous = frame.state.rank.clone();
        assert!(self.previous.iter().all(|&r| r == 0), "ranks start at 0");
        Ok(())
    }

    fn step(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        let s = frame.state;
        let w_max = frame.model.params.w_max();
        for i in 0..s.len() {
            assert!(
                s.rank[i] >= self.previous[i],
                "step {}: r of robot {i} decreased",
                frame.step
            );
            if frame.group[i] == 0 {
                assert_eq!(
                    s.rank[i], 0,
                    "step {}: lowest-group robot {i} left r = 0",
                    frame.step
                );
            }
            assert!(s.half_width[i] <= w_max + 1e-15, "W above W_max");
            assert!(
                s.offset[i].amax() <= s.half_width[i] + 1e-15,
                "w outside [-W, W]"
            );
        }
        self.previous.clone_from(&s.rank);
        self.steps_checked += 1;
        Ok(())
    }
}

fn random_scene(seed: u64, dim: usize) -> Scene {
    let mut rng = SmallRng::seed_from_u64(seed * 31 + dim as u64);
    let groups = rng.random_range(1..=6);
    let sizes: Vec<String> = (0..groups)
        .map(|_| rng.random_range(1..=6usize).to_string())
        .collect();
    let (curve, center, half) = if dim == 2 {
        ("line", "[0.0, 0.0]", "[1.5, 1.5]")
    } else {
        ("line3d", "[0.0, 0.0, 0.0]", "[1.0, 1.0, 1.0]")
    };
    let text = format!(
        "name = \"random-{seed}-{dim}d\"\ndim = {dim}\nseed = {seed}\nsteps = 40000\ndt = 0.01\n\
         [curve]\nkind = \"{curve}\"\n[groups]\nsizes = [{}]\n\
         [init]\nkind = \"uniform\"\ncenter = {center}\nhalf_extent = {half}\n",
        sizes.join(", ")
    );
    Scene::from_toml_str(&text).expect("generated scene is valid")
}

fn check<const D: usize>(seed: u64)
where
    Dim<D>: SimDim<D>,
{
    let scene = random_scene(seed, D);
    let mut invariants = Invariants::default();
    let mut sim = Simulation::<D>::new(&scene).unwrap();
    let s = sim.run(&mut invariants).unwrap();
    assert_eq!(invariants.steps_checked, scene.steps());
    let sizes: Vec<usize> = scene.groups().iter().map(|g| g.size).collect();
    assert!(
        s.segregated,
        "seed {seed} {D}D groups {sizes:?}: not segregated: {s:?}"
    );
    assert_eq!(
        s.ranks_correct,
        Some(true),
        "seed {seed} {D}D groups {sizes:?}: ranks wrong"
    );
    assert_eq!(s.collisions, 0, "seed {seed} {D}D: collisions");
    assert!(
        s.b_spread.unwrap() <= 0.01 * s.b_mean.unwrap().max(1e-12) || scene.groups().len() == 1,
        "b disagrees: {s:?}"
    );
}

#[test]
fn theorem_1_in_2d() {
    for seed in 1..=12 {
        check::<2>(seed);
    }
}

#[test]
fn theorem_1_in_3d() {
    for seed in 1..=12 {
        check::<3>(seed);
    }
}

/// Records, at every frame, whether the one group is a cluster by brute force: every robot
/// reachable from robot 0 through pairs closer than `c` (2D: `ℓ = c`).
#[derive(Default)]
struct OneCluster {
    clustered: Vec<bool>,
}

impl OneCluster {
    fn record(&mut self, f: &Frame<'_, 2>) {
        let (q, c) = (f.positions, f.model.params.c);
        let mut seen = vec![false; q.len()];
        let mut stack = vec![0];
        seen[0] = true;
        while let Some(i) = stack.pop() {
            for j in 0..q.len() {
                if !seen[j] && (q[i] - q[j]).norm() < c {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        self.clustered.push(seen.iter().all(|&s| s));
    }
}

impl Observer<2> for OneCluster {
    fn start(&mut self, f: &Frame<'_, 2>) -> Result<(), ObserverError> {
        self.record(f);
        Ok(())
    }
    fn step(&mut self, f: &Frame<'_, 2>) -> Result<(), ObserverError> {
        self.record(f);
        Ok(())
    }
}

#[test]
fn one_group_never_moves_its_ranks_or_b() {
    let scene = Scene::from_toml_str(
        "dim = 2\nsteps = 500\n[curve]\nkind = \"line\"\n[groups]\nsizes = [5]\n",
    )
    .unwrap();
    let mut sim = Simulation::<2>::new(&scene).unwrap();
    let mut invariants = Invariants::default();
    let mut cluster = OneCluster::default();
    let s = sim
        .run(&mut Observers(vec![&mut invariants, &mut cluster]))
        .unwrap();
    assert!(s.segregated && s.ranks_correct == Some(true) && s.cohesive);
    assert_eq!(
        s.b_mean,
        Some(0.0),
        "no other group is ever seen, so b never increments"
    );
    // One group has no hull intersections and no mixed pairs: it is segregated exactly from
    // the step it gathers into one cluster. Scattered over a 4 m box, it starts apart.
    assert!(!cluster.clustered[0], "the start is scattered");
    let gathered = cluster.clustered.iter().rposition(|&c| !c).unwrap() + 1;
    assert_eq!(s.steps_to_segregation, Some(gathered as u64));
}
