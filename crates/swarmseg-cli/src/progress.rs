//! A progress bar for long runs, drawn on stderr only when it is a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use swarmseg_core::Dim;
use swarmseg_geometry::Space;
use swarmseg_sim::{Frame, Observer, ObserverError, Summary};

/// Shows steps done, rate, ETA and the current segregation error.
pub struct ProgressObserver {
    bar: ProgressBar,
    every: u64,
}

impl ProgressObserver {
    /// A bar for a run of `steps` control steps (hidden when stderr is not a terminal).
    pub fn new(steps: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(steps), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} steps  {per_sec}  eta {eta}  {msg}",
            )
            .expect("valid template"),
        );
        Self {
            bar,
            every: (steps / 200).max(1),
        }
    }
}

impl<const D: usize> Observer<D> for ProgressObserver
where
    Dim<D>: Space<D>,
{
    fn step(&mut self, frame: &Frame<'_, D>) -> Result<(), ObserverError> {
        if frame.step % self.every == 0 {
            self.bar.set_position(frame.step);
            let m = &frame.measures;
            self.bar.set_message(format!(
                "M = {:.2e}  mixed = {}  b = {:.3}",
                frame.segregation_error(),
                m.mixed_pairs,
                m.b_mean
            ));
        }
        Ok(())
    }

    fn finish(&mut self, _: &Summary) -> Result<(), ObserverError> {
        self.bar.finish_and_clear();
        Ok(())
    }
}
