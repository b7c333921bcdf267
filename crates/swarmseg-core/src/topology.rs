//! The fixed, connected underlying topology `a_ij` (docs/semantics.md §1, §5).

use rand::seq::SliceRandom;
use rand::Rng;
use std::collections::HashSet;
use std::fmt;

/// How a topology is built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TopologyKind {
    /// A random spanning tree plus `extra_edges` distinct random non-edges (the authors'
    /// Robotarium code uses one extra edge).
    RandomTree {
        /// Number of extra random edges.
        extra_edges: usize,
    },
    /// `0 – 1 – … – (n−1) – 0`.
    Ring,
    /// `0 – 1 – … – (n−1)`.
    Path,
    /// Every pair linked.
    Complete,
}

/// Why a topology could not be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TopologyError {
    /// More extra edges were asked for than there are non-edges.
    TooManyExtraEdges {
        /// Asked for.
        requested: usize,
        /// Non-edges left after the tree.
        available: usize,
    },
    /// The adjacency is not connected (only for hand-made topologies).
    NotConnected,
}

impl fmt::Display for TopologyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TopologyError::TooManyExtraEdges {
                requested,
                available,
            } => write!(
                f,
                "{requested} extra edges requested but only {available} non-edges exist"
            ),
            TopologyError::NotConnected => write!(f, "the topology is not connected"),
        }
    }
}

impl std::error::Error for TopologyError {}

/// A symmetric adjacency `a_ij ∈ {0, 1}`, stored as neighbour lists.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Topology {
    lists: crate::NeighborLists,
}

impl Topology {
    /// Builds a topology of `kind` over `n` robots, drawing from `rng` where random.
    pub fn build<R: Rng + ?Sized>(
        kind: TopologyKind,
        n: usize,
        rng: &mut R,
    ) -> Result<Self, TopologyError> {
        let edges = match kind {
            TopologyKind::RandomTree { extra_edges } => random_tree_edges(n, extra_edges, rng)?,
            TopologyKind::Ring => {
                let mut e: Vec<(u32, u32)> = (1..n).map(|i| (i as u32 - 1, i as u32)).collect();
                if n > 2 {
                    e.push((n as u32 - 1, 0));
                }
                e
            }
            TopologyKind::Path => (1..n).map(|i| (i as u32 - 1, i as u32)).collect(),
            TopologyKind::Complete => (0..n as u32)
                .flat_map(|i| (i + 1..n as u32).map(move |j| (i, j)))
                .collect(),
        };
        Self::from_edges(n, &edges)
    }

    /// Builds a topology from undirected edges, each given once; checks it is connected.
    pub fn from_edges(n: usize, edges: &[(u32, u32)]) -> Result<Self, TopologyError> {
        let t = Self {
            lists: crate::NeighborLists::from_pairs(n, edges),
        };
        if !t.is_connected() {
            return Err(TopologyError::NotConnected);
        }
        Ok(t)
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.lists.len()
    }

    /// True for an empty swarm.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Every robot's neighbours, as lists.
    pub fn lists(&self) -> &crate::NeighborLists {
        &self.lists
    }

    /// The robots `j` with `a_ij = 1`, sorted.
    #[inline]
    pub fn neighbors(&self, i: usize) -> &[u32] {
        self.lists.of(i)
    }

    /// Number of undirected edges.
    pub fn edge_count(&self) -> usize {
        self.lists.pair_count()
    }

    /// The undirected edges `(i, j)`, `i < j`.
    pub fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.lists.pairs()
    }

    /// `a_ij`.
    pub fn linked(&self, i: usize, j: usize) -> bool {
        self.neighbors(i).binary_search(&(j as u32)).is_ok()
    }

    /// The largest degree (bounds the stable consensus step: `dt·k_b·max_degree < 1`).
    pub fn max_degree(&self) -> usize {
        self.lists.max_degree()
    }

    /// True when every robot is reachable from robot 0 (an empty or one-robot swarm is).
    pub fn is_connected(&self) -> bool {
        let n = self.len();
        if n <= 1 {
            return true;
        }
        let mut seen = vec![false; n];
        let mut stack = vec![0usize];
        seen[0] = true;
        let mut count = 1;
        while let Some(i) = stack.pop() {
            for &j in self.neighbors(i) {
                if !seen[j as usize] {
                    seen[j as usize] = true;
                    count += 1;
                    stack.push(j as usize);
                }
            }
        }
        count == n
    }
}

