//! The differential-drive robot of docs/semantics.md §2.7 (the Robotarium's GRITSbot): the
//! velocity command `ṽ = v + dt·u` capped at `max_speed`, mapped to `(v*, ω*)` ([`Mapping`]),
//! then through two wheels of radius `r` on an axle `L`, both scaled when one would turn
//! faster than `φ_max` (the path keeps its curvature). A [`Steering`] of [`Headed`]: the ideal
//! plant follows the exact arc, the rapier body rides on tyres ([`super::headed`]); the two
//! wheels push at most `min(max_force, μ·m·g) / 2` each, so the force along the heading and
//! the torque `(F_R − F_L)·L/2` are the wheels' and scale alike when one would push harder.

use super::headed::{Headed, Motion, Steering};
use super::planar::{dot, GRAVITY};
use super::{Actuator, DriveOverride, Saturation};
use crate::spec::robot::{Mapping, Unicycle};

/// A differential drive's kinematics and its wheels' force limit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DiffDrive {
    /// Wheels, axle, wheel-speed limit, mapping and tyre grip.
    pub spec: Unicycle,
    /// Each wheel's largest force on rapier, N: `min(max_force, μ·m·g) / 2`.
    pub wheel_force: f64,
    /// The robot's diameter `2·R_b`, m: the Robotarium's angular speed limit is
    /// `2 r φ_max / diameter`.
    pub diameter: f64,
}

/// The unicycle model.
pub type UnicycleModel = Headed<DiffDrive>;

impl Headed<DiffDrive> {
    /// Unicycles of `spec` and body radius `radius` with the actuator `actuator`.
    pub fn new(actuator: Actuator, spec: Unicycle, radius: f64) -> Self {
        let grip = spec.traction * actuator.mass * GRAVITY;
        Headed {
            actuator,
            kinematics: DiffDrive {
                spec,
                wheel_force: actuator.max_force.map_or(grip, |f| f.min(grip)) / 2.0,
                diameter: 2.0 * radius,
            },
        }
    }
}

impl DiffDrive {
    /// The top forward speed, `r·φ_max`, m/s.
    pub fn top_speed(&self) -> f64 {
        self.spec.wheel_radius * self.spec.max_wheel_speed
    }

    /// Step 3 of §2.7: the velocity command `cmd` as `(v*, ω*)` for a robot heading along the
    /// unit vector `a`.
    pub fn map(&self, a: [f64; 2], cmd: [f64; 2]) -> (f64, f64) {
        let n = [-a[1], a[0]];
        let v = dot(a, cmd);
        let side = dot(n, cmd);
        let quarter = std::f64::consts::FRAC_PI_2;
        match self.spec.mapping {
            Mapping::Robotarium { angular_gain } => (v, angular_gain * side.atan2(v) / quarter),
            // Behind: the back is the front (a → −a, n → −n), and the speed changes sign.
            Mapping::RobotariumBackwards { angular_gain } if v < 0.0 => {
                (v, angular_gain * (-side).atan2(-v) / quarter)
            }
            Mapping::RobotariumBackwards { angular_gain } => {
                (v, angular_gain * side.atan2(v) / quarter)
            }
            Mapping::Projection { distance } => (v, side / distance),
        }
    }

    /// Step 4 of §2.7: `(v*, ω*)` through the wheels, both scaled when one would turn faster
    /// than `max_wheel_speed` (the curvature `ω/v` kept).
    pub fn clamp_wheels(&self, v: f64, omega: f64) -> Motion {
        let (r, l) = (self.spec.wheel_radius, self.spec.axle_length);
        let per_wheel = 0.5 / r;
        let right = (2.0 * v + l * omega) * per_wheel;
        let left = (2.0 * v - l * omega) * per_wheel;
        let fastest = right.abs().max(left.abs());
        if fastest <= self.spec.max_wheel_speed {
            return Motion {
                v,
                omega,
                saturated: false,
                over: false,
            };
        }
        let scale = self.spec.max_wheel_speed / fastest;
        let (right, left) = (right * scale, left * scale);
        Motion {
            v: r * (right + left) / 2.0,
            omega: r * (right - left) / l,
            saturated: true,
            over: false,
        }
    }

    /// Steps 2–4 of §2.7 for one robot: its forward speed `speed` along the unit vector `a`,
    /// the (already clamped) acceleration command `u`, held for the control period `dt`.
    pub fn command(
        &self,
        a: [f64; 2],
        speed: f64,
        u: [f64; 2],
        dt: f64,
        max_speed: Option<f64>,
    ) -> Motion {
        let (v, omega) = self.map(a, self.velocity_command(a, speed, u, dt, max_speed));
        self.clamp_wheels(v, omega)
    }

