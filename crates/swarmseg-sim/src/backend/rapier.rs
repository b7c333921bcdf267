//! The `rapier` backend (SPEC §2 step 6): every robot is a dynamic rapier rigid body — a ball of
//! radius `R_b` and mass `m`, rotations locked, no gravity, no damping (the controller damps),
//! sleeping off, `restitution` and `friction` from `[physics]`. Contacts are real: bodies touch,
//! push and are pushed.
//!
//! Each control step: the controller's `u_i` is computed once from the positions and velocities
//! rapier reports; the force `m·u_i` (clamped to `max_force`) *replaces* the body's persistent
//! user force; rapier then takes `substeps` steps of `dt / substeps`, capping speed at
//! `max_speed` after each. rapier works in `f32` (positions resolve to about `1e-7` of their
//! magnitude); values cross to the `f64` controller here and only here.

use super::{Actuator, Backend, ControlFn, StepReport};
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
    u: Vec<Vector<D>>,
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
            u: vec![Vector::<D>::zeros(); n],
            forces: vec![Vector::<D>::zeros(); n],
            substeps: scene.substeps,
            actuator,
        };
        backend.read_back();
        backend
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

    fn step(&mut self, control: &mut ControlFn<'_, D>) -> StepReport {
        control(&self.q, &self.v, &mut self.u);
        for (f, u) in self.forces.iter_mut().zip(&self.u) {
            *f = self.actuator.force(u);
        }
        let forces = self.forces.iter().map(|f| f.as_slice());
        let max_applied = match &mut self.world {
            AnyWorld::D2(w) => w.set_forces(forces),
            AnyWorld::D3(w) => w.set_forces(forces),
        };
        let mut report = StepReport {
            max_applied,
            ..Default::default()
        };
        for _ in 0..self.substeps {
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
        }
        self.read_back();
        report
    }

    fn name(&self) -> &'static str {
        "rapier"
    }
}
