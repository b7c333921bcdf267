//! What differs between 2D and 3D in the geometry, hung on the dimension type
//! [`Dim<D>`](swarmseg_core::Dim): parry's crate (parry2d or parry3d) for the BVH, and the
//! convex-hull algebra (polygon clipping in 2D, polytope intersection in 3D, [`crate::hull`]).
//!
//! [`Space<D>`] is implemented for `Dim<2>` and `Dim<3>`; the BVH search
//! ([`crate::neighbors`]) and the measures ([`crate::measures`]) are written once over it.
//! The BVH methods are thin delegations to parry, identical in both dimensions but for the
//! crate, so they are stamped out by one macro ([`parry_bvh`]).

use swarmseg_core::{Dim, Select, Vector};

/// The parry types and hull algebra of dimension `D`.
pub trait Space<const D: usize>: Select<D> {
    /// parry's axis-aligned box (`f32`).
    type Aabb: Copy + Send + Sync;
    /// parry's BVH.
    type Bvh: Default + Send + Sync;
    /// parry's traversal and refit scratch space.
    type Workspace: Default + Send + Sync;
    /// What parry's batch update says of each leaf.
    type LeafStatus: Send + Sync;
    /// A convex hull with a non-empty interior.
    type Hull: Clone + Send + Sync;

    /// The box `p ± half` on every axis, rounded outwards to `f32` so that it always contains
    /// the exact one.
    fn leaf_aabb(p: &Vector<D>, half: f64) -> Self::Aabb;
    /// A tree over `leaves` (leaf `i` is robot `i`), built from scratch (binned SAH).
    fn bvh_build(leaves: &[Self::Aabb]) -> Self::Bvh;
    /// Moves leaf `index` to `leaf` (the tree's shape is kept until [`Self::bvh_refit`]).
    fn bvh_update(bvh: &mut Self::Bvh, leaf: Self::Aabb, index: u32);
    /// Refits every inner box to its children.
    fn bvh_refit(bvh: &mut Self::Bvh, workspace: &mut Self::Workspace);
    /// [`Self::bvh_update`] for every `(leaf, index, margin)`, on all threads.
    fn bvh_update_parallel(
        bvh: &mut Self::Bvh,
        updates: &[(Self::Aabb, u32, f32)],
        statuses: &mut Vec<Self::LeafStatus>,
    );
    /// [`Self::bvh_refit`] on all threads.
    fn bvh_refit_parallel(bvh: &mut Self::Bvh, workspace: &mut Self::Workspace);
    /// Calls `f(i, j)` for every pair of leaves whose boxes overlap.
    fn bvh_overlaps(bvh: &Self::Bvh, workspace: &mut Self::Workspace, f: &mut impl FnMut(u32, u32));
    /// The pairs of [`Self::bvh_overlaps`], traversed on all threads.
    fn bvh_overlaps_parallel(bvh: &Self::Bvh) -> Vec<(u32, u32)>;

    /// The hull of `points` (given relative to `origin`, which keeps parry's `f32` precise),
    /// or `None` if it has no interior (the points do not span `D` dimensions).
    fn hull(points: &[Vector<D>], origin: &Vector<D>) -> Option<Self::Hull>;
    /// The area (2D) or volume (3D) of the intersection of two hulls built with one origin.
    fn intersection(a: &Self::Hull, b: &Self::Hull) -> f64;
    /// The hull's lower and upper corners, relative to its origin.
    fn bounds(h: &Self::Hull) -> (Vector<D>, Vector<D>);
    /// The hull as line strips to draw (2D: its closed ring; 3D: one strip per edge), in
    /// absolute coordinates for the `origin` it was built with.
    fn outline(h: &Self::Hull, origin: &Vector<D>) -> Vec<Vec<Vector<D>>>;
}

