//! The `rapier` backend (docs/semantics.md §2.6–2.8): every robot is a dynamic rapier rigid
//! body — a ball of radius `R_b` and mass `m`, no gravity, no damping (the controller damps),
//! sleeping off, `restitution` and `friction` from `[physics]`; rotations locked for holonomic
//! robots, free about the plane's normal for unicycles. Contacts are real: bodies touch, push
//! and are pushed.
//!
//! Each control step: the controller's `u_i` is computed once (by the run loop) from the
//! positions and velocities rapier reports; the force `m·u_i` (clamped to `max_force`)
//! *replaces* the body's persistent user force and is held for the control period while rapier
//! takes `substeps` steps of `dt / substeps`. Under `max_speed` a body whose held force would
//! take it past the cap within a step is given the smaller force that brings it to the cap (as
//! the ideal backend caps `v + h·u` before it moves a robot), and every speed is capped again
//! after each step (contacts push too). rapier works in `f32` (positions resolve to about
//! `1e-7` of their magnitude); values cross to the `f64` controller here and only here.
//!
//! ## Configuration choices, and the measurement behind each
//!
//! Measured with `swarmseg bench step --n 10000 --dim 2` (release, 2 cores, the same trajectory
//! with and without the change, alternated; this machine's timing noise is about ±30%, so
//! "within noise" means no change beyond that):
//!
//! | choice | measured | kept |
//! |---|---|---|
//! | rebuild rapier's broad phase once bodies drifted [`BROAD_PHASE_DRIFT_RADII`] radii on average | bare rapier step at 10⁴ in 2D: 69 ms → 7 ms while the crowded start disperses (rapier's incremental BVH degrades as bodies move away from where it was built) | yes |
//! | contact bookkeeping over rapier's contact pairs, sorted, no hashing | the backend's own time per step at 10⁴: 9.9 ms → 3.9 ms | yes |
//! | rapier's `parallel` feature (its solver on rayon) | 2× *slower* at 10⁴ on 2 cores | no |
//! | `prediction_distance`, solver iterations 1–4 | within noise at 10⁴ (cost; for penetration in a crowd see below) | then rapier's defaults; now adaptive prediction and 8 iterations (below) |
//! | CCD off world-wide (`max_ccd_substeps = 0`): rapier 0.36's default (`1`) sweeps every fast dynamic body against the fixed colliders, and a swarm has none | CCD's frames were 7.3% (2D, 10⁴) and 8.1% (3D, 10⁵) of the samples in the backend's step, now none (`perf record` of `swarmseg bench step --only rapier-step`, before and after); the same summaries, contacts included | yes |
//! | the speed cap reads each body through `Index`, and takes `IndexMut` (which marks the body modified for rapier's next step) only to cap it | `IndexMut` on the bodies 4.4% → 3.2% (2D, 10⁴) and 6.4% → 3.9% (3D, 10⁵) of the backend's step, same profiles | yes |
//! | after each rapier step, each body visited once (its speed capped and its state read together, where a capping pass and a reading pass visited every body twice), and the robots of a contact pair read from the collider handles (robot `i`'s collider is the world's `i`-th, asserted when it is added) instead of the colliders' `user_data` | the backend's own frames (`RapierBackend::step`, the body and collider lookups, the cap, reads and forces) 8.6% → 6.2% of the rapier step's samples (2D, 10⁵), 7.3% → 6.5% (3D, 10⁴; `perf record` of `swarmseg bench step --only rapier-step`, before and after); the same summaries | yes |
//!
//! ## Contacts in a crowd
//!
//! A force-limited crowd that piles up pressed bodies 15–74 mm (30–150% of `R_b`) into each
//! other under rapier's defaults. The cause is prediction, not stiffness: rapier makes a
//! contact only for pairs within `prediction_distance` (0.02 m) at the start of a step, and
//! pairs closing faster than that per step meet unannounced, already overlapping, and a soft
//! contact lets them sink further before it pushes back. The defaults now:
//!
//! - **adaptive prediction** (`adaptive_prediction = true`): before every rapier step the
//!   prediction distance is [`PREDICTION_MARGIN`] times the most two bodies can close in that
//!   step (twice the largest `|v + h·F/m|·h`), within `prediction_distance` and
//!   [`PREDICTION_CAP_RADII`]` · R_b`;
//! - **splitting**: when even the cap is less than two bodies can close in a sub-step, the
//!   sub-step is taken in up to `max_parts` (default 32) equal rapier steps, each short enough
//!   that they close at most a [`SPLIT_FINENESS`]-th of the cap (only fast bodies do this: at
//!   `h = 0.01 s` and `R_b = 5 cm`, relative speeds above 10 m/s; rapier's own 400 m/s limit
//!   would need 240 parts for that);
//! - **contacts of 240 Hz** (`contact_frequency`) solved in **8 iterations**
//!   (`solver_iterations`); damping, stabilization and PGS iterations stay rapier's;
//! - **bounded contact recycling** (`contact_recycling = "bounded"`): a pair's contact points
//!   are reused only while it drifts less than half the prediction distance (below: "The rare
//!   deep overlaps").
//!
//! Measured on `scenes/contact-scale.toml` (release, one run each, the same machine; `max
//! penetration` the deepest overlap of two bodies after any sub-step, `time` the run's wall
//! time, both from `swarmseg run --json`; ±30% timing noise on this machine):
//!
//! | setting (changes from rapier's defaults) | N, force limit, steps | max penetration | time |
//! |---|---|---|---|
//! | rapier's defaults (30 Hz, 4 iterations, prediction 0.02 m) | 100, 1 N, 2·10⁴ | 12.4 mm | — |
//! | adaptive prediction, 240 Hz, 8 iterations (the defaults but rapier's recycling) | 100, 1 N, 2·10⁴ | < 0.01 mm | — |
//! | rapier's defaults | 1,000, 1 N, 2·10⁴ | 15.7 mm | 18.6 s |
//! | `solver_iterations = 16` | 1,000, 1 N, 2·10⁴ | 17.1 mm | 1.1× |
//! | `contact_frequency = 120` | 1,000, 1 N, 2·10⁴ | 18.5 mm | 1.2× |
//! | `substeps = 2`, 4, 8 | 1,000, 1 N, 2·10⁴ | 10.0, 4.9, 3.1 mm | 1.05×, 2.4×, 2.2× (loaded machine) |
//! | `prediction_distance = 0.1` (fixed) | 1,000, 1 N, 2·10⁴ | 2.4 mm | — |
//! | adaptive prediction, 120 Hz | 1,000, 1 N, 2·10⁴ | 0.9 mm | — |
//! | adaptive prediction, 120 Hz, 4 iterations | 10,000, 1 N, 2·10³ | 4.8 mm | — |
//! | adaptive, 120 Hz, 8 iterations | 10,000, 1 N, 2·10³ | 5.1 mm | — |
//! | adaptive, 120 Hz, `stabilization_iterations = 4` | 10,000, 1 N, 2·10³ | 6.0 mm | — |
//! | adaptive, 240 Hz, 4 iterations | 10,000, 1 N, 2·10³ | 3.1 mm | — |
//! | adaptive, 240 Hz, 8 iterations (the defaults but rapier's recycling) | 10,000, 1 N, 2·10³ | 1.5 mm | — |
//! | rapier's defaults | 10,000, 1 N, 5·10³ | 73.5 mm | 209.5 s |
//! | adaptive, 240 Hz, 8 iterations, rapier's recycling (the defaults before) | 10,000, 1 N, 5·10³ | 1.7 mm (3.5% of `R_b`) | 435.6 s (2.08×) |
//! | rapier's defaults, again (a later session; it and the row below run back to back) | 10,000, 1 N, 5·10³ | 73.5 mm | 266.3 s |
//! | **the defaults** (the above with bounded recycling) | 10,000, 1 N, 5·10³ | 1.6 mm (3.2% of `R_b`) | 525.3 s (1.97×) |
//!
//! Iterations alone, stiffness alone or stabilization do nothing for penetration (the
//! contacts are not there to be solved); prediction does most, stiffness then halves what is
//! left, and 8 iterations are what keeps a pushed column still (`tests/contact_physics.rs`: at
//! 240 Hz with 4 it jitters by more than 1 mm/s; with 8, 20 robots pushed by 1 N into a wall
//! are at rest with every gap within 0.002 mm and the wall taking 1.000 N). The cost at 10⁴
//! robots, about twice rapier's defaults, is the 8 iterations' (the prediction adds contacts
//! only where bodies are fast). Against the 2× budget: 2.08× and 1.97× in two pairs of runs
//! (each pair run back to back), while rapier's defaults alone took 209.5 s and 266.3 s in the
//! two: the budget holds to within this machine's noise (±30%), not with room to spare.
//! (Bounded recycling costs the same as rapier's over the first, crowded 10³ steps, below;
//! over 5·10³ the two pairs cannot tell, their reference moved 27%.)
//!
//! Splitting costs only where bodies are fast: a force-limited crowd never splits (its bodies
//! stay below 5 m/s), an unlimited one does at most steps (the collision potential launches
//! bodies to rapier's 400 m/s). Two bodies fired head-on at 400 m/s each
//! (`tests/contact_physics.rs`) pass through each other with no splitting, and from 50 m/s
//! with 8 parts; with 32, 64, 128 and 256 parts they stay apart and sink at most 6.8, 4.8, 3.0
//! and 1.9 mm. In a crowd whose force is unlimited splitting does not keep the bodies apart
//! (the collision potential's kN forces sink them 60–100 mm at any count) and costs in
//! proportion: 40 robots in a 3 m box (the crowd of `tests/arena.rs`, faults on, 10⁴ steps)
//! ran 2.5 s with no splitting, 23.6 s with 32 parts and 121.7 s with 256, for 100, 100 and
//! 62 mm. So the default is 32, the fewest that never tunnel at rapier's speed limit: it misses
//! the 5% target in a head-on impact at 400 m/s (13.6%), which a scene that needs it at
//! hundreds of m/s meets with `max_parts = 256`.
//!
//! ### The rare deep overlaps: contact recycling
//!
//! With the defaults above a few runs of the contact-scale study still met overlaps of 3–5 mm
//! (one run in eight; docs/contact-scale.md). Followed on the worst one (N = 100, 0.1 N, curve A,
//! seed 3898891640234728437, step 1505): two bodies, nothing else near, closing head-on at
//! 0.62 m/s, 2.5 mm apart at the start of a step, 3.6 mm into each other at its end; their pair
//! was in rapier's narrow phase but had **no contact points**, with the prediction distance at
//! 3.9 cm. rapier 0.36 *recycles* a pair's points while the two bodies' relative pose drifts
//! less than a window since they were last computed (`IntegrationParameters::contact_recycling`,
//! `normalized_contact_recycle_distance`, 5 cm at our length unit; for a pair without points the
//! window is capped at the prediction distance, so that it cannot come to touch unseen). That
//! cap keeps such a pair from touching but not from arriving within a step's closing distance
//! with no points: last seen just outside the prediction distance, it may close almost all of
//! it recycled, and the step after passes into the other body with nothing to stop it.
//! `physics.contact_recycling` chooses: `"bounded"` (the default: the window is half the
//! prediction distance and follows it, so a pair without points is at least half the
//! prediction distance, 2.5 times what it can close in a step, from touching), `"rapier"`
//! (rapier's window, what the studies ran before) or `"off"`. Measured side by side (release;
//! the study's cells that missed the 5% / 10% targets, their seeds; deepest overlap over the runs):
//!
//! | cell (0.1 N) | runs × steps | `rapier` | `bounded` | `off` |
//! |---|---|---|---|---|
//! | N = 100, curve A | 8 × 10⁵ | 3.6 mm | 0.054 mm | — |
//! | N = 100, spiral | 8 × 10⁵ | 2.4 mm | 0.052 mm | — |
//! | the worst run (N = 100, curve A) | 1 × 10⁵ | 3.6 mm, 5.0 s | 0.014 mm, 4.8 s | 0.010 mm, 5.4 s |
//! | N = 1,000, curve A / spiral | 2 × 2·10⁴ | 3.3 / 3.6 mm (the study) | 0.26 / 0.22 mm | — |
//! | N = 10,000, curve A / spiral | 1 × 2·10³ | 5.2 / 4.1 mm (the study) | 0.11 / 0.06 mm | — |
//!
//! and its cost at 10⁴ robots (contact-scale, 1 N, 10³ steps, one run each): `rapier` 75.7 s,
//! `bounded` 71.8 s (the same within this machine's noise; rapier's old defaults 17.8 s over
//! these first, crowded 10³ steps). The whole contact-scale study with `bounded`, the default
//! (docs/contact-scale.md): every force-limited cell within the targets, the deepest overlaps
//! 0.11 mm (N = 100), 0.63 mm (N = 1,000) and 2.3 mm (N = 10⁴), contacts and segregation as
//! with rapier's window.
//!
//! ## Unicycles and walls
//!
//! A unicycle's wheels and tyres are a bounded velocity servo ([`wheels`], whose module docs
//! give the model): each sub-step the force and torque that would put the body on the ideal
//! backend's arc, the wheels' part at most `min(max_force, μ·m·g)` and the tyres' sideways part
//! at most `μ·m·g` (`traction = μ`, default 0.8, a textbook figure for rubber on a smooth
//! floor, not a measurement of ours), with what contacts did in the last sub-step met in full.
//! Measured in `tests/unicycle.rs`: with nothing to push it and unlimited grip, a rapier
//! unicycle stays within 0.1 mm and 3·10⁻⁴ rad of the ideal arc over 1,000 control steps with one
//! solver iteration (the servo aims at a semi-implicit step) and within 1.5 mm and 7·10⁻³ rad with
//! rapier's default four; pushed sideways by 0.2–0.95 of its grip it slides 0.03–1.3 mm in the
//! first sub-steps and then not at all, and pushed by 1.2 or 2 times its grip it slides as a
//! free body would, `½ (P − μ·m·g) t² / m`, to 1%.
//!
//! Walls are fixed cuboids ([`Physics::add_wall`]) just outside the arena, each
//! [`WALL_THICKNESS_OF_SIDE`] of the arena's largest side thick (at least
//! [`WALL_MIN_THICKNESS`]); their contacts are counted apart from robot–robot ones. With walls,
//! rapier's continuous collision detection is on (`max_ccd_substeps = 1`: fast bodies swept
//! against fixed colliders), where a swarm without fixed colliders keeps it off. Measured in
//! `tests/arena.rs`: a robot fired at a wall at 800 m/s (twice rapier's 400 m/s speed limit,
//! which the unsaturated collision potential reaches in `contact-scale`) is stopped by the sweep
//! 5 mm inside the wall's face and, without the backstop below, passes through at the next step
//! (its contact, soft, does not take the 400 m/s away); so a body whose disc reaches more than
//! [`WALL_SLOP_OF_RADIUS`]` · R_b` past a wall is put back on it, its velocity into the wall
//! removed, as the ideal backend does. In a crowd of 40 robots pressed into a 3 m box for 10⁵
//! steps the deepest reach past a wall was 0.01 mm at 0.3 N and 25 mm (the backstop) with the
//! force unlimited.

