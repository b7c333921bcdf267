//! The `rapier` backend (SPEC §2 step 6): every robot is a dynamic rapier rigid body — a ball of
//! radius `R_b` and mass `m`, rotations locked, no gravity, no damping (the controller damps),
//! sleeping off, `restitution` and `friction` from `[physics]`. Contacts are real: bodies touch,
//! push and are pushed.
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
//! | `prediction_distance`, solver iterations 1–4 | within noise at 10⁴ | rapier's defaults (4 iterations) |
//! | CCD off world-wide (`max_ccd_substeps = 0`): rapier 0.36's default (`1`) sweeps every fast dynamic body against the fixed colliders, and a swarm has none | CCD's frames were 7.3% (2D, 10⁴) and 8.1% (3D, 10⁵) of the samples in the backend's step, now none (`perf record` of `swarmseg bench step --only rapier-step`, before and after); the same summaries, contacts included | yes |
//! | the speed cap reads each body through `Index`, and takes `IndexMut` (which marks the body modified for rapier's next step) only to cap it | `IndexMut` on the bodies 4.4% → 3.2% (2D, 10⁴) and 6.4% → 3.9% (3D, 10⁵) of the backend's step, same profiles | yes |
//! | after each rapier step, each body visited once (its speed capped and its state read together, where a capping pass and a reading pass visited every body twice), and the robots of a contact pair read from the collider handles (robot `i`'s collider is the world's `i`-th, asserted when it is added) instead of the colliders' `user_data` | the backend's own frames (`RapierBackend::step`, the body and collider lookups, the cap, reads and forces) 8.6% → 6.2% of the rapier step's samples (2D, 10⁵), 7.3% → 6.5% (3D, 10⁴; `perf record` of `swarmseg bench step --only rapier-step`, before and after); the same summaries | yes |
//! | contact stiffness (`contact_natural_frequency` 30, 120, 480 Hz) | no consistent effect on `max_penetration` (N = 100 and 1,000 under the unsaturated collision potential: 0.065–0.088 m at every setting) | rapier's default, 30 Hz |
//!
//! Penetration: with actuators saturated (`scenes/saturated-contact.toml`, forces ≤ 0.4 N) the
//! bodies stay apart to under 1% of `R_b`. Under the collision potential's unclamped kN-scale
//! forces rapier cannot hold 5% of `R_b` at any stiffness tried: the force is held for a whole
//! control period, so a pair closes faster than a soft contact can push back within one
//! step; clamping `max_force` (the study in docs/contact-scale.md) is what keeps them apart.

use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::scene::Scene;
use swarmseg_core::{Dim, Vector};
use swarmseg_geometry::Space;

/// What differs between rapier2d and rapier3d, hung on [`Dim<D>`]: the world and body types and
/// the handful of calls the backend makes. Every method is a thin delegation; the backend
/// ([`RapierBackend`]) is written once over them. Implemented for `Dim<2>` and `Dim<3>` by one
/// macro (`rapier_physics!`), the crates' APIs being the same but for their paths.
pub trait Physics<const D: usize>: Space<D> {
    /// rapier's `PhysicsWorld`.
    type World: Send;
    /// rapier's `RigidBodyHandle`.
    type Body: Copy + Send;

