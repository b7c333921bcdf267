//! A cell list: the textbook all-pairs method for points at a bounded density.
//!
//! Cells have side `r` (or more), so every pair within `r` lies in one cell or in two cells
//! that touch. Cells are numbered row by row over the swarm's bounding box (a linear key);
//! points are sorted by key and their coordinates copied in cell order (locality); each cell is
//! paired with itself and with the forward half of the cells around it (4 in 2D, 13 in 3D), so
//! every pair is tested once.
//!
//! Memory is O(N) whatever the swarm's extent. Up to `16N + 64` cells the sort is a counting
//! sort into an array of every cell ([`Layout::Dense`]); beyond (a swarm spread along a 100 m
//! curve, or a few clumps far apart) only the occupied cells are kept, found by a radix sort of
//! the keys, and a cell's forward neighbours by pointers that only move forward
//! ([`Layout::Sparse`]): no hashing, no per-cell search.

use rayon::prelude::*;
use swarmseg_core::Vector;

/// The dense layout is used up to this many cells per robot.
const DENSE_CELLS_PER_ROBOT: usize = 16;

/// How a built grid stores its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    /// Every cell of the bounding box, in an array (a counting sort).
    Dense,
    /// Only occupied cells, radix-sorted by key.
    Sparse,
}

/// A cell list, rebuilt for every query; its buffers are kept.
pub(crate) struct Grid<const D: usize> {
    /// Points in cell order.
    sorted: Vec<Vector<D>>,
    /// Original index of each sorted point.
    ids: Vec<u32>,
    /// Cell `c` holds sorted points `start[c]..start[c + 1]` (dense: every cell; sparse: the
    /// occupied ones, whose keys are `occupied[c]`).
    start: Vec<u32>,
    occupied: Vec<u64>,
    /// Cells per axis, and the key stride of each axis.
    dims: [u64; D],
    strides: [u64; D],
    layout: Layout,
    /// Offsets (in cells) of the forward half of the neighbour stencil.
    forward: Vec<[i64; D]>,
    keys: Vec<(u64, u32)>,
    scratch: Vec<(u64, u32)>,
    /// The most pairs a search may find (beyond, it stops: [`Self::overflowed`]).
    limit: usize,
    overflowed: bool,
}

impl<const D: usize> Default for Grid<D> {
    fn default() -> Self {
        // Offsets in {-1, 0, 1}^D whose last non-zero component is +1: half of the stencil.
        let forward = (0..3usize.pow(D as u32))
            .map(|code| {
                let mut off = [0i64; D];
                let mut c = code;
                for o in off.iter_mut() {
                    *o = (c % 3) as i64 - 1;
                    c /= 3;
                }
                off
            })
            .filter(|off| off.iter().rev().find(|&&o| o != 0) == Some(&1))
            .collect();
        Self {
            sorted: Vec::new(),
            ids: Vec::new(),
            start: Vec::new(),
            occupied: Vec::new(),
            dims: [1; D],
            strides: [1; D],
            layout: Layout::Dense,
            forward,
            keys: Vec::new(),
            scratch: Vec::new(),
            limit: super::MAX_PAIRS,
            overflowed: false,
        }
    }
}

/// LSD radix sort of `(key, id)` by key, stable, 11 bits a pass (as many passes as `max_key`
/// needs).
fn radix_sort(items: &mut Vec<(u64, u32)>, scratch: &mut Vec<(u64, u32)>, max_key: u64) {
    const BITS: u32 = 11;
    let passes = (64 - max_key.leading_zeros()).div_ceil(BITS);
    scratch.resize(items.len(), (0, 0));
    for pass in 0..passes {
        let shift = pass * BITS;
        let mut counts = [0usize; 1 << BITS];
        for &(k, _) in items.iter() {
            counts[((k >> shift) & ((1 << BITS) - 1)) as usize] += 1;
        }
        let mut at = 0;
        for c in counts.iter_mut() {
            let n = *c;
            *c = at;
            at += n;
        }
        for &item in items.iter() {
            let digit = ((item.0 >> shift) & ((1 << BITS) - 1)) as usize;
            scratch[counts[digit]] = item;
            counts[digit] += 1;
        }
        std::mem::swap(items, scratch);
    }
}

impl<const D: usize> Grid<D> {
    /// The layout the last build used.
    pub(crate) fn layout(&self) -> Layout {
        self.layout
    }

