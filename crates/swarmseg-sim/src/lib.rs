//! # swarmseg-sim — scenes, backends and the run loop
//!
//! * [`any`]: [`AnySimulation`], a run whose dimension is chosen at run time (the Python API).
//! * [`scene`]: the TOML scene format of docs/semantics.md §5, validated, with errors naming the key.
//! * [`backend`]: the dynamics — [`backend::ideal`] (exact double integrator) and
//!   [`backend::rapier`] (rigid bodies with real contacts).
//! * [`run`]: [`Simulation`], one control step at a time (docs/semantics.md §2), the measures of docs/semantics.md §3,
//!   and the [`Observer`] hook reporters plug into (progress bars, Rerun, sweeps).
//! * [`external`]: a controller from outside (the Python API's callbacks) in place of the
//!   built-in law.
//! * [`faults`]: the `[faults]` table — perception noise, message loss, actuator noise, robot
//!   failures — as the run loop applies them.
//! * [`summary`]: the run summary of docs/semantics.md §6.
//! * [`dim`]: the one place a scene's dimension picks the code for `Dim<2>` or `Dim<3>`.

// Index loops mirror the paper's sums over robots i and j.
#![allow(clippy::needless_range_loop)]

pub mod any;
pub mod backend;
pub mod dim;
pub mod expr_curve;
pub mod external;
pub mod faults;
pub mod observer;
pub mod run;
pub mod safety;
pub mod scene;
pub mod summary;
pub mod threads;

pub use any::{AnySimulation, Host, Measures};
pub use backend::rapier::Physics;
pub use backend::{Backend, StepReport};
pub use dim::{dispatch, InDimension, SimDim};
pub use external::{ControllerFailure, ExternalController, Observation};
pub use observer::{Frame, Observer, ObserverError, StepMeasures};
pub use run::{run_scene, run_scene_with, SimError, Simulation};
pub use scene::{BackendKind, Scene, SceneError};
pub use summary::Summary;
