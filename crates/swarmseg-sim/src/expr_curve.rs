//! User curves written as expressions in `d` (docs/semantics.md §4 `kind = "expr"`), parsed once with exmex
//! and evaluated from the compiled form at every step.

use exmex::prelude::*;
use swarmseg_core::{Curve, Vector};

/// A curve whose coordinates are expressions in `d`, e.g. `x = "5*d*cos(2*d)"`.
pub struct ExprCurve {
    components: Vec<Component>,
}

struct Component {
    expr: FlatEx<f64>,
    uses_d: bool,
}

/// Why a component could not be compiled; `component` is `x`, `y` or `z`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExprError {
    /// Which coordinate.
    pub component: &'static str,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Debug for ExprCurve {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let parts: Vec<String> = self
            .components
            .iter()
            .map(|c| c.expr.unparse().to_string())
            .collect();
        f.debug_struct("ExprCurve")
            .field("components", &parts)
            .finish()
    }
}

impl ExprCurve {
    /// Compiles the `(name, text)` components, in order `x, y[, z]`; each must parse, use no
    /// variable but `d`, and be finite at `d = 0`.
    pub fn compile(components: &[(&'static str, &str)]) -> Result<Self, ExprError> {
        let mut out = Vec::with_capacity(components.len());
        for &(name, text) in components {
            let err = |message: String| ExprError {
                component: name,
                message,
            };
            let expr = exmex::parse::<f64>(text)
                .map_err(|e| err(format!("cannot parse {text:?}: {e}")))?;
            let vars = expr.var_names();
            if let Some(bad) = vars.iter().find(|v| v.as_str() != "d") {
                return Err(err(format!(
                    "unknown variable `{bad}` in {text:?} (the only variable is `d`)"
                )));
            }
            let component = Component {
                uses_d: !vars.is_empty(),
                expr,
            };
            let at0 = component
                .eval(0.0)
                .map_err(|e| err(format!("cannot evaluate {text:?} at d = 0: {e}")))?;
            if !at0.is_finite() {
                return Err(err(format!(
                    "{text:?} is not finite at d = 0 (it gives {at0})"
                )));
            }
            out.push(component);
        }
        Ok(Self { components: out })
    }

    /// Number of coordinates.
    pub fn dim(&self) -> usize {
        self.components.len()
    }
}

impl Component {
    fn eval(&self, d: f64) -> Result<f64, exmex::ExError> {
        if self.uses_d {
            self.expr.eval(&[d])
        } else {
            self.expr.eval(&[])
        }
    }
}

impl<const D: usize> Curve<D> for ExprCurve {
    fn point(&self, d: f64) -> Vector<D> {
        debug_assert_eq!(self.components.len(), D);
        // A failed evaluation gives NaN, which the run loop reports with the robot and step.
        Vector::<D>::from_fn(|k, _| self.components[k].eval(d).unwrap_or(f64::NAN))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lissajous_as_expression_matches_named_curve() {
        let c = ExprCurve::compile(&[("x", "5*d*cos(2*d)"), ("y", "5*d*sin(d)")]).unwrap();
        for d in [0.0, 0.3, 1.7, 4.0] {
            let p: Vector<2> = c.point(d);
            let q: Vector<2> = swarmseg_core::NamedCurve::Lissajous.point(d);
            assert!((p - q).norm() < 1e-12);
        }
        let constant = ExprCurve::compile(&[("x", "d"), ("y", "2.5")]).unwrap();
        let p: Vector<2> = constant.point(3.0);
        assert_eq!(p, Vector::<2>::new(3.0, 2.5));
    }

    #[test]
    fn bad_expressions_are_rejected() {
        assert_eq!(
            ExprCurve::compile(&[("x", "d*")]).unwrap_err().component,
            "x"
        );
        let e = ExprCurve::compile(&[("x", "d"), ("y", "t*2")]).unwrap_err();
        assert_eq!(e.component, "y");
        assert!(e.message.contains("`t`"), "{}", e.message);
        let e = ExprCurve::compile(&[("x", "ln(d)")]).unwrap_err();
        assert!(e.message.contains("not finite"), "{}", e.message);
    }
}
