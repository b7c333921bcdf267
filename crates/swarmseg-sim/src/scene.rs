//! Scene files (SPEC §5): parsing, validation with errors that name the key, and the resolved
//! [`Scene`] every backend runs.
//!
//! Parsing happens in two layers: serde reads the TOML into `Raw*` structs (unknown keys and
//! wrong types are rejected there, with the line), then [`Scene::from_toml_str`] checks every
//! value and resolves the defaults. A resolved scene prints back as complete TOML with
//! [`Scene::to_toml`].

use crate::expr_curve::ExprCurve;
use crate::faults::FaultSpec;
use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;
use std::path::Path;
use swarmseg_core::{ControllerParams, NamedCurve, Topology, TopologyError, TopologyKind};

/// A scene that could not be used, with the key (`controller.c_in`, `groups.sizes[2]`, …) or
/// line it is about.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// Dotted key path, or `None` when the TOML itself is malformed (the message has the line).
    pub key: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    /// An error about `key`.
    pub fn at(key: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            key: Some(key.into()),
            message: message.into(),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.key {
            Some(key) => write!(f, "`{key}`: {}", self.message),
            None => write!(f, "{}", self.message.trim_end()),
        }
    }
}

impl std::error::Error for SceneError {}

// ---------------------------------------------------------------------------------------------
// Raw layer: exactly the file's shape.

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawScene {
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    dim: Option<i64>,
    seed: Option<u64>,
    steps: Option<u64>,
    dt: Option<f64>,
    substeps: Option<u32>,
    backend: Option<String>,
    curve: Option<RawCurve>,
    groups: Option<RawGroups>,
    controller: Option<RawController>,
    topology: Option<RawTopology>,
    init: Option<RawInit>,
    robot: Option<RawRobot>,
    physics: Option<RawPhysics>,
    faults: Option<RawFaults>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawCurve {
    kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    x: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    y: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    z: Option<String>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawGroups {
    sizes: Option<Vec<i64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    names: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    order: Option<Vec<i64>>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    c: Option<f64>,
    c_out: Option<f64>,
    c_in: Option<f64>,
    gamma: Option<f64>,
    delta_b: Option<f64>,
    delta_w: Option<f64>,
    q_col: Option<f64>,
    k_b: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    u_max: Option<f64>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawTopology {
    kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    extra_edges: Option<i64>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawInit {
    kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    center: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    half_extent: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    min_separation: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    positions: Option<Vec<Vec<f64>>>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawRobot {
    radius: Option<f64>,
    mass: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_force: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    max_speed: Option<f64>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawPhysics {
    restitution: Option<f64>,
    friction: Option<f64>,
    solver_iterations: Option<u32>,
}

#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawFaults {
    position_noise: Option<f64>,
    message_loss: Option<f64>,
    actuator_noise: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    failures: Option<Vec<RawFailure>>,
    random_failures: Option<i64>,
    failure_step: Option<i64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawFailure {
    robot: i64,
    step: i64,
}

// ---------------------------------------------------------------------------------------------
// Resolved layer.

/// Which dynamics run the robots (SPEC §2 step 6).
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

/// The curve of a scene.
#[derive(Clone, Debug, PartialEq)]
pub enum CurveSpec {
    /// One of SPEC §4's named curves.
    Named(NamedCurve),
    /// Expressions in `d`, one per coordinate.
    Expr(Vec<String>),
}

impl CurveSpec {
    /// Builds the curve for `D` dimensions (the scene was validated, so this cannot fail).
    pub fn build<const D: usize>(&self) -> Box<dyn swarmseg_core::Curve<D>> {
        match self {
            CurveSpec::Named(c) => Box::new(*c),
            CurveSpec::Expr(parts) => {
                let named: Vec<(&'static str, &str)> = ["x", "y", "z"]
                    .into_iter()
                    .zip(parts.iter().map(String::as_str))
                    .collect();
                Box::new(ExprCurve::compile(&named).expect("validated expression"))
            }
        }
    }

    /// A short label: the curve's name, or `expr`.
    pub fn label(&self) -> String {
        match self {
            CurveSpec::Named(c) => c.name().to_string(),
            CurveSpec::Expr(parts) => format!("expr({})", parts.join(", ")),
        }
    }
}

/// One group, in hierarchy order.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// Display name.
    pub name: String,
    /// Number of robots.
    pub size: usize,
    /// Hierarchy key `h` (only compared; lower is nearer the curve's origin).
    pub key: i64,
}

/// How the robots are placed at step 0.
#[derive(Clone, Debug, PartialEq)]
pub enum InitSpec {
    /// Uniform in the box `center ± half_extent`, rejection-sampled to `min_separation`.
    Uniform {
        /// Box centre.
        center: Vec<f64>,
        /// Box half-size per axis.
        half_extent: Vec<f64>,
        /// Smallest allowed distance between two robots.
        min_separation: f64,
    },
    /// Given positions, one per robot, in hierarchy order.
    Explicit {
        /// The positions.
        positions: Vec<Vec<f64>>,
    },
}

/// The robots' bodies and actuators.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Body radius `R_b`.
    pub radius: f64,
    /// Mass `m`.
    pub mass: f64,
    /// Force saturation `‖m·u‖ ≤ max_force` (newtons), both backends.
    pub max_force: Option<f64>,
    /// Speed cap (m/s), both backends.
    pub max_speed: Option<f64>,
}

/// Contact material of the rapier backend.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsSpec {
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Coefficient of friction.
    pub friction: f64,
    /// rapier's solver iterations per rapier step (rapier's default 4). rapier integrates each
    /// step in this many sub-steps; 1 makes its integration plain semi-implicit Euler, the same
    /// as the ideal backend's.
    pub solver_iterations: u32,
}

/// A validated scene with every default filled in: the immutable model of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Scene name.
    pub name: String,
    /// 2 or 3.
    pub dim: usize,
    /// Seed of every random choice (topology, placement, offsets). At most `i64::MAX`, the
    /// range of a TOML integer (so that [`Scene::to_toml`] can write it).
    pub seed: u64,
    /// Control steps to run.
    pub steps: u64,
    /// Control period (s).
    pub dt: f64,
    /// Integration sub-steps per control step.
    pub substeps: u32,
    /// The dynamics.
    pub backend: BackendKind,
    /// The curve.
    pub curve: CurveSpec,
    /// Groups in hierarchy order (lowest first).
    pub groups: Vec<Group>,
    /// Controller parameters.
    pub controller: ControllerParams,
    /// The underlying topology.
    pub topology: TopologyKind,
    /// Placement at step 0.
    pub init: InitSpec,
    /// Bodies and actuators.
    pub robot: RobotSpec,
    /// Contact material (rapier).
    pub physics: PhysicsSpec,
    /// Noise, message loss and robot failures (all off by default; [`crate::faults`]).
    pub faults: FaultSpec,
    /// Things that do not stop the run but void an assumption (printed by the CLI).
    pub warnings: Vec<String>,
}

/// Seeds of the independent random choices of a scene, derived from its `seed`.
#[derive(Clone, Copy, Debug)]
pub enum SeedPurpose {
    /// The random topology.
    Topology,
    /// Initial placement.
    Init,
    /// The controller's per-robot streams.
    Controller,
    /// The faults' draws (noise, loss, which robots fail).
    Faults,
}

impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Self, SceneError> {
        let text = read_text(path)?;
        Self::from_toml_str(&text).map_err(|mut e| {
            if e.key.is_none() {
                e.message = format!("{}: {}", path.display(), e.message);
            }
            e
        })
    }

    /// Parses and validates a scene from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self, SceneError> {
        let raw: RawScene = toml::from_str(text).map_err(|e| SceneError {
            key: None,
            message: format!("invalid scene TOML: {e}"),
        })?;
        resolve(raw)
    }

    /// Total number of robots.
    pub fn robot_count(&self) -> usize {
        self.groups.iter().map(|g| g.size).sum()
    }

    /// Each robot's group index (hierarchy position), robots laid out group by group.
    pub fn robot_groups(&self) -> Vec<u32> {
        self.groups
            .iter()
            .enumerate()
            .flat_map(|(k, g)| std::iter::repeat_n(k as u32, g.size))
            .collect()
    }

    /// Each robot's hierarchy key `h_i`.
    pub fn hierarchy_keys(&self) -> Vec<i64> {
        self.groups
            .iter()
            .flat_map(|g| std::iter::repeat_n(g.key, g.size))
            .collect()
    }

    /// The seed of one purpose, derived from [`Scene::seed`].
    pub fn seed_for(&self, purpose: SeedPurpose) -> u64 {
        derive_seed(self.seed, purpose as u64)
    }

    /// The topology (built from the scene's seed; the same every time).
    pub fn build_topology(&self) -> Result<Topology, TopologyError> {
        let mut rng = SmallRng::seed_from_u64(self.seed_for(SeedPurpose::Topology));
        Topology::build(self.topology, self.robot_count(), &mut rng)
    }

    /// The positions at step 0, in hierarchy order, each of length `dim`.
    pub fn initial_positions(&self) -> Result<Vec<Vec<f64>>, SceneError> {
        match &self.init {
            InitSpec::Explicit { positions } => Ok(positions.clone()),
            InitSpec::Uniform {
                center,
                half_extent,
                min_separation,
            } => {
                let mut rng = SmallRng::seed_from_u64(self.seed_for(SeedPurpose::Init));
                place_uniform(
                    self.robot_count(),
                    center,
                    half_extent,
                    *min_separation,
                    &mut rng,
                )
            }
        }
    }

    /// The complete scene as TOML, every default written out; parses back to the same scene.
    pub fn to_toml(&self) -> String {
        let curve = match &self.curve {
            CurveSpec::Named(c) => RawCurve {
                kind: Some(c.name().into()),
                ..Default::default()
            },
            CurveSpec::Expr(p) => RawCurve {
                kind: Some("expr".into()),
                x: p.first().cloned(),
                y: p.get(1).cloned(),
                z: p.get(2).cloned(),
            },
        };
        let (kind, extra) = match self.topology {
            TopologyKind::RandomTree { extra_edges } => ("random-tree", Some(extra_edges as i64)),
            TopologyKind::Ring => ("ring", None),
            TopologyKind::Path => ("path", None),
            TopologyKind::Complete => ("complete", None),
        };
        let init = match &self.init {
            InitSpec::Uniform {
                center,
                half_extent,
                min_separation,
            } => RawInit {
                kind: Some("uniform".into()),
                center: Some(center.clone()),
                half_extent: Some(half_extent.clone()),
                min_separation: Some(*min_separation),
                positions: None,
            },
            InitSpec::Explicit { positions } => RawInit {
                kind: Some("explicit".into()),
                positions: Some(positions.clone()),
                ..Default::default()
            },
        };
        let c = &self.controller;
        let f = &self.faults;
        let raw = RawScene {
            name: Some(self.name.clone()),
            dim: Some(self.dim as i64),
            seed: Some(self.seed),
            steps: Some(self.steps),
            dt: Some(self.dt),
            substeps: Some(self.substeps),
            backend: Some(self.backend.name().into()),
            curve: Some(curve),
            groups: Some(RawGroups {
                sizes: Some(self.groups.iter().map(|g| g.size as i64).collect()),
                names: Some(self.groups.iter().map(|g| g.name.clone()).collect()),
                order: Some(self.groups.iter().map(|g| g.key).collect()),
            }),
            controller: Some(RawController {
                c: Some(c.c),
                c_out: Some(c.c_out),
                c_in: Some(c.c_in),
                gamma: Some(c.gamma),
                delta_b: Some(c.delta_b),
                delta_w: Some(c.delta_w),
                q_col: Some(c.q_col),
                k_b: Some(c.k_b),
                u_max: c.u_max,
            }),
            topology: Some(RawTopology {
                kind: Some(kind.into()),
                extra_edges: extra,
            }),
            init: Some(init),
            robot: Some(RawRobot {
                radius: Some(self.robot.radius),
                mass: Some(self.robot.mass),
                max_force: self.robot.max_force,
                max_speed: self.robot.max_speed,
            }),
            physics: Some(RawPhysics {
                restitution: Some(self.physics.restitution),
                friction: Some(self.physics.friction),
                solver_iterations: Some(self.physics.solver_iterations),
            }),
            faults: Some(RawFaults {
                position_noise: Some(f.position_noise),
                message_loss: Some(f.message_loss),
                actuator_noise: Some(f.actuator_noise),
                failures: (!f.listed_failures.is_empty()).then(|| {
                    f.listed_failures
                        .iter()
                        .map(|&(robot, step)| RawFailure {
                            robot: robot as i64,
                            step: step as i64,
                        })
                        .collect()
                }),
                random_failures: Some(f.random_failures as i64),
                failure_step: Some(f.failure_step as i64),
            }),
        };
        toml::to_string(&raw).expect("a resolved scene serialises")
    }
}

/// A file's text, or an error naming the file.
pub(crate) fn read_text(path: &Path) -> Result<String, SceneError> {
    std::fs::read_to_string(path).map_err(|e| SceneError {
        key: None,
        message: format!("cannot read {}: {e}", path.display()),
    })
}

/// SplitMix64 of a seed and a purpose.
pub(crate) fn derive_seed(seed: u64, purpose: u64) -> u64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15u64.wrapping_mul(purpose + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

// ---------------------------------------------------------------------------------------------
// Validation.

fn finite(key: &str, v: f64) -> Result<f64, SceneError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(SceneError::at(
            key,
            format!("must be a finite number, got {v}"),
        ))
    }
}

