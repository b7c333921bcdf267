//! The neighbour sets `C_i = { j ≠ i : ‖q_i − q_j‖ < c }` and
//! `K_i = { j ≠ i : ‖q_i − q_j‖ < c_out }` (docs/semantics.md §1), and the cohesion links of docs/semantics.md §3, for
//! all robots in one pass.
//!
//! A [`NeighborSearch`] keeps a Verlet list ([`verlet`]): the pairs within `r + skin`, rebuilt
//! only when some robot has moved more than `skin / 2`, and re-tested exactly at every pass. The
//! rebuild finds its candidates with a [`SearchMethod`]: a cell list ([`grid`]; memory O(N)
//! whatever the extent), parry's BVH ([`bvh`]), or `auto`: the cell list, whose layout (an
//! array of every cell, or only the occupied ones for a swarm spread thin) is picked from the
//! swarm's extent at each rebuild — on every workload of docs/benchmarks.md the cell list beats
//! the BVH, so the BVH is used only when asked for. The skin is a value the caller gives
//! ([`NeighborSearch::skin`]: 0 for none); the search reads no clock. (A tuner that chose
//! between the skin, half of it and none by measured cost was removed: on whole runs it paid
//! within this machine's noise, docs/benchmarks.md.) The cell list writes the list's rows itself
//! ([`grid::Grid::rows`]: each robot's row over the whole stencil, sorted where it is found),
//! and a pass without a skin is such a list at `r`, re-tested at once (except in 3D on one
//! thread, where the half stencil's pairs, sorted into rows, cost less). Every method ends
//! with the same exact test ([`swarmseg_core::within`] on the `f64` positions,
//! `‖a − b‖² < r²`: a pair at exactly `r` is not a neighbour), so the pairs are exactly the
//! brute force's, whatever the method, the skin or the threads; the result rows are sorted, so
//! nothing downstream depends on them.

pub mod bvh;
pub mod grid;
pub mod verlet;

use crate::space::Space;
pub use bvh::BvhMode;
use bvh::BvhSearch;
use grid::Grid;
pub use grid::Layout;
use swarmseg_core::{within, Dim, NeighborLists, Vector};
pub use verlet::Radii;
use verlet::{Classified, VerletList};

/// How a [`NeighborSearch`] finds candidate pairs when its list is (re)built.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SearchMethod {
    /// The default: the cell list, its layout chosen from the swarm's extent at each rebuild
    /// (see [`NeighborSearch::picked`]). parry's BVH was slower on every workload measured
    /// (docs/benchmarks.md), so `auto` never picks it.
    #[default]
    Auto,
    /// A cell list ([`grid`]).
    Grid,
    /// parry's BVH ([`bvh`]), following the robots as `BvhMode` says.
    Bvh(BvhMode),
}

impl SearchMethod {
    /// The name used in scene files (`neighbors.method`) and bench ids.
    pub fn name(self) -> &'static str {
        match self {
            SearchMethod::Auto => "auto",
            SearchMethod::Grid => "grid",
            SearchMethod::Bvh(_) => "bvh",
        }
    }

    /// The method of a scene file's `neighbors.method`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "auto" => Some(SearchMethod::Auto),
            "grid" => Some(SearchMethod::Grid),
            "bvh" => Some(SearchMethod::Bvh(BvhMode::Refit)),
            _ => None,
        }
    }
}

/// What an `auto` search used at its last rebuild.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Picked {
    /// The cell list, in this layout.
    Grid(Layout),
    /// parry's BVH.
    Bvh,
}

/// The most pairs one search may find (their lists hold about 24 bytes a pair: 12 GB). A
/// search that would find more stops, and [`NeighborSearch::overflowed`] says so: a swarm that
/// dense has every robot within `c` of thousands of others.
pub const MAX_PAIRS: usize = 500_000_000;

/// Swarms at least this large are searched on rayon's threads by a search with
/// [`NeighborSearch::parallel`] (below it, the threads cost more than they save). The run
/// loop's per-robot loops start at the same size. Measured on two cores with the step on one
/// of rayon's workers, threads from 1,000 robots against from 20,000: with them the ideal step
/// took 1.21–1.60× its time at 1,000 and 2,000 robots, 0.61–0.97× at 5,000 and 10⁴
/// (docs/benchmarks.md, "Our loops on the second core", with its data).
pub const PARALLEL_MIN: usize = 5_000;