mod physics;
pub mod wheels;

pub use physics::{Ball, BodyPose, Physics, WorldSettings};

use super::arena::Arena;
use super::drive::{Turn, Wheels};
use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::scene::physics::Recycling;
use crate::scene::Scene;
use swarmseg_core::{Dim, Vector};
use wheels::{Drive, Servo, Wrench};

/// rapier's broad phase is rebuilt once the bodies have moved this many body radii on average
/// since it was last built (module docs: measured).
pub const BROAD_PHASE_DRIFT_RADII: f64 = 10.0;

/// How thick the walls are, as a multiple of the arena's largest side (at least
/// [`WALL_MIN_THICKNESS`]): a body would have to cross half of it within one sub-step to come
/// out on the other side (module docs).
pub const WALL_THICKNESS_OF_SIDE: f64 = 0.5;

/// With `physics.adaptive_prediction`, the prediction distance is this many times the most two
/// bodies can close in a step (module docs: measured).
pub const PREDICTION_MARGIN: f64 = 5.0;

/// ... and at most this many body radii (module docs: measured).
pub const PREDICTION_CAP_RADII: f64 = 2.0;

/// A sub-step that fast bodies split is split into parts in which two bodies close at most
/// the prediction cap over this (module docs: measured).
pub const SPLIT_FINENESS: f64 = 3.0;

