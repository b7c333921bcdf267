//! A differential-drive robot on rapier (docs/semantics.md §2.7, step 5): its wheels and tyres
//! as a velocity servo with bounded forces.
//!
//! The body is a free rigid disc (rotation about the plane's normal unlocked). Each sub-step,
//! from the body's velocity `V`, heading `θ` and yaw rate `ω_b` as rapier reports them, the
//! servo asks for the force and torque that would put the body on the next sub-step of the arc
//! of the held `(v, ω)` in one rapier step (a dead-beat servo):
//!
//! * `F = m (V* − V) / h − F_ext`, with `V*` the arc's chord velocity ([`chord_velocity`]): a
//!   semi-implicit step at `V*` lands on the arc's end, so a free robot follows the ideal
//!   backend's arc;
//! * `τ = I (ω − ω_b) / h − τ_ext`, with `I` the body's moment of inertia as rapier computed it
//!   (a disc of mass `m`: `m R_b² / 2`);
//! * `F_ext`, `τ_ext`: what contacts (neighbours, walls) did to the body in the last sub-step,
//!   read back from its change of velocity, `m (V_after − V_before) / h` less the force the
//!   servo applied (and likewise for the torque). Friction and traction are forces the ground
//!   gives at once, as much as is needed; rapier solves contacts within its step, after the
//!   servo has chosen its force, so without this term a robot held still against a steady push
//!   `P` would creep at `h·P/m` (1.6 cm/s for `P = 3.9 N`, `m = 1 kg`, `h = 4 ms`). With it, a
//!   steady push is met in full from the second sub-step on; a push that changes is met one
//!   sub-step late.
//!
//! Then the limits a real robot has:
//!
//! * the wheels: `F` along the heading and `τ` are the two wheels' forces,
//!   `F_R + F_L = a·F` and `(F_R − F_L)·L/2 = τ`; each wheel pushes at most
//!   `min(max_force, μ·m·g) / 2` (its motor, and its tyre's grip on half the weight), and when
//!   one would push harder both are scaled alike (as the wheel speeds are, §2.7 step 4);
//! * the tyres: `F` across the heading is the tyres' sideways grip, at most `μ·m·g`. A robot
//!   that neighbours or a wall push sideways harder than that, or that turns too fast for its
//!   grip, skids: its velocity across the heading is its skid speed.
//!
//! Unicycles' bodies are not speed-capped after a sub-step as holonomic ones are: the wheels
//! hold the capped command, and what a contact adds is the push the servo meets next.
//! `tests/unicycle.rs` measures the servo against the ideal arc and the skid threshold.

use super::super::drive::{chord_velocity, lift, planar, Heading, Turn, Unicycle, Wheels, GRAVITY};
use super::super::Actuator;
use super::physics::BodyPose;
use swarmseg_core::Vector;

/// The wheels and tyres of one kind of robot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Mass `m`, kg.
    pub mass: f64,
    /// Moment of inertia about the plane's normal, kg·m².
    pub inertia: f64,
    /// Axle length `L`, m.
    pub axle: f64,
    /// Each wheel's largest force, N: `min(max_force, μ·m·g) / 2`.
    pub wheel_force: f64,
    /// The tyres' largest sideways force, N: `μ·m·g`.
    pub grip: f64,
}

impl Servo {
    /// The servo of robots of `model` with the actuator `a` and moment of inertia `inertia`.
    pub fn new(model: &Unicycle, a: &Actuator, inertia: f64) -> Self {
        let grip = model.traction * a.mass * GRAVITY;
        Self {
            mass: a.mass,
            inertia,
            axle: model.axle_length,
            wheel_force: a.max_force.map_or(grip, |f| f.min(grip)) / 2.0,
            grip,
        }
    }

