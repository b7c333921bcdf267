//! The whole-step workloads: one control step of a swarm of N robots on each backend, the bare
//! rapier step of the same bodies, and the neighbour pass alone, so the controller's share of
//! the cost is visible.

use crate::workload::{step_scene, Robots};
use std::time::{Duration, Instant};
use swarmseg_core::{Dim, Vector};
use swarmseg_geometry::{BvhMode, NeighborSearch, ProximityPass, Radii, SearchMethod};
use swarmseg_sim::backend::rapier::RapierBackend;
use swarmseg_sim::backend::{Actuator, Backend};
use swarmseg_sim::{BackendKind, SimDim, Simulation};

/// What one timed call does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StepKind {
    /// The neighbour pass alone (`C_i`, `K_i`, the cohesion links), with the run loop's search
    /// (its method, skin and threads), at the positions of the ideal step's run.
    Query,
    /// The all-pairs query within `c` by parry's BVH built from scratch, one thread, at the
    /// same positions: the yardstick of docs/benchmarks.md's targets.
    BvhRebuildQuery,
    /// One control step on the ideal backend: estimates, desired points, eq. 11, integration,
    /// the neighbour pass and the measures (mixed pairs, cohesion, overlaps; the hulls when the
    /// verdict needs them), on all threads as a run does.
    Ideal,
    /// [`StepKind::Ideal`] on one thread.
    IdealOneThread,
    /// The same control step on the rapier backend.
    Rapier,
    /// The part of [`StepKind::Rapier`] spent inside rapier's own step: the physics along
    /// the controlled trajectory itself (the rest of the step is ours).
    RapierPhysics,
    /// One rapier step of the same bodies with zero control, put each step where the controlled
    /// rapier run's bodies are: the physics alone, along the same trajectory.
    RapierBare,
    /// [`StepKind::Ideal`] with differential-drive robots (GRITSbot wheels; 2D only).
    IdealUnicycle,
    /// [`StepKind::Rapier`] with differential-drive robots (2D only).
    RapierUnicycle,
    /// [`StepKind::Ideal`] behind the barrier-certificate safety layer.
    IdealBarrier,
    /// [`StepKind::Rapier`] behind the barrier-certificate safety layer.
    RapierBarrier,
}

impl StepKind {
    /// Every workload.
    pub const ALL: [StepKind; 11] = [
        StepKind::Query,
        StepKind::BvhRebuildQuery,
        StepKind::Ideal,
        StepKind::IdealOneThread,
        StepKind::Rapier,
        StepKind::RapierPhysics,
        StepKind::RapierBare,
        StepKind::IdealUnicycle,
        StepKind::RapierUnicycle,
        StepKind::IdealBarrier,
        StepKind::RapierBarrier,
    ];

    /// Whether the workload exists in `dim` dimensions (unicycles are planar).
    pub fn runs_in(self, dim: usize) -> bool {
        dim == 2 || !self.unicycle()
    }

    /// Whether it steps rapier bodies.
    pub fn on_rapier(self) -> bool {
        matches!(
            self,
            StepKind::Rapier
                | StepKind::RapierPhysics
                | StepKind::RapierBare
                | StepKind::RapierUnicycle
                | StepKind::RapierBarrier
        )
    }

    /// Steps of a run timed before it starts over ([`WINDOW`], or [`RAPIER_WINDOW`] for the
    /// rapier workloads).
    pub fn window(self) -> u64 {
        if self.on_rapier() {
            RAPIER_WINDOW
        } else {
            WINDOW
        }
    }

    /// Whether its robots are unicycles.
    pub fn unicycle(self) -> bool {
        matches!(self, StepKind::IdealUnicycle | StepKind::RapierUnicycle)
    }

    /// What its robots are.
    pub fn robots(self) -> Robots {
        match self {
            StepKind::IdealUnicycle | StepKind::RapierUnicycle => Robots::Unicycle,
            StepKind::IdealBarrier | StepKind::RapierBarrier => Robots::Barrier,
            _ => Robots::Plain,
        }
    }

