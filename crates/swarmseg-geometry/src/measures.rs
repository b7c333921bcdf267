//! The measures of docs/semantics.md §3 that need geometry: `segregation_error`, `mixed_pairs` and
//! cohesion (`cohesive`: every group is one cluster).

use crate::space::Space;
use swarmseg_core::{Dim, NeighborLists, Vector};

/// The convex hull of each group's positions (`None` where a group's points do not span `D`
/// dimensions), all built relative to `origin`: the hulls [`segregation_error`] intersects,
/// and the ones the observers draw.
pub fn group_hulls<const D: usize>(
    points: &[Vector<D>],
    group: &[u32],
    groups: usize,
    origin: &Vector<D>,
) -> Vec<Option<<Dim<D> as Space<D>>::Hull>>
where
    Dim<D>: Space<D>,
{
    let mut members: Vec<Vec<Vector<D>>> = vec![Vec::new(); groups];
    for (p, &g) in points.iter().zip(group) {
        members[g as usize].push(*p);
    }
    members.iter().map(|m| <Dim<D>>::hull(m, origin)).collect()
}

/// The centroid of `points` (the origin hulls are built relative to, for `f32` precision).
pub fn centroid<const D: usize>(points: &[Vector<D>]) -> Vector<D> {
    let n = points.len().max(1) as f64;
    points
        .iter()
        .fold(Vector::<D>::zeros(), |acc, p| acc + p / n)
}

/// The segregation error of Santos et al. (ICRA 2014), the metric of the paper's Fig. 2:
///
/// `M = Σ_{k ≠ l} |CH_k ∩ CH_l|` over *ordered* pairs of groups (each unordered pair counts
/// twice), `CH_k` the convex hull of group `k`'s positions, `|·|` area (2D) or volume (3D).
/// A group whose points do not span `D` dimensions adds 0.
///
/// `group[i]` is robot `i`'s group index in `0..groups`.
pub fn segregation_error<const D: usize>(points: &[Vector<D>], group: &[u32], groups: usize) -> f64
where
    Dim<D>: Space<D>,
{
    let hulls = group_hulls(points, group, groups, &centroid(points));
    let mut total = 0.0;
    for k in 0..groups {
        for l in k + 1..groups {
            if let (Some(a), Some(b)) = (&hulls[k], &hulls[l]) {
                total += 2.0 * <Dim<D>>::intersection(a, b);
            }
        }
    }
    total
}

/// Unordered pairs of robots of different groups closer than `c`, from the `C_i` lists (rows
/// counted on rayon's threads for large swarms).
pub fn mixed_pairs(comm: &NeighborLists, group: &[u32]) -> usize {
    use rayon::prelude::*;
    let row = |i: usize| {
        let g = group[i];
        comm.of(i)
            .iter()
            .filter(|&&j| j as usize > i && group[j as usize] != g)
            .count()
    };
    if comm.len() >= crate::neighbors::PARALLEL_MIN {
        (0..comm.len())
            .into_par_iter()
            .with_min_len(1024)
            .map(row)
            .sum()
    } else {
        (0..comm.len()).map(row).sum()
    }
}

/// Whether some pair of robots of different groups is closer than `c` (from the `C_i` lists):
/// `mixed_pairs(..) > 0`, stopping at the first such pair — in a crowd, at once (rows searched
/// on rayon's threads for large swarms, which stop together). The verdict needs no more.
pub fn any_mixed_pair(comm: &NeighborLists, group: &[u32]) -> bool {
    use rayon::prelude::*;
    let mixed = |i: usize| comm.of(i).iter().any(|&j| group[j as usize] != group[i]);
    if comm.len() >= crate::neighbors::PARALLEL_MIN {
        (0..comm.len())
            .into_par_iter()
            .with_min_len(1024)
            .any(mixed)
    } else {
        (0..comm.len()).any(mixed)
    }
}

/// `ℓ`, the link length of docs/semantics.md §3's cohesion: `max(c, 2√D · W_max)`, the larger of the
/// communication radius and the diagonal of the offset box (side `2 W_max`). With
/// `W_max = c / (2√2)` this is `c · max(1, √(D/2))`: exactly `c` in 2D, `c·√1.5` in 3D.
pub fn cohesion_length(c: f64, dim: usize) -> f64 {
    c * (dim as f64 / 2.0).sqrt().max(1.0)
}

