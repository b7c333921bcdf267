//! What "segregated" means (docs/semantics.md §3): hulls disjoint (`M ≤ 1e-9`), no mixed pair within `c`,
//! *and* every group one cluster. A swarm that flew apart has disjoint hulls and no mixed
//! pairs too; it is not segregated.

use crate::common;

use swarmseg::swarmseg_sim::{run_scene, BackendKind, Scene, Simulation};

/// Two groups of four, each split into two pairs 6 m apart, the groups 20 m apart: every hull
/// is disjoint from every other and no two robots of different groups are within `c`.
const SCATTERED: &str = r#"
dim = 2
steps = 1
[curve]
kind = "line"
[groups]
sizes = [4, 4]
[init]
kind = "explicit"
positions = [[0.0, 0.0], [0.0, 0.5], [6.0, 0.0], [6.0, 0.5],
             [20.0, 0.0], [20.0, 0.5], [26.0, 0.0], [26.0, 0.5]]
"#;

#[test]
fn a_scattered_swarm_with_disjoint_hulls_and_no_mixed_pairs_is_not_segregated() {
    let scene = Scene::from_toml_str(SCATTERED).unwrap();
    let sim = Simulation::<2>::new(&scene).unwrap();
    let m = sim.measures();
    assert_eq!(sim.frame().segregation_error(), 0.0);
    assert_eq!(m.mixed_pairs, Some(0));
    assert_eq!(
        sim.frame().cohesive_groups(),
        0,
        "each group is two clusters"
    );
    assert!(!m.segregated);
    // Gather each group's halves within c of each other: now it is segregated.
    let gathered = SCATTERED
        .replace("[6.0, 0.0], [6.0, 0.5]", "[0.9, 0.0], [0.9, 0.5]")
        .replace("[26.0, 0.0], [26.0, 0.5]", "[20.9, 0.0], [20.9, 0.5]");
    let sim = Simulation::<2>::new(&Scene::from_toml_str(&gathered).unwrap()).unwrap();
    assert_eq!(sim.measures().cohesive_groups, Some(2));
    assert!(sim.measures().segregated);
}

/// The Robotarium scene without its speed cap: the stiff collision term, held for the 0.033 s
/// control period, throws robots across the arena (tens of kN applied). 3,000 steps in, hulls
/// are disjoint and mixed pairs few, but groups are scattered: not segregated, on either
/// backend. (Left to its 5,000 steps, the walled swarm on rapier re-gathers in some runs,
/// seeds 2 and 9 here from step ~4,900 — segregated then, as a plot of the final state shows.)
#[test]
fn robotarium_without_its_speed_cap_flies_apart_and_is_not_segregated() {
    let text =
        std::fs::read_to_string(common::root().join("scenes/robotarium-holonomic.toml")).unwrap();
    assert!(
        text.contains("\nsteps = 5000\n"),
        "the scene's steps changed"
    );
    let text = text
        .lines()
        .filter(|l| !l.starts_with("max_speed"))
        .collect::<Vec<_>>()
        .join("\n")
        .replace("substeps = 8", "substeps = 4")
        .replace("\nsteps = 5000\n", "\nsteps = 3000\n");
    for backend in [BackendKind::Rapier, BackendKind::Ideal] {
        for seed in [1, 2, 9] {
            let scene = Scene::from_toml_str(&text)
                .and_then(|s| s.with_backend(backend)?.with_seed(seed))
                .unwrap();
            let s = run_scene(&scene).unwrap();
            assert!(s.max_applied > 1e4, "{backend:?} seed {seed}: {s:?}");
            assert!(
                !s.segregated && !s.cohesive && s.steps_to_segregation.is_none(),
                "{backend:?} seed {seed}: {s:?}"
            );
        }
    }
}

/// Curve A under 0.1 m of position noise for 60,000 steps: the swarm drifts far from the curve
/// with each group's robots metres apart. Not segregated.
#[test]
fn curve_a_under_heavy_position_noise_is_not_segregated() {
    let text = std::fs::read_to_string(common::root().join("scenes/curve-a.toml")).unwrap();
    let text = text
        .replace("steps = 20000", "steps = 60000")
        .replace("seed = 7", "seed = 1");
    let scene = Scene::from_toml_str(&format!("{text}\n[faults]\nposition_noise = 0.1\n")).unwrap();
    let s = run_scene(&scene).unwrap();
    assert!(!s.segregated && !s.cohesive, "{s:?}");
}
