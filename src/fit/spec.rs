//! A drag law given as a TOML file: a formula over the groups and named parameters.
//!
//! ```toml
//! name = "schiller-naumann-free"
//! formula = "24/re*(1 + a*re^b)"   # exmex syntax: + - * / ^, exp, ln, log10, sqrt, abs, …
//! predicts = "cd"                  # "cd" (the formula is C_d) or "x" (C_d = 24 X/Re_PL)
//! rows = "newtonian-spheres"       # "spheres" (default), "newtonian-spheres", "suspensions"
//!
//! [[parameters]]
//! name = "a"
//! initial = 0.15
//! lower = 0.0       # optional (default −∞)
//! upper = 10.0      # optional (default +∞)
//! ```
//!
//! The formula's variables are the groups at the trial speed, `re` (= `re_pl`), `re_star`,
//! `bi`, the inputs `n`, `y`, `phi`, and the parameters. It is fitted like a built-in drag law:
//! the velocity it predicts comes from the force balance.

use super::drag_law::DragLaw;
use super::error::FitError;
use super::fluid::Groups;
use super::model::{Domain, DragModel, Parameter};
use exmex::prelude::*;
use serde::Deserialize;
use std::path::Path;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    name: String,
    formula: String,
    predicts: Option<String>,
    rows: Option<String>,
    parameters: Vec<RawParameter>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawParameter {
    name: String,
    initial: f64,
    lower: Option<f64>,
    upper: Option<f64>,
}

/// The variables a formula may use besides its parameters.
pub const GROUP_VARIABLES: [&str; 7] = ["re", "re_pl", "re_star", "bi", "n", "y", "phi"];

#[derive(Debug, Clone, Copy)]
enum Slot {
    Group(usize),
    Parameter(usize),
}

/// A formula drag law.
struct FormulaLaw {
    expression: FlatEx<f64>,
    slots: Vec<Slot>,
    /// The formula is $X$, and $C_d = 24 X/\mathrm{Re}_{PL}$.
    predicts_x: bool,
}

impl DragLaw for FormulaLaw {
    fn drag_coefficient(&self, g: &Groups, theta: &[f64]) -> f64 {
        let groups = [g.re, g.re, g.re_star, g.bi, g.n, g.y, g.phi];
        let values: Vec<f64> = self
            .slots
            .iter()
            .map(|slot| match *slot {
                Slot::Group(i) => groups[i],
                Slot::Parameter(j) => theta[j],
            })
            .collect();
        let value = self.expression.eval(&values).unwrap_or(f64::NAN);
        if self.predicts_x {
            24.0 * value / g.re
        } else {
            value
        }
    }
}

/// Reads a model spec.
pub fn load_spec(path: &Path) -> Result<DragModel, FitError> {
    let spec_error = |key: &str, rule: String| FitError::Spec {
        path: path.into(),
        key: key.into(),
        rule,
    };
    let text = std::fs::read_to_string(path).map_err(|e| FitError::Read {
        path: path.into(),
        reason: e.to_string(),
    })?;
    let raw: RawSpec = toml::from_str(&text).map_err(|e| FitError::Read {
        path: path.into(),
        reason: format!("not a model spec: {}", e.message()),
    })?;
    let predicts_x = match raw.predicts.as_deref().unwrap_or("cd") {
        "cd" => false,
        "x" => true,
        other => {
            return Err(spec_error(
                "predicts",
                format!("be \"cd\" or \"x\", not {other:?}"),
            ))
        }
    };
    let domain = match raw.rows.as_deref().unwrap_or("spheres") {
        "spheres" => Domain::Spheres,
        "newtonian-spheres" => Domain::NewtonianSpheres,
        "suspensions" => Domain::Suspensions,
        other => {
            return Err(spec_error(
                "rows",
                format!("be \"spheres\", \"newtonian-spheres\" or \"suspensions\", not {other:?}"),
            ))
        }
    };
    if raw.parameters.is_empty() {
        return Err(spec_error(
            "parameters",
            "list at least one parameter to fit".into(),
        ));
    }
    let mut parameters = Vec::new();
    for (j, p) in raw.parameters.iter().enumerate() {
        let key = format!("parameters[{j}]");
        let (lower, upper) = (
            p.lower.unwrap_or(f64::NEG_INFINITY),
            p.upper.unwrap_or(f64::INFINITY),
        );
        if GROUP_VARIABLES.contains(&p.name.as_str()) {
            return Err(spec_error(
                &format!("{key}.name"),
                format!("not be a group's name ({})", GROUP_VARIABLES.join(", ")),
            ));
        }
        if parameters.iter().any(|q: &Parameter| q.name == p.name) {
            return Err(spec_error(
                &format!("{key}.name"),
                format!("be unique ({:?} is given twice)", p.name),
            ));
        }
        if !(lower < upper && p.initial > lower && p.initial < upper && p.initial.is_finite()) {
            return Err(spec_error(
                &format!("{key}.initial"),
                format!(
                    "be finite and strictly inside (lower, upper) = ({lower}, {upper}), not {}",
                    p.initial
                ),
            ));
        }
        parameters.push(Parameter::new(&p.name, p.initial, lower, upper));
    }
    let expression = exmex::parse::<f64>(&raw.formula)
        .map_err(|e| spec_error("formula", format!("parse: {e}")))?;
    let mut slots = Vec::new();
    for variable in expression.var_names() {
        let slot = if let Some(i) = GROUP_VARIABLES.iter().position(|g| g == variable) {
            Slot::Group(i)
        } else if let Some(j) = parameters.iter().position(|p| &p.name == variable) {
            Slot::Parameter(j)
        } else {
            return Err(spec_error(
                "formula",
                format!(
                    "use only the groups ({}) and the parameters ({}); {variable:?} is neither",
                    GROUP_VARIABLES.join(", "),
                    parameters
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        slots.push(slot);
    }
    Ok(DragModel {
        name: raw.name,
        formula: format!("{} = {}", if predicts_x { "X" } else { "Cd" }, raw.formula),
        parameters,
        domain,
        law: Box::new(FormulaLaw {
            expression,
            slots,
            predicts_x,
        }),
    })
}
