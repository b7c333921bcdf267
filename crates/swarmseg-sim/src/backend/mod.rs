//! The dynamics of docs/semantics.md §2.6–2.8: a backend owns the robots' positions and
//! velocities (and, for differential-drive robots, headings) and holds the controller's command
//! for one control period.
//!
//! * [`ideal`]: holonomic point robots, the exact double integrator;
//! * [`ideal_unicycle`]: differential-drive point robots, the exact unicycle ([`drive`]);
//! * [`rapier`]: rigid bodies with real contacts, holonomic or driven by wheels;
//! * [`arena`]: the walls both backends keep the robots inside;
//! * [`build`]: the backend a scene asks for.
//!
//! Time means the same on every backend (docs/semantics.md §1): `dt` is the control period, the controller
//! runs once per control step (in the run loop, not here), and its command `u_i` is held
//! (zero-order hold) for `dt`. `substeps` only refines how the backend integrates the plant
//! over `dt`: `h = dt / substeps`, the speed cap applied and the caller told after every
//! sub-step. A difference between backends is physics, never control rate.

pub mod arena;
pub mod drive;
pub mod ideal;
pub mod ideal_unicycle;
pub mod rapier;

use crate::scene::{BackendKind, DriveSpec, Scene};
use swarmseg_core::{Dim, Vector};

/// What a backend calls after every sub-step `k` (1-based, `k = substeps` last) with the
/// positions at that moment: the run loop checks for overlapping bodies there.
pub type SubstepFn<'a, const D: usize> = dyn FnMut(u32, &[Vector<D>]) + 'a;

/// What a backend saw during one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Largest `‖m·u‖` actually applied in the step (after `max_force`, computed in `f64`: never
    /// above `max_force`).
    pub max_applied: f64,
    /// Contact pairs that started touching in the step (rapier; 0 on `ideal`).
    pub contacts_started: usize,
    /// Contact pairs touching at the end of the step (rapier; 0 on `ideal`).
    pub contacts_active: usize,
    /// Largest contact force magnitude in the step, N (rapier).
    pub max_contact_force: f64,
    /// Total contact impulse of the step, N·s (rapier).
    pub contact_impulse: f64,
    /// Robot–wall touches that started in the step (docs/semantics.md §2.8).
    pub wall_contacts_started: usize,
    /// Robot–wall pairs touching at the end of the step.
    pub wall_contacts_active: usize,
    /// Total robot–wall contact impulse of the step, N·s (rapier): divided by `dt`, the mean
    /// force the walls took.
    pub wall_impulse: f64,
    /// Robots whose wheel speeds were scaled down this step (unicycles, §2.7 step 4).
    pub wheels_saturated: usize,
    /// The largest skid speed after any sub-step of the step, m/s (unicycles on rapier).
    pub max_skid_speed: f64,
    /// Sub-steps that fast bodies split into several rapier steps (rapier).
    pub split_steps: usize,
}

/// A source of dynamics for `D`-dimensional robots.
pub trait Backend<const D: usize>: Send {
    /// Positions at the current time.
    fn positions(&self) -> &[Vector<D>];
    /// Velocities at the current time (a unicycle's as the controller reads it, `v·a`).
    fn velocities(&self) -> &[Vector<D>];
    /// Headings at the current time (differential-drive robots; `None` for holonomic ones).
    fn headings(&self) -> Option<&[f64]> {
        None
    }
    /// Advances one control step of length `dt` holding the command `u` (one acceleration per
    /// robot; the backend applies the force `m·u_i` clamped at `max_force`), in `substeps`
    /// sub-steps with the speed cap after each, calling `after_substep` after each.
    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport;
    /// The backend's name in summaries.
    fn name(&self) -> &'static str;
    /// Time spent so far inside a physics engine's own step (rapier's; zero for `ideal`), so
    /// the benchmarks can split a control step into the engine's part and ours.
    fn physics_time(&self) -> std::time::Duration {
        std::time::Duration::ZERO
    }
    /// How many times the physics engine's broad phase was rebuilt so far (rapier's; zero for
    /// `ideal`), so the benchmarks can say whether a window of steps included one.
    fn broad_phase_rebuilds(&self) -> u64 {
        0
    }
}

/// Actuator limits shared by both backends (docs/semantics.md §5 `[robot]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    /// Robot mass `m`.
    pub mass: f64,
    /// `‖m·u‖ ≤ max_force`.
    pub max_force: Option<f64>,
    /// `‖v‖ ≤ max_speed`.
    pub max_speed: Option<f64>,
}

impl Actuator {
    /// The force `m·u`, clamped by norm to `max_force`, and its norm as reported in
    /// [`StepReport::max_applied`] (in `f64`; a clamped force reports exactly `max_force`, not
    /// the clamp's rounding above it).
    #[inline]
    pub fn force<const D: usize>(&self, u: &Vector<D>) -> (Vector<D>, f64) {
        let f = u * self.mass;
        let norm = f.norm();
        match self.max_force {
            Some(max) if norm > max => (f * (max / norm), max),
            _ => (f, norm),
        }
    }

    /// `v` capped by norm at `max_speed`.
    #[inline]
    pub fn cap_speed<const D: usize>(&self, v: Vector<D>) -> Vector<D> {
        match self.max_speed {
            Some(max) => swarmseg_core::controller::saturate(v, max),
            None => v,
        }
    }
}

/// The backend `scene` asks for, its robots at rest at `positions` (unicycles heading
/// `headings`, which they then require).
pub fn build<const D: usize>(
    scene: &Scene,
    positions: Vec<Vector<D>>,
    headings: Option<Vec<f64>>,
) -> Box<dyn Backend<D>>
where
    Dim<D>: rapier::Physics<D>,
{
    let robot = scene.robot();
    let actuator = Actuator {
        mass: robot.mass,
        max_force: robot.max_force,
        max_speed: robot.max_speed,
    };
    let (dt, substeps) = (scene.dt(), scene.substeps());
    match (scene.backend(), &robot.drive) {
        (BackendKind::Ideal, DriveSpec::Holonomic) => Box::new(
            ideal::IdealBackend::new(positions, dt, substeps, actuator).with_arena(scene.arena()),
        ),
        (BackendKind::Ideal, DriveSpec::Unicycle(u)) => {
            let headings = headings.expect("a unicycle scene's headings");
            Box::new(ideal_unicycle::IdealUnicycle::new(
                positions,
                &headings,
                dt,
                substeps,
                actuator,
                u.model,
                scene.arena(),
            ))
        }
        (BackendKind::Rapier, _) => Box::new(rapier::RapierBackend::new(
            &positions,
            headings.as_deref(),
            scene,
            actuator,
        )),
    }
}
