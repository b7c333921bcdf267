use swarmseg_sim::{dispatch, InDimension, Scene, SimDim, Simulation, BackendKind};
use swarmseg_core::Dim;
struct T(Scene);
impl InDimension for T {
    type Output = (f64, u64);
    fn run<const D: usize>(self) -> (f64, u64) where Dim<D>: SimDim<D> {
        let mut sim = Simulation::<D>::new(&self.0).unwrap();
        let mut best = (0.0f64, 0);
        for k in 1..=self.0.steps() {
            sim.step().unwrap();
            let m = sim.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
            if m > best.0 { best = (m, k); }
        }
        best
    }
}
fn main() {
    for path in std::env::args().skip(1) {
        let scene = Scene::load(std::path::Path::new(&path)).unwrap();
        for b in [BackendKind::Ideal, BackendKind::Rapier] {
            let s = scene.with_backend(b).unwrap();
            let s = if s.robot_count() > 50 { s.with_steps(20000.min(s.steps())).unwrap() } else { s };
            let (v, k) = dispatch(s.dimension(), T(s.clone()));
            println!("{path} {:?}: max speed {v:.3} m/s at step {k}, dt {} substeps {}", b, s.dt(), s.substeps());
        }
    }
}
