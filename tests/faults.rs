//! The `[faults]` table: off by default (the paper's controller, bit for bit), seeded and
//! repeatable when on, and each fault doing what it says.

use crate::common;

use swarmseg::swarmseg_sim::{run_scene, Scene, Simulation, Summary};

fn curve_a(steps: u64, faults: &str) -> Scene {
    let text = std::fs::read_to_string(common::root().join("scenes/curve-a.toml")).unwrap();
    let text = text.replace("steps = 20000", &format!("steps = {steps}"));
    Scene::from_toml_str(&format!("{text}\n[faults]\n{faults}\n")).expect("valid scene")
}

/// Everything but the wall time.
fn same(a: &Summary, b: &Summary) -> bool {
    let mut b = b.clone();
    b.wall_s = a.wall_s;
    *a == b
}

#[test]
fn zero_faults_are_the_paper_controller() {
    let plain = common::shipped("curve-a").with_steps(3000).unwrap();
    let zero = curve_a(
        3000,
        "position_noise = 0.0\nmessage_loss = 0.0\nactuator_noise = 0.0",
    );
    assert!(same(
        &run_scene(&plain).unwrap(),
        &run_scene(&zero).unwrap()
    ));
    // And the resolved scene prints its faults back.
    let again = Scene::from_toml_str(&zero.to_toml()).unwrap();
    assert_eq!(again, zero);
}

#[test]
fn faulty_runs_repeat_and_differ_from_fault_free() {
    let faults = "position_noise = 0.01\nmessage_loss = 0.2\nactuator_noise = 0.1\nrandom_failures = 1\nfailure_step = 500";
    let a = run_scene(&curve_a(2000, faults)).unwrap();
    let b = run_scene(&curve_a(2000, faults)).unwrap();
    assert!(same(&a, &b), "same seed, same faults, same run");
    let clean = run_scene(&curve_a(2000, "")).unwrap();
    assert!(!same(&a, &clean));
    let round = curve_a(2000, faults);
    assert_eq!(Scene::from_toml_str(&round.to_toml()).unwrap(), round);
}

#[test]
fn total_message_loss_means_no_one_learns_anything() {
    // Nothing is heard: no rank rises above 0, no b is incremented or averaged.
    let scene = curve_a(500, "message_loss = 1.0");
    let mut sim = Simulation::<2>::new(&scene).unwrap();
    for _ in 0..500 {
        sim.step().unwrap();
    }
    assert!(sim.state().rank.iter().all(|&r| r == 0));
    assert!(sim.state().distance.iter().all(|&b| b == 0.0));
    let partial = curve_a(500, "message_loss = 0.5");
    let mut sim = Simulation::<2>::new(&partial).unwrap();
    for _ in 0..500 {
        sim.step().unwrap();
    }
    assert!(
        sim.state().rank.iter().any(|&r| r > 0),
        "half the messages still arrive"
    );
}

#[test]
fn a_failed_robot_brakes_and_stays_put_on_ideal() {
    // Robot 4 fails from the first step: it starts at rest and never moves.
    let scene = curve_a(800, "failures = [{ robot = 4, step = 1 }]");
    let mut sim = Simulation::<2>::new(&scene).unwrap();
    let start = sim.positions()[4];
    let other = sim.positions()[5];
    for _ in 0..800 {
        sim.step().unwrap();
    }
    assert_eq!(sim.positions()[4], start);
    assert_ne!(sim.positions()[5], other);
    // Failing later: it was moving, and with no force limit one braking sub-step stops it
    // (up to rounding): it stays where step 300 found it.
    let late = curve_a(1000, "failures = [{ robot = 4, step = 300 }]");
    let mut sim = Simulation::<2>::new(&late).unwrap();
    for _ in 0..298 {
        sim.step().unwrap();
    }
    let before = sim.positions()[4];
    sim.step().unwrap();
    let last_move = sim.positions()[4];
    assert!((last_move - before).norm() > 1e-6, "robot 4 was moving");
    for _ in 0..300 {
        sim.step().unwrap();
    }
    assert!((sim.positions()[4] - last_move).norm() < 1e-9);
}

#[test]
fn actuator_noise_stays_inside_the_force_limit() {
    let scene = curve_a(1500, "actuator_noise = 0.5")
        .edit(|r| r.robot.max_force = Some(2.0))
        .unwrap();
    let s = run_scene(&scene).unwrap();
    assert!(s.max_applied <= 2.0 + 1e-12, "{}", s.max_applied);
}

#[test]
fn position_noise_on_the_rapier_backend_runs_and_repeats() {
    let scene = curve_a(600, "position_noise = 0.02\nmessage_loss = 0.1")
        .with_backend(swarmseg::swarmseg_sim::BackendKind::Rapier)
        .unwrap();
    let a = run_scene(&scene).unwrap();
    let b = run_scene(&scene).unwrap();
    assert!(same(&a, &b));
}

#[test]
fn bad_faults_name_the_key() {
    let cases = [
        ("position_noise = -1.0", "faults.position_noise"),
        ("message_loss = 2.0", "faults.message_loss"),
        (
            "failures = [{ robot = 99, step = 1 }]",
            "faults.failures[0].robot",
        ),
        (
            "failures = [{ robot = 1, step = 1 }, { robot = 1, step = 2 }]",
            "faults.failures[1].robot",
        ),
        ("random_failures = 14", "faults.random_failures"),
        (
            "failures = [{ robot = 1, step = -1 }]",
            "faults.failures[0].step",
        ),
    ];
    for (faults, key) in cases {
        let text = std::fs::read_to_string(common::root().join("scenes/curve-a.toml")).unwrap();
        let err = Scene::from_toml_str(&format!("{text}\n[faults]\n{faults}\n")).unwrap_err();
        assert_eq!(err.key.as_deref(), Some(key), "{faults}: {err}");
    }
}