    /// Step 2 of §2.7: `ṽ = speed·a + dt·u`, capped at `max_speed`.
    pub fn velocity_command(
        &self,
        a: [f64; 2],
        speed: f64,
        u: [f64; 2],
        dt: f64,
        max_speed: Option<f64>,
    ) -> [f64; 2] {
        let mut cmd = [speed * a[0] + dt * u[0], speed * a[1] + dt * u[1]];
        if let Some(max) = max_speed {
            let norm2 = dot(cmd, cmd);
            if norm2 > max * max {
                let scale = max / norm2.sqrt();
                cmd = [cmd[0] * scale, cmd[1] * scale];
            }
        }
        cmd
    }

    /// Whether the command `(v, ω)` exceeds the wheels' limit as the Robotarium's simulator
    /// checks it (`_validate`, after `set_velocities`): `|v|` clipped at the top speed
    /// `r·φ_max` and `|ω|` at `2 r φ_max / diameter`, then either wheel faster than `φ_max`.
    pub fn over_limit(&self, v: f64, omega: f64) -> bool {
        let (r, l, max) = (
            self.spec.wheel_radius,
            self.spec.axle_length,
            self.spec.max_wheel_speed,
        );
        let top = r * max;
        let v = v.clamp(-top, top);
        let turn = 2.0 * top / self.diameter;
        let omega = omega.clamp(-turn, turn);
        let (right, left) = (
            (2.0 * v + l * omega) / (2.0 * r),
            (2.0 * v - l * omega) / (2.0 * r),
        );
        right.abs() > max || left.abs() > max
    }
}

/// The projection distance of the Robotarium's unicycle certificates, m: where unicycles that
/// map commands with the Robotarium's maps are kept apart by command filters (those with
/// `mapping = "projection"` at their own distance).
pub const ROBOTARIUM_PROJECTION: f64 = 0.05;

impl Steering for DiffDrive {
    const NAME: &'static str = "unicycle";
    const SATURATION: Saturation = Saturation::Wheels;

    #[inline]
    fn steer(
        &self,
        a: [f64; 2],
        speed: f64,
        u: [f64; 2],
        dt: f64,
        max_speed: Option<f64>,
        drive: DriveOverride,
    ) -> Motion {
        let (v, omega) = match drive {
            Some([v, omega]) => (v, omega),
            None => self.map(a, self.velocity_command(a, speed, u, dt, max_speed)),
        };
        // A program that scales its commands into the wheels' limits sends what the wheels
        // would make of them: the motion is the same, and nothing sent is over the limit.
        let over = !self.spec.scale_to_wheels && self.over_limit(v, omega);
        Motion {
            over,
            ..self.clamp_wheels(v, omega)
        }
    }

    /// The wheels: `F_R + F_L = along` and `(F_R − F_L)·L/2 = torque`, each within its limit.
    #[inline]
    fn limit(&self, along: f64, torque: f64) -> (f64, f64) {
        let axle = self.spec.axle_length;
        let diff = torque / axle;
        let (right, left) = (along / 2.0 + diff, along / 2.0 - diff);
        let hardest = right.abs().max(left.abs());
        let scale = if hardest > self.wheel_force {
            self.wheel_force / hardest
        } else {
            1.0
        };
        let (right, left) = (right * scale, left * scale);
        (right + left, (right - left) * axle / 2.0)
    }

    fn traction(&self) -> f64 {
        self.spec.traction
    }

