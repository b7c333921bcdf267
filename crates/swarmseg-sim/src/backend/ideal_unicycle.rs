//! The `ideal` backend for differential-drive robots (docs/semantics.md §2.7): the kinematic
//! unicycle, integrated exactly. Each control step the held acceleration command becomes a
//! velocity command, then `(v*, ω*)`, then clamped wheel speeds ([`super::drive`]); the pose
//! then follows the exact arc of the clamped `(v, ω)` over each sub-step. Robots are points
//! with a heading: nothing but the controller and the walls keeps them apart.

use super::arena::{Arena, WallTouches};
use super::drive::{arc, frame, lift, planar, wrap, Unicycle};
use super::{Actuator, Backend, StepReport, SubstepFn};
use crate::threads::PARALLEL_MIN;
use rayon::prelude::*;
use swarmseg_core::Vector;

/// One robot's drive state: heading, and the `(v, ω)` held this control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Pose {
    /// Heading `θ`, rad.
    pub theta: f64,
    /// Forward speed `v`, m/s.
    pub v: f64,
    /// Yaw rate `ω`, rad/s.
    pub omega: f64,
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
                    theta,
                    ..Default::default()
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

/// What one robot's command did: `‖m·u‖` applied and whether its wheels saturated.
type Commanded = (f64, usize);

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
        let (a, model, dt) = (self.actuator, self.model, self.dt);
        let parallel = self.q.len() >= PARALLEL_MIN;
        // Steps 1–4 of §2.7: the held command, clamped, as a velocity command, mapped, and
        // through the wheels.
        let command = |(p, u): (&mut Pose, &Vector<D>)| -> Commanded {
            let (force, norm) = a.force(u);
            let accel = planar(&(force / a.mass));
            let w = model.command(p.theta, p.v, accel, dt, a.max_speed);
            (p.v, p.omega) = (w.v, w.omega);
            (norm, usize::from(w.saturated))
        };
        let join = |x: Commanded, y: Commanded| (x.0.max(y.0), x.1 + y.1);
        let (max_applied, saturated) = if parallel {
            self.pose
                .par_iter_mut()
                .zip(u)
                .with_min_len(4096)
                .map(command)
                .reduce(|| (0.0, 0), join)
        } else {
            self.pose.iter_mut().zip(u).map(command).fold((0.0, 0), join)
        };
        let arena = self.arena;
        let mut wall_contacts_started = 0;
        for k in 1..=self.substeps {
            // Step 5: the exact arc, then the walls (which take the speed into them away).
            let advance = |((q, p), last): ((&mut Vector<D>, &mut Pose), &mut u8)| -> usize {
                let (end, theta) = arc(planar(q), p.theta, p.v, p.omega, h);
                *q = lift(end);
                p.theta = wrap(theta);
                let Some(arena) = &arena else { return 0 };
                let (dir, _) = frame(theta);
                let mut w = lift::<D>([p.v * dir[0], p.v * dir[1]]);
                let touching = arena.confine(q, &mut w);
                if touching != 0 {
                    p.v = dir[0] * w[0] + dir[1] * w[1];
                }
                WallTouches::update(last, touching)
            };
            let robots = self.q.iter_mut().zip(self.pose.iter_mut());
            wall_contacts_started += if parallel {
                self.q
                    .par_iter_mut()
                    .zip(self.pose.par_iter_mut())
                    .zip(self.walls.masks_mut().par_iter_mut())
                    .with_min_len(4096)
                    .map(advance)
                    .sum::<usize>()
            } else {
                robots.zip(self.walls.masks_mut()).map(advance).sum()
            };
            after_substep(k, &self.q);
        }
        for ((vel, heading), p) in self.vel.iter_mut().zip(&mut self.headings).zip(&self.pose) {
            let (dir, _) = frame(p.theta);
            *vel = lift([p.v * dir[0], p.v * dir[1]]);
            *heading = p.theta;
        }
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
            assert_eq!(r.wheels_saturated, usize::from(2.0 * 0.033 * step as f64 > 0.2));
            x += v * 0.033;
            assert!((b.positions()[0].norm() - x).abs() < 1e-12);
            assert!((b.headings().unwrap()[0] - theta).abs() < 1e-15);
        }
    }

    /// A robot pressed into a wall stays on it and loses the speed into it; its heading stays.
    #[test]
    fn a_wall_stops_the_robot_and_counts_one_contact() {
        let arena = Arena::new(Vector::<2>::new(-1.0, -1.0), Vector::<2>::new(0.5, 1.0), 0.055);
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
