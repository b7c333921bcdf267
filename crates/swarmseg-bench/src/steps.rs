//! The whole-step workloads: one control step of a swarm of N robots on each backend, the bare
//! rapier step of the same bodies, and the neighbour pass alone, so the controller's share of
//! the cost is visible.

use crate::workload::{step_scene, ten_groups, Robots};
use std::time::{Duration, Instant};
use swarmseg_core::{Dim, Vector};
use swarmseg_geometry::{BvhMode, NeighborSearch, ProximityPass, Radii, SearchMethod};
use swarmseg_sim::backend::rapier::RapierBackend;
use swarmseg_sim::backend::{Actuator, Backend, Commands};
use swarmseg_sim::models::holonomic::Holonomic;
use swarmseg_sim::run::StageTimes;
use swarmseg_sim::{BackendKind, Scene, SimDim, Simulation};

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
    /// A jammed crowd on rapier with a user's own controller: discs of 5 cm and 1 kg, from a
    /// dense start (40% of the plane covered, 30% of space), each pushed toward the origin at
    /// the force limit, 1 N ([`crowd_scene`]). The backend's step alone is timed (the push is computed
    /// outside it): rapier and our bookkeeping around it, the number to set beside another
    /// engine's. Its [`Crowd`] says how jammed the steps were.
    RapierCrowd,
}

impl StepKind {
    /// Every workload.
    pub const ALL: [StepKind; 12] = [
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
        StepKind::RapierCrowd,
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
                | StepKind::RapierCrowd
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
            StepKind::RapierCrowd => "rapier-crowd-step",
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
    /// Their time by stage, read off the run loop's clock inside the same steps.
    pub stages: StageTimes,
}

impl Share {
    /// Our part of a step over rapier's: `(step − physics) / physics`.
    pub fn ours_over_rapier(&self) -> f64 {
        let physics = self.physics_s();
        (self.total.as_secs_f64() - physics) / physics
    }

    /// The share's two parts, each over rapier's own step: the step's own loops (estimates,
    /// law, filters, the neighbour pass and the measures) and the rest (the backend's
    /// bookkeeping around rapier's step, and what lies between the stages).
    pub fn split(&self) -> (f64, f64) {
        let loops = self.stages.loops().as_secs_f64() / self.physics_s();
        (loops, self.ours_over_rapier() - loops)
    }

    /// The steps' time inside rapier's step, s.
    fn physics_s(&self) -> f64 {
        self.physics.iter().sum::<Duration>().as_secs_f64()
    }
}

/// What the steps of the `rapier-crowd-step` workload met, all of them (windows included).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Crowd {
    /// Steps taken.
    pub steps: u64,
    /// Robots in the crowd.
    pub robots: usize,
    /// Contact pairs touching at the ends of those steps, summed.
    pub contacts: u64,
    /// The deepest overlap of two discs seen at a step's end, as a fraction of their radius.
    pub deepest: f64,
}

impl Crowd {
    /// Contacts a robot, on average over the steps (each pair counts for both its robots).
    pub fn contacts_per_robot(&self) -> f64 {
        2.0 * self.contacts as f64 / (self.steps as f64 * self.robots as f64)
    }

