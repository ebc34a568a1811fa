//! `towed`: one sphere held fixed at the centre of a triply periodic box of $L \times W \times W$
//! diameters through which the fluid is driven along $x$ at the mean velocity $U$ (outside the
//! sphere) by the mean pressure gradient (`[flow]`, `fluid::MeanFlow`): the frame of a sphere
//! towed at $U$ through fluid at rest, among the periodic images of the box. It is the settling
//! column's box seen from its sphere, so at steady state the two are the same flow (Galilean
//! invariance) and a towed sphere at the column's Re has the column's drag. No gravity; the
//! drag is the force on the sphere less the buoyancy of the mean pressure gradient,
//! $F = \mathbf F_h\cdot\hat{\mathbf x} - \rho_f V_p a$.
//!
//! `[towed]` resolves against the reference scales $d$, $\rho_f$, $U$ (defaults 10 mm,
//! 1000 kg/m³, 0.1 m/s): $K = \rho_f U^{2-n} d^n/\mathrm{Re}$ (Re is $\mathrm{Re}_{PL}$, the
//! Newtonian Re for $n = 1$), $\tau_y = \mathrm{Bi}\,K (U/d)^n$, the shear-rate scale $U/d$, and
//! the run lasts at most `duration` $d/U$ in CFL steps. A held sphere's steady drag does not
//! depend on the step (its forcing is consistent with the viscous solve,
//! `ibm::forcing::consistent`, and the mean flow is driven inside the step): at Re 1 it is within
//! 0.04 % at νΔt/h² = 2.4 of its value at 0.27 (docs/VALIDATION.md), so nothing bounds the step
//! by a relaxation time.
//!
//! With `unbounded = true` the sphere is held instead in an unbounded stream
//! (`cases::unbounded`): a uniform core of `core` diameters (default 2) at `cells_per_diameter`,
//! stretched (ratio ≤ `max_ratio`, default 1.1) to free-stream faces upstream and along the sides
//! and an outflow face downstream, all `far_field` diameters (default 25) from the sphere; the
//! fluid starts as the free stream, nothing drives it but the faces, and the drag is the
//! hydrodynamic force, $F = \mathbf F_h\cdot\hat{\mathbf x}$. Any fluid of the kind: a
//! yield-stress one's plug crosses the far-field faces as the free stream.
//!
//! `step_limit` is the run's `time.step_limit`. A generalised Newtonian fluid in the unbounded
//! stream takes `"stability"` by default: the longer of the CFL step and the scheme's stability
//! step at the least lagged viscosity, with inexact viscous solves (`solver.viscous_reduction`),
//! a path to the steady drag only. There the approach is the step's own fixed-point iteration
//! (carried pressure, marker forces, lagged viscosity), about 0.8 a step whatever Δt once Δt is
//! many viscous times long, so the CFL path's thousands of steps buy nothing: the issue's
//! Herschel–Bulkley case (n 0.6, Bi 10, Re 0.1, d/h 16, 25 d) is steady after 41 steps, and on
//! its d/h 8, 4 d version a Δt held at a tenth of the limit gives the same drag, step for step,
//! to 2e-5 (docs/PERFORMANCE.md). On that path the drag also has a slow tail, counted in steps,
//! from the forcing and the projection solved one after the other (docs/VALIDATION.md, "What
//! the tail is, and the lever that removes it"), and the kind's terminal test (1e-3 over the
//! window) stops it about 0.25 % below the value it creeps on to,
//! the one the CFL path approaches too. The CFL path is no alternative for these fluids (at d/h
//! 8 it is still rising by 2e-6 of the drag a step after 280 steps); for a Newtonian one it is,
//! so every other case takes `"cfl"` (a Newtonian sphere's tail at the stability limit is the
//! same, 0.17 % at Re 1 and d/h 16, 0.3 % at Re 0.1 and d/h 8), and the periodic box is bounded
//! by its mean-flow force anyway.

use super::regularisation::{Fluid, RegularisationInputs};
use super::unbounded::Unbounded;
use super::{
    axis_cells, float3, invalid, non_negative, periodic_box, positive, positive_or, read_inputs,
    resolution, sphere, table,
};
use super::{DEFAULT_DIAMETER, DEFAULT_FLUID_DENSITY};
use crate::config::{CaseError, STEP_LIMIT_CFL, STEP_LIMIT_STABILITY};
use serde::Deserialize;
use toml::Value;

/// The dimensionless table of a towed sphere.
pub const TOWED_TABLE: &str = "towed";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Inputs {
    reynolds: Option<f64>,
    #[serde(default)]
    bingham: f64,
    flow_index: Option<f64>,
    cells_per_diameter: Option<f64>,
    length: Option<f64>,
    width: Option<f64>,
    duration: Option<f64>,
    steps_per_relaxation: Option<f64>,
    diameter: Option<f64>,
    fluid_density: Option<f64>,
    speed: Option<f64>,
    #[serde(default)]
    unbounded: bool,
    far_field: Option<f64>,
    core: Option<f64>,
    max_ratio: Option<f64>,
    step_limit: Option<String>,
    #[serde(flatten)]
    regularisation: RegularisationInputs,
}

/// Default box length along the flow and width [d]: the settling column's.
pub const DEFAULT_LENGTH: f64 = super::settling_column::DEFAULT_HEIGHT;
pub const DEFAULT_WIDTH: f64 = super::settling_column::DEFAULT_WIDTH;
/// Default longest run [d/U].
pub const DEFAULT_DURATION: f64 = 40.0;

