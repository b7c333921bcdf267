//! `[robot]`: the bodies, their actuators and their drive (docs/semantics.md §2.6, §2.7, §2.9;
//! [`RobotSpec`]), resolved from the raw table with the defaults and ranges of
//! [`super::keys`] and written back to it. A drive's keys are refused by name under another
//! drive.

use super::check::{positive, vector};
use super::keys::key;
use super::{RawRobot, SceneError};
use crate::spec::robot::{
    gritsbot, BicycleSpec, DriveSpec, Mapping, RobotSpec, Unicycle, UnicycleSpec,
};
use swarmseg_core::{ControllerKind, ControllerParams};

/// The unicycle-only keys of `[robot]`, by name.
pub const UNICYCLE_KEYS: [&str; 9] = [
    "wheel_radius",
    "axle_length",
    "max_wheel_speed",
    "mapping",
    "projection_distance",
    "angular_gain",
    "traction",
    "scale_to_wheels",
    "chassis",
];

/// The bicycle-only keys of `[robot]`, by name.
pub const BICYCLE_KEYS: [&str; 5] = ["wheelbase", "max_steer", "lookahead", "traction", "chassis"];

/// The keys of `drive` alone (none for `holonomic`).
pub fn drive_keys(drive: &str) -> &'static [&'static str] {
    match drive {
        "unicycle" => &UNICYCLE_KEYS,
        "bicycle" => &BICYCLE_KEYS,
        _ => &[],
    }
}

impl RawRobot {
    /// The keys set here that belong to a drive, in the order of [`UNICYCLE_KEYS`] then
    /// [`BICYCLE_KEYS`].
    pub fn drive_keys_set(&self) -> Vec<&'static str> {
        let set = |k: &str| match k {
            "wheel_radius" => self.wheel_radius.is_some(),
            "axle_length" => self.axle_length.is_some(),
            "max_wheel_speed" => self.max_wheel_speed.is_some(),
            "mapping" => self.mapping.is_some(),
            "projection_distance" => self.projection_distance.is_some(),
            "angular_gain" => self.angular_gain.is_some(),
            "traction" => self.traction.is_some(),
            "scale_to_wheels" => self.scale_to_wheels.is_some(),
            "chassis" => self.chassis.is_some(),
            "wheelbase" => self.wheelbase.is_some(),
            "max_steer" => self.max_steer.is_some(),
            "lookahead" => self.lookahead.is_some(),
            _ => false,
        };
        let mut keys: Vec<&'static str> = UNICYCLE_KEYS.into_iter().filter(|k| set(k)).collect();
        let more: Vec<&'static str> = BICYCLE_KEYS
            .into_iter()
            .filter(|k| set(k) && !UNICYCLE_KEYS.contains(k))
            .collect();
        keys.extend(more);
        keys
    }
}

/// Checks `[robot]` for a `dim`-dimensional scene of controller `kind`.
pub(super) fn resolve(
    raw: RawRobot,
    dim: usize,
    c: &ControllerParams,
    kind: &ControllerKind,
) -> Result<RobotSpec, SceneError> {
    let radius = key("robot.radius").num(raw.radius)?;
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
    let drive = resolve_drive(&raw, dim, radius)?;
    Ok(RobotSpec {
        radius,
        mass: key("robot.mass").num(raw.mass)?,
        max_force: key("robot.max_force").opt_num(raw.max_force)?,
        max_speed: key("robot.max_speed").opt_num(raw.max_speed)?,
        drive,
    })
}

/// `robot.drive` and its keys; the keys of any other drive refused by name.
fn resolve_drive(raw: &RawRobot, dim: usize, radius: f64) -> Result<DriveSpec, SceneError> {
    let drive = key("robot.drive").word(raw.drive.as_deref())?;
    let own = drive_keys(drive);
    if let Some(stray) = raw.drive_keys_set().into_iter().find(|k| !own.contains(k)) {
        let of: Vec<&str> = ["unicycle", "bicycle"]
            .into_iter()
            .filter(|d| drive_keys(d).contains(&stray))
            .collect();
        let of = of
            .iter()
            .map(|d| format!("drive = \"{d}\""))
            .collect::<Vec<_>>()
            .join(" or ");
        return Err(SceneError::at(
            format!("robot.{stray}"),
            format!("only for {of} (drive is \"{drive}\")"),
        ));
    }
    if drive != "holonomic" && dim != 2 {
        return Err(SceneError::at(
            "robot.drive",
            format!("\"{drive}\" is a robot on the plane: only for dim = 2, got dim = {dim}"),
        ));
    }
    Ok(match drive {
        "unicycle" => DriveSpec::Unicycle(resolve_unicycle(raw, radius)?),
        "bicycle" => DriveSpec::Bicycle(resolve_bicycle(raw, radius)?),
        _ => DriveSpec::Holonomic,
    })
}

