//! `[robot]`: the bodies, their actuators and their drive (docs/semantics.md §2.6, §2.7),
//! resolved from the raw table and written back to it (`resolve`, `to_raw`), in the
//! pattern of [`crate::faults`].

use super::validate::{positive, vector};
use super::{RawRobot, SceneError};
use crate::backend::drive::{Mapping, Unicycle};
use swarmseg_core::{ControllerKind, ControllerParams};

/// The robots' bodies and actuators.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Body radius `R_b`, m.
    pub radius: f64,
    /// Mass `m`, kg.
    pub mass: f64,
    /// Force saturation `‖m·u‖ ≤ max_force` (newtons), both backends.
    pub max_force: Option<f64>,
    /// Speed cap (m/s), both backends.
    pub max_speed: Option<f64>,
    /// How the robot moves: holonomic, or a differential drive.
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
}

impl DriveSpec {
    /// The name in scene files.
    pub fn name(&self) -> &'static str {
        match self {
            DriveSpec::Holonomic => "holonomic",
            DriveSpec::Unicycle(_) => "unicycle",
        }
    }

    /// The unicycle's constants, if the robots are unicycles.
    pub fn unicycle(&self) -> Option<&UnicycleSpec> {
        match self {
            DriveSpec::Unicycle(u) => Some(u),
            DriveSpec::Holonomic => None,
        }
    }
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

/// The unicycle-only keys of `[robot]`, by name.
pub const UNICYCLE_KEYS: [&str; 8] = [
    "wheel_radius",
    "axle_length",
    "max_wheel_speed",
    "mapping",
    "projection_distance",
    "angular_gain",
    "traction",
    "chassis",
];

impl RawRobot {
    /// The unicycle-only keys set here.
    pub fn unicycle_set(&self) -> Vec<&'static str> {
        let set = [
            self.wheel_radius.is_some(),
            self.axle_length.is_some(),
            self.max_wheel_speed.is_some(),
            self.mapping.is_some(),
            self.projection_distance.is_some(),
            self.angular_gain.is_some(),
            self.traction.is_some(),
            self.chassis.is_some(),
        ];
        UNICYCLE_KEYS
            .iter()
            .zip(set)
            .filter(|(_, s)| *s)
            .map(|(k, _)| *k)
            .collect()
    }

    /// Drops the unicycle-only keys (a sweep that makes a unicycle scene's robots holonomic).
    pub fn drop_unicycle_keys(&mut self) {
        let drive = self.drive.take();
        *self = RawRobot {
            radius: self.radius,
            mass: self.mass,
            max_force: self.max_force,
            max_speed: self.max_speed,
            drive,
            ..Default::default()
        };
    }
}

/// Checks `[robot]` for a `dim`-dimensional scene of controller `kind`.
pub(super) fn resolve(
    raw: RawRobot,
    dim: usize,
    c: &ControllerParams,
    kind: &ControllerKind,
) -> Result<RobotSpec, SceneError> {
    let radius = positive("robot.radius", raw.radius.unwrap_or(0.05))?;
    if !kind.is_curve() && 2.0 * radius >= c.c_out {
        // The overlap check relies on `K_i` (radius c_out) holding every touching pair.
        return Err(SceneError::at(
            "robot.radius",
            format!("2·R_b = {} must be below c_out = {}", 2.0 * radius, c.c_out),
        ));
    }
    if kind.is_curve() && 2.0 * radius > c.c_in {
        return Err(SceneError::at(
            "robot.radius",
            format!("2·R_b = {} must not exceed c_in = {} (bodies would touch before avoidance saturates)", 2.0 * radius, c.c_in),
        ));
    }
    let drive = match raw.drive.as_deref().unwrap_or("holonomic") {
        "holonomic" => {
            if let Some(key) = raw.unicycle_set().first() {
                return Err(SceneError::at(
                    format!("robot.{key}"),
                    "only for drive = \"unicycle\" (drive is \"holonomic\")",
                ));
            }
            DriveSpec::Holonomic
        }
        "unicycle" if dim != 2 => {
            return Err(SceneError::at(
                "robot.drive",
                format!("\"unicycle\" is a robot on the plane: only for dim = 2, got dim = {dim}"),
            ))
        }
        "unicycle" => DriveSpec::Unicycle(resolve_unicycle(&raw, radius)?),
        other => {
            return Err(SceneError::at(
                "robot.drive",
                format!("unknown drive {other:?} (expected \"holonomic\" or \"unicycle\")"),
            ))
        }
    };
    Ok(RobotSpec {
        radius,
        mass: positive("robot.mass", raw.mass.unwrap_or(1.0))?,
        max_force: raw
            .max_force
            .map(|f| positive("robot.max_force", f))
            .transpose()?,
        max_speed: raw
            .max_speed
            .map(|s| positive("robot.max_speed", s))
            .transpose()?,
        drive,
    })
}

