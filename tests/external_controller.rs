//! The seam the Python API stands on, from Rust: an outside controller in place of the
//! built-in law ([`ExternalController`]), the run-time-dimension handle ([`AnySimulation`]),
//! and scene edits by a sweep's dotted keys ([`Scene::with_values`]).

use crate::common;

use swarmseg::swarmseg_core::Vector;
use swarmseg::swarmseg_sim::{
    AnySimulation, ControllerFailure, ExternalController, Frame, Host, Observation, SimDim,
    SimError, Simulation,
};

/// An outside controller that computes the built-in `santos2014` law itself (the same
/// arithmetic as `swarmseg_core::santos2014::control`, global neighbourhood): the two runs
/// must be the same run.
#[test]
fn an_outside_law_equal_to_the_builtin_gives_the_same_run() {
    let scene = common::shipped("santos2014-paper").with_steps(200).unwrap();
    let types: Vec<i64> = scene.hierarchy_keys();
    let (alpha, same, other) = (24.0, 2.0, 5.0);
    let mut law = |obs: &Observation<'_, 2>, u: &mut [Vector<2>]| {
        let (q, v) = (obs.positions, obs.velocities);
        let n = q.len();
        let v_sum: Vector<2> = v.iter().sum();
        for i in 0..n {
            let mut ui = -(v[i] * n as f64 - v_sum);
            for j in 0..n {
                if j != i {
                    let d = if types[i] == types[j] { same } else { other };
                    ui += swarmseg::swarmseg_core::santos2014::pair_force(&(q[i] - q[j]), d, alpha);
                }
            }
            u[i] = ui;
        }
        Ok(())
    };
    let mut builtin = Simulation::<2>::new(&scene).unwrap();
    let mut outside = Simulation::<2>::new(&scene).unwrap();
    for _ in 0..200 {
        builtin.step().unwrap();
        outside.step_with(Some(&mut law)).unwrap();
    }
    assert_eq!(builtin.positions(), outside.positions());
    let (a, b) = (builtin.summary(0.0), outside.summary(0.0));
    assert_eq!(a.to_json(), b.to_json());
}

#[test]
fn a_failing_controller_stops_the_run_at_its_step() {
    let scene = common::shipped("curve-a").with_steps(10).unwrap();
    let mut sim = Simulation::<2>::new(&scene).unwrap();
    let mut seen = Vec::new();
    let mut law = |obs: &Observation<'_, 2>, u: &mut [Vector<2>]| {
        seen.push((obs.step, obs.desired.is_some(), obs.neighbors.len()));
        if obs.step == 3 {
            return Err(ControllerFailure::new("no idea"));
        }
        u.fill(Vector::<2>::zeros());
        Ok(())
    };
    let err = (0..10)
        .find_map(|_| sim.step_with(Some(&mut law)).err())
        .expect("the third step fails");
    assert!(matches!(err, SimError::Controller { step: 3, .. }), "{err}");
    assert_eq!(err.to_string(), "the controller failed at step 3: no idea");
    assert_eq!(sim.steps_done(), 2);
    assert_eq!(seen, vec![(1, true, 13), (2, true, 13), (3, true, 13)]);
}

/// A host that pushes every robot with a constant acceleration and counts the frames.
struct Push {
    a: f64,
    frames: u64,
}

impl<const D: usize> ExternalController<D> for Push {
    fn command(
        &mut self,
        _: &Observation<'_, D>,
        u: &mut [Vector<D>],
    ) -> Result<(), ControllerFailure> {
        u.fill(Vector::<D>::from_element(self.a));
        Ok(())
    }
}

impl Host for Push {
    fn controller<const D: usize>(&mut self) -> Option<&mut dyn ExternalController<D>>
    where
        swarmseg::swarmseg_core::Dim<D>: SimDim<D>,
    {
        Some(self)
    }
    fn observe<const D: usize>(
        &mut self,
        _: &Frame<'_, D>,
    ) -> Result<(), swarmseg::swarmseg_sim::ObserverError>
    where
        swarmseg::swarmseg_core::Dim<D>: SimDim<D>,
    {
        self.frames += 1;
        Ok(())
    }
}

#[test]
fn any_simulation_steps_either_dimension_with_flat_state() {
    for (name, dim) in [("curve-a", 2), ("helicoid-3d", 3)] {
        let scene = common::shipped(name).with_steps(30).unwrap();
        let mut sim = AnySimulation::new(&scene).unwrap();
        assert_eq!(sim.dim(), dim);
        let q0 = sim.positions();
        assert_eq!(q0.len(), sim.len() * dim);
        let mut host = Push { a: 0.1, frames: 0 };
        assert_eq!(sim.advance(20, &mut host).unwrap(), 20);
        assert_eq!(
            sim.advance(20, &mut host).unwrap(),
            10,
            "stops at the scene's end"
        );
        assert_eq!(host.frames, 30);
        // Semi-implicit Euler from rest (ideal backend): q = q0 + a dt² k(k+1)/2, v = a k dt.
        let (k, dt) = (30.0, scene.dt());
        for (q, q0) in sim.positions().iter().zip(&q0) {
            assert!((q - q0 - 0.1 * dt * dt * k * (k + 1.0) / 2.0).abs() < 1e-12);
        }
        for v in sim.velocities() {
            assert!((v - 0.1 * k * dt).abs() < 1e-12);
        }
        let (offsets, _) = sim.neighbors();
        assert_eq!(offsets.len(), sim.len() + 1);
    }
}

#[test]
fn dotted_edits_are_validated_and_name_their_key() {
    let scene = common::shipped("curve-a");
    let f = |k: &str, v: toml::Value| scene.with_values(&[(k.to_string(), v)]);
    let edited = f("robot.max_force", toml::Value::Float(0.3)).unwrap();
    assert_eq!(edited.robot().max_force, Some(0.3));
    let err = f("robot.max_force", toml::Value::Float(-1.0)).unwrap_err();
    assert_eq!(err.key.as_deref(), Some("robot.max_force"));
    let err = f("robot.wings", toml::Value::Integer(2)).unwrap_err();
    assert_eq!(err.key.as_deref(), Some("robot.wings"));
    let err = f("controller.c", toml::Value::String("far".into())).unwrap_err();
    assert_eq!(err.key.as_deref(), Some("controller.c"), "{err}");
    let err = f("robot..mass", toml::Value::Float(1.0)).unwrap_err();
    assert_eq!(err.key.as_deref(), Some("robot..mass"));
}
