//! Convex hulls of point groups and the size of their intersections: area in 2D (parry2d's
//! hull and convex-polygon clipping), volume in 3D (parry3d's hull; the intersection polytope
//! is the hull of the vertices of each hull inside the other and the crossings of each hull's
//! edges with the other's faces).
//!
//! Coordinates are shifted to a common origin before they go to parry's `f32`, which keeps the
//! relative error near `1e-7` of the swarm's extent.

use parry2d::math::Vector as P2;
use parry3d::math::Vector as P3;

/// A 2D convex hull: vertices counter-clockwise, relative to the origin it was built with.
#[derive(Clone, Debug)]
pub struct Hull2 {
    /// Hull vertices, counter-clockwise (parry2d, `f32`).
    pub vertices: Vec<P2>,
    /// Area of the hull.
    pub area: f64,
}

/// A 3D convex hull with outward face planes.
#[derive(Clone, Debug)]
pub struct Hull3 {
    /// Hull vertices in `f64`.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles, indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
    /// Outward unit normal and offset of each face: inside is `n·p ≤ offset`.
    planes: Vec<([f64; 3], f64)>,
    /// Unique edges.
    edges: Vec<(u32, u32)>,
    /// Volume of the hull.
    pub volume: f64,
    /// Axis-aligned bounds.
    bounds: ([f64; 3], [f64; 3]),
}

/// Relative size under which a hull counts as degenerate (its points do not span `D`
/// dimensions).
const DEGENERATE: f64 = 1e-9;

/// The hull of 2D points given relative to `origin`, or `None` if it has no interior.
pub fn hull2(points: &[[f64; 2]], origin: [f64; 2]) -> Option<Hull2> {
    if points.len() < 3 {
        return None;
    }
    let pts: Vec<P2> = points
        .iter()
        .map(|p| P2::new((p[0] - origin[0]) as f32, (p[1] - origin[1]) as f32))
        .collect();
    let vertices = parry2d::transformation::convex_hull(&pts);
    let area = polygon_area(&vertices);
    let extent = extent(points.iter().map(|p| &p[..]));
    (vertices.len() >= 3 && area > DEGENERATE * extent * extent).then_some(Hull2 { vertices, area })
}

impl Hull2 {
    /// The lower and upper corners of the hull's bounding box (relative to its origin).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        for v in &self.vertices {
            for (k, x) in [v.x as f64, v.y as f64].into_iter().enumerate() {
                lo[k] = lo[k].min(x);
                hi[k] = hi[k].max(x);
            }
        }
        (lo, hi)
    }

    /// The hull's vertices as a closed ring (first vertex repeated at the end), in `f64`.
    pub fn closed_ring(&self) -> Vec<[f64; 2]> {
        let mut ring: Vec<[f64; 2]> = self
            .vertices
            .iter()
            .map(|v| [v.x as f64, v.y as f64])
            .collect();
        ring.push(ring[0]);
        ring
    }
}

/// Area of the intersection of two convex hulls.
pub fn intersection_area(a: &Hull2, b: &Hull2) -> f64 {
    let mut out = Vec::new();
    parry2d::transformation::convex_polygons_intersection_points(
        &a.vertices,
        &b.vertices,
        &mut out,
    );
    if out.len() < 3 {
        return 0.0;
    }
    polygon_area(&out)
}

/// Shoelace area (absolute), in `f64`.
fn polygon_area(poly: &[P2]) -> f64 {
    let mut twice = 0.0f64;
    for k in 0..poly.len() {
        let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
        twice += p.x as f64 * q.y as f64 - q.x as f64 * p.y as f64;
    }
    0.5 * twice.abs()
}

