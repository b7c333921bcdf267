//! `[robot]` as the scene compiled it: the bodies, their actuators and their drive
//! (docs/semantics.md §2.6, §2.7, §2.9). Plain data: the robot models
//! ([`crate::models`]) give it its meaning.

/// The robots' bodies and actuators.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Body radius `R_b`, m (default: `0.05`). Contacts and the overlap check use the disc (2D)
    /// or ball (3D) of this radius.
    pub radius: f64,
    /// Mass `m`, kg (default: `1`). The backends apply the force `m·u`.
    pub mass: f64,
    /// Force saturation `‖m·u‖ ≤ max_force`, N (default: none), on both backends.
    pub max_force: Option<f64>,
    /// Speed cap, m/s (default: none), on both backends; a car-like robot's `|v|` limit.
    pub max_speed: Option<f64>,
    /// How the robot moves: holonomic, a differential drive or a car.
    pub drive: DriveSpec,
}

/// `[robot] drive`.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum DriveSpec {
    /// Pushed by a force in any direction (docs/semantics.md §2.6; the default).
    #[default]
    Holonomic,
    /// A differential-drive robot (docs/semantics.md §2.7).
    Unicycle(UnicycleSpec),
    /// A car-like robot, the kinematic bicycle (docs/semantics.md §2.9).
    Bicycle(BicycleSpec),
}

impl DriveSpec {
    /// The name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            DriveSpec::Holonomic => "holonomic",
            DriveSpec::Unicycle(_) => "unicycle",
            DriveSpec::Bicycle(_) => "bicycle",
        }
    }

    /// The unicycle's constants, if the robots are unicycles.
    pub fn unicycle(&self) -> Option<&UnicycleSpec> {
        match self {
            DriveSpec::Unicycle(u) => Some(u),
            _ => None,
        }
    }

    /// Whether the robots have a heading (every drive but the holonomic one).
    pub fn headed(&self) -> bool {
        !matches!(self, DriveSpec::Holonomic)
    }

    /// The chassis drawn for a robot with a heading, `[length, width]` in m.
    pub fn chassis(&self) -> Option<[f64; 2]> {
        match self {
            DriveSpec::Holonomic => None,
            DriveSpec::Unicycle(u) => Some(u.chassis),
            DriveSpec::Bicycle(b) => Some(b.chassis),
        }
    }
}

/// How a velocity command becomes `(v*, ω*)` (`[robot] mapping`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mapping {
    /// The Robotarium simulator's map (`si_to_uni_dynamics`): `v* = a·ṽ`,
    /// `ω* = angular_gain · atan2(n·ṽ, v*) / (π/2)`. The turn rate is `angular_gain` for a
    /// command at a right angle to the heading, twice that for one straight behind (which the
    /// robot then also backs towards, `v* < 0`).
    Robotarium {
        /// `k_ω`, rad/s (default π).
        angular_gain: f64,
    },
    /// The Robotarium simulator's map with backwards motion
    /// (`si_to_uni_dynamics_with_backwards_motion`, what the paper's experiment ran): a command
    /// more than a right angle off the heading is driven in reverse, the robot's back taking
    /// the place of its front in the map above, so it never turns more than a quarter turn.
    RobotariumBackwards {
        /// `k_ω`, rad/s (default π).
        angular_gain: f64,
    },
    /// The near-identity diffeomorphism of a point `distance` ahead of the axle:
    /// `v* = a·ṽ`, `ω* = (n·ṽ) / distance`.
    Projection {
        /// `ℓ`, m (default 0.05).
        distance: f64,
    },
}

impl Mapping {
    /// The name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            Mapping::Robotarium { .. } => "robotarium",
            Mapping::RobotariumBackwards { .. } => "robotarium-backwards",
            Mapping::Projection { .. } => "projection",
        }
    }
}

