//! Robot models: what a robot's command is and how it moves (docs/semantics.md §2.6, §2.7,
//! §2.9). A model turns the controller's command `u_i` (an acceleration, the same for every
//! model) into its own actuation, with its own saturation, and says how that actuation moves a
//! point robot ([`RobotModel::advance`], the ideal backend) and how it drives a rigid body
//! ([`RigidDrive`], the rapier backend). The backends know no model: they are written once over
//! this trait, and each model is one file here.
//!
//! * [`holonomic`]: discs pushed by a force in any direction (the paper's double integrator);
//! * [`unicycle`]: differential-drive robots such as the Robotarium's GRITSbots;
//! * [`bicycle`]: car-like robots, the kinematic bicycle;
//! * [`headed`] and [`planar`]: what the headed models share (a [`headed::Steering`] makes one;
//!   the exact arc; a body on tyres).
//!
//! A new model is a new file: a type implementing [`RobotModel`] (and its [`RigidDrive`]), an
//! arm in [`with_model`], and the scene's `[robot]` keys for its spec.

pub mod bicycle;
pub mod headed;
pub mod holonomic;
pub mod planar;
pub mod unicycle;

use crate::spec::arena::{Arena, WallMask};
use crate::spec::robot::{DriveSpec, RobotSpec};
use swarmseg_core::Vector;

/// Actuator limits every model has (docs/semantics.md §5 `[robot]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Actuator {
    /// Robot mass `m`, kg.
    pub mass: f64,
    /// `‖m·u‖ ≤ max_force`, N.
    pub max_force: Option<f64>,
    /// `‖v‖ ≤ max_speed`, m/s.
    pub max_speed: Option<f64>,
}

impl Actuator {
    /// The limits of `robot`.
    pub fn of(robot: &RobotSpec) -> Self {
        Self {
            mass: robot.mass,
            max_force: robot.max_force,
            max_speed: robot.max_speed,
        }
    }

    /// The force `m·u`, clamped by norm to `max_force`, and its norm as reported in
    /// [`crate::StepReport::max_applied`] (in `f64`; a clamped force reports exactly
    /// `max_force`, not the clamp's rounding above it).
    #[inline]
    pub fn force<const D: usize>(&self, u: &Vector<D>) -> (Vector<D>, f64) {
        let f = u * self.mass;
        let norm = f.norm();
        match self.max_force {
            Some(max) if norm > max => (f * (max / norm), max),
            _ => (f, norm),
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

/// What a model made of one robot's command.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Applied {
    /// `‖m·u‖` after the force clamp, N.
    pub force: f64,
    /// The model's own actuators clamped the command (a unicycle's wheels, a car's steering).
    pub saturated: bool,
    /// The command's wheel speeds exceed their limit as the Robotarium checks it (unicycles).
    pub over: bool,
}

/// A rotating body's state as a physics engine has it (in `f64`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyPose<const D: usize> {
    /// Position.
    pub q: Vector<D>,
    /// Velocity.
    pub v: Vector<D>,
    /// The unit vector of its heading in the plane, `(cos θ, sin θ)` (rapier keeps the
    /// rotation so: no trigonometry to read it).
    pub a: [f64; 2],
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

impl<const D: usize> BodyPose<D> {
    /// The heading `θ` in `(−π, π]`.
    pub fn theta(&self) -> f64 {
        self.a[1].atan2(self.a[0])
    }
}

/// A model's rigid body in a physics engine, as the rapier backend hands it to the model for
/// one call: what a model may read of it and do to it.
pub trait RigidBody<const D: usize> {
    /// Replaces the body's persistent force.
    fn set_force(&mut self, force: &Vector<D>);
    /// Replaces the body's persistent force and torque about the plane's normal.
    fn set_wrench(&mut self, force: &Vector<D>, torque: f64);
    /// Position and velocity, the speed first capped at `max` (if any): one visit.
    fn read_capped(&mut self, max: Option<f64>) -> (Vector<D>, Vector<D>);
    /// Position, velocity, heading and yaw rate.
    fn pose(&self) -> BodyPose<D>;
    /// Puts the body at `q` with velocity `v`.
    fn teleport(&mut self, q: &Vector<D>, v: &Vector<D>);
}

/// What a model's body reads after a physics step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading<const D: usize> {
    /// Position.
    pub q: Vector<D>,
    /// Velocity as the controller reads it (a headed robot's: its odometry, forward speed
    /// times heading).
    pub v: Vector<D>,
    /// Speed across the heading, m/s (0 for holonomic robots).
    pub skid: f64,
}

/// A unicycle's command `(v, ω)` set by a command filter in place of the one its mapping
/// would give (the Robotarium's certificates, docs/semantics.md §2.10).
pub type DriveOverride = Option<[f64; 2]>;

/// Every robot's command for a control step, as the backends take it: the law's `u_i` after
/// the filters and faults, and where a filter set one, a unicycle's `(v, ω)` in its place.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Commands<const D: usize> {
    /// `u_i`, an acceleration, m/s².
    pub u: Vec<Vector<D>>,
    /// `(v, ω)` in place of the mapping's, per robot (`None`: no filter sets any).
    pub drive: Option<Vec<DriveOverride>>,
}