    /// The force and torque on a body at `pose` driven at `cmd` (whose turn a sub-step of `h`
    /// is `turn`), with `ext` what contacts did to it in the last sub-step.
    pub fn wrench<const D: usize>(
        &self,
        pose: &BodyPose<D>,
        cmd: &Wheels,
        turn: &Turn,
        ext: &Wrench,
        h: f64,
    ) -> Wrench {
        let a = pose.a;
        let n = [-a[1], a[0]];
        let head = Heading { theta: 0.0, a };
        let target = chord_velocity(&head, cmd.v, cmd.omega, turn, h);
        let v = planar(&pose.v);
        let k = self.mass / h;
        let need = [
            k * (target[0] - v[0]) - ext.force[0],
            k * (target[1] - v[1]) - ext.force[1],
        ];
        let along = a[0] * need[0] + a[1] * need[1];
        let across = n[0] * need[0] + n[1] * need[1];
        let torque = self.inertia * (cmd.omega - pose.yaw_rate) / h - ext.torque;
        // The wheels: F_R + F_L = along, (F_R − F_L)·L/2 = torque, each within its limit.
        let diff = torque / self.axle;
        let (right, left) = (along / 2.0 + diff, along / 2.0 - diff);
        let hardest = right.abs().max(left.abs());
        let scale = if hardest > self.wheel_force {
            self.wheel_force / hardest
        } else {
            1.0
        };
        let (right, left) = (right * scale, left * scale);
        let along = right + left;
        let torque = (right - left) * self.axle / 2.0;
        // The tyres' grip across the heading.
        let across = across.clamp(-self.grip, self.grip);
        Wrench {
            force: [along * a[0] + across * n[0], along * a[1] + across * n[1]],
            torque,
        }
    }

    /// What else acted on a body during a sub-step of `h` in which the servo applied
    /// `applied` and the body went from `before` to `after`.
    pub fn external<const D: usize>(
        &self,
        before: &BodyPose<D>,
        after: &BodyPose<D>,
        applied: &Wrench,
        h: f64,
    ) -> Wrench {
        let k = self.mass / h;
        Wrench {
            force: [
                k * (after.v[0] - before.v[0]) - applied.force[0],
                k * (after.v[1] - before.v[1]) - applied.force[1],
            ],
            torque: self.inertia * (after.yaw_rate - before.yaw_rate) / h - applied.torque,
        }
    }
}

/// A planar force (N) and a torque about the plane's normal (N·m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// The force, in the plane.
    pub force: [f64; 2],
    /// The torque.
    pub torque: f64,
}

impl Wrench {
    /// The force as a `Vector<D>`.
    pub fn force<const D: usize>(&self) -> Vector<D> {
        lift(self.force)
    }
}

/// The drive state of a swarm of unicycles on rapier: the servo, and per robot the held wheel
/// command and the body's last pose.
pub struct Drive<const D: usize> {
    /// The kinematics (§2.7 steps 2–4).
    pub model: Unicycle,
    /// The wheels and tyres.
    pub servo: Servo,
    /// Each robot's command this control step, and its turn a sub-step.
    pub wheels: Vec<Wheels>,
    pub turns: Vec<Turn>,
    /// Each body's pose after the last sub-step.
    pub poses: Vec<BodyPose<D>>,
    /// What the servo gave each body for the last sub-step, and what contacts added.
    pub applied: Vec<Wrench>,
    pub external: Vec<Wrench>,
    /// Each robot's heading (a copy of `poses`' for [`crate::Backend::headings`]).
    pub headings: Vec<f64>,
}

impl<const D: usize> Drive<D> {
    /// Steps 1–4 of §2.7 for every robot: the command `u`, clamped, as wheel speeds held over
    /// sub-steps of `h`. Returns the largest `‖m·u‖` applied and how many robots' wheels
    /// saturated.
    pub fn command(&mut self, u: &[Vector<D>], a: &Actuator, dt: f64, h: f64) -> (f64, usize) {
        let mut max_applied = 0.0f64;
        let mut saturated = 0;
        let robots = self.wheels.iter_mut().zip(&mut self.turns).zip(&self.poses);
        for (((w, turn), pose), u) in robots.zip(u) {
            let (force, norm) = a.force(u);
            max_applied = max_applied.max(norm);
            let dir = pose.a;
            let speed = dir[0] * pose.v[0] + dir[1] * pose.v[1];
            *w = self
                .model
                .command(dir, speed, planar(&(force / a.mass)), dt, a.max_speed);
            *turn = Turn::new(w.omega, h);
            saturated += usize::from(w.saturated);
        }
        (max_applied, saturated)
    }

