//! Every neighbour-query method the benchmarks compare returns exactly the same pair set —
//! swarmseg's BVH (rebuild and refit, one thread and all), rapier's query pipeline, kiddo,
//! rstar, the uniform grid and the brute force — on random clouds and on lattices whose
//! neighbours sit exactly at the radius (ties: a pair at exactly `r` is not a neighbour).

use swarmseg::swarmseg_bench::{canonical, cloud, lattice, moved, Method};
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