/// The thinnest a wall is, m.
pub const WALL_MIN_THICKNESS: f64 = 1.0;

/// How far past a wall (as a fraction of `R_b`) rapier's contacts may let a disc reach before
/// the backend puts it back on the wall (module docs): a backstop for bodies at hundreds of
/// m/s, which rapier's continuous collision detection stops once and its soft contacts then
/// let through.
pub const WALL_SLOP_OF_RADIUS: f64 = 0.5;

/// Robots as rapier rigid bodies.
pub struct RapierBackend<const D: usize>
where
    Dim<D>: Physics<D>,
{
    world: <Dim<D> as Physics<D>>::World,
    bodies: Vec<<Dim<D> as Physics<D>>::Body>,
    q: Vec<Vector<D>>,
    /// The bodies' velocities (holonomic), or what the unicycles' odometry reads, `(a·V)·a`.
    v: Vec<Vector<D>>,
    /// The force held for the control step (`m·u_i`, clamped at `max_force`), and the force
    /// each body was last given (the held one, or less where the speed cap binds).
    forces: Vec<Vector<D>>,
    applied: Vec<Vector<D>>,
    /// The wheels of differential-drive robots (`None`: holonomic robots).
    drive: Option<Drive<D>>,
    substeps: u32,
    /// The sub-step, `dt / substeps`, and the rapier step being taken (the sub-step, or a part
    /// of it when fast bodies split it).
    h: f64,
    part: f64,
    /// The most parts a sub-step is split into (`physics.max_parts`).
    max_parts: u32,
    /// The contact-recycling window follows the prediction distance
    /// (`physics.contact_recycling = "bounded"`).
    bounded_recycling: bool,
    actuator: Actuator,
    /// Robot–robot pairs touching after the last rapier step (sorted), and this step's.
    touching: Vec<(u32, u32)>,
    scratch: Vec<(u32, u32)>,
    /// Robot–wall pairs `(robot, wall)` touching after the last rapier step (sorted), and this
    /// step's.
    walls_touching: Vec<(u32, u32)>,
    walls_scratch: Vec<(u32, u32)>,
    /// Time spent inside rapier's own step (for the benchmarks' split).
    physics_time: std::time::Duration,
    /// Broad-phase rebuilds so far (for the benchmarks).
    rebuilds: u64,
    /// rapier rests bodies a few µm apart: a contact point this close counts as touching.
    touch_tolerance: f64,
    /// Positions when rapier's broad phase was last built, and the mean drift that rebuilds it.
    built_at: Vec<Vector<D>>,
    rebuild_drift: f64,
    /// The walls, for the backstop ([`WALL_SLOP_OF_RADIUS`]).
    arena: Option<Arena<D>>,
    wall_slop: f64,
    /// The prediction distance's floor and cap, m, when it follows the bodies' speed
    /// (`physics.adaptive_prediction`; `None`: fixed at `physics.prediction_distance`).
    prediction: Option<(f64, f64)>,
    /// The farthest any body moves in the coming rapier step, m (its velocity after the held
    /// force times `h`), found while the forces are given.
    reach: f64,
}

