//! The dimension as a type: [`Dim<D>`] is `D = 2` or `D = 3`, and nothing else.
//!
//! Everything in swarmseg is generic over a `const D: usize`; the crates that wrap a 2D and a
//! 3D library (parry2d/parry3d in `swarmseg-geometry`, rapier2d/rapier3d in `swarmseg-sim`)
//! hang their per-dimension types on `Dim<2>` and `Dim<3>` through traits of their own, so the
//! code above them is written once and a `Dim<4>` does not compile. [`Dimension`] is the value a
//! scene file gives, turned into a type in exactly one place (`swarmseg_sim::dim::dispatch`).

use crate::Vector;

/// The dimension `D` as a type.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dim<const D: usize>;

mod sealed {
    pub trait Sealed {}
    impl Sealed for super::Dim<2> {}
    impl Sealed for super::Dim<3> {}
}

/// Implemented for `Dim<2>` and `Dim<3>` only (sealed).
pub trait Supported: sealed::Sealed + Send + Sync + 'static {
    /// `D`.
    const D: usize;
}

impl Supported for Dim<2> {
    const D: usize = 2;
}

impl Supported for Dim<3> {
    const D: usize = 3;
}

/// The type-level switch on the dimension: `D`-dimensional data seen as what it is, 2D or 3D,
/// so that code which must differ (a 2D or a 3D Rerun archetype, say) is written as two typed
/// arms instead of an `if D == 2` over untyped indices. Implemented for `Dim<2>` (which takes
/// the first arm) and `Dim<3>` (the second).
pub trait Select<const D: usize>: Supported {
    /// `two(v)` in 2D, `three(v)` in 3D.
    fn select<'a, R>(
        v: &'a [Vector<D>],
        two: impl FnOnce(&'a [Vector<2>]) -> R,
        three: impl FnOnce(&'a [Vector<3>]) -> R,
    ) -> R;
}

impl Select<2> for Dim<2> {
    fn select<'a, R>(
        v: &'a [Vector<2>],
        two: impl FnOnce(&'a [Vector<2>]) -> R,
        _: impl FnOnce(&'a [Vector<3>]) -> R,
    ) -> R {
        two(v)
    }
}

impl Select<3> for Dim<3> {
    fn select<'a, R>(
        v: &'a [Vector<3>],
        _: impl FnOnce(&'a [Vector<2>]) -> R,
        three: impl FnOnce(&'a [Vector<3>]) -> R,
    ) -> R {
        three(v)
    }
}

/// The dimension of a scene, as read from its file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// The plane.
    Two,
    /// Space.
    Three,
}

impl Dimension {
    /// `2` or `3`.
    pub fn get(self) -> usize {
        match self {
            Dimension::Two => 2,
            Dimension::Three => 3,
        }
    }

    /// The dimension `d`, if it is 2 or 3.
    pub fn new(d: usize) -> Option<Self> {
        match d {
            2 => Some(Dimension::Two),
            3 => Some(Dimension::Three),
            _ => None,
        }
    }
}

impl std::fmt::Display for Dimension {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}D", self.get())
    }
}
