//! The parry BVH as a neighbour search: each robot a leaf box of half-extent `r/2`; two boxes
//! overlap exactly when the two robots are within `r` of each other along every axis, so the
//! tree's self-traversal yields a superset of the pairs within `r`, which the exact test
//! [`within`] on the `f64` positions then filters.
//!
//! The tree follows moving robots by refitting ([`BvhMode::Refit`]) or is rebuilt every query
//! ([`BvhMode::Rebuild`]).

use crate::space::Space;
use swarmseg_core::{within, Dim, Vector};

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
    /// rebuilds once the robots have drifted, see `BvhSearch`).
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

/// The BVH half of a [`super::NeighborSearch`]: the tree, how it follows the robots, and the
/// candidate buffer.
pub(crate) struct BvhSearch<const D: usize>
where
    Dim<D>: Space<D>,
{
    tree: Index<D>,
    pub(crate) mode: BvhMode,
    built: bool,
    half: f64,
    candidates: Vec<(u32, u32)>,
    /// Positions at the last rebuild (refit mode).
    anchor: Vec<Vector<D>>,
}

impl<const D: usize> BvhSearch<D>
where
    Dim<D>: Space<D>,
{
    pub(crate) fn new(mode: BvhMode) -> Self {
        Self {
            tree: Index::default(),
            mode,
            built: false,
            half: f64::NAN,
            candidates: Vec::new(),
            anchor: Vec::new(),
        }
    }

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
    fn update_tree(&mut self, points: &[Vector<D>], half: f64, parallel: bool) {
        let refit = self.may_refit(points, half);
        if !refit && self.mode == BvhMode::Refit {
            self.anchor.clear();
            self.anchor.extend_from_slice(points);
        }
        match (refit, parallel) {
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

    /// Every unordered pair with `‖q_i − q_j‖ < r`, as `(i, j)` with `i < j`, in the tree's
    /// order; `parallel` spreads the tree update, the traversal and the exact test over
    /// rayon's threads (same pairs).
    pub(crate) fn pairs(
        &mut self,
        points: &[Vector<D>],
        r: f64,
        parallel: bool,
    ) -> Vec<(u32, u32)> {
        self.update_tree(points, 0.5 * r, parallel);
        let keep = |&(a, b): &(u32, u32)| {
            within(&points[a as usize], &points[b as usize], r).then_some((a.min(b), a.max(b)))
        };
        if parallel {
            use rayon::prelude::*;
            self.candidates = <Dim<D>>::bvh_overlaps_parallel(&self.tree.bvh);
            self.candidates.par_iter().filter_map(keep).collect()
        } else {
            self.traverse_serial();
            self.candidates.iter().filter_map(keep).collect()
        }
    }

    /// Times the two tree phases of one query — updating the tree (refit, or rebuild on first
    /// use) and traversing it — and returns them with the number of candidate pairs (before
    /// the exact test).
    pub(crate) fn profile_phases(
        &mut self,
        points: &[Vector<D>],
        r: f64,
    ) -> (std::time::Duration, std::time::Duration, usize) {
        let start = std::time::Instant::now();
        self.update_tree(points, 0.5 * r, false);
        let update = start.elapsed();
        let start = std::time::Instant::now();
        self.traverse_serial();
        (update, start.elapsed(), self.candidates.len())
    }
}
