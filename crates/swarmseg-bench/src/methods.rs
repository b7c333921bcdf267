//! The all-pairs query "every pair closer than `r`", by each method the benchmarks compare.

use kiddo::{ImmutableKdTree, SquaredEuclidean};
use rayon::prelude::*;
use rstar::primitives::GeomWithData;
use rstar::RTree;
use swarmseg_core::{within, Vector};
use swarmseg_geometry::{brute_force_pairs, BvhMode, NeighborSearch, SearchMethod};

use crate::rapier_query::QueryWorld;
use swarmseg_core::Dim;
use swarmseg_sim::SimDim;

/// A way of answering the all-pairs query.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// **swarmseg's path as a run uses it**: `NeighborSearch` with `method = "auto"` and the
    /// default Verlet skin (`0.3·r`), re-testing its list and rebuilding it when some robot has
    /// moved half the skin.
    Auto,
    /// [`Method::Auto`] allowed all threads (a run's setting: parallel from 5,000 robots).
    AutoMt,
    /// A cell list (`grid`, no skin: binned afresh every query).
    Grid,
    /// The cell list with the cells spread over rayon's threads.
    GridMt,
    /// The parry BVH refitted to the new positions (rebuilt when the robots have drifted), no
    /// skin: the run loop's path before the cell list and the skin.
    BvhRefit,
    /// [`Method::BvhRefit`] on all threads (parry's parallel refit and traversal).
    BvhRefitMt,
    /// The parry BVH built from scratch every query.
    BvhRebuild,
    /// [`Method::BvhRebuild`] on all threads.
    BvhRebuildMt,
    /// rapier: move the colliders, update the broad-phase BVH, one `intersect_shape` per robot.
    Rapier,
    /// rapier's queries alone, against a broad phase already up to date for these positions
    /// (what a rapier simulation, whose step maintains the broad phase, pays per query).
    RapierQueries,
    /// kiddo's immutable k-d tree, built every query, one radius query per robot.
    Kiddo,
    /// kiddo with parallel construction and its batch query on all threads.
    KiddoMt,
    /// rstar's R-tree, bulk-loaded every query, one radius query per robot.
    Rstar,
    /// rstar, bulk-load then the queries spread over rayon's threads.
    RstarMt,
    /// Every pair tested (only up to [`BRUTE_FORCE_MAX`] robots).
    BruteForce,
}

/// The brute force is O(N²): the benches stop it here.
pub const BRUTE_FORCE_MAX: usize = 10_000;

/// The skin of [`Method::Auto`], as a fraction of the query radius (the run loop's default,
/// `DEFAULT_SKIN_OF_C`).
pub const AUTO_SKIN_OF_R: f64 = swarmseg_sim::scene::DEFAULT_SKIN_OF_C;

impl Method {
    /// Every method, swarmseg's first.
    pub const ALL: [Method; 15] = [
        Method::Auto,
        Method::AutoMt,
        Method::Grid,
        Method::GridMt,
        Method::BvhRefit,
        Method::BvhRefitMt,
        Method::BvhRebuild,
        Method::BvhRebuildMt,
        Method::Rapier,
        Method::RapierQueries,
        Method::Kiddo,
        Method::KiddoMt,
        Method::Rstar,
        Method::RstarMt,
        Method::BruteForce,
    ];