    /// Bins `points` in cells of side at least `r` (the keys computed on rayon's threads with
    /// `parallel`).
    fn build(&mut self, points: &[Vector<D>], r: f64, parallel: bool) {
        let n = points.len();
        let mut lo = Vector::<D>::repeat(f64::INFINITY);
        let mut hi = Vector::<D>::repeat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        // At least 3 cells per axis (so a forward offset never aliases onto another), and a
        // key that fits 62 bits: astronomically spread swarms get coarser cells (more pairs to
        // test, never a pair missed).
        let mut cell = r;
        let per_axis = |cell: f64| -> [f64; D] {
            std::array::from_fn(|k| (((hi[k] - lo[k]) / cell).floor() + 1.0).clamp(3.0, 1e300))
        };
        while per_axis(cell).iter().product::<f64>() > (1u64 << 62) as f64 {
            cell *= 2.0;
        }
        let dims = per_axis(cell).map(|x| x as u64);
        let mut stride = 1u64;
        for k in 0..D {
            self.dims[k] = dims[k];
            self.strides[k] = stride;
            stride *= dims[k];
        }
        let total = stride;
        let strides = self.strides;
        let key = |p: &Vector<D>| -> u64 {
            (0..D).fold(0u64, |key, k| {
                let c = (((p[k] - lo[k]) / cell) as u64).min(dims[k] - 1);
                key + c * strides[k]
            })
        };
        self.keys.clear();
        if parallel {
            points
                .par_iter()
                .enumerate()
                .map(|(i, p)| (key(p), i as u32))
                .collect_into_vec(&mut self.keys);
        } else {
            self.keys
                .extend(points.iter().enumerate().map(|(i, p)| (key(p), i as u32)));
        }
        self.sorted.clear();
        self.ids.clear();
        self.start.clear();
        self.occupied.clear();
        if total <= (DENSE_CELLS_PER_ROBOT * n + 64) as u64 {
            self.layout = Layout::Dense;
            let total = total as usize;
            self.start.resize(total + 1, 0);
            for &(k, _) in &self.keys {
                self.start[k as usize + 1] += 1;
            }
            for c in 0..total {
                self.start[c + 1] += self.start[c];
            }
            let mut fill: Vec<u32> = self.start[..total].to_vec();
            self.sorted.resize(n, Vector::<D>::zeros());
            self.ids.resize(n, 0);
            for &(k, i) in &self.keys {
                let slot = fill[k as usize] as usize;
                fill[k as usize] += 1;
                self.sorted[slot] = points[i as usize];
                self.ids[slot] = i;
            }
        } else {
            self.layout = Layout::Sparse;
            radix_sort(&mut self.keys, &mut self.scratch, total - 1);
            for (s, &(k, i)) in self.keys.iter().enumerate() {
                if self.occupied.last() != Some(&k) {
                    self.occupied.push(k);
                    self.start.push(s as u32);
                }
                self.sorted.push(points[i as usize]);
                self.ids.push(i);
            }
            self.start.push(n as u32);
        }
    }

    /// The coordinates of the cell with key `key`.
    fn coords(&self, key: u64) -> [i64; D] {
        std::array::from_fn(|k| ((key / self.strides[k]) % self.dims[k]) as i64)
    }

    /// The key of the cell at `at + off`, if it is inside the grid.
    fn offset_key(&self, at: &[i64; D], off: &[i64; D]) -> Option<u64> {
        let mut key = 0;
        for k in 0..D {
            let x = at[k] + off[k];
            if x < 0 || x >= self.dims[k] as i64 {
                return None;
            }
            key += x as u64 * self.strides[k];
        }
        Some(key)
    }

    /// Number of cells to visit (dense: all; sparse: the occupied).
    fn cell_count(&self) -> usize {
        self.start.len().saturating_sub(1)
    }

