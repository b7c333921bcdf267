//! The observer hook: reporters (progress bars, the Rerun logger, sweep recorders) see every
//! control step through a [`Frame`] and never touch the simulation.

use crate::backend::StepReport;
use crate::scene::Scene;
use crate::summary::Summary;
use swarmseg_core::{ControllerState, Model, Vector};
use swarmseg_geometry::ProximityPass;

/// An observer's failure (it stops the run).
pub type ObserverError = Box<dyn std::error::Error + Send + Sync>;

/// The measures of SPEC §3 at one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepMeasures {
    /// `M = Σ_{k≠l} |CH_k ∩ CH_l|`.
    pub segregation_error: f64,
    /// Pairs of robots of different groups within `c`.
    pub mixed_pairs: usize,
    /// `M ≤ 1e-9` and `mixed_pairs = 0`.
    pub segregated: bool,
    /// Every robot's rank equals its group's hierarchy position.
    pub ranks_correct: bool,
    /// Mean of `b`.
    pub b_mean: f64,
    /// `max b − min b`.
    pub b_spread: f64,
    /// Pairs closer than `2 R_b` that were not at the previous step.
    pub collisions_started: usize,
    /// Pairs closer than `2 R_b` now.
    pub overlapping_pairs: usize,
}

/// Everything an observer may look at after a control step (step 0 is the initial state).
pub struct Frame<'a, const D: usize> {
    /// Control steps done.
    pub step: u64,
    /// `step · dt`.
    pub time: f64,
    /// The scene.
    pub scene: &'a Scene,
    /// The controller's model (parameters, hierarchy, topology, curve).
    pub model: &'a Model<D>,
    /// Each robot's group index (hierarchy position).
    pub group: &'a [u32],
    /// Positions now.
    pub positions: &'a [Vector<D>],
    /// Velocities now.
    pub velocities: &'a [Vector<D>],
    /// Controller state now (`r`, `b`, `w`, `W`).
    pub state: &'a ControllerState<D>,
    /// The desired points `s(d_i) + w_i` the last step steered to.
    pub desired: &'a [Vector<D>],
    /// `C_i` and `K_i` at the current positions.
    pub pass: &'a ProximityPass,
    /// Measures now.
    pub measures: StepMeasures,
    /// What the backend saw during the step.
    pub report: StepReport,
}

/// A reporter plugged into the run loop.
pub trait Observer<const D: usize> {
    /// Called with the initial state (step 0).
    fn start(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        let _ = frame;
        Ok(())
    }
    /// Called after every control step.
    fn step(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError>;
    /// Called once with the summary.
    fn finish(&mut self, summary: &Summary) -> Result<(), ObserverError> {
        let _ = summary;
        Ok(())
    }
}

/// An observer that does nothing.
pub struct NoObserver;

impl<const D: usize> Observer<D> for NoObserver {
    fn step(&mut self, _: &Frame<'_, D>) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// Several observers, called in order.
pub struct Observers<'o, const D: usize>(pub Vec<&'o mut dyn Observer<D>>);

impl<const D: usize> Observer<D> for Observers<'_, D> {
    fn start(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        self.0.iter_mut().try_for_each(|o| o.start(frame))
    }
    fn step(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        self.0.iter_mut().try_for_each(|o| o.step(frame))
    }
    fn finish(&mut self, summary: &Summary) -> Result<(), ObserverError> {
        self.0.iter_mut().try_for_each(|o| o.finish(summary))
    }
}
