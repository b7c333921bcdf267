//! A Verlet neighbour list (the "skin" of molecular dynamics codes, LAMMPS and GROMACS): the
//! pairs within `r + skin` at some positions, kept while every robot has moved less than
//! `skin / 2` since, and only re-tested exactly at each query.
//!
//! Why it is exact: if `‖q_i − q_j‖ < r` now and each robot moved at most `skin/2` since the
//! list was built, the pair was closer than `r + skin` then, so it is in the list. The list is
//! stored as symmetric neighbour rows, sorted, so a query filters each row in order and its
//! result rows come out sorted with no sort or scatter (results do not depend on the order a
//! method found the pairs in).

use super::ProximityPass;
use rayon::prelude::*;
use swarmseg_core::{NeighborLists, Vector};

/// The radii of one pass (docs/semantics.md §1 `C_i`, `K_i`; §3 cohesion links).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radii {
    /// Communication radius `c`: `C_i`.
    pub c: f64,
    /// Collision-avoidance radius `c_out ≤ c`: `K_i`.
    pub c_out: f64,
    /// Cohesion link length `ℓ ≥ c` (pairs in `[c, ℓ)` go to [`ProximityPass::links`]).
    pub link: f64,
}

impl Radii {
    /// The largest radius a pass reports pairs for.
    pub fn max(&self) -> f64 {
        self.c.max(self.link)
    }
}

/// Candidate pairs within `radius` of `anchor`, as sorted symmetric rows.
#[derive(Default)]
pub(crate) struct VerletList<const D: usize> {
    /// The radius the list was built for (query radius + skin).
    radius: f64,
    /// The largest query radius it serves.
    serves: f64,
    anchor: Vec<Vector<D>>,
    rows: NeighborLists,
    /// Per-chunk output buffers of the parallel filter, kept between passes.
    chunks: Vec<Chunk>,
}

/// One chunk of rows of a parallel pass.
#[derive(Default)]
struct Chunk {
    comm: Rows,
    avoid: Rows,
    links: Rows,
    min_sq: f64,
}

/// Rows being filled: row lengths and entries. `entries` is scratch as long as the most
/// candidates a pass of the chunk saw; the first `kept` of them are the rows'.
#[derive(Default)]
struct Rows {
    lens: Vec<u32>,
    entries: Vec<u32>,
    kept: usize,
}

impl Rows {
    /// Empties the rows, with room for `candidates` entries written unconditionally.
    fn start(&mut self, candidates: usize) {
        self.lens.clear();
        self.kept = 0;
        if self.entries.len() < candidates {
            self.entries.resize(candidates, 0);
        }
    }

    /// The row lengths and the rows' entries.
    fn kept(&self) -> (&[u32], &[u32]) {
        (&self.lens, &self.entries[..self.kept])
    }
}

