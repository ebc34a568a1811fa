//! A drag law $C_d(\mathrm{Re}_{PL}, \mathrm{Re}^*, \mathrm{Bi}, n, Y, \varphi; \theta)$ and the
//! terminal velocity it predicts. A sphere settles at the speed $U$ where the drag balances the
//! weight $W$ it carries (the dataset's `drag` column),
//!
//! $$ F(U) = C_d\big(\text{groups}(U)\big)\,\tfrac12 \rho_f U^2 \frac{\pi d^2}{4} = W, $$
//!
//! solved for $s = \ln U$ by the Illinois false-position method inside a bracket. The law holds
//! the sphere when its drag at vanishing speed already exceeds the weight,
//! $F(U \to 0^+) \ge W$ (a finite static drag $3\pi d^2 \tau_y X_\infty$ is what a yield-stress
//! law predicts arrest with); the static margin $\ln(F(0^+)/W)$ says by how much.

use super::fluid::{drag, Fluid, Groups};

/// A drag coefficient as a function of the groups and the law's parameters.
pub trait DragLaw: Sync {
    /// $C_d$ at `groups` with the parameters `theta` (empty for a published correlation).
    fn drag_coefficient(&self, groups: &Groups, theta: &[f64]) -> f64;
}

/// A sphere in its fluid: what the groups need besides its speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub fluid: Fluid,
    /// $d$ [m].
    pub diameter: f64,
    /// $Y$ (0 when not a settling sphere).
    pub yield_number: f64,
    /// $\varphi$.
    pub volume_fraction: f64,
}

/// What a drag law predicts for a sphere carrying a weight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Balance {
    /// It settles at `velocity` [m/s]; `static_margin` = $\ln(F(0^+)/W) < 0$.
    Settles { velocity: f64, static_margin: f64 },
    /// It is held: `static_margin` = $\ln(F(0^+)/W) \ge 0$.
    Arrested { static_margin: f64 },
    /// The law's drag never reaches the weight (or is not a number) at any speed tried.
    Unbalanced,
}

/// The lowest speed tried, relative to the inertial scale $\sqrt{W/(\rho_f d^2)}$: the drag there
/// stands for $F(0^+)$ (a power-law term $(U/d)^n$ has fallen by $10^{-12 n}$).
const LOWEST_SPEED: f64 = 1e-12;
/// Bracket expansions upwards, by a decade each, before the law is called unbalanced.
const EXPANSIONS: usize = 40;

/// The drag [N] of `law` on `sphere` at speed `u` [m/s].
pub fn drag_at(law: &dyn DragLaw, theta: &[f64], sphere: &Sphere, u: f64) -> f64 {
    let groups = sphere.fluid.groups(
        u,
        sphere.diameter,
        sphere.yield_number,
        sphere.volume_fraction,
    );
    drag(
        law.drag_coefficient(&groups, theta),
        sphere.fluid.density,
        u,
        sphere.diameter,
    )
}

/// The terminal state `law` predicts for `sphere` carrying `weight` [N].
pub fn balance(law: &dyn DragLaw, theta: &[f64], sphere: &Sphere, weight: f64) -> Balance {
    let scale = (weight / (sphere.fluid.density * sphere.diameter * sphere.diameter)).sqrt();
    let excess = |s: f64| (drag_at(law, theta, sphere, s.exp()) / weight).ln();
    let mut low = (scale * LOWEST_SPEED).ln();
    let mut at_low = excess(low);
    if at_low.is_nan() {
        return Balance::Unbalanced;
    }
    if at_low >= 0.0 {
        return Balance::Arrested {
            static_margin: at_low,
        };
    }
    let static_margin = at_low;
    let mut high = scale.ln();
    let mut at_high = excess(high);
    for _ in 0..EXPANSIONS {
        if at_high.is_nan() || at_high >= 0.0 {
            break;
        }
        high += std::f64::consts::LN_10;
        at_high = excess(high);
    }
    if at_high.is_nan() || at_high < 0.0 {
        return Balance::Unbalanced;
    }
    // Illinois: false position, halving the retained end's value when it is kept twice.
    let mut kept = 0i8;
    let mut root = high;
    for _ in 0..200 {
        let s = (low * at_high - high * at_low) / (at_high - at_low);
        let at_s = excess(s);
        if at_s.is_nan() {
            return Balance::Unbalanced;
        }
        root = s;
        if at_s.abs() < 1e-14 || high - low < 1e-14 {
            break;
        }
        if at_s < 0.0 {
            low = s;
            at_low = at_s;
            if kept == 1 {
                at_high *= 0.5;
            }
            kept = 1;
        } else {
            high = s;
            at_high = at_s;
            if kept == -1 {
                at_low *= 0.5;
            }
            kept = -1;
        }
    }
    Balance::Settles {
        velocity: root.exp(),
        static_margin,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    struct Stokes;
    impl DragLaw for Stokes {
        fn drag_coefficient(&self, g: &Groups, _: &[f64]) -> f64 {
            24.0 / g.re
        }
    }

    /// $C_d = 24/\mathrm{Re}^*$: static drag $3\pi d^2\tau_y$.
    struct Additive;
    impl DragLaw for Additive {
        fn drag_coefficient(&self, g: &Groups, _: &[f64]) -> f64 {
            24.0 / g.re_star
        }
    }

    fn sphere(yield_stress: f64) -> Sphere {
        Sphere {
            fluid: Fluid {
                density: 1000.0,
                yield_stress,
                consistency: 0.5,
                flow_index: 1.0,
            },
            diameter: 0.01,
            yield_number: 0.0,
            volume_fraction: 0.0,
        }
    }

    #[test]
    fn a_stokes_sphere_settles_at_the_stokes_velocity() {
        let s = sphere(0.0);
        let weight = 1000.0 * 9.81 * PI * 1e-6 / 6.0;
        let expected = weight / (3.0 * PI * 0.5 * 0.01);
        match balance(&Stokes, &[], &s, weight) {
            Balance::Settles { velocity, .. } => {
                assert!(
                    (velocity / expected - 1.0).abs() < 1e-12,
                    "{velocity} {expected}"
                )
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn the_additive_law_holds_a_sphere_whose_weight_its_static_drag_exceeds() {
        // Static drag 3π d² τ_y against the weight: held when τ_y > W/(3π d²).
        let weight = 1000.0 * 9.81 * PI * 1e-6 / 6.0;
        let critical = weight / (3.0 * PI * 1e-4);
        assert!(matches!(
            balance(&Additive, &[], &sphere(1.01 * critical), weight),
            Balance::Arrested { static_margin } if static_margin > 0.0
        ));
        match balance(&Additive, &[], &sphere(0.5 * critical), weight) {
            // F = 3π d² τ_y + 3π μ d U = W.
            Balance::Settles { velocity, .. } => {
                let expected = 0.5 * weight / (3.0 * PI * 0.5 * 0.01);
                assert!((velocity / expected - 1.0).abs() < 1e-10);
            }
            other => panic!("{other:?}"),
        }
    }
}