fn positive(key: &str, v: f64) -> Result<f64, SceneError> {
    finite(key, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(SceneError::at(
            key,
            format!("must be greater than 0, got {v}"),
        ))
    }
}

fn non_negative(key: &str, v: f64) -> Result<f64, SceneError> {
    finite(key, v)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err(SceneError::at(key, format!("must be 0 or more, got {v}")))
    }
}

fn vector(key: &str, v: &[f64], dim: usize) -> Result<Vec<f64>, SceneError> {
    if v.len() != dim {
        return Err(SceneError::at(
            key,
            format!("must have {dim} components (dim = {dim}), got {}", v.len()),
        ));
    }
    for (k, x) in v.iter().enumerate() {
        finite(&format!("{key}[{k}]"), *x)?;
    }
    Ok(v.to_vec())
}

fn missing(key: &str) -> SceneError {
    SceneError::at(key, "is required")
}

fn resolve(raw: RawScene) -> Result<Scene, SceneError> {
    let dim = match raw.dim {
        Some(d @ (2 | 3)) => d as usize,
        Some(d) => return Err(SceneError::at("dim", format!("must be 2 or 3, got {d}"))),
        None => return Err(missing("dim")),
    };
    let name = raw.name.unwrap_or_else(|| "scene".into());
    let seed = raw.seed.unwrap_or(0);
    let steps = raw.steps.unwrap_or(20_000);
    if steps == 0 {
        return Err(SceneError::at("steps", "must be at least 1"));
    }
    let dt = positive("dt", raw.dt.unwrap_or(0.01))?;
    let substeps = raw.substeps.unwrap_or(1);
    if substeps == 0 {
        return Err(SceneError::at("substeps", "must be at least 1"));
    }
    let backend = match raw.backend.as_deref() {
        None => BackendKind::Ideal,
        Some(b) => BackendKind::from_name(b).ok_or_else(|| {
            SceneError::at(
                "backend",
                format!("unknown backend {b:?} (expected \"ideal\" or \"rapier\")"),
            )
        })?,
    };

    let curve = resolve_curve(raw.curve.ok_or_else(|| missing("curve"))?, dim)?;
    let groups = resolve_groups(raw.groups.ok_or_else(|| missing("groups"))?)?;
    let controller = resolve_controller(raw.controller.unwrap_or_default())?;
    let robot = resolve_robot(raw.robot.unwrap_or_default(), &controller)?;
    let physics = resolve_physics(raw.physics.unwrap_or_default())?;
    let n: usize = groups.iter().map(|g| g.size).sum();
    let faults = resolve_faults(
        raw.faults.unwrap_or_default(),
        n,
        derive_seed(seed, SeedPurpose::Faults as u64),
    )?;
    let topology = resolve_topology(raw.topology.unwrap_or_default(), n)?;
    let init = resolve_init(raw.init.unwrap_or_default(), dim, n, &controller)?;

    // Lay the groups out in hierarchy order (a stable sort by key), permuting explicit
    // positions with them, so a scene listed out of order is the same scene as the sorted one.
    let mut order: Vec<usize> = (0..groups.len()).collect();
    order.sort_by_key(|&k| groups[k].key);
    let init = match init {
        InitSpec::Explicit { positions } => {
            let mut starts = Vec::with_capacity(groups.len());
            let mut acc = 0;
            for g in &groups {
                starts.push(acc);
                acc += g.size;
            }
            let sorted = order
                .iter()
                .flat_map(|&k| {
                    positions[starts[k]..starts[k] + groups[k].size]
                        .iter()
                        .cloned()
                })
                .collect();
            InitSpec::Explicit { positions: sorted }
        }
        other => other,
    };
    let groups: Vec<Group> = order.iter().map(|&k| groups[k].clone()).collect();

    let mut scene = Scene {
        name,
        dim,
        seed,
        steps,
        dt,
        substeps,
        backend,
        curve,
        groups,
        controller,
        topology,
        init,
        robot,
        physics,
        faults,
        warnings: Vec::new(),
    };

    let topo = scene
        .build_topology()
        .map_err(|e| SceneError::at("topology.extra_edges", e.to_string()))?;
    let degree = topo.max_degree();
    let stiffness = scene.dt * scene.controller.k_b * degree as f64;
    if stiffness >= 1.0 {
        return Err(SceneError::at(
            "controller.k_b",
            format!(
                "unstable consensus step: dt · k_b · max_degree = {} · {} · {degree} = {stiffness:.3} must be below 1 \
                 (lower k_b or dt, or use a sparser topology)",
                scene.dt, scene.controller.k_b
            ),
        ));
    }
    scene.initial_positions()?;
    scene.warnings = assumption_v_warnings(&scene);
    Ok(scene)
}

