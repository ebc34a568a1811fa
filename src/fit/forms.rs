//! The built-in drag laws, each reducing to the one before it:
//!
//! * `newtonian`: $C_d = \dfrac{24}{\mathrm{Re}}\left(1 + a\,\mathrm{Re}^b\right)$
//!   (Schiller–Naumann's form; $a = 0.15$, $b = 0.687$ published);
//! * `creeping-yield`: $C_d = \dfrac{24}{\mathrm{Re}_{PL}} X$,
//!   $X(\mathrm{Bi}, n) = e^{k(1-n)} + a\,\mathrm{Bi} + c\,\mathrm{Bi}^b$, $0 < b < 1$: the
//!   power-law correction $e^{k(1-n)}$ (1 for a Newtonian fluid), the plastic drag whose large-Bi
//!   asymptote $a\,\mathrm{Bi}$ is a static drag $3\pi d^2\tau_y a$, so that the law holds a
//!   sphere beyond $Y_c = 1/(18a)$ (Beris et al.: $a = 1.166$, $Y_c = 0.0477$), and the
//!   sub-linear $c\,\mathrm{Bi}^b$ between the two limits;
//! * `inertial-hb`: $C_d = \dfrac{24}{\mathrm{Re}_{PL}} X(\mathrm{Bi}, n)
//!   \left(1 + e\,{\mathrm{Re}^*}^f\right)$, which is `creeping-yield` as
//!   $\mathrm{Re}^* \to 0$ and `newtonian` (with $a = e$, $b = f$) as $\tau_y \to 0$, $n \to 1$
//!   ($\mathrm{Bi} \to 0$, $\mathrm{Re}^* \to \mathrm{Re}$). Inertia enters through
//!   $\mathrm{Re}^* = \mathrm{Re}_{PL}/(1 + \mathrm{Bi})$, so the yield stress damps it.

use super::drag_law::DragLaw;
use super::fluid::Groups;
use super::model::{Domain, DragModel, Parameter};

struct Newtonian;

impl DragLaw for Newtonian {
    fn drag_coefficient(&self, g: &Groups, theta: &[f64]) -> f64 {
        let [a, b] = [theta[0], theta[1]];
        24.0 / g.re * (1.0 + a * g.re.powf(b))
    }
}

/// $X(\mathrm{Bi}, n)$ of `creeping-yield` with $\theta = (k, a, c, b)$.
fn plastic_correction(g: &Groups, theta: &[f64]) -> f64 {
    let [k, a, c, b] = [theta[0], theta[1], theta[2], theta[3]];
    (k * (1.0 - g.n)).exp() + a * g.bi + c * g.bi.powf(b)
}

struct CreepingYield;

impl DragLaw for CreepingYield {
    fn drag_coefficient(&self, g: &Groups, theta: &[f64]) -> f64 {
        24.0 / g.re * plastic_correction(g, theta)
    }
}

struct InertialHb;

impl DragLaw for InertialHb {
    fn drag_coefficient(&self, g: &Groups, theta: &[f64]) -> f64 {
        let [e, f] = [theta[4], theta[5]];
        24.0 / g.re * plastic_correction(g, theta) * (1.0 + e * g.re_star.powf(f))
    }
}

fn creeping_parameters() -> Vec<Parameter> {
    vec![
        Parameter::new("k", 0.3, -5.0, 5.0),
        Parameter::new("a", 1.166, 1e-3, 100.0),
        Parameter::new("c", 1.0, 0.0, 100.0),
        Parameter::new("b", 0.5, 0.05, 0.95),
    ]
}

/// The built-in drag laws' names.
pub const NAMES: [&str; 3] = ["newtonian", "creeping-yield", "inertial-hb"];

/// The built-in drag law `name`.
pub fn builtin(name: &str) -> Option<DragModel> {
    let model = match name {
        "newtonian" => DragModel {
            name: name.into(),
            formula: "Cd = 24/Re (1 + a Re^b)".into(),
            parameters: vec![
                Parameter::new("a", 0.15, 0.0, 10.0),
                Parameter::new("b", 0.687, 0.1, 1.5),
            ],
            domain: Domain::NewtonianSpheres,
            law: Box::new(Newtonian),
        },
        "creeping-yield" => DragModel {
            name: name.into(),
            formula: "Cd = 24 X/Re_PL, X = exp(k (1 - n)) + a Bi + c Bi^b".into(),
            parameters: creeping_parameters(),
            domain: Domain::Spheres,
            law: Box::new(CreepingYield),
        },
        "inertial-hb" => {
            let mut parameters = creeping_parameters();
            parameters.push(Parameter::new("e", 0.15, 0.0, 10.0));
            parameters.push(Parameter::new("f", 0.687, 0.1, 1.5));
            DragModel {
                name: name.into(),
                formula: "Cd = 24 X/Re_PL (1 + e Re*^f), X = exp(k (1 - n)) + a Bi + c Bi^b".into(),
                parameters,
                domain: Domain::Spheres,
                law: Box::new(InertialHb),
            }
        }
        _ => return None,
    };
    Some(model)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fit::fluid::Fluid;

    #[test]
    fn inertial_hb_reduces_to_the_newtonian_form_without_a_yield_stress() {
        let fluid = Fluid {
            density: 1000.0,
            yield_stress: 0.0,
            consistency: 0.01,
            flow_index: 1.0,
        };
        let g = fluid.groups(0.1, 0.01, 0.0, 0.0);
        let hb = InertialHb.drag_coefficient(&g, &[0.7, 2.0, 3.0, 0.5, 0.2, 0.6]);
        let newtonian = Newtonian.drag_coefficient(&g, &[0.2, 0.6]);
        assert!((hb / newtonian - 1.0).abs() < 1e-14);
    }

    #[test]
    fn the_creeping_law_predicts_arrest_beyond_one_over_eighteen_a() {
        // Static drag 3π d² τ_y a against the weight (π/6) Δρ g d³: Y_c = 1/(18 a).
        use crate::fit::drag_law::{balance, Balance, Sphere};
        let a = 1.166;
        let theta = [0.3, a, 1.0, 0.5];
        let (d, delta_rho, g) = (0.01f64, 1000.0, 9.81);
        let weight = std::f64::consts::PI / 6.0 * delta_rho * g * d.powi(3);
        let arrested = |y: f64| {
            let sphere = Sphere {
                fluid: Fluid {
                    density: 1000.0,
                    yield_stress: y * delta_rho * g * d,
                    consistency: 0.1,
                    flow_index: 0.6,
                },
                diameter: d,
                yield_number: y,
                volume_fraction: 0.0,
            };
            matches!(
                balance(&CreepingYield, &theta, &sphere, weight),
                Balance::Arrested { .. }
            )
        };
        let critical = 1.0 / (18.0 * a);
        assert!(arrested(1.001 * critical) && !arrested(0.999 * critical));
    }
}
