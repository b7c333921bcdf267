//! What every robot with a heading shares (the unicycle, the bicycle): a [`Steering`] turns
//! the controller's command into a forward speed and a yaw rate `(v, ω)` with its own limits,
//! and [`Headed`] makes a robot model of it.
//!
//! * ideal: the pose follows the exact arc of the held `(v, ω)` over each sub-step
//!   ([`planar::arc_step`]); a robot pressed into a wall loses the speed into it and keeps its
//!   heading.
//! * rapier: a free rigid disc (rotation about the plane's normal unlocked) on tyres, driven by
//!   a bounded dead-beat servo. Each sub-step, from the body's velocity `V`, heading and yaw rate
//!   `ω_b` as rapier reports them, the servo asks for the force and torque that would put the
//!   body on the next sub-step of the arc in one rapier step:
//!   * `F = m (V* − V) / h − F_ext`, with `V*` the arc's chord velocity
//!     ([`planar::chord_velocity`]): a semi-implicit step at `V*` lands on the arc's end, so a
//!     free robot follows the ideal backend's arc;
//!   * `τ = I (ω − ω_b) / h − τ_ext`, `I` the body's moment of inertia as rapier computed it
//!     (a disc of mass `m`: `m R_b² / 2`);
//!   * `F_ext`, `τ_ext`: what contacts (neighbours, walls) did to the body in the last
//!     sub-step, read back from its change of velocity, `m (V_after − V_before) / h` less the
//!     force the servo applied (and likewise for the torque). Friction and traction are forces
//!     the ground gives at once, as much as is needed; rapier solves contacts within its step,
//!     after the servo has chosen its force, so without this term a robot held still against a
//!     steady push `P` would creep at `h·P/m` (1.6 cm/s for `P = 3.9 N`, `m = 1 kg`,
//!     `h = 4 ms`). With it, a steady push is met in full from the second sub-step on; a push
//!     that changes is met one sub-step late.
//!
//!   Then the limits a real robot has ([`Steering::limit`]: a unicycle's two wheels, a car's
//!   drive and steering), and the tyres' sideways grip, at most `μ·m·g`: a robot pushed
//!   sideways harder than that, or turning too fast for its grip, skids; its velocity across
//!   the heading is its skid speed. Headed bodies are not speed-capped after a sub-step as
//!   holonomic ones are: the drive holds the capped command, and what a contact adds is the
//!   push the servo meets next. `tests/unicycle.rs` measures the servo against the ideal arc
//!   and the skid threshold.

use super::planar::{arc_step, chord_velocity, lift, planar, Heading, Turn, GRAVITY};
use super::{Actuator, Applied, BodyPose, DriveOverride, Reading, RigidBody, RigidDrive};
use super::{RobotModel, Saturation};
use crate::spec::arena::{Arena, WallMask};
use swarmseg_core::Vector;

/// A headed robot's command for a control step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Forward speed `v`, m/s.
    pub v: f64,
    /// Yaw rate `ω`, rad/s.
    pub omega: f64,
    /// The model's limits scaled or clamped the command.
    pub saturated: bool,
    /// The command's wheel speeds exceed their limit as the Robotarium checks it (unicycles;
    /// docs/semantics.md §6).
    pub over: bool,
}

/// The kinematics of one kind of headed robot.
pub trait Steering: Copy + Send + Sync + 'static {
    /// The name in scene files.
    const NAME: &'static str;
    /// The summary field its saturation feeds.
    const SATURATION: Saturation;

    /// The command for a robot heading along the unit vector `a` at forward speed `speed`,
    /// pushed by the (clamped) acceleration `u` for the control period `dt` under the speed
    /// cap `max_speed`; `drive` a filter's `(v, ω)` in place of the mapping's.
    fn steer(
        &self,
        a: [f64; 2],
        speed: f64,
        u: [f64; 2],
        dt: f64,
        max_speed: Option<f64>,
        drive: DriveOverride,
    ) -> Motion;
    /// The force along the heading and the torque the servo asks for, as the robot's drive
    /// can give them (N, N·m).
    fn limit(&self, along: f64, torque: f64) -> (f64, f64);
    /// Its tyres' friction coefficient `μ`.
    fn traction(&self) -> f64;
    /// How far ahead of its reference point command filters keep it, m.
    fn filter_distance(&self) -> f64;
}

/// A headed robot of kinematics `K` with its actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Headed<K> {
    /// Mass and limits.
    pub actuator: Actuator,
    /// The kinematics.
    pub kinematics: K,
}

