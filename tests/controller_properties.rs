//! Property tests of the controller for any finite inputs: `u` stays finite, `r` never
//! decreases, the lowest group keeps `r = 0`, `W ≤ W_max`, and consensus conserves the sum of
//! `b` (it changes only by the `δ_b` increments).

use proptest::prelude::*;
use rand::rngs::SmallRng;
use rand::SeedableRng;
use swarmseg::swarmseg_core::controller::{control, desired_points, update_estimates};
use swarmseg::swarmseg_core::{
    ControllerParams, ControllerState, Model, NamedCurve, NeighborLists, Topology, TopologyKind,
    Vector,
};
use swarmseg::swarmseg_geometry::brute_force_pairs;

fn lists<const D: usize>(q: &[Vector<D>], r: f64) -> NeighborLists {
    NeighborLists::from_pairs(q.len(), &brute_force_pairs(q, r))
}

fn check<const D: usize>(
    keys: Vec<i64>,
    coords: Vec<f64>,
    vel: Vec<f64>,
    seed: u64,
    steps: usize,
    u_max: Option<f64>,
) -> Result<(), TestCaseError> {
    let n = keys.len();
    let curve = if D == 2 {
        NamedCurve::Lissajous
    } else {
        NamedCurve::Helicoid
    };
    let params = ControllerParams {
        u_max,
        ..ControllerParams::default()
    };
    let mut rng = SmallRng::seed_from_u64(seed);
    let model: Model<D> = Model {
        topology: Topology::build(TopologyKind::RandomTree { extra_edges: 0 }, n, &mut rng)
            .unwrap(),
        hierarchy: keys.clone(),
        params: params.clone(),
        curve: Box::new(curve),
    };
    let lowest = *keys.iter().min().unwrap();
    let q: Vec<Vector<D>> = (0..n)
        .map(|i| Vector::<D>::from_fn(|k, _| coords[i * 3 + k]))
        .collect();
    let v: Vec<Vector<D>> = (0..n)
        .map(|i| Vector::<D>::from_fn(|k, _| vel[i * 3 + k]))
        .collect();
    let mut state = ControllerState::<D>::new(n, seed);
    let mut desired = Vec::new();
    let mut u = vec![Vector::<D>::zeros(); n];
    let dt = 0.01;
    for _ in 0..steps {
        let comm = lists(&q, params.c);
        let avoid = lists(&q, params.c_out);
        let before_r = state.rank.clone();
        let before_sum: f64 = state.distance.iter().sum();
        let events = update_estimates(&model, &mut state, &comm, dt);
        let after_sum: f64 = state.distance.iter().sum();
        let expected = before_sum + params.delta_b * events.distance_increments as f64;
        prop_assert!(
            (after_sum - expected).abs() <= 1e-9 * (1.0 + expected.abs()),
            "sum of b {after_sum} vs {expected}"
        );
        for i in 0..n {
            prop_assert!(state.rank[i] >= before_r[i], "r decreased");
            if keys[i] == lowest {
                prop_assert_eq!(state.rank[i], 0, "lowest group left r = 0");
            }
            prop_assert!(state.half_width[i] <= params.w_max() + 1e-15);
            prop_assert!(state.offset[i].amax() <= state.half_width[i] + 1e-15);
        }
        desired_points(&model, &state, &mut desired);
        control(&model, &desired, &q, &v, &avoid, &mut u);
        for ui in &u {
            prop_assert!(ui.iter().all(|x| x.is_finite()), "u not finite: {ui:?}");
            if let Some(max) = u_max {
                prop_assert!(ui.norm() <= max * (1.0 + 1e-12));
            }
        }
    }
    Ok(())
}

fn swarm() -> impl Strategy<Value = (Vec<i64>, Vec<f64>, Vec<f64>)> {
    (1usize..14).prop_flat_map(|n| {
        (
            prop::collection::vec(-3i64..4, n),
            // Clustered positions (many pairs within c and c_out, some coincident).
            prop::collection::vec(prop_oneof![-1.5f64..1.5, Just(0.0), Just(0.05)], n * 3),
            prop::collection::vec(-5.0f64..5.0, n * 3),
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn controller_invariants_2d((keys, coords, vel) in swarm(), seed in any::<u64>(), u_max in prop::option::of(0.1f64..50.0)) {
        check::<2>(keys, coords, vel, seed, 25, u_max)?;
    }

    #[test]
    fn controller_invariants_3d((keys, coords, vel) in swarm(), seed in any::<u64>(), u_max in prop::option::of(0.1f64..50.0)) {
        check::<3>(keys, coords, vel, seed, 25, u_max)?;
    }
}
