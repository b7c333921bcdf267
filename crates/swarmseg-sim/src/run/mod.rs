//! The run loop: one control step of docs/semantics.md §2 at a time, as named stages, the
//! measures of §3 after each, observers called with every frame, and the summary of §6 at the
//! end ([`totals`]).
//!
//! A step `k` (positions `P_{k−1}` at its start; `C_i`, `K_i` from them, found at the end of
//! the previous step):
//!
//! 1. **hear** — what each robot received: every message, or those the faults did not lose;
//! 2. **estimate** — ranks, segregation distances and offsets, then the desired points
//!    `s(r_i b_i) + w_i` (the curve controller's, kept under an outside law too);
//! 3. **command** — the law's `u_i`, once ([`ControlLaw`]: the scene's, or an outside one);
//! 4. **filter** — the scene's command filters, in order ([`CommandFilter`]);
//! 5. **faults** — failed robots brake, actuator noise; a non-finite command stops the run;
//! 6. **advance** — the backend holds the commands for `dt` in `substeps` sub-steps, each
//!    robot's model making its actuation of them; overlaps are checked after every sub-step;
//! 7. **observe** — `C_i`, `K_i` at `P_k`, the measures of `P_k`, the run's totals.

mod clock;
mod error;
mod overlap;
mod totals;

pub use clock::StageTimes;
pub use error::SimError;

use crate::backend::rapier::Physics;
use crate::backend::{Backend, Plant, StepReport};
use crate::dim::{dispatch, InDimension, SimDim};
use crate::external::ExternalController;
use crate::faults::Faults;
use crate::filters::{CommandFilter, FilterCx, FilterReport};
use crate::laws::outside::Outside;
use crate::laws::{ControlLaw, Eyes, Heard, LawCx};
use crate::models::{facts, Commands, Facts};
use crate::observer::{cohesion, Frame, NoObserver, Observer, StepMeasures};
use crate::scene::{Scene, SceneError, SeedPurpose};
use crate::spec::Arena;
use crate::summary::Summary;
use crate::threads::Threads;
use overlap::OverlapWatch;
use std::time::Instant;
use swarmseg_core::controller::{desired_points, desired_points_with, update_estimates_heard};
use swarmseg_core::{ControllerState, Dim, Model, NeighborLists, Vector};
use swarmseg_geometry::{any_mixed_pair, segregation_error, NeighborSearch, ProximityPass, Radii};

/// Segregated means `M ≤` this, no mixed pairs and every group one cluster (docs/semantics.md §3).
pub const SEGREGATION_TOLERANCE: f64 = 1e-9;

/// `C_i`, the topology and `K_i` as heard in a step where messages are lost.
struct Lost {
    comm: NeighborLists,
    links: NeighborLists,
    avoid: NeighborLists,
}

/// A scene being simulated in `D` dimensions (D = the scene's `dim`).
pub struct Simulation<const D: usize>
where
    Dim<D>: Physics<D>,
{
    scene: Scene,
    model: Model<D>,
    state: ControllerState<D>,
    backend: Box<dyn Backend<D>>,
    search: NeighborSearch<D>,
    pass: ProximityPass,
    /// The pairs within `ℓ` of docs/semantics.md §3's cohesion, where `ℓ > c` (3D).
    link_search: NeighborSearch<D>,
    desired: Vec<Vector<D>>,
    /// The commands of the current step.
    cmd: Commands<D>,
    group: Vec<u32>,
    overlaps: OverlapWatch<D>,
    /// How the per-robot loops run (threads for large swarms).
    threads: Threads,
    step: u64,
    measures: StepMeasures,
    report: StepReport,
    totals: totals::Totals,
    faults: Faults,
    /// What the step's robots heard, where the faults lose messages.
    lost: Option<Lost>,
    /// The scene's law, and its command filters in order.
    law: Box<dyn ControlLaw<D> + Send>,
    filters: Vec<Box<dyn CommandFilter<D>>>,
    /// What the filters did in the last step.
    filter_report: FilterReport,
    /// What filters and the summary need of the robots' model; the walls.
    robots: Facts,
    arena: Option<Arena<D>>,
    /// The steps' time by stage, when asked for ([`Simulation::time_stages`]).
    clock: clock::StageClock,
}

