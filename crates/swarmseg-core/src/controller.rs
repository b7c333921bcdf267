//! One control step of the segregation controller (docs/semantics.md §2), synchronous: every read uses the
//! values at the start of the step.
//!
//! A step is, in order:
//! 1. [`update_ranks`] — rank `r_i` (Algorithm 1, lines 7–9 and 12–14);
//! 2. [`update_segregation_distance`] — segregation distance `b_i` (eq. 6, then consensus eq. 7);
//! 3. [`update_offsets`] — offset `w_i` and its half-width `W_i` (lines 15–17);
//! 4. [`desired_points`] — `d_i = r_i b_i` (eq. 5) and the desired point `s(d_i) + w_i` (eq. 3);
//! 5. [`control`] — the control law `u_i` of eq. 11 (formation eq. 4 + collision avoidance
//!    eq. 8–10), optionally saturated.
//!
//! Steps 1–3 are [`update_estimates`]; the dynamics (step 6) belong to a backend.

use crate::curve::Curve;
use crate::neighbors::{within, NeighborLists};
use crate::params::ControllerParams;
pub use crate::perception::{Exact, InOrder, Perception, Robots};
use crate::topology::Topology;
use crate::Vector;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};

/// What does not change during a run (MuJoCo's `mjModel`).
pub struct Model<const D: usize> {
    /// Gains and radii.
    pub params: ControllerParams,
    /// `h_i`: the hierarchy key of robot `i`'s group. Only ever *compared* (`<`, `=`): a lower
    /// key is lower in the hierarchy (ends nearer the curve's origin).
    pub hierarchy: Vec<i64>,
    /// The fixed underlying topology `a_ij`.
    pub topology: Topology,
    /// The curve `s(d)`.
    pub curve: Box<dyn Curve<D>>,
}

impl<const D: usize> Model<D> {
    /// Number of robots.
    pub fn len(&self) -> usize {
        self.hierarchy.len()
    }

    /// True for an empty swarm.
    pub fn is_empty(&self) -> bool {
        self.hierarchy.is_empty()
    }
}

/// What a step changes (MuJoCo's `mjData`): each robot's estimates and random stream.
#[derive(Clone, Debug)]
pub struct ControllerState<const D: usize> {
    /// `r_i`: estimated position of robot `i`'s group in the hierarchy. Starts 0, never
    /// decreases.
    pub rank: Vec<u32>,
    /// `b_i`: segregation distance. Starts 0.
    pub distance: Vec<f64>,
    /// `w_i`: offset of the desired point from the curve. Starts 0.
    pub offset: Vec<Vector<D>>,
    /// `W_i`: half-width of the box `w_i` is drawn from. Starts 0, saturates at `W_max`.
    pub half_width: Vec<f64>,
    rngs: Vec<SmallRng>,
    scratch_rank: Vec<u32>,
    scratch_distance: Vec<f64>,
    scratch_flags: Vec<bool>,
    /// Per robot: (hears another group, offset conflicts), the triggers of steps 2 and 3.
    scratch_triggers: Vec<(bool, bool)>,
}

/// Counts of what happened in [`update_estimates`], for reporting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EstimateEvents {
    /// Robots whose rank increased.
    pub rank_changes: usize,
    /// Robots that incremented `b_i` by `δ_b` (eq. 6).
    pub distance_increments: usize,
    /// Robots that drew a new offset `w_i`.
    pub offset_draws: usize,
}

impl<const D: usize> ControllerState<D> {
    /// The initial state of `n` robots (`r = 0, b = 0, w = 0, W = 0`); robot `i` gets its own
    /// random stream derived from `seed` and `i`.
    pub fn new(n: usize, seed: u64) -> Self {
        Self {
            rank: vec![0; n],
            distance: vec![0.0; n],
            offset: vec![Vector::<D>::zeros(); n],
            half_width: vec![0.0; n],
            rngs: (0..n)
                .map(|i| SmallRng::seed_from_u64(stream_seed(seed, i as u64)))
                .collect(),
            scratch_rank: vec![0; n],
            scratch_distance: vec![0.0; n],
            scratch_flags: vec![false; n],
            scratch_triggers: vec![(false, false); n],
        }
    }

