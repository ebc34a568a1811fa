//! A sphere held in an unbounded stream: the `towed` kind with `unbounded = true`
//! (`cases::unbounded`), run as `settle run` runs it to the kind's steady drag, to a relative
//! spread of $10^{-4}$ over the window in CFL steps, or of the kind's $10^{-3}$ at the stability
//! step limit (`fluid::time_step`; at most [`STABILITY_STEPS`] steps), where a held sphere's
//! drag creeps on by about 0.2 % after it (docs/VALIDATION.md, "The stability path's tail").
//! Two figures (`../shared/reference/VALIDATION.md` §3):
//!
//! $$X = \frac{F}{3\pi\mu d U} \to 1 + \tfrac{3}{16}\mathrm{Re}\ \ (\text{Oseen, } \mathrm{Re} \ll 1),
//!   \qquad C_d = \frac{F}{\tfrac12\rho U^2\,\tfrac\pi4 d^2}\ \text{against Clift, Grace \& Weber}.$$
//!
//! In creeping flow the far field at $L$ confines the sphere by $O(d/L)$, so the Oseen case
//! reports its figure at 25, 50 and 100 d. It runs at the stability step limit: in CFL steps
//! the far field's viscous relaxation, $\sim L^2/\nu$, would take $10^4$–$10^5$ steps.

use super::{clift_grace_weber, Outcome};
use crate::cases::Kind;
use crate::config::{Case, Input, StopControl, STEP_LIMIT_CFL, STEP_LIMIT_STABILITY};
use crate::observe::flow_law;
use crate::run::{Monitor, TerminalStatus};
use crate::simulation::Simulation;
use std::f64::consts::PI;
use std::time::Instant;

/// The steady tolerance of the verification runs in CFL steps.
pub const STEADY_TOLERANCE: f64 = 1e-4;
/// The kind's steady tolerance, of the runs at the stability step limit.
pub const KIND_TOLERANCE: f64 = 1e-3;
/// The most steps of a run at the stability step limit (Clift–Grace–Weber at Re 100, d/h 16,
/// took 1 328).
pub const STABILITY_STEPS: u64 = 2000;

/// One unbounded held-sphere run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnboundedSphere {
    pub reynolds: f64,
    /// Bi = τ_y d/(μ_p U) of a Bingham fluid (0: Newtonian), the kind's regularisation.
    pub bingham: f64,
    pub cells_per_diameter: usize,
    /// Distance from the sphere's centre to every face [d].
    pub far_field: f64,
    /// Edge of the uniform core [d].
    pub core: f64,
    /// `towed.step_limit`: the stability step limit, or the CFL step.
    pub stability: bool,
    /// The relative spread of the drag over the window that counts as steady.
    pub tolerance: f64,
}

/// What one run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct UnboundedDrag {
    /// The steady drag [N] (the window mean), or the last one when not steady.
    pub drag: f64,
    /// $F/(3\pi\mu d U)$ ($\mu_p$ for a Bingham fluid).
    pub stokes_ratio: f64,
    /// $C_d$.
    pub drag_coefficient: f64,
    pub steady: bool,
    pub steps: u64,
    pub cells: usize,
    /// Simulated time in $d/U$.
    pub time: f64,
    /// Wall time [s].
    pub seconds: f64,
}

impl UnboundedSphere {
    /// An unbounded sphere at the kind's defaults (2 d core, CFL steps).
    pub fn new(reynolds: f64, cells_per_diameter: usize, far_field: f64) -> Self {
        UnboundedSphere {
            reynolds,
            bingham: 0.0,
            cells_per_diameter,
            far_field,
            core: 2.0,
            stability: false,
            tolerance: STEADY_TOLERANCE,
        }
    }

    /// The case file text (the kind's reference scales: d = 10 mm, ρ = 1000 kg/m³, U = 0.1 m/s).
    pub fn case_toml(&self) -> String {
        format!(
            "kind = \"towed\"\n[towed]\nreynolds = {}\nbingham = {}\nunbounded = true\ncells_per_diameter = {}\nfar_field = {}\ncore = {}\nstep_limit = \"{}\"\n[terminal]\ntolerance = {:e}\n",
            self.reynolds,
            self.bingham,
            self.cells_per_diameter,
            self.far_field,
            self.core,
            if self.stability {
                STEP_LIMIT_STABILITY
            } else {
                STEP_LIMIT_CFL
            },
            self.tolerance
        )
    }