fn extent<'a>(points: impl Iterator<Item = &'a [f64]>) -> f64 {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for p in points {
        for k in 0..p.len() {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (0..3)
        .map(|k| hi[k] - lo[k])
        .filter(|x| x.is_finite())
        .fold(0.0, f64::max)
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// The hull of 3D points given relative to `origin`, or `None` if it has no interior.
pub fn hull3(points: &[[f64; 3]], origin: [f64; 3]) -> Option<Hull3> {
    if points.len() < 4 {
        return None;
    }
    let scale = extent(points.iter().map(|p| &p[..]));
    if scale == 0.0 {
        return None;
    }
    let pts: Vec<P3> = points
        .iter()
        .map(|p| {
            P3::new(
                (p[0] - origin[0]) as f32,
                (p[1] - origin[1]) as f32,
                (p[2] - origin[2]) as f32,
            )
        })
        .collect();
    let (verts, triangles) = parry3d::transformation::try_convex_hull(&pts).ok()?;
    let vertices: Vec<[f64; 3]> = verts
        .iter()
        .map(|v| [v.x as f64, v.y as f64, v.z as f64])
        .collect();
    from_triangles(vertices, triangles, scale)
}

fn from_triangles(vertices: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>, scale: f64) -> Option<Hull3> {
    if vertices.len() < 4 || triangles.len() < 4 {
        return None;
    }
    let n = vertices.len() as f64;
    let centroid = vertices.iter().fold([0.0; 3], |acc, v| {
        [acc[0] + v[0] / n, acc[1] + v[1] / n, acc[2] + v[2] / n]
    });
    let mut volume = 0.0;
    let mut planes = Vec::with_capacity(triangles.len());
    let mut edges = Vec::with_capacity(triangles.len() * 3 / 2);
    for t in &triangles {
        let [a, b, c] = t.map(|k| vertices[k as usize]);
        let normal = cross(sub(b, a), sub(c, a));
        let len = dot(normal, normal).sqrt();
        // Tetrahedron (centroid, a, b, c): orientation-free volume.
        volume += (dot(normal, sub(a, centroid)) / 6.0).abs();
        if len <= DEGENERATE * scale * scale {
            continue; // sliver face: no reliable plane
        }
        let mut unit = [normal[0] / len, normal[1] / len, normal[2] / len];
        if dot(unit, sub(centroid, a)) > 0.0 {
            unit = [-unit[0], -unit[1], -unit[2]];
        }
        planes.push((unit, dot(unit, a)));
        for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            edges.push(if p < q { (p, q) } else { (q, p) });
        }
    }
    edges.sort_unstable();
    edges.dedup();
    if volume <= DEGENERATE * scale * scale * scale {
        return None;
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    Some(Hull3 {
        vertices,
        triangles,
        planes,
        edges,
        volume,
        bounds: (lo, hi),
    })
}

impl Hull3 {
    /// The lower and upper corners of the hull's bounding box (relative to its origin).
    pub fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        self.bounds
    }

    /// The hull's unique edges, as index pairs into [`Hull3::vertices`].
    pub fn edges(&self) -> &[(u32, u32)] {
        &self.edges
    }

    fn contains(&self, p: [f64; 3], tol: f64) -> bool {
        self.planes.iter().all(|(n, off)| dot(*n, p) <= off + tol)
    }

    fn scale(&self) -> f64 {
        let (lo, hi) = self.bounds;
        (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
    }

    /// Points where this hull's edges cross `other`'s face planes and stay inside `other`.
    fn edge_crossings(&self, other: &Hull3, tol: f64, out: &mut Vec<[f64; 3]>) {
        for &(i, j) in &self.edges {
            let (a, b) = (self.vertices[i as usize], self.vertices[j as usize]);
            for (n, off) in &other.planes {
                let (da, db) = (dot(*n, a) - off, dot(*n, b) - off);
                if (da < 0.0) == (db < 0.0) || da == db {
                    continue;
                }
                let t = da / (da - db);
                let p = [
                    a[0] + t * (b[0] - a[0]),
                    a[1] + t * (b[1] - a[1]),
                    a[2] + t * (b[2] - a[2]),
                ];
                if other.contains(p, tol) {
                    out.push(p);
                }
            }
        }
    }
}

/// Volume of the intersection of two convex hulls (0 when they only touch).
pub fn intersection_volume(a: &Hull3, b: &Hull3) -> f64 {
    let ((alo, ahi), (blo, bhi)) = (a.bounds, b.bounds);
    if (0..3).any(|k| ahi[k] < blo[k] || bhi[k] < alo[k]) {
        return 0.0;
    }
    let scale = a.scale().max(b.scale());
    let tol = 1e-7 * scale;
    let mut pts = Vec::new();
    pts.extend(a.vertices.iter().copied().filter(|&p| b.contains(p, tol)));
    pts.extend(b.vertices.iter().copied().filter(|&p| a.contains(p, tol)));
    a.edge_crossings(b, tol, &mut pts);
    b.edge_crossings(a, tol, &mut pts);
    if pts.len() < 4 {
        return 0.0;
    }
    let f32_pts: Vec<P3> = pts
        .iter()
        .map(|p| P3::new(p[0] as f32, p[1] as f32, p[2] as f32))
        .collect();
    let Ok((verts, triangles)) = parry3d::transformation::try_convex_hull(&f32_pts) else {
        return 0.0;
    };
    let vertices = verts
        .iter()
        .map(|v| [v.x as f64, v.y as f64, v.z as f64])
        .collect();
    from_triangles(vertices, triangles, scale).map_or(0.0, |h| h.volume)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::rngs::SmallRng;
    use rand::{Rng, SeedableRng};

    fn cube(lo: f64, hi: f64) -> Vec<[f64; 3]> {
        let mut v = Vec::new();
        for x in [lo, hi] {
            for y in [lo, hi] {
                for z in [lo, hi] {
                    v.push([x, y, z]);
                }
            }
        }
        v
    }

    #[test]
    fn cube_volume_and_overlap() {
        let a = hull3(&cube(0.0, 2.0), [0.0; 3]).unwrap();
        let b = hull3(&cube(1.0, 3.0), [0.0; 3]).unwrap();
        assert!((a.volume - 8.0).abs() < 1e-5);
        assert!((intersection_volume(&a, &b) - 1.0).abs() < 1e-5);
        assert!((intersection_volume(&b, &a) - 1.0).abs() < 1e-5);
        let far = hull3(&cube(5.0, 6.0), [0.0; 3]).unwrap();
        assert_eq!(intersection_volume(&a, &far), 0.0);
        // One inside the other: the smaller one's volume.
        let inner = hull3(&cube(0.5, 1.0), [0.0; 3]).unwrap();
        assert!((intersection_volume(&a, &inner) - 0.125).abs() < 1e-5);
        // Face to face: no volume.
        let touching = hull3(&cube(2.0, 4.0), [0.0; 3]).unwrap();
        assert!(intersection_volume(&a, &touching) < 1e-5);
    }

    #[test]
    fn degenerate_hulls_are_none() {
        let coplanar: Vec<[f64; 3]> = (0..10).map(|k| [k as f64, (k * k) as f64, 0.0]).collect();
        assert!(hull3(&coplanar, [0.0; 3]).is_none());
        let collinear: Vec<[f64; 2]> = (0..5).map(|k| [k as f64, 2.0 * k as f64]).collect();
        assert!(hull2(&collinear, [0.0; 2]).is_none());
        assert!(hull2(&[[0.0, 0.0], [1.0, 0.0]], [0.0; 2]).is_none());
    }

    /// Monte-Carlo check of the 3D intersection on random tetrahedra-ish clouds.
    #[test]
    fn random_intersections_match_sampling() {
        let mut rng = SmallRng::seed_from_u64(4);
        for _ in 0..6 {
            let a: Vec<[f64; 3]> = (0..8)
                .map(|_| {
                    [
                        rng.random_range(0.0..2.0),
                        rng.random_range(0.0..2.0),
                        rng.random_range(0.0..2.0),
                    ]
                })
                .collect();
            let b: Vec<[f64; 3]> = (0..8)
                .map(|_| {
                    [
                        rng.random_range(0.8..2.8),
                        rng.random_range(0.5..2.5),
                        rng.random_range(0.6..2.6),
                    ]
                })
                .collect();
            let (ha, hb) = (hull3(&a, [0.0; 3]).unwrap(), hull3(&b, [0.0; 3]).unwrap());
            let exact = intersection_volume(&ha, &hb);
            let samples = 200_000;
            let mut hits = 0;
            for _ in 0..samples {
                let p = [
                    rng.random_range(0.0..3.0),
                    rng.random_range(0.0..3.0),
                    rng.random_range(0.0..3.0),
                ];
                if ha.contains(p, 0.0) && hb.contains(p, 0.0) {
                    hits += 1;
                }
            }
            let estimate = 27.0 * hits as f64 / samples as f64;
            assert!(
                (exact - estimate).abs() < 0.02 + 0.05 * estimate,
                "exact {exact} vs sampled {estimate}"
            );
        }
    }

    #[test]
    fn squares_overlap_area() {
        let a = hull2(
            &[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [1.0, 1.0]],
            [0.0; 2],
        )
        .unwrap();
        let b = hull2(&[[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]], [0.0; 2]).unwrap();
        assert!((a.area - 4.0).abs() < 1e-6);
        assert!((intersection_area(&a, &b) - 1.0).abs() < 1e-6);
        assert!((intersection_area(&b, &a) - 1.0).abs() < 1e-6);
    }
}
