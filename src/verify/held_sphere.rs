//! Drag of a sphere held in a uniform stream against Clift, Grace & Weber (1978)
//! (`../shared/reference/VALIDATION.md` §3):
//!
//! $$C_d = \frac{F_x}{\tfrac12\rho U_\infty^2\,\tfrac\pi4 d^2}, \qquad
//!   C_d^\text{CGW}(20) = 2.715, \quad C_d^\text{CGW}(100) = 1.087,$$
//!
//! with $Re = \rho U_\infty d/\mu$. The sphere is fixed in a periodic box $L \times W \times W$
//! ($L$ along the stream); a fringe over the last $3d$ of the box relaxes the wake back to the
//! uniform stream $U_\infty$ (`fluid::UniformStream`), and the sphere sits `upstream` diameters
//! (4 in the verify cases) downstream of the fringe's end. The lateral periodic images confine
//! the sphere as a square array of pitch $W$ would; the box-size study in `docs/VALIDATION.md` says how wide the box must be. Units
//! $d = U_\infty = \rho = 1$, $\mu = 1/Re$; the run starts impulsively from the uniform stream
//! and ends at $t = T\,d/U_\infty$, reporting $C_d$ averaged over the last $d/U_\infty$.

use super::{Curve, Outcome};
use crate::config::Case;
use crate::simulation::Simulation;
use std::f64::consts::PI;
use std::time::Instant;

/// Clift–Grace–Weber standard drag curve, $0.01 < Re \le 260$.
pub fn clift_grace_weber(re: f64) -> f64 {
    let w = re.log10();
    if re <= 20.0 {
        24.0 / re * (1.0 + 0.1315 * re.powf(0.82 - 0.05 * w))
    } else {
        24.0 / re * (1.0 + 0.1935 * re.powf(0.6305))
    }
}

/// The box and resolution of one held-sphere run, lengths in diameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldSphere {
    pub reynolds: f64,
    pub cells_per_diameter: usize,
    /// $L/d$ along the stream.
    pub length: f64,
    /// $W/d$ across it.
    pub width: f64,
    /// Distance from the fringe's end (through the periodic wrap) to the sphere's centre, $/d$.
    pub upstream: f64,
    /// $T$, the run's end in $d/U_\infty$.
    pub end_time: f64,
}

/// A measured drag.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldDrag {
    /// $C_d$ averaged over the last $d/U_\infty$.
    pub drag_coefficient: f64,
    /// Relative change of that average over the $d/U_\infty$ before it.
    pub drift: f64,
    /// $(t, C_d)$ after every step.
    pub history: Vec<(f64, f64)>,
}

impl HeldSphere {
    /// The case file text.
    pub fn case_toml(&self) -> String {
        let n = |extent: f64| (extent * self.cells_per_diameter as f64).round() as usize;
        let (length, width) = (self.length, self.width);
        format!(
            r#"
[domain]
size = [{length}, {width}, {width}]
cells = [{nx}, {ny}, {ny}]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = "periodic"
y_max = "periodic"
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1.0
viscosity = {mu}
[time]
end_time = {end}
cfl = 0.5
[stream]
velocity = [1.0, 0.0, 0.0]
fringe = [{fringe_start}, {length}]
[[particles]]
diameter = 1.0
density = 1.0
position = [{x}, {c}, {c}]
motion = "fixed"
"#,
            nx = n(length),
            ny = n(width),
            mu = 1.0 / self.reynolds,
            end = self.end_time,
            fringe_start = length - 3.0,
            c = 0.5 * width,
            x = self.upstream,
        )
    }

    /// Runs the case to its end time.
    pub fn run(&self) -> HeldDrag {
        let case = Case::from_toml(&self.case_toml(), "held_sphere").expect("a valid case");
        let mut sim = Simulation::new(&case);
        let reference_force = 0.5 * PI / 4.0;
        let mut history = Vec::new();
        while sim.state.time < self.end_time - 1e-12 {
            let dt = sim
                .cfl_time_step(0.5, None)
                .expect("the stream bounds the step")
                .min(self.end_time - sim.state.time);
            sim.step(dt);
            history.push((sim.state.time, sim.loads[0].force.x / reference_force));
        }
        let mean_over = |from: f64, to: f64| {
            let window: Vec<f64> = history
                .iter()
                .filter(|s| s.0 > from && s.0 <= to)
                .map(|s| s.1)
                .collect();
            window.iter().sum::<f64>() / window.len() as f64
        };
        let t = self.end_time;
        let last = mean_over(t - 1.0, t);
        let before = mean_over(t - 2.0, t - 1.0);
        HeldDrag {
            drag_coefficient: last,
            drift: (last - before) / last,
            history,
        }
    }