/// The result of one pass: `C_i`, `K_i` and the cohesion links of every robot.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ProximityPass {
    /// `C_i`: neighbours closer than `c` (communication).
    pub comm: NeighborLists,
    /// `K_i`: neighbours closer than `c_out` (collision avoidance).
    pub avoid: NeighborLists,
    /// Neighbours with `c ≤ ‖q_i − q_j‖ < ℓ` (a pass with `link > c`; empty rows otherwise):
    /// with `comm`, the links of docs/semantics.md §3's cohesion in 3D, where `ℓ > c`.
    pub links: NeighborLists,
    /// The smallest centre distance among the pairs within `c` (`None` if there are none).
    pub min_distance: Option<f64>,
}

/// A reusable neighbour search over a swarm in `D` dimensions.
pub struct NeighborSearch<const D: usize>
where
    Dim<D>: Space<D>,
{
    method: SearchMethod,
    skin: f64,
    parallel_min: Option<usize>,
    grid: Grid<D>,
    bvh: BvhSearch<D>,
    list: VerletList<D>,
    /// The skin in use: `skin`, or 0 while robots move so fast that a list would not outlast
    /// one query.
    active_skin: f64,
    queries: u64,
    built_at: u64,
    rebuilds: u64,
    picked: Option<Picked>,
}

impl<const D: usize> Default for NeighborSearch<D>
where
    Dim<D>: Space<D>,
{
    fn default() -> Self {
        Self::new(SearchMethod::default())
    }
}

