//! # swarmseg-geometry — neighbour search and segregation measures
//!
//! * [`neighbors`]: the sets `C_i` (radius `c`) and `K_i` (radius `c_out`) of every robot in one
//!   pass ([`NeighborSearch`]: a Verlet list rebuilt by a cell list or parry's BVH), plus the
//!   brute-force reference it must equal.
//! * [`measures`]: the segregation error of Santos et al. (ordered-pair sum of convex-hull
//!   intersection areas in 2D, volumes in 3D), `mixed_pairs` and cohesion.
//!
//! Everything is generic over the dimension `D ∈ {2, 3}`: [`Space<D>`] carries what differs
//! (parry2d or parry3d, the 2D or 3D hull algebra), implemented for `Dim<2>` and `Dim<3>`.
//! parry works in `f32`: the BVH only proposes candidate pairs (its boxes are rounded outwards),
//! and the final test is [`swarmseg_core::within`] on the `f64` positions, so results equal the
//! brute force exactly.

// Index loops mirror the paper's sums over robots i and j.
#![allow(clippy::needless_range_loop)]

pub mod hull;
pub mod measures;
pub mod neighbors;
pub mod space;

pub use measures::{
    any_mixed_pair, cohesion_length, cohesive_groups, mixed_pairs, segregation_error,
};
pub use neighbors::{
    brute_force_pairs, BvhMode, NeighborSearch, Picked, ProximityPass, Radii, SearchMethod,
};
pub use space::Space;