/// How many of the `groups` groups are one cluster: the robots of the group are connected by
/// the `links` (pairs closer than [`cohesion_length`]) between two of its members. A group of
/// one robot is a cluster. `cohesive` (docs/semantics.md §3) is "all of them".
///
/// One union-find pass over the links (union by size, path halving): O(N + links).
pub fn cohesive_groups(
    group: &[u32],
    groups: usize,
    links: impl IntoIterator<Item = (u32, u32)>,
) -> usize {
    let n = group.len();
    let mut parent: Vec<u32> = (0..n as u32).collect();
    let mut size = vec![1u32; n];
    fn find(parent: &mut [u32], mut x: u32) -> u32 {
        while parent[x as usize] != x {
            let up = parent[parent[x as usize] as usize];
            parent[x as usize] = up;
            x = up;
        }
        x
    }
    for (i, j) in links {
        if group[i as usize] != group[j as usize] {
            continue;
        }
        let (a, b) = (find(&mut parent, i), find(&mut parent, j));
        if a != b {
            let (big, small) = if size[a as usize] >= size[b as usize] {
                (a, b)
            } else {
                (b, a)
            };
            parent[small as usize] = big;
            size[big as usize] += size[small as usize];
        }
    }
    // A group is one cluster when all its members share one root.
    let mut root = vec![u32::MAX; groups];
    let mut split = vec![false; groups];
    for i in 0..n as u32 {
        let g = group[i as usize] as usize;
        let r = find(&mut parent, i);
        if root[g] == u32::MAX {
            root[g] = r;
        } else if root[g] != r {
            split[g] = true;
        }
    }
    split.iter().filter(|&&s| !s).count()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v2(x: f64, y: f64) -> Vector<2> {
        Vector::<2>::new(x, y)
    }

    #[test]
    fn two_overlapping_squares() {
        let pts = vec![
            v2(0.0, 0.0),
            v2(2.0, 0.0),
            v2(2.0, 2.0),
            v2(0.0, 2.0),
            v2(1.0, 1.0),
            v2(3.0, 1.0),
            v2(3.0, 3.0),
            v2(1.0, 3.0),
        ];
        let group = [0, 0, 0, 0, 1, 1, 1, 1];
        // |A ∩ B| = 1, counted for (A, B) and (B, A).
        assert!((segregation_error(&pts, &group, 2) - 2.0).abs() < 1e-5);
    }

    #[test]
    fn three_groups_sum_over_ordered_pairs() {
        // Three unit-overlapping squares on a diagonal: A∩B = 1, B∩C = 1, A∩C = 0.
        let sq = |o: f64| {
            vec![
                v2(o, o),
                v2(o + 2.0, o),
                v2(o + 2.0, o + 2.0),
                v2(o, o + 2.0),
            ]
        };
        let pts: Vec<_> = [0.0, 1.0, 2.0].iter().flat_map(|&o| sq(o)).collect();
        let group: Vec<u32> = (0..12).map(|i| i / 4).collect();
        assert!((segregation_error(&pts, &group, 3) - 4.0).abs() < 1e-5);
    }

    #[test]
    fn cube_pair() {
        let mut pts = Vec::new();
        let mut group = Vec::new();
        for (g, lo) in [(0u32, 0.0), (1, 1.0)] {
            for x in [lo, lo + 2.0] {
                for y in [lo, lo + 2.0] {
                    for z in [lo, lo + 2.0] {
                        pts.push(Vector::<3>::new(x, y, z));
                        group.push(g);
                    }
                }
            }
        }
        assert!((segregation_error(&pts, &group, 2) - 2.0).abs() < 1e-5);
    }

    #[test]
    fn degenerate_group_adds_zero() {
        // Group 1 is collinear, straight through group 0's square: no area, so M = 0.
        let pts = vec![
            v2(0.0, 0.0),
            v2(2.0, 0.0),
            v2(2.0, 2.0),
            v2(0.0, 2.0),
            v2(-1.0, 1.0),
            v2(1.0, 1.0),
            v2(3.0, 1.0),
        ];
        let group = [0, 0, 0, 0, 1, 1, 1];
        assert_eq!(segregation_error(&pts, &group, 2), 0.0);
        // A two-robot group in 3D, and a coplanar group: also 0.
        let pts3 = vec![
            Vector::<3>::new(0.0, 0.0, 0.0),
            Vector::<3>::new(1.0, 1.0, 1.0),
            Vector::<3>::new(0.0, 0.0, 0.5),
            Vector::<3>::new(1.0, 0.0, 0.5),
            Vector::<3>::new(0.0, 1.0, 0.5),
            Vector::<3>::new(1.0, 1.0, 0.5),
        ];
        assert_eq!(segregation_error(&pts3, &[0, 0, 1, 1, 1, 1], 2), 0.0);
    }

    #[test]
    fn cohesion_counts_connected_groups() {
        // Group 0: 0–1–2 chained; group 1: 3 and 4 not linked to each other (linked through a
        // robot of group 0, which does not count); group 2: a lone robot.
        let group = [0, 0, 0, 1, 1, 2];
        let links = [(0, 1), (1, 2), (3, 0), (0, 4)];
        assert_eq!(cohesive_groups(&group, 3, links), 2);
        assert_eq!(cohesive_groups(&group, 3, [(0, 1), (1, 2), (3, 4)]), 3);
        // Two clusters of one group.
        assert_eq!(cohesive_groups(&[0, 0, 0, 0], 1, [(0, 1), (2, 3)]), 0);
        assert_eq!(
            cohesive_groups(&[0, 0, 0, 0], 1, [(0, 1), (2, 3), (1, 3)]),
            1
        );
        assert_eq!(cohesive_groups(&[], 0, []), 0);
    }

    #[test]
    fn cohesion_length_is_the_offset_box_diagonal_in_3d() {
        let c = 1.0;
        let w_max = c / (2.0 * 2f64.sqrt());
        assert_eq!(cohesion_length(c, 2), c);
        assert!((cohesion_length(c, 3) - 2.0 * 3f64.sqrt() * w_max).abs() < 1e-15);
    }

    #[test]
    fn mixed_pairs_counts_cross_group_links() {
        let comm = NeighborLists::from_pairs(4, &[(0, 1), (1, 2), (2, 3), (0, 3)]);
        assert_eq!(mixed_pairs(&comm, &[0, 0, 1, 1]), 2);
        assert_eq!(mixed_pairs(&comm, &[0, 0, 0, 0]), 0);
    }

    /// `any_mixed_pair` is `mixed_pairs > 0` on every grouping of a small graph's 5 robots
    /// into up to 3 groups (mixed pairs in the first row only, the last only, many, none).
    #[test]
    fn any_mixed_pair_is_a_positive_count() {
        let comm = NeighborLists::from_pairs(5, &[(0, 1), (1, 2), (2, 3), (0, 3), (3, 4)]);
        for code in 0..3u32.pow(5) {
            let group: Vec<u32> = (0..5).map(|k| code / 3u32.pow(k) % 3).collect();
            assert_eq!(
                any_mixed_pair(&comm, &group),
                mixed_pairs(&comm, &group) > 0,
                "{group:?}"
            );
        }
        assert!(!any_mixed_pair(&NeighborLists::from_pairs(0, &[]), &[]));
        // A chain long enough for the threads: the one mixed link at either end, or none.
        let n = crate::neighbors::PARALLEL_MIN + 10;
        let chain: Vec<(u32, u32)> = (0..n as u32 - 1).map(|i| (i, i + 1)).collect();
        let comm = NeighborLists::from_pairs(n, &chain);
        let mut group = vec![0u32; n];
        assert!(!any_mixed_pair(&comm, &group));
        group[n - 1] = 1;
        assert!(any_mixed_pair(&comm, &group));
        group[n - 1] = 0;
        group[0] = 1;
        assert!(any_mixed_pair(&comm, &group));
    }
}