    /// The resolved case.
    pub fn case(&self) -> Case {
        let Input::Coupled(mut case) =
            Input::from_toml(&self.case_toml(), "unbounded_sphere").expect("a valid case")
        else {
            panic!("a towed case is coupled");
        };
        if self.stability {
            case.time.stop = StopControl::Steps(STABILITY_STEPS);
        }
        *case
    }

    /// Runs the case to its steady drag (or its step budget).
    pub fn run(&self) -> UnboundedDrag {
        let clock = Instant::now();
        let case = self.case();
        let (cfl, dt_max) = case.time.step.cfl().expect("a flow-bound step");
        let limit = case.step_limit();
        let mut sim = Simulation::new(&case);
        let mut monitor = Monitor::new(&case, Kind::Towed);
        let mut steady = false;
        let more = |sim: &Simulation| match case.time.stop {
            StopControl::Steps(n) => sim.state.step < n,
            StopControl::EndTime(t) => sim.state.time < t * (1.0 - 1e-12),
        };
        while more(&sim) && !steady {
            let mut dt = sim
                .time_step(cfl, limit, dt_max)
                .expect("the stream bounds the step");
            if let StopControl::EndTime(t) = case.time.stop {
                dt = dt.min(t - sim.state.time);
            }
            sim.step(dt);
            steady = monitor.observe(&case, &sim);
        }
        let terminal = monitor.terminal(&case);
        let p = &case.particles[0];
        let mu = flow_law(&case.fluid.rheology)
            .expect("a power-law form")
            .consistency;
        let u = terminal.velocity;
        UnboundedDrag {
            drag: terminal.drag,
            stokes_ratio: terminal.drag / (3.0 * PI * mu * p.diameter * u),
            drag_coefficient: terminal.drag
                / (0.5 * case.fluid.density * u * u * PI / 4.0 * p.diameter * p.diameter),
            steady: terminal.status == TerminalStatus::Steady,
            steps: sim.state.step,
            cells: case.grid.cell_count(),
            time: sim.state.time * u / p.diameter,
            seconds: clock.elapsed().as_secs_f64(),
        }
    }
}

/// `run` at the stability step limit, to the kind's steady tolerance.
pub(super) fn at_the_stability_limit(run: UnboundedSphere) -> UnboundedSphere {
    UnboundedSphere {
        stability: true,
        tolerance: KIND_TOLERANCE,
        ..run
    }
}

/// One line of figures for a run.
pub(super) fn describe(run: &UnboundedSphere, drag: &UnboundedDrag) -> String {
    format!(
        "Re {}{} d/h {} far field {} d{}: X = {:.5}, C_d = {:.5}, {} cells, {} steps to t = {:.1} d/U{}, {:.0} s",
        run.reynolds,
        if run.bingham > 0.0 {
            format!(" Bi {}", run.bingham)
        } else {
            String::new()
        },
        run.cells_per_diameter,
        run.far_field,
        if run.stability { " (stability step)" } else { "" },
        drag.stokes_ratio,
        drag.drag_coefficient,
        drag.cells,
        drag.steps,
        drag.time,
        if drag.steady { "" } else { " (not steady)" },
        drag.seconds
    )
}

