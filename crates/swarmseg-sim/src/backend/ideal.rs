//! The `ideal` backend: point robots moving as their model says (docs/semantics.md §2.6–2.9),
//! nothing but the controller and the walls keeping them apart. Each control step every
//! robot's command becomes its model's actuation ([`RobotModel::command`], at the first
//! sub-step), which then moves it over `substeps` sub-steps of `h = dt / substeps`
//! ([`RobotModel::advance`]: semi-implicit Euler for holonomic robots, with `substeps = 1` the
//! paper's discrete model; the exact arc for headed ones). In an arena each sub-step ends by
//! putting a robot past a wall back on it (§2.8).

use super::{Backend, Commands, StepReport, SubstepFn};
use crate::models::RobotModel;
use crate::spec::arena::{Arena, WallTouches};
use crate::threads::PARALLEL_MIN;
use rayon::prelude::*;
use swarmseg_core::Vector;

/// Point robots of model `M`.
pub struct IdealBackend<const D: usize, M: RobotModel<D>> {
    model: M,
    q: Vec<Vector<D>>,
    /// The velocity the controller reads.
    v: Vec<Vector<D>>,
    /// Each robot's model state (the actuation held this step).
    state: Vec<M::State>,
    /// Headed robots' headings, as reported (empty otherwise).
    headings: Vec<f64>,
    dt: f64,
    substeps: u32,
    /// The walls, and the walls each robot touched at the last sub-step.
    arena: Option<Arena<D>>,
    walls: WallTouches,
}

impl<const D: usize, M: RobotModel<D>> IdealBackend<D, M> {
    /// Robots of `model` at rest at `positions`, heading `headings` (headed models), inside
    /// `arena` (none: the open plane).
    pub fn new(
        model: M,
        positions: Vec<Vector<D>>,
        headings: Option<&[f64]>,
        (dt, substeps): (f64, u32),
        arena: Option<Arena<D>>,
    ) -> Self {
        let n = positions.len();
        let heading = |i: usize| headings.map_or(0.0, |h| h[i]);
        Self {
            model,
            state: (0..n).map(|i| model.rest(heading(i))).collect(),
            headings: if M::HEADED {
                (0..n).map(heading).collect()
            } else {
                Vec::new()
            },
            q: positions,
            v: vec![Vector::<D>::zeros(); n],
            dt,
            substeps,
            walls: WallTouches::new(n),
            arena,
        }
    }
}

/// One robot's part of a sub-step: position, velocity, model state and walls last touched.
type Robot<'a, const D: usize, S> = (
    ((&'a mut Vector<D>, &'a mut Vector<D>), &'a mut S),
    &'a mut u8,
);

/// What robots made of their commands: the largest `‖m·u‖` applied, how many saturated their
/// own actuators.
#[derive(Clone, Copy, Debug, Default)]
struct Held {
    max_applied: f64,
    saturated: usize,
    over: usize,
}

impl Held {
    fn join(self, other: Self) -> Self {
        Self {
            max_applied: self.max_applied.max(other.max_applied),
            saturated: self.saturated + other.saturated,
            over: self.over + other.over,
        }
    }
}

impl<const D: usize, M: RobotModel<D>> IdealBackend<D, M> {
    /// Every robot's command as its model's actuation, held for the step (sub-steps of `h`).
    fn command(&mut self, cmd: &Commands<D>, h: f64, parallel: bool) -> Held {
        let (model, dt) = (self.model, self.dt);
        let drives = cmd.drive.as_deref();
        let one = |(i, (s, u)): (usize, (&mut M::State, &Vector<D>))| {
            let a = model.command(s, u, dt, h, drives.and_then(|d| d[i]));
            Held {
                max_applied: a.force,
                saturated: usize::from(a.saturated),
                over: usize::from(a.over),
            }
        };
        if parallel {
            self.state
                .par_iter_mut()
                .zip(cmd.u.par_iter())
                .enumerate()
                .with_min_len(4096)
                .map(one)
                .reduce(Held::default, Held::join)
        } else {
            self.state
                .iter_mut()
                .zip(&cmd.u)
                .enumerate()
                .map(one)
                .fold(Held::default(), Held::join)
        }
    }
}

