//! The measures of SPEC §3 that need geometry: `segregation_error` and `mixed_pairs`.

use crate::hull::{hull2, hull3, intersection_area, intersection_volume};
use swarmseg_core::{NeighborLists, Vector};

/// The segregation error of Santos et al. (ICRA 2014), the metric of the paper's Fig. 2:
///
/// `M = Σ_{k ≠ l} |CH_k ∩ CH_l|` over *ordered* pairs of groups (each unordered pair counts
/// twice), `CH_k` the convex hull of group `k`'s positions, `|·|` area (2D) or volume (3D).
/// A group whose points do not span `D` dimensions adds 0.
///
/// `group[i]` is robot `i`'s group index in `0..groups`.
pub fn segregation_error<const D: usize>(
    points: &[Vector<D>],
    group: &[u32],
    groups: usize,
) -> f64 {
    assert!(D == 2 || D == 3, "swarmseg works in 2 or 3 dimensions");
    let n = points.len().max(1) as f64;
    let mut origin = [0.0; 3];
    for p in points {
        for k in 0..D {
            origin[k] += p[k] / n;
        }
    }
    let mut members: Vec<Vec<[f64; 3]>> = vec![Vec::new(); groups];
    for (p, &g) in points.iter().zip(group) {
        let mut a = [0.0; 3];
        a[..D].copy_from_slice(p.as_slice());
        members[g as usize].push(a);
    }
    let mut total = 0.0;
    if D == 2 {
        let hulls: Vec<_> = members
            .iter()
            .map(|m| {
                let pts: Vec<[f64; 2]> = m.iter().map(|p| [p[0], p[1]]).collect();
                hull2(&pts, [origin[0], origin[1]])
            })
            .collect();
        for k in 0..groups {
            for l in k + 1..groups {
                if let (Some(a), Some(b)) = (&hulls[k], &hulls[l]) {
                    total += 2.0 * intersection_area(a, b);
                }
            }
        }
    } else {
        let hulls: Vec<_> = members.iter().map(|m| hull3(m, origin)).collect();
        for k in 0..groups {
            for l in k + 1..groups {
                if let (Some(a), Some(b)) = (&hulls[k], &hulls[l]) {
                    total += 2.0 * intersection_volume(a, b);
                }
            }
        }
    }
    total
}

/// Unordered pairs of robots of different groups closer than `c`, from the `C_i` lists.
pub fn mixed_pairs(comm: &NeighborLists, group: &[u32]) -> usize {
    comm.pairs()
        .filter(|&(i, j)| group[i as usize] != group[j as usize])
        .count()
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
    fn mixed_pairs_counts_cross_group_links() {
        let comm = NeighborLists::from_pairs(4, &[(0, 1), (1, 2), (2, 3), (0, 3)]);
        assert_eq!(mixed_pairs(&comm, &[0, 0, 1, 1]), 2);
        assert_eq!(mixed_pairs(&comm, &[0, 0, 0, 0]), 0);
    }
}
