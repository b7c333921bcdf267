//! A step's wall time by stage ([`StageTimes`]), for splitting our share of a rapier step into
//! the step's own loops and the backend's bookkeeping from inside the very steps it is of
//! (docs/benchmarks.md, "Timed by stage, inside the same steps"). Off unless asked for
//! ([`super::Simulation::time_stages`]): a run that does not ask reads no clock for it.

use std::time::{Duration, Instant};

/// Where the steps' wall time went, summed over the steps since the clock was last read
/// ([`super::Simulation::take_stage_times`]). The stages are the run loop's (module docs of
/// [`super`]); of a step that fails, the stages it finished are counted, the step not.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Steps counted.
    pub steps: u64,
    /// Stages 1–2, hear and estimate: ranks, segregation distances, offsets, desired points.
    pub estimates: Duration,
    /// Stage 3: the law's command.
    pub law: Duration,
    /// Stages 4–5: the command filters and the faults.
    pub filters: Duration,
    /// Stage 6 less the physics engine's own step: the backend's bookkeeping around it
    /// (commands into forces, states read back, contacts, the sub-steps' overlap checks).
    pub backend: Duration,
    /// The physics engine's own step (rapier's `step`; zero on the ideal backend).
    pub physics: Duration,
    /// Stage 7: the neighbour pass and the measures.
    pub pass: Duration,
}

impl StageTimes {
    /// The step's own loops, whatever the backend: estimates, law, filters, pass.
    pub fn loops(&self) -> Duration {
        self.estimates + self.law + self.filters + self.pass
    }

    /// Every stage together.
    pub fn total(&self) -> Duration {
        self.loops() + self.backend + self.physics
    }

    /// `stage`'s mean over the steps counted, µs a step (0 before any step).
    pub fn per_step_us(&self, stage: Duration) -> f64 {
        stage.as_secs_f64() * 1e6 / self.steps.max(1) as f64
    }

    /// `self` and `other` summed.
    pub fn add(&mut self, other: &StageTimes) {
        self.steps += other.steps;
        self.estimates += other.estimates;
        self.law += other.law;
        self.filters += other.filters;
        self.backend += other.backend;
        self.physics += other.physics;
        self.pass += other.pass;
    }
}

/// The running clock: the time of the last lap and the sums so far.
#[derive(Default)]
pub(super) struct StageClock {
    on: bool,
    last: Option<Instant>,
    pub(super) times: StageTimes,
}

impl StageClock {
    pub(super) fn set(&mut self, on: bool) {
        self.on = on;
        self.last = None;
    }

    /// A step starts.
    #[inline]
    pub(super) fn start(&mut self) {
        if self.on {
            self.last = Some(Instant::now());
        }
    }

    /// The time since the last lap goes to `stage`.
    #[inline]
    pub(super) fn lap(&mut self, stage: fn(&mut StageTimes) -> &mut Duration) {
        if let Some(d) = self.since_last() {
            *stage(&mut self.times) += d;
        }
    }

    /// The time since the last lap was the backend's step, `physics` of it the engine's own.
    #[inline]
    pub(super) fn lap_backend(&mut self, physics: Duration) {
        if let Some(d) = self.since_last() {
            self.times.backend += d.saturating_sub(physics);
            self.times.physics += physics;
        }
    }

    /// The step's last lap went to `stage`; one more step counted.
    #[inline]
    pub(super) fn end(&mut self, stage: fn(&mut StageTimes) -> &mut Duration) {
        if self.on {
            self.lap(stage);
            self.times.steps += 1;
            self.last = None;
        }
    }

    fn since_last(&mut self) -> Option<Duration> {
        let last = self.last?;
        let now = Instant::now();
        self.last = Some(now);
        Some(now - last)
    }
}

#[cfg(test)]
mod tests {
    use super::super::Simulation;
    use crate::Scene;
    use std::time::Duration;

    fn scene(backend: &str) -> Scene {
        Scene::from_toml_str(&format!(
            "dim = 2\nseed = 4\ndt = 0.01\nsteps = 40\nbackend = \"{backend}\"\n[curve]\nkind = \"line\"\n\
             [groups]\nsizes = [4, 4]\n[init]\nkind = \"uniform\"\ncenter = [0.0, 0.0]\n\
             half_extent = [0.6, 0.6]\nmin_separation = 0.15\n"
        ))
        .expect("a valid scene")
    }

    /// Timed or not, a run takes the same steps, bit for bit; timed, every step is counted and
    /// rapier's part is what the backend's own clock says; untimed, the clock stays empty.
    #[test]
    fn the_stage_clock_counts_every_step_and_changes_nothing() {
        for backend in ["ideal", "rapier"] {
            let (mut timed, mut plain) = (
                Simulation::<2>::new(&scene(backend)).unwrap(),
                Simulation::<2>::new(&scene(backend)).unwrap(),
            );
            timed.time_stages(true);
            for _ in 0..40 {
                timed.step().unwrap();
                plain.step().unwrap();
            }
            assert_eq!(timed.positions(), plain.positions(), "{backend}");
            assert_eq!(timed.velocities(), plain.velocities(), "{backend}");
            assert_eq!(plain.take_stage_times(), Default::default(), "{backend}");
            let t = timed.take_stage_times();
            assert_eq!(t.steps, 40, "{backend}");
            assert_eq!(t.physics, timed.physics_time(), "{backend}");
            assert_eq!(t.physics > Duration::ZERO, backend == "rapier", "{t:?}");
            assert!(
                t.estimates > Duration::ZERO && t.pass > Duration::ZERO,
                "{t:?}"
            );
            // Read, the sums start again from zero.
            assert_eq!(timed.take_stage_times(), Default::default());
        }
    }
}