    /// Short name, as used on the command line and in bench ids.
    pub fn name(self) -> &'static str {
        match self {
            StepKind::Query => "neighbour-pass",
            StepKind::BvhRebuildQuery => "bvh-rebuild-query",
            StepKind::Ideal => "ideal-step",
            StepKind::IdealOneThread => "ideal-step-1t",
            StepKind::Rapier => "rapier-step",
            StepKind::RapierPhysics => "rapier-physics",
            StepKind::RapierBare => "rapier-bare-step",
            StepKind::IdealUnicycle => "ideal-unicycle-step",
            StepKind::RapierUnicycle => "rapier-unicycle-step",
            StepKind::IdealBarrier => "ideal-barrier-step",
            StepKind::RapierBarrier => "rapier-barrier-step",
        }
    }
}

/// Steps of a run timed before the simulation starts over from step 0: the steps timed are
/// always the first ones of a run, so two workloads (and two runs of the bench) time the same
/// configurations. Robots converge onto the curve over a run, and the neighbour sets grow
/// with the density, so "a step at step 5000" would be a different workload.
pub const WINDOW: u64 = 50;

/// [`WINDOW`] for the rapier workloads: long enough to hold rapier's broad-phase rebuilds (the
/// backend rebuilds it once the bodies drifted 10 radii on average: in the bench's swarm, two
/// in every window of 300 steps at N = 10³ and at 10⁴, by `swarmseg bench step`'s count),
/// which a window of the first 50 steps never saw.
pub const RAPIER_WINDOW: u64 = 300;

/// What the steps of the `rapier-step` workload spent, all of them (timed or not, windows
/// included): the whole step and the part inside rapier's own `step`, from the same steps.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Share {
    /// Steps taken.
    pub steps: u64,
    /// Their whole time.
    pub total: Duration,
    /// Their time inside rapier's step, one entry a step.
    pub physics: Vec<Duration>,
    /// Broad-phase rebuilds among them.
    pub rebuilds: u64,
}

impl Share {
    /// Our part of a step over rapier's: `(step − physics) / physics`.
    pub fn ours_over_rapier(&self) -> f64 {
        let physics = self.physics.iter().sum::<Duration>().as_secs_f64();
        (self.total.as_secs_f64() - physics) / physics
    }
}

/// A workload of `n` robots in `D` dimensions: each [`Workload::sample`] call does one unit
/// of its [`StepKind`] and returns how long that took (setup and untimed stepping excluded).
pub struct Workload<const D: usize>
where
    Dim<D>: SimDim<D>,
{
    kind: StepKind,
    n: usize,
    sim: Simulation<D>,
    search: NeighborSearch<D>,
    pass: ProximityPass,
    radii: Radii,
    bare: Option<RapierBackend<D>>,
    zeros: Vec<Vector<D>>,
    one_thread: Option<rayon::ThreadPool>,
    /// `rapier-step` only: every step's whole time and rapier's part of it.
    share: Share,
}

