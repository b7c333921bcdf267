//! The `ideal` backend for differential-drive robots (docs/semantics.md §2.7): the kinematic
//! unicycle, integrated exactly. Each control step the held acceleration command becomes a
//! velocity command, then `(v*, ω*)`, then clamped wheel speeds ([`super::drive`]); the pose
//! then follows the exact arc of the clamped `(v, ω)` over each sub-step. Robots are points
//! with a heading: nothing but the controller and the walls keeps them apart.

use super::arena::{Arena, WallTouches};
use super::drive::{arc_step, lift, planar, Heading, Turn, Unicycle};
use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::threads::PARALLEL_MIN;
use rayon::prelude::*;
use swarmseg_core::Vector;

/// One robot's drive state: heading, and the `(v, ω)` held this control step with its turn
/// per sub-step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Heading.
    pub head: Heading,
    /// Forward speed `v`, m/s.
    pub v: f64,
    /// Yaw rate `ω`, rad/s.
    pub omega: f64,
    /// `Turn::new(ω, h)`.
    pub turn: Turn,
}

/// Point unicycles under the exact arc.
pub struct IdealUnicycle<const D: usize> {
    q: Vec<Vector<D>>,
    pose: Vec<Pose>,
    /// `v·a`, what the controller reads as a robot's velocity.
    vel: Vec<Vector<D>>,
    headings: Vec<f64>,
    dt: f64,
    substeps: u32,
    actuator: Actuator,
    model: Unicycle,
    arena: Option<Arena<D>>,
    walls: WallTouches,
}

impl<const D: usize> IdealUnicycle<D> {
    /// Robots at rest at `positions`, heading `headings`.
    pub fn new(
        positions: Vec<Vector<D>>,
        headings: &[f64],
        dt: f64,
        substeps: u32,
        actuator: Actuator,
        model: Unicycle,
        arena: Option<Arena<D>>,
    ) -> Self {
        let n = positions.len();
        Self {
            q: positions,
            pose: headings
                .iter()
                .map(|&theta| Pose {
                    head: Heading::new(theta),
                    v: 0.0,
                    omega: 0.0,
                    turn: Turn::default(),
                })
                .collect(),
            vel: vec![Vector::<D>::zeros(); n],
            headings: headings.to_vec(),
            dt,
            substeps,
            actuator,
            model,
            arena,
            walls: WallTouches::new(n),
        }
    }
}

/// One robot's part of a sub-step: its position, drive state, velocity and heading as
/// reported, walls touched, and command.
type Robot<'a, const D: usize> = (
    (
        (
            (&'a mut Vector<D>, &'a mut Pose),
            (&'a mut Vector<D>, &'a mut f64),
        ),
        &'a mut u8,
    ),
    &'a Vector<D>,
);

/// What robots did in a sub-step: the largest `‖m·u‖` applied, how many saturated a wheel,
/// how many wall touches started.
#[derive(Clone, Copy, Debug, Default)]
struct Tally {
    max_applied: f64,
    saturated: usize,
    walls: usize,
}

impl Tally {
    fn join(self, other: Self) -> Self {
        Self {
            max_applied: self.max_applied.max(other.max_applied),
            saturated: self.saturated + other.saturated,
            walls: self.walls + other.walls,
        }
    }
}

