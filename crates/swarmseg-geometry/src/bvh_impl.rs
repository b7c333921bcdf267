// Shared by the 2D and 3D BVH wrappers in `neighbors.rs`: `parry` is parry2d or parry3d.
use parry::bounding_volume::Aabb;
use parry::math::Vector;
use parry::partitioning::{Bvh, BvhBuildStrategy, BvhWorkspace};

const DIM: usize = parry::math::DIM;

/// The leaf box of a point: half-extent `half` around it, rounded outwards to `f32` so that the
/// box always contains the exact one.
fn leaf_aabb(p: &[f64], half: f64) -> Aabb {
    let mut mins = [0f32; DIM];
    let mut maxs = [0f32; DIM];
    for k in 0..DIM {
        mins[k] = ((p[k] - half) as f32).next_down();
        maxs[k] = ((p[k] + half) as f32).next_up();
    }
    Aabb::new(Vector::from_slice(&mins), Vector::from_slice(&maxs))
}

/// A BVH over the robots' leaf boxes.
#[derive(Default)]
pub(crate) struct Index {
    bvh: Bvh,
    workspace: BvhWorkspace,
    leaves: usize,
    updates: Vec<(Aabb, u32, f32)>,
    statuses: Vec<parry::partitioning::BvhLeafUpdateStatus>,
}

impl Index {
    /// Rebuilds the tree from scratch.
    pub(crate) fn rebuild<'a>(&mut self, points: impl ExactSizeIterator<Item = &'a [f64]>, half: f64) {
        self.leaves = points.len();
        let aabbs: Vec<Aabb> = points.map(|p| leaf_aabb(p, half)).collect();
        self.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
    }

    /// Moves the leaves to the new boxes and refits the tree (topology kept; the caller
    /// rebuilds once the robots have drifted, see `NeighborSearch`).
    pub(crate) fn refit<'a>(&mut self, points: impl ExactSizeIterator<Item = &'a [f64]>, half: f64) {
        if points.len() != self.leaves {
            return self.rebuild(points, half);
        }
        for (i, p) in points.enumerate() {
            self.bvh.insert_or_update_partially(leaf_aabb(p, half), i as u32, 0.0);
        }
        self.bvh.refit(&mut self.workspace);
    }

    /// [`Self::refit`] on all threads: the leaf boxes are computed and written in parallel
    /// (parry's batch update) and the tree refitted in parallel.
    pub(crate) fn refit_parallel(&mut self, points: &[&[f64]], half: f64) {
        use rayon::prelude::*;
        if points.len() != self.leaves {
            return self.rebuild(points.iter().copied(), half);
        }
        self.updates.clear();
        points
            .par_iter()
            .enumerate()
            .map(|(i, p)| (leaf_aabb(p, half), i as u32, 0.0))
            .collect_into_vec(&mut self.updates);
        self.bvh
            .insert_or_update_batch_partially_parallel(&self.updates, &mut self.statuses);
        self.bvh.refit_parallel(&mut self.workspace);
    }

    /// Calls `f(i, j)` for every pair of leaves whose boxes overlap.
    pub(crate) fn overlapping_pairs(&mut self, f: &mut impl FnMut(u32, u32)) {
        self.bvh.traverse_bvtt_single_tree::<false>(&mut self.workspace, f);
    }

    /// The pairs of [`Self::overlapping_pairs`], traversed on all threads (same order).
    pub(crate) fn overlapping_pairs_parallel(&self) -> Vec<(u32, u32)> {
        self.bvh.traverse_bvtt_single_tree_parallel::<false>()
    }
}
