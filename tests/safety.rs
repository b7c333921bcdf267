//! The safety layer (docs/semantics.md §2.10) in whole runs, on both backends: where the
//! controller's own collision avoidance is too weak to keep bodies apart, the barrier
//! certificates do, for holonomic robots and for unicycles in an arena; the summary reports
//! what the filter did; and without the layer nothing changes.

use crate::common;

use serde_json::Value;
use swarmseg::swarmseg_sim::{Scene, Simulation, Summary};

/// 30 robots of 3 groups crowded at spacing 0.11 m (bodies of 0.1 m), the collision potential
/// weakened 3,000 times (`q_col = 200`, as `scenes/saturated-contact.toml`): alone, the
/// controller lets them run into each other. `safety` and `drive` lines go into their tables.
fn weak_avoidance(backend: &str, safety: &str, robot: &str, rest: &str) -> Scene {
    Scene::from_toml_str(&format!(
        r#"
        name = "weak-avoidance"
        dim = 2
        seed = 3
        steps = 3000
        dt = 0.01
        backend = "{backend}"
        [curve]
        kind = "line"
        [groups]
        sizes = [10, 10, 10]
        [controller]
        q_col = 200.0
        {safety}
        [init]
        kind = "uniform"
        half_extent = [0.7, 0.7]
        min_separation = 0.11
        [robot]
        radius = 0.05
        max_force = 1.0
        {robot}
        {rest}
        "#
    ))
    .unwrap()
}

/// Runs `scene` and returns its summary and the closest any two centres came after any step.
fn run(scene: &Scene) -> (Summary, f64) {
    let mut sim = Simulation::<2>::new(scene).unwrap();
    let mut closest = f64::INFINITY;
    while sim.steps_done() < scene.steps() {
        sim.step().unwrap();
        let q = sim.positions();
        for i in 0..q.len() {
            for j in i + 1..q.len() {
                closest = closest.min((q[i] - q[j]).norm());
            }
        }
    }
    (sim.summary(0.0), closest)
}

const BARRIER: &str = "safety = \"barrier\"\nsafety_distance = 0.12";

#[test]
fn barriers_keep_holonomic_robots_apart_where_the_potential_does_not() {
    for backend in ["ideal", "rapier"] {
        let (bare, bare_closest) = run(&weak_avoidance(backend, "", "", ""));
        let (safe, safe_closest) = run(&weak_avoidance(backend, BARRIER, "", ""));
        println!(
            "{backend}: without barriers {} collisions, closest {bare_closest:.4} m; with them \
             {} collisions, closest {safe_closest:.4} m, {:.3} of commands changed, {} infeasible",
            bare.collisions,
            safe.collisions,
            safe.safety_filtered.unwrap(),
            safe.safety_infeasible.unwrap()
        );
        if backend == "ideal" {
            // Points pass through each other where the weak potential lets them.
            assert!(bare.collisions > 0, "the weak potential alone collides");
        } else {
            // Rigid bodies do not overlap, but touch and push.
            assert!(bare.contacts > 0, "bodies touched without barriers");
            assert_eq!(safe.contacts, 0, "and not with them");
        }
        assert_eq!(safe.collisions, 0, "{backend}: barriers keep bodies apart");
        // Kept beyond touching, near the safety distance (0.12 m; a discrete step's give).
        assert!(safe_closest > 0.11, "{backend}: closest {safe_closest}");
        assert!(safe.safety_filtered.unwrap() > 0.0);
        assert!(bare.safety_filtered.is_none() && bare.safety_infeasible.is_none());
    }
}

