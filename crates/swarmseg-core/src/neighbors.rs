//! Neighbour lists in compressed (CSR) form, and the one distance predicate every neighbour
//! search must agree on.

use crate::Vector;

/// `‖a − b‖ < r`, evaluated as `‖a − b‖² < r²`.
///
/// This is *the* predicate for `C_i` (radius `c`) and `K_i` (radius `c_out`): the BVH search, the
/// brute-force reference and the measures all call it, so they agree exactly, ties included (a
/// pair at exactly `r` is not a neighbour).
#[inline]
pub fn within<const D: usize>(a: &Vector<D>, b: &Vector<D>, r: f64) -> bool {
    (a - b).norm_squared() < r * r
}

/// For each robot `i`, the sorted list of its neighbours `j ≠ i` (symmetric).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct NeighborLists {
    offsets: Vec<u32>,
    indices: Vec<u32>,
}

impl NeighborLists {
    /// Lists for `n` robots where every robot neighbours every other (an all-to-all graph;
    /// O(n²) memory, for small swarms and tests).
    pub fn complete(n: usize) -> Self {
        let pairs: Vec<(u32, u32)> = (0..n as u32)
            .flat_map(|i| (i + 1..n as u32).map(move |j| (i, j)))
            .collect();
        Self::from_pairs(n, &pairs)
    }

    /// Lists for `n` robots with no neighbours.
    pub fn empty(n: usize) -> Self {
        Self {
            offsets: vec![0; n + 1],
            indices: Vec::new(),
        }
    }

    /// Builds the lists from unordered pairs `(i, j)`, `i ≠ j`, each given once.
    ///
    /// Two scatters and no sort: the pairs are scattered into rows in any order, then the rows
    /// are transposed ([`Self::from_unsorted_rows`]) — the lists being symmetric, the transpose
    /// is the same lists, each row now written in increasing order.
    pub fn from_pairs(n: usize, pairs: &[(u32, u32)]) -> Self {
        let mut counts = vec![0u32; n + 1];
        for &(i, j) in pairs {
            debug_assert!(i != j);
            counts[i as usize + 1] += 1;
            counts[j as usize + 1] += 1;
        }
        for k in 1..=n {
            counts[k] += counts[k - 1];
        }
        let offsets = counts.clone();
        let mut fill = counts;
        let mut indices = vec![0u32; pairs.len() * 2];
        for &(i, j) in pairs {
            indices[fill[i as usize] as usize] = j;
            fill[i as usize] += 1;
            indices[fill[j as usize] as usize] = i;
            fill[j as usize] += 1;
        }
        Self::from_unsorted_rows(offsets, &indices)
    }

    /// The lists whose row `m` holds the entries of `unsorted[offsets[m]..offsets[m + 1]]`, in
    /// any order (symmetric: the caller's guarantee). Sorted by a transpose, not a sort: for
    /// `m` in increasing order, `m` is appended to the row of each of its neighbours `k`, so
    /// every row is written in increasing order. A row of `k` entries costs `O(k)`, not
    /// `O(k log k)` (dense swarms have rows of hundreds).
    pub fn from_unsorted_rows(offsets: Vec<u32>, unsorted: &[u32]) -> Self {
        let n = offsets.len().saturating_sub(1);
        let mut fill: Vec<u32> = offsets[..n].to_vec();
        let mut indices = vec![0u32; unsorted.len()];
        for m in 0..n {
            for &k in &unsorted[offsets[m] as usize..offsets[m + 1] as usize] {
                let at = &mut fill[k as usize];
                indices[*at as usize] = m as u32;
                *at += 1;
            }
        }
        debug_assert!(
            (0..n).all(|k| fill[k] == offsets[k + 1]),
            "rows not symmetric"
        );
        Self { offsets, indices }
    }

    /// Lists from compressed rows: row `i` is `indices[offsets[i]..offsets[i + 1]]` (each row
    /// sorted, the rows symmetric: the caller's guarantee, checked in debug builds).
    pub fn from_csr(offsets: Vec<u32>, indices: Vec<u32>) -> Self {
        debug_assert!(offsets.first() == Some(&0) || offsets.is_empty());
        debug_assert_eq!(offsets.last().copied().unwrap_or(0) as usize, indices.len());
        let lists = Self { offsets, indices };
        debug_assert!((0..lists.len()).all(|i| lists.of(i).windows(2).all(|w| w[0] < w[1])));
        lists
    }

    /// The compressed rows: offsets (`len() + 1` of them) and entries.
    pub fn as_csr(&self) -> (&[u32], &[u32]) {
        (&self.offsets, &self.indices)
    }

    /// The compressed rows, owned (to refill their buffers: [`Self::from_csr`]).
    pub fn into_csr(self) -> (Vec<u32>, Vec<u32>) {
        (self.offsets, self.indices)
    }

