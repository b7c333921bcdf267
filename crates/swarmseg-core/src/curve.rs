//! Curves `s(d)`, `d ≥ 0` (docs/semantics.md §4): the robots of hierarchy position `k` gather near
//! `s(k·b)`.

use crate::Vector;

/// A parametric open curve `s : [0, ∞) → ℝ^D`, known to every robot.
pub trait Curve<const D: usize>: Send + Sync {
    /// The point `s(d)`.
    fn point(&self, d: f64) -> Vector<D>;
}

/// The named curves of docs/semantics.md §4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NamedCurve {
    /// Paper curve A: `[d, 0]`.
    Line,
    /// Paper curve B: `[√(2d) cos √(2d), √(2d) sin √(2d)]`.
    SqrtSpiral,
    /// Paper curve C: `[5d cos 2d, 5d sin d]`.
    Lissajous,
    /// Fig. 3(a): `[d, 0, 0]`.
    Line3d,
    /// Fig. 3(b): `[5 cos √(2d), 5 sin √(2d), 0.1 d]`.
    Helicoid,
    /// The Robotarium experiment (Fig. 4): `[1.4 √d cos √(140 d), √d sin √(140 d)]`.
    RobotariumSpiral,
}

impl NamedCurve {
    /// Every named curve.
    pub const ALL: [NamedCurve; 6] = [
        NamedCurve::Line,
        NamedCurve::SqrtSpiral,
        NamedCurve::Lissajous,
        NamedCurve::Line3d,
        NamedCurve::Helicoid,
        NamedCurve::RobotariumSpiral,
    ];

    /// The name used in scene files.
    pub fn name(self) -> &'static str {
        match self {
            NamedCurve::Line => "line",
            NamedCurve::SqrtSpiral => "sqrt-spiral",
            NamedCurve::Lissajous => "lissajous",
            NamedCurve::Line3d => "line3d",
            NamedCurve::Helicoid => "helicoid",
            NamedCurve::RobotariumSpiral => "robotarium-spiral",
        }
    }

    /// Looks a curve up by its scene-file name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == name)
    }

    /// The dimension the curve lives in.
    pub fn dim(self) -> usize {
        match self {
            NamedCurve::Line3d | NamedCurve::Helicoid => 3,
            _ => 2,
        }
    }

    /// `s(d)` as three coordinates (the third is 0 for 2D curves).
    pub fn eval(self, d: f64) -> [f64; 3] {
        match self {
            NamedCurve::Line => [d, 0.0, 0.0],
            NamedCurve::SqrtSpiral => {
                let t = (2.0 * d).sqrt();
                [t * t.cos(), t * t.sin(), 0.0]
            }
            NamedCurve::Lissajous => [5.0 * d * (2.0 * d).cos(), 5.0 * d * d.sin(), 0.0],
            NamedCurve::Line3d => [d, 0.0, 0.0],
            NamedCurve::Helicoid => {
                let t = (2.0 * d).sqrt();
                [5.0 * t.cos(), 5.0 * t.sin(), 0.1 * d]
            }
            NamedCurve::RobotariumSpiral => {
                let t = (140.0 * d).sqrt();
                let r = d.sqrt();
                [1.4 * r * t.cos(), r * t.sin(), 0.0]
            }
        }
    }
}

impl<const D: usize> Curve<D> for NamedCurve {
    fn point(&self, d: f64) -> Vector<D> {
        debug_assert_eq!(self.dim(), D, "curve {} used in {D}D", self.name());
        let p = self.eval(d);
        Vector::<D>::from_fn(|i, _| p[i])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in NamedCurve::ALL {
            assert_eq!(NamedCurve::from_name(c.name()), Some(c));
        }
        assert_eq!(NamedCurve::from_name("nope"), None);
    }

    #[test]
    fn formulas() {
        let p: Vector<2> = NamedCurve::SqrtSpiral.point(2.0);
        assert!((p - Vector::<2>::new(2.0 * 2f64.cos(), 2.0 * 2f64.sin())).norm() < 1e-12);
        let p: Vector<3> = NamedCurve::Helicoid.point(0.0);
        assert!((p - Vector::<3>::new(5.0, 0.0, 0.0)).norm() < 1e-12);
        let p: Vector<2> = NamedCurve::Lissajous.point(1.0);
        assert!((p - Vector::<2>::new(5.0 * 2f64.cos(), 5.0 * 1f64.sin())).norm() < 1e-12);
        let p: Vector<2> = NamedCurve::RobotariumSpiral.point(0.01);
        let t = 1.4f64.sqrt();
        assert!((p - Vector::<2>::new(1.4 * 0.1 * t.cos(), 0.1 * t.sin())).norm() < 1e-12);
        for c in NamedCurve::ALL {
            assert!(c.eval(0.0).iter().all(|x| x.is_finite()));
        }
    }
}