/// docs/semantics.md §5: visit robots in a seeded random permutation; robot `k` of it links to a uniformly
/// random earlier one; then add `extra` distinct random non-edges.
fn random_tree_edges<R: Rng + ?Sized>(
    n: usize,
    extra: usize,
    rng: &mut R,
) -> Result<Vec<(u32, u32)>, TopologyError> {
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.shuffle(rng);
    let key = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    let mut edges = Vec::with_capacity(n + extra);
    let mut set = HashSet::with_capacity(n + extra);
    for k in 1..n {
        let parent = order[rng.random_range(0..k)];
        let e = key(order[k], parent);
        edges.push(e);
        set.insert(e);
    }
    let total = n * n.saturating_sub(1) / 2;
    let available = total - edges.len();
    if extra > available {
        return Err(TopologyError::TooManyExtraEdges {
            requested: extra,
            available,
        });
    }
    if extra * 2 > available {
        // Dense request: enumerate the non-edges and pick without replacement.
        let mut non_edges: Vec<(u32, u32)> = (0..n as u32)
            .flat_map(|i| (i + 1..n as u32).map(move |j| (i, j)))
            .filter(|e| !set.contains(e))
            .collect();
        let (picked, _) = non_edges.partial_shuffle(rng, extra);
        edges.extend_from_slice(picked);
    } else {
        while edges.len() < n - 1 + extra {
            let a = rng.random_range(0..n as u32);
            let b = rng.random_range(0..n as u32);
            if a == b {
                continue;
            }
            let e = key(a, b);
            if set.insert(e) {
                edges.push(e);
            }
        }
    }
    Ok(edges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::StdRng;
    use rand::SeedableRng;

    #[test]
    fn random_tree_is_connected_with_extra_edges() {
        for seed in 0..20 {
            let mut rng = StdRng::seed_from_u64(seed);
            for n in [1usize, 2, 3, 10, 57] {
                let extra = if n > 2 { 1 } else { 0 };
                let t =
                    Topology::build(TopologyKind::RandomTree { extra_edges: extra }, n, &mut rng)
                        .unwrap();
                assert!(t.is_connected());
                // Exactly the tree's n − 1 edges plus the extra ones, none repeated, no loop:
                // a repeated draw would leave fewer distinct edges than asked for.
                let mut edges: Vec<(u32, u32)> = t.edges().collect();
                assert!(edges.iter().all(|&(i, j)| i < j), "no self-loop");
                edges.dedup();
                assert_eq!(edges.len(), n.saturating_sub(1) + extra);
            }
        }
    }

    #[test]
    fn dense_extra_edges_make_complete_graph() {
        let mut rng = StdRng::seed_from_u64(3);
        let t = Topology::build(TopologyKind::RandomTree { extra_edges: 6 }, 5, &mut rng).unwrap();
        assert_eq!(t.edge_count(), 10);
        let err = Topology::build(TopologyKind::RandomTree { extra_edges: 7 }, 5, &mut rng);
        assert_eq!(
            err,
            Err(TopologyError::TooManyExtraEdges {
                requested: 7,
                available: 6
            })
        );
    }

    #[test]
    fn fixed_kinds() {
        let mut rng = StdRng::seed_from_u64(0);
        let ring = Topology::build(TopologyKind::Ring, 5, &mut rng).unwrap();
        assert_eq!(ring.edge_count(), 5);
        assert_eq!(ring.max_degree(), 2);
        let two = Topology::build(TopologyKind::Ring, 2, &mut rng).unwrap();
        assert_eq!(two.edge_count(), 1);
        let path = Topology::build(TopologyKind::Path, 5, &mut rng).unwrap();
        assert_eq!(path.edge_count(), 4);
        let k = Topology::build(TopologyKind::Complete, 6, &mut rng).unwrap();
        assert_eq!(k.edge_count(), 15);
        assert_eq!(k.max_degree(), 5);
    }

    #[test]
    fn disconnected_is_rejected() {
        assert_eq!(
            Topology::from_edges(4, &[(0, 1), (2, 3)]),
            Err(TopologyError::NotConnected)
        );
    }
}