/// The rows `range` of a pass at `points` into `chunk`: each candidate of row `i` sorted into
/// `C_i`, `K_i` and (with `LINKS`) the links, by its distance.
///
/// Branch-free: every candidate is written at the end of each output and kept there by
/// advancing that output's length by one if it belongs. In a crowd whether a candidate is
/// within `c` is a coin flip, and a mispredicted branch per candidate cost more than the
/// stores: a force-limited swarm of 1,000 robots (~100 candidates per robot), 10⁴ control
/// steps on one thread, ran 18% faster (8.3 → 6.7 s) for this alone, the same summary.
fn filter_rows<const D: usize, const LINKS: bool>(
    points: &[Vector<D>],
    rows: &NeighborLists,
    range: std::ops::Range<usize>,
    radii: Radii,
    chunk: &mut Chunk,
) {
    // `K_i ⊆ C_i` whatever the radii (`c_out ≤ c` is the callers' rule, checked in debug).
    let c_out = radii.c_out.min(radii.c);
    let (c2, c_out2, link2) = (radii.c * radii.c, c_out * c_out, radii.link * radii.link);
    let candidates: usize = range.clone().map(|i| rows.of(i).len()).sum();
    chunk.comm.start(candidates);
    chunk.avoid.start(candidates);
    chunk.links.start(if LINKS { candidates } else { 0 });
    let (comm, avoid, links) = (
        &mut chunk.comm.entries[..],
        &mut chunk.avoid.entries[..],
        &mut chunk.links.entries[..],
    );
    let (mut nc, mut na, mut nl) = (0usize, 0usize, 0usize);
    // The smallest squared distance of any candidate: under `c²` it is that of the closest
    // pair of `C_i` (each of which is a candidate); if not, no `C_i` of the chunk has a pair.
    let mut min_sq = f64::INFINITY;
    for i in range {
        let qi = points[i];
        let (c0, a0, l0) = (nc, na, nl);
        for &j in rows.of(i) {
            let d2 = (qi - points[j as usize]).norm_squared();
            comm[nc] = j;
            nc += usize::from(d2 < c2);
            avoid[na] = j;
            na += usize::from(d2 < c_out2);
            if LINKS {
                links[nl] = j;
                nl += usize::from(d2 >= c2 && d2 < link2);
            }
            if d2 < min_sq {
                min_sq = d2;
            }
        }
        chunk.comm.lens.push((nc - c0) as u32);
        chunk.avoid.lens.push((na - a0) as u32);
        chunk.links.lens.push((nl - l0) as u32);
    }
    (chunk.comm.kept, chunk.avoid.kept, chunk.links.kept) = (nc, na, nl);
    chunk.min_sq = if min_sq < c2 { min_sq } else { f64::INFINITY };
}

impl<const D: usize> VerletList<D> {
    /// Whether the list answers a query of radius `r` at `points`: same swarm, `r` no larger
    /// than it was built for, and no robot moved more than half the skin since (with a hair of
    /// margin for the rounding of the distances).
    pub(crate) fn serves(&self, points: &[Vector<D>], r: f64, parallel: bool) -> bool {
        if points.len() != self.anchor.len() || r > self.serves || self.anchor.is_empty() {
            return false;
        }
        let half_skin = 0.5 * (self.radius - self.serves);
        let limit = (half_skin - 1e-9 * self.radius).max(0.0);
        let limit2 = limit * limit;
        let near = |(p, a): (&Vector<D>, &Vector<D>)| (p - a).norm_squared() <= limit2;
        if parallel {
            points
                .par_iter()
                .zip(&self.anchor)
                .with_min_len(4096)
                .all(near)
        } else {
            points.iter().zip(&self.anchor).all(near)
        }
    }

    /// Moves the anchor to `points`.
    pub(crate) fn anchor_at(&mut self, points: &[Vector<D>]) {
        self.anchor.clear();
        self.anchor.extend_from_slice(points);
    }

    /// The largest distance a robot moved since the list was built (∞ for another swarm or
    /// none yet).
    pub(crate) fn moved(&self, points: &[Vector<D>]) -> f64 {
        if points.len() != self.anchor.len() || self.anchor.is_empty() {
            return f64::INFINITY;
        }
        points
            .iter()
            .zip(&self.anchor)
            .map(|(p, a)| (p - a).norm_squared())
            .fold(0.0, f64::max)
            .sqrt()
    }

    /// Rebuilds the list from the pairs of `parts` (together every pair within `radius` of
    /// `points`, `i < j`), to serve queries up to `serves ≤ radius`.
    pub(crate) fn rebuild(
        &mut self,
        points: &[Vector<D>],
        parts: &[Vec<(u32, u32)>],
        serves: f64,
        radius: f64,
        parallel: bool,
    ) {
        self.radius = radius;
        self.serves = serves;
        self.anchor_at(points);
        let parts: Vec<&[(u32, u32)]> = parts.iter().map(Vec::as_slice).collect();
        self.rows = lists_from_parts(points.len(), &parts, parallel);
    }