fn resolve_unicycle(raw: &RawRobot, radius: f64) -> Result<UnicycleSpec, SceneError> {
    use gritsbot as g;
    let mapping = match raw.mapping.as_deref().unwrap_or("robotarium") {
        name @ ("robotarium" | "robotarium-backwards") => {
            if raw.projection_distance.is_some() {
                return Err(SceneError::at(
                    "robot.projection_distance",
                    format!("only for mapping = \"projection\" (mapping is {name:?})"),
                ));
            }
            let angular_gain = positive(
                "robot.angular_gain",
                raw.angular_gain.unwrap_or(g::ANGULAR_GAIN),
            )?;
            if name == "robotarium" {
                Mapping::Robotarium { angular_gain }
            } else {
                Mapping::RobotariumBackwards { angular_gain }
            }
        }
        "projection" => {
            if raw.angular_gain.is_some() {
                return Err(SceneError::at(
                    "robot.angular_gain",
                    "only for mapping = \"robotarium\" or \"robotarium-backwards\" (mapping \
                     is \"projection\")",
                ));
            }
            Mapping::Projection {
                distance: positive(
                    "robot.projection_distance",
                    raw.projection_distance.unwrap_or(g::PROJECTION_DISTANCE),
                )?,
            }
        }
        other => {
            return Err(SceneError::at(
                "robot.mapping",
                format!(
                    "unknown mapping {other:?} (expected \"robotarium\", \"robotarium-backwards\" \
                     or \"projection\")"
                ),
            ))
        }
    };
    let chassis = match &raw.chassis {
        Some(c) => {
            let c = vector("robot.chassis", c, 2)?;
            for (k, x) in c.iter().enumerate() {
                positive(&format!("robot.chassis[{k}]"), *x)?;
            }
            [c[0], c[1]]
        }
        None => g::CHASSIS.map(|x| x * radius / g::RADIUS),
    };
    Ok(UnicycleSpec {
        model: Unicycle {
            wheel_radius: positive(
                "robot.wheel_radius",
                raw.wheel_radius.unwrap_or(g::WHEEL_RADIUS),
            )?,
            axle_length: positive(
                "robot.axle_length",
                raw.axle_length.unwrap_or(g::AXLE_LENGTH),
            )?,
            max_wheel_speed: positive(
                "robot.max_wheel_speed",
                raw.max_wheel_speed.unwrap_or(g::MAX_WHEEL_SPEED),
            )?,
            mapping,
            traction: positive("robot.traction", raw.traction.unwrap_or(g::TRACTION))?,
        },
        chassis,
    })
}

/// The robot table with every default written out (compiles back to `spec`).
pub(super) fn to_raw(spec: &RobotSpec) -> RawRobot {
    let mut raw = RawRobot {
        radius: Some(spec.radius),
        mass: Some(spec.mass),
        max_force: spec.max_force,
        max_speed: spec.max_speed,
        drive: Some(spec.drive.name().into()),
        ..Default::default()
    };
    if let DriveSpec::Unicycle(u) = &spec.drive {
        let m = &u.model;
        raw.wheel_radius = Some(m.wheel_radius);
        raw.axle_length = Some(m.axle_length);
        raw.max_wheel_speed = Some(m.max_wheel_speed);
        raw.mapping = Some(m.mapping.name().into());
        match m.mapping {
            Mapping::Robotarium { angular_gain }
            | Mapping::RobotariumBackwards { angular_gain } => {
                raw.angular_gain = Some(angular_gain)
            }
            Mapping::Projection { distance } => raw.projection_distance = Some(distance),
        }
        raw.traction = Some(m.traction);
        raw.chassis = Some(u.chassis.to_vec());
    }
    raw
}
