//! `[physics]`: the rapier backend's contact material and solver
//! ([`PhysicsSpec`](crate::spec::PhysicsSpec)), resolved from the raw table with the defaults
//! and ranges of [`super::keys`] and written back to it.

use super::keys::key;
use super::{RawPhysics, SceneError, SceneErrorKind};
use crate::spec::physics::{PhysicsSpec, Recycling, Split};

/// A rapier iteration count: `physics.<name>`'s default and range.
fn iterations(name: &str, given: Option<u32>) -> Result<u32, SceneError> {
    Ok(key(name).count(given.map(i64::from))? as u32)
}

/// `physics.threads`: above 1 only where rapier was built with its threads.
fn threads(given: Option<u32>) -> Result<u32, SceneError> {
    let threads = iterations("physics.threads", given)?;
    if threads > 1 && !cfg!(feature = "parallel") {
        return Err(SceneError::new(
            "physics.threads",
            SceneErrorKind::Rule(format!(
                "{threads} threads for rapier, but this build runs rapier on one; build with \
                 `--features parallel` (docs/semantics.md §5.2)"
            )),
        ));
    }
    Ok(threads)
}

/// Checks `[physics]`.
pub(super) fn resolve(raw: RawPhysics) -> Result<PhysicsSpec, SceneError> {
    let recycling = key("physics.contact_recycling");
    Ok(PhysicsSpec {
        restitution: key("physics.restitution").num(raw.restitution)?,
        friction: key("physics.friction").num(raw.friction)?,
        solver_iterations: iterations("physics.solver_iterations", raw.solver_iterations)?,
        contact_frequency: key("physics.contact_frequency").num(raw.contact_frequency)?,
        contact_damping: key("physics.contact_damping").num(raw.contact_damping)?,
        prediction_distance: key("physics.prediction_distance").num(raw.prediction_distance)?,
        stabilization_iterations: iterations(
            "physics.stabilization_iterations",
            raw.stabilization_iterations,
        )?,
        pgs_iterations: iterations("physics.pgs_iterations", raw.pgs_iterations)?,
        adaptive_prediction: key("physics.adaptive_prediction").switch(raw.adaptive_prediction),
        max_parts: iterations("physics.max_parts", raw.max_parts)?,
        split: {
            let split = key("physics.split");
            Split::from_name(split.word(raw.split.as_deref())?).expect("a listed word")
        },
        threads: threads(raw.threads)?,
        contact_recycling: match raw.contact_recycling.as_deref() {
            None => Recycling::from_name(recycling.word(None)?).expect("a listed word"),
            Some(word) => Recycling::from_name(word).ok_or_else(|| {
                // This key's message has always had this form.
                SceneError::at(
                    recycling.name,
                    format!("expected \"rapier\", \"bounded\" or \"off\", got {word:?}"),
                )
            })?,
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
        split: Some(spec.split.name().into()),
        contact_recycling: Some(spec.contact_recycling.name().into()),
        threads: Some(spec.threads),
    }
}
