//! The one place where a dimension read from a file (a [`Dimension`] value) becomes the type
//! [`Dim<D>`] that all code is generic over: [`dispatch`]. The CLI's commands, the library's
//! [`run_scene`](crate::run_scene) and the study layer's runs all go through it.

use crate::backend::rapier::Physics;
use crate::observer::Observer;
use swarmseg_core::{Dim, Dimension};

/// Everything the simulation needs of a dimension: its physics (and, through it, its geometry)
/// and the type-level plumbing below. Implemented for `Dim<2>` and `Dim<3>`.
pub trait SimDim<const D: usize>: Physics<D> {
    /// An observer of both dimensions as the `Observer<D>` it is here.
    fn observer<O: Observer<2> + Observer<3>>(observer: &mut O) -> &mut dyn Observer<D>;
}

impl SimDim<2> for Dim<2> {
    fn observer<O: Observer<2> + Observer<3>>(observer: &mut O) -> &mut dyn Observer<2> {
        observer
    }
}

impl SimDim<3> for Dim<3> {
    fn observer<O: Observer<2> + Observer<3>>(observer: &mut O) -> &mut dyn Observer<3> {
        observer
    }
}

/// A computation to run in a dimension chosen at run time.
pub trait InDimension {
    /// What it returns.
    type Output;
    /// Runs it in dimension `D`.
    fn run<const D: usize>(self) -> Self::Output
    where
        Dim<D>: SimDim<D>;
}

/// Runs `task` in `dim`: `task.run::<2>()` or `task.run::<3>()`.
pub fn dispatch<T: InDimension>(dim: Dimension, task: T) -> T::Output {
    match dim {
        Dimension::Two => task.run::<2>(),
        Dimension::Three => task.run::<3>(),
    }
}