    /// An empty world without gravity stepping `h` seconds (see [`WorldSettings`]).
    fn world(h: f64, settings: &WorldSettings) -> Self::World;
    /// Inserts robot `index`: a dynamic ball at `at`, rotations locked, no damping, never
    /// sleeping. Robots are added in order, so its collider is the world's `index`-th
    /// (asserted): [`Physics::contact_pairs`] reads the robots from the collider handles.
    fn add_ball(world: &mut Self::World, at: &Vector<D>, ball: &Ball, index: u32) -> Self::Body;
    /// Replaces (does not add to) the body's persistent user force.
    fn set_force(world: &mut Self::World, body: Self::Body, force: &Vector<D>);
    /// The body's position and velocity, its speed first capped at `max` (if any): one visit
    /// of the body (`RapierBackend::read_back`).
    fn read_capped(
        world: &mut Self::World,
        body: Self::Body,
        max: Option<f64>,
    ) -> (Vector<D>, Vector<D>);
    /// One rapier step.
    fn step(world: &mut Self::World);
    /// Calls `f(i, j, impulse, closest)` for every narrow-phase contact pair: the robots'
    /// indices, the pair's total impulse this step and its closest contact-point distance
    /// (`∞` without points).
    fn contact_pairs(world: &Self::World, f: &mut impl FnMut(u32, u32, f64, f64));
    /// Puts the body at `q` with velocity `v`.
    fn teleport(world: &mut Self::World, body: Self::Body, q: &Vector<D>, v: &Vector<D>);

    /// Starts rapier's broad phase afresh: its BVH is built anew at the next step (every
    /// collider marked moved, so none is left out).
    fn rebuild_broad_phase(world: &mut Self::World, bodies: &[Self::Body]);

    /// rapier's `ColliderHandle`.
    type Collider: Copy;
    /// Inserts a standalone ball collider (no body) of `radius` at `at`: rapier as a pure
    /// collision world (the `rapier` neighbour-search method of the benchmarks).
    fn add_collider(world: &mut Self::World, at: &Vector<D>, radius: f64) -> Self::Collider;
    /// Moves a standalone collider.
    fn move_collider(world: &mut Self::World, collider: Self::Collider, at: &Vector<D>);
    /// Updates the broad-phase BVH for `colliders`, as a physics step would.
    fn update_broad_phase(world: &mut Self::World, colliders: &[Self::Collider]);
    /// Calls `f(k)` for every collider (`k`: its insertion index) that a ball of `radius` at
    /// `at` intersects, through the broad phase's query pipeline.
    fn intersect_ball(world: &Self::World, at: &Vector<D>, radius: f64, f: &mut impl FnMut(usize));
}

/// How a rapier world solves (the `[physics]` table, and the choices of the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorldSettings {
    /// rapier's solver iterations per step.
    pub solver_iterations: u32,
    /// The natural frequency of the soft contacts, Hz.
    pub contact_frequency: f64,
}

/// A robot's body and material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ball {
    /// `R_b`.
    pub radius: f64,
    /// `m`.
    pub mass: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Coefficient of friction.
    pub friction: f64,
}

