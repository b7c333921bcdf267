//! Contacts checked against physics, apart from any swarm (issue 35): a column of robots
//! pushed into a wall carries the push to the wall and does not sink into itself, and a
//! head-on impact at the largest speed a shipped scene reaches neither tunnels nor sinks.
//! The target is the rapier backend's: at most 5% of `R_b` of penetration.

use crate::common;

use swarmseg::swarmseg_core::Vector;
use swarmseg::swarmseg_sim::backend::Commands;
use swarmseg::swarmseg_sim::run::backend;
use swarmseg::swarmseg_sim::Scene;

const RADIUS: f64 = 0.05;
/// 5% of `R_b`.
const TARGET: f64 = 0.05 * RADIUS;

/// `n` robots on a line (their discs touching), in a walled box whose left wall the first one
/// touches, on `backend`, with `physics` (extra `[physics]` lines).
fn column(n: usize, backend: &str, physics: &str) -> (Scene, Vec<Vector<2>>) {
    let start: Vec<Vector<2>> = (0..n)
        .map(|i| Vector::<2>::new(RADIUS + 2.0 * RADIUS * i as f64, 0.5))
        .collect();
    let positions: Vec<String> = start
        .iter()
        .map(|p| format!("[{}, {}]", p.x, p.y))
        .collect();
    let scene = Scene::from_toml_str(&format!(
        r#"
        dim = 2
        dt = 0.01
        backend = "{backend}"
        [curve]
        kind = "line"
        [groups]
        sizes = [{n}]
        [init]
        kind = "explicit"
        positions = [{}]
        [robot]
        radius = {RADIUS}
        [arena]
        kind = "box"
        min = [0.0, 0.0]
        max = [{}, 1.0]
        [physics]
        {physics}
        "#,
        positions.join(", "),
        2.0 * RADIUS * n as f64 + 1.0
    ))
    .unwrap();
    (scene, start)
}

/// The deepest overlap of two neighbours in the column and of the first robot into the wall.
fn sinking(q: &[Vector<2>]) -> (f64, f64) {
    let gaps = q
        .windows(2)
        .map(|w| 2.0 * RADIUS - (w[1] - w[0]).norm())
        .fold(0.0, f64::max);
    (gaps, (RADIUS - q[0].x).max(0.0))
}

#[test]
fn a_pushed_column_carries_the_push_to_the_wall_and_holds() {
    let n = 20;
    let (scene, start) = column(n, "rapier", "");
    let mut b = backend::<2>(&scene, &start, None);
    let push = 1.0; // N, on the last robot, towards the wall (m = 1 kg)
    let mut u = Commands::zeros(n);
    u.u[n - 1] = Vector::<2>::new(-push, 0.0);
    let (mut deepest, mut into_wall) = (0.0f64, 0.0f64);
    let mut forces = Vec::new();
    for step in 0..3000 {
        let r = b.step(&u, &mut |_, _| {});
        let (gap, wall) = sinking(b.positions());
        deepest = deepest.max(gap);
        into_wall = into_wall.max(wall);
        // Steady state: the last 10 s.
        if step >= 2000 {
            forces.push(r.wall_impulse / scene.dt());
        }
    }
    let mean = forces.iter().sum::<f64>() / forces.len() as f64;
    println!(
        "20-robot column: deepest gap {deepest:.2e} m, into the wall {into_wall:.2e} m, wall force {mean:.4} N"
    );
    assert!(
        deepest <= TARGET,
        "neighbours sank {deepest} m into each other"
    );
    assert!(
        into_wall <= TARGET,
        "the first robot sank {into_wall} m into the wall"
    );
    assert!(
        (mean - push).abs() <= 0.05 * push,
        "the wall takes {mean} N of the {push} N push"
    );
    // At rest: nobody moves any more.
    let moving = b.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    println!("fastest at the end: {moving:.2e} m/s");
    assert!(moving < 1e-3, "still moving at {moving} m/s");
}

/// Two robots fired at each other at `speed` each, from 1 m apart, with `physics` (extra
/// `[physics]` lines): the deepest they sink into each other, and whether they end on their
/// own sides.
fn head_on(speed: f64, physics: &str) -> (f64, bool) {
    let start = [Vector::<2>::new(1.0, 0.5), Vector::<2>::new(2.0, 0.5)];
    let (deepest, q, _) = fire(start, [speed, -speed], physics);
    (deepest, q[0].x < q[1].x)
}

/// Two robots from `start`, fired along `x` at `speeds` (one step of the acceleration that
/// reaches them, m = 1 kg, then coasting for 100 steps), with `physics`: the deepest they sank
/// into each other, where they end and how many sub-steps were split.
fn fire(start: [Vector<2>; 2], speeds: [f64; 2], physics: &str) -> (f64, Vec<Vector<2>>, usize) {
    let scene = Scene::from_toml_str(&format!(
        r#"
        dim = 2
        dt = 0.01
        backend = "rapier"
        [curve]
        kind = "line"
        [groups]
        sizes = [2]
        [init]
        kind = "explicit"
        positions = [[{}, {}], [{}, {}]]
        [robot]
        radius = {RADIUS}
        [arena]
        kind = "box"
        min = [-1000.0, -1000.0]
        max = [1000.0, 1000.0]
        [physics]
        {physics}
        "#,
        start[0].x, start[0].y, start[1].x, start[1].y
    ))
    .unwrap();
    let mut b = backend::<2>(&scene, &start, None);
    let kick = speeds.map(|s| Vector::<2>::new(s / scene.dt(), 0.0));
    let (mut deepest, mut split) = (0.0f64, 0);
    for step in 0..100 {
        let u = Commands::of(if step == 0 {
            kick.to_vec()
        } else {
            vec![Vector::<2>::zeros(); 2]
        });
        split += b
            .step(&u, &mut |_, q| {
                deepest = deepest.max(2.0 * RADIUS - (q[1] - q[0]).norm());
            })
            .split_steps;
    }
    (deepest, b.positions().to_vec(), split)
}

