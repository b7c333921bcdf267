//! The `rapier` backend (SPEC §2 step 6): every robot is a dynamic rapier rigid body — a ball of
//! radius `R_b` and mass `m`, rotations locked, no gravity, no damping (the controller damps),
//! sleeping off, `restitution` and `friction` from `[physics]`. Contacts are real: bodies touch,
//! push and are pushed.
//!
//! Each control step: the controller's `u_i` is computed once (by the run loop) from the
//! positions and velocities rapier reports; the force `m·u_i` (clamped to `max_force`)
//! *replaces* the body's persistent user force and is held for the control period while rapier
//! takes `substeps` steps of `dt / substeps`, capping speed at `max_speed` after each. rapier works in `f32` (positions resolve to about `1e-7` of their
//! magnitude); values cross to the `f64` controller here and only here.

use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::scene::Scene;
use swarmseg_core::Vector;

mod world2 {
    use super::{Contacts, WorldParams};
    use rapier2d as rapier;
    include!("rapier_impl.rs");
}

mod world3 {
    use super::{Contacts, WorldParams};
    use rapier3d as rapier;
    include!("rapier_impl.rs");
}

/// Bodies and material of a rapier world.
pub(crate) struct WorldParams {
    h: f64,
    radius: f64,
    mass: f64,
    restitution: f64,
    friction: f64,
    solver_iterations: u32,
}

/// What one rapier step saw.
#[derive(Default)]
pub(crate) struct Contacts {
    started: usize,
    active: usize,
    max_force: f64,
    impulse: f64,
}

enum AnyWorld {
    D2(Box<world2::World>),
    D3(Box<world3::World>),
}

/// Robots as rapier rigid bodies.
pub struct RapierBackend<const D: usize> {
    world: AnyWorld,
    q: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    forces: Vec<Vector<D>>,
    substeps: u32,
    actuator: Actuator,
}

impl<const D: usize> RapierBackend<D> {
    /// Bodies at rest at `positions`, with the scene's robot and physics parameters.
    pub fn new(positions: &[Vector<D>], scene: &Scene, actuator: Actuator) -> Self {
        let params = WorldParams {
            h: scene.dt / scene.substeps as f64,
            radius: scene.robot.radius,
            mass: scene.robot.mass,
            restitution: scene.physics.restitution,
            friction: scene.physics.friction,
            solver_iterations: scene.physics.solver_iterations,
        };
        let slices = positions.iter().map(|p| p.as_slice());
        let world = match D {
            2 => AnyWorld::D2(Box::new(world2::World::new(slices, &params))),
            3 => AnyWorld::D3(Box::new(world3::World::new(slices, &params))),
            _ => unreachable!("swarmseg works in 2 or 3 dimensions"),
        };
        let n = positions.len();
        let mut backend = Self {
            world,
            q: positions.to_vec(),
            v: vec![Vector::<D>::zeros(); n],
            forces: vec![Vector::<D>::zeros(); n],
            substeps: scene.substeps,
            actuator,
        };
        backend.read_back();
        backend
    }

    /// Puts every body at `positions` with `velocities` (a teleport: contacts are found afresh
    /// at the next step). The benches use it to step the bare physics along another run's
    /// trajectory.
    pub fn set_state(&mut self, positions: &[Vector<D>], velocities: &[Vector<D>]) {
        let state = positions
            .iter()
            .zip(velocities)
            .map(|(q, v)| (q.as_slice(), v.as_slice()));
        match &mut self.world {
            AnyWorld::D2(w) => w.write(state),
            AnyWorld::D3(w) => w.write(state),
        }
        self.read_back();
    }

    fn read_back(&mut self) {
        let slots = self
            .q
            .iter_mut()
            .zip(self.v.iter_mut())
            .map(|(q, v)| (q.as_mut_slice(), v.as_mut_slice()));
        match &self.world {
            AnyWorld::D2(w) => w.read(slots),
            AnyWorld::D3(w) => w.read(slots),
        }
    }
}

impl<const D: usize> Backend<D> for RapierBackend<D> {
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.v
    }

    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        let mut report = StepReport::default();
        for (f, u) in self.forces.iter_mut().zip(u) {
            let (force, norm) = self.actuator.force(u);
            *f = force;
            report.max_applied = report.max_applied.max(norm);
        }
        let forces = self.forces.iter().map(|f| f.as_slice());
        match &mut self.world {
            AnyWorld::D2(w) => w.set_forces(forces),
            AnyWorld::D3(w) => w.set_forces(forces),
        }
        for k in 1..=self.substeps {
            let c = match &mut self.world {
                AnyWorld::D2(w) => w.step(),
                AnyWorld::D3(w) => w.step(),
            };
            if let Some(max) = self.actuator.max_speed {
                match &mut self.world {
                    AnyWorld::D2(w) => w.cap_speed(max),
                    AnyWorld::D3(w) => w.cap_speed(max),
                }
            }
            report.contacts_started += c.started;
            report.contacts_active = c.active;
            report.max_contact_force = report.max_contact_force.max(c.max_force);
            report.contact_impulse += c.impulse;
            self.read_back();
            after_substep(k, &self.q);
        }
        report
    }

    fn name(&self) -> &'static str {
        "rapier"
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
    fn constant_acceleration<const D: usize>() {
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