    /// A body's skid speed, `|n·V|`, and the velocity its odometry reads, `(a·V)·a`.
    pub fn odometry(pose: &BodyPose<D>) -> (f64, Vector<D>) {
        let a = pose.a;
        let n = [-a[1], a[0]];
        let v = planar(&pose.v);
        let forward = a[0] * v[0] + a[1] * v[1];
        let skid = (n[0] * v[0] + n[1] * v[1]).abs();
        (skid, lift([forward * a[0], forward * a[1]]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::backend::drive::Mapping;

    fn servo(max_force: Option<f64>, traction: f64) -> Servo {
        let model = Unicycle {
            wheel_radius: 0.016,
            axle_length: 0.105,
            max_wheel_speed: 12.5,
            mapping: Mapping::Robotarium {
                angular_gain: std::f64::consts::PI,
            },
            traction,
        };
        let a = Actuator {
            mass: 1.0,
            max_force,
            max_speed: None,
        };
        Servo::new(&model, &a, 0.5 * 0.055 * 0.055)
    }

    fn at_rest(heading: f64) -> BodyPose<2> {
        BodyPose {
            q: Vector::<2>::zeros(),
            v: Vector::<2>::zeros(),
            a: Heading::new(heading).a,
            yaw_rate: 0.0,
        }
    }

    #[test]
    fn unlimited_servo_asks_for_the_chord_in_one_step() {
        let s = servo(None, 1e9);
        let cmd = Wheels {
            v: 0.15,
            omega: 2.0,
            saturated: false,
        };
        let h = 0.004;
        let turn = Turn::new(2.0, h);
        let w = s.wrench(&at_rest(0.3), &cmd, &turn, &Wrench::default(), h);
        let c = chord_velocity(&Heading::new(0.3), 0.15, 2.0, &turn, h);
        let f = w.force;
        assert!((f[0] * h - c[0]).abs() < 1e-12 && (f[1] * h - c[1]).abs() < 1e-12);
        assert!((w.torque * h / s.inertia - 2.0).abs() < 1e-12);
        // A push the last sub-step saw is met in full.
        let push = Wrench {
            force: [0.0, 0.7],
            torque: 0.01,
        };
        let w2 = s.wrench(&at_rest(0.3), &cmd, &turn, &push, h);
        assert!((w2.force[1] - (w.force[1] - 0.7)).abs() < 1e-12);
        assert!((w2.torque - (w.torque - 0.01)).abs() < 1e-12);
    }

    #[test]
    fn wheels_and_grip_bound_the_wrench() {
        // μ·m·g = 0.5 · 9.81: each wheel 2.45 N, the tyres 4.9 N sideways.
        let s = servo(None, 0.5);
        let cmd = Wheels {
            v: 0.2,
            omega: 0.0,
            saturated: false,
        };
        let none = Wrench::default();
        let straight = Turn::new(0.0, 0.001);
        let w = s.wrench(&at_rest(0.0), &cmd, &straight, &none, 0.001);
        let (f, t) = (w.force, w.torque);
        assert!((f[0] - 4.905).abs() < 1e-9 && f[1].abs() < 1e-12 && t.abs() < 1e-12);
        // Pushed sideways at 1 m/s: the grip resists with its whole μ·m·g, no more.
        let mut pose = at_rest(0.0);
        pose.v = Vector::<2>::new(0.0, 1.0);
        let still = Wheels {
            v: 0.0,
            omega: 0.0,
            saturated: false,
        };
        let f = s.wrench(&pose, &still, &straight, &none, 0.001).force;
        assert!((f[1] + 4.905).abs() < 1e-9, "{f:?}");
        // The motors bind first when max_force is below the grip.
        let s = servo(Some(1.0), 0.5);
        let f = s.wrench(&at_rest(0.0), &cmd, &straight, &none, 0.001).force;
        assert!((f[0] - 1.0).abs() < 1e-12, "{f:?}");
        // A turn in place within the motors' torque: (F_R − F_L)·L/2 with F_R = −F_L = 0.5 N.
        let spin = Wheels {
            v: 0.0,
            omega: 100.0,
            saturated: false,
        };
        let w = s.wrench(&at_rest(0.0), &spin, &Turn::new(100.0, 0.001), &none, 0.001);
        let (f, t) = (w.force, w.torque);
        assert!(f[0].abs() < 1e-12 && f[1].abs() < 1e-12, "{f:?}");
        assert!((t - 0.5 * 0.105).abs() < 1e-12, "{t}");
    }
}
