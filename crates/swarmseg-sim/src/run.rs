//! The run loop: one control step of docs/semantics.md §2 at a time, the measures of §3 after
//! each, observers called with every frame, and the summary of §6 at the end.
//!
//! Order within a step `k` (positions `P_{k−1}` at its start):
//! 1. `C_i`, `K_i` come from `P_{k−1}` (computed at the end of the previous step);
//! 2. ranks, segregation distances and offsets are updated ([`update_estimates_heard`]: with
//!    every message, unless the scene's faults lose some);
//! 3. desired points `s(r_i b_i) + w_i` are fixed for the step;
//! 4. the controller runs once: eq. 11 at `P_{k−1}` (through the faults: perception noise,
//!    actuator noise, failed robots braking);
//! 5. the backend holds that command for the control period `dt` (docs/semantics.md §1), integrating in
//!    `substeps` sub-steps; after each sub-step the bodies are checked for overlaps;
//! 6. `C_i`, `K_i` are recomputed at `P_k`, the measures of `P_k` taken, observers called.

use crate::backend::rapier::Physics;
use crate::backend::{Backend, StepReport};
use crate::dim::{dispatch, InDimension, SimDim};
use crate::external::{ControllerFailure, ExternalController, Observation};
use crate::faults::Faults;
use crate::observer::{cohesion, Frame, NoObserver, Observer, ObserverError, StepMeasures};
use crate::safety::{Barrier, FilterCx, SafetyReport};
use crate::scene::{Scene, SceneError, SeedPurpose};
use crate::summary::Summary;
use crate::threads::Threads;
use std::fmt;
use std::time::Instant;
use swarmseg_core::controller::{
    control_perceived, desired_points, desired_points_with, update_estimates_heard,
};
use swarmseg_core::santos2014;
use swarmseg_core::{ControllerKind, ControllerState, Dim, Exact, Model, NeighborLists, Vector};
use swarmseg_geometry::neighbors::closest_pair_distance;
use swarmseg_geometry::{
    any_mixed_pair, segregation_error, NeighborSearch, ProximityPass, Radii, SearchMethod,
};