fn resolve_curve(raw: RawCurve, dim: usize) -> Result<CurveSpec, SceneError> {
    let kind = raw.kind.ok_or_else(|| missing("curve.kind"))?;
    let comps = [("x", &raw.x), ("y", &raw.y), ("z", &raw.z)];
    if kind != "expr" {
        let named = NamedCurve::from_name(&kind).ok_or_else(|| {
            let names: Vec<_> = NamedCurve::ALL.iter().map(|c| c.name()).collect();
            SceneError::at(
                "curve.kind",
                format!(
                    "unknown curve {kind:?} (expected one of {}, or \"expr\")",
                    names.join(", ")
                ),
            )
        })?;
        if named.dim() != dim {
            return Err(SceneError::at(
                "curve.kind",
                format!(
                    "curve {kind:?} is {}D but the scene has dim = {dim}",
                    named.dim()
                ),
            ));
        }
        if let Some((c, _)) = comps.iter().find(|(_, v)| v.is_some()) {
            return Err(SceneError::at(
                format!("curve.{c}"),
                format!("only for kind = \"expr\" (kind is {kind:?})"),
            ));
        }
        return Ok(CurveSpec::Named(named));
    }
    let mut parts = Vec::new();
    for (k, (c, v)) in comps.iter().enumerate() {
        match (k < dim, v) {
            (true, Some(text)) => parts.push((*c, text.as_str())),
            (true, None) => return Err(missing(&format!("curve.{c}"))),
            (false, Some(_)) => {
                return Err(SceneError::at(
                    format!("curve.{c}"),
                    format!("not allowed when dim = {dim}"),
                ))
            }
            (false, None) => {}
        }
    }
    ExprCurve::compile(&parts)
        .map_err(|e| SceneError::at(format!("curve.{}", e.component), e.message))?;
    Ok(CurveSpec::Expr(
        parts.iter().map(|(_, t)| t.to_string()).collect(),
    ))
}