/// The case keys of a `[towed]` table.
pub(super) fn generate(inputs: Value, file: &str) -> Result<toml::Table, CaseError> {
    let key = |name: &str| format!("{TOWED_TABLE}.{name}");
    let inputs: Inputs = read_inputs(inputs, TOWED_TABLE, file)?;
    if inputs.steps_per_relaxation.is_some() {
        return Err(CaseError::Withdrawn {
            file: file.into(),
            key: key("steps_per_relaxation"),
            replacement: "a held sphere's steady drag does not depend on the step, which is the \
                          CFL step (issue 20; `[time]` dt_max bounds it if wanted)"
                .into(),
        });
    }
    let reynolds = inputs.reynolds.ok_or_else(|| CaseError::Missing {
        file: file.into(),
        key: key("reynolds"),
        hint: "Re = ρ_f U^(2−n) d^n / K, e.g. 1".into(),
    })?;
    let reynolds = positive(&key("reynolds"), reynolds, file)?;
    let bi = non_negative(&key("bingham"), inputs.bingham, file)?;
    let n = positive_or(TOWED_TABLE, "flow_index", inputs.flow_index, 1.0, file)?;
    let per_d = resolution(inputs.cells_per_diameter, TOWED_TABLE, file)?;
    let duration = positive_or(
        TOWED_TABLE,
        "duration",
        inputs.duration,
        DEFAULT_DURATION,
        file,
    )?;
    let d = positive_or(
        TOWED_TABLE,
        "diameter",
        inputs.diameter,
        DEFAULT_DIAMETER,
        file,
    )?;
    let rho_f = positive_or(
        TOWED_TABLE,
        "fluid_density",
        inputs.fluid_density,
        DEFAULT_FLUID_DENSITY,
        file,
    )?;
    let u = positive_or(TOWED_TABLE, "speed", inputs.speed, 0.1, file)?;

    let generalised = bi > 0.0 || n != 1.0;
    let step_limit = step_limit(
        inputs.step_limit.as_deref(),
        inputs.unbounded,
        generalised,
        file,
    )?;

    let consistency = rho_f * u.powf(2.0 - n) * d.powf(n) / reynolds;
    let fluid = Fluid {
        density: rho_f,
        yield_stress: bi * consistency * (u / d).powf(n),
        consistency,
        flow_index: n,
        shear_rate: u / d,
    };
    let fluid_table = fluid.table(&inputs.regularisation, TOWED_TABLE, file)?;
    let fluid = ("fluid", Value::Table(fluid_table));
    let time = Value::Table(table([
        ("end_time", Value::Float(duration * d / u)),
        ("step_limit", Value::String(step_limit.into())),
    ]));
    if inputs.unbounded {
        return unbounded(&inputs, per_d, [d, rho_f, u], fluid, time, file);
    }
    Unbounded::refuse_without_it(
        [inputs.far_field, inputs.core, inputs.max_ratio],
        TOWED_TABLE,
        file,
    )?;
    let length = positive_or(TOWED_TABLE, "length", inputs.length, DEFAULT_LENGTH, file)?;
    let width = positive_or(TOWED_TABLE, "width", inputs.width, DEFAULT_WIDTH, file)?;
    let cells_per_diameter = key("cells_per_diameter");
    let along = axis_cells(
        &key("length"),
        length,
        per_d,
        &cells_per_diameter,
        true,
        file,
    )?;
    let across = axis_cells(&key("width"), width, per_d, &cells_per_diameter, true, file)?;
    let size = [length * d, width * d, width * d];
    let flow = table([("mean_velocity", float3([u, 0.0, 0.0]))]);
    let [domain, boundary] = periodic_box(size, [along, across, across]);
    Ok(table([
        domain,
        boundary,
        fluid,
        ("flow", Value::Table(flow)),
        ("time", time),
        (
            "particles",
            sphere(d, rho_f, size.map(|s| 0.5 * s), "fixed"),
        ),
    ]))
}

/// The case keys of an unbounded towed sphere (see the module doc).
fn unbounded(
    inputs: &Inputs,
    per_d: f64,
    [d, rho_f, u]: [f64; 3],
    fluid: (&'static str, Value),
    time: Value,
    file: &str,
) -> Result<toml::Table, CaseError> {
    let key = |name: &str| format!("{TOWED_TABLE}.{name}");
    let box_keys = [
        ("length", inputs.length.is_some()),
        ("width", inputs.width.is_some()),
    ];
    let far = Unbounded::new(
        inputs.far_field,
        inputs.core,
        inputs.max_ratio,
        box_keys,
        TOWED_TABLE,
        file,
    )?;
    let (tables, centre) = far.domain(
        d,
        per_d,
        [u, 0.0, 0.0],
        "x_max",
        &key("cells_per_diameter"),
        &key("core"),
        file,
    )?;
    let [domain, boundary] = tables;
    Ok(table([
        domain,
        boundary,
        fluid,
        ("time", time),
        ("particles", sphere(d, rho_f, centre, "fixed")),
    ]))
}

/// `towed.step_limit`, resolved: as given, else the stability limit for a generalised Newtonian
/// fluid in the unbounded stream (see the module doc) and the CFL step otherwise.
fn step_limit(
    given: Option<&str>,
    unbounded: bool,
    generalised: bool,
    file: &str,
) -> Result<&'static str, CaseError> {
    match given {
        None if unbounded && generalised => Ok(STEP_LIMIT_STABILITY),
        None => Ok(STEP_LIMIT_CFL),
        Some(STEP_LIMIT_CFL) => Ok(STEP_LIMIT_CFL),
        Some(STEP_LIMIT_STABILITY) => Ok(STEP_LIMIT_STABILITY),
        Some(other) => Err(invalid(
            &format!("{TOWED_TABLE}.step_limit"),
            &format!("be \"{STEP_LIMIT_CFL}\" or \"{STEP_LIMIT_STABILITY}\""),
            format!("\"{other}\""),
            file,
        )),
    }
}