/// An ideal headed robot's state: its heading, and the `(v, ω)` held this control step with
/// its turn per sub-step.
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

impl<const D: usize, K: Steering> RobotModel<D> for Headed<K> {
    type State = Pose;
    type Rigid = OnTyres<K>;

    const NAME: &'static str = K::NAME;
    const HEADED: bool = true;

    fn actuator(&self) -> &Actuator {
        &self.actuator
    }

    fn rest(&self, heading: f64) -> Pose {
        Pose {
            head: Heading::new(heading),
            v: 0.0,
            omega: 0.0,
            turn: Turn::default(),
        }
    }

    fn heading(&self, s: &Pose) -> f64 {
        s.head.theta
    }

    #[inline]
    fn command(
        &self,
        p: &mut Pose,
        u: &Vector<D>,
        dt: f64,
        h: f64,
        drive: DriveOverride,
    ) -> Applied {
        let a = &self.actuator;
        let (force, norm) = a.force(u);
        let accel = planar(&(force / a.mass));
        let w = self
            .kinematics
            .steer(p.head.a, p.v, accel, dt, a.max_speed, drive);
        (p.v, p.omega, p.turn) = (w.v, w.omega, Turn::new(w.omega, h));
        Applied {
            force: norm,
            saturated: w.saturated,
            over: w.over,
        }
    }

    #[inline]
    fn advance(
        &self,
        q: &mut Vector<D>,
        vel: &mut Vector<D>,
        p: &mut Pose,
        h: f64,
        arena: Option<&Arena<D>>,
        last: bool,
    ) -> WallMask {
        let (end, head) = arc_step(planar(q), &p.head, p.v, p.omega, &p.turn, h);
        *q = lift(end);
        p.head = head;
        let mut touching = 0;
        if let Some(arena) = arena {
            // The walls take the speed into them away; the heading stays.
            let dir = head.a;
            let mut w = lift::<D>([p.v * dir[0], p.v * dir[1]]);
            touching = arena.confine(q, &mut w);
            if touching != 0 {
                p.v = dir[0] * w[0] + dir[1] * w[1];
            }
        }
        if last {
            p.head = p.head.renormalized();
            let dir = p.head.a;
            *vel = lift([p.v * dir[0], p.v * dir[1]]);
        }
        touching
    }

    fn rigid(&self, inertia: f64) -> OnTyres<K> {
        let grip = self.kinematics.traction() * self.actuator.mass * GRAVITY;
        OnTyres {
            actuator: self.actuator,
            kinematics: self.kinematics,
            inertia,
            grip,
        }
    }

    fn filter_distance(&self) -> Option<f64> {
        Some(self.kinematics.filter_distance())
    }

    fn saturation(&self) -> Option<Saturation> {
        Some(K::SATURATION)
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

/// Headed robots of kinematics `K` on rapier: the servo's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnTyres<K> {
    /// Mass and limits.
    pub actuator: Actuator,
    /// The kinematics and the drive's limits.
    pub kinematics: K,
    /// Moment of inertia about the plane's normal, kg·m².
    pub inertia: f64,
    /// The tyres' largest sideways force, N: `μ·m·g`.
    pub grip: f64,
}

/// One body's servo: the command held this control step and its turn a sub-step, the body's
/// pose after the last physics step, what the servo gave it and what contacts added.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tyred<const D: usize> {
    /// The held command.
    pub motion: Motion,
    /// Its turn over a sub-step.
    pub turn: Turn,
    /// The body after the last physics step.
    pub pose: BodyPose<D>,
    /// The servo's last wrench.
    pub applied: Wrench,
    /// What contacts did in the last physics step.
    pub external: Wrench,
}

impl<K: Steering> OnTyres<K> {
    /// The force and torque on a body at `pose` driven at `cmd` (whose turn a step of `h` is
    /// `turn`), with `ext` what contacts did to it in the last step.
    pub fn wrench<const D: usize>(
        &self,
        pose: &BodyPose<D>,
        cmd: &Motion,
        turn: &Turn,
        ext: &Wrench,
        h: f64,
    ) -> Wrench {
        let a = pose.a;
        let n = [-a[1], a[0]];
        let head = Heading { theta: 0.0, a };
        let target = chord_velocity(&head, cmd.v, cmd.omega, turn, h);
        let v = planar(&pose.v);
        let k = self.actuator.mass / h;
        let need = [
            k * (target[0] - v[0]) - ext.force[0],
            k * (target[1] - v[1]) - ext.force[1],
        ];
        let along = a[0] * need[0] + a[1] * need[1];
        let across = n[0] * need[0] + n[1] * need[1];
        let torque = self.inertia * (cmd.omega - pose.yaw_rate) / h - ext.torque;
        let (along, torque) = self.kinematics.limit(along, torque);
        // The tyres' grip across the heading.
        let across = across.clamp(-self.grip, self.grip);
        Wrench {
            force: [along * a[0] + across * n[0], along * a[1] + across * n[1]],
            torque,
        }
    }