/// The largest swarm a scene may hold (ten times the largest the benchmarks time; beyond it the
/// per-robot state alone outgrows a workstation's memory, found by the fuzzer with 10¹² robots).
pub const MAX_ROBOTS: usize = 10_000_000;

fn resolve_groups(raw: RawGroups) -> Result<Vec<Group>, SceneError> {
    let sizes = raw.sizes.ok_or_else(|| missing("groups.sizes"))?;
    if sizes.is_empty() {
        return Err(SceneError::at(
            "groups.sizes",
            "must list at least one group",
        ));
    }
    for (k, &s) in sizes.iter().enumerate() {
        if s <= 0 {
            return Err(SceneError::at(
                format!("groups.sizes[{k}]"),
                format!("a group needs at least one robot, got {s}"),
            ));
        }
    }
    let total = sizes.iter().fold(0i64, |acc, &s| acc.saturating_add(s));
    if total > MAX_ROBOTS as i64 {
        return Err(SceneError::at(
            "groups.sizes",
            format!("the swarm has {total} robots; at most {MAX_ROBOTS} are supported"),
        ));
    }
    let names = match raw.names {
        Some(names) if names.len() != sizes.len() => {
            return Err(SceneError::at(
                "groups.names",
                format!("has {} names for {} groups", names.len(), sizes.len()),
            ))
        }
        Some(names) => names,
        None => (0..sizes.len()).map(|k| format!("group-{k}")).collect(),
    };
    let order = match raw.order {
        Some(order) if order.len() != sizes.len() => {
            return Err(SceneError::at(
                "groups.order",
                format!("has {} entries for {} groups", order.len(), sizes.len()),
            ))
        }
        Some(order) => {
            let mut seen = HashMap::new();
            for (k, &o) in order.iter().enumerate() {
                if let Some(first) = seen.insert(o, k) {
                    return Err(SceneError::at(
                        "groups.order",
                        format!("value {o} is repeated (groups {first} and {k}); hierarchy keys must be distinct"),
                    ));
                }
            }
            order
        }
        None => (0..sizes.len() as i64).collect(),
    };
    Ok(sizes
        .iter()
        .zip(names)
        .zip(order)
        .map(|((&size, name), key)| Group {
            name,
            size: size as usize,
            key,
        })
        .collect())
}

