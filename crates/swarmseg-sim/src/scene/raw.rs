//! The raw layer of a scene file: exactly the file's shape, every key optional, nothing
//! checked but the TOML types and unknown keys (serde, `deny_unknown_fields`). A [`RawScene`] is
//! data, not a scene: [`Scene::compile`](super::Scene::compile) validates it into one.
//!
//! The field docs are in the README's "Scene format" and docs/semantics.md §5; a missing table is the same
//! as an empty one (every key at its default), except `[curve]` and `[groups]`, which a scene
//! must have.

use serde::{Deserialize, Serialize};

/// A scene file: top-level keys, then one table each.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub dim: Option<i64>,
    pub seed: Option<u64>,
    pub steps: Option<u64>,
    pub dt: Option<f64>,
    pub substeps: Option<u32>,
    pub backend: Option<String>,
    pub curve: Option<RawCurve>,
    pub groups: Option<RawGroups>,
    #[serde(default)]
    pub controller: RawController,
    #[serde(default)]
    pub topology: RawTopology,
    #[serde(default)]
    pub init: RawInit,
    #[serde(default)]
    pub robot: RawRobot,
    #[serde(default)]
    pub physics: RawPhysics,
    #[serde(default)]
    pub faults: RawFaults,
    #[serde(default)]
    pub neighbors: RawNeighbors,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arena: Option<super::arena::RawArena>,
}

/// `[curve]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCurve {
    pub kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub z: Option<String>,
}

/// `[groups]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawGroups {
    pub sizes: Option<Vec<i64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub names: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<Vec<i64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub colors: Option<Vec<String>>,
}

/// `[controller]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawController {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    pub c: Option<f64>,
    pub c_out: Option<f64>,
    pub c_in: Option<f64>,
    pub gamma: Option<f64>,
    pub delta_b: Option<f64>,
    pub delta_w: Option<f64>,
    pub q_col: Option<f64>,
    pub k_b: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub u_max: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d_same: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub d_other: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub neighbourhood: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub safety: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub safety_distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub barrier_gain: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub safety_solver: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub projection_distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub magnitude_limit: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub boundary: Option<Vec<f64>>,
}

/// The `[controller]` keys of the curve controller alone (not `c`, `c_out`: every controller
/// has neighbours and a collision radius).
pub const CURVE_ONLY_KEYS: [&str; 7] = [
    "c_in", "gamma", "delta_b", "delta_w", "q_col", "k_b", "u_max",
];

/// The `[controller]` keys of the `santos2014` baseline alone.
pub const SANTOS2014_KEYS: [&str; 4] = ["alpha", "d_same", "d_other", "neighbourhood"];

impl RawController {
    /// The curve-only keys set here, by name.
    pub fn curve_only_set(&self) -> Vec<&'static str> {
        let set = [
            self.c_in.is_some(),
            self.gamma.is_some(),
            self.delta_b.is_some(),
            self.delta_w.is_some(),
            self.q_col.is_some(),
            self.k_b.is_some(),
            self.u_max.is_some(),
        ];
        CURVE_ONLY_KEYS
            .iter()
            .zip(set)
            .filter(|(_, s)| *s)
            .map(|(k, _)| *k)
            .collect()
    }

    /// The santos2014-only keys set here, by name.
    pub fn santos2014_set(&self) -> Vec<&'static str> {
        let set = [
            self.alpha.is_some(),
            self.d_same.is_some(),
            self.d_other.is_some(),
            self.neighbourhood.is_some(),
        ];
        SANTOS2014_KEYS
            .iter()
            .zip(set)
            .filter(|(_, s)| *s)
            .map(|(k, _)| *k)
            .collect()
    }
}

impl RawScene {
    /// This raw scene made ready for the controller `kind` (`"curve"` or `"santos2014"`):
    /// the keys only the *other* controller has are removed (for `santos2014` also `[curve]`
    /// and `[topology]`). A sweep that varies `controller.kind` edits its base scene this way
    /// before its own edits, so a base written for one controller serves both; a scene file
    /// that mixes the two is refused by name.
    pub fn retarget_controller(&mut self, kind: &str) {
        let c = &mut self.controller;
        c.kind = Some(kind.to_string());
        if kind == "santos2014" {
            self.curve = None;
            self.topology = RawTopology::default();
            c.c_in = None;
            c.gamma = None;
            c.delta_b = None;
            c.delta_w = None;
            c.q_col = None;
            c.k_b = None;
            c.u_max = None;
        } else {
            c.alpha = None;
            c.d_same = None;
            c.d_other = None;
            c.neighbourhood = None;
        }
    }
}

/// `[topology]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTopology {
    pub kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub extra_edges: Option<i64>,
}

/// `[init]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawInit {
    pub kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub half_extent: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_separation: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub positions: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub headings: Option<Vec<f64>>,
}

/// `[robot]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRobot {
    pub radius: Option<f64>,
    pub mass: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_force: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_speed: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub drive: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel_radius: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axle_length: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_wheel_speed: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mapping: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub projection_distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angular_gain: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub traction: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale_to_wheels: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chassis: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheelbase: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_steer: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lookahead: Option<f64>,
}

/// `[physics]` (rapier only).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawPhysics {
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
    pub solver_iterations: Option<u32>,
    pub contact_frequency: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_damping: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prediction_distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stabilization_iterations: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub pgs_iterations: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive_prediction: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_parts: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_recycling: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub threads: Option<u32>,
}

/// `[faults]`.
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawFaults {
    pub position_noise: Option<f64>,
    pub message_loss: Option<f64>,
    pub actuator_noise: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failures: Option<Vec<RawFailure>>,
    pub random_failures: Option<i64>,
    pub failure_step: Option<i64>,
}

/// One entry of `faults.failures`.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawFailure {
    pub robot: i64,
    pub step: i64,
}

/// `[neighbors]`: how `C_i` and `K_i` are found (results never depend on it).
#[derive(Clone, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawNeighbors {
    pub method: Option<String>,
    pub skin: Option<f64>,
}
