//! The per-robot loops of a step on rayon's threads ([`Threads`]): every robot's result depends
//! only on the values of the step's start, so the numbers are the same on any number of
//! threads, bit for bit; only the time changes.

use rayon::prelude::*;
use swarmseg_core::{InOrder, Robots};

/// Robots are split over rayon's threads from this many on (below, the threads cost more than
/// they save: docs/benchmarks.md).
pub const PARALLEL_MIN: usize = swarmseg_geometry::neighbors::PARALLEL_MIN;

/// Runs per-robot loops on all of rayon's threads, or in order for small swarms.
#[derive(Clone, Copy, Debug)]
pub struct Threads {
    on: bool,
}

impl Threads {
    /// For a swarm of `n` robots.
    pub fn for_swarm(n: usize) -> Self {
        Self {
            on: n >= PARALLEL_MIN,
        }
    }
}

impl Robots for Threads {
    fn map<T: Send, F: Fn(usize) -> T + Sync>(&self, out: &mut [T], f: F) {
        if self.on {
            out.par_iter_mut()
                .with_min_len(1024)
                .enumerate()
                .for_each(|(i, o)| *o = f(i));
        } else {
            InOrder.map(out, f);
        }
    }
}
