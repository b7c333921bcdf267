//! The rapier backend: rigid bodies with real contacts, force actuation and saturation.

use crate::common;

use swarmseg::swarmseg_sim::observer::{Frame, Observer, ObserverError};
use swarmseg::swarmseg_sim::{run_scene, BackendKind, Scene, Simulation};

fn on_rapier(name: &str) -> Scene {
    common::shipped(name)
        .with_backend(BackendKind::Rapier)
        .unwrap()
}

#[test]
fn robotarium_on_rapier_segregates_without_contact() {
    let s = run_scene(&on_rapier("robotarium-holonomic")).unwrap();
    assert_eq!(s.backend, "rapier");
    assert!(s.segregated && s.ranks_correct == Some(true), "{s:?}");
    assert_eq!(s.contacts, 0, "{s:?}");
    assert_eq!(s.collisions, 0, "{s:?}");
}

#[test]
fn helicoid_on_rapier_segregates_without_contact() {
    let s = run_scene(&on_rapier("helicoid-3d")).unwrap();
    assert_eq!(s.dim, 3);
    assert!(s.segregated && s.ranks_correct == Some(true), "{s:?}");
    assert_eq!(s.contacts, 0, "{s:?}");
}

/// Checks at every step that no applied force exceeds the limit, and records the deepest
/// overlap of two bodies actually seen.
struct SaturationWatch {
    max_force: f64,
    radius: f64,
    steps_at_limit: u64,
    deepest: f64,
}

impl<const D: usize> Observer<D> for SaturationWatch {
    fn step(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        let applied = f.report.max_applied;
        assert!(
            applied <= self.max_force,
            "step {}: applied {applied} N > {} N",
            f.step,
            self.max_force
        );
        if applied >= self.max_force * (1.0 - 1e-6) {
            self.steps_at_limit += 1;
        }
        for (i, j) in f.pass.avoid.pairs() {
            let d = (f.positions[i as usize] - f.positions[j as usize]).norm();
            self.deepest = self.deepest.max(2.0 * self.radius - d);
        }
        Ok(())
    }
}

/// Runs a 2D scene under a [`SaturationWatch`] at its `max_force`.
fn watched(scene: &Scene) -> (swarmseg::swarmseg_sim::Summary, SaturationWatch) {
    let mut watch = SaturationWatch {
        max_force: scene.robot().max_force.expect("a saturated scene"),
        radius: scene.robot().radius,
        steps_at_limit: 0,
        deepest: 0.0,
    };
    let s = Simulation::<2>::new(scene)
        .unwrap()
        .run(&mut watch)
        .unwrap();
    (s, watch)
}

#[test]
fn saturation_holds_every_step_and_the_swarm_still_segregates() {
    // The controller asks for up to ~180 N here.
    // In the open plane (the twin scene without its walls, where a swarm this slow pins
    // robots to a wall).
    let scene = on_rapier("robotarium-holonomic")
        .edit(|r| {
            r.robot.max_force = Some(0.05);
            r.arena = None;
        })
        .unwrap();
    let (s, watch) = watched(&scene);
    assert_eq!(
        s.max_applied, 0.05,
        "reported in f64, never above the limit"
    );
    assert!(
        watch.steps_at_limit > 100,
        "the limit was actually reached: {}",
        watch.steps_at_limit
    );
    // Clamped 3,600-fold, the swarm is slower but still ends segregated, as one cluster per
    // group; bodies touch (saturated avoidance cannot always stop them) but never overlap.
    assert!(
        s.segregated && s.cohesive && s.ranks_correct == Some(true),
        "{s:?}"
    );
    assert!(s.contacts > 0, "{s:?}");
    assert_eq!(s.collisions, 0, "{s:?}");
}

#[test]
fn weak_avoidance_and_tight_saturation_make_real_contacts() {
    let scene = common::shipped("saturated-contact");
    assert_eq!(scene.backend(), BackendKind::Rapier);
    let (s, watch) = watched(&scene);
    assert!(s.contacts > 0, "bodies should touch: {s:?}");
    assert!(
        s.max_contact_force > 0.0 && s.contact_impulse > 0.0,
        "{s:?}"
    );
    // Rigid bodies do not interpenetrate beyond the reported bound, and the bound is small.
    assert!(
        watch.deepest <= s.max_penetration + 1e-12,
        "seen {} > reported {}",
        watch.deepest,
        s.max_penetration
    );
    assert!(s.max_penetration < 0.1 * scene.robot().radius, "{s:?}");
    // The same scene on point masses overlaps: that is what rigid bodies add.
    let ideal = scene.with_backend(BackendKind::Ideal).unwrap();
    let si = run_scene(&ideal).unwrap();
    assert!(
        si.collisions > 0 && si.max_penetration > s.max_penetration,
        "{si:?}"
    );
}

/// Tolerance of the rapier-vs-ideal comparison over 500 contact-free steps (`curve-a`, rapier
/// with one solver iteration so that both integrate each sub-step with one semi-implicit Euler
/// step of the same held force). What is left is rounding: rapier works in `f32` (≈1.2e-7
/// relative, 2.4e-7 m at 2 m) and the ideal backend in `f64`, and the damped dynamics carry it
/// along. Measured: 2.7e-6 m with one sub-step. 1e-4 m leaves a factor ≈40 for other platforms
/// and is 1/500 of the 5 cm avoidance band. (With rapier's default 4 solver iterations rapier
/// integrates each step in 4 sub-steps of its own, an O(h²·u) difference per step that the
/// random offsets amplify: 0.17 m after 500 steps. That is a different integrator, not a
/// disagreement.)
const AGREEMENT_TOLERANCE: f64 = 1e-4;

/// Both backends mean the same by `dt` and `substeps` (docs/semantics.md §1): the controller runs once per
/// control step and its command is held for `dt`, integrated in `substeps` sub-steps; so with
/// no contact the trajectories agree to rounding whatever the number of sub-steps.
#[test]
fn rapier_and_ideal_agree_without_contact_for_any_substeps() {
    for substeps in [1, 4] {
        let ideal = common::shipped("curve-a")
            .edit(|r| {
                r.steps = Some(500);
                r.substeps = Some(substeps);
            })
            .unwrap();
        // One solver iteration: rapier's step is then one semi-implicit Euler step, like
        // ideal's sub-step.
        let rapier = ideal
            .edit(|r| {
                r.backend = Some("rapier".into());
                r.physics.solver_iterations = Some(1);
            })
            .unwrap();
        let mut a = Simulation::<2>::new(&ideal).unwrap();
        let mut b = Simulation::<2>::new(&rapier).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..500 {
            a.step().unwrap();
            b.step().unwrap();
            for (p, q) in a.positions().iter().zip(b.positions()) {
                worst = worst.max((p - q).norm());
            }
            assert_eq!(b.frame().report.contacts_started, 0);
        }
        assert!(
            worst < AGREEMENT_TOLERANCE,
            "{substeps} sub-steps: largest deviation {worst} m"
        );
        assert!(worst > 0.0, "the backends are different code paths");
        eprintln!(
            "rapier vs ideal, {substeps} sub-steps, 500 steps: largest deviation {worst:.3e} m"
        );
    }
}