fn resolve_controller(raw: RawController) -> Result<ControllerParams, SceneError> {
    let d = ControllerParams::default();
    let p = ControllerParams {
        c: positive("controller.c", raw.c.unwrap_or(d.c))?,
        c_out: positive("controller.c_out", raw.c_out.unwrap_or(d.c_out))?,
        c_in: positive("controller.c_in", raw.c_in.unwrap_or(d.c_in))?,
        gamma: positive("controller.gamma", raw.gamma.unwrap_or(d.gamma))?,
        delta_b: non_negative("controller.delta_b", raw.delta_b.unwrap_or(d.delta_b))?,
        delta_w: non_negative("controller.delta_w", raw.delta_w.unwrap_or(d.delta_w))?,
        q_col: positive("controller.q_col", raw.q_col.unwrap_or(d.q_col))?,
        k_b: non_negative("controller.k_b", raw.k_b.unwrap_or(d.k_b))?,
        u_max: raw
            .u_max
            .map(|u| positive("controller.u_max", u))
            .transpose()?,
    };
    if p.c_in >= p.c_out {
        return Err(SceneError::at(
            "controller.c_in",
            format!("must be smaller than c_out ({}), got {}", p.c_out, p.c_in),
        ));
    }
    if p.c_out >= p.c {
        return Err(SceneError::at(
            "controller.c_out",
            format!("must be smaller than c ({}), got {}", p.c, p.c_out),
        ));
    }
    Ok(p)
}