impl<const D: usize> Workload<D>
where
    Dim<D>: SimDim<D>,
{
    /// Sets the workload up (placement and topology of `n` robots: not timed).
    pub fn new(kind: StepKind, n: usize) -> Self {
        let backend = match kind {
            StepKind::Rapier
            | StepKind::RapierPhysics
            | StepKind::RapierBare
            | StepKind::RapierUnicycle
            | StepKind::RapierBarrier => BackendKind::Rapier,
            _ => BackendKind::Ideal,
        };
        let scene = step_scene(n, D, backend, kind.robots());
        let sim = Simulation::<D>::new(&scene).expect("the bench scene is valid");
        let bare = (kind == StepKind::RapierBare).then(|| {
            let actuator = Actuator {
                mass: scene.robot().mass,
                max_force: scene.robot().max_force,
                max_speed: scene.robot().max_speed,
            };
            RapierBackend::new(sim.positions(), sim.headings(), &scene, actuator)
        });
        let c = scene.controller();
        // The run loop's pass: C_i and K_i (cohesion's longer links only when asked for).
        let radii = Radii {
            c: c.c,
            c_out: c.c_out,
            link: c.c,
        };
        let search = match kind {
            StepKind::BvhRebuildQuery => NeighborSearch::new(SearchMethod::Bvh(BvhMode::Rebuild)),
            _ => NeighborSearch::new(scene.neighbors().method)
                .skin(scene.neighbors().skin)
                .parallel(true),
        };
        let one_thread = (kind == StepKind::IdealOneThread).then(|| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .expect("a one-thread pool")
        });
        Self {
            kind,
            n,
            sim,
            search,
            pass: ProximityPass::default(),
            radii,
            bare,
            zeros: vec![Vector::<D>::zeros(); n],
            one_thread,
            share: Share::default(),
        }
    }

    /// Whether the last call ended a window of [`WINDOW`] steps (the next starts the run
    /// over). The cost of a step moves along a window (at 10⁵ robots in 2D the bare rapier
    /// step goes from ~70 ms in its first ten steps to ~90 ms in its last ten, the controlled
    /// one less), so two workloads compare alike only over whole windows.
    pub fn window_done(&self) -> bool {
        self.sim.steps_done() >= self.kind.window()
    }

    /// `rapier-step`'s steps so far, every one of them ([`Share`]).
    pub fn share(&self) -> &Share {
        &self.share
    }

    /// One timed unit.
    pub fn sample(&mut self) -> Duration {
        if self.window_done() {
            let share = std::mem::take(&mut self.share);
            *self = Self::new(self.kind, self.n);
            self.share = share;
        }
        match self.kind {
            StepKind::Query => {
                // The swarm moves as in the ideal step; the pass at its positions is timed.
                self.sim.step().expect("a bench step stays finite");
                let start = Instant::now();
                self.search
                    .pass_into(self.sim.positions(), self.radii, &mut self.pass);
                start.elapsed()
            }
            StepKind::BvhRebuildQuery => {
                self.sim.step().expect("a bench step stays finite");
                let start = Instant::now();
                std::hint::black_box(
                    self.search
                        .pairs_unsorted(self.sim.positions(), self.radii.c),
                );
                start.elapsed()
            }
            StepKind::IdealOneThread => {
                let (sim, pool) = (&mut self.sim, self.one_thread.as_ref().expect("a pool"));
                pool.install(|| {
                    let start = Instant::now();
                    sim.step().expect("a bench step stays finite");
                    start.elapsed()
                })
            }
            StepKind::RapierPhysics => {
                let before = self.sim.physics_time();
                self.sim.step().expect("a bench step stays finite");
                self.sim.physics_time() - before
            }
            StepKind::Rapier => {
                // Rapier's part of this very step is read off the backend's clock.
                let (physics, rebuilds) =
                    (self.sim.physics_time(), self.sim.broad_phase_rebuilds());
                let start = Instant::now();
                self.sim.step().expect("a bench step stays finite");
                let took = start.elapsed();
                let share = &mut self.share;
                share.steps += 1;
                share.total += took;
                share.physics.push(self.sim.physics_time() - physics);
                share.rebuilds += self.sim.broad_phase_rebuilds() - rebuilds;
                took
            }
            StepKind::Ideal
            | StepKind::IdealUnicycle
            | StepKind::RapierUnicycle
            | StepKind::IdealBarrier
            | StepKind::RapierBarrier => {
                let start = Instant::now();
                self.sim.step().expect("a bench step stays finite");
                start.elapsed()
            }
            StepKind::RapierBare => {
                // The controlled run moves on (untimed); the bare bodies are put where its
                // bodies are, moving as they move, and stepped with zero force: rapier's own
                // cost (broad phase, contacts, solver) along the same trajectory.
                self.sim.step().expect("a bench step stays finite");
                let body = self.bare.as_mut().expect("bare body");
                body.set_state(self.sim.positions(), self.sim.velocities());
                let start = Instant::now();
                std::hint::black_box(body.step(&self.zeros, &mut |_, _| {}));
                start.elapsed()
            }
        }
    }
}