macro_rules! rapier_physics {
    ($rapier:ident, $d:literal) => {
        impl Physics<$d> for Dim<$d> {
            type World = $rapier::prelude::PhysicsWorld;
            type Body = $rapier::prelude::RigidBodyHandle;

            fn world(h: f64, settings: &WorldSettings) -> Self::World {
                use $rapier::prelude::*;
                let mut p = IntegrationParameters {
                    dt: h as f32,
                    num_solver_iterations: settings.solver_iterations as usize,
                    // CCD off world-wide: rapier's default sweeps every fast dynamic body
                    // against the fixed colliders, and a swarm has none (module docs).
                    max_ccd_substeps: 0,
                    ..Default::default()
                };
                p.contact_softness.natural_frequency = settings.contact_frequency as f32;
                PhysicsWorld {
                    gravity: Vector::ZERO,
                    integration_parameters: p,
                    ..Default::default()
                }
            }
            fn add_ball(
                world: &mut Self::World,
                at: &Vector<$d>,
                ball: &Ball,
                index: u32,
            ) -> Self::Body {
                use $rapier::prelude::*;
                let body = RigidBodyBuilder::dynamic()
                    .translation(to_rapier!($rapier, at))
                    .lock_rotations()
                    .linear_damping(0.0)
                    .angular_damping(0.0)
                    .can_sleep(false);
                let collider = ColliderBuilder::ball(ball.radius as f32)
                    .mass(ball.mass as f32)
                    .restitution(ball.restitution as f32)
                    .friction(ball.friction as f32);
                let (body, collider) = world.insert(body, collider);
                // Robot `i`'s collider is the `i`-th of the world's: `contact_pairs` reads the
                // robots from the handles, without a visit to the colliders.
                assert_eq!(
                    collider.into_raw_parts().0,
                    index,
                    "colliders in robot order"
                );
                body
            }
            fn set_force(world: &mut Self::World, body: Self::Body, force: &Vector<$d>) {
                let b = &mut world.bodies[body];
                b.reset_forces(false);
                b.add_force(to_rapier!($rapier, force), true);
            }
            fn read_capped(
                world: &mut Self::World,
                body: Self::Body,
                max: Option<f64>,
            ) -> (Vector<$d>, Vector<$d>) {
                // Read through `Index`: `IndexMut` marks the body modified for rapier's next
                // step, which only a body over the cap is.
                let b = &world.bodies[body];
                let (q, mut v) = (b.translation().to_array(), b.linvel());
                if let Some(max) = max {
                    let speed = v.length() as f64;
                    if speed > max {
                        v *= (max / speed) as f32;
                        world.bodies[body].set_linvel(v, true);
                    }
                }
                let v = v.to_array();
                (
                    Vector::<$d>::from_fn(|k, _| q[k] as f64),
                    Vector::<$d>::from_fn(|k, _| v[k] as f64),
                )
            }
            fn step(world: &mut Self::World) {
                world.step();
            }
            fn contact_pairs(world: &Self::World, f: &mut impl FnMut(u32, u32, f64, f64)) {
                for pair in world.narrow_phase.contact_pairs() {
                    let closest = pair
                        .manifolds()
                        .iter()
                        .flat_map(|m| m.points.iter().map(|p| p.dist as f64))
                        .fold(f64::INFINITY, f64::min);
                    // The `i`-th collider is robot `i`'s (`add_ball`).
                    let a = pair.collider1.into_raw_parts().0;
                    let b = pair.collider2.into_raw_parts().0;
                    f(a, b, pair.total_impulse_magnitude() as f64, closest);
                }
            }
            fn teleport(world: &mut Self::World, body: Self::Body, q: &Vector<$d>, v: &Vector<$d>) {
                let b = &mut world.bodies[body];
                b.set_translation(to_rapier!($rapier, q), true);
                b.set_linvel(to_rapier!($rapier, v), true);
            }

            fn rebuild_broad_phase(world: &mut Self::World, bodies: &[Self::Body]) {
                world.broad_phase = $rapier::prelude::BroadPhaseBvh::new();
                for &b in bodies {
                    let body = &mut world.bodies[b];
                    let t = body.translation();
                    body.set_translation(t, false);
                }
            }

            type Collider = $rapier::prelude::ColliderHandle;
            fn add_collider(
                world: &mut Self::World,
                at: &Vector<$d>,
                radius: f64,
            ) -> Self::Collider {
                let co = $rapier::prelude::ColliderBuilder::ball(radius as f32)
                    .translation(to_rapier!($rapier, at));
                world.insert_collider(co, None)
            }
            fn move_collider(world: &mut Self::World, collider: Self::Collider, at: &Vector<$d>) {
                world.colliders[collider].set_translation(to_rapier!($rapier, at));
            }
            fn update_broad_phase(world: &mut Self::World, colliders: &[Self::Collider]) {
                let mut events = Vec::new();
                world.broad_phase.update(
                    &world.integration_parameters,
                    &world.colliders,
                    &world.bodies,
                    colliders,
                    &[],
                    &mut events,
                );
            }
            fn intersect_ball(
                world: &Self::World,
                at: &Vector<$d>,
                radius: f64,
                f: &mut impl FnMut(usize),
            ) {
                use $rapier::prelude::*;
                let query = world.broad_phase.as_query_pipeline(
                    world.narrow_phase.query_dispatcher(),
                    &world.bodies,
                    &world.colliders,
                    QueryFilter::default(),
                );
                let ball = $rapier::parry::shape::Ball::new(radius as f32);
                let pose = $rapier::math::Pose::from_translation(to_rapier!($rapier, at));
                for (h, _) in query.intersect_shape(pose, &ball) {
                    f(h.into_raw_parts().0 as usize);
                }
            }
        }
    };
}

