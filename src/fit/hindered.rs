//! Hindered settling (`hindered`): a suspension at volume fraction $\varphi$ settles at
//!
//! $$ \frac{U}{U_t} = (1 - \varphi)^N, \qquad
//!    N(\mathrm{Re}_t) = \frac{N_0 + N_\infty\, a\,\mathrm{Re}_t^{3/4}}{1 + a\,\mathrm{Re}_t^{3/4}}, $$
//!
//! Richardson & Zaki's law with Rowe's (1987) interpolation between the creeping and the
//! inertial exponent ($N_0 = 4.7$, $N_\infty = 2.35$, $a = 0.175$ published). $U_t$ and
//! $\mathrm{Re}_t$ are those of one sphere settling alone in the same fluid, carrying its own
//! weight $(\rho_p - \rho_f) g \pi d^3/6$, from a reference drag law (Clift–Grace–Weber by
//! default, `--reference`); a sphere the reference law holds makes the suspension held.

use super::drag_law::{balance, Balance, Sphere};
use super::model::{Domain, Model, Parameter, Prediction};
use super::published::Correlation;
use super::rows::Row;
use std::f64::consts::PI;

pub struct Hindered {
    reference: Correlation,
    parameters: Vec<Parameter>,
    formula: String,
}

impl Hindered {
    pub fn new(reference: Correlation) -> Self {
        Hindered {
            formula: format!(
                "U/U_t = (1 - phi)^N, N = (N0 + Ninf a Re_t^0.75)/(1 + a Re_t^0.75), U_t from {}",
                reference.name
            ),
            reference,
            parameters: vec![
                Parameter::new("N0", 4.7, 1.0, 10.0),
                Parameter::new("Ninf", 2.35, 1.0, 10.0),
                Parameter::new("a", 0.175, 1e-3, 10.0),
            ],
        }
    }

    /// The lone sphere's terminal state, by the reference law.
    fn alone(&self, row: &Row) -> Option<Balance> {
        let (rho_p, g) = (row.particle_density?, row.gravity?);
        let fluid = row.sphere.fluid;
        let d = row.sphere.diameter;
        let weight = (rho_p - fluid.density).abs() * g * PI * d.powi(3) / 6.0;
        let sphere = Sphere {
            volume_fraction: 0.0,
            ..row.sphere
        };
        Some(balance(&self.reference, &[], &sphere, weight))
    }
}

impl Model for Hindered {
    fn name(&self) -> &str {
        "hindered"
    }

    fn formula(&self) -> &str {
        &self.formula
    }

    fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// Suspensions with their particle density and gravity, in fluids the reference law covers.
    fn applies_to(&self, row: &Row) -> bool {
        Domain::Suspensions.contains(row)
            && row.particle_density.is_some()
            && row.gravity.is_some()
            && (!self.reference.newtonian_only || row.sphere.fluid.is_newtonian())
    }

    fn predict(&self, row: &Row, theta: &[f64]) -> Prediction {
        let [n0, n_inf, a] = [theta[0], theta[1], theta[2]];
        let alone = self.alone(row).unwrap_or(Balance::Unbalanced);
        Prediction::Settling(match alone {
            Balance::Settles {
                velocity,
                static_margin,
            } => {
                let re = row
                    .sphere
                    .fluid
                    .groups(velocity, row.sphere.diameter, 0.0, 0.0)
                    .re;
                let blend = a * re.powf(0.75);
                let exponent = (n0 + n_inf * blend) / (1.0 + blend);
                Balance::Settles {
                    velocity: velocity * (1.0 - row.sphere.volume_fraction).powf(exponent),
                    static_margin,
                }
            }
            other => other,
        })
    }

    fn drag_law(&self) -> Option<&dyn super::drag_law::DragLaw> {
        None
    }
}
