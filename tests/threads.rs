//! `[physics] threads` (docs/semantics.md §5.2): a run is the same, bit for bit, on any number of
//! rapier threads, and a build without rapier's threads refuses more than one by name.
//!
//! The comparison needs rapier built with its `parallel` feature, so it runs in that build only
//! (`cargo test --release --features parallel --test threads`, a step of `.ci/run`); the refusal
//! is what the default build shows.

mod common;

use swarmseg::swarmseg_sim::{BackendKind, Scene};

/// A force-limited crowd (contact-scale's base at 300 robots in a 4 m box, 1 N): hundreds of
/// contacts every step, so the solver's order would show in the poses at once.
fn crowd(threads: i64) -> Result<Scene, swarmseg::swarmseg_sim::SceneError> {
    let values: Vec<(String, toml::Value)> = [
        ("groups.sizes", toml::Value::try_from([30; 10]).unwrap()),
        (
            "init.half_extent",
            toml::Value::try_from([2.0, 2.0]).unwrap(),
        ),
        ("robot.max_force", toml::Value::Float(1.0)),
        ("steps", toml::Value::Integer(400)),
        ("physics.threads", toml::Value::Integer(threads)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    common::shipped("contact-scale")
        .with_backend(BackendKind::Rapier)
        .unwrap()
        .with_values(&values)
}

#[cfg(feature = "parallel")]
#[test]
fn a_run_is_the_same_on_any_number_of_rapier_threads() {
    use swarmseg::swarmseg_sim::observer::NoObserver;
    use swarmseg::swarmseg_sim::Simulation;

    let run = |threads: i64| {
        let mut sim = Simulation::<2>::new(&crowd(threads).unwrap()).unwrap();
        let mut s = sim.run(&mut NoObserver).unwrap();
        s.wall_s = 0.0;
        let poses: Vec<[u64; 2]> = sim
            .positions()
            .iter()
            .map(|p| [p.x.to_bits(), p.y.to_bits()])
            .collect();
        (serde_json::to_string(&s).unwrap(), poses)
    };
    let (one, poses_one) = run(1);
    assert!(
        one.contains("\"contacts\":") && !one.contains("\"contacts\":0,"),
        "{one}"
    );
    for threads in [2, 3] {
        let (many, poses_many) = run(threads);
        assert_eq!(one, many, "summary on 1 thread vs {threads}");
        assert!(poses_one == poses_many, "poses on 1 thread vs {threads}");
    }
    // Built and run on a thread of a pool of as many threads as the scene asks, rapier forks
    // from that thread instead of going to a pool of its own (docs/semantics.md §5.2).
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let (forked, poses_forked) = pool.install(|| run(2));
    assert_eq!(
        one, forked,
        "summary on 1 thread vs 2 forked from the run's pool"
    );
    assert!(poses_one == poses_forked, "poses on 1 thread vs 2 forked");
}

#[cfg(not(feature = "parallel"))]
#[test]
fn more_than_one_rapier_thread_is_refused_by_name_in_this_build() {
    assert!(crowd(1).is_ok());
    let e = crowd(2).unwrap_err().to_string();
    assert!(
        e.starts_with("`physics.threads`: 2 threads for rapier, but this build")
            && e.contains("--features parallel"),
        "{e}"
    );
}
