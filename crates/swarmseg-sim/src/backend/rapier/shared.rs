//! The rapier backend's per-body loops on rayon's threads, for swarms whose loops go to them
//! ([`crate::threads::Threads`]): the commands, reading every body back after a rapier step,
//! and reading the contact pairs.
//!
//! rapier's world can be read from many threads at once but written from one: a write marks
//! the body modified in a list the world keeps. So on the threads a body is read through
//! [`SharedBody`], which keeps what the model writes (the speed cap, mostly none) for the
//! backend to apply afterwards, on its own thread and in the bodies' order: the world ends
//! each loop exactly as the loop in order leaves it, and every number of a run is the same on
//! any number of threads (docs/semantics.md §5.2). Each model call writes a body at most once
//! ([`crate::models::RigidDrive`]: a force, a velocity or a teleport).

use super::physics::Physics;
use crate::models::{Applied, BodyPose, DriveOverride, RigidBody, RigidDrive};
use rayon::prelude::*;
use swarmseg_core::{Dim, Vector};

/// The fewest items a thread takes of a loop here (below, splitting costs more than it saves).
const MIN_LEN: usize = 1024;

/// A write a model made to a body read on one of the threads, waiting to be applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Write<const D: usize> {
    Force(Vector<D>),
    Wrench(Vector<D>, f64),
    Velocity(Vector<D>),
    Teleport(Vector<D>, Vector<D>),
}

/// One body of a world shared by the threads, as a model sees it ([`RigidBody`]): reads go to
/// the world, the write waits in `write`.
struct SharedBody<'w, const D: usize>
where
    Dim<D>: Physics<D>,
{
    world: &'w <Dim<D> as Physics<D>>::World,
    body: <Dim<D> as Physics<D>>::Body,
    write: &'w mut Option<Write<D>>,
}

impl<const D: usize> SharedBody<'_, D>
where
    Dim<D>: Physics<D>,
{
    fn keep(&mut self, write: Write<D>) {
        debug_assert!(self.write.is_none(), "a model call writes a body once");
        *self.write = Some(write);
    }
}

impl<const D: usize> RigidBody<D> for SharedBody<'_, D>
where
    Dim<D>: Physics<D>,
{
    fn set_force(&mut self, force: &Vector<D>) {
        self.keep(Write::Force(*force));
    }
    fn set_wrench(&mut self, force: &Vector<D>, torque: f64) {
        self.keep(Write::Wrench(*force, torque));
    }
    fn read_capped(&mut self, max: Option<f64>) -> (Vector<D>, Vector<D>) {
        let (q, v, capped) = <Dim<D>>::peek_capped(self.world, self.body, max);
        if capped {
            self.keep(Write::Velocity(v));
        }
        (q, v)
    }
    fn pose(&self) -> BodyPose<D> {
        <Dim<D>>::read_pose(self.world, self.body)
    }
    fn teleport(&mut self, q: &Vector<D>, v: &Vector<D>) {
        self.keep(Write::Teleport(*q, *v));
    }
}

/// Applies the writes the threads kept, in the bodies' order, and clears them.
fn apply<const D: usize>(
    world: &mut <Dim<D> as Physics<D>>::World,
    bodies: &[<Dim<D> as Physics<D>>::Body],
    writes: &mut [Option<Write<D>>],
) where
    Dim<D>: Physics<D>,
{
    for (&b, w) in bodies.iter().zip(writes) {
        match w.take() {
            None => {}
            Some(Write::Force(f)) => <Dim<D>>::set_force(world, b, &f),
            Some(Write::Wrench(f, t)) => <Dim<D>>::set_wrench(world, b, &f, t),
            Some(Write::Velocity(v)) => <Dim<D>>::set_linvel(world, b, &v),
            Some(Write::Teleport(q, v)) => <Dim<D>>::teleport(world, b, &q, &v),
        }
    }
}