    fn filter_distance(&self) -> f64 {
        match self.spec.mapping {
            Mapping::Projection { distance } => distance,
            _ => ROBOTARIUM_PROJECTION,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::headed::{OnTyres, Wrench};
    use crate::models::planar::{chord_velocity, frame, Heading, Turn};
    use crate::models::{BodyPose, RobotModel};
    use std::f64::consts::{FRAC_PI_2, PI};
    use swarmseg_core::Vector;

    fn gritsbot(mapping: Mapping) -> DiffDrive {
        UnicycleModel::new(FREE, spec(mapping, 0.8), 0.055).kinematics
    }

    const FREE: Actuator = Actuator {
        mass: 1.0,
        max_force: None,
        max_speed: None,
    };

    fn spec(mapping: Mapping, traction: f64) -> Unicycle {
        Unicycle {
            wheel_radius: 0.016,
            axle_length: 0.105,
            max_wheel_speed: 12.5,
            mapping,
            traction,
            scale_to_wheels: false,
        }
    }

    const ROBOTARIUM: Mapping = Mapping::Robotarium { angular_gain: PI };

    #[test]
    fn robotarium_map_reads_the_heading() {
        let u = gritsbot(ROBOTARIUM);
        // Along the heading: straight on, no turn.
        let (v, w) = u.map(frame(0.0).0, [0.1, 0.0]);
        assert_eq!((v, w), (0.1, 0.0));
        // At a right angle to the left: no forward speed, turn at the gain.
        let (v, w) = u.map(frame(0.0).0, [0.0, 0.1]);
        assert!(v.abs() < 1e-15 && (w - PI).abs() < 1e-12, "{v} {w}");
        // Straight behind: backs up and turns at twice the gain.
        let (v, w) = u.map(frame(0.0).0, [-0.1, 1e-12]);
        assert!(v < 0.0 && (w - 2.0 * PI).abs() < 1e-9, "{v} {w}");
        // The frame turns with the robot: heading π/2 and a command along +y is straight on.
        let (v, w) = u.map(frame(FRAC_PI_2).0, [0.0, 0.1]);
        assert!((v - 0.1).abs() < 1e-15 && w.abs() < 1e-12, "{v} {w}");
        // No command, no motion (atan2(0, 0) = 0).
        assert_eq!(u.map(frame(0.4).0, [0.0, 0.0]), (0.0, 0.0));
    }

    #[test]
    fn backwards_map_reverses_instead_of_turning_around() {
        let u = gritsbot(Mapping::RobotariumBackwards { angular_gain: PI });
        // Ahead: the same as the Robotarium map.
        assert_eq!(
            u.map(frame(0.3).0, [0.1, 0.05]),
            gritsbot(ROBOTARIUM).map(frame(0.3).0, [0.1, 0.05])
        );
        // Straight behind: backs up at full speed, no turn.
        let (v, w) = u.map(frame(0.0).0, [-0.1, 0.0]);
        assert_eq!((v, w), (-0.1, 0.0));
        // Behind and to the left: backs up, turning its back (not its front) towards it,
        // that is clockwise (ω < 0), at the gain times the angle off the back / 90°.
        let (v, w) = u.map(frame(0.0).0, [-0.1, 0.1]);
        assert!((v + 0.1).abs() < 1e-15, "{v}");
        assert!((w + PI * 0.5).abs() < 1e-12, "{w}");
    }

    #[test]
    fn projection_map_turns_at_side_over_distance() {
        let u = gritsbot(Mapping::Projection { distance: 0.05 });
        let (v, w) = u.map(frame(0.0).0, [0.1, 0.02]);
        assert_eq!(v, 0.1);
        assert!((w - 0.4).abs() < 1e-12, "{w}");
    }

    #[test]
    fn wheels_within_limits_pass_unchanged() {
        let u = gritsbot(ROBOTARIUM);
        let w = u.clamp_wheels(0.1, 1.0);
        assert_eq!(
            w,
            Motion {
                v: 0.1,
                omega: 1.0,
                saturated: false,
                over: false,
            }
        );
    }

    #[test]
    fn clamped_wheels_keep_the_curvature() {
        let u = gritsbot(ROBOTARIUM);
        for (v, omega) in [(0.5, 2.0), (0.3, -7.0), (-0.4, 1.0), (0.25, 0.0)] {
            let w = u.clamp_wheels(v, omega);
            assert!(w.saturated, "{v} {omega}");
            // The faster wheel is at its limit.
            let right = (2.0 * w.v + 0.105 * w.omega) / (2.0 * 0.016);
            let left = (2.0 * w.v - 0.105 * w.omega) / (2.0 * 0.016);
            assert!((right.abs().max(left.abs()) - 12.5).abs() < 1e-9);
            // Same curvature ω/v, same direction.
            assert!((w.omega * v - omega * w.v).abs() < 1e-12, "{w:?}");
            assert!(w.v * v >= 0.0 && w.omega * omega >= 0.0);
        }
        // Straight at full speed: exactly r·φ_max = 0.2 m/s.
        let w = u.clamp_wheels(1.0, 0.0);
        assert!((w.v - 0.2).abs() < 1e-15 && w.omega == 0.0);
        // In place: ω = 2 r φ_max / L.
        let w = u.clamp_wheels(0.0, 100.0);
        assert!(w.v.abs() < 1e-15 && (w.omega - 2.0 * 0.016 * 12.5 / 0.105).abs() < 1e-12);
    }

    #[test]
    fn command_integrates_then_caps_then_maps() {
        let u = gritsbot(ROBOTARIUM);
        // At rest facing +x, pushed along +x for 0.033 s at 3 m/s²: ṽ = 0.099 m/s.
        let w = u.command([1.0, 0.0], 0.0, [3.0, 0.0], 0.033, None);
        assert!((w.v - 0.099).abs() < 1e-15 && w.omega == 0.0 && !w.saturated);
        // The cap at 0.15 binds before the wheels do.
        let w = u.command([1.0, 0.0], 0.1, [100.0, 0.0], 0.033, Some(0.15));
        assert!((w.v - 0.15).abs() < 1e-15 && !w.saturated);
        // Without the cap the wheels clamp at 0.2.
        let w = u.command([1.0, 0.0], 0.1, [100.0, 0.0], 0.033, None);
        assert!((w.v - 0.2).abs() < 1e-15 && w.saturated);
    }

    #[test]
    fn scaling_to_the_wheels_changes_what_is_sent_not_the_motion() {
        let sends = |scale| DiffDrive {
            spec: Unicycle {
                scale_to_wheels: scale,
                ..spec(Mapping::Projection { distance: 0.02 }, 0.8)
            },
            wheel_force: 1.0,
            diameter: 0.11,
        };
        // Sideways at 0.1 m/s through a 2 cm projection asks for ω = 5 rad/s: wheels beyond
        // 12.5 rad/s, which the Robotarium counts unless the program scaled the command.
        let (raw, scaled) = (sends(false), sends(true));
        let drive = None;
        let a = raw.steer([1.0, 0.0], 0.1, [0.0, 3.0], 0.033, None, drive);
        let b = scaled.steer([1.0, 0.0], 0.1, [0.0, 3.0], 0.033, None, drive);
        assert!(a.saturated && a.over, "{a:?}");
        assert!(b.saturated && !b.over, "{b:?}");
        assert_eq!((a.v, a.omega), (b.v, b.omega));
        // Within the limits neither counts.
        let c = scaled.steer([1.0, 0.0], 0.05, [0.0, 0.0], 0.033, None, drive);
        assert!(!c.saturated && !c.over);
    }

    fn servo(max_force: Option<f64>, traction: f64) -> OnTyres<DiffDrive> {
        let a = Actuator {
            mass: 1.0,
            max_force,
            max_speed: None,
        };
        let model = UnicycleModel::new(a, spec(ROBOTARIUM, traction), 0.055);
        <UnicycleModel as RobotModel<2>>::rigid(&model, 0.5 * 0.055 * 0.055)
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
        let cmd = Motion {
            v: 0.15,
            omega: 2.0,
            saturated: false,
            over: false,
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
        let cmd = Motion {
            v: 0.2,
            omega: 0.0,
            saturated: false,
            over: false,
        };
        let none = Wrench::default();
        let straight = Turn::new(0.0, 0.001);
        let w = s.wrench(&at_rest(0.0), &cmd, &straight, &none, 0.001);
        let (f, t) = (w.force, w.torque);
        assert!((f[0] - 4.905).abs() < 1e-9 && f[1].abs() < 1e-12 && t.abs() < 1e-12);
        // Pushed sideways at 1 m/s: the grip resists with its whole μ·m·g, no more.
        let mut pose = at_rest(0.0);
        pose.v = Vector::<2>::new(0.0, 1.0);
        let still = Motion {
            v: 0.0,
            omega: 0.0,
            saturated: false,
            over: false,
        };
        let f = s.wrench(&pose, &still, &straight, &none, 0.001).force;
        assert!((f[1] + 4.905).abs() < 1e-9, "{f:?}");
        // The motors bind first when max_force is below the grip.
        let s = servo(Some(1.0), 0.5);
        let f = s.wrench(&at_rest(0.0), &cmd, &straight, &none, 0.001).force;
        assert!((f[0] - 1.0).abs() < 1e-12, "{f:?}");
        // A turn in place within the motors' torque: (F_R − F_L)·L/2 with F_R = −F_L = 0.5 N.
        let spin = Motion {
            v: 0.0,
            omega: 100.0,
            saturated: false,
            over: false,
        };
        let w = s.wrench(&at_rest(0.0), &spin, &Turn::new(100.0, 0.001), &none, 0.001);
        let (f, t) = (w.force, w.torque);
        assert!(f[0].abs() < 1e-12 && f[1].abs() < 1e-12, "{f:?}");
        assert!((t - 0.5 * 0.105).abs() < 1e-12, "{t}");
    }
}
