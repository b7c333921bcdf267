//! `[physics]` as the scene compiled it: the rapier backend's contact material and how its
//! solver holds contacts. The defaults, and the measurements behind them, are the rapier
//! backend's module documentation; every key's default and range is `scene::keys::KEYS`'.

/// Contact material and solver settings of the rapier backend.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsSpec {
    /// Coefficient of restitution, from 0 (plastic) to 1 (elastic) (default: `0`).
    pub restitution: f64,
    /// Coefficient of friction between bodies, 0 or more (default: `0.5`).
    pub friction: f64,
    /// rapier's solver iterations per rapier step (default: `8`, where rapier's is 4: a pushed
    /// column comes to rest with 8; the rapier backend's module docs). rapier integrates each
    /// step in this many sub-steps; 1 makes its integration plain semi-implicit Euler, the same
    /// as the ideal backend's.
    pub solver_iterations: u32,
    /// The natural frequency of rapier's soft contacts, Hz (default: `240`, where rapier's is
    /// 30): higher is stiffer.
    pub contact_frequency: f64,
    /// The damping ratio of rapier's soft contacts (default: rapier's `10`, overdamped).
    pub contact_damping: f64,
    /// How far ahead of touching rapier makes a contact, m (default: rapier's `0.02`): two
    /// bodies closing faster than this per rapier step can pass their contact's first step.
    /// With `adaptive_prediction` it is the floor.
    pub prediction_distance: f64,
    /// The prediction distance follows the bodies' speed each rapier step (default: `true`):
    /// 5 times the most two bodies can close in the step, within `prediction_distance` and
    /// `2·R_b`.
    pub adaptive_prediction: bool,
    /// With `adaptive_prediction`, the most rapier steps a sub-step is split into when bodies
    /// are so fast that two of them could close more than `2·R_b` in one (default: `32`: no
    /// pair passes through another up to rapier's own speed limit of 400 m/s at `h = 0.01 s`
    /// and `R_b = 5 cm`; 256 also keeps them within 5% of `R_b`, at up to 8 times the cost of
    /// a step where bodies are that fast; the rapier backend's module docs); `1` never splits.
    pub max_parts: u32,
    /// With `adaptive_prediction`, what splits a sub-step (default: `fastest`, the fastest
    /// body's reach, as every run before `pairs` was added; the rapier backend's module docs).
    pub split: Split,
    /// rapier's stabilization iterations per solver iteration (default: rapier's `1`): the
    /// passes that push interpenetrating bodies apart.
    pub stabilization_iterations: u32,
    /// rapier's inner PGS iterations per solver iteration (default: rapier's `1`).
    pub pgs_iterations: u32,
    /// How long rapier may reuse a contact pair's points instead of computing them again
    /// (default: `bounded`, where rapier's own window lets a few pairs meet unannounced; the
    /// rapier backend's module docs).
    pub contact_recycling: Recycling,
    /// The threads rapier's own step runs on (default: `1`; above 1 only in a build with the
    /// `parallel` feature). A run is the same, bit for bit, on any count: rapier's solver
    /// depends on how it colours the constraints, not on how it spreads them over threads
    /// (docs/semantics.md §5.2).
    pub threads: u32,
}

/// `physics.split`: when a sub-step is taken in several rapier steps (with
/// `adaptive_prediction`, up to `max_parts`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Split {
    /// Whenever the fastest body moves so fast that two bodies could close more than `2·R_b`
    /// in one rapier step, whether or not any pair is near enough to meet.
    Fastest,
    /// Only when a pair that can meet in the step closes more than `2·R_b` in it (their
    /// velocities' difference), its parts as many as that pair needs: a crowd streaming fast
    /// together does not split. A fast body meeting a wall does not split either: walls are
    /// met by rapier's continuous collision detection and the backend's backstop (the rapier
    /// backend's module docs), under either rule.
    Pairs,
}

impl Split {
    /// The scene file's word.
    pub fn name(self) -> &'static str {
        match self {
            Split::Fastest => "fastest",
            Split::Pairs => "pairs",
        }
    }

    /// The rule a scene file's word names.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "fastest" => Some(Split::Fastest),
            "pairs" => Some(Split::Pairs),
            _ => None,
        }
    }
}

/// `physics.contact_recycling`: rapier reuses a pair's contact points (none, for a pair not
/// yet within the prediction distance) while the two bodies' relative pose drifts less than a
/// window since they were last computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recycling {
    /// rapier's window, 5 cm at our length unit (the prediction distance for pairs without
    /// points): a pair last seen just outside the prediction distance can close to just short
    /// of touching with no points, then pass into each other in one step.
    Rapier,
    /// The window is half the prediction distance, following it: such a pair is at least half
    /// the prediction distance apart, more than it can close in a step.
    Bounded,
    /// Every pair's points computed every step.
    Off,
}

impl Recycling {
    /// The scene file's word.
    pub fn name(self) -> &'static str {
        match self {
            Recycling::Rapier => "rapier",
            Recycling::Bounded => "bounded",
            Recycling::Off => "off",
        }
    }

    /// The window a scene file's word names.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "rapier" => Some(Recycling::Rapier),
            "bounded" => Some(Recycling::Bounded),
            "off" => Some(Recycling::Off),
            _ => None,
        }
    }
}