    /// Number of robots.
    pub fn len(&self) -> usize {
        self.rank.len()
    }

    /// True for an empty swarm.
    pub fn is_empty(&self) -> bool {
        self.rank.is_empty()
    }

    /// `d_i = r_i b_i` (eq. 5): the distance robot `i` travels along the curve.
    pub fn distance_travelled(&self, i: usize) -> f64 {
        self.rank[i] as f64 * self.distance[i]
    }
}

/// Decorrelated seeds for per-robot streams: SplitMix64 of `seed` and a stream index.
fn stream_seed(seed: u64, index: u64) -> u64 {
    use crate::seed::{mix64, GOLDEN};
    mix64(seed ^ index.wrapping_add(1).wrapping_mul(GOLDEN))
}

/// Steps 1–3 of docs/semantics.md §2: rank, segregation distance, offsets. `comm` is `C_i` (radius `c`) from
/// the positions at the start of the step.
pub fn update_estimates<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    comm: &NeighborLists,
    dt: f64,
) -> EstimateEvents {
    update_estimates_heard(model, state, comm, model.topology.lists(), dt, &InOrder)
}

/// [`update_estimates`] when not every message arrives: `comm` is what each robot heard of
/// `C_i` and `links` what it heard of its topology neighbours `a_ij` (row `i` of each lists the
/// senders robot `i` heard this step; lost messages make the rows asymmetric).
pub fn update_estimates_heard<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    comm: &NeighborLists,
    links: &NeighborLists,
    dt: f64,
    robots: &impl Robots,
) -> EstimateEvents {
    // The three rules read `C_i` once per robot, while its row is in cache; each applies its
    // own change from the start-of-step values (synchronous), so the order is free. Every
    // loop over the robots is the executor's (threads for large swarms); what is left in
    // order are the counts.
    let mut next = std::mem::take(&mut state.scratch_rank);
    let mut triggers = std::mem::take(&mut state.scratch_triggers);
    let st = &*state;
    robots.update(&mut next, &mut triggers, |i, rank, trigger| {
        *rank = rank_rule(model, st, comm, i);
        *trigger = (
            hears_another_group(model, comm, i),
            offset_conflict(model, st, comm, i),
        );
    });
    let events = EstimateEvents {
        rank_changes: state.rank.iter().zip(&next).filter(|(a, b)| a != b).count(),
        distance_increments: triggers.iter().filter(|t| t.0).count(),
        offset_draws: triggers.iter().filter(|t| t.1).count(),
    };
    state.scratch_rank = std::mem::replace(&mut state.rank, next);
    increment_and_agree(model, state, links, dt, robots, |i| triggers[i].0);
    // Each conflicting robot draws from its own stream: the draws are independent.
    let half_width = &state.half_width;
    robots.update(&mut state.rngs, &mut state.offset, |i, rng, w| {
        if triggers[i].1 {
            *w = draw_offset(&model.params, half_width[i], rng).1;
        }
    });
    robots.update(&mut state.half_width, &mut triggers, |_, half, trigger| {
        if trigger.1 {
            *half = grown_half_width(&model.params, *half);
        }
    });
    state.scratch_triggers = triggers;
    events
}

/// Step 1's rule for robot `i` (Algorithm 1, lines 7–9 and 12–14), order-independent form:
///
/// `r_i ← max( r_i, max{ r_j + 1 : j ∈ C_i, h_j < h_i }, max{ r_j : j ∈ C_i, h_j = h_i } )`.
#[inline]
pub fn rank_rule<const D: usize>(
    model: &Model<D>,
    state: &ControllerState<D>,
    comm: &NeighborLists,
    i: usize,
) -> u32 {
    let (h, r) = (&model.hierarchy, &state.rank);
    let (hi, mut ri) = (h[i], r[i]);
    for &j in comm.of(i) {
        let j = j as usize;
        // Without branches (in a crowd of mixed groups `h_j < h_i` is a coin flip):
        // `r_j + 1` below, `r_j` level, `0` above (which `max` with `r_i ≥ 0` ignores).
        let heard = (r[j] + u32::from(h[j] < hi)) * u32::from(h[j] <= hi);
        ri = ri.max(heard);
    }
    ri
}

