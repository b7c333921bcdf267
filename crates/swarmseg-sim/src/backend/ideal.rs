//! The `ideal` backend: the paper's double integrator (eq. 1), `q̇ = v, v̇ = u`, integrated with
//! semi-implicit Euler, `v ← v + h·u; q ← q + h·v`, `h = dt / substeps`, the controller
//! re-evaluated at every sub-step (SPEC §2 step 6). Robots are points: nothing stops two of
//! them overlapping except the controller.

use super::{Actuator, Backend, ControlFn, StepReport};
use swarmseg_core::Vector;

/// Point robots under the exact double integrator.
pub struct IdealBackend<const D: usize> {
    q: Vec<Vector<D>>,
    v: Vec<Vector<D>>,
    u: Vec<Vector<D>>,
    dt: f64,
    substeps: u32,
    actuator: Actuator,
}

impl<const D: usize> IdealBackend<D> {
    /// Robots at rest at `positions`.
    pub fn new(positions: Vec<Vector<D>>, dt: f64, substeps: u32, actuator: Actuator) -> Self {
        let n = positions.len();
        Self {
            q: positions,
            v: vec![Vector::<D>::zeros(); n],
            u: vec![Vector::<D>::zeros(); n],
            dt,
            substeps,
            actuator,
        }
    }
}

impl<const D: usize> Backend<D> for IdealBackend<D> {
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.v
    }

    fn step(&mut self, control: &mut ControlFn<'_, D>) -> StepReport {
        let h = self.dt / self.substeps as f64;
        let a = self.actuator;
        let mut max_applied = 0.0f64;
        for _ in 0..self.substeps {
            control(&self.q, &self.v, &mut self.u);
            for i in 0..self.q.len() {
                let force = a.force(&self.u[i]);
                max_applied = max_applied.max(force.norm());
                self.v[i] = a.cap_speed(self.v[i] + force * (h / a.mass));
                self.q[i] += self.v[i] * h;
            }
        }
        StepReport {
            max_applied,
            ..Default::default()
        }
    }

    fn name(&self) -> &'static str {
        "ideal"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_semi_implicit_euler() {
        let act = Actuator {
            mass: 2.0,
            max_force: None,
            max_speed: None,
        };
        let mut b = IdealBackend::<2>::new(vec![Vector::<2>::zeros()], 0.1, 2, act);
        let r = b.step(&mut |_, _, u| u[0] = Vector::<2>::new(1.0, 0.0));
        // h = 0.05: v = 0.05, q = 0.0025; v = 0.1, q = 0.0025 + 0.005.
        assert!((b.velocities()[0].x - 0.1).abs() < 1e-15);
        assert!((b.positions()[0].x - 0.0075).abs() < 1e-15);
        assert!((r.max_applied - 2.0).abs() < 1e-15);
    }

    #[test]
    fn force_and_speed_limits() {
        let act = Actuator {
            mass: 1.0,
            max_force: Some(0.5),
            max_speed: Some(0.02),
        };
        let mut b = IdealBackend::<3>::new(vec![Vector::<3>::zeros()], 0.01, 1, act);
        for _ in 0..100 {
            let r = b.step(&mut |_, _, u| u[0] = Vector::<3>::new(30.0, 40.0, 0.0));
            assert!(r.max_applied <= 0.5 + 1e-12);
            assert!(b.velocities()[0].norm() <= 0.02 + 1e-12);
        }
    }
}