/// What reading the bodies back fills in: each robot's position, velocity and servo, and the
/// writes kept for the bodies (one slot each, all empty).
pub(super) struct Readings<'a, const D: usize, S> {
    pub q: &'a mut [Vector<D>],
    pub v: &'a mut [Vector<D>],
    pub servos: &'a mut [S],
    pub writes: &'a mut [Option<Write<D>>],
}

/// Reads every body back as `drive` says, on the threads (the loop in order is
/// `RapierBackend::read_back`'s); returns the largest skid speed (0 if none is larger).
pub(super) fn read_back<const D: usize, R: RigidDrive<D>>(
    world: &mut <Dim<D> as Physics<D>>::World,
    bodies: &[<Dim<D> as Physics<D>>::Body],
    drive: &R,
    out: Readings<'_, D, R::Servo>,
    part: f64,
    cap: bool,
    fresh: bool,
) -> f64
where
    Dim<D>: Physics<D>,
{
    let shared = &*world;
    let skid = bodies
        .par_iter()
        .zip(out.q.par_iter_mut())
        .zip(out.v.par_iter_mut())
        .zip(out.servos.par_iter_mut())
        .zip(out.writes.par_iter_mut())
        .with_min_len(MIN_LEN)
        .map(|((((&body, q), v), s), write)| {
            let mut body = SharedBody::<D> {
                world: shared,
                body,
                write,
            };
            let r = drive.read(s, &mut body, part, cap, fresh);
            (*q, *v) = (r.q, r.v);
            r.skid
        })
        .reduce(|| 0.0, f64::max);
    apply::<D>(world, bodies, out.writes);
    skid
}

/// What the commands of a control step came to, over the robots: the largest force applied
/// and how many robots' actuators saturated or were over their limit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct CommandTally {
    pub max_applied: f64,
    pub saturated: usize,
    pub over_limit: usize,
}

impl CommandTally {
    fn of(applied: Applied) -> Self {
        Self {
            max_applied: applied.force,
            saturated: usize::from(applied.saturated),
            over_limit: usize::from(applied.over),
        }
    }

    fn join(self, other: Self) -> Self {
        Self {
            max_applied: self.max_applied.max(other.max_applied),
            saturated: self.saturated + other.saturated,
            over_limit: self.over_limit + other.over_limit,
        }
    }
}

/// Each robot's command into its servo, as `drive` takes it for the control period `dt` in
/// sub-steps of `h`; on the threads when `threaded` (the tally is the same either way).
pub(super) fn command<const D: usize, R: RigidDrive<D>>(
    drive: &R,
    servos: &mut [R::Servo],
    u: &[Vector<D>],
    overrides: Option<&[DriveOverride]>,
    dt: f64,
    h: f64,
    threaded: bool,
) -> CommandTally {
    let one = |i: usize, s: &mut R::Servo, u: &Vector<D>| {
        let over = overrides.and_then(|d| d[i]);
        CommandTally::of(drive.command(s, u, dt, h, over))
    };
    if threaded {
        servos
            .par_iter_mut()
            .zip(u)
            .with_min_len(MIN_LEN)
            .enumerate()
            .map(|(i, (s, u))| one(i, s, u))
            .reduce(CommandTally::default, CommandTally::join)
    } else {
        let each = servos.iter_mut().zip(u).enumerate();
        each.fold(CommandTally::default(), |t, (i, (s, u))| {
            t.join(one(i, s, u))
        })
    }
}

/// Every contact pair of `world` read as [`Physics::pair_reading`] reads it, in the narrow
/// phase's order, into `out`: the pairs' manifolds read on the threads.
pub(super) fn pair_readings<const D: usize>(
    world: &<Dim<D> as Physics<D>>::World,
    out: &mut Vec<(u32, u32, f64, f64)>,
) where
    Dim<D>: Physics<D>,
{
    let pairs: Vec<&<Dim<D> as Physics<D>>::Pair> = <Dim<D>>::pairs(world).collect();
    pairs
        .par_iter()
        .with_min_len(MIN_LEN)
        .map(|p| <Dim<D>>::pair_reading(p))
        .collect_into_vec(out);
}