    /// Rebuilds the list with the rows `fill` writes (every pair within `radius` of `points`,
    /// as sorted symmetric rows; the buffers of the last list reused), to serve queries up to
    /// `serves ≤ radius`.
    pub(crate) fn rebuild_rows(
        &mut self,
        points: &[Vector<D>],
        serves: f64,
        radius: f64,
        fill: impl FnOnce(&mut NeighborLists),
    ) {
        self.radius = radius;
        self.serves = serves;
        self.anchor_at(points);
        fill(&mut self.rows);
    }

    /// Every listed pair `(i, j)`, `i < j`, closer than `r` at `points`, in row order (the rows
    /// spread over rayon's threads with `parallel`).
    ///
    /// Each pair is taken from the row of its lower end: the entries above `i`, a suffix of the
    /// sorted row, tested branch-free as the pass's filter does (every candidate written, kept
    /// by advancing the length), where a filter's branch per candidate mispredicted about as
    /// often as it was taken on a clumped swarm.
    ///
    /// The pairs are written into one vector as long as the candidates (zeroed memory from the
    /// allocator, whose pages are touched only as far as pairs are kept), each thread's rows
    /// into their own stretch of it, and the stretches then closed up in place. Written into a
    /// vector per chunk of rows and concatenated, at 10⁶ robots two threads took 1.2–1.3× one
    /// thread's time: the pieces' allocations, zeroed, and the concatenation's, faulted in page
    /// by page, cost more than the second thread saved.
    pub(crate) fn pairs(&self, points: &[Vector<D>], r: f64, parallel: bool) -> Vec<(u32, u32)> {
        let r2 = r * r;
        let rows = &self.rows;
        let above = |i: usize| {
            let row = rows.of(i);
            &row[row.partition_point(|&j| j as usize <= i)..]
        };
        let candidates = |from: usize, to: usize| (from..to).map(|i| above(i).len()).sum();
        // The pairs of rows `from..to` written at the start of `out` (as long as their
        // candidates); returns how many.
        let fill = |out: &mut [(u32, u32)], from: usize, to: usize| {
            let mut kept = 0;
            for i in from..to {
                let qi = points[i];
                for &j in above(i) {
                    out[kept] = (i as u32, j);
                    kept += usize::from((qi - points[j as usize]).norm_squared() < r2);
                }
            }
            kept
        };
        let n = rows.len();
        if !parallel {
            let mut out = vec![(0u32, 0u32); candidates(0, n)];
            let kept = fill(&mut out, 0, n);
            out.truncate(kept);
            return out;
        }
        let chunk = (n / (rayon::current_num_threads() * 8)).max(1024);
        let ranges: Vec<(usize, usize)> = (0..n.div_ceil(chunk))
            .map(|k| (k * chunk, ((k + 1) * chunk).min(n)))
            .collect();
        let lens: Vec<usize> = ranges
            .par_iter()
            .map(|&(from, to)| candidates(from, to))
            .collect();
        let mut out = vec![(0u32, 0u32); lens.iter().sum()];
        let kept: Vec<usize> = cut_into(&mut out, lens.iter().copied())
            .into_par_iter()
            .zip(&ranges)
            .map(|(stretch, &(from, to))| fill(stretch, from, to))
            .collect();
        let (mut at, mut start) = (0, 0);
        for (&len, &kept) in lens.iter().zip(&kept) {
            out.copy_within(start..start + kept, at);
            at += kept;
            start += len;
        }
        out.truncate(at);
        out
    }