impl<const D: usize> RapierBackend<D>
where
    Dim<D>: Physics<D>,
{
    /// Bodies at rest at `positions`, with the scene's robots, walls and physics; unicycles
    /// start at `headings` (required when the scene's robots are unicycles).
    pub fn new(
        positions: &[Vector<D>],
        headings: Option<&[f64]>,
        scene: &Scene,
        actuator: Actuator,
    ) -> Self {
        let h = scene.dt() / scene.substeps() as f64;
        let walls = scene.arena_spec().is_some();
        let physics = scene.physics();
        let settings = WorldSettings {
            solver_iterations: physics.solver_iterations,
            contact_frequency: physics.contact_frequency,
            contact_damping: physics.contact_damping,
            prediction_distance: physics.prediction_distance,
            stabilization_iterations: physics.stabilization_iterations,
            pgs_iterations: physics.pgs_iterations,
            ccd: walls,
            recycling: physics.contact_recycling,
        };
        let mut world = <Dim<D>>::world(h, &settings);
        let ball = Ball {
            radius: scene.robot().radius,
            mass: scene.robot().mass,
            restitution: scene.physics().restitution,
            friction: scene.physics().friction,
        };
        let unicycle = scene.robot().drive.unicycle();
        let headings = unicycle.map(|_| headings.expect("a unicycle scene's headings"));
        let bodies: Vec<_> = positions
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let heading = headings.map(|t| t[i]);
                <Dim<D>>::add_ball(&mut world, p, &ball, i as u32, heading)
            })
            .collect();
        if let Some(arena) = scene.arena::<D>() {
            let side = (arena.max - arena.min).max();
            let thickness = (WALL_THICKNESS_OF_SIDE * side).max(WALL_MIN_THICKNESS);
            for wall in arena.walls(thickness) {
                <Dim<D>>::add_wall(&mut world, &wall, &ball);
            }
        }
        let n = positions.len();
        let drive = unicycle.map(|u| {
            let inertia = bodies
                .first()
                .map_or(0.0, |b| <Dim<D>>::yaw_inertia(&world, *b));
            Drive {
                model: u.model,
                servo: Servo::new(&u.model, &actuator, inertia),
                wheels: vec![
                    Wheels {
                        v: 0.0,
                        omega: 0.0,
                        saturated: false
                    };
                    n
                ],
                turns: vec![Turn::default(); n],
                poses: Vec::with_capacity(n),
                applied: vec![Wrench::default(); n],
                external: vec![Wrench::default(); n],
                headings: headings.map_or_else(Vec::new, <[f64]>::to_vec),
            }
        });
        let mut backend = Self {
            world,
            bodies,
            q: positions.to_vec(),
            v: vec![Vector::<D>::zeros(); n],
            forces: vec![Vector::<D>::zeros(); n],
            applied: vec![Vector::<D>::zeros(); n],
            drive,
            substeps: scene.substeps(),
            h,
            part: h,
            max_parts: physics.max_parts,
            bounded_recycling: physics.contact_recycling == Recycling::Bounded,
            actuator,
            touching: Vec::new(),
            scratch: Vec::new(),
            walls_touching: Vec::new(),
            walls_scratch: Vec::new(),
            physics_time: std::time::Duration::ZERO,
            rebuilds: 0,
            touch_tolerance: 1e-3 * ball.radius,
            built_at: positions.to_vec(),
            rebuild_drift: BROAD_PHASE_DRIFT_RADII * ball.radius,
            arena: scene.arena::<D>(),
            wall_slop: WALL_SLOP_OF_RADIUS * ball.radius,
            prediction: physics.adaptive_prediction.then(|| {
                let cap = PREDICTION_CAP_RADII * ball.radius;
                (physics.prediction_distance.min(cap), cap)
            }),
            reach: 0.0,
        };
        backend.read_back(None, true, true);
        backend
    }

    /// Puts every body at `positions` with `velocities` (a teleport: contacts are found afresh
    /// at the next step). The benches use it to step the bare physics along another run's
    /// trajectory.
    pub fn set_state(&mut self, positions: &[Vector<D>], velocities: &[Vector<D>]) {
        for ((b, q), v) in self.bodies.iter().zip(positions).zip(velocities) {
            <Dim<D>>::teleport(&mut self.world, *b, q, v);
        }
        if let Some(drive) = &mut self.drive {
            drive.poses.clear();
            drive.external.fill(Wrench::default());
        }
        self.read_back(None, true, true);
    }

    /// Rebuilds rapier's broad phase once the bodies have moved, on average, `rebuild_drift`
    /// since it was last built: its BVH follows moving bodies by refitting, and its traversal
    /// degrades as they drift.
    fn maybe_rebuild_broad_phase(&mut self) {
        let n = self.q.len().max(1) as f64;
        let drift = self
            .q
            .iter()
            .zip(&self.built_at)
            .map(|(a, b)| (a - b).norm())
            .sum::<f64>()
            / n;
        if drift > self.rebuild_drift {
            <Dim<D>>::rebuild_broad_phase(&mut self.world, &self.bodies);
            self.built_at.clone_from(&self.q);
            self.rebuilds += 1;
        }
    }

    /// Gives each body its force for the next rapier step (every body at the first sub-step,
    /// afterwards only those whose force changes): the held force, or, where that would take
    /// the body past `max_speed` within the step, the force that brings it to the cap,
    /// `F' = m (cap(v + h F/m) − v) / h` — as the ideal backend caps `v + h u` *before* moving
    /// the robot (docs/semantics.md §2.6). Capping only after rapier's step would let the held
    /// force move the body at the uncapped speed for the whole step: in the step bench's swarm
    /// (cap 0.5 m/s) robots moved 2.4–3.3 cm per 10 ms step, 5–6.6 times the cap.
    /// `|F'| ≤ |F|` (capping is the projection onto a ball, which `v` is in, and projections
    /// do not lengthen differences), so `max_force` still holds. Contacts may push a body past
    /// the cap within the step; its speed is capped again after it.
    fn apply_forces(&mut self, first: bool) {
        let (h, a) = (self.part, self.actuator);
        let mut reach = 0.0f64;
        for (((held, applied), v), b) in self
            .forces
            .iter()
            .zip(&mut self.applied)
            .zip(&self.v)
            .zip(&self.bodies)
        {
            let mut f = *held;
            if let Some(max) = a.max_speed {
                let reached = v + f * (h / a.mass);
                if reached.norm() > max {
                    f = (a.cap_speed(reached) - v) * (a.mass / h);
                }
            }
            reach = reach.max((v + f * (h / a.mass)).norm_squared());
            if first || f != *applied {
                <Dim<D>>::set_force(&mut self.world, *b, &f);
                *applied = f;
            }
        }
        self.reach = reach.sqrt() * h;
    }

    /// Sets rapier's prediction distance for the coming step, when it follows the bodies'
    /// speed: [`PREDICTION_MARGIN`] times the most two bodies can close in the step (twice
    /// `reach`), within the floor and the cap (module docs: a pair that closes more than the
    /// prediction distance in one step is not in contact at its start and passes into each
    /// other).
    fn predict(&mut self) {
        if let Some((floor, cap)) = self.prediction {
            let p = (PREDICTION_MARGIN * 2.0 * self.reach).clamp(floor, cap);
            <Dim<D>>::set_prediction_distance(&mut self.world, p, self.bounded_recycling);
        }
    }

    /// Reads every body's position and velocity, its speed first capped at `max` (if any):
    /// one visit of each body. Unicycles (never capped here: their wheels hold the capped
    /// command) also give their heading (its angle only at the step's `last` sub-step) and yaw
    /// rate and what contacts did to them since the last read (`first`: nothing yet); their
    /// velocity as the controller reads it is their odometry's, and the largest skid speed is
    /// returned.
    fn read_back(&mut self, max: Option<f64>, first: bool, last: bool) -> f64 {
        let h = self.part;
        let Some(drive) = &mut self.drive else {
            for ((b, q), v) in self.bodies.iter().zip(&mut self.q).zip(&mut self.v) {
                (*q, *v) = <Dim<D>>::read_capped(&mut self.world, *b, max);
            }
            return 0.0;
        };
        let mut skid = 0.0f64;
        for (i, (((b, q), v), heading)) in self
            .bodies
            .iter()
            .zip(&mut self.q)
            .zip(&mut self.v)
            .zip(&mut drive.headings)
            .enumerate()
        {
            let pose = <Dim<D>>::read_pose(&self.world, *b);
            let (slide, odometry) = Drive::odometry(&pose);
            skid = skid.max(slide);
            (*q, *v) = (pose.q, odometry);
            if last {
                *heading = pose.theta();
            }
            if first {
                drive.poses.push(pose);
            } else {
                let before = &drive.poses[i];
                drive.external[i] = drive.servo.external(before, &pose, &drive.applied[i], h);
                drive.poses[i] = pose;
            }
        }
        skid
    }

    /// The walls' backstop: a body whose disc reaches more than `wall_slop` past a wall is put
    /// back on it, its velocity into the wall removed (as the ideal backend does at every
    /// sub-step). Never needed below hundreds of m/s (module docs).
    fn keep_inside(&mut self) {
        let Some(arena) = self.arena else { return };
        for (i, q) in self.q.iter_mut().enumerate() {
            if arena.overreach(q) <= self.wall_slop {
                continue;
            }
            let v = match &mut self.drive {
                Some(d) => &mut d.poses[i].v,
                None => &mut self.v[i],
            };
            arena.confine(q, v);
            <Dim<D>>::teleport(&mut self.world, self.bodies[i], q, v);
            if let Some(d) = &mut self.drive {
                d.poses[i].q = *q;
                d.external[i] = Wrench::default();
                self.v[i] = Drive::odometry(&d.poses[i]).1;
            }
        }
    }

    /// Gives each unicycle the wheels' and tyres' force and torque for the next rapier step.
    fn apply_wheels(&mut self) {
        let Some(drive) = &mut self.drive else { return };
        let (h, m) = (self.part, self.actuator.mass);
        let split = h != self.h;
        let mut reach = 0.0f64;
        for (((((b, pose), cmd), turn), ext), applied) in self
            .bodies
            .iter()
            .zip(&drive.poses)
            .zip(&drive.wheels)
            .zip(&drive.turns)
            .zip(&drive.external)
            .zip(&mut drive.applied)
        {
            // A split sub-step turns by its part's angle (rare: only fast bodies split).
            let turn = if split {
                Turn::new(cmd.omega, h)
            } else {
                *turn
            };
            *applied = drive.servo.wrench(pose, cmd, &turn, ext, h);
            <Dim<D>>::set_wrench(&mut self.world, *b, &applied.force(), applied.torque);
            reach = reach.max((pose.v + applied.force::<D>() * (h / m)).norm_squared());
        }
        self.reach = reach.sqrt() * h;
    }

    /// One rapier step of `h`, then the contact bookkeeping into `report`: the touching pairs
    /// collected and sorted (robot–robot and robot–wall apart), onsets found against the
    /// previous step's by binary search (no hashing).
    fn rapier_step(&mut self, report: &mut StepReport) {
        let start = std::time::Instant::now();
        <Dim<D>>::step(&mut self.world);
        self.physics_time += start.elapsed();
        self.scratch.clear();
        self.walls_scratch.clear();
        let (h, tol) = (self.part, self.touch_tolerance);
        let n = self.bodies.len() as u32;
        let (scratch, walls) = (&mut self.scratch, &mut self.walls_scratch);
        <Dim<D>>::contact_pairs(&self.world, &mut |a, b, impulse, closest| {
            // Touching: the solver pushed the pair apart this step, or a contact point is at
            // (or within a hair of) zero distance.
            let touching = impulse > 0.0 || closest <= tol;
            let (lo, hi) = (a.min(b), a.max(b));
            if hi >= n {
                // Colliders past the robots' are the walls (added after every robot).
                report.wall_impulse += impulse;
                if touching {
                    walls.push((lo, hi - n));
                }
                return;
            }
            report.contact_impulse += impulse;
            report.max_contact_force = report.max_contact_force.max(impulse / h);
            if touching {
                scratch.push((lo, hi));
            }
        });
        report.contacts_started += onsets(&mut self.scratch, &self.touching);
        report.contacts_active = self.scratch.len();
        std::mem::swap(&mut self.touching, &mut self.scratch);
        report.wall_contacts_started += onsets(&mut self.walls_scratch, &self.walls_touching);
        report.wall_contacts_active = self.walls_scratch.len();
        std::mem::swap(&mut self.walls_touching, &mut self.walls_scratch);
    }
}

