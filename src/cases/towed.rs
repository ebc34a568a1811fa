//! `towed`: one sphere held fixed in a uniform stream $U$ along $x$ (the frame of a sphere towed
//! at $U$ through fluid at rest), in a periodic box of $L \times W \times W$ diameters whose
//! last three diameters along the stream are the fringe that turns the wake back into the
//! uniform stream. No gravity: the drag is the $x$ force on the sphere.
//!
//! `[towed]` resolves against the reference scales $d$, $\rho_f$, $U$ (defaults 10 mm,
//! 1000 kg/m³, 0.1 m/s): $K = \rho_f U^{2-n} d^n/\mathrm{Re}$ (Re is $\mathrm{Re}_{PL}$, the
//! Newtonian Re for $n = 1$), $\tau_y = \mathrm{Bi}\,K (U/d)^n$, the shear-rate scale $U/d$, and
//! the run lasts at most `duration` $d/U$. The sphere sits $4d$ downstream of the fringe's end.

use super::regularisation::{Fluid, RegularisationInputs};
use super::{float3, int3, invalid, periodic_cells, positive, read_inputs, table};
use crate::config::{CaseError, MIN_CELLS_PER_DIAMETER};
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
    diameter: Option<f64>,
    fluid_density: Option<f64>,
    speed: Option<f64>,
    #[serde(flatten)]
    regularisation: RegularisationInputs,
}

/// Default box length along the stream and width [d].
pub const DEFAULT_LENGTH: f64 = 16.0;
pub const DEFAULT_WIDTH: f64 = 8.0;
/// The fringe's length [d] and the sphere's distance downstream of the box's start [d].
pub const FRINGE_LENGTH: f64 = 3.0;
pub const SPHERE_POSITION: f64 = 4.0;
/// Default longest run [d/U].
pub const DEFAULT_DURATION: f64 = 40.0;

/// The case keys of a `[towed]` table.
pub(super) fn generate(inputs: Value, file: &str) -> Result<toml::Table, CaseError> {
    let key = |name: &str| format!("{TOWED_TABLE}.{name}");
    let inputs: Inputs = read_inputs(inputs, TOWED_TABLE, file)?;
    let reynolds = inputs.reynolds.ok_or_else(|| CaseError::Missing {
        file: file.into(),
        key: key("reynolds"),
        hint: "Re = ρ_f U^(2−n) d^n / K, e.g. 1".into(),
    })?;
    let reynolds = positive(&key("reynolds"), reynolds, file)?;
    let bi = inputs.bingham;
    if !(bi.is_finite() && bi >= 0.0) {
        return Err(invalid(&key("bingham"), "be ≥ 0", bi, file));
    }
    let n = positive(&key("flow_index"), inputs.flow_index.unwrap_or(1.0), file)?;
    let per_d = inputs.cells_per_diameter.unwrap_or(MIN_CELLS_PER_DIAMETER);
    if !(per_d.is_finite() && per_d >= MIN_CELLS_PER_DIAMETER) {
        return Err(invalid(
            &key("cells_per_diameter"),
            &format!("be ≥ {MIN_CELLS_PER_DIAMETER} (the immersed boundary's least resolution)"),
            per_d,
            file,
        ));
    }
    let length = positive(
        &key("length"),
        inputs.length.unwrap_or(DEFAULT_LENGTH),
        file,
    )?;
    if length < SPHERE_POSITION + FRINGE_LENGTH + 2.0 {
        return Err(invalid(
            &key("length"),
            "be ≥ 9 diameters (4 upstream, 2 past the sphere, 3 of fringe)",
            length,
            file,
        ));
    }
    let width = positive(&key("width"), inputs.width.unwrap_or(DEFAULT_WIDTH), file)?;
    let duration = positive(
        &key("duration"),
        inputs.duration.unwrap_or(DEFAULT_DURATION),
        file,
    )?;
    let d = positive(&key("diameter"), inputs.diameter.unwrap_or(0.01), file)?;
    let rho_f = positive(
        &key("fluid_density"),
        inputs.fluid_density.unwrap_or(1000.0),
        file,
    )?;
    let u = positive(&key("speed"), inputs.speed.unwrap_or(0.1), file)?;
    let cells_per_diameter = key("cells_per_diameter");
    let along = periodic_cells(&key("length"), length, per_d, &cells_per_diameter, file)?;
    let across = periodic_cells(&key("width"), width, per_d, &cells_per_diameter, file)?;

    let consistency = rho_f * u.powf(2.0 - n) * d.powf(n) / reynolds;
    let fluid = Fluid {
        density: rho_f,
        yield_stress: bi * consistency * (u / d).powf(n),
        consistency,
        flow_index: n,
        shear_rate: u / d,
    };
    let fluid_table = fluid.table(&inputs.regularisation, TOWED_TABLE, file)?;
    let size = [length * d, width * d, width * d];
    let periodic = Value::String("periodic".into());
    let faces = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];
    let boundary: toml::Table = faces
        .iter()
        .map(|f| (f.to_string(), periodic.clone()))
        .collect();
    let particle = table([
        ("diameter", Value::Float(d)),
        ("density", Value::Float(rho_f)),
        (
            "position",
            float3([SPHERE_POSITION * d, 0.5 * size[1], 0.5 * size[2]]),
        ),
        ("motion", Value::String("fixed".into())),
    ]);
    let stream = table([
        ("velocity", float3([u, 0.0, 0.0])),
        (
            "fringe",
            Value::Array(vec![
                Value::Float((length - FRINGE_LENGTH) * d),
                Value::Float(length * d),
            ]),
        ),
    ]);
    Ok(table([
        (
            "domain",
            Value::Table(table([
                ("size", float3(size)),
                ("cells", int3([along, across, across])),
            ])),
        ),
        ("boundary", Value::Table(boundary)),
        ("fluid", Value::Table(fluid_table)),
        ("stream", Value::Table(stream)),
        (
            "time",
            Value::Table(table([("end_time", Value::Float(duration * d / u))])),
        ),
        ("particles", Value::Array(vec![Value::Table(particle)])),
    ]))
}