/// `robot.chassis`, or `default`.
fn chassis(raw: &RawRobot, default: [f64; 2]) -> Result<[f64; 2], SceneError> {
    match &raw.chassis {
        Some(c) => {
            let c = vector("robot.chassis", c, 2)?;
            for (k, x) in c.iter().enumerate() {
                positive(&format!("robot.chassis[{k}]"), *x)?;
            }
            Ok([c[0], c[1]])
        }
        None => Ok(default),
    }
}

fn resolve_mapping(raw: &RawRobot) -> Result<Mapping, SceneError> {
    let name = key("robot.mapping").word(raw.mapping.as_deref())?;
    if name == "projection" {
        if raw.angular_gain.is_some() {
            return Err(SceneError::at(
                "robot.angular_gain",
                "only for mapping = \"robotarium\" or \"robotarium-backwards\" (mapping \
                 is \"projection\")",
            ));
        }
        let distance = key("robot.projection_distance").num(raw.projection_distance)?;
        return Ok(Mapping::Projection { distance });
    }
    if raw.projection_distance.is_some() {
        return Err(SceneError::at(
            "robot.projection_distance",
            format!("only for mapping = \"projection\" (mapping is {name:?})"),
        ));
    }
    let angular_gain = key("robot.angular_gain").num(raw.angular_gain)?;
    Ok(if name == "robotarium" {
        Mapping::Robotarium { angular_gain }
    } else {
        Mapping::RobotariumBackwards { angular_gain }
    })
}

fn resolve_unicycle(raw: &RawRobot, radius: f64) -> Result<UnicycleSpec, SceneError> {
    let mapping = resolve_mapping(raw)?;
    let chassis = chassis(
        raw,
        gritsbot::CHASSIS.map(|x| x * radius / gritsbot::RADIUS),
    )?;
    Ok(UnicycleSpec {
        model: Unicycle {
            wheel_radius: key("robot.wheel_radius").num(raw.wheel_radius)?,
            axle_length: key("robot.axle_length").num(raw.axle_length)?,
            max_wheel_speed: key("robot.max_wheel_speed").num(raw.max_wheel_speed)?,
            mapping,
            traction: key("robot.traction").num(raw.traction)?,
            scale_to_wheels: key("robot.scale_to_wheels").switch(raw.scale_to_wheels),
        },
        chassis,
    })
}

fn resolve_bicycle(raw: &RawRobot, radius: f64) -> Result<BicycleSpec, SceneError> {
    let max_steer = key("robot.max_steer").num(raw.max_steer)?;
    if max_steer >= std::f64::consts::FRAC_PI_2 {
        return Err(SceneError::at(
            "robot.max_steer",
            format!(
                "must be below π/2 (a wheel turned square to the car does not steer it), got \
                 {max_steer}"
            ),
        ));
    }
    Ok(BicycleSpec {
        wheelbase: key("robot.wheelbase").num(raw.wheelbase)?,
        max_steer,
        lookahead: key("robot.lookahead").num(raw.lookahead)?,
        traction: key("robot.traction").num(raw.traction)?,
        chassis: chassis(raw, [1.9 * radius, 1.2 * radius])?,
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
    match &spec.drive {
        DriveSpec::Holonomic => {}
        DriveSpec::Unicycle(u) => {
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
            raw.scale_to_wheels = Some(m.scale_to_wheels);
            raw.chassis = Some(u.chassis.to_vec());
        }
        DriveSpec::Bicycle(b) => {
            raw.wheelbase = Some(b.wheelbase);
            raw.max_steer = Some(b.max_steer);
            raw.lookahead = Some(b.lookahead);
            raw.traction = Some(b.traction);
            raw.chassis = Some(b.chassis.to_vec());
        }
    }
    raw
}