/// Step 2's trigger for robot `i` (eq. 6): some `j ∈ C_i` has `h_j ≠ h_i` (then
/// `b_i ← b_i + δ_b`, once however many such neighbours).
#[inline]
pub fn hears_another_group<const D: usize>(
    model: &Model<D>,
    comm: &NeighborLists,
    i: usize,
) -> bool {
    let h = &model.hierarchy;
    comm.of(i).iter().any(|&j| h[j as usize] != h[i])
}

/// Step 3's trigger for robot `i` (Algorithm 1, line 15): some `j ∈ C_i` has `h_j = h_i` and
/// `‖w_j − w_i‖ < c_out` (the two desired points would keep collision avoidance active).
#[inline]
pub fn offset_conflict<const D: usize>(
    model: &Model<D>,
    state: &ControllerState<D>,
    comm: &NeighborLists,
    i: usize,
) -> bool {
    let (h, w) = (&model.hierarchy, &state.offset);
    comm.of(i)
        .iter()
        .any(|&j| h[j as usize] == h[i] && within(&w[j as usize], &w[i], model.params.c_out))
}

/// Step 2 once the triggers are known (`hears(i)`: robot `i` hears another group):
/// `b_i += δ_b` where triggered, then one explicit-Euler step of the consensus eq. 7.
fn increment_and_agree<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    links: &NeighborLists,
    dt: f64,
    robots: &impl Robots,
    hears: impl Fn(usize) -> bool + Sync,
) {
    let p = &model.params;
    let b = &state.distance;
    robots.map(&mut state.scratch_distance, |i| {
        if hears(i) {
            b[i] + p.delta_b
        } else {
            b[i]
        }
    });
    std::mem::swap(&mut state.distance, &mut state.scratch_distance);
    let gain = dt * p.k_b;
    let b = &state.distance;
    robots.map(&mut state.scratch_distance, |i| {
        let mut flow = 0.0;
        for &j in links.of(i) {
            flow += b[j as usize] - b[i];
        }
        b[i] + gain * flow
    });
    std::mem::swap(&mut state.distance, &mut state.scratch_distance);
}

/// `min(W_i + δ_W, W_max)`: the half-width after a conflict.
fn grown_half_width(p: &ControllerParams, half: f64) -> f64 {
    (half + p.delta_w).min(p.w_max())
}

/// Step 3 for a robot whose offset conflicts (Algorithm 1, lines 16–17): from its `W_i`,
/// the new `W_i ← min(W_i + δ_W, W_max)` and `w_i` uniform in `[−W_i, W_i]^D` drawn from its
/// own stream.
fn draw_offset<const D: usize>(
    p: &ControllerParams,
    half_width: f64,
    rng: &mut SmallRng,
) -> (f64, Vector<D>) {
    let half = grown_half_width(p, half_width);
    (
        half,
        Vector::<D>::from_fn(|_, _| half * (2.0 * rng.random::<f64>() - 1.0)),
    )
}

/// Step 1, the rank `r_i` of every robot ([`rank_rule`]). Returns how many ranks changed.
pub fn update_ranks<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    comm: &NeighborLists,
    robots: &impl Robots,
) -> usize {
    let mut next = std::mem::take(&mut state.scratch_rank);
    let st = &*state;
    robots.map(&mut next, |i| rank_rule(model, st, comm, i));
    let changes = state.rank.iter().zip(&next).filter(|(a, b)| a != b).count();
    state.scratch_rank = std::mem::replace(&mut state.rank, next);
    changes
}