    /// Short name, as used on the command line and in bench ids.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::AutoMt => "auto-mt",
            Method::Grid => "grid",
            Method::GridMt => "grid-mt",
            Method::BvhRefit => "bvh-refit",
            Method::BvhRefitMt => "bvh-refit-mt",
            Method::BvhRebuild => "bvh-rebuild",
            Method::BvhRebuildMt => "bvh-rebuild-mt",
            Method::Rapier => "rapier",
            Method::RapierQueries => "rapier-queries",
            Method::Kiddo => "kiddo",
            Method::KiddoMt => "kiddo-mt",
            Method::Rstar => "rstar",
            Method::RstarMt => "rstar-mt",
            Method::BruteForce => "brute-force",
        }
    }

    /// The method of a [`Method::name`].
    pub fn from_name(name: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Uses all of rayon's threads.
    pub fn multi_threaded(self) -> bool {
        matches!(
            self,
            Method::AutoMt
                | Method::BvhRebuildMt
                | Method::BvhRefitMt
                | Method::KiddoMt
                | Method::RstarMt
                | Method::GridMt
        )
    }

    /// The run loop's own method (what the targets of docs/benchmarks.md are about).
    pub fn is_swarmseg(self) -> bool {
        matches!(self, Method::Auto | Method::AutoMt)
    }

    /// Whether the method is run at `n` robots (the brute force stops at [`BRUTE_FORCE_MAX`]).
    pub fn runs_at(self, n: usize) -> bool {
        self != Method::BruteForce || n <= BRUTE_FORCE_MAX
    }

    /// A fresh query object for `D` dimensions.
    pub fn build<const D: usize>(self) -> Box<dyn PairQuery<D>>
    where
        Dim<D>: SimDim<D>,
    {
        let search = |method, skin: f64, mt: bool| {
            let s = NeighborSearch::new(method);
            Box::new(Search {
                search: if mt { s.parallel_from(0) } else { s },
                skin_of_r: skin,
                r: f64::NAN,
            })
        };
        match self {
            Method::Auto => search(SearchMethod::Auto, AUTO_SKIN_OF_R, false),
            Method::AutoMt => {
                let mut b = search(SearchMethod::Auto, AUTO_SKIN_OF_R, false);
                b.search = NeighborSearch::new(SearchMethod::Auto).parallel(true);
                b
            }
            Method::Grid => search(SearchMethod::Grid, 0.0, false),
            Method::GridMt => search(SearchMethod::Grid, 0.0, true),
            Method::BvhRefit => search(SearchMethod::Bvh(BvhMode::Refit), 0.0, false),
            Method::BvhRefitMt => search(SearchMethod::Bvh(BvhMode::Refit), 0.0, true),
            Method::BvhRebuild => search(SearchMethod::Bvh(BvhMode::Rebuild), 0.0, false),
            Method::BvhRebuildMt => search(SearchMethod::Bvh(BvhMode::Rebuild), 0.0, true),
            Method::Rapier => Box::new(Rapier::<D>::new(false)),
            Method::RapierQueries => Box::new(Rapier::<D>::new(true)),
            Method::Kiddo => Box::new(Kiddo { parallel: false }),
            Method::KiddoMt => Box::new(Kiddo { parallel: true }),
            Method::Rstar => Box::new(Rstar { parallel: false }),
            Method::RstarMt => Box::new(Rstar { parallel: true }),
            Method::BruteForce => Box::new(Brute),
        }
    }
}

/// The all-pairs query: every pair `(i, j)`, `i < j`, with `‖q_i − q_j‖ < r`
/// ([`swarmseg_core::within`]), in any order.
pub trait PairQuery<const D: usize> {
    /// Answers the query at `points`. Incremental methods reuse what the previous call built.
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)>;
}

/// A swarmseg `NeighborSearch`, its skin (if any) a fraction of the query radius.
struct Search<const D: usize>
where
    Dim<D>: SimDim<D>,
{
    search: NeighborSearch<D>,
    skin_of_r: f64,
    r: f64,
}

impl<const D: usize> PairQuery<D> for Search<D>
where
    Dim<D>: SimDim<D>,
{
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        if r != self.r && self.skin_of_r > 0.0 {
            let s = std::mem::take(&mut self.search);
            self.search = s.skin(self.skin_of_r * r);
            self.r = r;
        }
        self.search.pairs_unsorted(points, r)
    }
}

struct Rapier<const D: usize>
where
    Dim<D>: SimDim<D>,
{
    world: QueryWorld<D>,
    /// Only re-sync the world when the positions are not the ones it holds.
    queries_only: bool,
    synced: Vec<f64>,
}

