//! The `ideal` backend: the paper's double integrator (eq. 1), `q̇ = v, v̇ = u`, with the command
//! held for the control period and integrated with semi-implicit Euler in `substeps` sub-steps,
//! `v ← v + h·u; q ← q + h·v`, `h = dt / substeps` (docs/semantics.md §2.6). With
//! `substeps = 1` this is the paper's discrete model. Robots are points: nothing stops two of
//! them overlapping except the controller. In an arena each sub-step ends by putting a robot
//! past a wall back on it ([`Arena::confine`], §2.8).

use super::arena::{Arena, WallTouches};
use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::threads::PARALLEL_MIN;
use rayon::prelude::*;
use swarmseg_core::Vector;

/// Point robots under the exact double integrator.
pub struct IdealBackend<const D: usize> {
    q: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    /// The held force `m·u_i` (clamped) of the current step.
    force: Vec<Vector<D>>,
    dt: f64,
    substeps: u32,
    actuator: Actuator,
    /// The walls, and the walls each robot touched at the last sub-step.
    arena: Option<Arena<D>>,
    walls: WallTouches,
}

impl<const D: usize> IdealBackend<D> {
    /// Robots at rest at `positions`.
    pub fn new(positions: Vec<Vector<D>>, dt: f64, substeps: u32, actuator: Actuator) -> Self {
        let n = positions.len();
        Self {
            q: positions,
            v: vec![Vector::<D>::zeros(); n],
            force: vec![Vector::<D>::zeros(); n],
            dt,
            substeps,
            actuator,
            arena: None,
            walls: WallTouches::new(0),
        }
    }

    /// The same robots inside `arena` (none: the open plane).
    pub fn with_arena(mut self, arena: Option<Arena<D>>) -> Self {
        self.walls = WallTouches::new(if arena.is_some() { self.q.len() } else { 0 });
        self.arena = arena;
        self
    }

    /// After a sub-step: robots past a wall put back on it, touches counted from their onsets.
    fn confine(&mut self, parallel: bool) -> usize {
        let Some(arena) = self.arena else { return 0 };
        let keep = |((q, v), last): ((&mut Vector<D>, &mut Vector<D>), &mut u8)| {
            WallTouches::update(last, arena.confine(q, v))
        };
        if parallel {
            self.q
                .par_iter_mut()
                .zip(self.v.par_iter_mut())
                .zip(self.walls.masks_mut().par_iter_mut())
                .with_min_len(4096)
                .map(keep)
                .sum()
        } else {
            let robots = self.q.iter_mut().zip(self.v.iter_mut());
            robots.zip(self.walls.masks_mut()).map(keep).sum()
        }
    }
}

impl<const D: usize> Backend<D> for IdealBackend<D> {
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.v
    }

    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        let h = self.dt / self.substeps as f64;
        let a = self.actuator;
        // Every robot's update reads only its own state: on rayon's threads for large swarms,
        // the same numbers bit for bit.
        let parallel = self.q.len() >= PARALLEL_MIN;
        let hold = |(f, u): (&mut Vector<D>, &Vector<D>)| {
            let (force, norm) = a.force(u);
            *f = force;
            norm
        };
        let max_applied = if parallel {
            self.force
                .par_iter_mut()
                .zip(u)
                .with_min_len(4096)
                .map(hold)
                .reduce(|| 0.0, f64::max)
        } else {
            self.force.iter_mut().zip(u).map(hold).fold(0.0, f64::max)
        };
        let advance = |((q, v), f): ((&mut Vector<D>, &mut Vector<D>), &Vector<D>)| {
            *v = a.cap_speed(*v + f * (h / a.mass));
            *q += *v * h;
        };
        let mut wall_contacts_started = 0;
        for k in 1..=self.substeps {
            if parallel {
                self.q
                    .par_iter_mut()
                    .zip(self.v.par_iter_mut())
                    .zip(self.force.par_iter())
                    .with_min_len(4096)
                    .for_each(advance);
            } else {
                let robots = self.q.iter_mut().zip(self.v.iter_mut()).zip(&self.force);
                robots.for_each(advance);
            }
            wall_contacts_started += self.confine(parallel);
            after_substep(k, &self.q);
        }
        StepReport {
            max_applied,
            wall_contacts_started,
            wall_contacts_active: self.walls.active(),
            ..Default::default()
        }
    }

    fn name(&self) -> &'static str {
        "ideal"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_semi_implicit_euler() {
        let act = Actuator {
            mass: 2.0,
            max_force: None,
            max_speed: None,
        };
        let mut b = IdealBackend::<2>::new(vec![Vector::<2>::zeros()], 0.1, 2, act);
        let mut seen = Vec::new();
        let r = b.step(&[Vector::<2>::new(1.0, 0.0)], &mut |k, q| {
            seen.push((k, q[0].x))
        });
        // The command is held over both sub-steps of h = 0.05: v = 0.05, q = 0.0025; then
        // v = 0.1, q = 0.0025 + 0.005. The caller sees the position after each sub-step.
        assert!((b.velocities()[0].x - 0.1).abs() < 1e-15);
        assert!((b.positions()[0].x - 0.0075).abs() < 1e-15);
        assert_eq!(seen.len(), 2);
        assert_eq!(seen[0].0, 1);
        assert!((seen[0].1 - 0.0025).abs() < 1e-15);
        assert!((r.max_applied - 2.0).abs() < 1e-15);
    }

    #[test]
    fn force_and_speed_limits() {
        let act = Actuator {
            mass: 1.0,
            max_force: Some(0.5),
            max_speed: Some(0.02),
        };
        let mut b = IdealBackend::<3>::new(vec![Vector::<3>::zeros()], 0.01, 3, act);
        for _ in 0..100 {
            let r = b.step(&[Vector::<3>::new(30.0, 40.0, 0.0)], &mut |_, _| {});
            assert!(r.max_applied <= 0.5, "{}", r.max_applied);
            assert!(b.velocities()[0].norm() <= 0.02 + 1e-12);
        }
    }
}