/// Step 2, the segregation distance `b_i`: eq. 6 ([`hears_another_group`]) then eq. 7.
///
/// If some `j ∈ C_i` has `h_j ≠ h_i`, `b_i ← b_i + δ_b` (once per step, however many such
/// neighbours). Then one explicit-Euler step of the consensus eq. 7 on the post-increment values:
/// `b_i ← b_i + dt · k_b · Σ_j a_ij (b_j − b_i)` over the topology neighbours `links` heard
/// from (`model.topology.lists()` when every message arrives). With symmetric links the sum of
/// `b` changes only by the increments.
///
/// Returns how many robots incremented.
pub fn update_segregation_distance<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    comm: &NeighborLists,
    links: &NeighborLists,
    dt: f64,
    robots: &impl Robots,
) -> usize {
    let mut flags = std::mem::take(&mut state.scratch_flags);
    robots.map(&mut flags, |i| hears_another_group(model, comm, i));
    let increments = flags.iter().filter(|&&f| f).count();
    increment_and_agree(model, state, links, dt, robots, |i| flags[i]);
    state.scratch_flags = flags;
    increments
}

/// Step 3, the offset `w_i` (Algorithm 1, lines 15–17): a robot whose offset conflicts
/// ([`offset_conflict`]) grows `W_i ← min(W_i + δ_W, W_max)` and draws `w_i` uniformly in
/// `[−W_i, W_i]^D` from its own stream. Once per step.
///
/// Returns how many robots drew a new offset.
pub fn update_offsets<const D: usize>(
    model: &Model<D>,
    state: &mut ControllerState<D>,
    comm: &NeighborLists,
    robots: &impl Robots,
) -> usize {
    let mut flags = std::mem::take(&mut state.scratch_flags);
    let st = &*state;
    robots.map(&mut flags, |i| offset_conflict(model, st, comm, i));
    let mut draws = 0;
    for (i, &conflict) in flags.iter().enumerate() {
        if conflict {
            let (half, w) = draw_offset(&model.params, state.half_width[i], &mut state.rngs[i]);
            (state.half_width[i], state.offset[i]) = (half, w);
            draws += 1;
        }
    }
    state.scratch_flags = flags;
    draws
}

/// Step 4: the desired point of every robot, `s(d_i) + w_i` with `d_i = r_i b_i` (eq. 5), so
/// that the error of eq. 3 is `e_i = q_i − s(d_i) − w_i = q_i − desired_i`.
pub fn desired_points<const D: usize>(
    model: &Model<D>,
    state: &ControllerState<D>,
    out: &mut Vec<Vector<D>>,
) {
    desired_points_with(model, state, out, &InOrder);
}

/// [`desired_points`] through `robots`.
pub fn desired_points_with<const D: usize>(
    model: &Model<D>,
    state: &ControllerState<D>,
    out: &mut Vec<Vector<D>>,
    robots: &impl Robots,
) {
    out.resize(state.len(), Vector::<D>::zeros());
    robots.map(out, |i| {
        model.curve.point(state.distance_travelled(i)) + state.offset[i]
    });
}

/// `φ(x)`, the magnitude of the collision-avoidance force at centre distance `x` (docs/semantics.md §2.5):
///
/// * `x / ((x − c_in)² + 1/Q_col)` for `c_in ≤ x` (this is `−∇ψ_col` of eq. 8–10 as a function
///   of `x`; the caller applies it only for `x < c_out`);
/// * `φ(c_in) = c_in · Q_col` for `x < c_in`: the *magnitude* is held at its value at `c_in`.
///   The paper's "0 otherwise" would switch avoidance off exactly when it matters, and holding
///   only the denominator would let the force fade to 0 as `x → 0`.
#[inline]
pub fn collision_magnitude(x: f64, p: &ControllerParams) -> f64 {
    if x < p.c_in {
        p.c_in * p.q_col
    } else {
        let gap = x - p.c_in;
        x / (gap * gap + 1.0 / p.q_col)
    }
}