    /// The pass at `points` (which the list [`Self::serves`] at `radii.max()`) into `out`.
    pub(crate) fn pass(
        &mut self,
        points: &[Vector<D>],
        radii: Radii,
        out: &mut ProximityPass,
        parallel: bool,
    ) {
        let n = points.len();
        let rows = &self.rows;
        let chunk_len = if parallel {
            (n / (rayon::current_num_threads() * 8)).max(1024)
        } else {
            n.max(1)
        };
        let chunks = n.div_ceil(chunk_len).max(1);
        self.chunks.resize_with(chunks, Chunk::default);
        // Pairs in `[c, ℓ)` only when the links reach past `c` (a branch per pass, not per pair).
        let links = radii.link > radii.c;
        let filter = |k: usize, chunk: &mut Chunk| {
            let (from, to) = (k * chunk_len, ((k + 1) * chunk_len).min(n));
            if links {
                filter_rows::<D, true>(points, rows, from..to, radii, chunk);
            } else {
                filter_rows::<D, false>(points, rows, from..to, radii, chunk);
            }
        };
        if parallel && chunks > 1 {
            self.chunks
                .par_iter_mut()
                .enumerate()
                .for_each(|(k, c)| filter(k, c));
        } else {
            for (k, c) in self.chunks.iter_mut().enumerate() {
                filter(k, c);
            }
        }
        let chunks = &self.chunks;
        let rows = |part: fn(&Chunk) -> &Rows| -> Vec<(&[u32], &[u32])> {
            chunks.iter().map(|c| part(c).kept()).collect()
        };
        assign_rows(&mut out.comm, n, &rows(|c| &c.comm), parallel);
        assign_rows(&mut out.avoid, n, &rows(|c| &c.avoid), parallel);
        assign_rows(&mut out.links, n, &rows(|c| &c.links), parallel);
        let min_sq = chunks
            .iter()
            .map(|c| c.min_sq)
            .fold(f64::INFINITY, f64::min);
        out.min_distance = min_sq.is_finite().then(|| min_sq.sqrt());
    }
}

/// `buf` cut into consecutive stretches of the lengths `lens` (together at most its length),
/// for rayon's threads to write one each.
pub(crate) fn cut_into<T>(
    mut buf: &mut [T],
    lens: impl IntoIterator<Item = usize>,
) -> Vec<&mut [T]> {
    lens.into_iter()
        .map(|len| {
            let (stretch, rest) = std::mem::take(&mut buf).split_at_mut(len);
            buf = rest;
            stretch
        })
        .collect()
}

/// [`NeighborLists::assign_rows`], the pieces copied on rayon's threads with `parallel` (each
/// piece's place is known from the lengths before it; the same lists, buffers reused).
fn assign_rows(lists: &mut NeighborLists, n: usize, pieces: &[(&[u32], &[u32])], parallel: bool) {
    if !parallel || pieces.len() < 2 {
        lists.assign_rows(n, pieces.iter().copied());
        return;
    }
    let (mut offsets, mut indices) = std::mem::take(lists).into_csr();
    let total: usize = pieces.iter().map(|(_, entries)| entries.len()).sum();
    offsets.resize(n + 1, 0);
    indices.resize(total, 0);
    offsets[0] = 0;
    let mut jobs = Vec::with_capacity(pieces.len());
    let (mut lens_left, mut entries_left) = (&mut offsets[1..], &mut indices[..]);
    let mut base = 0u32;
    for &(lens, entries) in pieces {
        let (o, rest) = std::mem::take(&mut lens_left).split_at_mut(lens.len());
        lens_left = rest;
        let (e, rest) = std::mem::take(&mut entries_left).split_at_mut(entries.len());
        entries_left = rest;
        jobs.push((o, e, lens, entries, base));
        base += entries.len() as u32;
    }
    jobs.into_par_iter()
        .for_each(|(o, e, lens, entries, base)| {
            e.copy_from_slice(entries);
            let mut at = base;
            for (end, &len) in o.iter_mut().zip(lens) {
                at += len;
                *end = at;
            }
        });
    *lists = NeighborLists::from_csr(offsets, indices);
}

/// Pairs sorted into `C_i`, `K_i` and the links by their distance (one chunk of a search).
pub(crate) struct Classified {
    comm: Vec<(u32, u32)>,
    avoid: Vec<(u32, u32)>,
    links: Vec<(u32, u32)>,
    /// The smallest squared distance in `comm` (∞ while empty).
    min_sq: f64,
}

impl Default for Classified {
    fn default() -> Self {
        Self {
            comm: Vec::new(),
            avoid: Vec::new(),
            links: Vec::new(),
            min_sq: f64::INFINITY,
        }
    }
}

