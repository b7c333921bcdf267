//! The neighbour sets `C_i = { j ≠ i : ‖q_i − q_j‖ < c }` and
//! `K_i = { j ≠ i : ‖q_i − q_j‖ < c_out }` for all robots in one pass (SPEC §1).
//!
//! Each robot is a leaf box of half-extent `c/2` in a parry BVH; two boxes overlap exactly when
//! the two robots are within `c` of each other along every axis, so the tree's self-traversal
//! yields a superset of the pairs within `c`. The exact test [`within`] on the `f64` positions
//! then keeps the true pairs, and splits off those within `c_out`.

use crate::space::Space;
use swarmseg_core::{within, Dim, NeighborLists, Vector};

/// A BVH over the robots' leaf boxes (leaf `i` is robot `i`).
struct Index<const D: usize>
where
    Dim<D>: Space<D>,
{
    bvh: <Dim<D> as Space<D>>::Bvh,
    workspace: <Dim<D> as Space<D>>::Workspace,
    leaves: usize,
    updates: Vec<(<Dim<D> as Space<D>>::Aabb, u32, f32)>,
    statuses: Vec<<Dim<D> as Space<D>>::LeafStatus>,
}

impl<const D: usize> Default for Index<D>
where
    Dim<D>: Space<D>,
{
    fn default() -> Self {
        Self {
            bvh: Default::default(),
            workspace: Default::default(),
            leaves: 0,
            updates: Vec::new(),
            statuses: Vec::new(),
        }
    }
}

impl<const D: usize> Index<D>
where
    Dim<D>: Space<D>,
{
    /// Rebuilds the tree from scratch.
    fn rebuild(&mut self, points: &[Vector<D>], half: f64) {
        self.leaves = points.len();
        let leaves: Vec<_> = points
            .iter()
            .map(|p| <Dim<D>>::leaf_aabb(p, half))
            .collect();
        self.bvh = <Dim<D>>::bvh_build(&leaves);
    }

    /// Moves the leaves to the new boxes and refits the tree (topology kept; the caller
    /// rebuilds once the robots have drifted, see [`NeighborSearch`]).
    fn refit(&mut self, points: &[Vector<D>], half: f64) {
        if points.len() != self.leaves {
            return self.rebuild(points, half);
        }
        for (i, p) in points.iter().enumerate() {
            <Dim<D>>::bvh_update(&mut self.bvh, <Dim<D>>::leaf_aabb(p, half), i as u32);
        }
        <Dim<D>>::bvh_refit(&mut self.bvh, &mut self.workspace);
    }

    /// [`Self::refit`] on all threads: the leaf boxes are computed and written in parallel
    /// (parry's batch update) and the tree refitted in parallel.
    fn refit_parallel(&mut self, points: &[Vector<D>], half: f64) {
        use rayon::prelude::*;
        if points.len() != self.leaves {
            return self.rebuild(points, half);
        }
        self.updates.clear();
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| (<Dim<D>>::leaf_aabb(p, half), i as u32, 0.0))
            .collect_into_vec(&mut self.updates);
        <Dim<D>>::bvh_update_parallel(&mut self.bvh, &self.updates, &mut self.statuses);
        <Dim<D>>::bvh_refit_parallel(&mut self.bvh, &mut self.workspace);
    }
}

/// How the BVH follows moving robots between queries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BvhMode {
    /// Build the tree from scratch every query.
    Rebuild,
    /// Keep the tree's shape, move the leaves and refit the boxes (robots move little per
    /// step); rebuild once the robots have moved, on average, a quarter of the radius since the
    /// last build (a refitted tree's traversal degrades as its leaves drift: 30× slower than a
    /// fresh tree's after 40 steps of a dispersing start, measured in docs/benchmarks.md).
    #[default]
    Refit,
}

/// A reusable neighbour search over a swarm in `D` dimensions.
///
/// Single-threaded by default; [`NeighborSearch::parallel`] spreads the tree update, the
/// traversal and the exact test over rayon's threads. Both give the same pairs.
pub struct NeighborSearch<const D: usize>
where
    Dim<D>: Space<D>,
{
    tree: Index<D>,
    mode: BvhMode,
    parallel: bool,
    built: bool,
    half: f64,
    candidates: Vec<(u32, u32)>,
    /// Positions at the last rebuild (refit mode).
    anchor: Vec<Vector<D>>,
}

