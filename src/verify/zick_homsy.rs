//! Stokes drag of a simple-cubic array of spheres (Zick & Homsy 1982, J. Fluid Mech. 115, 13;
//! `../shared/reference/VALIDATION.md` §2).
//!
//! One fixed sphere in a periodic cube of side $L$, $\phi = \pi d^3/(6L^3)$, the fluid driven by a
//! uniform body force $f$ (which stands for a mean pressure gradient, so the force per sphere is
//! $F = \rho f L^3$). At steady creeping flow
//!
//! $$K = \frac{\rho f L^3}{6\pi\mu R\,U_s}, \qquad
//!   U_s = \frac1{L^3}\Big(\int_{L^3} u\,dV - \int_{V_p} u\,dV\Big),$$
//!
//! the superficial velocity with the (small) fictitious velocity inside the sphere removed.
//! Published: $K = 2.008, 4.292, 15.4$ at $\phi = 0.027, 0.125, 0.343$. Periodic axes take
//! power-of-two cell counts, so the sphere spans $d/h = N(6\phi/\pi)^{1/3}$ cells. Units: $L = 1$ m,
//! $\rho = 1$, $\mu = 1$, $f = 10^{-2}$ m/s² ($Re = U_s d/\nu \approx 10^{-3}$), steps of
//! $\Delta t = 2h^2/\nu$ from rest until $U_s$ changes by less than $10^{-5}$ relatively over 100 steps.

use super::Outcome;
use crate::config::Case;
use crate::ibm::inner_momentum;
use crate::simulation::Simulation;
use std::time::Instant;

/// Published $K(\phi)$.
pub const ZICK_HOMSY: [(f64, f64); 3] = [(0.027, 2.008), (0.125, 4.292), (0.343, 15.4)];

/// The measured array drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArrayDrag {
    pub k: f64,
    /// Cells per diameter.
    pub resolution: f64,
    pub steps: u64,
}

/// The viscous number $\nu\Delta t/h^2$ of the published-fraction cases.
pub const VISCOUS_NUMBER: f64 = 2.0;

/// $K$ of the array at `phi` on `cells`³ cells, in steps of `viscous_number` $h^2/\nu$.
pub fn array_drag(phi: f64, cells: usize, viscous_number: f64) -> ArrayDrag {
    let (length, force) = (1.0, 1e-2);
    let h = length / cells as f64;
    let d = length * (6.0 * phi / std::f64::consts::PI).cbrt();
    let c = 0.5 * length;
    let text = format!(
        r#"
[domain]
size = [{length}, {length}, {length}]
cells = [{cells}, {cells}, {cells}]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1.0
viscosity = 1.0
body_force = [{force}, 0.0, 0.0]
[time]
steps = 1
dt = {dt}
[solver]
divergence_tolerance = 1e-12
viscous_tolerance = 1e-10
[[particles]]
diameter = {d}
density = 1.0
position = [{c}, {c}, {c}]
motion = "fixed"
"#,
        dt = viscous_number * h * h
    );
    let case = Case::from_toml(&text, "zick_homsy").expect("a valid array case");
    let mut sim = Simulation::new(&case);
    let dt = viscous_number * h * h;
    let superficial = |sim: &Simulation| {
        let u = &sim.state.velocity[0];
        let grid = sim.grid();
        let layout = grid.face_layout(0);
        let mut total = 0.0;
        for k in 1..=cells {
            for j in 1..=cells {
                for i in layout.range[0].0..=layout.range[0].1 {
                    total += u.at(i, j, k);
                }
            }
        }
        let p = &sim.particles[0];
        let (inside, _) = inner_momentum(grid, &sim.state.velocity, &p.position, p.radius());
        (total * grid.cell_volume() - inside.x) / length.powi(3)
    };
    // The approach to the steady state is algebraic, not geometric (a slow tail of the marker
    // forces), so convergence is judged over a window: U_s changed by less than 1e-5
    // relatively over the last WINDOW steps.
    const WINDOW: usize = 100;
    let mut history: Vec<f64> = Vec::new();
    let mut steps = 0;
    while steps < 40_000 {
        sim.step(dt);
        steps += 1;
        history.push(superficial(&sim));
        let n = history.len();
        if n > WINDOW
            && (history[n - 1] - history[n - 1 - WINDOW]).abs() < 1e-5 * history[n - 1].abs()
        {
            break;
        }
    }
    let previous = *history.last().expect("at least one step");
    let k = force * length.powi(3) / (6.0 * std::f64::consts::PI * 0.5 * d * previous);
    ArrayDrag {
        k,
        resolution: d / h,
        steps,
    }
}