impl Classified {
    /// Files the pair `(i, j)` at squared distance `d2` (below `radii.max()²`).
    #[inline]
    pub(crate) fn push(&mut self, radii: &Radii, i: u32, j: u32, d2: f64) {
        if d2 < radii.c * radii.c {
            self.comm.push((i, j));
            self.min_sq = self.min_sq.min(d2);
            if d2 < radii.c_out * radii.c_out {
                self.avoid.push((i, j));
            }
        } else if d2 < radii.link * radii.link {
            self.links.push((i, j));
        }
    }
}

/// The pass from `pairs` (every pair within `radii.max()`, `i < j`): each pair into `C_i`,
/// `K_i` or the links by its distance, the rows built from them.
pub(crate) fn classify<const D: usize>(
    points: &[Vector<D>],
    pairs: &[(u32, u32)],
    radii: Radii,
    out: &mut ProximityPass,
    parallel: bool,
) {
    let mut c = Classified::default();
    for &(i, j) in pairs {
        let d2 = (points[i as usize] - points[j as usize]).norm_squared();
        c.push(&radii, i, j, d2);
    }
    assemble(points.len(), vec![c], out, parallel);
}

/// The pass of classified chunks (in order): its rows, sorted.
pub(crate) fn assemble(n: usize, parts: Vec<Classified>, out: &mut ProximityPass, parallel: bool) {
    let min_sq = parts.iter().map(|c| c.min_sq).fold(f64::INFINITY, f64::min);
    let comm: Vec<&[(u32, u32)]> = parts.iter().map(|c| c.comm.as_slice()).collect();
    let avoid: Vec<&[(u32, u32)]> = parts.iter().map(|c| c.avoid.as_slice()).collect();
    let links: Vec<&[(u32, u32)]> = parts.iter().map(|c| c.links.as_slice()).collect();
    out.comm = lists_from_parts(n, &comm, parallel);
    out.avoid = lists_from_parts(n, &avoid, false);
    out.links = lists_from_parts(n, &links, false);
    out.min_distance = min_sq.is_finite().then(|| min_sq.sqrt());
}

/// [`NeighborLists::from_pairs`] of the pairs of `parts` together; on rayon's threads with
/// `parallel` (the same lists): rows counted and filled with atomic counters, then sorted by a
/// transpose ([`transpose_parallel`]).
fn lists_from_parts(n: usize, parts: &[&[(u32, u32)]], parallel: bool) -> NeighborLists {
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    if !parallel {
        if let [pairs] = parts {
            return NeighborLists::from_pairs(n, pairs);
        }
        return NeighborLists::from_pairs(n, &parts.concat());
    }
    // Pieces small enough to keep every thread busy whatever the parts' sizes (the BVH gives
    // its pairs in one part).
    let parts: Vec<&[(u32, u32)]> = parts.iter().flat_map(|p| p.chunks(PIECE)).collect();
    let total: usize = parts.iter().map(|p| p.len()).sum();
    let counts = atomic_zeros(n + 1);
    parts.par_iter().for_each(|part| {
        for &(i, j) in part.iter() {
            counts[i as usize + 1].fetch_add(1, Relaxed);
            counts[j as usize + 1].fetch_add(1, Relaxed);
        }
    });
    let mut offsets: Vec<u32> = counts.into_iter().map(AtomicU32::into_inner).collect();
    for k in 1..=n {
        offsets[k] += offsets[k - 1];
    }
    let fill: Vec<AtomicU32> = offsets[..n]
        .par_iter()
        .map(|&o| AtomicU32::new(o))
        .collect();
    let indices = atomic_zeros(total * 2);
    parts.par_iter().for_each(|part| {
        for &(i, j) in part.iter() {
            indices[fill[i as usize].fetch_add(1, Relaxed) as usize].store(j, Relaxed);
            indices[fill[j as usize].fetch_add(1, Relaxed) as usize].store(i, Relaxed);
        }
    });
    let unsorted: Vec<u32> = indices.into_iter().map(AtomicU32::into_inner).collect();
    // The fill order depends on the threads; the transpose makes the rows sorted, canonical.
    let indices = transpose_parallel(&offsets, &unsorted);
    NeighborLists::from_csr(offsets, indices)
}