/// The result of one pass: `C_i` and `K_i` of every robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProximityPass {
    /// `C_i`: neighbours closer than `c` (communication).
    pub comm: NeighborLists,
    /// `K_i`: neighbours closer than `c_out` (collision avoidance).
    pub avoid: NeighborLists,
    /// Pairs `(i, j)`, `i < j`, with `c ≤ ‖q_i − q_j‖ < link`, for a pass with a link radius
    /// beyond `c` ([`NeighborSearch::pass_linked`]; empty otherwise): with `comm` they are the
    /// links of SPEC §3's cohesion in 3D, where `ℓ > c`.
    pub links: Vec<(u32, u32)>,
    /// The smallest centre distance among the pairs within `c` (`None` if there are none).
    pub min_distance: Option<f64>,
}

impl<const D: usize> Default for NeighborSearch<D>
where
    Dim<D>: Space<D>,
{
    fn default() -> Self {
        Self::new(BvhMode::default())
    }
}

impl<const D: usize> NeighborSearch<D>
where
    Dim<D>: Space<D>,
{
    /// A search that follows the robots with `mode`.
    pub fn new(mode: BvhMode) -> Self {
        Self {
            tree: Index::default(),
            mode,
            parallel: false,
            built: false,
            half: f64::NAN,
            candidates: Vec::new(),
            anchor: Vec::new(),
        }
    }

    /// Spread the work over rayon's threads (`true`) or keep it on the caller's (`false`).
    pub fn parallel(mut self, parallel: bool) -> Self {
        self.parallel = parallel;
        self
    }

    /// Candidate pairs: every pair whose leaf boxes of half-extent `r/2` overlap (a superset of
    /// the pairs within `r`), `i < j` or `i > j`, into `self.candidates`.
    /// Whether the refit mode may refit (not rebuild) for `points` at radius `r`: same radius
    /// and swarm size, and a mean displacement since the last rebuild below `r/4`.
    fn may_refit(&mut self, points: &[Vector<D>], half: f64) -> bool {
        if !(self.built && self.mode == BvhMode::Refit && half == self.half)
            || points.len() != self.anchor.len()
        {
            return false;
        }
        let moved: f64 = points
            .iter()
            .zip(&self.anchor)
            .map(|(p, a)| (p - a).norm())
            .sum();
        moved < 0.5 * half * points.len() as f64
    }

    /// Brings the tree to `points`: refit when [`Self::may_refit`] allows, else rebuild (and,
    /// in refit mode, remember the positions the drift is measured from).
    fn update_tree(&mut self, points: &[Vector<D>], half: f64) {
        let refit = self.may_refit(points, half);
        if !refit && self.mode == BvhMode::Refit {
            self.anchor.clear();
            self.anchor.extend_from_slice(points);
        }
        match (refit, self.parallel) {
            (true, true) => self.tree.refit_parallel(points, half),
            (true, false) => self.tree.refit(points, half),
            (false, _) => self.tree.rebuild(points, half),
        }
        self.built = true;
        self.half = half;
    }

    /// The candidate pairs of the current tree, on this thread, into `self.candidates`.
    fn traverse_serial(&mut self) {
        let out = &mut self.candidates;
        out.clear();
        let t = &mut self.tree;
        <Dim<D>>::bvh_overlaps(&t.bvh, &mut t.workspace, &mut |a, b| out.push((a, b)));
    }

    fn candidates(&mut self, points: &[Vector<D>], r: f64) {
        self.update_tree(points, 0.5 * r);
        if self.parallel {
            self.candidates = <Dim<D>>::bvh_overlaps_parallel(&self.tree.bvh);
            return;
        }
        self.traverse_serial();
    }

    /// Times the two tree phases of one query — updating the tree (refit, or rebuild on first
    /// use) and traversing it — and returns them with the number of candidate pairs (before
    /// the exact test). This is the breakdown docs/benchmarks.md reports.
    pub fn profile_phases(
        &mut self,
        points: &[Vector<D>],
        r: f64,
    ) -> (std::time::Duration, std::time::Duration, usize) {
        let parallel = std::mem::replace(&mut self.parallel, false);
        let start = std::time::Instant::now();
        self.update_tree(points, 0.5 * r);
        let update = start.elapsed();
        let start = std::time::Instant::now();
        self.traverse_serial();
        self.parallel = parallel;
        (update, start.elapsed(), self.candidates.len())
    }

    /// Every unordered pair with `‖q_i − q_j‖ < r`, as `(i, j)` with `i < j`, in the tree's
    /// order (the all-pairs query itself; [`Self::pairs_within`] sorts it).
    pub fn pairs_unsorted(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        self.candidates(points, r);
        let keep = |&(a, b): &(u32, u32)| {
            within(&points[a as usize], &points[b as usize], r).then_some((a.min(b), a.max(b)))
        };
        if self.parallel {
            use rayon::prelude::*;
            self.candidates.par_iter().filter_map(keep).collect()
        } else {
            self.candidates.iter().filter_map(keep).collect()
        }
    }

    /// Every unordered pair `(i, j)`, `i < j`, with `‖q_i − q_j‖ < r`, sorted.
    pub fn pairs_within(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        let mut pairs = self.pairs_unsorted(points, r);
        pairs.sort_unstable();
        pairs
    }

    /// The neighbour lists of radius `r`: `{ j ≠ i : ‖q_i − q_j‖ < r }` for every robot.
    pub fn lists_within(&mut self, points: &[Vector<D>], r: f64) -> NeighborLists {
        NeighborLists::from_pairs(points.len(), &self.pairs_within(points, r))
    }

    /// `C_i` (radius `c`) and `K_i` (radius `c_out ≤ c`) of every robot, in one pass.
    pub fn pass(&mut self, points: &[Vector<D>], c: f64, c_out: f64) -> ProximityPass {
        self.pass_linked(points, c, c_out, c)
    }

    /// [`Self::pass`], plus the pairs with `c ≤ distance < link` in [`ProximityPass::links`]
    /// (`link ≥ c`; the cohesion links of SPEC §3 where `ℓ > c`).
    pub fn pass_linked(
        &mut self,
        points: &[Vector<D>],
        c: f64,
        c_out: f64,
        link: f64,
    ) -> ProximityPass {
        debug_assert!(c_out <= c && c <= link);
        self.candidates(points, link);
        let mut comm = Vec::with_capacity(self.candidates.len());
        let mut avoid = Vec::new();
        let mut links = Vec::new();
        let mut min_sq = f64::INFINITY;
        let (c2, c_out2, link2) = (c * c, c_out * c_out, link * link);
        for &(a, b) in &self.candidates {
            let (i, j) = (a.min(b), a.max(b));
            let d2 = (points[i as usize] - points[j as usize]).norm_squared();
            if d2 < c2 {
                comm.push((i, j));
                min_sq = min_sq.min(d2);
                if d2 < c_out2 {
                    avoid.push((i, j));
                }
            } else if d2 < link2 {
                links.push((i, j));
            }
        }
        let n = points.len();
        ProximityPass {
            comm: NeighborLists::from_pairs(n, &comm),
            avoid: NeighborLists::from_pairs(n, &avoid),
            links,
            min_distance: min_sq.is_finite().then(|| min_sq.sqrt()),
        }
    }
}

