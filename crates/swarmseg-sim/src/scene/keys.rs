//! Every scene key, once: its unit, default, allowed values and meaning ([`KEYS`]). The
//! validation reads its defaults and checks its ranges from here ([`Key::num`],
//! [`Key::word`], …), and docs/semantics.md's table of scene keys is generated from here
//! ([`markdown_table`], `swarmseg keys`; `tests/semantics.rs` fails when the two differ), so
//! a default is written in one place.
//!
//! Rules between keys (`c_in < c_out < c`, a stable consensus step, a box that fits the
//! swarm, …) are the validation's (`validate`), said in the table's words where they apply.

use super::check::{finite, non_negative, positive};
use super::error::{list_words, SceneError};
use crate::spec::robot::gritsbot as g;
use swarmseg_core::{ControllerParams, Santos2014Params};

/// A key's default (what an absent key means).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fallback {
    /// This number.
    Num(f64),
    /// This number, shown by its name (`π`).
    Named(f64, &'static str),
    /// This whole number.
    Int(i64),
    /// This switch.
    Bool(bool),
    /// This word.
    Word(&'static str),
    /// Absent means off (no limit, no table, none).
    Off,
    /// Derived from other keys or the seed, as said.
    Derived(&'static str),
    /// None: the key must be given (where its table applies).
    Required,
}

/// The values a key allows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Range {
    /// A finite number above 0.
    Positive,
    /// A finite number, 0 or more.
    NonNegative,
    /// A finite number in `[0, 1]`.
    Fraction,
    /// A whole number from `min` to `max`.
    Count {
        /// Smallest allowed.
        min: i64,
        /// Largest allowed.
        max: i64,
    },
    /// One of these words (`what` names the kind of thing, for the error message).
    Words {
        /// What a word names (`backend`, `drive`, …).
        what: &'static str,
        /// The words allowed.
        words: &'static [&'static str],
    },
    /// `true` or `false`.
    Switch,
    /// Said in words (lists, vectors, expressions).
    Text(&'static str),
}

/// One scene key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// The dotted key, `table.key` (top-level keys alone).
    pub name: &'static str,
    /// Its unit (empty: none).
    pub unit: &'static str,
    /// Its default.
    pub default: Fallback,
    /// What it allows.
    pub range: Range,
    /// What it does, in one sentence.
    pub doc: &'static str,
}

impl Key {
    /// The number given, or the default, checked against the range.
    pub fn num(&self, given: Option<f64>) -> Result<f64, SceneError> {
        let v = match (given, self.default) {
            (Some(v), _) => v,
            (None, Fallback::Num(d) | Fallback::Named(d, _)) => d,
            (None, _) => return Err(SceneError::required(self.name)),
        };
        self.check_num(v)
    }

    /// The number given (checked), or `None` when the key is off.
    pub fn opt_num(&self, given: Option<f64>) -> Result<Option<f64>, SceneError> {
        given.map(|v| self.check_num(v)).transpose()
    }

    /// The number given, or `default` (a derived default), checked against the range.
    pub fn num_or(&self, given: Option<f64>, default: f64) -> Result<f64, SceneError> {
        self.check_num(given.unwrap_or(default))
    }

    fn check_num(&self, v: f64) -> Result<f64, SceneError> {
        match self.range {
            Range::Positive => positive(self.name, v),
            Range::NonNegative => non_negative(self.name, v),
            Range::Fraction => {
                non_negative(self.name, v)?;
                if v > 1.0 {
                    return Err(SceneError::at(
                        self.name,
                        format!("must be at most 1, got {v}"),
                    ));
                }
                Ok(v)
            }
            _ => finite(self.name, v),
        }
    }

    /// The whole number given, or the default, within the range.
    pub fn count(&self, given: Option<i64>) -> Result<i64, SceneError> {
        let n = match (given, self.default) {
            (Some(n), _) => n,
            (None, Fallback::Int(d)) => d,
            (None, _) => return Err(SceneError::required(self.name)),
        };
        if let Range::Count { min, max } = self.range {
            let message = match (min, max) {
                _ if (min..=max).contains(&n) => return Ok(n),
                (0, i64::MAX) => format!("must be 0 or more, got {n}"),
                (_, i64::MAX) => format!("must be at least {min}"),
                _ => format!("must be {min}..={max}, got {n}"),
            };
            return Err(SceneError::at(self.name, message));
        }
        Ok(n)
    }

