//! Resolved spheres moving freely (`../shared/reference/VALIDATION.md` §1).
//!
//! **ten Cate et al. 2002** (Phys. Fluids 14, 4012): a nylon sphere, $d = 15$ mm,
//! $\rho_p = 1120$ kg/m³, released from rest with its centre 127.5 mm above the bottom of a
//! closed $100 \times 100 \times 160$ mm box (gravity along the long axis, $g = 9.81$ m/s²).
//! E1: $\rho_f = 970$, $\mu = 0.373$ Pa s, measured $u_\text{max} = 0.035986$ m/s; E4:
//! $\rho_f = 960$, $\mu = 0.058$ Pa s, $u_\text{max} = 0.12224$ m/s. The box's friendly cell
//! counts are $5\cdot2^k \times 5\cdot2^k \times 8\cdot2^k$, so $d/h = 12$ (80 × 80 × 128) or 24
//! (160 × 160 × 256). The sphere lands through the lubrication correction and the Hertz
//! contact (`dem`; nylon, $E = 2.5$ GPa, $\nu = 0.4$, dry restitution 0.9, friction 0.3, the
//! box walls of the same material), and the run ends when it rests on the bottom (slower than
//! 1 % of its peak after touching).
//!
//! **Torque balance**: a free, neutrally buoyant sphere at the centre of a plane Couette flow
//! (walls at $\pm H/2$ moving at $\pm U$, $\dot\gamma = 2U/H$) turns at $\omega = -\dot\gamma/2$
//! about the vorticity axis in the Stokes limit.

use super::{closed_box, Curve, Outcome};
use crate::config::Case;
use crate::simulation::Simulation;
use std::time::Instant;

/// Largest overlap with the bottom, as a fraction of the radius, of a landing that does not
/// penetrate.
pub const MAX_LANDING_OVERLAP: f64 = 0.01;

/// One ten Cate experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TenCate {
    pub name: &'static str,
    pub fluid_density: f64,
    pub viscosity: f64,
    /// Measured peak settling velocity [m/s].
    pub u_max: f64,
}

pub const TEN_CATE_E1: TenCate = TenCate {
    name: "E1",
    fluid_density: 970.0,
    viscosity: 0.373,
    u_max: 0.035986,
};

pub const TEN_CATE_E4: TenCate = TenCate {
    name: "E4",
    fluid_density: 960.0,
    viscosity: 0.058,
    u_max: 0.12224,
};

/// The settling history of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct Settling {
    /// $(t, -u_z, \text{gap to the bottom})$ after every step [s, m/s, m].
    pub history: Vec<(f64, f64, f64)>,
    pub resolution: f64,
    /// Whether the sphere came to rest on the bottom before the end time.
    pub rested: bool,
    /// The deepest overlap with the bottom over the run, as a fraction of the radius.
    pub deepest_overlap: f64,
}

impl Settling {
    /// The peak settling velocity [m/s].
    pub fn peak(&self) -> f64 {
        self.history.iter().map(|s| s.1).fold(0.0, f64::max)
    }
}

/// The ten Cate case as TOML at `scale` (1: 80 × 80 × 128 cells, d/h = 12; 2: d/h = 24).
pub fn ten_cate_case(experiment: &TenCate, scale: usize) -> String {
    let (nx, nz) = (80 * scale, 128 * scale);
    let walls = closed_box([0.1, 0.1, 0.16], [nx, nx, nz]);
    format!(
        r#"
{walls}
[fluid]
density = {rho}
viscosity = {mu}
gravity = [0.0, 0.0, -9.81]
[time]
end_time = 6.0
cfl = 0.5
[[particles]]
diameter = 0.015
density = 1120.0
position = [0.05, 0.05, 0.1275]
[contacts]
[[materials]]
name = "nylon"
young_modulus = 2.5e9
poisson_ratio = 0.4
restitution = 0.9
friction = 0.3
"#,
        rho = experiment.fluid_density,
        mu = experiment.viscosity,
    )
}

/// Runs `experiment` at `scale` until `end_time` or until the sphere rests on the bottom.
pub fn ten_cate(experiment: &TenCate, scale: usize, end_time: f64) -> Settling {
    let case = Case::from_toml(&ten_cate_case(experiment, scale), "ten_cate").expect("valid");
    let h = case.grid.spacing[0];
    let mut sim = Simulation::new(&case);
    let mut history = Vec::new();
    let (mut peak, mut touched, mut rested, mut deepest) = (0.0f64, false, false, 0.0f64);
    while sim.state.time < end_time {
        let dt = sim
            .cfl_time_step(0.5, None)
            .expect("gravity bounds the step");
        sim.step(dt);
        let p = &sim.particles[0];
        let gap = p.position.z - p.radius();
        let speed = -p.velocity.z;
        history.push((sim.state.time, speed, gap));
        peak = peak.max(speed);
        touched |= gap <= 0.0;
        deepest = deepest.max(-gap / p.radius());
        if touched && p.velocity.norm() < 0.01 * peak {
            rested = true;
            break;
        }
    }
    Settling {
        history,
        resolution: 0.015 / h,
        rested,
        deepest_overlap: deepest,
    }
}