/// The `settle verify` case for one published fraction on `cells`³ cells, within `tolerance`.
pub fn zick_homsy_case(
    name: &str,
    phi: f64,
    reference: f64,
    cells: usize,
    tolerance: f64,
) -> Outcome {
    let clock = Instant::now();
    let drag = array_drag(phi, cells, VISCOUS_NUMBER);
    let error = (drag.k - reference) / reference;
    Outcome {
        name: name.into(),
        quantity: format!("K at φ = {phi} (relative error)"),
        measured: drag.k,
        reference,
        error: error.abs(),
        criterion: format!("|K/K_ZH − 1| ≤ {tolerance}"),
        passed: error.abs() <= tolerance,
        source: "Zick & Homsy 1982, J. Fluid Mech. 115, 13 (VALIDATION.md §2)".into(),
        detail: format!(
            "{cells}³ cells, d/h = {:.1}, {} steps, error {:+.2} %",
            drag.resolution,
            drag.steps,
            100.0 * error
        ),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// `zick_homsy_k_phi_0027`: φ = 0.027 on 64³ cells (d/h = 23.8; 32³ gives only 11.9), within 2 %.
pub fn zick_homsy_k_phi_0027() -> Outcome {
    zick_homsy_case("zick_homsy_k_phi_0027", 0.027, 2.008, 64, 0.02)
}

/// `zick_homsy_k_phi_0125`: φ = 0.125 on 32³ cells (d/h = 19.9), within 2 %.
pub fn zick_homsy_k_phi_0125() -> Outcome {
    zick_homsy_case("zick_homsy_k_phi_0125", 0.125, 4.292, 32, 0.02)
}

/// `zick_homsy_k_phi_0343`: φ = 0.343 on 32³ cells (d/h = 27.8), within 5 %.
pub fn zick_homsy_k_phi_0343() -> Outcome {
    zick_homsy_case("zick_homsy_k_phi_0343", 0.343, 15.4, 32, 0.05)
}

/// `zick_homsy_resolution`: φ = 0.125 on 16³ and 32³ cells (d/h = 9.9, 19.9); the error of K
/// must fall, and the observed order is reported.
pub fn zick_homsy_resolution() -> Outcome {
    let clock = Instant::now();
    let reference = 4.292;
    let runs: Vec<ArrayDrag> = [16, 32]
        .iter()
        .map(|&n| array_drag(0.125, n, VISCOUS_NUMBER))
        .collect();
    let errors: Vec<f64> = runs.iter().map(|r| (r.k - reference) / reference).collect();
    let order =
        (errors[0].abs() / errors[1].abs()).ln() / (runs[1].resolution / runs[0].resolution).ln();
    Outcome {
        name: "zick_homsy_resolution".into(),
        quantity: "observed order of the K error, φ = 0.125".into(),
        measured: order,
        reference: 1.0,
        error: errors[1].abs(),
        criterion: "|error| falls with d/h (order > 0.5)".into(),
        passed: errors[1].abs() < errors[0].abs() && order > 0.5,
        source: "Zick & Homsy 1982 (VALIDATION.md §2)".into(),
        detail: runs
            .iter()
            .zip(&errors)
            .map(|(r, e)| {
                format!(
                    "d/h = {:.1}: K = {:.4} ({:+.2} %)",
                    r.resolution,
                    r.k,
                    100.0 * e
                )
            })
            .collect::<Vec<_>>()
            .join("; "),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// `zick_homsy_viscous_number`: φ = 0.125 on 16³ cells (d/h = 9.9) in steps of νΔt/h² = 1, 10
/// and 100 against 2 (the published-fraction cases'): a held sphere's steady drag must not
/// depend on the step, within 0.3 % (issue 20).
pub fn zick_homsy_viscous_number() -> Outcome {
    let clock = Instant::now();
    let base = array_drag(0.125, 16, VISCOUS_NUMBER);
    let runs: Vec<(f64, ArrayDrag)> = [1.0, 10.0, 100.0]
        .iter()
        .map(|&v| (v, array_drag(0.125, 16, v)))
        .collect();
    let worst = runs
        .iter()
        .map(|(_, r)| (r.k / base.k - 1.0).abs())
        .fold(0.0, f64::max);
    Outcome {
        name: "zick_homsy_viscous_number".into(),
        quantity: "largest |K(νΔt/h²)/K(2) − 1|, φ = 0.125, 16³".into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: "≤ 3e-3".into(),
        passed: worst <= 3e-3,
        source: "Zick & Homsy 1982 (VALIDATION.md §2); the step-independence of issue 20".into(),
        detail: std::iter::once(format!(
            "νΔt/h² = 2: K = {:.4} ({} steps)",
            base.k, base.steps
        ))
        .chain(runs.iter().map(|(v, r)| {
            format!(
                "νΔt/h² = {v}: K = {:.4} ({:+.3} %, {} steps)",
                r.k,
                100.0 * (r.k / base.k - 1.0),
                r.steps
            )
        }))
        .collect::<Vec<_>>()
        .join("; "),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}