fn resolve_topology(raw: RawTopology, n: usize) -> Result<TopologyKind, SceneError> {
    let kind = raw.kind.as_deref().unwrap_or("random-tree");
    let extra = match raw.extra_edges {
        Some(e) if e < 0 => {
            return Err(SceneError::at(
                "topology.extra_edges",
                format!("must be 0 or more, got {e}"),
            ))
        }
        e => e,
    };
    let only_tree = || {
        SceneError::at(
            "topology.extra_edges",
            format!("only for kind = \"random-tree\" (kind is {kind:?})"),
        )
    };
    match kind {
        "random-tree" => {
            // The default is the authors' one extra edge, when the swarm has a non-edge left.
            let non_edges =
                (n.saturating_mul(n.saturating_sub(1)) / 2).saturating_sub(n.saturating_sub(1));
            let extra_edges = extra.map_or(1.min(non_edges), |e| e as usize);
            Ok(TopologyKind::RandomTree { extra_edges })
        }
        "ring" | "path" | "complete" if extra.is_some() => Err(only_tree()),
        "ring" => Ok(TopologyKind::Ring),
        "path" => Ok(TopologyKind::Path),
        "complete" => Ok(TopologyKind::Complete),
        other => Err(SceneError::at(
            "topology.kind",
            format!("unknown topology {other:?} (expected \"random-tree\", \"ring\", \"path\" or \"complete\")"),
        )),
    }
}

fn resolve_robot(raw: RawRobot, c: &ControllerParams) -> Result<RobotSpec, SceneError> {
    let radius = positive("robot.radius", raw.radius.unwrap_or(0.05))?;
    if 2.0 * radius > c.c_in {
        return Err(SceneError::at(
            "robot.radius",
            format!("2·R_b = {} must not exceed c_in = {} (bodies would touch before avoidance saturates)", 2.0 * radius, c.c_in),
        ));
    }
    Ok(RobotSpec {
        radius,
        mass: positive("robot.mass", raw.mass.unwrap_or(1.0))?,
        max_force: raw
            .max_force
            .map(|f| positive("robot.max_force", f))
            .transpose()?,
        max_speed: raw
            .max_speed
            .map(|s| positive("robot.max_speed", s))
            .transpose()?,
    })
}

fn resolve_physics(raw: RawPhysics) -> Result<PhysicsSpec, SceneError> {
    let restitution = non_negative("physics.restitution", raw.restitution.unwrap_or(0.0))?;
    if restitution > 1.0 {
        return Err(SceneError::at(
            "physics.restitution",
            format!("must be at most 1, got {restitution}"),
        ));
    }
    let solver_iterations = raw.solver_iterations.unwrap_or(4);
    if solver_iterations == 0 {
        return Err(SceneError::at(
            "physics.solver_iterations",
            "must be at least 1",
        ));
    }
    Ok(PhysicsSpec {
        restitution,
        friction: non_negative("physics.friction", raw.friction.unwrap_or(0.5))?,
        solver_iterations,
    })
}