/// The `settle verify` case of one experiment at `scale`, peak within `tolerance`.
pub fn ten_cate_case_outcome(experiment: &TenCate, scale: usize, tolerance: f64) -> Outcome {
    let clock = Instant::now();
    let run = ten_cate(experiment, scale, 6.0);
    let peak = run.peak();
    let error = (peak - experiment.u_max) / experiment.u_max;
    let landed = run.rested && run.deepest_overlap < MAX_LANDING_OVERLAP;
    let at = run
        .history
        .iter()
        .find(|s| s.1 == peak)
        .map_or(0.0, |s| s.0);
    Outcome {
        name: format!("ten_cate_{}_peak_velocity", experiment.name.to_lowercase()),
        quantity: "peak settling velocity [m/s] (relative error)".into(),
        measured: peak,
        reference: experiment.u_max,
        error: error.abs(),
        criterion: format!(
            "|u_max/u_max,exp − 1| ≤ {tolerance}, and at rest on the bottom with an overlap below {} % of the radius",
            100.0 * MAX_LANDING_OVERLAP
        ),
        passed: error.abs() <= tolerance && landed,
        source: "ten Cate et al. 2002, Phys. Fluids 14, 4012 (VALIDATION.md §1)".into(),
        detail: format!(
            "d/h = {:.0}, peak at t = {at:.3} s, {} steps, error {:+.2} %; {} at t = {:.3} s, deepest overlap {:.2e} of the radius",
            run.resolution,
            run.history.len(),
            100.0 * error,
            if run.rested { "at rest on the bottom" } else { "NOT at rest" },
            run.history.last().map_or(0.0, |s| s.0),
            run.deepest_overlap
        ),
        seconds: clock.elapsed().as_secs_f64(),
        curve: Some(Curve {
            columns: vec!["time_s", "settling_velocity_m_s", "gap_to_bottom_m"],
            rows: run.history.iter().map(|&(t, u, g)| vec![t, u, g]).collect(),
        }),
    }
}

/// `ten_cate_e1_peak_velocity` at d/h = 24, within 3 %.
pub fn ten_cate_e1_peak_velocity() -> Outcome {
    ten_cate_case_outcome(&TEN_CATE_E1, 2, 0.03)
}

/// `ten_cate_e4_peak_velocity` at d/h = 24, within 3 %.
pub fn ten_cate_e4_peak_velocity() -> Outcome {
    ten_cate_case_outcome(&TEN_CATE_E4, 2, 0.03)
}

/// The spin $\omega_z/(-\dot\gamma/2)$ of a free neutrally buoyant sphere of `cells_per_diameter`
/// in Couette flow between walls `4 d` apart, at shear Reynolds number
/// $\dot\gamma d^2/\nu = 0.01$, after `viscous_times` × $d^2/\nu$.
pub fn shear_spin_ratio(cells_per_diameter: usize, viscous_times: f64) -> f64 {
    let n = 4 * cells_per_diameter;
    let d = 1.0;
    let length = 4.0 * d;
    let (nu, re) = (1.0, 0.01);
    let shear = re * nu / (d * d);
    let wall = 0.5 * shear * length;
    let h = length / n as f64;
    let text = format!(
        r#"
[domain]
size = [{length}, {length}, {length}]
cells = [{n}, {n}, {n}]
[boundary]
x_min = "periodic"
x_max = "periodic"
y_min = {{ type = "wall", velocity = [-{wall}, 0.0, 0.0] }}
y_max = {{ type = "wall", velocity = [{wall}, 0.0, 0.0] }}
z_min = "periodic"
z_max = "periodic"
[fluid]
density = 1.0
viscosity = {nu}
[time]
steps = 1
dt = {dt}
[[particles]]
diameter = {d}
density = 1.0
position = [2.0, 2.0, 2.0]
"#,
        dt = 0.5 * h * h / nu
    );
    let case = Case::from_toml(&text, "shear_spin").expect("valid");
    let mut sim = Simulation::new(&case);
    // Start from the linear shear profile.
    let grid = sim.grid().clone();
    let u = &mut sim.state.velocity[0];
    for k in 0..u.dims[2] {
        for j in 0..u.dims[1] {
            let y = grid.centre(1, j) - 2.0;
            for i in 0..u.dims[0] {
                u.set(i, j, k, shear * y);
            }
        }
    }
    sim.state.previous_velocity = sim.state.velocity.clone();
    let dt = 0.5 * h * h / nu;
    let steps = (viscous_times * d * d / nu / dt).ceil() as usize;
    for _ in 0..steps {
        sim.step(dt);
    }
    sim.particles[0].angular_velocity.z / (-0.5 * shear)
}

/// `shear_sphere_rotation`: ω = −γ̇/2 within 2 % at d/h = 16.
pub fn shear_sphere_rotation() -> Outcome {
    let clock = Instant::now();
    let ratio = shear_spin_ratio(16, 1.0);
    Outcome {
        name: "shear_sphere_rotation".into(),
        quantity: "ω_z / (−γ̇/2) of a free neutrally buoyant sphere".into(),
        measured: ratio,
        reference: 1.0,
        error: (ratio - 1.0).abs(),
        criterion: "within 2 %".into(),
        passed: (ratio - 1.0).abs() <= 0.02,
        source: "Stokes-flow torque balance (Jeffery 1922; VALIDATION.md §0 St, issue 4)".into(),
        detail: "d/h = 16, walls 4 d apart, γ̇d²/ν = 0.01, after one d²/ν".into(),
        seconds: clock.elapsed().as_secs_f64(),
        curve: None,
    }
}
