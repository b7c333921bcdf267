//! Every neighbour-query method the benchmarks compare returns exactly the same pair set —
//! swarmseg's own search (`auto` with its Verlet skin, one thread and all), the cell list, the
//! parry BVH (refit and rebuild), rapier's query pipeline, kiddo, rstar and the brute force —
//! on random and clumped clouds moving for many queries (so the skin is rebuilt and
//! re-tested), and on lattices whose neighbours sit exactly at the radius (ties: a pair at
//! exactly `r` is not a neighbour).

use crate::common;

use swarmseg::swarmseg_bench::{canonical, cloud, lattice, motion, moved, Method, Shape};
use swarmseg::swarmseg_core::{Dim, Vector};
use swarmseg::swarmseg_geometry::brute_force_pairs;
use swarmseg::swarmseg_sim::SimDim;

/// Every method on `points` (twice: a second call after motion for the incremental ones).
fn all_agree<const D: usize>(points: &[Vector<D>], r: f64, what: &str)
where
    Dim<D>: SimDim<D>,
{
    let want = brute_force_pairs(points, r);
    let after = moved(points, 0.01 * r, 9);
    let want_after = brute_force_pairs(&after, r);
    for m in Method::ALL {
        let mut q = m.build::<D>();
        assert_eq!(
            canonical(q.pairs(points, r)),
            want,
            "{} on {what} ({D}D, r = {r})",
            m.name()
        );
        assert_eq!(
            canonical(q.pairs(&after, r)),
            want_after,
            "{} on {what} after motion ({D}D, r = {r})",
            m.name()
        );
    }
}

/// Every method along 40 queries of a moving swarm (up to 5 mm per query and axis), each query
/// checked against the brute force.
fn agree_in_motion<const D: usize>(shape: Shape, n: usize)
where
    Dim<D>: SimDim<D>,
{
    for m in Method::ALL {
        let mut q = m.build::<D>();
        let mut moving = motion::<D>(shape, n);
        let r = moving.r;
        for k in 0..40 {
            let p = moving.next_positions().to_vec();
            assert_eq!(
                canonical(q.pairs(&p, r)),
                brute_force_pairs(&p, r),
                "{} on {} ({D}D), query {k}",
                m.name(),
                shape.name()
            );
        }
    }
}

#[test]
fn methods_agree_along_motion_uniform_and_clumped() {
    for shape in [Shape::Uniform, Shape::Clumped] {
        agree_in_motion::<2>(shape, 1_500);
        agree_in_motion::<3>(shape, 1_500);
    }
}

#[test]
fn methods_agree_on_random_clouds() {
    for seed in 0..3 {
        let c = cloud::<2>(3_000, seed);
        all_agree(&c.points, c.r, "a random cloud");
        let c = cloud::<3>(3_000, seed);
        all_agree(&c.points, c.r, "a random cloud");
    }
}

#[test]
fn methods_agree_with_ties_at_r() {
    for r in [1.0, 0.25, 0.1] {
        let p2 = lattice::<2>(30, r);
        all_agree(&p2, r, "a lattice");
        all_agree(&p2, r * (1.0 + 1e-12), "a lattice");
        let p3 = lattice::<3>(10, r);
        all_agree(&p3, r, "a lattice");
        all_agree(&p3, r * (1.0 + 1e-12), "a lattice");
    }
    // On the unit lattice the axis neighbours are exactly at r: none at r, all just above.
    let p2 = lattice::<2>(30, 1.0);
    assert!(brute_force_pairs(&p2, 1.0).is_empty());
    assert_eq!(brute_force_pairs(&p2, 1.0 + 1e-12).len(), 2 * 30 * 29);
    for m in Method::ALL {
        assert!(m.build::<2>().pairs(&p2, 1.0).is_empty(), "{}", m.name());
    }
}

/// Far from the origin `f32` arithmetic (rapier's) rounds coordinates by more than `10⁻⁴ r`: a
/// lattice 2 km out whose neighbours sit `5·10⁻⁵ r` inside `r` must still give every pair (the
/// tiled run snapshots of the benches reach 2 km along x).
#[test]
fn methods_agree_far_from_the_origin() {
    let r = 1.0;
    let spacing = r * (1.0 - 5e-5);
    for far in [2_000.0, -3_000.0] {
        let p2: Vec<Vector<2>> = lattice::<2>(20, spacing)
            .iter()
            .map(|p| p.add_scalar(far))
            .collect();
        all_agree(&p2, r, "a lattice 2 km out");
        let p3: Vec<Vector<3>> = lattice::<3>(8, spacing)
            .iter()
            .map(|p| p.add_scalar(far))
            .collect();
        all_agree(&p3, r, "a lattice 2 km out");
    }
}

#[test]
fn tiny_swarms() {
    for n in [0usize, 1, 2] {
        let c = cloud::<2>(n, 4);
        for m in Method::ALL {
            let got = canonical(m.build::<2>().pairs(&c.points, 100.0));
            let want: Vec<(u32, u32)> = if n == 2 { vec![(0, 1)] } else { vec![] };
            assert_eq!(got, want, "{} with {n} robots", m.name());
        }
    }
}

/// The search's method and skin change its speed, never a run: the same summary for every
/// setting (and the same as the shipped scene's).
#[test]
fn search_settings_never_change_a_run() {
    let base = common::shipped("curve-c").with_steps(3000).unwrap();
    let want = summary(&base);
    for method in ["auto", "grid", "bvh"] {
        for skin in [0.0, 0.05, 0.3, 1.0] {
            let scene = base
                .edit(|r| {
                    r.neighbors.method = Some(method.into());
                    r.neighbors.skin = Some(skin);
                })
                .unwrap();
            assert_eq!(summary(&scene), want, "method {method}, skin {skin}");
        }
    }
}

fn summary(scene: &swarmseg::swarmseg_sim::Scene) -> swarmseg::swarmseg_sim::Summary {
    let mut s = swarmseg::swarmseg_sim::run_scene(scene).unwrap();
    s.wall_s = 0.0;
    s
}

/// Above the threads' threshold the step runs on rayon's threads: the state after each step is
/// the same, bit for bit, as on one thread.
#[test]
fn threads_do_not_change_a_step() {
    let scene = swarmseg::swarmseg_bench::step_scene(
        swarmseg::swarmseg_sim::threads::PARALLEL_MIN + 500,
        2,
        swarmseg::swarmseg_sim::BackendKind::Ideal,
        swarmseg::swarmseg_bench::workload::Robots::Plain,
    );
    let one = rayon_one_thread();
    let mut a = swarmseg::swarmseg_sim::Simulation::<2>::new(&scene).unwrap();
    let mut b = swarmseg::swarmseg_sim::Simulation::<2>::new(&scene).unwrap();
    for _ in 0..4 {
        a.step().unwrap();
        one.install(|| b.step().unwrap());
        assert_eq!(a.positions(), b.positions());
        assert_eq!(a.state().distance, b.state().distance);
        assert_eq!(a.state().rank, b.state().rank);
        // The offsets drawn on the threads, each from its robot's own stream.
        assert_eq!(a.state().offset, b.state().offset);
        assert_eq!(a.state().half_width, b.state().half_width);
        assert_eq!(a.frame().pass.comm, b.frame().pass.comm);
    }
}

fn rayon_one_thread() -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
}
