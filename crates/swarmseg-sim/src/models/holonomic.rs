//! Holonomic robots (docs/semantics.md §2.6): discs pushed by a force in any direction, the
//! paper's double integrator `q̇ = v, v̇ = u`. The command becomes the force `m·u` clamped at
//! `max_force`, held for the control period.
//!
//! * ideal: semi-implicit Euler per sub-step, `v ← cap(v + h·F/m); q ← q + h·v`; with
//!   `substeps = 1` the paper's discrete model;
//! * rapier: the force replaces the body's persistent force (rotations locked). Under
//!   `max_speed` a body whose held force would take it past the cap within a step is given the
//!   smaller force that brings it to the cap (as the ideal plant caps `v + h·u` before it moves
//!   a robot), and its speed is capped again after each step (contacts push too).

use super::{Actuator, Applied, BodyPose, DriveOverride, Reading, RigidBody, RigidDrive};
use super::{RobotModel, Saturation};
use crate::spec::arena::{Arena, WallMask};
use swarmseg_core::Vector;

/// The holonomic model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Holonomic {
    /// Mass and limits.
    pub actuator: Actuator,
}

/// What an ideal holonomic robot holds for the control step: the force `m·u`, clamped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Held<const D: usize> {
    /// The force, N.
    pub force: Vector<D>,
}

impl<const D: usize> RobotModel<D> for Holonomic {
    type State = Held<D>;
    type Rigid = Holonomic;

    const NAME: &'static str = "holonomic";
    const HEADED: bool = false;

    fn actuator(&self) -> &Actuator {
        &self.actuator
    }

    fn rest(&self, _: f64) -> Held<D> {
        Held {
            force: Vector::<D>::zeros(),
        }
    }

    fn heading(&self, _: &Held<D>) -> f64 {
        0.0
    }

    #[inline]
    fn command(&self, s: &mut Held<D>, u: &Vector<D>, _: f64, _: f64, _: DriveOverride) -> Applied {
        let (force, norm) = self.actuator.force(u);
        s.force = force;
        Applied {
            force: norm,
            ..Applied::default()
        }
    }

    #[inline]
    fn advance(
        &self,
        q: &mut Vector<D>,
        v: &mut Vector<D>,
        s: &mut Held<D>,
        h: f64,
        arena: Option<&Arena<D>>,
        _: bool,
    ) -> WallMask {
        let a = &self.actuator;
        *v = a.cap_speed(*v + s.force * (h / a.mass));
        *q += *v * h;
        arena.map_or(0, |arena| arena.confine(q, v))
    }

    fn rigid(&self, _: f64) -> Holonomic {
        *self
    }

    fn filter_distance(&self) -> Option<f64> {
        None
    }

    fn saturation(&self) -> Option<Saturation> {
        None
    }
}

/// A holonomic body's servo: the force held for the control step (`m·u_i`, clamped), and the
/// force it was last given (the held one, or less where the speed cap binds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pushed<const D: usize> {
    /// The held force, N.
    pub held: Vector<D>,
    /// The force last given, N.
    pub applied: Vector<D>,
}

impl<const D: usize> RigidDrive<D> for Holonomic {
    type Servo = Pushed<D>;
    const ROTATES: bool = false;

    fn start(&self, _: &BodyPose<D>) -> Pushed<D> {
        Pushed {
            held: Vector::<D>::zeros(),
            applied: Vector::<D>::zeros(),
        }
    }

    #[inline]
    fn command(
        &self,
        s: &mut Pushed<D>,
        u: &Vector<D>,
        _: f64,
        _: f64,
        _: DriveOverride,
    ) -> Applied {
        let (force, norm) = self.actuator.force(u);
        s.held = force;
        Applied {
            force: norm,
            ..Applied::default()
        }
    }

    /// The held force, or, where that would take the body past `max_speed` within the step,
    /// the force that brings it to the cap, `F' = m (cap(v + h F/m) − v) / h`. Capping only
    /// after rapier's step would let the held force move the body at the uncapped speed for
    /// the whole step: in the step bench's swarm (cap 0.5 m/s) robots moved 2.4–3.3 cm per
    /// 10 ms step, 5–6.6 times the cap. `|F'| ≤ |F|` (capping is the projection onto a ball,
    /// which `v` is in, and projections do not lengthen differences), so `max_force` still
    /// holds. The body is told only when its force changes (or at the step's first).
    #[inline]
    fn drive(
        &self,
        s: &mut Pushed<D>,
        v: &Vector<D>,
        body: &mut impl RigidBody<D>,
        part: f64,
        _: f64,
        first: bool,
    ) -> Vector<D> {
        let a = &self.actuator;
        let mut f = s.held;
        if let Some(max) = a.max_speed {
            let reached = v + f * (part / a.mass);
            if reached.norm() > max {
                f = (a.cap_speed(reached) - v) * (a.mass / part);
            }
        }
        if first || f != s.applied {
            body.set_force(&f);
            s.applied = f;
        }
        v + f * (part / a.mass)
    }

    #[inline]
    fn read(
        &self,
        _: &mut Pushed<D>,
        body: &mut impl RigidBody<D>,
        _: f64,
        cap: bool,
        _: bool,
    ) -> Reading<D> {
        let (q, v) = body.read_capped(self.actuator.max_speed.filter(|_| cap));
        Reading { q, v, skid: 0.0 }
    }

    fn heading(&self, _: &Pushed<D>) -> f64 {
        0.0
    }

    fn put_back(
        &self,
        _: &mut Pushed<D>,
        q: &mut Vector<D>,
        v: &mut Vector<D>,
        arena: &Arena<D>,
        body: &mut impl RigidBody<D>,
    ) {
        arena.confine(q, v);
        body.teleport(q, v);
    }
}