impl<const D: usize> Rapier<D>
where
    Dim<D>: SimDim<D>,
{
    fn new(queries_only: bool) -> Self {
        Self {
            world: QueryWorld::default(),
            queries_only,
            synced: Vec::new(),
        }
    }
}

impl<const D: usize> PairQuery<D> for Rapier<D>
where
    Dim<D>: SimDim<D>,
{
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        let exact = |i: usize, j: usize| within(&points[i], &points[j], r);
        let flat = || points.iter().flat_map(|p| p.iter().copied());
        let sync = !self.queries_only || !self.synced.iter().copied().eq(flat().chain([r]));
        if sync && self.queries_only {
            self.synced = flat().chain([r]).collect();
        }
        if sync {
            self.world.sync(points, r);
        }
        self.world.pairs(points, r, exact)
    }
}

/// The query radius of the tree methods: a hair above `r` (their own distance arithmetic may
/// round differently), the exact test then decides.
fn padded_sq(r: f64) -> f64 {
    (r * (1.0 + 1e-9)).powi(2)
}

fn arrays<const D: usize>(points: &[Vector<D>]) -> Vec<[f64; D]> {
    points.iter().map(|p| p.data.0[0]).collect()
}

struct Kiddo {
    parallel: bool,
}

impl<const D: usize> PairQuery<D> for Kiddo {
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        if points.len() < 2 {
            return Vec::new();
        }
        let entries = arrays(points);
        let r2 = padded_sq(r);
        let keep = |i: usize, j: usize| j > i && within(&points[i], &points[j], r);
        if self.parallel {
            let tree: ImmutableKdTree<f64, D> =
                ImmutableKdTree::new_from_slice_parallel(&entries).expect("finite points");
            let found = tree
                .query_batch(&entries)
                .within::<SquaredEuclidean<f64>>(r2)
                .unsorted()
                .execute();
            (0..found.len())
                .into_par_iter()
                .flat_map_iter(|i| {
                    found[i]
                        .iter()
                        .map(|h| h.item as usize)
                        .filter(move |&j| keep(i, j))
                        .map(move |j| (i as u32, j as u32))
                })
                .collect()
        } else {
            let tree: ImmutableKdTree<f64, D> =
                ImmutableKdTree::new_from_slice(&entries).expect("finite points");
            let mut out = Vec::new();
            for (i, e) in entries.iter().enumerate() {
                let hits = tree
                    .query(e)
                    .within::<SquaredEuclidean<f64>>(r2)
                    .unsorted()
                    .execute();
                for h in hits {
                    let j = h.item as usize;
                    if keep(i, j) {
                        out.push((i as u32, j as u32));
                    }
                }
            }
            out
        }
    }
}

struct Rstar {
    parallel: bool,
}

impl<const D: usize> PairQuery<D> for Rstar {
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        let entries = arrays(points);
        let items: Vec<GeomWithData<[f64; D], u32>> = entries
            .iter()
            .enumerate()
            .map(|(i, e)| GeomWithData::new(*e, i as u32))
            .collect();
        let tree = RTree::bulk_load(items);
        let r2 = padded_sq(r);
        let of = |i: usize| {
            tree.locate_within_distance(entries[i], r2)
                .map(|g| g.data as usize)
                .filter(move |&j| j > i && within(&points[i], &points[j], r))
                .map(move |j| (i as u32, j as u32))
        };
        if self.parallel {
            (0..points.len())
                .into_par_iter()
                .flat_map_iter(of)
                .collect()
        } else {
            (0..points.len()).flat_map(of).collect()
        }
    }
}

struct Brute;

impl<const D: usize> PairQuery<D> for Brute {
    fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        brute_force_pairs(points, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Method::ALL {
            assert_eq!(Method::from_name(m.name()), Some(m));
        }
        assert_eq!(Method::from_name("octree"), None);
    }
}
