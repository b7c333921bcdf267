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
        if frame.step % self.every == 0 {
            self.bar.set_position(frame.step);
            let m = &frame.measures;
            let rate = robot_steps_rate(
                frame.positions.len(),
                frame.step,
                self.start.elapsed().as_secs_f64(),
            );
            self.bar.set_message(format!(
                "{rate}  M = {:.2e}  mixed = {}",
                frame.segregation_error(),
                m.mixed_pairs,
            ));
        }
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::robot_steps_rate;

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