    /// The word given, or the default, if it is one of the range's words.
    pub fn word<'a>(&self, given: Option<&'a str>) -> Result<&'a str, SceneError> {
        let w = match (given, self.default) {
            (Some(w), _) => w,
            (None, Fallback::Word(d)) => d,
            (None, _) => return Err(SceneError::required(self.name)),
        };
        match self.range {
            Range::Words { what, words } if !words.contains(&w) => {
                Err(SceneError::unknown(self.name, what, w, words))
            }
            _ => Ok(w),
        }
    }

    /// The switch given, or the default.
    pub fn switch(&self, given: Option<bool>) -> bool {
        match (given, self.default) {
            (Some(b), _) => b,
            (None, Fallback::Bool(d)) => d,
            (None, _) => false,
        }
    }

    /// The default as the table shows it.
    pub fn default_text(&self) -> String {
        match self.default {
            Fallback::Num(x) => format!("`{x}`"),
            Fallback::Named(_, name) => format!("`{name}`"),
            Fallback::Int(n) => format!("`{n}`"),
            Fallback::Bool(b) => format!("`{b}`"),
            Fallback::Word(w) => format!("`\"{w}\"`"),
            Fallback::Off => "none".into(),
            Fallback::Derived(text) => text.into(),
            Fallback::Required => "required".into(),
        }
    }

    /// The range as the table shows it.
    pub fn range_text(&self) -> String {
        match self.range {
            Range::Positive => "> 0".into(),
            Range::NonNegative => "≥ 0".into(),
            Range::Fraction => "0 to 1".into(),
            Range::Count { min, max } if max == i64::MAX => format!("≥ {min}"),
            Range::Count { min, max } => format!("{min} to {max}"),
            Range::Words { words, .. } => list_words(words).replace('"', "`"),
            Range::Switch => "`true`, `false`".into(),
            Range::Text(text) => text.into(),
        }
    }
}

/// The key named `name` (a key of [`KEYS`]; panics otherwise: a typo in the code).
pub fn key(name: &str) -> &'static Key {
    KEYS.iter()
        .find(|k| k.name == name)
        .unwrap_or_else(|| panic!("{name} is not in scene::keys::KEYS"))
}

/// docs/semantics.md's table of scene keys: one row a key, in [`KEYS`]' order.
pub fn markdown_table() -> String {
    let mut out =
        String::from("| key | unit | default | allowed | what it does |\n|---|---|---|---|---|\n");
    for k in KEYS {
        let unit = if k.unit.is_empty() { "" } else { k.unit };
        out += &format!(
            "| `{}` | {unit} | {} | {} | {} |\n",
            k.name,
            k.default_text(),
            k.range_text(),
            k.doc
        );
    }
    out
}

const fn k(
    name: &'static str,
    unit: &'static str,
    default: Fallback,
    range: Range,
    doc: &'static str,
) -> Key {
    Key {
        name,
        unit,
        default,
        range,
        doc,
    }
}

use Fallback::{Bool, Derived, Int, Named, Num, Off, Required, Word};
use Range::{Count, Fraction, NonNegative, Positive, Switch, Text, Words};

const MAX_ITER: Range = Count { min: 1, max: 1000 };
const CP: ControllerParams = ControllerParams::DEFAULT;
const SP: Santos2014Params = Santos2014Params::DEFAULT;