impl<const D: usize, M: RobotModel<D>> Backend<D> for IdealBackend<D, M> {
    fn positions(&self) -> &[Vector<D>] {
        &self.q
    }

    fn velocities(&self) -> &[Vector<D>] {
        &self.v
    }

    fn headings(&self) -> Option<&[f64]> {
        M::HEADED.then_some(self.headings.as_slice())
    }

    fn step(&mut self, cmd: &Commands<D>, after_substep: &mut SubstepFn<'_, D>) -> StepReport {
        let (model, dt, substeps) = (self.model, self.dt, self.substeps);
        let h = dt / substeps as f64;
        let arena = self.arena;
        // Every robot's update reads only its own state: on rayon's threads for large swarms,
        // the same numbers bit for bit. (Before the step ran on one of rayon's workers,
        // `Threads::on_workers`, a lower threshold for heavier headed robots made the backend's
        // own step of 10⁴ unicycles 1.6× faster alone but the whole control step slower:
        // docs/benchmarks.md.)
        let parallel = self.q.len() >= PARALLEL_MIN;
        let held = self.command(cmd, h, parallel);
        // Then one pass over the robots a sub-step, each robot on its own: the plant and the
        // walls at each, the velocity read at the last. (Commanding in the first sub-step's
        // pass instead made the holonomic step's pass 4× slower: the command's square root
        // and the plant's then chain within one iteration.)
        let advance = |k: u32| {
            move |(((q, v), s), last): Robot<'_, D, M::State>| -> usize {
                let touching = model.advance(q, v, s, h, arena.as_ref(), k == substeps);
                if arena.is_some() {
                    WallTouches::update(last, touching)
                } else {
                    0
                }
            }
        };
        let mut walls = 0;
        let masks = self.walls.masks_mut();
        for k in 1..=substeps {
            walls += if parallel {
                self.q
                    .par_iter_mut()
                    .zip(self.v.par_iter_mut())
                    .zip(self.state.par_iter_mut())
                    .zip(masks.par_iter_mut())
                    .with_min_len(4096)
                    .map(advance(k))
                    .sum::<usize>()
            } else {
                self.q
                    .iter_mut()
                    .zip(self.v.iter_mut())
                    .zip(self.state.iter_mut())
                    .zip(masks.iter_mut())
                    .map(advance(k))
                    .sum::<usize>()
            };
            after_substep(k, &self.q);
        }
        if M::HEADED {
            for (theta, s) in self.headings.iter_mut().zip(&self.state) {
                *theta = model.heading(s);
            }
        }
        StepReport {
            max_applied: held.max_applied,
            saturated: held.saturated,
            over_limit: held.over,
            wall_contacts_started: walls,
            wall_contacts_active: self.walls.active(),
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
    use crate::models::holonomic::Holonomic;
    use crate::models::unicycle::UnicycleModel;
    use crate::models::Actuator;
    use crate::spec::robot::{Mapping, Unicycle};

    fn holonomic<const D: usize>(
        a: Actuator,
        dt: f64,
        substeps: u32,
    ) -> IdealBackend<D, Holonomic> {
        let model = Holonomic { actuator: a };
        IdealBackend::new(
            model,
            vec![Vector::<D>::zeros()],
            None,
            (dt, substeps),
            None,
        )
    }

    #[test]
    fn constant_acceleration_semi_implicit_euler() {
        let act = Actuator {
            mass: 2.0,
            max_force: None,
            max_speed: None,
        };
        let mut b = holonomic::<2>(act, 0.1, 2);
        let mut seen = Vec::new();
        let u = Commands::of(vec![Vector::<2>::new(1.0, 0.0)]);
        let r = b.step(&u, &mut |k, q| seen.push((k, q[0].x)));
        // The command is held over both sub-steps of h = 0.05: v = 0.05, q = 0.0025; then
        // v = 0.1, q = 0.0025 + 0.005. The caller sees the position after each sub-step.
        assert!((b.velocities()[0].x - 0.1).abs() < 1e-15);
        assert!((b.positions()[0].x - 0.0075).abs() < 1e-15);
        assert_eq!(seen.len(), 2);
        assert_eq!(seen[0].0, 1);
        assert!((seen[0].1 - 0.0025).abs() < 1e-15);
        assert!((r.max_applied - 2.0).abs() < 1e-15);
    }

    #[test]
    fn force_and_speed_limits() {
        let act = Actuator {
            mass: 1.0,
            max_force: Some(0.5),
            max_speed: Some(0.02),
        };
        let mut b = holonomic::<3>(act, 0.01, 3);
        let u = Commands::of(vec![Vector::<3>::new(30.0, 40.0, 0.0)]);
        for _ in 0..100 {
            let r = b.step(&u, &mut |_, _| {});
            assert!(r.max_applied <= 0.5, "{}", r.max_applied);
            assert!(b.velocities()[0].norm() <= 0.02 + 1e-12);
        }
    }

    fn gritsbot() -> UnicycleModel {
        let spec = Unicycle {
            wheel_radius: 0.016,
            axle_length: 0.105,
            max_wheel_speed: 12.5,
            mapping: Mapping::Robotarium {
                angular_gain: std::f64::consts::PI,
            },
            traction: 0.8,
            scale_to_wheels: false,
        };
        let free = Actuator {
            mass: 1.0,
            max_force: None,
            max_speed: None,
        };
        UnicycleModel::new(free, spec, 0.055)
    }

    /// A unicycle commanded along its heading accelerates as the double integrator's velocity
    /// command says (`ṽ = v + dt·u`), in a straight line, until its wheels saturate at 0.2 m/s.
    #[test]
    fn straight_ahead_until_the_wheels_saturate() {
        let theta: f64 = 0.4;
        let q = vec![Vector::<2>::zeros()];
        let mut b = IdealBackend::new(gritsbot(), q, Some(&[theta]), (0.033, 8), None);
        let push = Commands::of(vec![Vector::<2>::new(theta.cos(), theta.sin()) * 2.0]);
        let mut x = 0.0;
        for step in 1..=10 {
            let r = b.step(&push, &mut |_, _| {});
            let v = (2.0 * 0.033 * step as f64).min(0.2);
            assert!((b.velocities()[0].norm() - v).abs() < 1e-12, "step {step}");
            assert_eq!(r.saturated, usize::from(2.0 * 0.033 * step as f64 > 0.2));
            x += v * 0.033;
            assert!((b.positions()[0].norm() - x).abs() < 1e-12);
            assert!((b.headings().unwrap()[0] - theta).abs() < 1e-15);
        }
    }

    /// A unicycle pressed into a wall stays on it and loses the speed into it; its heading
    /// stays.
    #[test]
    fn a_wall_stops_the_robot_and_counts_one_contact() {
        let arena = Arena::new(
            Vector::<2>::new(-1.0, -1.0),
            Vector::<2>::new(0.5, 1.0),
            0.055,
        );
        let q = vec![Vector::<2>::new(0.3, 0.0)];
        let mut b = IdealBackend::new(gritsbot(), q, Some(&[0.0]), (0.033, 8), Some(arena));
        let mut contacts = 0;
        let push = Commands::of(vec![Vector::<2>::new(3.0, 0.0)]);
        for _ in 0..100 {
            let r = b.step(&push, &mut |_, q| {
                assert!(q[0].x <= 0.5 - 0.055 + 1e-15, "{}", q[0].x)
            });
            contacts += r.wall_contacts_started;
        }
        assert_eq!(contacts, 1);
        assert_eq!(b.positions()[0].x, 0.5 - 0.055);
        assert_eq!(b.headings().unwrap()[0], 0.0);
        assert_eq!(b.velocities()[0].x, 0.0, "no speed into the wall");
    }
}