/// The BVH half of a [`Space`] impl: every method a one-line delegation to `$parry`.
macro_rules! parry_bvh {
    ($parry:ident, $d:literal) => {
        type Aabb = $parry::bounding_volume::Aabb;
        type Bvh = $parry::partitioning::Bvh;
        type Workspace = $parry::partitioning::BvhWorkspace;
        type LeafStatus = $parry::partitioning::BvhLeafUpdateStatus;

        fn leaf_aabb(p: &Vector<$d>, half: f64) -> Self::Aabb {
            let lo = p.map(|x| ((x - half) as f32).next_down());
            let hi = p.map(|x| ((x + half) as f32).next_up());
            Self::Aabb::new(
                $parry::math::Vector::from_slice(lo.as_slice()),
                $parry::math::Vector::from_slice(hi.as_slice()),
            )
        }
        fn bvh_build(leaves: &[Self::Aabb]) -> Self::Bvh {
            Self::Bvh::from_leaves($parry::partitioning::BvhBuildStrategy::Binned, leaves)
        }
        fn bvh_update(bvh: &mut Self::Bvh, leaf: Self::Aabb, index: u32) {
            bvh.insert_or_update_partially(leaf, index, 0.0);
        }
        fn bvh_refit(bvh: &mut Self::Bvh, workspace: &mut Self::Workspace) {
            bvh.refit(workspace);
        }
        fn bvh_update_parallel(
            bvh: &mut Self::Bvh,
            updates: &[(Self::Aabb, u32, f32)],
            statuses: &mut Vec<Self::LeafStatus>,
        ) {
            bvh.insert_or_update_batch_partially_parallel(updates, statuses);
        }
        fn bvh_refit_parallel(bvh: &mut Self::Bvh, workspace: &mut Self::Workspace) {
            bvh.refit_parallel(workspace);
        }
        fn bvh_overlaps(
            bvh: &Self::Bvh,
            workspace: &mut Self::Workspace,
            f: &mut impl FnMut(u32, u32),
        ) {
            bvh.traverse_bvtt_single_tree::<false>(workspace, f);
        }
        fn bvh_overlaps_parallel(bvh: &Self::Bvh) -> Vec<(u32, u32)> {
            bvh.traverse_bvtt_single_tree_parallel::<false>()
        }
    };
}

impl Space<2> for Dim<2> {
    parry_bvh!(parry2d, 2);
    type Hull = crate::hull::Hull2;

    fn hull(points: &[Vector<2>], origin: &Vector<2>) -> Option<Self::Hull> {
        let pts: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
        crate::hull::hull2(&pts, [origin.x, origin.y])
    }
    fn intersection(a: &Self::Hull, b: &Self::Hull) -> f64 {
        crate::hull::intersection_area(a, b)
    }
    fn bounds(h: &Self::Hull) -> (Vector<2>, Vector<2>) {
        let (lo, hi) = h.bounds();
        (Vector::<2>::from(lo), Vector::<2>::from(hi))
    }
    fn outline(h: &Self::Hull, origin: &Vector<2>) -> Vec<Vec<Vector<2>>> {
        let ring = h.closed_ring();
        vec![ring
            .iter()
            .map(|p| Vector::<2>::from(*p) + origin)
            .collect()]
    }
}

impl Space<3> for Dim<3> {
    parry_bvh!(parry3d, 3);
    type Hull = crate::hull::Hull3;

    fn hull(points: &[Vector<3>], origin: &Vector<3>) -> Option<Self::Hull> {
        let pts: Vec<[f64; 3]> = points.iter().map(|p| [p.x, p.y, p.z]).collect();
        crate::hull::hull3(&pts, [origin.x, origin.y, origin.z])
    }
    fn intersection(a: &Self::Hull, b: &Self::Hull) -> f64 {
        crate::hull::intersection_volume(a, b)
    }
    fn bounds(h: &Self::Hull) -> (Vector<3>, Vector<3>) {
        let (lo, hi) = h.bounds();
        (Vector::<3>::from(lo), Vector::<3>::from(hi))
    }
    fn outline(h: &Self::Hull, origin: &Vector<3>) -> Vec<Vec<Vector<3>>> {
        let vertex = |i: u32| Vector::<3>::from(h.vertices[i as usize]) + origin;
        h.edges()
            .iter()
            .map(|&(a, b)| vec![vertex(a), vertex(b)])
            .collect()
    }
}