/// Every key of a scene file, table by table in the file's order.
pub const KEYS: &[Key] = &[
    k("name", "", Word("scene"), Text("any text"), "The scene's name in summaries and recordings."),
    k("dim", "", Required, Text("2 or 3"), "Dimensions of the space."),
    k("seed", "", Int(0), Count { min: 0, max: i64::MAX }, "Seed of every random choice: topology, placement, headings, offsets, faults."),
    k("steps", "", Int(20_000), Count { min: 1, max: i64::MAX }, "Control steps to run."),
    k("dt", "s", Num(0.01), Positive, "The control period: the law runs once per `dt` and its command is held."),
    k("substeps", "", Int(1), Count { min: 1, max: i64::MAX }, "Integration sub-steps a control step (the plant only; the law's rate stays `dt`)."),
    k("backend", "", Word("ideal"), Words { what: "backend", words: &["ideal", "rapier"] }, "The dynamics: ideal point robots, or rapier rigid bodies with contacts."),
    k("curve.kind", "", Required, Text("a curve of docs/semantics.md §4, or `\"expr\"`"), "The curve `s(d)` the groups line up along (not for `santos2014`)."),
    k("curve.x", "m", Required, Text("an expression in `d`"), "With `kind = \"expr\"`: the curve's first coordinate (`y`, `z` likewise)."),
    k("groups.sizes", "", Required, Text("whole numbers ≥ 1, at most 10⁷ robots"), "Robots of each group, in hierarchy order unless `order` is given."),
    k("groups.names", "", Derived("`group-k`"), Text("one text a group"), "Each group's name."),
    k("groups.order", "", Derived("`0, 1, …`"), Text("distinct whole numbers, one a group"), "Hierarchy keys: smaller is lower (nearer the curve's origin)."),
    k("groups.colors", "", Derived("the colour the name is, else a palette's"), Text("colour names or `#rrggbb`, one a group"), "What the viewer and the plots draw each group in."),
    k("controller.kind", "", Word("curve"), Words { what: "controller", words: &["curve", "santos2014"] }, "The law: the paper's curve controller, or the 2014 baseline."),
    k("controller.c", "m", Num(CP.c), Positive, "Communication radius: robots closer than `c` exchange `h, r, q, w`."),
    k("controller.c_out", "m", Num(CP.c_out), Positive, "Collision avoidance acts below this distance (`< c`)."),
    k("controller.c_in", "m", Num(CP.c_in), Positive, "Below this distance avoidance is held at its value here (`< c_out`, `≥ 2·R_b`)."),
    k("controller.gamma", "1/s", Num(CP.gamma), Positive, "Velocity damping `γ` of the formation term (eq. 4)."),
    k("controller.delta_b", "m", Num(CP.delta_b), NonNegative, "Increment `δ_b` of the segregation distance (eq. 6)."),
    k("controller.delta_w", "m", Num(CP.delta_w), NonNegative, "Growth `δ_W` of the offset half-width (Alg. 1, line 16)."),
    k("controller.q_col", "", Num(CP.q_col), Positive, "Collision-avoidance gain `Q_col` (eq. 9)."),
    k("controller.k_b", "1/s", Num(CP.k_b), NonNegative, "Consensus gain of eq. 7 (`dt · k_b · max_degree < 1`)."),
    k("controller.u_max", "m/s²", Off, Positive, "Saturation of the command's norm."),
    k("controller.alpha", "", Num(SP.alpha), Positive, "`santos2014`: the potential's gain `α`."),
    k("controller.d_same", "m", Num(SP.d_same), Positive, "`santos2014`: rest distance of two robots of one type (`< d_other`)."),
    k("controller.d_other", "m", Num(SP.d_other), Positive, "`santos2014`: rest distance of two robots of two types."),
    k("controller.neighbourhood", "", Word("global"), Words { what: "neighbourhood", words: &["global", "local"] }, "`santos2014`: sums over every robot, or over those within `c`."),
    k("controller.safety", "", Word("none"), Words { what: "safety layer", words: &["none", "barrier", "robotarium"] }, "The command filter between the law and the actuators (docs/semantics.md §2.10)."),
    k("controller.safety_distance", "m", Derived("`c_out` (`barrier`), `0.12` (`robotarium`)"), Positive, "Distance the filter keeps every pair apart (`≥ 2·R_b`, `< c`)."),
    k("controller.barrier_gain", "", Num(100.0), Positive, "The barrier gain `γ` (the Robotarium's)."),
    k("controller.safety_solver", "", Word("exact"), Words { what: "solver", words: &["exact", "clarabel"] }, "`barrier`: who solves each robot's QP."),
    k("controller.projection_distance", "m", Num(0.05), Positive, "`robotarium`: where a unicycle's command becomes a point's velocity."),
    k("controller.magnitude_limit", "m/s", Num(0.2), Positive, "`robotarium`: the largest speed the certificate commands a point (`≤ 0.2`)."),
    k("controller.boundary", "m", Derived("the arena, else `[-1.6, 1.6, -1, 1]`"), Text("`[x_min, x_max, y_min, y_max]`"), "`robotarium`: the box the certificate keeps the robots in."),
    k("topology.kind", "", Word("random-tree"), Words { what: "topology", words: &["random-tree", "ring", "path", "complete"] }, "The fixed communication topology `a_ij`."),
    k("topology.extra_edges", "", Derived("`1` (when a non-edge is left)"), Count { min: 0, max: i64::MAX }, "`random-tree`: random edges added to the spanning tree."),
    k("init.kind", "", Word("uniform"), Words { what: "placement", words: &["uniform", "explicit"] }, "Where the robots start: uniform in a box, or as given."),
    k("init.center", "m", Derived("the origin"), Text("`dim` numbers"), "`uniform`: the box's centre."),
    k("init.half_extent", "m", Derived("`2` on every axis"), Text("`dim` numbers > 0"), "`uniform`: the box's half-size on each axis."),
    k("init.min_separation", "m", Derived("`c_out`"), NonNegative, "`uniform`: the least distance between two robots at the start."),
    k("init.positions", "m", Required, Text("one `dim`-vector a robot"), "`explicit`: the positions, in file order."),
    k("init.headings", "rad", Derived("drawn from the seed"), Text("one finite angle a robot"), "Robots with a heading: the headings at the start."),
    k("robot.radius", "m", Num(0.05), Positive, "Body radius `R_b`: contacts and overlaps use this disc or ball."),
    k("robot.mass", "kg", Num(1.0), Positive, "Mass `m`: the backends apply the force `m·u`."),
    k("robot.max_force", "N", Off, Positive, "Force saturation `‖m·u‖ ≤ max_force`, both backends."),
    k("robot.max_speed", "m/s", Off, Positive, "Speed cap, both backends (a car's `|v|` limit)."),
    k("robot.drive", "", Word("holonomic"), Words { what: "drive", words: &["holonomic", "unicycle", "bicycle"] }, "How a robot moves: any direction, a differential drive (2D), or a car (2D)."),
    k("robot.wheel_radius", "m", Num(g::WHEEL_RADIUS), Positive, "`unicycle`: wheel radius `r` (the GRITSbot's)."),
    k("robot.axle_length", "m", Num(g::AXLE_LENGTH), Positive, "`unicycle`: distance `L` between the wheels."),
    k("robot.max_wheel_speed", "rad/s", Num(g::MAX_WHEEL_SPEED), Positive, "`unicycle`: the wheels' limit `φ_max` (0.2 m/s at the rim)."),
    k("robot.mapping", "", Word("robotarium"), Words { what: "mapping", words: &["robotarium", "robotarium-backwards", "projection"] }, "`unicycle`: how a velocity command becomes `(v*, ω*)`."),
    k("robot.projection_distance", "m", Num(g::PROJECTION_DISTANCE), Positive, "`unicycle`, `mapping = \"projection\"`: the point ahead of the axle."),
    k("robot.angular_gain", "rad/s", Named(g::ANGULAR_GAIN, "π"), Positive, "`unicycle`, the Robotarium maps: turn rate for a command at a right angle."),
    k("robot.traction", "", Num(g::TRACTION), Positive, "`unicycle`, `bicycle` on rapier: tyre friction `μ`, grip `μ·m·g`."),
    k("robot.scale_to_wheels", "", Bool(false), Switch, "`unicycle`: the program scales each command into the wheels' limits before sending it (the motion is the same; the Robotarium's actuator check then sees none over)."),
    k("robot.chassis", "m", Derived("the GRITSbot's scaled to `R_b` (`unicycle`), `[1.9·R_b, 1.2·R_b]` (`bicycle`)"), Text("`[length, width]`, > 0"), "The chassis drawn (contacts use the disc)."),
    k("robot.wheelbase", "m", Num(0.1), Positive, "`bicycle`: wheelbase `L_w`, rear axle to front axle."),
    k("robot.max_steer", "rad", Named(std::f64::consts::FRAC_PI_4, "π/4"), Positive, "`bicycle`: steering limit `δ_max` (`< π/2`)."),
    k("robot.lookahead", "m", Num(0.05), Positive, "`bicycle`: the point ahead of the rear axle whose velocity the mapping matches."),
    k("physics.restitution", "", Num(0.0), Fraction, "rapier: coefficient of restitution."),
    k("physics.friction", "", Num(0.5), NonNegative, "rapier: coefficient of friction between bodies."),
    k("physics.solver_iterations", "", Int(8), MAX_ITER, "rapier: solver iterations a rapier step."),
    k("physics.contact_frequency", "Hz", Num(240.0), Positive, "rapier: natural frequency of the soft contacts (higher is stiffer)."),
    k("physics.contact_damping", "", Num(10.0), NonNegative, "rapier: damping ratio of the soft contacts."),
    k("physics.prediction_distance", "m", Num(0.02), NonNegative, "rapier: how far ahead of touching contacts are made (the floor with `adaptive_prediction`)."),
    k("physics.adaptive_prediction", "", Bool(true), Switch, "rapier: the prediction distance follows the bodies' speed."),
    k("physics.max_parts", "", Int(32), MAX_ITER, "rapier: the most rapier steps a sub-step of fast bodies is split into."),
    k("physics.split", "", Word("fastest"), Words { what: "split rule", words: &["fastest", "pairs"] }, "rapier: a sub-step splits for the fastest body's reach, or only for a pair that can meet closing more than `2·R_b`."),
    k("physics.stabilization_iterations", "", Int(1), MAX_ITER, "rapier: stabilization iterations a solver iteration."),
    k("physics.pgs_iterations", "", Int(1), MAX_ITER, "rapier: inner PGS iterations a solver iteration."),
    k("physics.contact_recycling", "", Word("bounded"), Words { what: "contact recycling", words: &["rapier", "bounded", "off"] }, "rapier: how long a pair's contact points may be reused."),
    k("physics.threads", "", Int(1), Count { min: 1, max: 256 }, "rapier: the threads its own step runs on (above 1: a build with `--features parallel`; results never depend on it, §5.2)."),
    k("faults.position_noise", "m", Num(0.0), NonNegative, "Std of the Gaussian noise on every position a robot perceives."),
    k("faults.message_loss", "", Num(0.0), Fraction, "Probability each message `j → i` of a step is lost."),
    k("faults.actuator_noise", "", Num(0.0), NonNegative, "Relative std of the noise on each commanded force component."),
    k("faults.failures", "", Off, Text("`{ robot, step }` tables"), "Robots whose actuators fail from a step (they brake, then are passive)."),
    k("faults.random_failures", "", Int(0), Count { min: 0, max: i64::MAX }, "Robots, drawn by the seed, that fail at `failure_step`."),
    k("faults.failure_step", "", Int(0), Count { min: 0, max: i64::MAX }, "The step the drawn failures start."),
    k("neighbors.method", "", Word("auto"), Words { what: "method", words: &["auto", "grid", "bvh"] }, "How `C_i` and `K_i` are found (results never depend on it)."),
    k("neighbors.skin", "m", Derived("`0.3·c`"), NonNegative, "The Verlet skin (`≤ 10·c`; 0: search afresh every step)."),
    k("arena.kind", "", Word("box"), Words { what: "arena", words: &["box", "none"] }, "Walls around the swarm (the table absent: none)."),
    k("arena.min", "m", Required, Text("`dim` numbers"), "`box`: the lower corner."),
    k("arena.max", "m", Required, Text("`dim` numbers, above `min` by more than `2·R_b`"), "`box`: the upper corner."),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_apply_defaults_and_ranges() {
        assert_eq!(key("dt").num(None).unwrap(), 0.01);
        assert_eq!(
            key("dt").num(Some(-1.0)).unwrap_err().to_string(),
            "`dt`: must be greater than 0, got -1"
        );
        assert_eq!(key("robot.max_force").opt_num(None).unwrap(), None);
        assert_eq!(
            key("physics.solver_iterations")
                .count(Some(0))
                .unwrap_err()
                .to_string(),
            "`physics.solver_iterations`: must be 1..=1000, got 0"
        );
        assert_eq!(key("backend").word(None).unwrap(), "ideal");
        assert_eq!(
            key("backend").word(Some("gpu")).unwrap_err().to_string(),
            "`backend`: unknown backend \"gpu\" (expected \"ideal\" or \"rapier\")"
        );
        let names: std::collections::BTreeSet<_> = KEYS.iter().map(|k| k.name).collect();
        assert_eq!(names.len(), KEYS.len(), "a key listed twice");
    }
}