/// Why a run stopped.
#[derive(Debug)]
#[non_exhaustive]
pub enum SimError {
    /// The scene is unusable.
    Scene(SceneError),
    /// A position or velocity became NaN or infinite.
    NonFinite {
        /// Step at whose end it was found.
        step: u64,
        /// The first robot affected.
        robot: usize,
        /// `control input`, `position` or `velocity`.
        what: &'static str,
    },
    /// An observer failed (e.g. could not write its file).
    Observer(ObserverError),
    /// The curve `s(d)` is not finite at a robot's `d_i = r_i b_i`.
    CurveNotFinite {
        /// Step at whose start it was found.
        step: u64,
        /// The robot whose desired point it is.
        robot: usize,
        /// Its `d_i`.
        d: f64,
    },
    /// The swarm crowded so much that its neighbour lists would exceed the memory bound.
    TooDense {
        /// Step at whose end it was found.
        step: u64,
        /// The bound on pairs.
        pairs: usize,
    },
    /// An outside controller ([`ExternalController`]) failed.
    Controller {
        /// The step it was commanding.
        step: u64,
        /// What it reported.
        failure: ControllerFailure,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scene(e) => write!(f, "{e}"),
            SimError::NonFinite { step, robot, what } => write!(
                f,
                "the simulation diverged: robot {robot}'s {what} is not finite at step {step} \
                 (try more substeps, a smaller dt, or actuator limits)"
            ),
            SimError::Observer(e) => write!(f, "observer failed: {e}"),
            SimError::CurveNotFinite { step, robot, d } => write!(
                f,
                "the curve s(d) is not finite at d = {d} (robot {robot}'s desired point, step \
                 {step}): its expressions must be finite wherever the swarm goes (curve.x, \
                 curve.y, curve.z)"
            ),
            SimError::TooDense { step, pairs } => write!(
                f,
                "at step {step} more than {pairs} pairs of robots are within c of each other: \
                 the neighbour lists would exceed the memory bound (is c too large for the \
                 swarm's density?)"
            ),
            SimError::Controller { step, failure } => {
                write!(
                    f,
                    "the controller failed at step {step}: {}",
                    failure.message
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

impl From<SceneError> for SimError {
    fn from(e: SceneError) -> Self {
        SimError::Scene(e)
    }
}

/// Segregated means `M ≤` this, no mixed pairs and every group one cluster (docs/semantics.md §3).
pub const SEGREGATION_TOLERANCE: f64 = 1e-9;

/// Running totals for the summary.
#[derive(Default)]
struct Totals {
    segregated_since: Option<u64>,
    collisions: u64,
    contacts: u64,
    max_applied: f64,
    min_distance: Option<f64>,
    max_contact_force: f64,
    contact_impulse: f64,
    wall_contacts: u64,
    /// Robot-steps with wheels scaled down (unicycles).
    wheels_saturated: u64,
    max_skid_speed: f64,
    /// Robot-steps whose command the safety layer changed, and those whose QP had no solution.
    safety_filtered: u64,
    safety_infeasible: u64,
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
    /// The command `u_i` of the current step.
    command: Vec<Vector<D>>,
    group: Vec<u32>,
    overlaps: OverlapWatch<D>,
    /// How the per-robot loops run (threads for large swarms).
    threads: Threads,
    step: u64,
    measures: StepMeasures,
    report: StepReport,
    totals: Totals,
    faults: Faults,
    /// The barrier certificates between the law and the actuators (`[controller] safety`).
    safety: Option<Barrier>,
    /// What they did in the last step.
    safety_report: SafetyReport,
}

/// Onsets of overlapping bodies (centres closer than `2 R_b`), checked after every sub-step
/// (docs/semantics.md §3 `collisions`).
///
/// After the last sub-step of a step the new pass's `K_i` (pairs closer than `c_out > 2 R_b`)
/// holds every overlapping pair. Between sub-steps, a pair can come closer than `2 R_b` only if
/// it was within `c_out` at the step's start or its robots moved more than `(c_out − 2 R_b)/2`
/// since: the start-of-step `K_i` are checked while no robot has moved that far, a fresh query
/// otherwise. Either way the set is exact.
struct OverlapWatch<const D: usize>
where
    Dim<D>: Physics<D>,
{
    two_r: f64,
    slack: f64,
    /// Pairs overlapping at the last check, sorted.
    current: Vec<(u32, u32)>,
    scratch: Vec<(u32, u32)>,
    /// Positions at the start of the step (kept only with `substeps > 1`).
    start: Vec<Vector<D>>,
    search: NeighborSearch<D>,
    /// The smallest squared centre distance of an overlapping pair seen at any check.
    closest_sq: f64,
}

impl<const D: usize> OverlapWatch<D>
where
    Dim<D>: Physics<D>,
{
    fn new(two_r: f64, c_out: f64) -> Self {
        Self {
            two_r,
            slack: c_out - two_r,
            current: Vec::new(),
            scratch: Vec::new(),
            start: Vec::new(),
            search: NeighborSearch::new(SearchMethod::Grid),
            closest_sq: f64::INFINITY,
        }
    }

    /// Replaces the overlapping set by the pairs of `candidates` closer than `2 R_b` at `q`
    /// (`candidates` must hold every such pair); returns how many of them are new.
    fn check(&mut self, q: &[Vector<D>], candidates: impl Iterator<Item = (u32, u32)>) -> usize {
        let two_r = self.two_r;
        self.scratch.clear();
        self.scratch.extend(
            candidates
                .filter(|&(i, j)| swarmseg_core::within(&q[i as usize], &q[j as usize], two_r)),
        );
        self.scratch.sort_unstable();
        let started = self
            .scratch
            .iter()
            .filter(|p| self.current.binary_search(p).is_err())
            .count();
        std::mem::swap(&mut self.current, &mut self.scratch);
        started
    }

    /// The check after an intermediate sub-step, with `avoid` the start-of-step `K_i`.
    fn check_substep(&mut self, q: &[Vector<D>], avoid: &NeighborLists) -> usize {
        let moved = q
            .iter()
            .zip(&self.start)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max);
        if 2.0 * moved < self.slack {
            self.check(q, avoid.pairs())
        } else {
            let pairs = self.search.pairs_unsorted(q, self.two_r);
            self.check(q, pairs.into_iter())
        }
    }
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
        let backend = crate::backend::build(scene, positions, scene.initial_headings());
        let mut sim = Self {
            state: ControllerState::new(n, scene.seed_for(SeedPurpose::Controller)),
            scene: scene.clone(),
            backend,
            search: NeighborSearch::new(scene.neighbors().method)
                .skin(scene.neighbors().skin)
                .parallel(true),
            pass: ProximityPass::default(),
            link_search: NeighborSearch::new(scene.neighbors().method)
                .skin(scene.neighbors().skin)
                .parallel(true),
            desired: Vec::with_capacity(n),
            command: vec![Vector::<D>::zeros(); n],
            group: scene.robot_groups(),
            overlaps: OverlapWatch::new(2.0 * scene.robot().radius, model.params.c_out),
            threads: Threads::for_swarm(n),
            model,
            step: 0,
            measures: StepMeasures::default(),
            report: StepReport::default(),
            totals: Totals::default(),
            faults: Faults::new(scene.faults(), n, scene.seed_for(SeedPurpose::Faults)),
            safety: scene.safety().map(|spec| Barrier::new(*spec)),
            safety_report: SafetyReport::default(),
        };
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
            safety: self.safety_report,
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
    /// given): everything after the law — safety layer, faults, actuators, physics, measures
    /// — is the same ([`crate::external`]).
    pub fn step_with(
        &mut self,
        external: Option<&mut (dyn ExternalController<D> + '_)>,
    ) -> Result<(), SimError> {
        let step = self.step + 1;
        let faults = &self.faults;
        let lossy = self.scene.faults().message_loss > 0.0;
        let noisy = self.scene.faults().position_noise > 0.0;
        // What each robot heard this step (every message, unless messages get lost).
        let heard = |lists: &NeighborLists| lists.filtered(|i, j| !faults.lost(step, i, j));
        let lost_lists = lossy.then(|| {
            (
                heard(&self.pass.comm),
                heard(self.model.topology.lists()),
                heard(&self.pass.avoid),
            )
        });
        let (comm, links, avoid) = match &lost_lists {
            Some((c, l, a)) => (c, l, a),
            None => (
                &self.pass.comm,
                self.model.topology.lists(),
                &self.pass.avoid,
            ),
        };
        let robots = self.threads;
        let (q, v) = (self.backend.positions(), self.backend.velocities());
        let curve = self.scene.controller_kind().is_curve();
        if curve {
            // The curve law's estimates (they run under an outside law too: ranks, `b` and
            // desired points stay measured).
            let dt = self.scene.dt();
            update_estimates_heard(&self.model, &mut self.state, comm, links, dt, &robots);
            desired_points_with(&self.model, &self.state, &mut self.desired, &robots);
            if let Some(robot) = robots.first_non_finite(&self.desired) {
                // The curve (a user expression) is not finite where this robot's `d_i` is.
                return Err(SimError::CurveNotFinite {
                    step,
                    robot,
                    d: self.state.distance_travelled(robot),
                });
            }
        }
        if let Some(external) = external {
            let obs = Observation {
                step,
                time: self.step as f64 * self.scene.dt(),
                positions: q,
                velocities: v,
                headings: self.backend.headings(),
                groups: &self.group,
                neighbors: &self.pass.comm,
                desired: curve.then_some(self.desired.as_slice()),
            };
            external
                .command(&obs, &mut self.command)
                .map_err(|failure| SimError::Controller { step, failure })?;
        } else if let ControllerKind::Santos2014(p) = self.scene.controller_kind() {
            // The baseline: no estimates, no desired points; each robot sums over every other
            // (or over `C_i`) whose state it heard.
            let (types, u) = (&self.model.hierarchy, &mut self.command);
            let arrived = |i: usize, j: usize| !faults.lost(step, i, j as u32);
            let heard = lossy.then_some(&arrived as &(dyn Fn(usize, usize) -> bool + Sync));
            if noisy {
                let eyes = faults.perception(step);
                santos2014::control(p, types, q, v, comm, heard, &eyes, u, &robots);
            } else {
                santos2014::control(p, types, q, v, comm, heard, &Exact, u, &robots);
            }
        } else {
            // The controller runs once per control step (docs/semantics.md §1), at the step's start.
            let (model, desired, u) = (&self.model, &self.desired, &mut self.command);
            if noisy {
                let eyes = faults.perception(step);
                control_perceived(model, desired, q, v, links, avoid, &eyes, u, &robots);
            } else {
                control_perceived(model, desired, q, v, links, avoid, &Exact, u, &robots);
            }
        }
        if let Some(barrier) = &mut self.safety {
            // The safety layer, between the law and the actuators: the smallest change to each
            // robot's command that keeps its barriers (docs/semantics.md §2.9).
            let robot = self.scene.robot();
            let projection = robot.drive.unicycle().map(|u| match u.model.mapping {
                crate::backend::drive::Mapping::Projection { distance } => distance,
                _ => crate::safety::ROBOTARIUM_PROJECTION,
            });
            let headings = self.backend.headings().zip(projection);
            let skip = |i: usize| faults.failed(i, step);
            let cx = FilterCx {
                q,
                v,
                headings,
                heard: comm,
                dt: self.scene.dt(),
                max_accel: robot.max_force.map(|f| f / robot.mass),
                max_speed: robot.max_speed,
                arena: self.scene.arena::<D>(),
                skip: &skip,
            };
            self.safety_report = barrier.filter(&cx, &mut self.command);
            self.totals.safety_filtered += self.safety_report.filtered as u64;
            self.totals.safety_infeasible += self.safety_report.infeasible as u64;
        }
        let u = &mut self.command;
        if faults.active() {
            // A failed robot brakes: `−v/dt` held for the control period stops it.
            let dt = self.scene.dt();
            for (i, ui) in u.iter_mut().enumerate() {
                if faults.failed(i, step) {
                    *ui = -v[i] / dt;
                } else {
                    faults.actuate(step, i, ui);
                }
            }
        }
        // A non-finite command never reaches the physics (rapier would choke on it).
        if let Some(robot) = self.threads.first_non_finite(u) {
            return Err(SimError::NonFinite {
                step,
                robot,
                what: "control input",
            });
        }
        let substeps = self.scene.substeps();
        let overlaps = &mut self.overlaps;
        if substeps > 1 {
            overlaps.start.clear();
            overlaps.start.extend_from_slice(q);
        }
        let start_avoid = &self.pass.avoid;
        let mut collisions = 0;
        let report = self.backend.step(&self.command, &mut |k, q| {
            // After the last sub-step, the new pass checks (in `observe`).
            if k < substeps {
                collisions += overlaps.check_substep(q, start_avoid);
            }
        });
        self.step = step;
        self.check_finite()?;
        self.observe(report, collisions);
        if let Some(pairs) = self.search.overflowed() {
            return Err(SimError::TooDense { step, pairs });
        }
        Ok(())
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

    /// Neighbour pass and measures at the current positions; `collisions` counts the overlap
    /// onsets of the step's intermediate sub-steps.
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
        let t = &mut self.totals;
        t.segregated_since = match (segregated, t.segregated_since) {
            (true, None) => Some(self.step),
            (true, since) => since,
            (false, _) => None,
        };
        t.collisions += started as u64;
        t.contacts += report.contacts_started as u64;
        t.max_applied = t.max_applied.max(report.max_applied);
        t.max_contact_force = t.max_contact_force.max(report.max_contact_force);
        t.contact_impulse += report.contact_impulse;
        t.wall_contacts += report.wall_contacts_started as u64;
        t.wheels_saturated += report.wheels_saturated as u64;
        t.max_skid_speed = t.max_skid_speed.max(report.max_skid_speed);
        if let Some(d) = self.pass.min_distance {
            t.min_distance = Some(t.min_distance.map_or(d, |m: f64| m.min(d)));
        }
    }

    /// The summary of the run so far.
    pub fn summary(&self, wall_s: f64) -> Summary {
        let t = &self.totals;
        // The closest pair at the ends of steps (within `c`) and between sub-steps (the
        // overlap checks); if no pair ever came within `c`, the closest pair now.
        let between = self.overlaps.closest_sq.sqrt();
        let min_distance = match t.min_distance {
            Some(d) => Some(d.min(between)),
            None => closest_pair_distance(self.backend.positions(), self.scene.controller().c),
        };
        let m = &self.measures;
        let curve = self.scene.controller_kind().is_curve();
        let frame = self.frame();
        let segregation_error = frame.segregation_error();
        Summary {
            scene: self.scene.name().to_string(),
            backend: self.backend.name().to_string(),
            dim: D,
            robots: self.model.len(),
            groups: self.scene.groups().len(),
            steps: self.step,
            dt: self.scene.dt(),
            segregated: m.segregated,
            cohesive: frame.cohesive_groups() == self.scene.groups().len(),
            steps_to_segregation: t.segregated_since,
            segregation_error,
            mixed_pairs: frame.mixed_pairs(),
            // The baseline has neither ranks nor segregation distances: null, not 0.
            ranks_correct: curve.then_some(m.ranks_correct),
            b_mean: curve.then_some(m.b_mean),
            b_spread: curve.then_some(m.b_spread),
            min_distance,
            collisions: t.collisions,
            contacts: t.contacts,
            max_applied: t.max_applied,
            wall_s,
            max_contact_force: t.max_contact_force,
            contact_impulse: t.contact_impulse,
            max_penetration: min_distance
                .map_or(0.0, |d| (2.0 * self.scene.robot().radius - d).max(0.0)),
            wall_contacts: self.scene.arena_spec().map(|_| t.wall_contacts),
            wheel_saturation: self.scene.robot().drive.unicycle().map(|_| {
                let robot_steps = self.step * self.model.len() as u64;
                t.wheels_saturated as f64 / robot_steps.max(1) as f64
            }),
            max_skid_speed: (self.scene.robot().drive.unicycle().is_some()
                && self.backend.name() == "rapier")
                .then_some(t.max_skid_speed),
            safety_filtered: self.safety.as_ref().map(|_| {
                let robot_steps = self.step * self.model.len() as u64;
                t.safety_filtered as f64 / robot_steps.max(1) as f64
            }),
            safety_infeasible: self.safety.as_ref().map(|_| t.safety_infeasible),
        }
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