#[test]
fn a_head_on_impact_at_the_fastest_speed_neither_tunnels_nor_sinks() {
    // 400 m/s: rapier's own speed limit, which the unsaturated collision potential drives
    // bodies to in `scenes/contact-scale.toml` on rapier (403 m/s measured, the largest of any
    // shipped scene); and the speeds below it (a force-limited crowd's fastest bodies pass
    // 5 m/s, where the default starts to split).
    let default = "";
    let fine = "max_parts = 256";
    let pairs = "split = \"pairs\"";
    for (speed, physics, target) in [
        (1.0, default, TARGET),
        (5.0, default, TARGET),
        (50.0, default, TARGET),
        // The default (32 parts) never lets them pass, but lets them sink 6.8 mm (13.6% of
        // R_b, measured): beyond the target, as the module docs say.
        (400.0, default, 3.0 * TARGET),
        // 256 parts (the module docs' table) hold even 400 m/s within 5%.
        (400.0, fine, TARGET),
        // A pair closing head-on splits as much under the pair rule as under the fastest
        // body's.
        (50.0, pairs, TARGET),
        (400.0, pairs, 3.0 * TARGET),
    ] {
        let (deepest, apart) = head_on(speed, physics);
        println!(
            "head-on at {speed} m/s each, [{physics}]: deepest {deepest:.2e} m, still apart: {apart}"
        );
        assert!(apart, "{speed} m/s: the robots passed through each other");
        assert!(
            deepest <= target,
            "{speed} m/s [{physics}]: they sank {deepest} m into each other"
        );
    }
    // Without splitting they do pass through each other: what the splitting is for.
    let (_, apart) = head_on(50.0, "max_parts = 1");
    assert!(
        !apart,
        "with one part a 50 m/s pair tunnels (rapier's CCD ignores it)"
    );
}

/// The worst run of the contact-scale study (N = 100, 0.1 N, curve A): at step 1505 two bodies
/// closing head-on meet 3.6 mm deep because rapier recycled their pair's empty contact
/// manifold (the rapier backend's module docs, "contact recycling"). With the recycling window
/// bounded by the prediction distance the whole run stays within the 5% target.
#[test]
fn bounded_contact_recycling_removes_the_studys_deepest_overlap() {
    let text = std::fs::read_to_string(common::root().join("scenes/contact-scale.toml")).unwrap();
    let text = text
        .replace("seed = 1\n", "seed = 3898891640234728437\n")
        .replace("backend = \"ideal\"", "backend = \"rapier\"")
        .replace("mass = 1.0", "mass = 1.0\nmax_force = 0.1");
    let run = |recycling: &str, steps: u64| {
        let scene = Scene::from_toml_str(&format!(
            "{text}\n[physics]\ncontact_recycling = \"{recycling}\"\n"
        ))
        .unwrap()
        .with_steps(steps)
        .unwrap();
        swarmseg::swarmseg_sim::run_scene(&scene).unwrap()
    };
    let rapier = run("rapier", 1510);
    assert!(
        (rapier.max_penetration - 0.00361).abs() < 1e-4,
        "rapier's recycling: the 3.6 mm overlap at step 1505, got {}",
        rapier.max_penetration
    );
    let bounded = run("bounded", 100_000);
    assert!(bounded.segregated);
    assert!(
        bounded.max_penetration < TARGET,
        "bounded recycling: within 5% of R_b over the run, got {} m",
        bounded.max_penetration
    );
}

/// The pair rule splits for a pair that can meet closing fast, not for bodies that are fast
/// together: two robots side by side, 0.3 m apart, fired the same way at 50 m/s (each moving
/// 10 `R_b` a step) split every step under the fastest body's rule and never under the pairs';
/// fired at each other they split under both, no more under the pairs'.
#[test]
fn the_pair_rule_splits_only_for_pairs_that_meet() {
    let abreast = [Vector::<2>::new(0.0, 0.5), Vector::<2>::new(0.0, 0.8)];
    let (_, q_fastest, fastest) = fire(abreast, [50.0, 50.0], "");
    let (_, q_pairs, pairs) = fire(abreast, [50.0, 50.0], "split = \"pairs\"");
    assert_eq!(fastest, 100, "every step splits for a body at 50 m/s");
    assert_eq!(pairs, 0, "two bodies abreast never meet");
    // The same flight, to within the kick step (integrated in parts when it splits): 0.1% of
    // the 50 m flown.
    for (a, b) in q_fastest.iter().zip(&q_pairs) {
        assert!(
            (a - b).norm() < 0.05,
            "the same flight either way: {a} vs {b}"
        );
    }
    let facing = [Vector::<2>::new(1.0, 0.5), Vector::<2>::new(2.0, 0.5)];
    let (_, _, fastest) = fire(facing, [50.0, -50.0], "");
    let (_, _, pairs) = fire(facing, [50.0, -50.0], "split = \"pairs\"");
    assert!(pairs > 0, "a head-on pair splits under the pair rule");
    assert!(
        pairs <= fastest,
        "{pairs} split sub-steps (pairs) vs {fastest} (fastest)"
    );
}