    /// Replaces the lists by `n` rows given in consecutive pieces: each piece is a run of row
    /// lengths and those rows' entries, concatenated (so the allocation is reused).
    pub fn assign_rows<'a>(
        &mut self,
        n: usize,
        pieces: impl IntoIterator<Item = (&'a [u32], &'a [u32])>,
    ) {
        self.offsets.clear();
        self.indices.clear();
        self.offsets.reserve(n + 1);
        self.offsets.push(0);
        for (lens, entries) in pieces {
            self.indices.extend_from_slice(entries);
            let mut at = *self.offsets.last().expect("starts with 0");
            for &len in lens {
                at += len;
                self.offsets.push(at);
            }
        }
        debug_assert_eq!(self.offsets.len(), n + 1);
    }

    /// The lists with only the entries `j` of row `i` for which `keep(i, j)` holds (the rows
    /// may then be asymmetric: what each robot heard, not who is near).
    pub fn filtered(&self, mut keep: impl FnMut(usize, u32) -> bool) -> Self {
        let mut offsets = Vec::with_capacity(self.offsets.len());
        let mut indices = Vec::with_capacity(self.indices.len());
        offsets.push(0);
        for i in 0..self.len() {
            indices.extend(self.of(i).iter().copied().filter(|&j| keep(i, j)));
            offsets.push(indices.len() as u32);
        }
        Self { offsets, indices }
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when there are no robots.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The neighbours of robot `i`, sorted.
    #[inline]
    pub fn of(&self, i: usize) -> &[u32] {
        &self.indices[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// Number of unordered pairs.
    pub fn pair_count(&self) -> usize {
        self.indices.len() / 2
    }

    /// The unordered pairs `(i, j)` with `i < j`, in lexicographic order.
    pub fn pairs(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (0..self.len()).flat_map(move |i| {
            self.of(i)
                .iter()
                .filter(move |&&j| j as usize > i)
                .map(move |&j| (i as u32, j))
        })
    }

    /// Largest number of neighbours of any robot.
    pub fn max_degree(&self) -> usize {
        (0..self.len()).map(|i| self.of(i).len()).max().unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csr_round_trip() {
        let pairs = [(0, 2), (1, 2), (3, 0)];
        let lists = NeighborLists::from_pairs(4, &pairs);
        assert_eq!(lists.of(0), &[2, 3]);
        assert_eq!(lists.of(1), &[2]);
        assert_eq!(lists.of(2), &[0, 1]);
        assert_eq!(lists.of(3), &[0]);
        let back: Vec<_> = lists.pairs().collect();
        assert_eq!(back, vec![(0, 2), (0, 3), (1, 2)]);
        assert_eq!(lists.max_degree(), 2);
    }

    /// The transpose sorts: random pairs (scattered in any order, degrees from 0 to dozens)
    /// give the rows a sort of each row gives.
    #[test]
    fn rows_come_out_sorted_without_a_sort() {
        use rand::rngs::SmallRng;
        use rand::{Rng, SeedableRng};
        let mut rng = SmallRng::seed_from_u64(7);
        let n = 300;
        let mut pairs = std::collections::BTreeSet::new();
        while pairs.len() < 4000 {
            // A skewed degree: low indices get most of the pairs.
            let i = rng.random_range(0..n) * rng.random_range(0..n) / n;
            let j = rng.random_range(0..n);
            if i != j {
                pairs.insert((i.min(j) as u32, i.max(j) as u32));
            }
        }
        let mut shuffled: Vec<(u32, u32)> = pairs.iter().copied().collect();
        for k in (1..shuffled.len()).rev() {
            shuffled.swap(k, rng.random_range(0..=k));
        }
        let lists = NeighborLists::from_pairs(n, &shuffled);
        for i in 0..n {
            let mut expected: Vec<u32> = pairs
                .iter()
                .filter_map(|&(a, b)| match i as u32 {
                    x if x == a => Some(b),
                    x if x == b => Some(a),
                    _ => None,
                })
                .collect();
            expected.sort_unstable();
            assert_eq!(lists.of(i), expected.as_slice(), "row {i}");
        }
        assert_eq!(
            lists.pairs().collect::<Vec<_>>(),
            pairs.into_iter().collect::<Vec<_>>()
        );
    }

    #[test]
    fn filtered_drops_directed_entries() {
        let lists = NeighborLists::from_pairs(3, &[(0, 1), (1, 2)]);
        let heard = lists.filtered(|i, j| !(i == 1 && j == 0));
        assert_eq!(heard.of(0), &[1]);
        assert_eq!(heard.of(1), &[2]);
        assert_eq!(heard.of(2), &[1]);
        assert_eq!(lists.filtered(|_, _| true), lists);
    }

    #[test]
    fn ties_are_not_neighbours() {
        let a = Vector::<2>::new(0.0, 0.0);
        let b = Vector::<2>::new(1.0, 0.0);
        assert!(!within(&a, &b, 1.0));
        assert!(within(&a, &b, 1.0 + 1e-12));
    }
}
