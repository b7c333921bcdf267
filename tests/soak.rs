//! A soak run at reduced length (the full 10⁶ steps are in docs and the issue note): a faulty
//! scene — position noise, message loss, actuator noise, robots failing — on both backends.
//! Along the way every position and velocity stays finite and the process's resident memory
//! does not grow past its start-up; a repeat gives the same summary. One test in its own binary,
//! so the memory it samples is its own.

mod common;

use swarmseg::swarmseg_core::Dim;
use swarmseg::swarmseg_sim::{
    BackendKind, Frame, Observer, ObserverError, Scene, SimDim, Simulation, Summary,
};

const FAULTY: &str = r#"
[faults]
position_noise = 0.01
message_loss = 0.3
actuator_noise = 0.05
random_failures = 2
failure_step = 3000
"#;

/// Resident set size in bytes (Linux `/proc/self/statm`; `None` elsewhere).
fn rss() -> Option<u64> {
    let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
    let pages: u64 = statm.split_whitespace().nth(1)?.parse().ok()?;
    Some(pages * 4096)
}

/// Checks finiteness every step and samples memory every `every` steps.
struct Soak {
    every: u64,
    samples: Vec<(u64, u64)>,
}

impl<const D: usize> Observer<D> for Soak
where
    Dim<D>: SimDim<D>,
{
    fn step(&mut self, f: &Frame<'_, D>) -> Result<(), ObserverError> {
        for (i, (q, v)) in f.positions.iter().zip(f.velocities).enumerate() {
            if !q.iter().chain(v.iter()).all(|x| x.is_finite()) {
                return Err(format!("robot {i} not finite at step {}", f.step).into());
            }
        }
        if !f.measures.b_mean.is_finite() {
            return Err(format!("b_mean not finite at step {}", f.step).into());
        }
        if f.step % self.every == 0 {
            if let Some(bytes) = rss() {
                self.samples.push((f.step, bytes));
            }
        }
        Ok(())
    }
}

fn soak(scene: &Scene) -> (Summary, Vec<(u64, u64)>) {
    let mut obs = Soak {
        every: 1000,
        samples: Vec::new(),
    };
    let mut summary = Simulation::<2>::new(scene)
        .unwrap()
        .run(&mut obs)
        .unwrap_or_else(|e| panic!("{}: {e}", scene.name()));
    summary.wall_s = 0.0;
    (summary, obs.samples)
}

#[test]
fn faulty_scene_soaks_on_both_backends_without_growth_or_non_finite_values() {
    let text = std::fs::read_to_string(common::root().join("scenes/curve-a.toml")).unwrap();
    let base = Scene::from_toml_str(&format!("{text}\n{FAULTY}")).unwrap();
    for (backend, steps) in [(BackendKind::Ideal, 100_000), (BackendKind::Rapier, 40_000)] {
        let scene = base
            .with_backend(backend)
            .unwrap()
            .with_steps(steps)
            .unwrap();
        let (first, samples) = soak(&scene);
        let (again, _) = soak(&scene);
        assert_eq!(first, again, "{backend:?}: a repeat gives the same summary");
        if cfg!(target_os = "linux") {
            assert_eq!(samples.len() as u64, steps / 1000, "{backend:?}: sampled");
        }
        if samples.len() >= 4 {
            // After the first tenth (allocations settle: buffers, rapier's sets), no growth
            // beyond 4 MiB — a leak of one small allocation per step would be 40+ MB here.
            let settled = samples[samples.len() / 10].1;
            let last = samples.last().unwrap().1;
            assert!(
                last <= settled + (4 << 20),
                "{backend:?}: resident memory grew from {settled} to {last} bytes: {samples:?}"
            );
        }
    }
}