fn resolve_faults(raw: RawFaults, n: usize, seed: u64) -> Result<FaultSpec, SceneError> {
    let message_loss = non_negative("faults.message_loss", raw.message_loss.unwrap_or(0.0))?;
    if message_loss > 1.0 {
        return Err(SceneError::at(
            "faults.message_loss",
            format!("is a probability, at most 1, got {message_loss}"),
        ));
    }
    let step = |key: &str, s: i64| -> Result<u64, SceneError> {
        u64::try_from(s).map_err(|_| SceneError::at(key, format!("must be 0 or more, got {s}")))
    };
    let mut listed = Vec::new();
    for (k, f) in raw.failures.unwrap_or_default().iter().enumerate() {
        let key = format!("faults.failures[{k}]");
        let robot = usize::try_from(f.robot)
            .ok()
            .filter(|&r| r < n)
            .ok_or_else(|| {
                SceneError::at(
                    format!("{key}.robot"),
                    format!(
                        "must be a robot index 0..{n} (hierarchy order), got {}",
                        f.robot
                    ),
                )
            })?;
        if listed.iter().any(|&(r, _)| r == robot) {
            return Err(SceneError::at(
                format!("{key}.robot"),
                format!("robot {robot} is listed twice"),
            ));
        }
        listed.push((robot, step(&format!("{key}.step"), f.step)?));
    }
    let random = raw.random_failures.unwrap_or(0);
    let free = n - listed.len();
    let random = usize::try_from(random)
        .ok()
        .filter(|&k| k <= free)
        .ok_or_else(|| {
            SceneError::at(
                "faults.random_failures",
                format!("must be 0..={free} (robots not already in `failures`), got {random}"),
            )
        })?;
    let failure_step = step("faults.failure_step", raw.failure_step.unwrap_or(0))?;
    let mut failures = listed.clone();
    if random > 0 {
        let mut rng = SmallRng::seed_from_u64(seed);
        let candidates: Vec<usize> = (0..n)
            .filter(|i| !listed.iter().any(|&(r, _)| r == *i))
            .collect();
        let chosen = rand::seq::index::sample(&mut rng, candidates.len(), random);
        failures.extend(chosen.iter().map(|k| (candidates[k], failure_step)));
    }
    failures.sort_unstable();
    Ok(FaultSpec {
        position_noise: non_negative("faults.position_noise", raw.position_noise.unwrap_or(0.0))?,
        message_loss,
        actuator_noise: non_negative("faults.actuator_noise", raw.actuator_noise.unwrap_or(0.0))?,
        failures,
        random_failures: random,
        failure_step,
        listed_failures: listed,
    })
}

fn resolve_init(
    raw: RawInit,
    dim: usize,
    n: usize,
    c: &ControllerParams,
) -> Result<InitSpec, SceneError> {
    let kind = raw.kind.as_deref().unwrap_or("uniform");
    match kind {
        "uniform" => {
            if raw.positions.is_some() {
                return Err(SceneError::at(
                    "init.positions",
                    "only for kind = \"explicit\"",
                ));
            }
            let center = vector(
                "init.center",
                raw.center.as_deref().unwrap_or(&vec![0.0; dim]),
                dim,
            )?;
            let half_extent = vector(
                "init.half_extent",
                raw.half_extent.as_deref().unwrap_or(&vec![2.0; dim]),
                dim,
            )?;
            for (k, h) in half_extent.iter().enumerate() {
                positive(&format!("init.half_extent[{k}]"), *h)?;
                if !(center[k] - h).is_finite() || !(center[k] + h).is_finite() {
                    return Err(SceneError::at(
                        format!("init.half_extent[{k}]"),
                        "center ± half_extent must stay finite",
                    ));
                }
            }
            let min_separation =
                non_negative("init.min_separation", raw.min_separation.unwrap_or(c.c_out))?;
            // Cheap volume bound before any sampling: each robot claims a ball of diameter
            // `min_separation`; a random packing fills well under half the box.
            let box_volume: f64 = half_extent.iter().map(|h| 2.0 * h).product();
            let claim = if dim == 2 {
                std::f64::consts::PI / 4.0 * min_separation.powi(2)
            } else {
                std::f64::consts::PI / 6.0 * min_separation.powi(3)
            };
            if n as f64 * claim > 0.5 * box_volume {
                return Err(SceneError::at(
                    "init.half_extent",
                    format!(
                        "the box is too small to place {n} robots at least {min_separation} apart; \
                         enlarge init.half_extent or lower init.min_separation"
                    ),
                ));
            }
            Ok(InitSpec::Uniform {
                center,
                half_extent,
                min_separation,
            })
        }
        "explicit" => {
            for key in [
                ("center", raw.center.is_some()),
                ("half_extent", raw.half_extent.is_some()),
                ("min_separation", raw.min_separation.is_some()),
            ] {
                if key.1 {
                    return Err(SceneError::at(
                        format!("init.{}", key.0),
                        "only for kind = \"uniform\"",
                    ));
                }
            }
            let positions = raw.positions.ok_or_else(|| missing("init.positions"))?;
            if positions.len() != n {
                return Err(SceneError::at(
                    "init.positions",
                    format!("has {} positions for {n} robots", positions.len()),
                ));
            }
            let positions = positions
                .iter()
                .enumerate()
                .map(|(k, p)| vector(&format!("init.positions[{k}]"), p, dim))
                .collect::<Result<Vec<_>, _>>()?;
            Ok(InitSpec::Explicit { positions })
        }
        other => Err(SceneError::at(
            "init.kind",
            format!("unknown placement {other:?} (expected \"uniform\" or \"explicit\")"),
        )),
    }
}

