//! A progress bar for long runs, drawn on stderr only when it is a terminal.
//!
//! Besides steps, rate and ETA it shows the throughput in **robot·steps per second** (robots ×
//! control steps done ÷ wall time), the number that carries over between swarm sizes: a
//! 10⁴-robot rapier run at 10⁶ robot·steps/s does 100 steps per second.

use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use swarmseg_core::Dim;
use swarmseg_geometry::Space;
use swarmseg_sim::{Frame, Observer, ObserverError, Summary};

/// Shows steps done, rate, ETA, robot·steps per second and the current measures.
pub struct ProgressObserver {
    bar: ProgressBar,
    every: u64,
    start: Instant,
}

impl ProgressObserver {
    /// A bar for a run of `steps` control steps (hidden when stderr is not a terminal).
    pub fn new(steps: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:30.cyan/blue} {pos}/{len} steps  {per_sec}  eta {eta}  {msg}",
            )
            .expect("valid template"),
        );
        Self {
            bar,
            every: (steps / 200).max(1),
            start: Instant::now(),
        }
    }
}

/// `robots × steps ÷ seconds` in a short human form: `"3.2M robot·steps/s"`.
pub fn robot_steps_rate(robots: usize, steps: u64, seconds: f64) -> String {
    if seconds <= 0.0 || steps == 0 {
        return "– robot·steps/s".into();
    }
    let rate = robots as f64 * steps as f64 / seconds;
    let (value, unit) = match rate {
        r if r >= 1e9 => (r / 1e9, "G"),
        r if r >= 1e6 => (r / 1e6, "M"),
        r if r >= 1e3 => (r / 1e3, "k"),
        r => (r, ""),
    };
    format!("{value:.1}{unit} robot·steps/s")
}