impl<const D: usize> Commands<D> {
    /// The commands `u`, no drive overridden.
    pub fn of(u: Vec<Vector<D>>) -> Self {
        Self { u, drive: None }
    }

    /// Zero commands for `n` robots.
    pub fn zeros(n: usize) -> Self {
        Self::of(vec![Vector::<D>::zeros(); n])
    }
}

/// How one kind of robot turns commands into motion.
pub trait RobotModel<const D: usize>: Copy + Send + Sync + 'static {
    /// What an ideal robot keeps beside its position and velocity: the actuation held for the
    /// control step (a holonomic robot's force; a headed robot's heading and `(v, ω)`).
    type State: Copy + Send + Sync;
    /// How the model drives a rapier body.
    type Rigid: RigidDrive<D>;

    /// The name in scene files (`robot.drive`).
    const NAME: &'static str;
    /// Whether its robots have a heading (reported, drawn, read by filters).
    const HEADED: bool;

    /// The actuator limits.
    fn actuator(&self) -> &Actuator;
    /// A robot at rest heading `heading` (ignored without a heading).
    fn rest(&self, heading: f64) -> Self::State;
    /// Its heading, rad (0 without one).
    fn heading(&self, s: &Self::State) -> f64;
    /// The controller's command `u` for a robot in state `s`, held for the control period
    /// `dt` in sub-steps of `h`: the actuation, clamped, stored in `s`. `drive` is a filter's
    /// unicycle command in place of the mapping's (unicycles).
    fn command(
        &self,
        s: &mut Self::State,
        u: &Vector<D>,
        dt: f64,
        h: f64,
        drive: DriveOverride,
    ) -> Applied;
    /// One sub-step of `h` of the ideal plant; inside `arena` a robot past a wall is put back
    /// on it. `v` is the velocity the controller reads (a headed robot's is set at the
    /// control step's `last` sub-step). Returns the walls touched.
    fn advance(
        &self,
        q: &mut Vector<D>,
        v: &mut Vector<D>,
        s: &mut Self::State,
        h: f64,
        arena: Option<&Arena<D>>,
        last: bool,
    ) -> WallMask;
    /// The rapier side, for bodies of moment of inertia `inertia` about the plane's normal.
    fn rigid(&self, inertia: f64) -> Self::Rigid;
    /// How far ahead of its reference point command filters keep a robot (`None`: at it).
    fn filter_distance(&self) -> Option<f64>;
    /// Which saturation its [`Applied::saturated`] counts, for the summary.
    fn saturation(&self) -> Option<Saturation>;
}

/// The summary field a model's saturation feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Saturation {
    /// `wheel_saturation` (unicycles).
    Wheels,
    /// `steering_saturation` (cars).
    Steering,
}