/// A `Vector<D>` in `f64` as rapier's `f32` vector.
macro_rules! to_rapier {
    ($rapier:ident, $v:expr) => {
        $rapier::prelude::Vector::from_slice(&$v.map(|x| x as f32).as_slice())
    };
}

rapier_physics!(rapier2d, 2);
rapier_physics!(rapier3d, 3);

/// rapier's broad phase is rebuilt once the bodies have moved this many body radii on average
/// since it was last built (module docs: measured).
pub const BROAD_PHASE_DRIFT_RADII: f64 = 10.0;

/// Robots as rapier rigid bodies.
pub struct RapierBackend<const D: usize>
where
    Dim<D>: Physics<D>,
{
    world: <Dim<D> as Physics<D>>::World,
    bodies: Vec<<Dim<D> as Physics<D>>::Body>,
    q: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    /// The force held for the control step (`m·u_i`, clamped at `max_force`), and the force
    /// each body was last given (the held one, or less where the speed cap binds).
    forces: Vec<Vector<D>>,
    applied: Vec<Vector<D>>,
    substeps: u32,
    h: f64,
    actuator: Actuator,
    /// Contact pairs touching after the last rapier step (sorted), and this step's.
    touching: Vec<(u32, u32)>,
    scratch: Vec<(u32, u32)>,
    /// Time spent inside rapier's own step (for the benchmarks' split).
    physics_time: std::time::Duration,
    /// rapier rests bodies a few µm apart: a contact point this close counts as touching.
    touch_tolerance: f64,
    /// Positions when rapier's broad phase was last built, and the mean drift that rebuilds it.
    built_at: Vec<Vector<D>>,
    rebuild_drift: f64,
}