/// `len` atomic counters at zero, written on rayon's threads.
fn atomic_zeros(len: usize) -> Vec<std::sync::atomic::AtomicU32> {
    (0..len)
        .into_par_iter()
        .map(|_| std::sync::atomic::AtomicU32::new(0))
        .collect()
}

/// Pairs per task of [`lists_from_parts`] on rayon's threads.
pub(crate) const PIECE: usize = 1 << 14;

/// The most ranges [`transpose_parallel`] splits the robots into: each holds a count per robot
/// (4 bytes × N), and the transpose is memory-bound long before 8 threads.
const TRANSPOSE_RANGES: usize = 8;

/// [`NeighborLists::from_unsorted_rows`] on rayon's threads: the symmetric rows `unsorted`
/// (compressed by `offsets`, each row in any order) with every row sorted, by a transpose. The
/// robots `m` are split into one range per thread (at most [`TRANSPOSE_RANGES`]); each range
/// counts what it adds to every row, so it knows where in each row its entries go, then appends
/// `m` to its neighbours' rows in increasing `m`: every row comes out sorted, whatever the
/// threads.
pub(crate) fn transpose_parallel(offsets: &[u32], unsorted: &[u32]) -> Vec<u32> {
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    let n = offsets.len().saturating_sub(1);
    let total = unsorted.len();
    let threads = rayon::current_num_threads().clamp(1, TRANSPOSE_RANGES);
    // Ranges of robots holding about equal numbers of entries.
    let mut bounds: Vec<usize> = (0..threads)
        .map(|s| offsets[..n].partition_point(|&o| (o as usize) < total * s / threads))
        .collect();
    bounds.push(n);
    let row = |m: usize| &unsorted[offsets[m] as usize..offsets[m + 1] as usize];
    let mut cursors: Vec<Vec<u32>> = (0..threads)
        .into_par_iter()
        .map(|s| {
            let mut counts = vec![0u32; n];
            for m in bounds[s]..bounds[s + 1] {
                for &k in row(m) {
                    counts[k as usize] += 1;
                }
            }
            counts
        })
        .collect();
    // Counts to starting positions: range s writes into row k after ranges 0..s.
    for k in 0..n {
        let mut at = offsets[k];
        for c in cursors.iter_mut() {
            let count = c[k];
            c[k] = at;
            at += count;
        }
    }
    let out = atomic_zeros(total);
    cursors.par_iter_mut().enumerate().for_each(|(s, cursor)| {
        for m in bounds[s]..bounds[s + 1] {
            for &k in row(m) {
                let at = &mut cursor[k as usize];
                out[*at as usize].store(m as u32, Relaxed);
                *at += 1;
            }
        }
    });
    out.into_iter().map(AtomicU32::into_inner).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::SmallRng;
    use rand::{Rng, SeedableRng};

    /// The threads' transpose gives the serial lists (sorted rows) for 1 to 5 threads, empty
    /// rows and a swarm with no pairs included.
    #[test]
    fn the_parallel_transpose_is_the_serial_one() {
        let mut rng = SmallRng::seed_from_u64(11);
        for (n, count) in [(0, 0), (1, 0), (5, 0), (50, 200), (2000, 30_000)] {
            let mut pairs: Vec<(u32, u32)> = (0..count)
                .map(|_| {
                    let i = rng.random_range(0..n as u32);
                    let j = (i + rng.random_range(1..n as u32)) % n as u32;
                    (i.min(j), i.max(j))
                })
                .collect();
            pairs.sort_unstable();
            pairs.dedup();
            let serial = NeighborLists::from_pairs(n, &pairs);
            // Split the pairs in pieces, as the search's chunks do.
            let pieces: Vec<&[(u32, u32)]> = pairs.chunks(997).collect();
            for threads in 1..=5 {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let lists = pool.install(|| lists_from_parts(n, &pieces, true));
                assert_eq!(lists, serial, "n = {n}, {threads} threads");
            }
        }
    }
}