impl<const D: usize> Backend<D> for IdealUnicycle<D> {
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.vel
    }

    fn headings(&self) -> Option<&[f64]> {
        Some(&self.headings)
    }

    fn step(&mut self, u: &[Vector<D>], after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        let h = self.dt / self.substeps as f64;
        let (a, model, dt, arena) = (self.actuator, self.model, self.dt, self.arena);
        // On rayon's threads from `PARALLEL_MIN` robots on, as the other per-robot loops. A
        // lower threshold for these heavier robots (an `atan2`, a turn and an arc, ~50 ns a
        // robot against ~5 for a holonomic one) made this backend's step of 10⁴ robots 1.6×
        // faster alone (0.49 → 0.31 ms) but the whole control step slower (docs/benchmarks.md).
        let parallel = self.q.len() >= PARALLEL_MIN;
        let substeps = self.substeps;
        // One pass over the robots a sub-step, each robot on its own: the command at the first
        // (steps 1–4 of §2.7), the arc and the walls (step 5), the velocity the controller
        // reads and the heading at the last.
        let robot = |k: u32| {
            move |((((q, p), (vel, heading)), last), u): Robot<'_, D>| -> Tally {
                let mut tally = Tally::default();
                if k == 1 {
                    let (force, norm) = a.force(u);
                    let accel = planar(&(force / a.mass));
                    let w = model.command(p.head.a, p.v, accel, dt, a.max_speed);
                    (p.v, p.omega, p.turn) = (w.v, w.omega, Turn::new(w.omega, h));
                    tally.max_applied = norm;
                    tally.saturated = usize::from(w.saturated);
                }
                let (end, head) = arc_step(planar(q), &p.head, p.v, p.omega, &p.turn, h);
                *q = lift(end);
                p.head = head;
                if let Some(arena) = &arena {
                    // The walls take the speed into them away; the heading stays.
                    let dir = head.a;
                    let mut w = lift::<D>([p.v * dir[0], p.v * dir[1]]);
                    let touching = arena.confine(q, &mut w);
                    if touching != 0 {
                        p.v = dir[0] * w[0] + dir[1] * w[1];
                    }
                    tally.walls = WallTouches::update(last, touching);
                }
                if k == substeps {
                    p.head = p.head.renormalized();
                    let dir = p.head.a;
                    *vel = lift([p.v * dir[0], p.v * dir[1]]);
                    *heading = p.head.theta;
                }
                tally
            }
        };
        let mut total = Tally::default();
        // One mask a robot, walls or not (without walls it is never set).
        let masks = self.walls.masks_mut();
        for k in 1..=substeps {
            let tally = if parallel {
                self.q
                    .par_iter_mut()
                    .zip(self.pose.par_iter_mut())
                    .zip(self.vel.par_iter_mut().zip(self.headings.par_iter_mut()))
                    .zip(masks.par_iter_mut())
                    .zip(u.par_iter())
                    .with_min_len(4096)
                    .map(robot(k))
                    .reduce(Tally::default, Tally::join)
            } else {
                self.q
                    .iter_mut()
                    .zip(self.pose.iter_mut())
                    .zip(self.vel.iter_mut().zip(self.headings.iter_mut()))
                    .zip(masks.iter_mut())
                    .zip(u)
                    .map(robot(k))
                    .fold(Tally::default(), Tally::join)
            };
            total = total.join(tally);
            after_substep(k, &self.q);
        }
        let (max_applied, saturated, wall_contacts_started) =
            (total.max_applied, total.saturated, total.walls);
        StepReport {
            max_applied,
            wheels_saturated: saturated,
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
    use super::super::drive::Mapping;
    use super::*;

    fn gritsbot() -> Unicycle {
        Unicycle {
            wheel_radius: 0.016,
            axle_length: 0.105,
            max_wheel_speed: 12.5,
            mapping: Mapping::Robotarium {
                angular_gain: std::f64::consts::PI,
            },
            traction: 0.8,
        }
    }

    const FREE: Actuator = Actuator {
        mass: 1.0,
        max_force: None,
        max_speed: None,
    };

    /// A robot commanded along its heading accelerates as the double integrator's velocity
    /// command says (`ṽ = v + dt·u`), in a straight line, until its wheels saturate at 0.2 m/s.
    #[test]
    fn straight_ahead_until_the_wheels_saturate() {
        let theta: f64 = 0.4;
        let mut b = IdealUnicycle::<2>::new(
            vec![Vector::<2>::zeros()],
            &[theta],
            0.033,
            8,
            FREE,
            gritsbot(),
            None,
        );
        let push = Vector::<2>::new(theta.cos(), theta.sin()) * 2.0;
        let mut x = 0.0;
        for step in 1..=10 {
            let r = b.step(&[push], &mut |_, _| {});
            let v = (2.0 * 0.033 * step as f64).min(0.2);
            assert!((b.velocities()[0].norm() - v).abs() < 1e-12, "step {step}");
            assert_eq!(
                r.wheels_saturated,
                usize::from(2.0 * 0.033 * step as f64 > 0.2)
            );
            x += v * 0.033;
            assert!((b.positions()[0].norm() - x).abs() < 1e-12);
            assert!((b.headings().unwrap()[0] - theta).abs() < 1e-15);
        }
    }

    /// A robot pressed into a wall stays on it and loses the speed into it; its heading stays.
    #[test]
    fn a_wall_stops_the_robot_and_counts_one_contact() {
        let arena = Arena::new(
            Vector::<2>::new(-1.0, -1.0),
            Vector::<2>::new(0.5, 1.0),
            0.055,
        );
        let mut b = IdealUnicycle::<2>::new(
            vec![Vector::<2>::new(0.3, 0.0)],
            &[0.0],
            0.033,
            8,
            FREE,
            gritsbot(),
            Some(arena),
        );
        let mut contacts = 0;
        for _ in 0..100 {
            let r = b.step(&[Vector::<2>::new(3.0, 0.0)], &mut |_, q| {
                assert!(q[0].x <= 0.5 - 0.055 + 1e-15, "{}", q[0].x)
            });
            contacts += r.wall_contacts_started;
        }
        assert_eq!(contacts, 1);
        assert_eq!(b.positions()[0].x, 0.5 - 0.055);
        assert_eq!(b.headings().unwrap()[0], 0.0);
        assert_eq!(b.velocities()[0].x, 0.0, "no speed into the wall");
    }
}
