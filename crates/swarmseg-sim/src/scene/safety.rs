//! `[controller] safety`: the barrier-certificate filter between the law and the actuators
//! (docs/semantics.md §2.9; [`crate::safety`]), resolved from the raw keys and written back.

use super::validate::positive;
use super::{RawController, SceneError};
use crate::safety::{BarrierSpec, QpSolver};

/// The Robotarium's barrier gain, the default of `barrier_gain`.
pub const DEFAULT_BARRIER_GAIN: f64 = 100.0;

/// Checks `safety`, `safety_distance` and `barrier_gain` for robots of `radius` that hear each
/// other within `c`, with collision avoidance acting below `c_out` (the default distance).
pub(super) fn resolve(
    raw: &RawController,
    radius: f64,
    c: f64,
    c_out: f64,
) -> Result<Option<BarrierSpec>, SceneError> {
    match raw.safety.as_deref().unwrap_or("none") {
        "none" => {
            let keys = [
                ("safety_distance", raw.safety_distance.is_some()),
                ("barrier_gain", raw.barrier_gain.is_some()),
                ("safety_solver", raw.safety_solver.is_some()),
            ];
            if let Some((key, _)) = keys.iter().find(|(_, set)| *set) {
                return Err(SceneError::at(
                    format!("controller.{key}"),
                    "only for safety = \"barrier\" (safety is \"none\")",
                ));
            }
            Ok(None)
        }
        "barrier" => {
            let distance = positive(
                "controller.safety_distance",
                raw.safety_distance.unwrap_or(c_out),
            )?;
            if distance < 2.0 * radius || distance >= c {
                return Err(SceneError::at(
                    "controller.safety_distance",
                    format!(
                        "must be at least 2·R_b = {} (bodies touch closer) and below c = {c} \
                         (robots only see neighbours within c), got {distance}",
                        2.0 * radius
                    ),
                ));
            }
            let solver = match raw.safety_solver.as_deref().unwrap_or("exact") {
                "exact" => QpSolver::Exact,
                "clarabel" => QpSolver::Clarabel,
                other => {
                    return Err(SceneError::at(
                        "controller.safety_solver",
                        format!("unknown solver {other:?} (expected \"exact\" or \"clarabel\")"),
                    ))
                }
            };
            Ok(Some(BarrierSpec {
                distance,
                gain: positive(
                    "controller.barrier_gain",
                    raw.barrier_gain.unwrap_or(DEFAULT_BARRIER_GAIN),
                )?,
                solver,
            }))
        }
        other => Err(SceneError::at(
            "controller.safety",
            format!("unknown safety layer {other:?} (expected \"none\" or \"barrier\")"),
        )),
    }
}

/// Writes the keys back into `raw` (every default written out).
pub(super) fn to_raw(spec: &Option<BarrierSpec>, raw: &mut RawController) {
    match spec {
        None => raw.safety = Some("none".into()),
        Some(b) => {
            raw.safety = Some("barrier".into());
            raw.safety_distance = Some(b.distance);
            raw.barrier_gain = Some(b.gain);
            raw.safety_solver = Some(b.solver.name().into());
        }
    }
}