impl<const D: usize> Simulation<D>
where
    Dim<D>: Physics<D>,
{
    /// Sets up a scene at step 0. Panics if `scene.dim() != D` (use [`run_scene`] to dispatch).
    pub fn new(scene: &Scene) -> Result<Self, SimError> {
        assert_eq!(scene.dim(), D, "scene is {}D", scene.dim());
        let topology = scene
            .build_topology()
            .map_err(|e| SceneError::at("topology", e.to_string()))?;
        let model = Model {
            params: scene.controller().clone(),
            hierarchy: scene.hierarchy_keys(),
            topology,
            curve: scene.curve().build::<D>(),
        };
        let n = model.len();
        let positions: Vec<Vector<D>> = scene
            .initial_positions()?
            .iter()
            .map(|p| Vector::<D>::from_fn(|k, _| p[k]))
            .collect();
        let headings = scene.initial_headings();
        let backend = crate::backend::build(&plant(scene, &positions, headings.as_deref()));
        let search = || {
            NeighborSearch::new(scene.neighbors().method)
                .skin(scene.neighbors().skin)
                .parallel(true)
        };
        let mut sim = Self {
            state: ControllerState::new(n, scene.seed_for(SeedPurpose::Controller)),
            scene: scene.clone(),
            backend,
            search: search(),
            pass: ProximityPass::default(),
            link_search: search(),
            desired: Vec::with_capacity(n),
            cmd: Commands::zeros(n),
            group: scene.robot_groups(),
            overlaps: OverlapWatch::new(2.0 * scene.robot().radius, model.params.c_out),
            threads: Threads::for_swarm(n),
            model,
            step: 0,
            measures: StepMeasures::default(),
            report: StepReport::default(),
            totals: totals::Totals::default(),
            faults: Faults::new(scene.faults(), n, scene.seed_for(SeedPurpose::Faults)),
            lost: None,
            law: crate::laws::build(scene.controller_kind()),
            filters: crate::filters::build(scene.filters()),
            filter_report: FilterReport::default(),
            robots: facts(scene.robot()),
            arena: scene.arena::<D>(),
            clock: clock::StageClock::default(),
        };
        if sim.robots.unicycle.is_some() && sim.arena.is_some() {
            sim.totals.robotarium = Some(Default::default());
        }
        if sim.scene.controller_kind().is_curve() {
            desired_points(&sim.model, &sim.state, &mut sim.desired);
        }
        sim.observe(StepReport::default(), 0);
        Ok(sim)
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Control steps done so far.
    pub fn steps_done(&self) -> u64 {
        self.step
    }

    /// The controller state.
    pub fn state(&self) -> &ControllerState<D> {
        &self.state
    }

    /// Positions now.
    pub fn positions(&self) -> &[Vector<D>] {
        self.backend.positions()
    }

    /// Velocities now (a unicycle's as its controller reads it, forward speed times heading).
    pub fn velocities(&self) -> &[Vector<D>] {
        self.backend.velocities()
    }

    /// Headings now (unicycles; `None` for holonomic robots).
    pub fn headings(&self) -> Option<&[f64]> {
        self.backend.headings()
    }

    /// Time spent so far inside the physics engine's own steps (rapier; zero on `ideal`).
    pub fn physics_time(&self) -> std::time::Duration {
        self.backend.physics_time()
    }

    /// How many times the physics engine's broad phase was rebuilt so far (rapier; zero on
    /// `ideal`).
    pub fn broad_phase_rebuilds(&self) -> u64 {
        self.backend.broad_phase_rebuilds()
    }

    /// Times every step's stages from now on (`on`), or stops. Off by default: a run that does
    /// not ask reads no clock for it. What the bench splits our share of a step with.
    pub fn time_stages(&mut self, on: bool) {
        self.clock.set(on);
    }

    /// The stages' times summed over the steps timed since the last call (since the start for
    /// the first), the sums then set back to zero.
    pub fn take_stage_times(&mut self) -> StageTimes {
        std::mem::take(&mut self.clock.times)
    }

    /// The measures of the current positions.
    pub fn measures(&self) -> StepMeasures {
        self.measures
    }

    /// Everything observers see, now.
    pub fn frame(&self) -> Frame<'_, D> {
        Frame {
            step: self.step,
            time: self.step as f64 * self.scene.dt(),
            scene: &self.scene,
            model: &self.model,
            group: &self.group,
            positions: self.backend.positions(),
            velocities: self.backend.velocities(),
            headings: self.backend.headings(),
            state: &self.state,
            desired: &self.desired,
            pass: &self.pass,
            measures: self.measures,
            report: self.report,
            safety: self.filter_report,
            error: self
                .measures
                .segregation_error
                .map_or_else(std::cell::OnceCell::new, std::cell::OnceCell::from),
            cohesion: self
                .measures
                .cohesive_groups
                .map_or_else(std::cell::OnceCell::new, std::cell::OnceCell::from),
            mixed: self
                .measures
                .mixed_pairs
                .map_or_else(std::cell::OnceCell::new, std::cell::OnceCell::from),
        }
    }

    /// One control step (docs/semantics.md §2), with the scene's faults (if any) applied.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_with(None)
    }

    /// One control step with `external`'s command in place of the built-in law's (when
    /// given): every other stage — estimates, filters, faults, actuators, physics, measures —
    /// is the same ([`crate::external`]).
    pub fn step_with(
        &mut self,
        external: Option<&mut (dyn ExternalController<D> + '_)>,
    ) -> Result<(), SimError> {
        match external {
            // The whole step on one of rayon's workers (when the swarm's loops are threaded):
            // an outside controller (a Python one) stays on the caller's thread.
            None => {
                let threads = self.threads;
                threads.on_workers(|| self.stages(None))
            }
            external => self.stages(external),
        }
    }

    /// The stages of [`Simulation::step_with`], in order.
    fn stages(
        &mut self,
        external: Option<&mut (dyn ExternalController<D> + '_)>,
    ) -> Result<(), SimError> {
        let step = self.step + 1;
        self.clock.start();
        self.hear(step);
        self.estimate(step)?;
        self.clock.lap(|t| &mut t.estimates);
        self.command(step, external)?;
        self.clock.lap(|t| &mut t.law);
        self.filter(step);
        self.apply_faults(step)?;
        self.clock.lap(|t| &mut t.filters);
        let physics = self.backend.physics_time();
        let (report, collisions) = self.advance(step)?;
        self.clock
            .lap_backend(self.backend.physics_time() - physics);
        self.observe(report, collisions);
        self.clock.end(|t| &mut t.pass);
        if let Some(pairs) = self.search.overflowed() {
            return Err(SimError::TooDense { step, pairs });
        }
        Ok(())
    }

    /// Stage 1: what each robot heard this step (every message, unless the faults lose some).
    fn hear(&mut self, step: u64) {
        if self.scene.faults().message_loss <= 0.0 {
            self.lost = None;
            return;
        }
        let faults = &self.faults;
        let heard = |lists: &NeighborLists| lists.filtered(|i, j| !faults.lost(step, i, j));
        self.lost = Some(Lost {
            comm: heard(&self.pass.comm),
            links: heard(self.model.topology.lists()),
            avoid: heard(&self.pass.avoid),
        });
    }

    /// Stage 2: ranks, segregation distances and offsets from what was heard, then the desired
    /// points (curve controller; they run under an outside law too, so that ranks, `b` and
    /// desired points stay measured).
    fn estimate(&mut self, step: u64) -> Result<(), SimError> {
        if !self.scene.controller_kind().is_curve() {
            return Ok(());
        }
        let heard = heard(&self.lost, &self.pass, &self.model, &self.faults, step);
        let (dt, robots) = (self.scene.dt(), &self.threads);
        update_estimates_heard(
            &self.model,
            &mut self.state,
            heard.comm,
            heard.links,
            dt,
            robots,
        );
        desired_points_with(&self.model, &self.state, &mut self.desired, robots);
        if let Some(robot) = robots.first_non_finite(&self.desired) {
            // The curve (a user expression) is not finite where this robot's `d_i` is.
            return Err(SimError::CurveNotFinite {
                step,
                robot,
                d: self.state.distance_travelled(robot),
            });
        }
        Ok(())
    }

    /// Stage 3: the law's command, once a control step (docs/semantics.md §1), at the step's
    /// start: the scene's law, or `external` in its place.
    fn command(
        &mut self,
        step: u64,
        external: Option<&mut (dyn ExternalController<D> + '_)>,
    ) -> Result<(), SimError> {
        let noise =
            (self.scene.faults().position_noise > 0.0).then(|| self.faults.perception(step));
        let heard = heard(&self.lost, &self.pass, &self.model, &self.faults, step);
        let curve = self.scene.controller_kind().is_curve();
        let cx = LawCx {
            step,
            time: self.step as f64 * self.scene.dt(),
            model: &self.model,
            q: self.backend.positions(),
            v: self.backend.velocities(),
            headings: self.backend.headings(),
            groups: &self.group,
            heard: &heard,
            desired: curve.then_some(self.desired.as_slice()),
            eyes: noise.as_ref().map_or(Eyes::Exact, Eyes::Noisy),
            robots: &self.threads,
        };
        let mut outside;
        let law: &mut dyn ControlLaw<D> = match external {
            Some(e) => {
                outside = Outside(e);
                &mut outside
            }
            None => &mut *self.law,
        };
        self.cmd.drive = None;
        law.command(&cx, &mut self.cmd.u)
            .map_err(|failure| SimError::Controller { step, failure })
    }

    /// Stage 4: the scene's command filters, in order (docs/semantics.md §2.10).
    fn filter(&mut self, step: u64) {
        if self.filters.is_empty() {
            return;
        }
        let heard = heard(&self.lost, &self.pass, &self.model, &self.faults, step);
        let (robot, faults) = (self.scene.robot(), &self.faults);
        let failed = |i: usize| faults.failed(i, step);
        let cx = FilterCx {
            q: self.backend.positions(),
            v: self.backend.velocities(),
            headings: self.backend.headings(),
            filter_distance: self.robots.filter_distance,
            unicycle: self.robots.unicycle.as_ref(),
            heard: heard.comm,
            dt: self.scene.dt(),
            max_accel: robot.max_force.map(|f| f / robot.mass),
            max_speed: robot.max_speed,
            arena: self.arena,
            failed: &failed,
        };
        let mut report = FilterReport::default();
        for f in &mut self.filters {
            report = report.join(f.filter(&cx, &mut self.cmd));
        }
        self.filter_report = report;
        self.totals.filtered += report.filtered as u64;
        self.totals.infeasible += report.infeasible as u64;
    }

    /// Stage 5: failed robots brake (`−v/dt` held for the control period stops them), the
    /// others' commands take the actuator noise; a non-finite command never reaches the
    /// physics (rapier would choke on it).
    fn apply_faults(&mut self, step: u64) -> Result<(), SimError> {
        let faults = &self.faults;
        if faults.active() {
            let (dt, v) = (self.scene.dt(), self.backend.velocities());
            let cmd = &mut self.cmd;
            for (i, ui) in cmd.u.iter_mut().enumerate() {
                let drive = cmd.drive.as_mut().map(|d| &mut d[i]);
                if faults.failed(i, step) {
                    *ui = -v[i] / dt;
                    if let Some(d) = drive {
                        *d = None;
                    }
                } else {
                    faults.actuate(step, i, ui);
                    if let Some(Some(d)) = drive {
                        faults.actuate_drive(step, i, d);
                    }
                }
            }
        }
        match self.threads.first_non_finite(&self.cmd.u) {
            Some(robot) => Err(SimError::NonFinite {
                step,
                robot,
                what: "control input",
            }),
            None => Ok(()),
        }
    }

    /// Stage 6: the backend holds the commands for the control period, the overlaps checked
    /// after every intermediate sub-step (the last one's in `observe`).
    fn advance(&mut self, step: u64) -> Result<(StepReport, usize), SimError> {
        if let (Some(c), Some(arena)) = (&mut self.totals.robotarium, &self.arena) {
            let two_r = 2.0 * self.scene.robot().radius;
            c.check(self.backend.positions(), &self.pass.avoid, arena, two_r);
        }
        let substeps = self.scene.substeps();
        let overlaps = &mut self.overlaps;
        if substeps > 1 {
            overlaps.start.clear();
            overlaps.start.extend_from_slice(self.backend.positions());
        }
        let start_avoid = &self.pass.avoid;
        let mut collisions = 0;
        let report = self.backend.step(&self.cmd, &mut |k, q| {
            if k < substeps {
                collisions += overlaps.check_substep(q, start_avoid);
            }
        });
        self.step = step;
        self.check_finite()?;
        Ok((report, collisions))
    }

    fn check_finite(&self) -> Result<(), SimError> {
        let bad = |xs: &[Vector<D>]| self.threads.first_non_finite(xs);
        if let Some(robot) = bad(self.backend.positions()) {
            return Err(SimError::NonFinite {
                step: self.step,
                robot,
                what: "position",
            });
        }
        if let Some(robot) = bad(self.backend.velocities()) {
            return Err(SimError::NonFinite {
                step: self.step,
                robot,
                what: "velocity",
            });
        }
        Ok(())
    }

    /// Stage 7: the neighbour pass and measures at the current positions; `collisions` counts
    /// the overlap onsets of the step's intermediate sub-steps.
    fn observe(&mut self, report: StepReport, collisions: usize) {
        let p = &self.scene.controller();
        let q = self.backend.positions();
        let radii = Radii {
            c: p.c,
            c_out: p.c_out,
            link: p.c,
        };
        self.search.pass_into(q, radii, &mut self.pass);
        let groups = self.scene.groups().len();
        // The verdict's tests from the cheapest on: a mixed pair decides it (not segregated: the
        // first one found, not their count), then cohesion, then the hulls. What the verdict did
        // not need stays `None`; observers that show it compute it through
        // `Frame::mixed_pairs`, `Frame::cohesive_groups` and `Frame::segregation_error`.
        let mixed = (!any_mixed_pair(&self.pass.comm, &self.group)).then_some(0);
        let cohesive = (mixed == Some(0))
            .then(|| cohesion(q, &self.pass.comm, &self.group, p.c, &mut self.link_search));
        let err = (cohesive == Some(groups)).then(|| segregation_error(q, &self.group, groups));
        let segregated = err.is_some_and(|e| e <= SEGREGATION_TOLERANCE);
        let b = &self.state.distance;
        // The sum in order (its rounding is the summary's); the extremes on the threads.
        let sum = b.iter().fold(0.0, |s, &x| s + x);
        let (lo, hi) = self.threads.min_max(b);
        let started = collisions + self.overlaps.check(q, self.pass.avoid.pairs());
        self.measures = StepMeasures {
            segregation_error: err,
            mixed_pairs: mixed,
            cohesive_groups: cohesive,
            segregated,
            ranks_correct: self.threads.all_equal(&self.state.rank, &self.group),
            b_mean: sum / b.len().max(1) as f64,
            b_spread: if b.is_empty() { 0.0 } else { hi - lo },
            collisions_started: started,
            overlapping_pairs: self.overlaps.current.len(),
        };
        self.report = report;
        self.totals.add(
            self.step,
            segregated,
            started,
            &report,
            self.pass.min_distance,
        );
    }

    /// Runs the remaining steps of the scene, calling `observer` at the start, after every
    /// step and with the summary.
    pub fn run(&mut self, observer: &mut dyn Observer<D>) -> Result<Summary, SimError> {
        self.run_with(observer, None)
    }

    /// [`Simulation::run`] with `external`'s commands ([`Simulation::step_with`]).
    pub fn run_with(
        &mut self,
        observer: &mut dyn Observer<D>,
        mut external: Option<&mut dyn ExternalController<D>>,
    ) -> Result<Summary, SimError> {
        let start = Instant::now();
        if self.step == 0 {
            observer.start(&self.frame()).map_err(SimError::Observer)?;
        }
        while self.step < self.scene.steps() {
            self.step_with(external.as_deref_mut())?;
            observer.step(&self.frame()).map_err(SimError::Observer)?;
        }
        let summary = self.summary(start.elapsed().as_secs_f64());
        observer.finish(&summary).map_err(SimError::Observer)?;
        Ok(summary)
    }
}

/// Runs a scene to the end in its own dimension with `observer` watching.
pub fn run_scene_with<O: Observer<2> + Observer<3>>(
    scene: &Scene,
    observer: &mut O,
) -> Result<Summary, SimError> {
    struct Run<'a, O>(&'a Scene, &'a mut O);
    impl<O: Observer<2> + Observer<3>> InDimension for Run<'_, O> {
        type Output = Result<Summary, SimError>;
        fn run<const D: usize>(self) -> Self::Output
        where
            Dim<D>: SimDim<D>,
        {
            Simulation::<D>::new(self.0)?.run(<Dim<D>>::observer(self.1))
        }
    }
    dispatch(scene.dimension(), Run(scene, observer))
}

/// Runs a scene to the end, unobserved.
pub fn run_scene(scene: &Scene) -> Result<Summary, SimError> {
    run_scene_with(scene, &mut NoObserver)
}

/// What `scene`'s backend is built from, its robots starting at `positions` (headed ones
/// heading `headings`).
pub fn plant<'a, const D: usize>(
    scene: &'a Scene,
    positions: &'a [Vector<D>],
    headings: Option<&'a [f64]>,
) -> Plant<'a, D> {
    Plant {
        kind: scene.backend(),
        robot: scene.robot(),
        physics: scene.physics(),
        arena: scene.arena::<D>(),
        dt: scene.dt(),
        substeps: scene.substeps(),
        positions,
        headings,
    }
}

/// The backend `scene` asks for, its robots at rest at `positions` (headed ones heading
/// `headings`): what [`Simulation::new`] builds, for tests and benchmarks that drive a
/// backend alone.
pub fn backend<const D: usize>(
    scene: &Scene,
    positions: &[Vector<D>],
    headings: Option<&[f64]>,
) -> Box<dyn Backend<D>>
where
    Dim<D>: Physics<D>,
{
    crate::backend::build(&plant(scene, positions, headings))
}

/// What the robots heard in step `step`: the lists the faults left (`lost`), or the pass's
/// and the topology's as they are.
fn heard<'a, const D: usize>(
    lost: &'a Option<Lost>,
    pass: &'a ProximityPass,
    model: &'a Model<D>,
    faults: &'a Faults,
    step: u64,
) -> Heard<'a> {
    match lost {
        Some(l) => Heard {
            comm: &l.comm,
            links: &l.links,
            avoid: &l.avoid,
            all_comm: &pass.comm,
            loss: Some((faults, step)),
        },
        None => Heard {
            comm: &pass.comm,
            links: model.topology.lists(),
            avoid: &pass.avoid,
            all_comm: &pass.comm,
            loss: None,
        },
    }
}