    /// What else acted on a body during a step of `h` in which the servo applied `applied`
    /// and the body went from `before` to `after`.
    pub fn external<const D: usize>(
        &self,
        before: &BodyPose<D>,
        after: &BodyPose<D>,
        applied: &Wrench,
        h: f64,
    ) -> Wrench {
        let k = self.actuator.mass / h;
        Wrench {
            force: [
                k * (after.v[0] - before.v[0]) - applied.force[0],
                k * (after.v[1] - before.v[1]) - applied.force[1],
            ],
            torque: self.inertia * (after.yaw_rate - before.yaw_rate) / h - applied.torque,
        }
    }
}

/// A body's skid speed, `|n·V|`, and the velocity its odometry reads, `(a·V)·a`.
pub fn odometry<const D: usize>(pose: &BodyPose<D>) -> (f64, Vector<D>) {
    let a = pose.a;
    let n = [-a[1], a[0]];
    let v = planar(&pose.v);
    let forward = a[0] * v[0] + a[1] * v[1];
    let skid = (n[0] * v[0] + n[1] * v[1]).abs();
    (skid, lift([forward * a[0], forward * a[1]]))
}

impl<const D: usize, K: Steering> RigidDrive<D> for OnTyres<K> {
    type Servo = Tyred<D>;
    const ROTATES: bool = true;

    fn start(&self, pose: &BodyPose<D>) -> Tyred<D> {
        Tyred {
            motion: Motion::default(),
            turn: Turn::default(),
            pose: *pose,
            applied: Wrench::default(),
            external: Wrench::default(),
        }
    }

    #[inline]
    fn command(
        &self,
        s: &mut Tyred<D>,
        u: &Vector<D>,
        dt: f64,
        h: f64,
        drive: DriveOverride,
    ) -> Applied {
        let a = &self.actuator;
        let (force, norm) = a.force(u);
        let dir = s.pose.a;
        let speed = dir[0] * s.pose.v[0] + dir[1] * s.pose.v[1];
        s.motion = self.kinematics.steer(
            dir,
            speed,
            planar(&(force / a.mass)),
            dt,
            a.max_speed,
            drive,
        );
        s.turn = Turn::new(s.motion.omega, h);
        Applied {
            force: norm,
            saturated: s.motion.saturated,
            over: s.motion.over,
        }
    }

    #[inline]
    fn drive(
        &self,
        s: &mut Tyred<D>,
        _: &Vector<D>,
        body: &mut impl RigidBody<D>,
        part: f64,
        h: f64,
        _: bool,
    ) -> Vector<D> {
        // A split sub-step turns by its part's angle (rare: only fast bodies split).
        let turn = if part != h {
            Turn::new(s.motion.omega, part)
        } else {
            s.turn
        };
        s.applied = self.wrench(&s.pose, &s.motion, &turn, &s.external, part);
        body.set_wrench(&s.applied.force(), s.applied.torque);
        s.pose.v + s.applied.force::<D>() * (part / self.actuator.mass)
    }

    #[inline]
    fn read(
        &self,
        s: &mut Tyred<D>,
        body: &mut impl RigidBody<D>,
        part: f64,
        _: bool,
        fresh: bool,
    ) -> Reading<D> {
        let pose = body.pose();
        let (skid, v) = odometry(&pose);
        if fresh {
            s.external = Wrench::default();
        } else {
            s.external = self.external(&s.pose, &pose, &s.applied, part);
        }
        s.pose = pose;
        Reading { q: pose.q, v, skid }
    }

    fn heading(&self, s: &Tyred<D>) -> f64 {
        s.pose.theta()
    }

    fn put_back(
        &self,
        s: &mut Tyred<D>,
        q: &mut Vector<D>,
        v: &mut Vector<D>,
        arena: &Arena<D>,
        body: &mut impl RigidBody<D>,
    ) {
        arena.confine(q, &mut s.pose.v);
        body.teleport(q, &s.pose.v);
        s.pose.q = *q;
        s.external = Wrench::default();
        *v = odometry(&s.pose).1;
    }
}