    /// Robot-steps a second at a mean step of `mean_s` seconds.
    pub fn robot_steps_per_s(&self, mean_s: f64) -> f64 {
        self.robots as f64 / mean_s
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
    rapier_threads: u32,
    sim: Simulation<D>,
    search: NeighborSearch<D>,
    pass: ProximityPass,
    radii: Radii,
    bare: Option<RapierBackend<D, Holonomic>>,
    zeros: Commands<D>,
    one_thread: Option<rayon::ThreadPool>,
    /// `rapier-step` only: every step's whole time and rapier's part of it.
    share: Share,
    /// `rapier-crowd-step` only: the crowd's backend, its pushes, and what its steps met.
    crowd: Option<(Box<dyn Backend<D>>, Commands<D>, u64)>,
    met: Crowd,
}

impl<const D: usize> Workload<D>
where
    Dim<D>: SimDim<D>,
{
    /// Sets the workload up (placement and topology of `n` robots: not timed).
    pub fn new(kind: StepKind, n: usize) -> Self {
        Self::with_rapier_threads(kind, n, 1)
    }

    /// [`Workload::new`] with rapier's own step on `threads` threads (`[physics] threads`;
    /// above 1 only where [`RAPIER_THREADS`]).
    pub fn with_rapier_threads(kind: StepKind, n: usize, threads: u32) -> Self {
        let backend = match kind {
            StepKind::Rapier
            | StepKind::RapierPhysics
            | StepKind::RapierBare
            | StepKind::RapierUnicycle
            | StepKind::RapierBarrier => BackendKind::Rapier,
            _ => BackendKind::Ideal,
        };
        let scene = match kind {
            StepKind::RapierCrowd => crowd_scene(n, D),
            _ => step_scene(n, D, backend, kind.robots()),
        };
        let scene = scene
            .with_values(&[(
                "physics.threads".into(),
                toml::Value::Integer(threads.into()),
            )])
            .expect("a thread count this build takes");
        let mut sim = Simulation::<D>::new(&scene).expect("the bench scene is valid");
        // `rapier-step` splits its share by stage, from the run loop's own clock.
        sim.time_stages(kind == StepKind::Rapier);
        let bare = (kind == StepKind::RapierBare).then(|| {
            let model = Holonomic {
                actuator: Actuator::of(scene.robot()),
            };
            let plant = swarmseg_sim::run::plant(&scene, sim.positions(), sim.headings());
            RapierBackend::new(model, &plant)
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
        let crowd = (kind == StepKind::RapierCrowd).then(|| {
            let backend = swarmseg_sim::run::backend(&scene, sim.positions(), None);
            (backend, Commands::zeros(n), 0)
        });
        Self {
            kind,
            n,
            rapier_threads: threads,
            sim,
            search,
            pass: ProximityPass::default(),
            radii,
            bare,
            zeros: Commands::zeros(n),
            one_thread,
            share: Share::default(),
            crowd,
            met: Crowd {
                robots: n,
                ..Crowd::default()
            },
        }
    }

    /// Whether the last call ended a window of [`WINDOW`] steps (the next starts the run
    /// over). The cost of a step moves along a window (at 10⁵ robots in 2D the bare rapier
    /// step goes from ~70 ms in its first ten steps to ~90 ms in its last ten, the controlled
    /// one less), so two workloads compare alike only over whole windows.
    pub fn window_done(&self) -> bool {
        self.steps_done() >= self.kind.window()
    }

    /// `rapier-step`'s steps so far, every one of them ([`Share`]).
    pub fn share(&self) -> &Share {
        &self.share
    }

    /// `rapier-crowd-step`'s steps so far, every one of them ([`Crowd`]).
    pub fn crowd(&self) -> &Crowd {
        &self.met
    }

    /// Steps taken in the current window.
    fn steps_done(&self) -> u64 {
        match &self.crowd {
            Some((_, _, steps)) => *steps,
            None => self.sim.steps_done(),
        }
    }

    /// One timed unit.
    pub fn sample(&mut self) -> Duration {
        if self.window_done() {
            let (share, met) = (
                std::mem::take(&mut self.share),
                std::mem::take(&mut self.met),
            );
            *self = Self::with_rapier_threads(self.kind, self.n, self.rapier_threads);
            (self.share, self.met) = (share, met);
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
                share.stages.add(&self.sim.take_stage_times());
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
            StepKind::RapierCrowd => self.crowd_step(),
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

    /// One step of the crowd: the pushes toward the origin (untimed), the backend's step
    /// (timed), then what the step ended with (untimed).
    fn crowd_step(&mut self) -> Duration {
        let (backend, push, steps) = self.crowd.as_mut().expect("the crowd's backend");
        *steps += 1;
        for (u, q) in push.u.iter_mut().zip(backend.positions()) {
            // Twice what the limit lets through: every robot pushes at 1 N.
            *u = -2.0 * q.try_normalize(1e-12).unwrap_or_else(Vector::<D>::zeros);
        }
        let start = Instant::now();
        let report = backend.step(push, &mut |_, _| {});
        let took = start.elapsed();
        let r = CROWD_RADIUS;
        let q = backend.positions();
        let closest = self
            .search
            .pairs_unsorted(q, 2.0 * r)
            .into_iter()
            .map(|(i, j)| (q[i as usize] - q[j as usize]).norm())
            .fold(f64::INFINITY, f64::min);
        let met = &mut self.met;
        met.steps += 1;
        met.contacts += report.contacts_active as u64;
        met.deepest = met.deepest.max((2.0 * r - closest) / r);
        took
    }
}

/// Whether this build runs rapier's step on threads of its own (swarmseg-sim's `parallel`
/// feature, through this crate's): `[physics] threads` above 1 is refused otherwise.
pub const RAPIER_THREADS: bool = cfg!(feature = "parallel");

/// The crowd's discs' radius, m.
pub const CROWD_RADIUS: f64 = 0.05;

/// The share of the crowd's box its robots cover at the start: 40% of the plane, 30% of space.
/// Placing balls one at a time at random, no two overlapping, fills at most about 55% of a
/// plane and 38% of space (random sequential adsorption's jamming limits), so 40% in space
/// cannot be placed at 10⁴ robots.
pub fn crowd_fill(dim: usize) -> f64 {
    if dim == 2 {
        0.4
    } else {
        0.3
    }
}

/// [`StepKind::RapierCrowd`]'s scene: `n` discs of [`CROWD_RADIUS`] and 1 kg, limited to
/// 1 N, on rapier with the default contact settings, placed uniformly at random (no two
/// overlapping) in a box they cover [`crowd_fill`] of; `dt` = 0.01 s.
pub fn crowd_scene(n: usize, dim: usize) -> Scene {
    let sizes = ten_groups(n);
    let r = CROWD_RADIUS;
    let (ball, curve, zeros) = if dim == 2 {
        (std::f64::consts::PI * r * r, "line", "[0.0, 0.0]")
    } else {
        (
            4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
            "line3d",
            "[0.0, 0.0, 0.0]",
        )
    };
    let half = 0.5 * (n as f64 * ball / crowd_fill(dim)).powf(1.0 / dim as f64);
    let extent = format!("[{}]", vec![half.to_string(); dim].join(", "));
    let text = format!(
        r#"name = "crowd-{n}-{dim}d"
dim = {dim}
seed = 1
steps = 1000
dt = 0.01
backend = "rapier"
[curve]
kind = "{curve}"
[groups]
sizes = {sizes:?}
[init]
kind = "uniform"
center = {zeros}
half_extent = {extent}
min_separation = {sep}
[robot]
radius = {r}
mass = 1.0
max_force = 1.0
"#,
        sep = 2.0 * r,
    );
    Scene::from_toml_str(&text).expect("the crowd scene is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crowd_can_be_placed_at_every_size_the_bench_times() {
        for dim in [2, 3] {
            for n in [1_000, 10_000] {
                let scene = crowd_scene(n, dim);
                assert_eq!(scene.robot_count(), n, "{dim}D, {n}");
            }
        }
    }

    #[test]
    fn the_crowd_jams_under_its_force_limit() {
        let mut w = Workload::<2>::new(StepKind::RapierCrowd, 200);
        w.sample();
        while !w.window_done() {
            w.sample();
        }
        let c = w.crowd().clone();
        assert_eq!(c.steps, RAPIER_WINDOW);
        assert_eq!(c.robots, 200);
        // Pushed together, the discs touch (several contacts each at the end of the window)
        // and overlap a little, never deeply.
        assert!(c.contacts_per_robot() > 1.0, "{c:?}");
        assert!(c.deepest > 0.0 && c.deepest < 0.2, "{c:?}");
        // The next sample starts the window over and keeps counting.
        w.sample();
        assert_eq!(w.crowd().steps, RAPIER_WINDOW + 1);
    }

    #[test]
    fn crowd_scenes_cover_forty_percent() {
        for dim in [2, 3] {
            let s = crowd_scene(1000, dim);
            assert_eq!(s.robot_count(), 1000);
            assert_eq!(s.robot().max_force, Some(1.0));
            assert_eq!(s.backend(), BackendKind::Rapier);
        }
    }
}
