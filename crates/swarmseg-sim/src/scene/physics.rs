//! `[physics]`: the rapier backend's contact material and how its solver holds contacts,
//! resolved from the raw table and written back to it, in the pattern of [`crate::faults`].
//! The defaults, and the measurements behind them, are the rapier backend's module
//! documentation.

use super::validate::{finite, non_negative, positive};
use super::{RawPhysics, SceneError};

/// Contact material and solver settings of the rapier backend.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsSpec {
    /// Coefficient of restitution (default: `0`).
    pub restitution: f64,
    /// Coefficient of friction between bodies (default: `0.5`).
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
    /// rapier's stabilization iterations per solver iteration (default: rapier's `1`): the
    /// passes that push interpenetrating bodies apart.
    pub stabilization_iterations: u32,
    /// rapier's inner PGS iterations per solver iteration (default: rapier's `1`).
    pub pgs_iterations: u32,
    /// How long rapier may reuse a contact pair's points instead of computing them again
    /// (default: `bounded`, where rapier's own window lets a few pairs meet unannounced; the
    /// rapier backend's module docs).
    pub contact_recycling: Recycling,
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
}

/// The default contact stiffness, Hz (rapier's is 30).
pub const DEFAULT_CONTACT_FREQUENCY: f64 = 240.0;
/// The default solver iterations (rapier's is 4).
pub const DEFAULT_SOLVER_ITERATIONS: u32 = 8;
/// The default contact damping ratio (rapier's).
pub const DEFAULT_CONTACT_DAMPING: f64 = 10.0;
/// The default prediction distance, m (rapier's `normalized_prediction_distance` at a length
/// unit of 1 m).
pub const DEFAULT_PREDICTION_DISTANCE: f64 = 0.02;

/// The default of `max_parts`.
pub const DEFAULT_MAX_PARTS: u32 = 32;

/// The most iterations of any kind a scene may ask of rapier's solver.
pub const MAX_ITERATIONS: u32 = 1000;

/// Checks `[physics]`.
pub(super) fn resolve(raw: RawPhysics) -> Result<PhysicsSpec, SceneError> {
    let restitution = non_negative("physics.restitution", raw.restitution.unwrap_or(0.0))?;
    if restitution > 1.0 {
        return Err(SceneError::at(
            "physics.restitution",
            format!("must be at most 1, got {restitution}"),
        ));
    }
    let iterations = |key: &str, v: Option<u32>, default: u32| -> Result<u32, SceneError> {
        let n = v.unwrap_or(default);
        if n == 0 || n > MAX_ITERATIONS {
            return Err(SceneError::at(
                key,
                format!("must be 1..={MAX_ITERATIONS}, got {n}"),
            ));
        }
        Ok(n)
    };
    let prediction_distance = non_negative(
        "physics.prediction_distance",
        raw.prediction_distance
            .unwrap_or(DEFAULT_PREDICTION_DISTANCE),
    )?;
    Ok(PhysicsSpec {
        restitution,
        friction: non_negative("physics.friction", raw.friction.unwrap_or(0.5))?,
        solver_iterations: iterations(
            "physics.solver_iterations",
            raw.solver_iterations,
            DEFAULT_SOLVER_ITERATIONS,
        )?,
        contact_frequency: positive(
            "physics.contact_frequency",
            raw.contact_frequency.unwrap_or(DEFAULT_CONTACT_FREQUENCY),
        )?,
        contact_damping: non_negative(
            "physics.contact_damping",
            raw.contact_damping.unwrap_or(DEFAULT_CONTACT_DAMPING),
        )?,
        prediction_distance: finite("physics.prediction_distance", prediction_distance)?,
        stabilization_iterations: iterations(
            "physics.stabilization_iterations",
            raw.stabilization_iterations,
            1,
        )?,
        pgs_iterations: iterations("physics.pgs_iterations", raw.pgs_iterations, 1)?,
        adaptive_prediction: raw.adaptive_prediction.unwrap_or(true),
        max_parts: iterations("physics.max_parts", raw.max_parts, DEFAULT_MAX_PARTS)?,
        contact_recycling: match raw.contact_recycling.as_deref() {
            Some("rapier") => Recycling::Rapier,
            None | Some("bounded") => Recycling::Bounded,
            Some("off") => Recycling::Off,
            Some(other) => {
                return Err(SceneError::at(
                    "physics.contact_recycling",
                    format!("expected \"rapier\", \"bounded\" or \"off\", got {other:?}"),
                ))
            }
        },
    })
}

/// The table with every default written out.
pub(super) fn to_raw(spec: &PhysicsSpec) -> RawPhysics {
    RawPhysics {
        restitution: Some(spec.restitution),
        friction: Some(spec.friction),
        solver_iterations: Some(spec.solver_iterations),
        contact_frequency: Some(spec.contact_frequency),
        contact_damping: Some(spec.contact_damping),
        prediction_distance: Some(spec.prediction_distance),
        stabilization_iterations: Some(spec.stabilization_iterations),
        pgs_iterations: Some(spec.pgs_iterations),
        adaptive_prediction: Some(spec.adaptive_prediction),
        max_parts: Some(spec.max_parts),
        contact_recycling: Some(spec.contact_recycling.name().into()),
    }
}
