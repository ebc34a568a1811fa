//! A creeping sphere towed through a Bingham fluid in an unbounded stream: the `towed` kind
//! with `unbounded = true` and `bingham` = Bi = $\tau_y d/(\mu_p U)$ at Re = 0.01, run at the
//! stability step limit to the kind's steady drag. Two figures (`../shared/reference/
//! VALIDATION.md` §4, Beris, Tsamopoulos, Armstrong & Brown 1985, JFM 158, 219):
//!
//! $$X = \frac{F}{3\pi\mu_p d U} \ge 1 + \frac{C_p}{12}\,\mathrm{Bi} = 1 + 1.1655\,\mathrm{Bi},
//!   \qquad C_p = \lim_{\mathrm{Bi}\to\infty}\frac{F}{\pi R^2\tau_y} = \lim \frac{12 X}{\mathrm{Bi}}
//!   = 13.99.$$
//!
//! The bound is rigorous for the exact Bingham law (the dissipation of the true flow is no
//! smaller than the viscous and the plastic minima on their own); a regularised law may sit
//! below it by its regularisation error, so the case allows 2 %. The plastic drag is
//! extrapolated from Bi = 10, 100 and 1000 through $X = a\,\mathrm{Bi} + b\,\mathrm{Bi}^{1/2} + c$
//! (the yielded layer at the sphere thins like $\mathrm{Bi}^{-1/2}$, Oldroyd's plastic boundary
//! layer), $C_p = 12a$. The far field is 10 d at Bi = 1 (the envelope reaches 1.4 d from the
//! centre) and 6 d above it.

use super::unbounded_sphere::{
    at_the_stability_limit, describe, observed_order, UnboundedDrag, UnboundedSphere,
};
use super::Outcome;
use nalgebra::{Matrix3, Vector3};
use std::time::Instant;

/// Beris et al.'s plastic drag $F/(\pi R^2 \tau_y)$ at the critical yield number.
pub const PLASTIC_DRAG: f64 = 13.99;
/// What the bound allows a regularised law below it.
pub const BOUND_ALLOWANCE: f64 = 0.98;
/// The creeping Reynolds number of the runs.
pub const CREEPING_REYNOLDS: f64 = 0.01;

/// The plastic drag $12a$ of $X = a\,\mathrm{Bi} + b\,\mathrm{Bi}^{1/2} + c$ through three
/// points (NaN when they do not determine it).
pub fn extrapolated_plastic_drag(bingham: [f64; 3], x: [f64; 3]) -> f64 {
    let rows = Matrix3::from_fn(|i, j| match j {
        0 => bingham[i],
        1 => bingham[i].sqrt(),
        _ => 1.0,
    });
    match rows.try_inverse() {
        Some(inverse) => 12.0 * (inverse * Vector3::from(x))[0],
        None => f64::NAN,
    }
}

/// The far field of the run at `bingham` [d]: the envelope reaches 1.4 d from the centre at
/// Bi = 1, less above it.
fn far_field(bingham: f64) -> f64 {
    if bingham < 10.0 {
        10.0
    } else {
        6.0
    }
}

/// One run at `bingham` and `cells_per_diameter`, to the kind's steady drag at the stability
/// step limit, and its line of figures.
fn run_at(bingham: f64, cells_per_diameter: usize) -> (UnboundedDrag, String) {
    let run = at_the_stability_limit(UnboundedSphere {
        bingham,
        ..UnboundedSphere::new(CREEPING_REYNOLDS, cells_per_diameter, far_field(bingham))
    });
    let drag = run.run();
    let line = format!(
        "{} (12X/Bi = {:.3})",
        describe(&run, &drag),
        12.0 * drag.stokes_ratio / bingham
    );
    (drag, line)
}

/// The Bingham numbers the plastic drag is extrapolated from.
pub const LARGE_BINGHAM: [f64; 3] = [10.0, 100.0, 1000.0];

/// The plastic drag extrapolated from [`LARGE_BINGHAM`] at `cells_per_diameter`, whether every
/// run was steady, and the runs' lines.
fn plastic_drag_at(cells_per_diameter: usize) -> (f64, bool, Vec<String>) {
    let runs = LARGE_BINGHAM.map(|bingham| run_at(bingham, cells_per_diameter));
    let plastic =
        extrapolated_plastic_drag(LARGE_BINGHAM, runs.each_ref().map(|(d, _)| d.stokes_ratio));
    let steady = runs.iter().all(|(d, _)| d.steady);
    (
        plastic,
        steady,
        runs.into_iter().map(|(_, line)| line).collect(),
    )
}