/// The collision-avoidance term of one pair, `q̂_ij · φ(x)` with `q_ij = q_i − q_j`,
/// `x = ‖q_ij‖`, `q̂_ij = q_ij / x` (eq. 10, [`collision_magnitude`] for `φ`), for `j ∈ K_i`.
///
/// Coincident robots (`x = 0`) have no direction between them: they are pushed apart along the
/// first axis, the lower index towards − (`i_lower` says whether `i < j`), so the pair still
/// separates, deterministically.
#[inline]
pub fn collision_avoidance<const D: usize>(
    q_ij: &Vector<D>,
    i_lower: bool,
    p: &ControllerParams,
) -> Vector<D> {
    let x = q_ij.norm();
    if x >= p.c_in {
        // φ(x)/x · q_ij, written without the division by x (same value, one rounding less).
        let gap = x - p.c_in;
        return q_ij / (gap * gap + 1.0 / p.q_col);
    }
    let held = p.c_in * p.q_col;
    if x > 0.0 {
        q_ij * (held / x)
    } else {
        let mut axis = Vector::<D>::zeros();
        axis[0] = if i_lower { -held } else { held };
        axis
    }
}

/// Step 5, the control law of eq. 11, for every robot:
///
/// `u_i = −Σ_j a_ij (e_i − e_j) − γ v_i + Σ_{j ∈ K_i} q̂_ij · φ(‖q_ij‖)`
///
/// with `e_i = q_i − desired_i` (eq. 3) and `K_i = avoid` (radius `c_out`, from the start of the
/// step). If `u_max` is set, `u_i` is scaled to `‖u_i‖ ≤ u_max`.
pub fn control<const D: usize>(
    model: &Model<D>,
    desired: &[Vector<D>],
    q: &[Vector<D>],
    v: &[Vector<D>],
    avoid: &NeighborLists,
    out: &mut [Vector<D>],
) {
    control_perceived(
        model,
        desired,
        q,
        v,
        model.topology.lists(),
        avoid,
        &Exact,
        out,
        &InOrder,
    );
}

/// [`control`] as robots with imperfect perception and lossy links compute it: `links` are
/// the topology neighbours heard from (row `i`: whose error `e_j` robot `i` received), `avoid`
/// the `K_i` heard from, and positions pass through `perception`.
#[allow(clippy::too_many_arguments)]
pub fn control_perceived<const D: usize, P: Perception<D> + Sync>(
    model: &Model<D>,
    desired: &[Vector<D>],
    q: &[Vector<D>],
    v: &[Vector<D>],
    links: &NeighborLists,
    avoid: &NeighborLists,
    perception: &P,
    out: &mut [Vector<D>],
    robots: &impl Robots,
) {
    let p = &model.params;
    robots.map(out, |i| {
        let q_i = perception.own(i, &q[i]);
        let e_i = q_i - desired[i];
        // Formation control, eq. 4 (e_j as robot j computed and sent it).
        let mut u = -p.gamma * v[i];
        for &j in links.of(i) {
            let j = j as usize;
            u -= e_i - (perception.own(j, &q[j]) - desired[j]);
        }
        // Collision avoidance, eq. 10.
        for &j in avoid.of(i) {
            let j = j as usize;
            u += collision_avoidance(&(q_i - perception.other(i, j, &q[j])), i < j, p);
        }
        match p.u_max {
            Some(max) => saturate(u, max),
            None => u,
        }
    });
}

