//! Benchmark inputs: clouds of robots at a fixed density, one step of motion, and scenes of N
//! robots for the whole-step benches.

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use swarmseg_core::Vector;
use swarmseg_sim::{BackendKind, Scene};

/// Mean number of neighbours within `r` of a robot in [`cloud`].
pub const NEIGHBOURS: f64 = 10.0;

/// A cloud of robots and the query radius.
pub struct Cloud<const D: usize> {
    /// Positions.
    pub points: Vec<Vector<D>>,
    /// The query radius (1 m, as the paper's `c`).
    pub r: f64,
    /// Half the side of the box the robots are uniform in.
    pub half_side: f64,
}

/// Volume of the unit ball in `D` dimensions.
fn unit_ball(d: usize) -> f64 {
    if d == 2 {
        std::f64::consts::PI
    } else {
        4.0 / 3.0 * std::f64::consts::PI
    }
}

/// `n` robots uniform in a square (cube) sized so that each has about [`NEIGHBOURS`]
/// neighbours within `r = 1`: the density of a swarm whose `C_i` hold ten robots.
pub fn cloud<const D: usize>(n: usize, seed: u64) -> Cloud<D> {
    let r: f64 = 1.0;
    let density = NEIGHBOURS / (unit_ball(D) * r.powi(D as i32));
    let side = (n as f64 / density).powf(1.0 / D as f64);
    let half_side = 0.5 * side;
    let mut rng = SmallRng::seed_from_u64(seed);
    let points = (0..n)
        .map(|_| Vector::<D>::from_fn(|_, _| rng.random_range(-half_side..half_side)))
        .collect();
    Cloud {
        points,
        r,
        half_side,
    }
}

/// The cloud after one control step of motion: every robot moved by up to `step` along each
/// axis (robots move about `v·dt = 0.01 m` per step at the paper's speeds).
pub fn moved<const D: usize>(points: &[Vector<D>], step: f64, seed: u64) -> Vec<Vector<D>> {
    let mut rng = SmallRng::seed_from_u64(seed);
    points
        .iter()
        .map(|p| p + Vector::<D>::from_fn(|_, _| rng.random_range(-step..step)))
        .collect()
}

/// `side^D` points on a lattice of spacing `r` from the origin: every axis neighbour sits at
/// distance `r` (exactly for `r = 1`; up to the rounding of `k·r` otherwise) — ties for the
/// predicate `‖a − b‖ < r`.
pub fn lattice<const D: usize>(side: usize, r: f64) -> Vec<Vector<D>> {
    (0..side.pow(D as u32))
        .map(|mut k| {
            Vector::<D>::from_fn(|_, _| {
                let c = k % side;
                k /= side;
                c as f64 * r
            })
        })
        .collect()
}

/// A scene of `n` robots in `dim` dimensions (10 groups, curve A or a 3D line, random tree),
/// started uniform at the density of [`cloud`], on `backend`: the input of the step benches.
pub fn step_scene(n: usize, dim: usize, backend: BackendKind) -> Scene {
    let groups = 10.min(n.max(1));
    let mut sizes = vec![n / groups; groups];
    for s in sizes.iter_mut().take(n % groups) {
        *s += 1;
    }
    let density = NEIGHBOURS / unit_ball(dim);
    let half = 0.5 * (n as f64 / density).powf(1.0 / dim as f64);
    let (curve, center, extent) = if dim == 2 {
        ("line", "[0.0, 0.0]", format!("[{half}, {half}]"))
    } else {
        (
            "line3d",
            "[0.0, 0.0, 0.0]",
            format!("[{half}, {half}, {half}]"),
        )
    };
    let text = format!(
        r#"name = "bench-{n}-{dim}d"
dim = {dim}
seed = 1
steps = 1000
dt = 0.01
backend = "{backend}"
[curve]
kind = "{curve}"
[groups]
sizes = {sizes:?}
[topology]
kind = "random-tree"
[init]
kind = "uniform"
center = {center}
half_extent = {extent}
min_separation = 0.12
"#,
        backend = backend.name()
    );
    Scene::from_toml_str(&text).expect("the bench scene is valid")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cloud_has_the_density_asked_for() {
        let c = cloud::<2>(20_000, 1);
        let pairs = swarmseg_geometry::NeighborSearch::<2>::default().pairs_within(&c.points, c.r);
        let mean = 2.0 * pairs.len() as f64 / c.points.len() as f64;
        // Robots near the border see fewer: a little under 10.
        assert!((9.0..10.5).contains(&mean), "mean neighbours {mean}");
        let c3 = cloud::<3>(20_000, 1);
        let pairs = swarmseg_geometry::NeighborSearch::<3>::default().pairs_within(&c3.points, 1.0);
        let mean = 2.0 * pairs.len() as f64 / c3.points.len() as f64;
        assert!((8.0..10.5).contains(&mean), "mean neighbours {mean}");
    }

    #[test]
    fn step_scenes_are_valid_in_both_dimensions() {
        for dim in [2, 3] {
            let s = step_scene(1000, dim, BackendKind::Rapier);
            assert_eq!(s.robot_count(), 1000);
            assert_eq!(s.groups().len(), 10);
        }
    }
}