impl<const D: usize> RapierBackend<D>
where
    Dim<D>: Physics<D>,
{
    /// Bodies at rest at `positions`, with the scene's robot and physics parameters.
    pub fn new(positions: &[Vector<D>], scene: &Scene, actuator: Actuator) -> Self {
        let h = scene.dt() / scene.substeps() as f64;
        let settings = WorldSettings {
            solver_iterations: scene.physics().solver_iterations,
            contact_frequency: scene.physics().contact_frequency,
        };
        let mut world = <Dim<D>>::world(h, &settings);
        let ball = Ball {
            radius: scene.robot().radius,
            mass: scene.robot().mass,
            restitution: scene.physics().restitution,
            friction: scene.physics().friction,
        };
        let bodies = positions
            .iter()
            .enumerate()
            .map(|(i, p)| <Dim<D>>::add_ball(&mut world, p, &ball, i as u32))
            .collect();
        let n = positions.len();
        let mut backend = Self {
            world,
            bodies,
            q: positions.to_vec(),
            v: vec![Vector::<D>::zeros(); n],
            forces: vec![Vector::<D>::zeros(); n],
            applied: vec![Vector::<D>::zeros(); n],
            substeps: scene.substeps(),
            h,
            actuator,
            touching: Vec::new(),
            scratch: Vec::new(),
            physics_time: std::time::Duration::ZERO,
            touch_tolerance: 1e-3 * ball.radius,
            built_at: positions.to_vec(),
            rebuild_drift: BROAD_PHASE_DRIFT_RADII * ball.radius,
        };
        backend.read_back(None);
        backend
    }

    /// Puts every body at `positions` with `velocities` (a teleport: contacts are found afresh
    /// at the next step). The benches use it to step the bare physics along another run's
    /// trajectory.
    pub fn set_state(&mut self, positions: &[Vector<D>], velocities: &[Vector<D>]) {
        for ((b, q), v) in self.bodies.iter().zip(positions).zip(velocities) {
            <Dim<D>>::teleport(&mut self.world, *b, q, v);
        }
        self.read_back(None);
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
        }
    }

    /// Gives each body its force for the next rapier step (every body at the first sub-step,
    /// afterwards only those whose force changes): the held force, or, where that would take
    /// the body past `max_speed` within the step, the force that brings it to the cap,
    /// `F' = m (cap(v + h F/m) − v) / h` — as the ideal backend caps `v + h u` *before* moving
    /// the robot (SPEC §2.6). Capping only after rapier's step would let the held force move
    /// the body at the uncapped speed for the whole step: in the step bench's swarm (cap
    /// 0.5 m/s) robots moved 2.4–3.3 cm per 10 ms step, 5–6.6 times the cap. `|F'| ≤ |F|`
    /// (capping is the projection onto a ball, which `v` is in, and projections do not
    /// lengthen differences), so `max_force` still holds. Contacts may push a body past the
    /// cap within the step; its speed is capped again after it.
    fn apply_forces(&mut self, first: bool) {
        let (h, a) = (self.h, self.actuator);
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
            if first || f != *applied {
                <Dim<D>>::set_force(&mut self.world, *b, &f);
                *applied = f;
            }
        }
    }

    /// Reads every body's position and velocity, its speed first capped at `max` (if any):
    /// one visit of each body.
    fn read_back(&mut self, max: Option<f64>) {
        for ((b, q), v) in self.bodies.iter().zip(&mut self.q).zip(&mut self.v) {
            (*q, *v) = <Dim<D>>::read_capped(&mut self.world, *b, max);
        }
    }

    /// One rapier step of `h`, then the contact bookkeeping into `report`: the touching pairs
    /// collected and sorted, onsets found against the previous step's by binary search (no
    /// hashing).
    fn rapier_step(&mut self, report: &mut StepReport) {
        let start = std::time::Instant::now();
        <Dim<D>>::step(&mut self.world);
        self.physics_time += start.elapsed();
        self.scratch.clear();
        let (h, tol) = (self.h, self.touch_tolerance);
        let scratch = &mut self.scratch;
        <Dim<D>>::contact_pairs(&self.world, &mut |a, b, impulse, closest| {
            // Touching: the solver pushed the pair apart this step, or a contact point is at
            // (or within a hair of) zero distance.
            report.contact_impulse += impulse;
            report.max_contact_force = report.max_contact_force.max(impulse / h);
            if impulse > 0.0 || closest <= tol {
                scratch.push((a.min(b), a.max(b)));
            }
        });
        self.scratch.sort_unstable();
        report.contacts_started += self
            .scratch
            .iter()
            .filter(|p| self.touching.binary_search(p).is_err())
            .count();
        report.contacts_active = self.scratch.len();
        std::mem::swap(&mut self.touching, &mut self.scratch);
    }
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

    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        self.maybe_rebuild_broad_phase();
        let mut report = StepReport::default();
        for (f, u) in self.forces.iter_mut().zip(u) {
            let (force, norm) = self.actuator.force(u);
            *f = force;
            report.max_applied = report.max_applied.max(norm);
        }
        for k in 1..=self.substeps {
            self.apply_forces(k == 1);
            self.rapier_step(&mut report);
            self.read_back(self.actuator.max_speed);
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
        let mut b = RapierBackend::<D>::new(&[Vector::<D>::zeros()], &scene, act);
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
        let mut rapier = RapierBackend::<D>::new(&[Vector::<D>::zeros()], &scene, act);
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
        let mut b = RapierBackend::<2>::new(&[Vector::<2>::zeros()], &scene, act);
        for _ in 0..20 {
            let r = b.step(&[Vector::<2>::new(30.0, 40.0)], &mut |_, _| {});
            // Reported in f64: exactly the limit, never its f32 rounding (0.30000001192…).
            assert_eq!(r.max_applied, 0.3);
            assert!(b.velocities()[0].norm() <= 0.002 + 1e-6);
        }
    }
}