/// A differential-drive robot's constants (`[robot]` with `drive = "unicycle"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unicycle {
    /// Wheel radius `r`, m (default: the GRITSbot's `0.016`).
    pub wheel_radius: f64,
    /// Axle length `L`, the distance between the wheels, m (default: the GRITSbot's `0.105`).
    pub axle_length: f64,
    /// Largest wheel speed `φ_max`, rad/s (default: the GRITSbot's `12.5`, i.e. 0.2 m/s).
    pub max_wheel_speed: f64,
    /// Velocity command to `(v*, ω*)` (default: `robotarium`).
    pub mapping: Mapping,
    /// Tyre friction coefficient `μ` (rapier; default: `0.8`): grip `μ·m·g` sideways and for
    /// the wheels' traction.
    pub traction: f64,
    /// Whether the program scales each command `(v, ω)` into the wheels' limits (keeping its
    /// curvature) before sending it, as a Robotarium submission does to pass the testbed's
    /// actuator check (default: `false`). The motion is the same either way (the wheels
    /// scale a command the same way, docs/semantics.md §2.7 step 4); only what the
    /// Robotarium's actuator check sees changes.
    pub scale_to_wheels: bool,
}

/// A differential-drive robot: its kinematics and what it looks like.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UnicycleSpec {
    /// Wheels, axle, wheel-speed limit, mapping and tyre grip.
    pub model: Unicycle,
    /// The chassis drawn in the viewer and the plots, `[length, width]` in m (default: the
    /// GRITSbot's 0.095 × 0.09 m scaled to `R_b`, its real size at `R_b = 0.055`). Contacts use
    /// the disc of radius `R_b` whatever it is.
    pub chassis: [f64; 2],
}

/// A car-like robot (`[robot]` with `drive = "bicycle"`): the kinematic bicycle of
/// docs/semantics.md §2.9, its reference point the rear axle's centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BicycleSpec {
    /// Wheelbase `L_w`, the distance from the rear axle to the front one, m (default: `0.1`).
    pub wheelbase: f64,
    /// Steering limit `δ_max`, rad (default: `π/4`, VMAS's; below π/2).
    pub max_steer: f64,
    /// How far ahead of the rear axle the velocity command is read, m (default: `0.05`): the
    /// point whose velocity the mapping matches (docs/semantics.md §2.9).
    pub lookahead: f64,
    /// Tyre friction coefficient `μ` (rapier; default: `0.8`).
    pub traction: f64,
    /// The chassis drawn, `[length, width]` in m (default: `[1.9·R_b, 1.2·R_b]`). Contacts
    /// use the disc of radius `R_b` about the rear axle whatever it is.
    pub chassis: [f64; 2],
}

/// The GRITSbot's constants (the Robotarium's MATLAB simulator, which the paper's experiment
/// ran on): the defaults of the unicycle keys.
pub mod gritsbot {
    /// Wheel radius, m.
    pub const WHEEL_RADIUS: f64 = 0.016;
    /// Distance between the wheels, m (the MATLAB simulator's `base_length`; the Python
    /// simulator's version 2 has 0.11).
    pub const AXLE_LENGTH: f64 = 0.105;
    /// Largest wheel speed, rad/s: 0.2 m/s at the rim.
    pub const MAX_WHEEL_SPEED: f64 = 12.5;
    /// The Robotarium map's turn rate for a command at a right angle, rad/s.
    pub const ANGULAR_GAIN: f64 = std::f64::consts::PI;
    /// The projection map's distance ahead of the axle, m.
    pub const PROJECTION_DISTANCE: f64 = 0.05;
    /// Tyre friction coefficient (rubber on a smooth floor).
    pub const TRACTION: f64 = 0.8;
    /// The chassis, length and width, m, and the body radius they belong to.
    pub const CHASSIS: [f64; 2] = [0.095, 0.09];
    /// The GRITSbot's body radius, m.
    pub const RADIUS: f64 = 0.055;
}