/// The reference: every pair `(i, j)`, `i < j`, with `‖q_i − q_j‖ < r`, by testing all pairs.
pub fn brute_force_pairs<const D: usize>(points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            if within(&points[i], &points[j], r) {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

/// The smallest distance between two of `points` (`None` for fewer than two), found by
/// doubling the search radius from `start` until a pair turns up.
pub fn closest_pair_distance<const D: usize>(points: &[Vector<D>], start: f64) -> Option<f64>
where
    Dim<D>: Space<D>,
{
    if points.len() < 2 {
        return None;
    }
    let mut search = NeighborSearch::<D>::new(BvhMode::Rebuild);
    let mut r = start.max(1e-9);
    loop {
        let pass = search.pass(points, r, 0.0);
        if let Some(d) = pass.min_distance {
            return Some(d);
        }
        r *= 2.0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::SmallRng;
    use rand::{Rng, SeedableRng};

    fn cloud<const D: usize>(n: usize, extent: f64, seed: u64) -> Vec<Vector<D>> {
        let mut rng = SmallRng::seed_from_u64(seed);
        (0..n)
            .map(|_| Vector::<D>::from_fn(|_, _| rng.random_range(-extent..extent)))
            .collect()
    }

    /// Points on a lattice of spacing `r`: many pairs sit exactly at distance `r` (ties).
    fn lattice<const D: usize>(side: usize, r: f64) -> Vec<Vector<D>> {
        let count = side.pow(D as u32);
        (0..count)
            .map(|mut k| {
                Vector::<D>::from_fn(|_, _| {
                    let c = k % side;
                    k /= side;
                    c as f64 * r
                })
            })
            .collect()
    }

    fn check<const D: usize>(points: &[Vector<D>], r: f64)
    where
        Dim<D>: Space<D>,
    {
        let expect = brute_force_pairs(points, r);
        for mode in [BvhMode::Rebuild, BvhMode::Refit] {
            for parallel in [false, true] {
                let mut s = NeighborSearch::<D>::new(mode).parallel(parallel);
                assert_eq!(
                    s.pairs_within(points, r),
                    expect,
                    "{D}D {mode:?} {parallel}"
                );
                // Move everything a little and query again (exercises refit).
                let moved: Vec<_> = points.iter().map(|p| p.add_scalar(0.01 * r)).collect();
                assert_eq!(s.pairs_within(&moved, r), brute_force_pairs(&moved, r));
            }
        }
    }

    #[test]
    fn bvh_equals_brute_force_random_clouds() {
        for seed in 0..5 {
            check::<2>(&cloud::<2>(600, 5.0, seed), 0.5);
            check::<3>(&cloud::<3>(600, 3.0, seed), 0.6);
        }
    }

    #[test]
    fn bvh_equals_brute_force_with_ties() {
        // Lattice spacing exactly r: axis neighbours are at distance r and must be excluded;
        // a radius a hair larger must include them.
        for r in [1.0, 0.15, 0.3] {
            let p2 = lattice::<2>(12, r);
            check::<2>(&p2, r);
            check::<2>(&p2, r * (1.0 + 1e-12));
            let p3 = lattice::<3>(6, r);
            check::<3>(&p3, r);
            check::<3>(&p3, r * (1.0 + 1e-12));
        }
        let p2 = lattice::<2>(5, 1.0);
        assert!(brute_force_pairs(&p2, 1.0).is_empty());
        assert_eq!(brute_force_pairs(&p2, 1.0 + 1e-12).len(), 2 * 5 * 4);
    }

    #[test]
    fn pass_splits_comm_and_avoid() {
        let pts = cloud::<2>(400, 4.0, 11);
        let mut s = NeighborSearch::<2>::default();
        let pass = s.pass(&pts, 1.0, 0.15);
        let comm: Vec<_> = pass.comm.pairs().collect();
        let avoid: Vec<_> = pass.avoid.pairs().collect();
        assert_eq!(comm, brute_force_pairs(&pts, 1.0));
        assert_eq!(avoid, brute_force_pairs(&pts, 0.15));
        let brute_min = comm
            .iter()
            .map(|&(i, j)| (pts[i as usize] - pts[j as usize]).norm())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(pass.min_distance, Some(brute_min));
    }

    #[test]
    fn closest_pair_doubles_until_found() {
        let pts = vec![
            Vector::<3>::new(0.0, 0.0, 0.0),
            Vector::<3>::new(7.0, 0.0, 0.0),
        ];
        assert_eq!(closest_pair_distance(&pts, 0.1), Some(7.0));
        assert_eq!(closest_pair_distance(&pts[..1], 0.1), None);
    }
}