/// Scales `u` to norm at most `max` (direction kept).
#[inline]
pub fn saturate<const D: usize>(u: Vector<D>, max: f64) -> Vector<D> {
    let n = u.norm();
    if n > max {
        u * (max / n)
    } else {
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::NamedCurve;
    use crate::topology::TopologyKind;

    fn model(hierarchy: Vec<i64>, kind: TopologyKind) -> Model<2> {
        let n = hierarchy.len();
        let mut rng = SmallRng::seed_from_u64(1);
        Model {
            params: ControllerParams::default(),
            topology: Topology::build(kind, n, &mut rng).unwrap(),
            hierarchy,
            curve: Box::new(NamedCurve::Line),
        }
    }

    #[test]
    fn rank_rules() {
        // Robot 0 (h=0) sees robot 1 (h=5): robot 1 goes to r_0 + 1 = 1, robot 0 stays 0.
        let m = model(vec![0, 5, 5], TopologyKind::Path);
        let mut s = ControllerState::<2>::new(3, 0);
        let comm = NeighborLists::from_pairs(3, &[(0, 1)]);
        assert_eq!(update_ranks(&m, &mut s, &comm, &InOrder), 1);
        assert_eq!(s.rank, vec![0, 1, 0]);
        // Robot 2 (same group as 1) hears robot 1: copies its rank; synchronous, so only one
        // hop per step.
        let comm = NeighborLists::from_pairs(3, &[(1, 2)]);
        update_ranks(&m, &mut s, &comm, &InOrder);
        assert_eq!(s.rank, vec![0, 1, 1]);
        // A lower-group robot with a smaller rank does not lower anyone.
        s.rank = vec![0, 3, 3];
        update_ranks(&m, &mut s, &NeighborLists::complete(3), &InOrder);
        assert_eq!(s.rank, vec![0, 3, 3]);
    }

    #[test]
    fn rank_update_is_synchronous() {
        // Chain 0 (h=0) – 1 (h=1) – 2 (h=2): after one step 1 has r=1 and 2 has r=1 (it read
        // r_1 = 0 from the start of the step), after two steps r_2 = 2.
        let m = model(vec![0, 1, 2], TopologyKind::Path);
        let mut s = ControllerState::<2>::new(3, 0);
        let comm = NeighborLists::from_pairs(3, &[(0, 1), (1, 2)]);
        update_ranks(&m, &mut s, &comm, &InOrder);
        assert_eq!(s.rank, vec![0, 1, 1]);
        update_ranks(&m, &mut s, &comm, &InOrder);
        assert_eq!(s.rank, vec![0, 1, 2]);
    }

    #[test]
    fn distance_increments_once_per_step_and_consensus_keeps_the_sum() {
        let m = model(vec![0, 1, 1, 1], TopologyKind::Complete);
        let mut s = ControllerState::<2>::new(4, 0);
        // Robot 0 sees three robots of another group: one increment, not three.
        let comm = NeighborLists::from_pairs(4, &[(0, 1), (0, 2), (0, 3)]);
        let dt = 0.01;
        let n = update_segregation_distance(&m, &mut s, &comm, m.topology.lists(), dt, &InOrder);
        assert_eq!(n, 4);
        let sum: f64 = s.distance.iter().sum();
        assert!((sum - 4.0 * m.params.delta_b).abs() < 1e-15);
        // Same group only: no increment, sum preserved, spread shrinks.
        s.distance = vec![1.0, 0.0, 0.0, 0.0];
        let comm = NeighborLists::from_pairs(4, &[(1, 2)]);
        assert_eq!(
            update_segregation_distance(&m, &mut s, &comm, m.topology.lists(), dt, &InOrder),
            0
        );
        let sum: f64 = s.distance.iter().sum();
        assert!((sum - 1.0).abs() < 1e-12);
        // Explicit Euler: b_0 = 1 + dt·(0 − 1)·3.
        assert!((s.distance[0] - (1.0 - 3.0 * dt)).abs() < 1e-12);
        assert!((s.distance[1] - dt).abs() < 1e-12);
    }

    #[test]
    fn offsets_grow_and_saturate() {
        let m = model(vec![0, 0], TopologyKind::Path);
        let mut s = ControllerState::<2>::new(2, 9);
        let comm = NeighborLists::complete(2);
        let w_max = m.params.w_max();
        for _ in 0..2000 {
            // Force both to keep conflicting by resetting offsets to the same point.
            s.offset[0] = Vector::<2>::zeros();
            s.offset[1] = Vector::<2>::zeros();
            assert_eq!(update_offsets(&m, &mut s, &comm, &InOrder), 2);
            for i in 0..2 {
                assert!(s.half_width[i] <= w_max + 1e-15);
                assert!(s.offset[i].amax() <= s.half_width[i]);
            }
        }
        assert!((s.half_width[0] - w_max).abs() < 1e-12);
        // Different groups never trigger a draw.
        let m = model(vec![0, 1], TopologyKind::Path);
        let mut s = ControllerState::<2>::new(2, 9);
        assert_eq!(update_offsets(&m, &mut s, &comm, &InOrder), 0);
    }

    #[test]
    fn collision_force_is_held_below_c_in() {
        let p = ControllerParams::default();
        let held = p.c_in * p.q_col;
        let at = collision_avoidance(&Vector::<2>::new(p.c_in, 0.0), true, &p);
        assert!((at.x - held).abs() < 1e-6 * held, "{at:?}");
        assert_eq!(collision_magnitude(p.c_in, &p), held);
        // Below c_in the magnitude is the one at c_in, whatever the distance, along q̂_ij.
        let dir = Vector::<2>::new(0.6, -0.8);
        for x in [0.5 * p.c_in, 0.1 * p.c_in, 1e-9] {
            let f = collision_avoidance(&(dir * x), true, &p);
            assert!(
                (f.norm() - held).abs() < 1e-9 * held,
                "x = {x}: {}",
                f.norm()
            );
            assert!((f.normalize() - dir).norm() < 1e-12, "x = {x}: along q_ij");
            assert_eq!(collision_magnitude(x, &p), held);
        }
        // Coincident: pushed apart along the first axis, the lower index towards −.
        let zero = Vector::<2>::zeros();
        let lower = collision_avoidance(&zero, true, &p);
        let upper = collision_avoidance(&zero, false, &p);
        assert_eq!(lower, Vector::<2>::new(-held, 0.0));
        assert_eq!(upper, -lower);
        // At c_out: q / (0.05² + 1/Q).
        let out = collision_avoidance(&Vector::<2>::new(p.c_out, 0.0), true, &p);
        let expect = p.c_out / (0.05f64.powi(2) + 1.0 / p.q_col);
        assert!((out.x - expect).abs() < 1e-9);
        assert!((collision_magnitude(p.c_out, &p) - expect).abs() < 1e-9);
        assert!(out.x > 0.0, "pushes i away from j");
    }

    #[test]
    fn control_law_matches_eq_11() {
        let mut m = model(vec![0, 1], TopologyKind::Path);
        m.params.u_max = None;
        let q = [Vector::<2>::new(0.0, 0.0), Vector::<2>::new(0.12, 0.0)];
        let v = [Vector::<2>::new(0.1, 0.0), Vector::<2>::zeros()];
        let desired = [Vector::<2>::new(1.0, 0.0), Vector::<2>::new(0.0, 1.0)];
        let avoid = NeighborLists::complete(2);
        let mut u = [Vector::<2>::zeros(); 2];
        control(&m, &desired, &q, &v, &avoid, &mut u);
        let e0 = q[0] - desired[0];
        let e1 = q[1] - desired[1];
        let col = collision_avoidance(&(q[0] - q[1]), true, &m.params);
        let expect0 = -(e0 - e1) - 3.0 * v[0] + col;
        assert!((u[0] - expect0).norm() < 1e-9);
        // Saturation keeps the direction and caps the norm.
        m.params.u_max = Some(2.0);
        control(&m, &desired, &q, &v, &avoid, &mut u);
        assert!((u[0].norm() - 2.0).abs() < 1e-12);
        assert!((u[0].normalize() - expect0.normalize()).norm() < 1e-12);
    }

    #[test]
    fn streams_differ_per_robot_and_per_seed() {
        assert_ne!(stream_seed(1, 0), stream_seed(1, 1));
        assert_ne!(stream_seed(1, 0), stream_seed(2, 0));
    }
}
