//! The dynamics of SPEC §2 step 6: a backend owns the robots' positions and velocities and
//! applies the controller's accelerations for one control step.

pub mod ideal;
pub mod rapier;

use swarmseg_core::Vector;

/// The control callback a backend calls: given positions and velocities, write the
/// accelerations `u_i` the controller asks for.
pub type ControlFn<'a, const D: usize> =
    dyn FnMut(&[Vector<D>], &[Vector<D>], &mut [Vector<D>]) + 'a;

/// What a backend saw during one control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Largest `‖m·u‖` actually applied in the step (after `max_force`).
    pub max_applied: f64,
    /// Contact pairs that started touching in the step (rapier; 0 on `ideal`).
    pub contacts_started: usize,
    /// Contact pairs touching at the end of the step (rapier; 0 on `ideal`).
    pub contacts_active: usize,
    /// Largest contact force magnitude in the step, N (rapier).
    pub max_contact_force: f64,
    /// Total contact impulse of the step, N·s (rapier).
    pub contact_impulse: f64,
}

/// A source of dynamics for `D`-dimensional robots.
pub trait Backend<const D: usize>: Send {
    /// Positions at the current time.
    fn positions(&self) -> &[Vector<D>];
    /// Velocities at the current time.
    fn velocities(&self) -> &[Vector<D>];
    /// Advances one control step of length `dt`, calling `control` for the accelerations
    /// (once per sub-step on `ideal`, once per step on `rapier`).
    fn step(&mut self, control: &mut ControlFn<'_, D>) -> StepReport;
    /// The backend's name in summaries.
    fn name(&self) -> &'static str;
}

/// Actuator limits shared by both backends (SPEC §5 `[robot]`).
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
    /// The force `m·u`, clamped by norm to `max_force`.
    #[inline]
    pub fn force<const D: usize>(&self, u: &Vector<D>) -> Vector<D> {
        let f = u * self.mass;
        match self.max_force {
            Some(max) => swarmseg_core::controller::saturate(f, max),
            None => f,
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
