//! # swarmseg
//!
//! Segregation of heterogeneous robot swarms along curves — the decentralized controller of
//! Ferreira Filho & Pimenta (ICRA 2020) — on ideal point masses or rapier rigid bodies.
//!
//! This package re-exports the workspace's crates; each has one job:
//!
//! * [`swarmseg_core`] — the controller (rank `r`, distance `b`, offset `w`, eq. 11), curves,
//!   topologies. Pure, generic over the dimension.
//! * [`swarmseg_geometry`] — neighbour search, convex hulls, the segregation measures.
//! * [`swarmseg_sim`] — scenes, the `ideal` and `rapier` backends, the run loop and observers.
//! * [`swarmseg_study`] — Monte-Carlo sweeps: planned, executed in parallel, sharded, merged.
//! * `swarmseg_rerun` — the Rerun observer (watch runs in the viewer; cargo feature `rerun`,
//!   on by default).
//! * [`swarmseg_bench`] — the neighbour-query methods and step workloads the benchmarks compare.
//! * [`swarmseg_cli`] — the `swarmseg` command.

pub use swarmseg_bench;
pub use swarmseg_cli;
pub use swarmseg_core;
pub use swarmseg_geometry;
#[cfg(feature = "rerun")]
pub use swarmseg_rerun;
pub use swarmseg_sim;
pub use swarmseg_study;
