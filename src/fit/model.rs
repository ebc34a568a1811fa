//! A correlation to fit: its parameters (initial value and bounds), the rows it is fitted to,
//! and what it predicts for a row, a terminal velocity or an arrest for a settling sphere, the
//! drag for a towed one. Drag laws (`DragModel`) predict through the force balance of
//! `drag_law`; the hindered-settling law predicts the suspension's velocity directly.

use super::drag_law::{balance, drag_at, Balance, DragLaw};
use super::rows::Row;

/// A fitted parameter $\theta_j$ with its starting value and bounds (±∞ where unbounded).
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub initial: f64,
    pub lower: f64,
    pub upper: f64,
}

impl Parameter {
    pub fn new(name: &str, initial: f64, lower: f64, upper: f64) -> Self {
        Parameter {
            name: name.into(),
            initial,
            lower,
            upper,
        }
    }
}

/// What a model predicts for a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Prediction {
    /// A settling sphere or suspension.
    Settling(Balance),
    /// The drag [N] on a towed sphere at its speed.
    Drag(f64),
}

/// The rows a model is fitted to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    /// Single spheres in Newtonian fluids.
    NewtonianSpheres,
    /// Single spheres (settling or towed).
    Spheres,
    /// Suspensions.
    Suspensions,
}

impl Domain {
    pub fn contains(self, row: &Row) -> bool {
        match self {
            Domain::NewtonianSpheres => !row.suspension && row.sphere.fluid.is_newtonian(),
            Domain::Spheres => !row.suspension,
            Domain::Suspensions => row.suspension,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Domain::NewtonianSpheres => "newtonian-spheres",
            Domain::Spheres => "spheres",
            Domain::Suspensions => "suspensions",
        }
    }
}

/// A correlation with parameters.
pub trait Model {
    fn name(&self) -> &str;
    /// The formula, in the report's notation.
    fn formula(&self) -> &str;
    fn parameters(&self) -> &[Parameter];
    /// Whether the model is fitted to (and compared on) `row`.
    fn applies_to(&self, row: &Row) -> bool;
    fn predict(&self, row: &Row, theta: &[f64]) -> Prediction;
    /// The drag law, for a model that is one (the C_d–Re* plot draws its curve).
    fn drag_law(&self) -> Option<&dyn DragLaw>;
}

/// A drag law with parameters, fitted to the rows of its domain.
pub struct DragModel {
    pub name: String,
    pub formula: String,
    pub parameters: Vec<Parameter>,
    pub domain: Domain,
    pub law: Box<dyn DragLaw>,
}

/// The prediction of `law` for `row`: the force balance of a settling sphere, the drag of a
/// towed one.
pub fn predict_with(law: &dyn DragLaw, row: &Row, theta: &[f64]) -> Prediction {
    match row.observation {
        super::rows::Observation::Towed { velocity, .. } => {
            Prediction::Drag(drag_at(law, theta, &row.sphere, velocity))
        }
        _ => Prediction::Settling(balance(law, theta, &row.sphere, row.weight)),
    }
}

impl Model for DragModel {
    fn name(&self) -> &str {
        &self.name
    }

    fn formula(&self) -> &str {
        &self.formula
    }

    fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    fn applies_to(&self, row: &Row) -> bool {
        self.domain.contains(row)
    }

    fn predict(&self, row: &Row, theta: &[f64]) -> Prediction {
        predict_with(self.law.as_ref(), row, theta)
    }

    fn drag_law(&self) -> Option<&dyn DragLaw> {
        Some(self.law.as_ref())
    }
}