/// `oseen_unbounded_re01`: the creeping sphere towed at Re 0.1, d/h = 16, far field at 25, 50
/// and 100 d: X at 100 d within 1 % of Oseen's $1 + 3\mathrm{Re}/16$.
pub fn oseen_unbounded_re01() -> Outcome {
    let clock = Instant::now();
    let reynolds = 0.1;
    let oseen = 1.0 + 3.0 * reynolds / 16.0;
    let mut detail = Vec::new();
    let mut last = f64::NAN;
    let mut all_steady = true;
    for far_field in [25.0, 50.0, 100.0] {
        let run = UnboundedSphere {
            stability: true,
            ..UnboundedSphere::new(reynolds, 16, far_field)
        };
        let drag = run.run();
        all_steady &= drag.steady;
        detail.push(format!(
            "{} ({:+.2} %)",
            describe(&run, &drag),
            100.0 * (drag.stokes_ratio / oseen - 1.0)
        ));
        last = drag.stokes_ratio;
    }
    let error = (last / oseen - 1.0).abs();
    Outcome {
        name: "oseen_unbounded_re01".into(),
        quantity: "X = F/(3πμdU) at the far field 100 d (relative error)".into(),
        measured: last,
        reference: oseen,
        error,
        criterion: "|X/(1 + 3Re/16) − 1| ≤ 0.01, steady".into(),
        passed: error <= 0.01 && all_steady,
        source: "Oseen 1910; VALIDATION.md §3".into(),
        detail: detail.join("; "),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// `clift_grace_weber_unbounded`: $C_d$ at Re 1, 10, 20 and 100, d/h = 16, far field 25 d, at
/// the stability step limit, each within 1.5 % of Clift, Grace & Weber.
pub fn clift_grace_weber_unbounded() -> Outcome {
    let clock = Instant::now();
    let mut detail = Vec::new();
    let mut worst: f64 = 0.0;
    let mut all_steady = true;
    for reynolds in [1.0, 10.0, 20.0, 100.0] {
        let run = at_the_stability_limit(UnboundedSphere::new(reynolds, 16, 25.0));
        let drag = run.run();
        let error = drag.drag_coefficient / clift_grace_weber(reynolds) - 1.0;
        worst = worst.max(error.abs());
        all_steady &= drag.steady;
        detail.push(format!(
            "{} ({:+.2} %)",
            describe(&run, &drag),
            100.0 * error
        ));
    }
    Outcome {
        name: "clift_grace_weber_unbounded".into(),
        quantity: "largest |C_d/C_d,CGW − 1| over Re 1, 10, 20, 100".into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: "≤ 0.015, steady".into(),
        passed: worst <= 0.015 && all_steady,
        source: "Clift, Grace & Weber 1978, Bubbles, Drops and Particles (VALIDATION.md §3)".into(),
        detail: detail.join("; "),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// `unbounded_sphere_resolution`: $C_d$ at Re 10, far field 25 d, at 12, 16 and 24 cells per
/// diameter at the stability step limit, and the observed order of its convergence,
/// $p = \log_{r}\big((C_{12} - C_{16})/(C_{16} - C_{24})\big)$ with $r$ from the spacings'
/// ratios (the Richardson form for $h_1/h_2 = 4/3$, $h_2/h_3 = 3/2$, solved for $p$); passes at
/// $p \ge 1$ (the immersed boundary's interface is first order at worst).
pub fn unbounded_sphere_resolution() -> Outcome {
    let clock = Instant::now();
    let reynolds = 10.0;
    let reference = clift_grace_weber(reynolds);
    let run_at = |n: usize| at_the_stability_limit(UnboundedSphere::new(reynolds, n, 25.0));
    let runs: Vec<(usize, UnboundedDrag)> =
        [12, 16, 24].iter().map(|&n| (n, run_at(n).run())).collect();
    let c: Vec<f64> = runs.iter().map(|(_, d)| d.drag_coefficient).collect();
    let order = observed_order([12.0, 16.0, 24.0], [c[0], c[1], c[2]]);
    let detail: Vec<String> = runs
        .iter()
        .map(|(n, d)| {
            format!(
                "{} ({:+.2} %)",
                describe(&run_at(*n), d),
                100.0 * (d.drag_coefficient / reference - 1.0)
            )
        })
        .collect();
    let all_steady = runs.iter().all(|(_, d)| d.steady);
    Outcome {
        name: "unbounded_sphere_resolution".into(),
        quantity: "observed order of C_d over d/h = 12, 16, 24 (Re 10)".into(),
        measured: order,
        reference: 1.0,
        error: (order - 1.0).max(0.0),
        criterion: "p ≥ 1, steady".into(),
        passed: order >= 1.0 && all_steady,
        source: "Clift, Grace & Weber 1978 (VALIDATION.md §3); resolution study".into(),
        detail: detail.join("; "),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

/// The order $p$ for which $C(n) = C_\infty + A n^{-p}$ passes through three results at
/// `cells` per diameter (bisection on $p \in [0.1, 6]$; NaN when the differences change sign).
pub fn observed_order(cells: [f64; 3], values: [f64; 3]) -> f64 {
    let ratio = (values[0] - values[1]) / (values[1] - values[2]);
    if ratio.is_nan() || ratio <= 0.0 {
        return f64::NAN;
    }
    // (n0^-p - n1^-p)/(n1^-p - n2^-p) = ratio, increasing in p.
    let model = |p: f64| {
        let [a, b, c] = cells.map(|n| n.powf(-p));
        (a - b) / (b - c)
    };
    let (mut lo, mut hi) = (0.1, 6.0);
    if ratio < model(lo) || ratio > model(hi) {
        return f64::NAN;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if model(mid) < ratio {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_observed_order_recovers_a_power_law() {
        for p in [1.0, 1.5, 2.0] {
            let values = [12.0f64, 16.0, 24.0].map(|n| 2.7 + 3.0 * n.powf(-p));
            let order = observed_order([12.0, 16.0, 24.0], values);
            assert!((order - p).abs() < 1e-9, "p = {p}: {order}");
        }
    }
}