    /// Calls `emit(i, j, d²)` (`i < j`) for every pair closer than `r` with a point in cell
    /// `c`, against cell `c` and its forward neighbours; `pointers[o]` follows the forward
    /// offset `o` through the sparse layout's occupied cells (cells visited in order).
    fn cell_pairs(
        &self,
        c: usize,
        r2: f64,
        pointers: &mut [usize],
        emit: &mut impl FnMut(u32, u32, f64),
    ) {
        let (a0, a1) = (self.start[c] as usize, self.start[c + 1] as usize);
        if a0 == a1 {
            return;
        }
        let mut pair = |a: usize, b: usize| {
            let d2 = (self.sorted[a] - self.sorted[b]).norm_squared();
            if d2 < r2 {
                let (i, j) = (self.ids[a], self.ids[b]);
                emit(i.min(j), i.max(j), d2);
            }
        };
        for a in a0..a1 {
            for b in a + 1..a1 {
                pair(a, b);
            }
        }
        let key = match self.layout {
            Layout::Dense => c as u64,
            Layout::Sparse => self.occupied[c],
        };
        let at = self.coords(key);
        for (o, off) in self.forward.iter().enumerate() {
            let Some(target) = self.offset_key(&at, off) else {
                continue;
            };
            let nb = match self.layout {
                Layout::Dense => target as usize,
                Layout::Sparse => {
                    // Targets of one offset grow with the cell: the pointer only moves forward.
                    let p = &mut pointers[o];
                    while *p < self.occupied.len() && self.occupied[*p] < target {
                        *p += 1;
                    }
                    if self.occupied.get(*p) != Some(&target) {
                        continue;
                    }
                    *p
                }
            };
            let (b0, b1) = (self.start[nb] as usize, self.start[nb + 1] as usize);
            for a in a0..a1 {
                for b in b0..b1 {
                    pair(a, b);
                }
            }
        }
    }

    /// Calls `emit(i, j, d²)` for the pairs closer than `r` of the cells `cells`, stopping
    /// once `found` (shared by all chunks) passes the limit.
    fn range_pairs(
        &self,
        cells: std::ops::Range<usize>,
        r2: f64,
        found: &std::sync::atomic::AtomicUsize,
        emit: &mut impl FnMut(u32, u32, f64),
    ) {
        use std::sync::atomic::Ordering::Relaxed;
        // A forward offset always lands on a larger key (3 or more cells per axis), so every
        // pointer may start at the range's first cell.
        let mut pointers = vec![cells.start; self.forward.len()];
        for c in cells {
            let mut here = 0;
            self.cell_pairs(c, r2, &mut pointers, &mut |i, j, d2| {
                here += 1;
                emit(i, j, d2)
            });
            if found.fetch_add(here, Relaxed) + here > self.limit {
                return;
            }
        }
    }

    /// Whether the last search stopped at the pair limit (its result is then incomplete).
    pub(crate) fn overflowed(&self) -> bool {
        self.overflowed
    }

    /// Bins `points` (cells of side at least `r`) and visits every pair closer than `r`:
    /// `visit(out, i, j, d²)` with `i < j`, one `out` per chunk of cells (in cell order; one
    /// chunk on one thread, several on rayon's threads with `parallel`).
    pub(crate) fn visit<T: Default + Send>(
        &mut self,
        points: &[Vector<D>],
        r: f64,
        parallel: bool,
        visit: impl Fn(&mut T, u32, u32, f64) + Sync,
    ) -> Vec<T> {
        if points.len() < 2 {
            return vec![T::default()];
        }
        self.build(points, r, parallel);
        let r2 = r * r;
        let cells = self.cell_count();
        let found = std::sync::atomic::AtomicUsize::new(0);
        let parts = if !parallel {
            let mut out = T::default();
            self.range_pairs(0..cells, r2, &found, &mut |i, j, d2| {
                visit(&mut out, i, j, d2)
            });
            vec![out]
        } else {
            let chunk = (cells / (rayon::current_num_threads() * 16)).max(256);
            (0..cells.div_ceil(chunk))
                .into_par_iter()
                .map(|k| {
                    let mut out = T::default();
                    let range = k * chunk..((k + 1) * chunk).min(cells);
                    self.range_pairs(range, r2, &found, &mut |i, j, d2| visit(&mut out, i, j, d2));
                    out
                })
                .collect()
        };
        self.overflowed = found.into_inner() > self.limit;
        parts
    }

    /// Every pair closer than `r`, `(i, j)` with `i < j`, one vector per chunk of cells;
    /// `parallel` spreads the cells over rayon's threads (binning stays serial; same pairs).
    pub(crate) fn pair_parts(
        &mut self,
        points: &[Vector<D>],
        r: f64,
        parallel: bool,
    ) -> Vec<Vec<(u32, u32)>> {
        self.visit(points, r, parallel, |out: &mut Vec<(u32, u32)>, i, j, _| {
            out.push((i, j))
        })
    }
}