impl<const D: usize> Observer<D> for ProgressObserver
where
    Dim<D>: Space<D>,
{
    fn step(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        // Hidden (stderr not a terminal): nothing to draw, no measures to take for it.
        if frame.step % self.every == 0 && !self.bar.is_hidden() {
            self.bar.set_position(frame.step);
            let rate = robot_steps_rate(
                frame.positions.len(),
                frame.step,
                self.start.elapsed().as_secs_f64(),
            );
            self.bar.set_message(format!(
                "{rate}  M = {:.2e}  mixed = {}",
                frame.segregation_error(),
                frame.mixed_pairs(),
            ));
        }
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}

/// The time left in a sweep, from what its finished runs cost.
///
/// Runs differ by orders of magnitude (a 10⁴-robot rapier run in a crowd costs a thousand
/// 100-robot ideal runs), so counting runs says little. Each run's work is its robots × steps,
/// and the seconds one unit of work takes are learned from the finished runs *of the same kind*
/// (backend and swarm size): a rapier run of 10⁴ robots is predicted from the finished rapier
/// runs of 10⁴ robots, else from the rapier runs of any size, else from every finished run.
/// The seconds left are divided by how many runs have been running side by side (the runs'
/// summed wall time over the elapsed time).
#[derive(Debug, Default)]
pub struct SweepEta {
    /// Per kind (backend, robots): work planned, work finished, seconds the finished runs took.
    kinds: std::collections::BTreeMap<(u8, usize), [f64; 3]>,
}

impl SweepEta {
    /// The kind of a run on `backend` with `robots` robots.
    fn kind(backend: swarmseg_sim::BackendKind, robots: usize) -> (u8, usize) {
        (backend as u8, robots)
    }

    /// Adds a planned run.
    pub fn plan(&mut self, backend: swarmseg_sim::BackendKind, robots: usize, steps: u64) {
        let k = self.kinds.entry(Self::kind(backend, robots)).or_default();
        k[0] += robots as f64 * steps as f64;
    }

    /// A run finished after `seconds`.
    pub fn finished(
        &mut self,
        backend: swarmseg_sim::BackendKind,
        robots: usize,
        steps: u64,
        seconds: f64,
    ) {
        let k = self.kinds.entry(Self::kind(backend, robots)).or_default();
        k[1] += robots as f64 * steps as f64;
        k[2] += seconds.max(0.0);
    }

    /// Seconds left after `elapsed` seconds of the sweep (`None` before a run has finished).
    pub fn remaining(&self, elapsed: f64) -> Option<f64> {
        let rate = |done: f64, secs: f64| (done > 0.0).then(|| secs / done);
        let total = |pick: &dyn Fn(&(u8, usize)) -> bool| {
            let (done, secs) = self
                .kinds
                .iter()
                .filter(|(k, _)| pick(k))
                .fold((0.0, 0.0), |(d, s), (_, v)| (d + v[1], s + v[2]));
            rate(done, secs)
        };
        let any = total(&|_| true)?;
        let busy: f64 = self.kinds.values().map(|v| v[2]).sum();
        let side_by_side = if elapsed > 0.0 {
            (busy / elapsed).max(1.0)
        } else {
            1.0
        };
        let left: f64 = self
            .kinds
            .iter()
            .map(|(&(backend, _), v)| {
                let per_unit = rate(v[1], v[2])
                    .or_else(|| total(&|k| k.0 == backend))
                    .unwrap_or(any);
                (v[0] - v[1]).max(0.0) * per_unit
            })
            .sum();
        Some(left / side_by_side)
    }
}

/// Seconds in a short human form: `"42 s"`, `"7 min"`, `"1 h 05 min"`.
pub fn human_seconds(s: f64) -> String {
    let s = s.max(0.0).round() as u64;
    match s {
        0..=119 => format!("{s} s"),
        120..=3599 => format!("{} min", (s + 30) / 60),
        _ => format!("{} h {:02} min", s / 3600, (s % 3600 + 30) / 60),
    }
}

#[cfg(test)]
mod tests {
    use super::{human_seconds, robot_steps_rate, SweepEta};
    use swarmseg_sim::BackendKind::{Ideal, Rapier};

    #[test]
    fn the_eta_prices_each_kind_of_run_by_its_own_finished_runs() {
        let mut eta = SweepEta::default();
        assert_eq!(eta.remaining(10.0), None);
        // Four small ideal runs, two small rapier runs, one big rapier run.
        for _ in 0..4 {
            eta.plan(Ideal, 100, 1000);
        }
        eta.plan(Rapier, 100, 1000);
        eta.plan(Rapier, 100, 1000);
        eta.plan(Rapier, 10_000, 1000);
        assert_eq!(eta.remaining(0.0), None);
        // The ideal runs finish at 1 s each, one after the other: the rapier runs are priced
        // like them until a rapier run has finished.
        for k in 0..4 {
            eta.finished(Ideal, 100, 1000, 1.0);
            assert!(eta.remaining(k as f64 + 1.0).is_some());
        }
        let before = eta.remaining(4.0).unwrap();
        assert!((before - (2.0 + 100.0)).abs() < 1e-9, "{before}");
        // A small rapier run takes 5 s: rapier is 5× ideal per robot-step, the big run too.
        eta.finished(Rapier, 100, 1000, 5.0);
        let after = eta.remaining(9.0).unwrap();
        assert!((after - (5.0 + 500.0)).abs() < 1e-9, "{after}");
        // Two runs side by side (10 s of runs in 5 s of sweep): half the time left.
        let side_by_side = eta.remaining(4.5).unwrap();
        assert!((side_by_side - 505.0 / 2.0).abs() < 1e-9, "{side_by_side}");
        // The big run's own kind, once one has finished, prices the rest of its kind.
        eta.plan(Rapier, 10_000, 1000);
        eta.finished(Rapier, 10_000, 1000, 2000.0);
        let big = eta.remaining(2009.0).unwrap();
        assert!((big - (5.0 + 2000.0)).abs() < 1e-9, "{big}");
        eta.finished(Rapier, 100, 1000, 5.0);
        eta.finished(Rapier, 10_000, 1000, 2000.0);
        assert_eq!(eta.remaining(4009.0), Some(0.0));
    }

    #[test]
    fn human_seconds_reads_well() {
        assert_eq!(human_seconds(42.4), "42 s");
        assert_eq!(human_seconds(421.0), "7 min");
        assert_eq!(human_seconds(3900.0), "1 h 05 min");
        assert_eq!(human_seconds(-3.0), "0 s");
    }

    #[test]
    fn the_rate_is_robots_times_steps_over_seconds_with_a_unit() {
        assert_eq!(robot_steps_rate(10_000, 500, 2.0), "2.5M robot·steps/s");
        assert_eq!(robot_steps_rate(13, 100, 1.0), "1.3k robot·steps/s");
        assert_eq!(robot_steps_rate(2, 3, 1.0), "6.0 robot·steps/s");
        assert_eq!(
            robot_steps_rate(1_000_000, 10_000, 2.0),
            "5.0G robot·steps/s"
        );
        assert_eq!(robot_steps_rate(100, 0, 0.0), "– robot·steps/s");
    }
}
