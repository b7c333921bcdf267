// Shared by the 2D and 3D rapier query methods in `methods.rs`: `rapier` is rapier2d or
// rapier3d.
use rapier::math::{Pose, Vector};
use rapier::parry::shape::Ball;
use rapier::prelude::*;

fn vector(p: &[f64]) -> Vector {
    let mut c = [0f32; rapier::math::DIM];
    for (k, x) in c.iter_mut().enumerate() {
        *x = p[k] as f32;
    }
    Vector::from_slice(&c)
}

/// A rapier collision world with one standalone ball collider of radius `r/2` per robot: two
/// balls intersect when their centres are within `r` (up to `f32` rounding).
#[derive(Default)]
pub(crate) struct World {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    handles: Vec<ColliderHandle>,
    radius: f64,
    events: Vec<BroadPhasePairEvent>,
}

impl World {
    /// Moves the colliders to `points` (creating them on first use or when `r` changed) and
    /// updates rapier's broad-phase BVH, as a physics step would.
    pub(crate) fn sync(&mut self, points: &[&[f64]], r: f64) {
        let params = IntegrationParameters::default();
        if self.handles.len() != points.len() || self.radius != 0.5 * r {
            *self = World::default();
            self.radius = 0.5 * r;
            for p in points {
                let co = ColliderBuilder::ball(self.radius as f32).translation(vector(p));
                self.handles.push(self.colliders.insert(co));
            }
        } else {
            for (h, p) in self.handles.iter().zip(points) {
                self.colliders[*h].set_translation(vector(p));
            }
        }
        self.events.clear();
        self.broad_phase.update(
            &params,
            &self.colliders,
            &self.bodies,
            &self.handles,
            &[],
            &mut self.events,
        );
    }

    /// One `intersect_shape` per robot (a ball a hair larger than `r/2`, so `f32` rounding
    /// cannot lose a pair), then the exact test on the `f64` positions.
    pub(crate) fn pairs(&self, points: &[&[f64]], r: f64, within: impl Fn(usize, usize) -> bool) -> Vec<(u32, u32)> {
        let query = self.broad_phase.as_query_pipeline(
            self.narrow_phase.query_dispatcher(),
            &self.bodies,
            &self.colliders,
            QueryFilter::default(),
        );
        let ball = Ball::new((0.5 * r * (1.0 + 1e-4)) as f32);
        let mut out = Vec::new();
        for (i, p) in points.iter().enumerate() {
            let pose = Pose::from_translation(vector(p));
            for (h, _) in query.intersect_shape(pose, &ball) {
                let j = h.into_raw_parts().0 as usize;
                if j > i && within(i, j) {
                    out.push((i as u32, j as u32));
                }
            }
        }
        out
    }
}