impl<const D: usize> RapierBackend<D>
where
    Dim<D>: Physics<D>,
{
    /// Gives every body its force (and a unicycle its torque) for the coming rapier step.
    fn give(&mut self, first: bool) {
        if self.drive.is_some() {
            self.apply_wheels();
        } else {
            self.apply_forces(first);
        }
    }

    /// One sub-step of `h` under the held command (`first`/`last`: the control step's), in one
    /// rapier step, or in several equal ones when a body moves so fast that two bodies could
    /// close more than the prediction cap within it (module docs): then no pair passes through
    /// another between two steps. Returns the largest skid speed (unicycles).
    fn substep(&mut self, first: bool, last: bool, report: &mut StepReport) -> f64 {
        self.part = self.h;
        self.give(first);
        let parts = match self.prediction {
            // Split only when two bodies could close more than the cap in one step, and then
            // finely enough that they close a third of it a part (module docs: measured).
            Some((_, cap)) if self.max_parts > 1 && 2.0 * self.reach > cap => {
                ((SPLIT_FINENESS * 2.0 * self.reach / cap).ceil() as u32).clamp(1, self.max_parts)
            }
            _ => 1,
        };
        if parts > 1 {
            self.part = self.h / parts as f64;
            <Dim<D>>::set_step(&mut self.world, self.part);
            self.give(true);
            report.split_steps += 1;
        }
        let mut skid = 0.0f64;
        for p in 0..parts {
            if p > 0 {
                self.give(false);
            }
            self.predict();
            self.rapier_step(report);
            let cap = self
                .drive
                .is_none()
                .then_some(self.actuator.max_speed)
                .flatten();
            skid = skid.max(self.read_back(cap, false, last && p + 1 == parts));
            self.keep_inside();
        }
        if parts > 1 {
            self.part = self.h;
            <Dim<D>>::set_step(&mut self.world, self.h);
        }
        skid
    }
}