/// How a model drives a rigid body: per robot a servo state kept between physics steps.
pub trait RigidDrive<const D: usize>: Send + Sync {
    /// What a body's servo keeps between physics steps.
    type Servo: Copy + Send + Sync;
    /// Whether the body rotates about the plane's normal (else its rotations are locked).
    const ROTATES: bool;

    /// A servo for a body at `pose`, at rest.
    fn start(&self, pose: &BodyPose<D>) -> Self::Servo;
    /// The controller's command `u` for the control period `dt` in sub-steps of `h`.
    fn command(
        &self,
        s: &mut Self::Servo,
        u: &Vector<D>,
        dt: f64,
        h: f64,
        drive: DriveOverride,
    ) -> Applied;
    /// Gives the body its force (and torque) for the coming physics step of `part` (the
    /// sub-step `h`, or a part of it); `v` is its velocity as last read, `first` the control
    /// step's first. Returns the velocity the body will reach in it (before contacts).
    fn drive(
        &self,
        s: &mut Self::Servo,
        v: &Vector<D>,
        body: &mut impl RigidBody<D>,
        part: f64,
        h: f64,
        first: bool,
    ) -> Vector<D>;
    /// Reads the body after a physics step of `part` (`cap`: apply the speed cap;
    /// `fresh`: a new start, no step before it).
    fn read(
        &self,
        s: &mut Self::Servo,
        body: &mut impl RigidBody<D>,
        part: f64,
        cap: bool,
        fresh: bool,
    ) -> Reading<D>;
    /// The heading, rad.
    fn heading(&self, s: &Self::Servo) -> f64;
    /// Puts a body that reached past a wall back on it: `q` and `v` (as read) confined,
    /// the body teleported there.
    fn put_back(
        &self,
        s: &mut Self::Servo,
        q: &mut Vector<D>,
        v: &mut Vector<D>,
        arena: &Arena<D>,
        body: &mut impl RigidBody<D>,
    );
}

/// What a run needs to know of its robots' model beyond the backend: for command filters,
/// the summary and the observers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Facts {
    /// The robots have a heading.
    pub headed: bool,
    /// How far ahead of its reference point command filters keep a robot.
    pub filter_distance: Option<f64>,
    /// Which saturation the model counts.
    pub saturation: Option<Saturation>,
    /// The unicycles' kinematics (filters on their `(v*, ω*)` need the mapping).
    pub unicycle: Option<unicycle::DiffDrive>,
}

/// The facts of the model `robot` describes (the same in every dimension).
pub fn facts(robot: &RobotSpec) -> Facts {
    struct Task;
    impl<const D: usize> ModelTask<D> for Task {
        type Output = Facts;
        fn run<M: RobotModel<D>>(self, model: M) -> Facts {
            Facts {
                headed: M::HEADED,
                filter_distance: model.filter_distance(),
                saturation: model.saturation(),
                unicycle: None,
            }
        }
    }
    let mut facts = with_model::<2, _>(robot, Task);
    if let DriveSpec::Unicycle(u) = &robot.drive {
        facts.unicycle = Some(
            unicycle::UnicycleModel::new(Actuator::of(robot), u.model, robot.radius).kinematics,
        );
    }
    facts
}

/// A computation over the scene's robot model, whichever it is ([`with_model`]).
pub trait ModelTask<const D: usize> {
    /// What it returns.
    type Output;
    /// Runs it with model `model`.
    fn run<M: RobotModel<D>>(self, model: M) -> Self::Output;
}

/// Runs `task` with the model `robot` describes: the one place a drive becomes a type.
pub fn with_model<const D: usize, T: ModelTask<D>>(robot: &RobotSpec, task: T) -> T::Output {
    let actuator = Actuator::of(robot);
    match &robot.drive {
        DriveSpec::Holonomic => task.run(holonomic::Holonomic { actuator }),
        DriveSpec::Unicycle(u) => task.run(unicycle::UnicycleModel::new(
            actuator,
            u.model,
            robot.radius,
        )),
        DriveSpec::Bicycle(b) => task.run(bicycle::Bicycle::new(actuator, *b)),
    }
}
