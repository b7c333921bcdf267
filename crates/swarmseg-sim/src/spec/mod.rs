//! The specs: what a compiled scene says of its robots, walls, physics, filters and faults,
//! as plain data. This is the leaf the rest of the crate stands on: the scene
//! ([`crate::scene`]) compiles and owns these values, and the robot models, backends and
//! filters are each built from their own spec, never from a whole scene. Nothing here imports
//! anything of this crate.
//!
//! Every field's default, unit and range is the scene key's (`scene::keys::KEYS`, the table
//! of docs/semantics.md); a field's doc says it too, and `tests/semantics.rs` checks that the
//! two agree.

pub mod arena;
pub mod faults;
pub mod physics;
pub mod robot;
pub mod safety;

pub use arena::{Arena, ArenaSpec, Wall, WallMask, WallTouches};
pub use faults::FaultSpec;
pub use physics::{PhysicsSpec, Recycling, Split};
pub use robot::{BicycleSpec, DriveSpec, Mapping, RobotSpec, Unicycle, UnicycleSpec};
pub use safety::{BarrierSpec, FilterSpec, QpSolver, RobotariumSpec};

use serde::{Deserialize, Serialize};

/// Which dynamics run the robots (docs/semantics.md §2.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    /// Exact double integrator, semi-implicit Euler.
    Ideal,
    /// rapier rigid bodies with real contacts.
    Rapier,
}

impl BackendKind {
    /// The name used in scene files and summaries.
    pub fn name(self) -> &'static str {
        match self {
            BackendKind::Ideal => "ideal",
            BackendKind::Rapier => "rapier",
        }
    }

    /// Parses `ideal` or `rapier`.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "ideal" => Some(BackendKind::Ideal),
            "rapier" => Some(BackendKind::Rapier),
            _ => None,
        }
    }
}
