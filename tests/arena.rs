//! Arena walls (docs/semantics.md §2.8): no robot is ever outside, on either backend, with
//! holonomic or differential-drive robots, under force limits and every fault, checked after
//! every control step; and a robot at the largest speed the shipped scenes reach does not go
//! through a wall.

use swarmseg::swarmseg_core::Vector;
use swarmseg::swarmseg_sim::backend::Commands;
use swarmseg::swarmseg_sim::run::backend as build;
use swarmseg::swarmseg_sim::spec::Arena;
use swarmseg::swarmseg_sim::{Scene, Simulation};

/// 40 robots of 4 groups crowded into a 3 × 3 m box: curve A pulls them along a line the box
/// cuts short, the actuators are limited to `max_force` and every fault is on.
fn crowded(backend: &str, drive: &str, max_force: f64, steps: u64) -> Scene {
    Scene::from_toml_str(&format!(
        r#"
        name = "crowded-arena"
        dim = 2
        seed = 11
        steps = {steps}
        dt = 0.01
        backend = "{backend}"
        [curve]
        kind = "line"
        [groups]
        sizes = [10, 10, 10, 10]
        [init]
        kind = "uniform"
        half_extent = [1.35, 1.35]
        [robot]
        radius = 0.05
        max_force = {max_force}
        drive = "{drive}"
        [arena]
        kind = "box"
        min = [-1.5, -1.5]
        max = [1.5, 1.5]
        [faults]
        position_noise = 0.01
        message_loss = 0.2
        actuator_noise = 0.2
        random_failures = 4
        failure_step = 3000
        "#
    ))
    .unwrap()
}

/// Runs `scene` to its end, checking after every step that every robot is inside the arena:
/// on `ideal` its whole disc, exactly; on `rapier` its centre, with its disc reaching past a
/// wall by at most `tolerance` (a soft contact's give). Returns the deepest reach past a wall
/// and the wall contacts.
fn never_outside(scene: &Scene, tolerance: f64) -> (f64, u64) {
    let arena: Arena<2> = scene.arena().unwrap();
    let mut sim = Simulation::<2>::new(scene).unwrap();
    let mut deepest = 0.0f64;
    while sim.steps_done() < scene.steps() {
        sim.step().unwrap();
        for (i, q) in sim.positions().iter().enumerate() {
            let reach = arena.overreach(q);
            deepest = deepest.max(reach);
            assert!(
                reach <= tolerance,
                "{} on {:?}: robot {i} at {q:?} reaches {reach} m past a wall at step {}",
                scene.name(),
                scene.backend(),
                sim.steps_done()
            );
        }
    }
    let summary = sim.summary(0.0);
    (deepest, summary.wall_contacts.unwrap())
}

#[test]
fn no_robot_ever_leaves_the_arena() {
    // 10⁵ steps a backend, holonomic; 2·10⁴ with wheels (whose top speed is 0.2 m/s), and
    // with the force unlimited on rapier (whose bodies then reach hundreds of m/s and split
    // every sub-step into up to 32: ten times the cost of a step).
    for (backend, drive, steps, tolerance) in [
        ("ideal", "holonomic", 100_000, 0.0),
        ("rapier", "holonomic", 100_000, 0.025),
        ("ideal", "unicycle", 20_000, 0.0),
        ("rapier", "unicycle", 20_000, 0.025),
    ] {
        for max_force in [0.3, 1e9] {
            let unlimited_rapier = backend == "rapier" && max_force > 1.0;
            let steps = if unlimited_rapier { 20_000 } else { steps };
            let scene = crowded(backend, drive, max_force, steps);
            let (deepest, walls) = never_outside(&scene, tolerance);
            println!(
                "{backend} {drive}, max_force {max_force}: {walls} wall contacts, deepest {deepest:.2e} m"
            );
            assert!(walls > 0, "{backend} {drive}: the walls were reached");
        }
    }
}

/// A robot fired at a wall at the largest speed any shipped scene reaches (403 m/s, a body
/// launched by the collision potential's kN forces in `contact-scale` on rapier) and at twice
/// that: rapier's continuous collision detection, on whenever there are walls, and the
/// sub-step's splitting stop it at the wall, within 10% of `R_b` at 400 m/s; at 800 m/s the
/// backstop (`WALL_SLOP_OF_RADIUS`) bounds it.
#[test]
fn the_fastest_robot_does_not_tunnel_through_a_wall() {
    for backend in ["ideal", "rapier"] {
        for (speed, bound) in [(400.0, 0.005), (800.0, 0.025)] {
            let (worst, started) = fire_at_wall(backend, speed);
            println!("{backend} at {speed} m/s: reached {worst:.2e} m past the bound");
            assert!(
                worst <= bound,
                "{backend} at {speed} m/s: {worst} m into the wall"
            );
            assert!(started >= 1, "{backend}: it hit the wall");
        }
    }
}

/// One robot fired at `speed` from the centre of a 2 m box at its right wall, 50 steps: how far
/// its disc reached past the wall at worst, and its wall contacts.
fn fire_at_wall(backend: &str, speed: f64) -> (f64, u64) {
    let scene = Scene::from_toml_str(&format!(
        r#"
        dim = 2
        dt = 0.01
        backend = "{backend}"
        [curve]
        kind = "line"
        [groups]
        sizes = [1]
        [init]
        kind = "explicit"
        positions = [[0.0, 0.0]]
        [arena]
        kind = "box"
        min = [-1.0, -1.0]
        max = [1.0, 1.0]
        "#
    ))
    .unwrap();
    let mut b = build::<2>(&scene, &[Vector::<2>::zeros()], None);
    // One step of the acceleration that reaches `speed` (m = 1 kg), then coasting.
    let mut started = 0;
    let mut worst = 0.0f64;
    for step in 0..50 {
        let u = if step == 0 { speed / scene.dt() } else { 0.0 };
        let r = b.step(
            &Commands::of(vec![Vector::<2>::new(u, 0.0)]),
            &mut |_, q| {
                worst = worst.max(q[0].x - 0.95);
            },
        );
        started += r.wall_contacts_started as u64;
        let x = b.positions()[0].x;
        assert!(
            x < 1.0,
            "{backend}, step {step}: the robot is at x = {x}, past the wall"
        );
    }
    (worst, started)
}
