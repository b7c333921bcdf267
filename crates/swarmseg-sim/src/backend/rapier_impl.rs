// Shared by the 2D and 3D rapier worlds in `rapier.rs`: `rapier` is rapier2d or rapier3d.
use rapier::prelude::{
    ColliderBuilder, IntegrationParameters, PhysicsWorld, RigidBodyBuilder, RigidBodyHandle,
    Vector as RVec,
};
use std::collections::HashSet;

const DIM: usize = rapier::math::DIM;

fn to_rapier(p: &[f64]) -> RVec {
    let mut a = [0f32; DIM];
    for k in 0..DIM {
        a[k] = p[k] as f32;
    }
    RVec::from_slice(&a)
}

fn from_rapier(v: RVec, out: &mut [f64]) {
    let a = v.to_array();
    for k in 0..DIM {
        out[k] = a[k] as f64;
    }
}

/// One rapier world of ball robots.
pub(crate) struct World {
    world: PhysicsWorld,
    bodies: Vec<RigidBodyHandle>,
    touching: HashSet<(u32, u32)>,
    scratch: HashSet<(u32, u32)>,
    h: f64,
    touch_tolerance: f64,
}

impl World {
    pub(crate) fn new<'a>(positions: impl Iterator<Item = &'a [f64]>, params: &WorldParams) -> Self {
        let mut world = PhysicsWorld {
            gravity: RVec::ZERO,
            integration_parameters: IntegrationParameters {
                dt: params.h as f32,
                num_solver_iterations: params.solver_iterations as usize,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut bodies = Vec::new();
        for (i, p) in positions.enumerate() {
            let body = RigidBodyBuilder::dynamic()
                .translation(to_rapier(p))
                .lock_rotations()
                .linear_damping(0.0)
                .angular_damping(0.0)
                .can_sleep(false);
            let collider = ColliderBuilder::ball(params.radius as f32)
                .mass(params.mass as f32)
                .restitution(params.restitution as f32)
                .friction(params.friction as f32)
                .user_data(i as u128);
            let (handle, _) = world.insert(body, collider);
            bodies.push(handle);
        }
        Self {
            world,
            bodies,
            touching: HashSet::new(),
            scratch: HashSet::new(),
            h: params.h,
            touch_tolerance: 1e-3 * params.radius,
        }
    }

    /// Replaces (does not add to) each body's persistent user force.
    pub(crate) fn set_forces<'a>(&mut self, forces: impl Iterator<Item = &'a [f64]>) {
        for (h, f) in self.bodies.iter().zip(forces) {
            let body = &mut self.world.bodies[*h];
            body.reset_forces(false);
            body.add_force(to_rapier(f), true);
        }
    }

    /// Caps every body's speed at `max`.
    pub(crate) fn cap_speed(&mut self, max: f64) {
        for h in &self.bodies {
            let body = &mut self.world.bodies[*h];
            let v = body.linvel();
            let speed = v.length() as f64;
            if speed > max {
                body.set_linvel(v * (max / speed) as f32, true);
            }
        }
    }

    /// One rapier step of `h`, then the contact bookkeeping.
    pub(crate) fn step(&mut self) -> Contacts {
        self.world.step();
        let mut c = Contacts::default();
        self.scratch.clear();
        for pair in self.world.narrow_phase.contact_pairs() {
            // Touching: the solver pushed the pair apart this step, or a contact point is at
            // (or within a hair of) zero distance. rapier rests bodies a few µm apart.
            let impulse = pair.total_impulse_magnitude() as f64;
            let touching = impulse > 0.0
                || pair.manifolds().iter().any(|m| m.points.iter().any(|p| (p.dist as f64) <= self.touch_tolerance));
            c.impulse += impulse;
            c.max_force = c.max_force.max(impulse / self.h);
            if touching {
                let a = self.world.colliders[pair.collider1].user_data as u32;
                let b = self.world.colliders[pair.collider2].user_data as u32;
                let key = if a < b { (a, b) } else { (b, a) };
                self.scratch.insert(key);
                if !self.touching.contains(&key) {
                    c.started += 1;
                }
            }
        }
        c.active = self.scratch.len();
        std::mem::swap(&mut self.touching, &mut self.scratch);
        c
    }

    /// Moves every body to a given position and velocity (teleport).
    pub(crate) fn write<'a>(&mut self, state: impl Iterator<Item = (&'a [f64], &'a [f64])>) {
        for (h, (q, v)) in self.bodies.iter().zip(state) {
            let body = &mut self.world.bodies[*h];
            body.set_translation(to_rapier(q), true);
            body.set_linvel(to_rapier(v), true);
        }
    }

    /// Reads positions and velocities back.
    pub(crate) fn read<'a>(&self, mut out: impl Iterator<Item = (&'a mut [f64], &'a mut [f64])>) {
        for h in &self.bodies {
            let (q, v) = out.next().expect("one slot per body");
            let body = &self.world.bodies[*h];
            from_rapier(body.translation(), q);
            from_rapier(body.linvel(), v);
        }
    }
}
