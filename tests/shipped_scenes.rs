//! Every shipped scene segregates within its steps, with correct ranks, no collisions and the
//! segregation distances in agreement (issue: foundation, "Tests that must exist").

use crate::common;

use swarmseg::swarmseg_sim::run_scene;

fn check(name: &str) {
    let scene = common::shipped(name);
    let s = run_scene(&scene).expect("run completes");
    assert!(s.segregated, "{name}: not segregated: {s:?}");
    assert!(s.steps_to_segregation.is_some(), "{name}: {s:?}");
    assert_eq!(s.ranks_correct, Some(true), "{name}: ranks wrong: {s:?}");
    assert_eq!(s.collisions, 0, "{name}: collisions: {s:?}");
    assert!(
        s.b_spread.unwrap() <= 0.01 * s.b_mean.unwrap(),
        "{name}: b disagrees: spread {:?} mean {:?}",
        s.b_spread,
        s.b_mean
    );
    assert_eq!(s.steps, scene.steps());
    assert_eq!(s.robots, scene.robot_count());
}

#[test]
fn curve_a() {
    check("curve-a");
}

#[test]
fn curve_b() {
    check("curve-b");
}

#[test]
fn curve_c() {
    check("curve-c");
}

#[test]
fn line_3d() {
    check("line-3d");
}

#[test]
fn helicoid_3d() {
    check("helicoid-3d");
}

#[test]
fn robotarium() {
    check("robotarium");
}

#[test]
fn robotarium_holonomic() {
    check("robotarium-holonomic");
}

#[test]
fn every_scene_file_is_tested_or_valid() {
    // A scene added to scenes/ must at least load; the named ones above also run.
    for entry in std::fs::read_dir(common::root().join("scenes")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            swarmseg::swarmseg_sim::Scene::load(&path)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        }
    }
}
