//! The fluid of a dimensionless case: a Herschel–Bulkley law ($\tau_y$, $K$, $n$) written as
//! the simplest `[fluid]` table that holds it, with its regularisation given relative to the
//! case's shear-rate scale $\dot\gamma_c$ ($u_g/d$ for settling, $U/d$ for a towed sphere).
//!
//! A regularisation number $M$ (larger is closer to the ideal law) sets the parameter:
//!
//! | regularisation | parameter |
//! |---|---|
//! | `papanastasiou` | $m = M/\dot\gamma_c$ |
//! | `bi-viscosity` | $\mu_0 = M\,K\dot\gamma_c^{\,n-1}$ |
//! | `bercovier-engelman` | $\varepsilon = \dot\gamma_c/M$ |
//!
//! Without a yield stress: Newtonian ($\mu = K$) for $n = 1$, else a power law cut off below
//! $\dot\gamma_c/M$.

use super::{invalid, positive, table};
use crate::config::CaseError;
use serde::Deserialize;
use toml::Value;

/// Default regularisation.
pub const DEFAULT_REGULARISATION: &str = "papanastasiou";
/// Default regularisation number $M$.
pub const DEFAULT_REGULARISATION_NUMBER: f64 = 1000.0;

/// The regularisation keys of a dimensionless table.
#[derive(Debug, Clone, Default, Deserialize)]
pub struct RegularisationInputs {
    pub regularisation: Option<String>,
    pub regularisation_number: Option<f64>,
}

/// A Herschel–Bulkley fluid of density `density`, written as a `[fluid]` table.
pub struct Fluid {
    pub density: f64,
    pub yield_stress: f64,
    pub consistency: f64,
    pub flow_index: f64,
    /// $\dot\gamma_c$ [1/s].
    pub shear_rate: f64,
}

impl Fluid {
    /// The `[fluid]` table (gravity and body force left to the caller); `table_name` prefixes
    /// the keys in messages.
    pub fn table(
        &self,
        inputs: &RegularisationInputs,
        table_name: &str,
        file: &str,
    ) -> Result<toml::Table, CaseError> {
        let number = positive(
            &format!("{table_name}.regularisation_number"),
            inputs
                .regularisation_number
                .unwrap_or(DEFAULT_REGULARISATION_NUMBER),
            file,
        )?;
        let name = inputs
            .regularisation
            .as_deref()
            .unwrap_or(DEFAULT_REGULARISATION);
        let (k, n, rate) = (self.consistency, self.flow_index, self.shear_rate);
        let regularisation = match name {
            "papanastasiou" => ("exponent", number / rate),
            "bi-viscosity" => ("plateau_viscosity", number * k * rate.powf(n - 1.0)),
            "bercovier-engelman" => ("epsilon", rate / number),
            other => {
                return Err(invalid(
                    &format!("{table_name}.regularisation"),
                    "be one of \"papanastasiou\", \"bi-viscosity\", \"bercovier-engelman\"",
                    format!("\"{other}\""),
                    file,
                ))
            }
        };
        let mut fluid = table([("density", Value::Float(self.density))]);
        if self.yield_stress > 0.0 {
            let rheology = table([
                ("model", Value::String("herschel-bulkley".into())),
                ("yield_stress", Value::Float(self.yield_stress)),
                ("consistency", Value::Float(k)),
                ("flow_index", Value::Float(n)),
                ("regularisation", Value::String(name.into())),
                (regularisation.0, Value::Float(regularisation.1)),
            ]);
            fluid.insert("rheology".into(), Value::Table(rheology));
        } else if n == 1.0 {
            fluid.insert("viscosity".into(), Value::Float(k));
        } else {
            let rheology = table([
                ("model", Value::String("power-law".into())),
                ("consistency", Value::Float(k)),
                ("flow_index", Value::Float(n)),
                ("minimum_shear_rate", Value::Float(rate / number)),
            ]);
            fluid.insert("rheology".into(), Value::Table(rheology));
        }
        Ok(fluid)
    }
}