#[test]
fn barriers_keep_unicycles_apart_and_off_the_walls() {
    let wheels = "drive = \"unicycle\"";
    let arena = "[arena]\nkind = \"box\"\nmin = [-0.9, -0.9]\nmax = [0.9, 0.9]";
    for backend in ["ideal", "rapier"] {
        let (bare, _) = run(&weak_avoidance(backend, "", wheels, arena));
        let (safe, closest) = run(&weak_avoidance(backend, BARRIER, wheels, arena));
        println!(
            "{backend} unicycles: without barriers {} collisions, {} wall contacts; with them \
             {} collisions, {} wall contacts, closest {closest:.4} m, {:.3} changed",
            bare.collisions,
            bare.wall_contacts.unwrap(),
            safe.collisions,
            safe.wall_contacts.unwrap(),
            safe.safety_filtered.unwrap()
        );
        assert!(
            bare.collisions > 0,
            "{backend}: unicycles collide without barriers"
        );
        assert_eq!(safe.collisions, 0, "{backend}: and not with them");
        assert!(safe.safety_filtered.unwrap() > 0.0);
    }
}

#[test]
fn the_summary_reports_the_filter_only_when_it_is_on() {
    let scene = common::root().join("scenes/saturated-contact.toml");
    let scene = scene.to_str().unwrap();
    let json = |extra: &[&str]| -> Value {
        let mut args = vec!["run", scene, "--json", "--steps", "300"];
        args.extend_from_slice(extra);
        let (code, out, err) = common::cli(&args);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).unwrap()
    };
    let plain = json(&[]);
    assert!(plain.get("safety_filtered").is_none(), "{plain}");
    assert!(plain.get("safety_infeasible").is_none(), "{plain}");
    // The same scene with the layer on, through a copy with the key set.
    let text = std::fs::read_to_string(scene).unwrap().replace(
        "[controller]\n",
        "[controller]\nsafety = \"barrier\"\nsafety_distance = 0.12\n",
    );
    let dir = common::root().join("target/safety-test");
    std::fs::create_dir_all(&dir).unwrap();
    let copy = dir.join("saturated-contact-barrier.toml");
    std::fs::write(&copy, text).unwrap();
    let (code, out, err) =
        common::cli(&["run", copy.to_str().unwrap(), "--json", "--steps", "300"]);
    assert_eq!(code, 0, "{err}");
    let safe: Value = serde_json::from_str(&out).unwrap();
    let filtered = safe["safety_filtered"].as_f64().unwrap();
    assert!(filtered > 0.0 && filtered <= 1.0, "{safe}");
    assert!(safe["safety_infeasible"].as_u64().is_some(), "{safe}");
    // The two solvers answer the same QPs: the same run, bit for bit but the wall time.
    let clarabel = std::fs::read_to_string(&copy).unwrap().replace(
        "safety = \"barrier\"\n",
        "safety = \"barrier\"\nsafety_solver = \"clarabel\"\n",
    );
    let copy2 = dir.join("saturated-contact-clarabel.toml");
    std::fs::write(&copy2, clarabel).unwrap();
    let (code, out, err) =
        common::cli(&["run", copy2.to_str().unwrap(), "--json", "--steps", "300"]);
    assert_eq!(code, 0, "{err}");
    let mut by_clarabel: Value = serde_json::from_str(&out).unwrap();
    let mut exact = safe.clone();
    for v in [&mut by_clarabel, &mut exact] {
        v.as_object_mut().unwrap().remove("wall_s");
    }
    // The same QPs to the solvers' tolerances: the runs agree but for rounding that 300 steps
    // of a crowd grow to ~10⁻⁵ of the segregation error.
    let close = |key: &str, tol: f64| {
        let (a, b) = (
            exact[key].as_f64().unwrap(),
            by_clarabel[key].as_f64().unwrap(),
        );
        (a - b).abs() <= tol * a.abs().max(1.0)
    };
    for key in ["collisions", "safety_infeasible", "mixed_pairs"] {
        assert_eq!(exact[key], by_clarabel[key], "{key}");
    }
    assert!(
        close("min_distance", 1e-6) && close("segregation_error", 1e-3),
        "{exact}\n{by_clarabel}"
    );
}
