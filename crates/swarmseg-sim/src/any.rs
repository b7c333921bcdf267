//! [`AnySimulation`]: a simulation whose dimension is chosen at run time, for hosts that
//! cannot be generic over it (the Python API). It hands out flat, row-major copies of the
//! state (`N × D` numbers), so a host builds its arrays without one object per robot.

use crate::external::ExternalController;
use crate::observer::{Frame, ObserverError};
use crate::run::{SimError, Simulation};
use crate::scene::Scene;
use crate::summary::Summary;
use swarmseg_core::{Dimension, Vector};

/// A [`Simulation`] in 2 or 3 dimensions.
pub enum AnySimulation {
    /// A `dim = 2` scene.
    Two(Simulation<2>),
    /// A `dim = 3` scene.
    Three(Simulation<3>),
}

/// The measures of docs/semantics.md §3 at the current step, each computed (not only those
/// the verdict needed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measures {
    /// `M`, m² (2D) or m³ (3D).
    pub segregation_error: f64,
    /// Pairs of robots of different groups within `c`.
    pub mixed_pairs: usize,
    /// Groups that are one cluster.
    pub cohesive_groups: usize,
    /// The verdict at this step.
    pub segregated: bool,
}

/// Runs `$body` with `$sim` bound to the simulation, whatever its dimension.
macro_rules! each {
    ($self:expr, $sim:ident => $body:expr) => {
        match $self {
            AnySimulation::Two($sim) => $body,
            AnySimulation::Three($sim) => $body,
        }
    };
}

/// `xs` row-major, `N × D` numbers.
pub fn flat<const D: usize>(xs: &[Vector<D>]) -> Vec<f64> {
    xs.iter().flat_map(|x| x.iter().copied()).collect()
}

fn measures<const D: usize>(f: &Frame<'_, D>) -> Measures
where
    swarmseg_core::Dim<D>: crate::SimDim<D>,
{
    Measures {
        segregation_error: f.segregation_error(),
        mixed_pairs: f.mixed_pairs(),
        cohesive_groups: f.cohesive_groups(),
        segregated: f.measures.segregated,
    }
}

impl AnySimulation {
    /// Sets `scene` up at step 0.
    pub fn new(scene: &Scene) -> Result<Self, SimError> {
        Ok(match scene.dimension() {
            Dimension::Two => Self::Two(Simulation::new(scene)?),
            Dimension::Three => Self::Three(Simulation::new(scene)?),
        })
    }

    /// 2 or 3.
    pub fn dim(&self) -> usize {
        match self {
            Self::Two(_) => 2,
            Self::Three(_) => 3,
        }
    }

    /// The scene.
    pub fn scene(&self) -> &Scene {
        each!(self, s => s.scene())
    }

    /// Control steps done.
    pub fn steps_done(&self) -> u64 {
        each!(self, s => s.steps_done())
    }

    /// Robots.
    pub fn len(&self) -> usize {
        each!(self, s => s.positions().len())
    }

    /// True for a swarm of no robots (never: scenes have at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Positions, row-major `N × D`.
    pub fn positions(&self) -> Vec<f64> {
        each!(self, s => flat(s.positions()))
    }

    /// Velocities, row-major `N × D`.
    pub fn velocities(&self) -> Vec<f64> {
        each!(self, s => flat(s.velocities()))
    }

    /// Headings (unicycles).
    pub fn headings(&self) -> Option<Vec<f64>> {
        each!(self, s => s.headings().map(<[f64]>::to_vec))
    }

    /// Each robot's rank estimate `r_i`.
    pub fn ranks(&self) -> Vec<u32> {
        each!(self, s => s.state().rank.clone())
    }

    /// Each robot's segregation distance `b_i`.
    pub fn b(&self) -> Vec<f64> {
        each!(self, s => s.state().distance.clone())
    }

    /// The robots within `c` of each robot now, as CSR `(offsets, indices)`: robot `i`'s are
    /// `indices[offsets[i]..offsets[i + 1]]` (sorted).
    pub fn neighbors(&self) -> (Vec<u32>, Vec<u32>) {
        each!(self, s => {
            let f = s.frame();
            let (o, i) = f.pass.comm.as_csr();
            (o.to_vec(), i.to_vec())
        })
    }

    /// The measures now, every one computed.
    pub fn measures(&self) -> Measures {
        each!(self, s => measures(&s.frame()))
    }

    /// The run's summary so far.
    pub fn summary(&self, wall_s: f64) -> Summary {
        each!(self, s => s.summary(wall_s))
    }
}

/// An outside controller and an observer for either dimension: what a host implements once,
/// generically, to step an [`AnySimulation`].
pub trait Host {
    /// The controller for a `D`-dimensional run (`None`: the scene's built-in law).
    fn controller<const D: usize>(&mut self) -> Option<&mut dyn ExternalController<D>>
    where
        swarmseg_core::Dim<D>: crate::SimDim<D>;
    /// Called with each frame after a step (and with the initial one before the first).
    fn observe<const D: usize>(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError>
    where
        swarmseg_core::Dim<D>: crate::SimDim<D>;
}

impl AnySimulation {
    /// Up to `n` control steps (fewer if the scene's `steps` are reached), each commanded by
    /// `host`'s controller (or the built-in law) and shown to its observer. Returns the steps
    /// done.
    pub fn advance(&mut self, n: u64, host: &mut impl Host) -> Result<u64, SimError> {
        fn go<const D: usize>(
            sim: &mut Simulation<D>,
            n: u64,
            host: &mut impl Host,
        ) -> Result<u64, SimError>
        where
            swarmseg_core::Dim<D>: crate::SimDim<D>,
        {
            let mut done = 0;
            while done < n && sim.steps_done() < sim.scene().steps() {
                sim.step_with(host.controller::<D>())?;
                host.observe(&sim.frame()).map_err(SimError::Observer)?;
                done += 1;
            }
            Ok(done)
        }
        each!(self, s => go(s, n, host))
    }

    /// Shows the current frame to `host`'s observer (e.g. a recording's first frame).
    pub fn show(&self, host: &mut impl Host) -> Result<(), ObserverError> {
        each!(self, s => host.observe(&s.frame()))
    }
}