/// Sorts `now` and counts its pairs that are not in `before` (sorted).
fn onsets(now: &mut [(u32, u32)], before: &[(u32, u32)]) -> usize {
    now.sort_unstable();
    now.iter()
        .filter(|p| before.binary_search(p).is_err())
        .count()
}

impl<const D: usize> Backend<D> for RapierBackend<D>
where
    Dim<D>: Physics<D>,
{
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.v
    }

    fn headings(&self) -> Option<&[f64]> {
        self.drive.as_ref().map(|d| d.headings.as_slice())
    }

    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        self.maybe_rebuild_broad_phase();
        let mut report = StepReport::default();
        if let Some(drive) = &mut self.drive {
            let dt = self.h * self.substeps as f64;
            (report.max_applied, report.wheels_saturated) =
                drive.command(u, &self.actuator, dt, self.h);
        } else {
            for (f, u) in self.forces.iter_mut().zip(u) {
                let (force, norm) = self.actuator.force(u);
                *f = force;
                report.max_applied = report.max_applied.max(norm);
            }
        }
        for k in 1..=self.substeps {
            let skid = self.substep(k == 1, k == self.substeps, &mut report);
            report.max_skid_speed = report.max_skid_speed.max(skid);
            after_substep(k, &self.q);
        }
        report
    }

    fn name(&self) -> &'static str {
        "rapier"
    }

    fn physics_time(&self) -> std::time::Duration {
        self.physics_time
    }

    fn broad_phase_rebuilds(&self) -> u64 {
        self.rebuilds
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lone_robot_scene(dim: usize, mass: f64) -> Scene {
        let (curve, p) = if dim == 2 {
            ("line", "[[0.0, 0.0]]")
        } else {
            ("line3d", "[[0.0, 0.0, 0.0]]")
        };
        Scene::from_toml_str(&format!(
            "dim = {dim}\ndt = 0.01\nbackend = \"rapier\"\n[curve]\nkind = \"{curve}\"\n[groups]\nsizes = [1]\n\
             [init]\nkind = \"explicit\"\npositions = {p}\n[robot]\nmass = {mass}\n[physics]\nsolver_iterations = 1\n"
        ))
        .unwrap()
    }

    /// The body's mass is `m` (not left to density), and the user force is replaced every
    /// step, not accumulated: a constant `u` gives the same `Δv = u·dt` each step.
    fn constant_acceleration<const D: usize>()
    where
        Dim<D>: Physics<D>,
    {
        let scene = lone_robot_scene(D, 2.5);
        let act = Actuator {
            mass: 2.5,
            max_force: None,
            max_speed: None,
        };
        let mut b = RapierBackend::<D>::new(&[Vector::<D>::zeros()], None, &scene, act);
        let mut last = 0.0;
        for k in 1..=3 {
            let u = Vector::<D>::from_fn(|i, _| if i == 0 { 1.0 } else { 0.0 });
            let r = b.step(&[u], &mut |_, _| {});
            let v = b.velocities()[0][0];
            assert!(
                (v - last - 0.01).abs() < 1e-6,
                "step {k}: Δv = {}",
                v - last
            );
            assert!(
                (r.max_applied - 2.5).abs() < 1e-12,
                "m·u: {}",
                r.max_applied
            );
            last = v;
        }
        // Semi-implicit Euler: x = h²·(1 + 2 + 3)·a.
        assert!(
            (b.positions()[0][0] - 6.0 * 1e-4).abs() < 1e-7,
            "{}",
            b.positions()[0][0]
        );
    }

    #[test]
    fn mass_is_explicit_and_forces_are_replaced_2d() {
        constant_acceleration::<2>();
    }

    #[test]
    fn mass_is_explicit_and_forces_are_replaced_3d() {
        constant_acceleration::<3>();
    }

    /// Under `max_speed` a robot pushed far harder than the cap allows moves as on the ideal
    /// backend: at most `max_speed · h` per sub-step, along the same path (to rapier's `f32`).
    /// Capping only after rapier's step, the held force moved it `h · (v + h·u)`: 10 cm per
    /// 10 ms step here, 33 times the cap.
    fn speed_cap_bounds_the_motion<const D: usize>(substeps: u32)
    where
        Dim<D>: Physics<D>,
    {
        let scene = lone_robot_scene(D, 1.0)
            .edit(|r| r.substeps = Some(substeps))
            .unwrap();
        let act = Actuator {
            mass: 1.0,
            max_force: None,
            max_speed: Some(0.3),
        };
        let mut rapier = RapierBackend::<D>::new(&[Vector::<D>::zeros()], None, &scene, act);
        let mut ideal = super::super::ideal::IdealBackend::<D>::new(
            vec![Vector::<D>::zeros()],
            0.01,
            substeps,
            act,
        );
        let h = 0.01 / f64::from(substeps);
        for step in 0..40 {
            // Hard along the first axis, then hard back and sideways: the cap binds throughout.
            let u = Vector::<D>::from_fn(|i, _| match (i, step < 20) {
                (0, true) => 1000.0,
                (0, false) => -1000.0,
                (1, false) => 500.0,
                _ => 0.0,
            });
            let before = rapier.positions()[0];
            let mut worst = 0.0f64;
            let mut last = before;
            rapier.step(&[u], &mut |_, q| {
                worst = worst.max((q[0] - last).norm());
                last = q[0];
            });
            ideal.step(&[u], &mut |_, _| {});
            assert!(
                worst <= 0.3 * h * (1.0 + 1e-5),
                "{D}D, {substeps} sub-steps, step {step}: moved {worst} m in a sub-step of {h} s"
            );
            let apart = (rapier.positions()[0] - ideal.positions()[0]).norm();
            assert!(
                apart < 1e-5,
                "{D}D, step {step}: {apart} m from the ideal robot"
            );
        }
        assert!(
            (rapier.positions()[0] - Vector::<D>::zeros()).norm() > 0.01,
            "the robot moved"
        );
    }

    #[test]
    fn speed_cap_bounds_the_motion_as_on_the_ideal_backend() {
        for substeps in [1, 4] {
            speed_cap_bounds_the_motion::<2>(substeps);
            speed_cap_bounds_the_motion::<3>(substeps);
        }
    }

    #[test]
    fn max_force_clamps_what_rapier_gets() {
        let scene = lone_robot_scene(2, 1.0);
        let act = Actuator {
            mass: 1.0,
            max_force: Some(0.3),
            max_speed: Some(0.002),
        };
        let mut b = RapierBackend::<2>::new(&[Vector::<2>::zeros()], None, &scene, act);
        for _ in 0..20 {
            let r = b.step(&[Vector::<2>::new(30.0, 40.0)], &mut |_, _| {});
            // Reported in f64: exactly the limit, never its f32 rounding (0.30000001192…).
            assert_eq!(r.max_applied, 0.3);
            assert!(b.velocities()[0].norm() <= 0.002 + 1e-6);
        }
    }

    fn walled_scene(dim: usize) -> Scene {
        let (min, max) = if dim == 2 {
            ("[-0.5, -0.5]", "[0.5, 0.5]")
        } else {
            ("[-0.5, -0.5, -0.5]", "[0.5, 0.5, 0.5]")
        };
        lone_robot_scene(dim, 1.0)
            .edit(|r| {
                r.arena = Some(crate::scene::RawArena {
                    kind: Some("box".into()),
                    min: Some(serde_min(min)),
                    max: Some(serde_min(max)),
                })
            })
            .unwrap()
    }

    fn serde_min(text: &str) -> Vec<f64> {
        serde_json::from_str(text).unwrap()
    }

    /// A robot pushed into a wall stops on it (rapier's contact, to within its softness), and
    /// the touch is one wall contact, not a robot contact.
    fn walls_hold<const D: usize>()
    where
        Dim<D>: Physics<D>,
    {
        let scene = walled_scene(D);
        let act = Actuator {
            mass: 1.0,
            max_force: None,
            max_speed: None,
        };
        let mut b = RapierBackend::<D>::new(&[Vector::<D>::zeros()], None, &scene, act);
        let push = Vector::<D>::from_fn(|i, _| if i == 0 { 5.0 } else { 0.0 });
        let (mut walls, mut contacts) = (0, 0);
        for _ in 0..300 {
            let r = b.step(&[push], &mut |_, _| {});
            walls += r.wall_contacts_started;
            contacts += r.contacts_started;
        }
        let x = b.positions()[0][0];
        assert!(x <= 0.45 + 1e-3 && x > 0.44, "{D}D: x = {x}");
        assert_eq!((walls, contacts), (1, 0), "{D}D");
    }

    #[test]
    fn walls_hold_a_pushed_robot() {
        walls_hold::<2>();
        walls_hold::<3>();
    }
}