/// `bingham_unbounded_bound`: X at Bi 1, 10, 100 and 1000 no lower than
/// 0.98 (1 + 1.1655 Bi), and the plastic drag extrapolated from the three largest within 5 %
/// of 13.99, at `cells_per_diameter`.
pub fn bingham_unbounded_bound(cells_per_diameter: usize) -> Outcome {
    let clock = Instant::now();
    let mut detail = Vec::new();
    let mut bound_holds = true;
    let mut all_steady = true;
    let mut large = Vec::new();
    for bingham in [1.0, 10.0, 100.0, 1000.0] {
        let (drag, line) = run_at(bingham, cells_per_diameter);
        let bound = 1.0 + PLASTIC_DRAG / 12.0 * bingham;
        bound_holds &= drag.stokes_ratio >= BOUND_ALLOWANCE * bound;
        all_steady &= drag.steady;
        detail.push(format!("{line}, bound {bound:.4}"));
        if bingham >= 10.0 {
            large.push(drag.stokes_ratio);
        }
    }
    let plastic = extrapolated_plastic_drag(LARGE_BINGHAM, [large[0], large[1], large[2]]);
    let error = (plastic / PLASTIC_DRAG - 1.0).abs();
    Outcome {
        name: "bingham_unbounded_bound".into(),
        quantity: format!(
            "plastic drag F/(πR²τ_y) extrapolated from Bi 10, 100, 1000 at d/h {cells_per_diameter} (relative error)"
        ),
        measured: plastic,
        reference: PLASTIC_DRAG,
        error,
        criterion: "X ≥ 0.98 (1 + 1.1655 Bi) at every Bi; plastic drag within 5 %; steady".into(),
        passed: bound_holds && error <= 0.05 && all_steady,
        source: "Beris, Tsamopoulos, Armstrong & Brown 1985, JFM 158, 219 (VALIDATION.md §4)"
            .into(),
        detail: format!(
            "Papanastasiou, M = m U/d = 1000, Re {CREEPING_REYNOLDS}, stability step limit; {}",
            detail.join("; ")
        ),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// The resolutions of [`bingham_plastic_drag_resolution`], in cells per diameter.
pub const RESOLUTIONS: [usize; 3] = [8, 16, 32];

/// The limit $C_\infty$ of $C(n) = C_\infty + A n^{-p}$ through `values` at [`RESOLUTIONS`],
/// with $p$ the observed order: $C_\infty = C_3 - (C_2 - C_3)/(2^p - 1)$ (the resolutions
/// double). Both NaN where the differences change sign.
pub fn richardson_limit(values: [f64; 3]) -> (f64, f64) {
    let order = observed_order(RESOLUTIONS.map(|n| n as f64), values);
    let limit = values[2] - (values[1] - values[2]) / (2f64.powf(order) - 1.0);
    (order, limit)
}

/// `bingham_plastic_drag_resolution`: the plastic drag extrapolated from Bi 10, 100 and 1000 at
/// 8, 16 and 32 cells per diameter, the observed order of its convergence, and its limit as
/// $h \to 0$ within 5 % of 13.99. At a fixed resolution the plastic drag is high by a first-order
/// error: the velocity's jump at the surface, a slip layer of zero thickness in the plastic
/// limit, is spread over the markers' kernels, which in effect enlarges the sphere.
pub fn bingham_plastic_drag_resolution() -> Outcome {
    let clock = Instant::now();
    let mut detail = Vec::new();
    let mut all_steady = true;
    let mut plastic = [0.0; 3];
    for (value, n) in plastic.iter_mut().zip(RESOLUTIONS) {
        let (drag, steady, lines) = plastic_drag_at(n);
        *value = drag;
        all_steady &= steady;
        detail.push(format!(
            "d/h {n}: plastic drag {drag:.3} ({:+.1} %; {})",
            100.0 * (drag / PLASTIC_DRAG - 1.0),
            lines.join("; ")
        ));
    }
    let (order, limit) = richardson_limit(plastic);
    let error = (limit / PLASTIC_DRAG - 1.0).abs();
    Outcome {
        name: "bingham_plastic_drag_resolution".into(),
        quantity: "plastic drag F/(πR²τ_y), extrapolated in Bi at d/h 8, 16, 32 and then to h → 0 with its observed order (relative error)".into(),
        measured: limit,
        reference: PLASTIC_DRAG,
        error,
        criterion: "the limit within 5 %; the order observed (the three figures converge monotonically); steady".into(),
        passed: error <= 0.05 && order.is_finite() && all_steady,
        source: "Beris, Tsamopoulos, Armstrong & Brown 1985, JFM 158, 219 (VALIDATION.md §4)"
            .into(),
        detail: format!(
            "Papanastasiou, M = m U/d = 1000, Re {CREEPING_REYNOLDS}, stability step limit; observed order {order:.3}; {}",
            detail.join("; ")
        ),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// `bingham_unbounded_bound` at 8 cells per diameter.
pub fn bingham_unbounded_bound_dh8() -> Outcome {
    bingham_unbounded_bound(8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extrapolation_recovers_the_plastic_drag_of_its_model() {
        let x = [10.0f64, 100.0, 1000.0].map(|bi| 1.2 * bi + 3.0 * bi.sqrt() + 0.5);
        let plastic = extrapolated_plastic_drag([10.0, 100.0, 1000.0], x);
        assert!((plastic - 14.4).abs() < 1e-9, "{plastic}");
    }

    #[test]
    fn the_richardson_limit_recovers_the_limit_and_order_of_its_model() {
        let values = RESOLUTIONS.map(|n| 14.0 + 50.0 * (n as f64).powf(-0.9));
        let (order, limit) = richardson_limit(values);
        assert!((order - 0.9).abs() < 1e-6, "{order}");
        assert!((limit - 14.0).abs() < 1e-6, "{limit}");
    }
}
