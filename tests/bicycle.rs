//! Car-like robots (docs/semantics.md §2.9) on both backends against closed forms: at full
//! lock a car drives on the circle of radius `L_w / tan δ_max` through its start, straight ahead
//! on a straight line, and the steering clamp is what `steering_saturation` counts. The
//! kinematics alone (ideal) are the unit tests of `crates/swarmseg-sim/src/models/bicycle.rs`;
//! here the rapier body on its tyres is held to the same paths.

use crate::common;

use swarmseg::swarmseg_core::Vector;
use swarmseg::swarmseg_sim::backend::Commands;
use swarmseg::swarmseg_sim::run::{backend, run_scene};
use swarmseg::swarmseg_sim::{BackendKind, Scene};

/// One car at the origin heading +x (wheelbase 0.1 m, δ_max 0.5 rad), unlimited grip, alone.
fn car(backend: &str, solver_iterations: u32) -> Scene {
    Scene::from_toml_str(&format!(
        r#"
        dim = 2
        dt = 0.033
        substeps = 8
        backend = "{backend}"
        [curve]
        kind = "line"
        [groups]
        sizes = [1]
        [controller]
        c = 0.3
        c_out = 0.15
        c_in = 0.11
        [init]
        kind = "explicit"
        positions = [[0.0, 0.0]]
        headings = [0.0]
        [robot]
        radius = 0.055
        max_speed = 0.15
        drive = "bicycle"
        wheelbase = 0.1
        max_steer = 0.5
        traction = 1e6
        [physics]
        solver_iterations = {solver_iterations}
        "#
    ))
    .unwrap()
}

/// `steps` control steps of the held motion `(v, θ̇)` (through the car's steering): the path,
/// every sub-step's position.
fn drive(scene: &Scene, motion: [f64; 2], steps: usize) -> Vec<Vector<2>> {
    let start = [Vector::<2>::zeros()];
    let mut b = backend::<2>(scene, &start, Some(&[0.0]));
    let cmd = Commands {
        u: vec![Vector::<2>::zeros()],
        drive: Some(vec![Some(motion)]),
    };
    let mut path = Vec::new();
    for _ in 0..steps {
        b.step(&cmd, &mut |_, q| path.push(q[0]));
    }
    path
}

#[test]
fn full_lock_is_the_circle_of_radius_wheelbase_over_tan_delta_on_both_backends() {
    let radius = 0.1 / 0.5f64.tan();
    let centre = Vector::<2>::new(0.0, radius);
    // 300 steps of 0.033 s at 0.15 m/s: 1.5 m, more than a full circle of 1.15 m.
    for (scene, tolerance) in [
        (car("ideal", 1), 1e-12),
        (car("rapier", 1), 1e-4),
        (car("rapier", 8), 3e-3),
    ] {
        let path = drive(&scene, [0.15, 10.0], 300);
        let worst = path
            .iter()
            .map(|q| ((q - centre).norm() - radius).abs())
            .fold(0.0, f64::max);
        let name = format!(
            "{}, {} iterations",
            scene.backend().name(),
            scene.physics().solver_iterations
        );
        println!("{name}: {worst:.2e} m off the circle");
        assert!(
            worst < tolerance,
            "{name}: {worst} m off the circle of radius {radius}"
        );
        assert!(
            path.iter().any(|q| q.y > 1.9 * radius),
            "{name}: went round"
        );
    }
}

#[test]
fn straight_ahead_is_a_straight_line_on_both_backends() {
    for scene in [car("ideal", 1), car("rapier", 8)] {
        let path = drive(&scene, [0.15, 0.0], 200);
        let end = path.last().unwrap();
        assert!(
            end.y.abs() < 1e-6,
            "{}: drifted {}",
            scene.backend().name(),
            end.y
        );
        // 200 · 0.033 s at 0.15 m/s (the servo reaches the speed in a sub-step).
        assert!(
            (end.x - 0.99).abs() < 2e-3,
            "{}: {}",
            scene.backend().name(),
            end.x
        );
    }
}

/// A car told by the law to go where it cannot turn to saturates its steering, and the
/// summary counts it: two cars of one group, the formation term pulling the second square to
/// its left, towards the first.
#[test]
fn the_steering_clamp_is_counted() {
    let scene = car("ideal", 1)
        .edit(|r| {
            r.steps = Some(300);
            r.groups.as_mut().unwrap().sizes = Some(vec![2]);
            r.init.positions = Some(vec![vec![0.0, 0.0], vec![1.0, 0.0]]);
            r.init.headings = Some(vec![0.0, std::f64::consts::PI / 2.0]);
        })
        .unwrap();
    for scene in [
        scene.clone(),
        scene.with_backend(BackendKind::Rapier).unwrap(),
    ] {
        let s = run_scene(&scene).unwrap();
        let steering = s.steering_saturation.expect("a car's summary has it");
        assert!(steering > 0.0 && steering < 1.0, "{steering}");
        assert_eq!(s.wheel_saturation, None, "cars have no wheel saturation");
        let json = s.to_json();
        assert!(
            json.get("steering_saturation").is_some() && json.get("wheel_saturation").is_none()
        );
    }
}

/// The bicycle's keys are its own: refused by name under another drive, and a drive's keys
/// under the bicycle.
#[test]
fn bicycle_keys_are_checked_by_name() {
    let base = std::fs::read_to_string(common::root().join("scenes/robotarium-cars.toml")).unwrap();
    let cases = [
        (
            "max_steer = 0.7853981633974483",
            "max_steer = 1.6",
            "robot.max_steer",
            "π/2",
        ),
        (
            "wheelbase = 0.1",
            "wheelbase = 0.0",
            "robot.wheelbase",
            "greater than 0",
        ),
        (
            "lookahead = 0.05",
            "lookahead = 0.05\nwheel_radius = 0.02",
            "robot.wheel_radius",
            "only for drive = \"unicycle\"",
        ),
        // The first key of another drive is named: `traction` is both headed drives'.
        (
            "drive = \"bicycle\"",
            "drive = \"holonomic\"",
            "robot.traction",
            "only for drive = \"unicycle\" or drive = \"bicycle\"",
        ),
        (
            "drive = \"bicycle\"",
            "drive = \"unicycle\"",
            "robot.wheelbase",
            "only for drive = \"bicycle\" (drive is \"unicycle\")",
        ),
    ];
    for (from, to, key, words) in cases {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from}");
        let err = Scene::from_toml_str(&text).expect_err(to);
        assert_eq!(err.key.as_deref(), Some(key), "{to}: {err}");
        assert!(err.to_string().contains(words), "{to}: {err}");
    }
}