    /// The `settle verify` outcome, $C_d$ within `tolerance` of Clift–Grace–Weber.
    pub fn outcome(&self, name: &str, tolerance: f64) -> Outcome {
        let clock = Instant::now();
        let drag = self.run();
        let reference = clift_grace_weber(self.reynolds);
        let error = drag.drag_coefficient / reference - 1.0;
        Outcome {
            name: name.into(),
            quantity: "drag coefficient C_d (relative error)".into(),
            measured: drag.drag_coefficient,
            reference,
            error: error.abs(),
            criterion: format!("|C_d/C_d,CGW − 1| ≤ {tolerance}"),
            passed: error.abs() <= tolerance,
            source: "Clift, Grace & Weber 1978, Bubbles, Drops and Particles (VALIDATION.md §3)"
                .into(),
            detail: format!(
                "Re = {}, d/h = {}, box {} d × {} d × {} d, T = {} d/U, drift over the last d/U {:+.1e}, error {:+.2} %",
                self.reynolds,
                self.cells_per_diameter,
                self.length,
                self.width,
                self.width,
                self.end_time,
                drag.drift,
                100.0 * error
            ),
            seconds: clock.elapsed().as_secs_f64(),
            curve: Some(Curve {
                columns: vec!["time_d_per_u", "drag_coefficient"],
                rows: drag.history.iter().map(|&(t, c)| vec![t, c]).collect(),
            }),
        }
    }
}

/// `clift_grace_weber_re20`: $C_d$ at Re 20, d/h = 16, box 16d × 16d × 16d (at Re 20 the
/// 8d-wide box adds 0.7 %), within 3 %.
pub fn clift_grace_weber_re20() -> Outcome {
    HeldSphere {
        reynolds: 20.0,
        cells_per_diameter: 16,
        length: 16.0,
        width: 16.0,
        upstream: 4.0,
        end_time: 8.0,
    }
    .outcome("clift_grace_weber_re20", 0.03)
}

/// `clift_grace_weber_re100`: $C_d$ at Re 100, d/h = 16, box 16d × 8d × 8d, within 3 %.
pub fn clift_grace_weber_re100() -> Outcome {
    HeldSphere {
        reynolds: 100.0,
        cells_per_diameter: 16,
        length: 16.0,
        width: 8.0,
        upstream: 4.0,
        end_time: 16.0,
    }
    .outcome("clift_grace_weber_re100", 0.03)
}

/// `held_sphere_box_size`: the confinement study at d/h = 8. $C_d$ at Re 20 and 100 in boxes
/// 4d, 8d and 16d wide (16d long, the sphere 4d downstream of the fringe), 32d long (8d wide),
/// and 32d long with the sphere 8d downstream of the fringe; the 16d × 8d × 8d box with 4d must
/// be within 1 % of each larger one.
pub fn held_sphere_box_size() -> Outcome {
    let clock = Instant::now();
    let drag = |reynolds: f64, length: f64, width: f64, upstream: f64| {
        HeldSphere {
            reynolds,
            cells_per_diameter: 8,
            length,
            width,
            upstream,
            end_time: if reynolds < 50.0 { 8.0 } else { 16.0 },
        }
        .run()
        .drag_coefficient
    };
    let mut detail = Vec::new();
    let mut worst: f64 = 0.0;
    for reynolds in [20.0, 100.0] {
        let by_width: Vec<f64> = [4.0, 8.0, 16.0]
            .iter()
            .map(|&w| drag(reynolds, 16.0, w, 4.0))
            .collect();
        let long = drag(reynolds, 32.0, 8.0, 4.0);
        let far = drag(reynolds, 32.0, 8.0, 8.0);
        let base = by_width[1];
        for other in [by_width[2], long, far] {
            worst = worst.max((base / other - 1.0).abs());
        }
        detail.push(format!(
            "Re {reynolds}: C_d = {:.4}, {base:.4}, {:.4} at W = 4d, 8d, 16d; {long:.4} at L = 32d; {far:.4} at L = 32d, 8d downstream of the fringe",
            by_width[0], by_width[2]
        ));
    }
    Outcome {
        name: "held_sphere_box_size".into(),
        quantity: "largest relative change of C_d from the 16d × 8d × 8d box to a wider, a longer or a longer-upstream one".into(),
        measured: worst,
        reference: 0.0,
        error: worst,
        criterion: "≤ 0.01".into(),
        passed: worst <= 0.01,
        source: "box-size study for the Clift–Grace–Weber cases (VALIDATION.md §3)".into(),
        detail: format!("d/h = 8; {}", detail.join("; ")),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_standard_curve_matches_the_tabulated_values() {
        for (re, cd) in [(1.0, 27.16), (10.0, 4.258), (20.0, 2.715), (100.0, 1.087)] {
            assert!((clift_grace_weber(re) / cd - 1.0).abs() < 1e-3, "Re {re}");
        }
    }
}