/// Rejection sampling in a box with a hash grid (cells of side `min_separation`), so that
/// placing 10⁶ robots stays linear.
fn place_uniform(
    n: usize,
    center: &[f64],
    half: &[f64],
    min_sep: f64,
    rng: &mut SmallRng,
) -> Result<Vec<Vec<f64>>, SceneError> {
    let dim = center.len();
    let mut out: Vec<Vec<f64>> = Vec::with_capacity(n);
    let cell = if min_sep > 0.0 { min_sep } else { 1.0 };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let key = |p: &[f64]| {
        let mut k = [0i64; 3];
        for (d, x) in p.iter().enumerate() {
            k[d] = (x / cell).floor() as i64;
        }
        k
    };
    let max_tries = 10_000usize.max(100 * n);
    let mut tries = 0;
    while out.len() < n {
        tries += 1;
        if tries > max_tries + 200 * out.len() {
            return Err(SceneError::at(
                "init.half_extent",
                format!(
                    "could not place {n} robots at least {min_sep} apart in the box (placed {} after {tries} tries); \
                     enlarge init.half_extent or lower init.min_separation",
                    out.len()
                ),
            ));
        }
        let p: Vec<f64> = (0..dim)
            .map(|d| center[d] + half[d] * (2.0 * rng.random::<f64>() - 1.0))
            .collect();
        let k = key(&p);
        let mut ok = true;
        if min_sep > 0.0 {
            let span = |d: usize| if d < dim { -1..=1 } else { 0..=0 };
            'search: for dx in span(0) {
                for dy in span(1) {
                    for dz in span(2) {
                        if let Some(list) = grid.get(&[
                            k[0].saturating_add(dx),
                            k[1].saturating_add(dy),
                            k[2].saturating_add(dz),
                        ]) {
                            for &j in list {
                                let q = &out[j as usize];
                                let d2: f64 = p.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum();
                                if d2 < min_sep * min_sep {
                                    ok = false;
                                    break 'search;
                                }
                            }
                        }
                    }
                }
            }
        }
        if ok {
            grid.entry(k).or_default().push(out.len() as u32);
            out.push(p);
        }
    }
    Ok(out)
}

/// Assumption (v) of Theorem 1: every group must fit in the offset box (side `2·W_max`) with
/// spacing `c_out`. Counted on a square/cubic lattice, a safe lower bound of the capacity.
fn assumption_v_warnings(scene: &Scene) -> Vec<String> {
    let p = &scene.controller;
    let side = 2.0 * p.w_max();
    // In f64: with a huge `c` the count overflows any integer (found by the fuzzer).
    let per_axis = (side / p.c_out).floor() + 1.0;
    let capacity = per_axis.powi(scene.dim as i32);
    scene
        .groups
        .iter()
        .enumerate()
        .filter(|(_, g)| g.size as f64 > capacity)
        .map(|(k, g)| {
            format!(
                "group {k} ({:?}) has {} robots but the offset box (side 2·W_max = {side:.3}) holds {capacity} at \
                 spacing c_out = {}: assumption (v) of Theorem 1 fails, segregation is no longer guaranteed",
                g.name, g.size, p.c_out
            )
        })
        .collect()
}
