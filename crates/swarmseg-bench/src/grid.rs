//! A uniform-grid cell list: the textbook all-pairs method for points at a bounded density.
//!
//! Cells have side `≥ r`, so every pair within `r` lies in one cell or in two cells that touch.
//! Points are counting-sorted by cell (their coordinates copied in cell order, for locality);
//! each cell is paired with itself and with the half of its neighbour cells that come after it
//! (13 in 3D, 4 in 2D), so every pair is tested once.

use rayon::prelude::*;
use swarmseg_core::{within, Vector};

/// A cell list rebuilt for every query.
pub struct Grid<const D: usize> {
    /// Sorted points, in cell order.
    sorted: Vec<Vector<D>>,
    /// Original index of each sorted point.
    ids: Vec<u32>,
    /// `start[c]..start[c + 1]` are the sorted points of cell `c`.
    start: Vec<u32>,
    dims: [usize; D],
    /// Offsets (in cells) of the forward half of the neighbour stencil.
    forward: Vec<[isize; D]>,
}

impl<const D: usize> Default for Grid<D> {
    fn default() -> Self {
        Self {
            sorted: Vec::new(),
            ids: Vec::new(),
            start: Vec::new(),
            dims: [0; D],
            forward: Vec::new(),
        }
    }
}

impl<const D: usize> Grid<D> {
    /// Bins `points` in cells of side at least `r` (coarser when the bounding box would need
    /// more than 4 cells per point, so memory stays O(N) for any input).
    fn build(&mut self, points: &[Vector<D>], r: f64) {
        let n = points.len();
        let mut lo = Vector::<D>::repeat(f64::INFINITY);
        let mut hi = Vector::<D>::repeat(f64::NEG_INFINITY);
        for p in points {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        let extent = hi - lo;
        let mut cell = r;
        let cells_for = |cell: f64| -> f64 {
            extent
                .iter()
                .map(|e| (e / cell).floor() + 1.0)
                .product::<f64>()
        };
        while cells_for(cell) > (4 * n + 64) as f64 {
            cell *= 1.5;
        }
        for k in 0..D {
            self.dims[k] = (extent[k] / cell).floor() as usize + 1;
        }
        let total: usize = self.dims.iter().product();
        let key = |p: &Vector<D>| -> usize {
            let mut idx = 0;
            for k in (0..D).rev() {
                let c = (((p[k] - lo[k]) / cell) as usize).min(self.dims[k] - 1);
                idx = idx * self.dims[k] + c;
            }
            idx
        };
        self.start.clear();
        self.start.resize(total + 1, 0);
        let keys: Vec<usize> = points.iter().map(key).collect();
        for &k in &keys {
            self.start[k + 1] += 1;
        }
        for c in 0..total {
            self.start[c + 1] += self.start[c];
        }
        let mut fill: Vec<u32> = self.start[..total].to_vec();
        self.sorted.clear();
        self.sorted.resize(n, Vector::<D>::zeros());
        self.ids.clear();
        self.ids.resize(n, 0);
        for (i, &k) in keys.iter().enumerate() {
            let slot = fill[k] as usize;
            fill[k] += 1;
            self.sorted[slot] = points[i];
            self.ids[slot] = i as u32;
        }
        if self.forward.is_empty() {
            // Offsets in {-1, 0, 1}^D that are lexicographically positive (last axis first).
            for code in 0..3usize.pow(D as u32) {
                let mut off = [0isize; D];
                let mut c = code;
                for o in off.iter_mut() {
                    *o = (c % 3) as isize - 1;
                    c /= 3;
                }
                let first = off.iter().rev().find(|&&o| o != 0);
                if first == Some(&1) {
                    self.forward.push(off);
                }
            }
        }
    }

    /// The pairs of cell `c` with itself and its forward neighbours, into `out`.
    fn cell_pairs(&self, c: usize, r: f64, out: &mut Vec<(u32, u32)>) {
        let (a0, a1) = (self.start[c] as usize, self.start[c + 1] as usize);
        if a0 == a1 {
            return;
        }
        let mut coord = [0usize; D];
        let mut rest = c;
        for (x, &dim) in coord.iter_mut().zip(&self.dims) {
            *x = rest % dim;
            rest /= dim;
        }
        let emit = |a: usize, b: usize, out: &mut Vec<(u32, u32)>| {
            if within(&self.sorted[a], &self.sorted[b], r) {
                let (i, j) = (self.ids[a], self.ids[b]);
                out.push((i.min(j), i.max(j)));
            }
        };
        for a in a0..a1 {
            for b in a + 1..a1 {
                emit(a, b, out);
            }
        }
        'offsets: for off in &self.forward {
            let mut idx = 0;
            for k in (0..D).rev() {
                let x = coord[k] as isize + off[k];
                if x < 0 || x >= self.dims[k] as isize {
                    continue 'offsets;
                }
                idx = idx * self.dims[k] + x as usize;
            }
            let (b0, b1) = (self.start[idx] as usize, self.start[idx + 1] as usize);
            for a in a0..a1 {
                for b in b0..b1 {
                    emit(a, b, out);
                }
            }
        }
    }

    /// Every pair closer than `r`, `(i, j)` with `i < j`, on this thread.
    pub fn pairs(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        if points.len() < 2 {
            return Vec::new();
        }
        self.build(points, r);
        let mut out = Vec::with_capacity(points.len() * 6);
        for c in 0..self.start.len() - 1 {
            self.cell_pairs(c, r, &mut out);
        }
        out
    }

    /// [`Self::pairs`] with the cells spread over rayon's threads (binning stays serial).
    pub fn pairs_parallel(&mut self, points: &[Vector<D>], r: f64) -> Vec<(u32, u32)> {
        if points.len() < 2 {
            return Vec::new();
        }
        self.build(points, r);
        let cells = self.start.len() - 1;
        let chunk = (cells / (rayon::current_num_threads() * 16)).max(256);
        let parts: Vec<Vec<(u32, u32)>> = (0..cells.div_ceil(chunk))
            .into_par_iter()
            .map(|k| {
                let mut out = Vec::new();
                for c in k * chunk..((k + 1) * chunk).min(cells) {
                    self.cell_pairs(c, r, &mut out);
                }
                out
            })
            .collect();
        parts.concat()
    }
}