impl<const D: usize> NeighborSearch<D>
where
    Dim<D>: Space<D>,
{
    /// A search by `method` without a skin (every query searches afresh), on one thread.
    pub fn new(method: SearchMethod) -> Self {
        let mode = match method {
            SearchMethod::Bvh(mode) => mode,
            _ => BvhMode::Rebuild,
        };
        Self {
            method,
            skin: 0.0,
            parallel_min: None,
            grid: Grid::default(),
            bvh: BvhSearch::new(mode),
            list: VerletList::default(),
            active_skin: 0.0,
            queries: 0,
            built_at: 0,
            rebuilds: 0,
            picked: None,
        }
    }

    /// Keeps a Verlet list with this skin (metres, ≥ 0; 0: none).
    ///
    /// The skin adapts to the motion: when the list was rebuilt for a swarm moving more than a
    /// quarter of the skin per query (it would not have lasted two), the next lists are built
    /// without a skin — no candidates beyond `r` to test — until the motion slows again.
    pub fn skin(mut self, skin: f64) -> Self {
        self.skin = skin.max(0.0);
        self.active_skin = self.skin;
        self
    }

    /// The skin the last rebuild used (see [`Self::skin`]).
    pub fn active_skin(&self) -> f64 {
        self.active_skin
    }

    /// Spreads the work over rayon's threads for swarms of at least [`PARALLEL_MIN`] robots
    /// (`true`), or keeps it on the caller's (`false`). The results are the same.
    pub fn parallel(mut self, parallel: bool) -> Self {
        self.parallel_min = parallel.then_some(PARALLEL_MIN);
        self
    }

    /// [`Self::parallel`] from `min` robots on (0: always).
    pub fn parallel_from(mut self, min: usize) -> Self {
        self.parallel_min = Some(min);
        self
    }

    /// How many times the list was (re)built (every query without a skin).
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// What found the candidates at the last rebuild.
    pub fn picked(&self) -> Option<Picked> {
        self.picked
    }

    /// How many pairs the last search would have found when it stopped at [`MAX_PAIRS`] (its
    /// result is then incomplete and must not be used), or `None`.
    pub fn overflowed(&self) -> Option<usize> {
        self.grid.overflowed().then_some(MAX_PAIRS)
    }

    fn threads(&self, n: usize) -> bool {
        self.parallel_min.is_some_and(|min| n >= min)
    }

    /// Every pair within `r`, `(i, j)`, `i < j`, by the method (no list), in the pieces the
    /// method found them in (one per chunk of cells on rayon's threads): the Verlet list's
    /// rebuild reads them where they are, without gathering them first.
    fn search_parts(&mut self, points: &[Vector<D>], r: f64) -> Vec<Vec<(u32, u32)>> {
        let parallel = self.threads(points.len());
        self.rebuilds += 1;
        match self.method {
            SearchMethod::Bvh(_) => {
                self.picked = Some(Picked::Bvh);
                vec![self.bvh.pairs(points, r, parallel)]
            }
            SearchMethod::Grid | SearchMethod::Auto => {
                let parts = self.grid.pair_parts(points, r, parallel);
                self.picked = Some(Picked::Grid(self.grid.layout()));
                parts
            }
        }
    }

    /// [`Self::search_parts`] in one vector. The pieces of several threads are copied into it
    /// on rayon's threads, each into its own stretch: at 10⁶ robots the serial copy (and the
    /// page faults of its fresh vector) made two threads' search slower than one's.
    fn search(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        use rayon::prelude::*;
        let mut parts = self.search_parts(points, r);
        if parts.len() == 1 {
            return parts.pop().unwrap_or_default();
        }
        let mut out = vec![(0u32, 0u32); parts.iter().map(Vec::len).sum()];
        verlet::cut_into(&mut out, parts.iter().map(Vec::len))
            .into_par_iter()
            .zip(&parts)
            .for_each(|(stretch, part)| stretch.copy_from_slice(part));
        out
    }

    /// Brings the list to `points` for queries up to `r`: `true` if it serves them (kept or
    /// rebuilt with a skin), `false` if no skin is in use — then the query searches afresh.
    fn refresh(&mut self, points: &[Vector<D>], r: f64) -> bool {
        self.queries += 1;
        let parallel = self.threads(points.len());
        if self.skin > 0.0 && self.active_skin > 0.0 && self.list.serves(points, r, parallel) {
            return true;
        }
        if self.skin > 0.0 {
            // How far robots moved per query since the list's anchor rules the skin out when
            // they would outrun it (the first list gets one: nothing has moved yet).
            let moved = self.list.moved(points);
            let queries = (self.queries - self.built_at).max(1) as f64;
            let lasts = moved == f64::INFINITY || moved / queries < 0.25 * self.skin;
            self.active_skin = if lasts { self.skin } else { 0.0 };
        }
        if self.active_skin == 0.0 {
            if self.skin > 0.0 {
                // To see when the motion slows.
                self.list.anchor_at(points);
                self.built_at = self.queries;
            }
            return false;
        }
        self.built_at = self.queries;
        let radius = r + self.active_skin;
        if matches!(self.method, SearchMethod::Bvh(_)) {
            let parts = self.search_parts(points, radius);
            self.list.rebuild(points, &parts, r, radius, parallel);
        } else {
            self.rebuild_from_grid(points, r, radius, parallel);
        }
        true
    }

    /// Rebuilds the list from the cell list's rows within `radius` (written by the grid itself,
    /// without a list of pairs between), to serve queries up to `serves`.
    fn rebuild_from_grid(
        &mut self,
        points: &[Vector<D>],
        serves: f64,
        radius: f64,
        parallel: bool,
    ) {
        self.rebuilds += 1;
        let grid = &mut self.grid;
        self.list.rebuild_rows(points, serves, radius, |rows| {
            grid.rows(points, radius, parallel, rows)
        });
        self.picked = Some(Picked::Grid(self.grid.layout()));
    }

    /// `C_i`, `K_i` and the links of every robot at `points`, into `out` (its buffers reused).
    pub fn pass_into(&mut self, points: &[Vector<D>], radii: Radii, out: &mut ProximityPass) {
        debug_assert!(radii.c_out <= radii.c && radii.c <= radii.link.max(radii.c));
        let parallel = self.threads(points.len());
        if self.refresh(points, radii.max()) {
            self.list.pass(points, radii, out, parallel);
            return;
        }
        self.pass_fresh(points, radii, out);
    }

    /// The pass by a fresh search (no skin in use): the search is the pass, its pairs
    /// classified as found.
    fn pass_fresh(&mut self, points: &[Vector<D>], radii: Radii, out: &mut ProximityPass) {
        let parallel = self.threads(points.len());
        if matches!(self.method, SearchMethod::Bvh(_)) {
            let pairs = self.search(points, radii.max());
            verlet::classify(points, &pairs, radii, out, parallel);
            return;
        }
        let r = radii.max();
        if parallel || D == 2 {
            // A list without a skin, re-tested at once: the grid writes its rows, in parallel
            // without atomics, for less than its pairs cost to sort into rows (a 10⁵-robot
            // clumped swarm: 0.7× on one thread, 0.5× on two in 2D; 0.7× on two in 3D).
            self.rebuild_from_grid(points, r, r, parallel);
            self.list.pass(points, radii, out, parallel);
            return;
        }
        self.rebuilds += 1;
        // In 3D on one thread the rows' whole stencil (27 cells against the pairs' 14) costs
        // more than the sort saves on a sparse swarm (1.35× on a uniform cloud of 10⁵).
        let parts = self
            .grid
            .visit(points, r, parallel, |c: &mut Classified, i, j, d2| {
                c.push(&radii, i, j, d2)
            });
        self.picked = Some(Picked::Grid(self.grid.layout()));
        verlet::assemble(points.len(), parts, out, parallel);
    }

    /// `C_i` (radius `c`) and `K_i` (radius `c_out ≤ c`) of every robot, in one pass.
    pub fn pass(&mut self, points: &[Vector<D>], c: f64, c_out: f64) -> ProximityPass {
        let mut out = ProximityPass::default();
        let radii = Radii { c, c_out, link: c };
        self.pass_into(points, radii, &mut out);
        out
    }

    /// Every unordered pair with `‖q_i − q_j‖ < r`, as `(i, j)` with `i < j`, in no particular
    /// order (the all-pairs query itself; [`Self::pairs_within`] sorts it).
    pub fn pairs_unsorted(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        if self.refresh(points, r) {
            self.list.pairs(points, r, self.threads(points.len()))
        } else {
            self.search(points, r)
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

    /// The two phases of one BVH query (tree update, traversal) and the candidates found, for
    /// the benchmarks' breakdown (a BVH search only).
    pub fn profile_phases(
        &mut self,
        points: &[Vector<D>],
        r: f64,
    ) -> (std::time::Duration, std::time::Duration, usize) {
        self.bvh.profile_phases(points, r)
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

/// The smallest distance between two of `points` (`None` for fewer than two, or if a point is
/// not finite), found by doubling the search radius from `start` until a pair turns up — at
/// the latest at twice the bounding box's diagonal, which every pair is within.
pub fn closest_pair_distance<const D: usize>(points: &[Vector<D>], start: f64) -> Option<f64>
where
    Dim<D>: Space<D>,
{
    if points.len() < 2 || !points.iter().all(|p| p.iter().all(|x| x.is_finite())) {
        return None;
    }
    let (lo, hi) = points.iter().fold(
        (
            Vector::<D>::repeat(f64::INFINITY),
            Vector::<D>::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), p| (lo.inf(p), hi.sup(p)),
    );
    let diagonal = (hi - lo).norm();
    if !diagonal.is_finite() {
        return None; // finite coordinates whose spread overflows
    }
    let mut search = NeighborSearch::<D>::new(SearchMethod::Grid);
    let mut r = start.max(1e-9);
    loop {
        let pairs = search.pairs_unsorted(points, r.min(2.0 * diagonal + 1e-9));
        let closest = pairs
            .iter()
            .map(|&(i, j)| (points[i as usize] - points[j as usize]).norm_squared())
            .fold(f64::INFINITY, f64::min);
        if closest.is_finite() {
            return Some(closest.sqrt());
        }
        if r > 2.0 * diagonal {
            return None; // cannot happen: that radius holds every pair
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

    /// Every configuration of the search: method × skin × threads.
    fn searches<const D: usize>() -> Vec<(String, NeighborSearch<D>)>
    where
        Dim<D>: Space<D>,
    {
        let mut out = Vec::new();
        for method in [
            SearchMethod::Auto,
            SearchMethod::Grid,
            SearchMethod::Bvh(BvhMode::Refit),
            SearchMethod::Bvh(BvhMode::Rebuild),
        ] {
            for skin in [0.0, 0.05, 0.3] {
                for parallel in [false, true] {
                    let mut s = NeighborSearch::<D>::new(method).skin(skin);
                    if parallel {
                        s = s.parallel_from(0);
                    }
                    out.push((format!("{method:?} skin {skin} parallel {parallel}"), s));
                }
            }
        }
        out
    }

    fn check<const D: usize>(points: &[Vector<D>], r: f64)
    where
        Dim<D>: Space<D>,
    {
        let expect = brute_force_pairs(points, r);
        for (what, mut s) in searches::<D>() {
            assert_eq!(s.pairs_within(points, r), expect, "{D}D {what}");
            // Move everything a little and query again (refit, the list's re-test).
            let moved: Vec<_> = points.iter().map(|p| p.add_scalar(0.01 * r)).collect();
            assert_eq!(
                s.pairs_within(&moved, r),
                brute_force_pairs(&moved, r),
                "{what}"
            );
        }
    }

    #[test]
    fn every_search_equals_brute_force_on_random_clouds() {
        for seed in 0..3 {
            check::<2>(&cloud::<2>(600, 5.0, seed), 0.5);
            check::<3>(&cloud::<3>(600, 3.0, seed), 0.6);
        }
    }

    #[test]
    fn every_search_equals_brute_force_with_ties() {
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
    fn zero_one_and_two_robots() {
        for n in [0usize, 1, 2] {
            let pts = cloud::<2>(n, 0.1, 7);
            let want: Vec<(u32, u32)> = if n == 2 { vec![(0, 1)] } else { vec![] };
            for (what, mut s) in searches::<2>() {
                assert_eq!(s.pairs_within(&pts, 1.0), want, "{n} robots, {what}");
                let pass = s.pass(&pts, 1.0, 0.5);
                assert_eq!(pass.comm.len(), n, "{what}");
            }
        }
    }

    /// A swarm spread thinly over a huge extent takes the sparse layout: memory O(N), not a
    /// dense grid over its bounding box (which here would have 10¹² cells).
    #[test]
    fn a_spread_swarm_uses_the_sparse_grid() {
        let mut pts = cloud::<2>(500, 1.0, 3);
        pts.extend(cloud::<2>(500, 1.0, 4).iter().map(|p| p.add_scalar(1e6)));
        let mut s = NeighborSearch::<2>::new(SearchMethod::Grid);
        assert_eq!(s.pairs_within(&pts, 0.3), brute_force_pairs(&pts, 0.3));
        assert_eq!(s.picked(), Some(Picked::Grid(Layout::Sparse)));
        // Every search, threads and skins included, on clumps scattered over a huge box (3D too).
        let mut clumps = Vec::new();
        for k in 0..40 {
            let at = 1e4 * (k as f64).sin();
            clumps.extend(cloud::<2>(40, 1.0, k).iter().map(|p| p.add_scalar(at)));
        }
        check::<2>(&clumps, 0.4);
        let clumps3: Vec<Vector<3>> = (0..40)
            .flat_map(|k| {
                let at = 1e4 * (k as f64).cos();
                cloud::<3>(30, 1.0, k)
                    .into_iter()
                    .map(move |p| p.add_scalar(at))
            })
            .collect();
        check::<3>(&clumps3, 0.5);
        let mut s = NeighborSearch::<2>::new(SearchMethod::Grid);
        s.pairs_within(&cloud::<2>(500, 1.0, 3), 0.3);
        assert_eq!(s.picked(), Some(Picked::Grid(Layout::Dense)));
    }

    /// `auto` keeps the skin it is given: one list built (the whole skin) at the first query,
    /// the answer the brute force's, for the pass and the pairs, and never a clock's choice.
    #[test]
    fn auto_keeps_its_skin() {
        let p = cloud::<2>(3000, 10.0, 4);
        for parallel in [false, true] {
            let search = || {
                NeighborSearch::<2>::new(SearchMethod::Auto)
                    .skin(0.3)
                    .parallel_from(if parallel { 0 } else { usize::MAX })
            };
            let mut s = search();
            assert_eq!(s.pairs_within(&p, 0.5), brute_force_pairs(&p, 0.5));
            assert_eq!((s.rebuilds(), s.active_skin()), (1, 0.3));
            let mut s = search();
            let pass = s.pass(&p, 0.5, 0.2);
            assert_eq!(
                pass.comm.pairs().collect::<Vec<_>>(),
                brute_force_pairs(&p, 0.5)
            );
            assert_eq!(
                pass.avoid.pairs().collect::<Vec<_>>(),
                brute_force_pairs(&p, 0.2)
            );
            // The same pass again: the list serves it, no rebuild.
            s.pass(&p, 0.5, 0.2);
            assert_eq!((s.rebuilds(), s.active_skin()), (1, 0.3));
        }
    }

    /// Many steps of motion at up to 2 cm per step: the list is rebuilt now and then (some
    /// robot moved half the skin), re-tested in between, and every pass equals the brute force
    /// (C_i, K_i, links and the closest distance).
    #[test]
    fn the_skin_stays_exact_along_real_motion() {
        let mut rng = SmallRng::seed_from_u64(9);
        let mut q = cloud::<3>(800, 3.0, 1);
        let v: Vec<Vector<3>> = (0..q.len())
            .map(|_| Vector::<3>::from_fn(|_, _| rng.random_range(-0.02..0.02)))
            .collect();
        let radii = Radii {
            c: 1.0,
            c_out: 0.3,
            link: 1.2,
        };
        for (what, mut s) in searches::<3>() {
            let mut pass = ProximityPass::default();
            let mut p = q.clone();
            for _ in 0..60 {
                for (pi, vi) in p.iter_mut().zip(&v) {
                    *pi += vi;
                }
                s.pass_into(&p, radii, &mut pass);
                let comm = brute_force_pairs(&p, radii.c);
                let links: Vec<_> = brute_force_pairs(&p, radii.link)
                    .into_iter()
                    .filter(|&(i, j)| !within(&p[i as usize], &p[j as usize], radii.c))
                    .collect();
                assert_eq!(pass.comm.pairs().collect::<Vec<_>>(), comm, "{what}");
                assert_eq!(
                    pass.avoid.pairs().collect::<Vec<_>>(),
                    brute_force_pairs(&p, radii.c_out),
                    "{what}"
                );
                assert_eq!(pass.links.pairs().collect::<Vec<_>>(), links, "{what}");
                let closest = comm
                    .iter()
                    .map(|&(i, j)| (p[i as usize] - p[j as usize]).norm())
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(pass.min_distance, Some(closest).filter(|d| d.is_finite()));
            }
            if what.contains("skin 0.3") {
                assert!(
                    (2..30).contains(&s.rebuilds()),
                    "{what}: {} rebuilds in 60 steps",
                    s.rebuilds()
                );
            }
        }
        q.clear();
    }

    /// A swarm large enough for several chunks of rows and several pieces of pairs per
    /// rebuild: the passes on rayon's threads (3 of them) are the serial ones, bit for bit,
    /// along motion (rebuilds and re-tests of the list).
    #[test]
    fn threads_give_the_serial_passes_on_a_large_swarm() {
        let mut rng = SmallRng::seed_from_u64(11);
        let start = cloud::<2>(6_000, 20.0, 5);
        let v: Vec<Vector<2>> = (0..start.len())
            .map(|_| Vector::<2>::from_fn(|_, _| rng.random_range(-0.05..0.05)))
            .collect();
        let radii = Radii {
            c: 1.5,
            c_out: 0.5,
            link: 1.8,
        };
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .expect("a pool");
        for method in [
            SearchMethod::Auto,
            SearchMethod::Grid,
            SearchMethod::Bvh(BvhMode::Refit),
        ] {
            for skin in [0.0, 0.3] {
                let mut serial = NeighborSearch::<2>::new(method).skin(skin);
                let mut threads = NeighborSearch::<2>::new(method).skin(skin).parallel_from(0);
                let (mut a, mut b) = (ProximityPass::default(), ProximityPass::default());
                let mut p = start.clone();
                for step in 0..15 {
                    for (pi, vi) in p.iter_mut().zip(&v) {
                        *pi += vi;
                    }
                    serial.pass_into(&p, radii, &mut a);
                    pool.install(|| threads.pass_into(&p, radii, &mut b));
                    assert_eq!(a, b, "{method:?} skin {skin} step {step}");
                }
                // Enough pairs for several pieces of a rebuild, rows for several chunks.
                assert!(
                    a.comm.pair_count() > 3 * verlet::PIECE,
                    "{}",
                    a.comm.pair_count()
                );
            }
        }
    }

    #[test]
    fn closest_pair_doubles_until_found_and_stops_on_bad_input() {
        let pts = vec![
            Vector::<3>::new(0.0, 0.0, 0.0),
            Vector::<3>::new(7.0, 0.0, 0.0),
        ];
        assert_eq!(closest_pair_distance(&pts, 0.1), Some(7.0));
        assert_eq!(closest_pair_distance(&pts[..1], 0.1), None);
        let nan = vec![Vector::<2>::new(0.0, 0.0), Vector::<2>::new(f64::NAN, 1.0)];
        assert_eq!(closest_pair_distance(&nan, 0.1), None);
        let huge = vec![Vector::<2>::new(-1e308, 0.0), Vector::<2>::new(1e308, 0.0)];
        assert_eq!(closest_pair_distance(&huge, 0.1), None);
        let same = vec![Vector::<2>::new(1.0, 1.0); 3];
        assert_eq!(closest_pair_distance(&same, 0.1), Some(0.0));
    }
}
