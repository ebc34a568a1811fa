//! `settling-column`: one free sphere in a triply periodic column of $W \times W \times H$
//! diameters, gravity along $-z$, and a mean pressure gradient that balances the weight of the
//! mixture, so that the column as a whole does not accelerate:
//!
//! $$\mathbf b = -\frac{\rho_m}{\rho_f}\,\mathbf g,\qquad
//!   \rho_m = \rho_f + \phi\,(\rho_p - \rho_f),\quad \phi = \frac{\pi d^3/6}{W^2 H d^3}.$$
//!
//! The fluid feels $\mathbf g + \mathbf b$, the sphere $\mathbf g$ and (through its surface) the
//! pressure gradient $\rho_f\mathbf b$ per unit volume, a net $(\rho_p - \rho_m)V_p\mathbf g$; the
//! fluid flows back past the sphere so that the total momentum stays zero, and the settling
//! velocity is the sphere's velocity relative to the mean velocity of the fluid. A periodic
//! column, not a domain that follows the sphere: it needs no inflow or outflow conditions, its
//! only error is the confinement by the sphere's periodic images (a drag excess that falls as
//! $d/W$; docs/VALIDATION.md gives it), and the same box with the sphere held in a stream is the
//! `towed` case.
//!
//! With `unbounded = true` the sphere settles instead through the lab's fluid at rest, on a
//! grid that follows it (`[frame]`, `particles::frame`): the domain of `cases::unbounded`, a
//! uniform core of `core` diameters (default 2) at `cells_per_diameter` stretched (ratio ≤
//! `max_ratio`, default 1.1) to faces `far_field` diameters (default 25) from the sphere, the
//! fluid at rest on the free-stream faces and leaving through the outflow face in the wake (the
//! top for a heavy sphere, the bottom for a light one). The fluid's weight is the hydrostatic
//! pressure's, with no body force, and the settling velocity is the sphere's own, $U = U_p$:
//! there are no images, so no confinement, however far the sphere falls.
//!
//! With `kind = "settling-box"` the same table gives a `settling-box` instead: a closed box of
//! $W \times W \times H$ diameters (default $8 \times 8 \times 16$), walls at rest on every face, no
//! body force, the sphere on the box's axis `release_height` diameters above the floor, and the
//! contacts of its landing (`contact_material`).
//!
//! `[settling]` resolves against the reference scales $d$, $\rho_f$, $g$ (defaults 10 mm,
//! 1000 kg/m³, 9.81 m/s²): $\rho_p = (\rho_p/\rho_f)\,\rho_f$,
//! $u_g = \sqrt{|\rho_p/\rho_f - 1|\,g d}$, $K = \rho_f u_g^{2-n} d^n/\mathrm{Ga}$,
//! $\tau_y = Y\,\Delta\rho\,g d$, the shear-rate scale $u_g/d$, and the run lasts at most
//! `duration` $d/u_g$ with steps of at most $\tau/N$ (`steps_per_relaxation`, see
//! `time_table`).

use super::contact_material::ContactInputs;
use super::regularisation::{Fluid, RegularisationInputs};
use super::unbounded::Unbounded;
use super::{
    axis_cells, float3, invalid, non_negative, periodic_box, positive, positive_or, read_inputs,
    resolution, sphere, table, time_table, walled_box, Kind,
};
use super::{DEFAULT_DIAMETER, DEFAULT_FLUID_DENSITY};
use crate::config::CaseError;
use crate::observe::relaxation_time;
use serde::Deserialize;
use std::f64::consts::PI;
use toml::Value;

/// The dimensionless table of a settling column.
pub const SETTLING_TABLE: &str = "settling";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Inputs {
    #[serde(flatten)]
    groups: GroupInputs,
    cells_per_diameter: Option<f64>,
    width: Option<f64>,
    height: Option<f64>,
    duration: Option<f64>,
    steps_per_relaxation: Option<f64>,
    /// A box only: the sphere's starting height above the floor [d].
    release_height: Option<f64>,
    /// A box only: the contacts of its landing.
    #[serde(flatten)]
    contact: ContactInputs,
    /// A column only: the sphere in the lab's unbounded fluid, on a grid that follows it.
    #[serde(default)]
    unbounded: bool,
    far_field: Option<f64>,
    core: Option<f64>,
    max_ratio: Option<f64>,
}

/// The inputs every settling case shares, one sphere or many: its groups, regularisation and
/// reference scales.
#[derive(Debug, Clone, Deserialize)]
pub(super) struct GroupInputs {
    density_ratio: Option<f64>,
    galileo: Option<f64>,
    #[serde(default)]
    yield_number: f64,
    flow_index: Option<f64>,
    diameter: Option<f64>,
    fluid_density: Option<f64>,
    gravity: Option<f64>,
    // Not a flattened `RegularisationInputs`: serde cannot refuse unknown keys through two
    // levels of flattening.
    regularisation: Option<String>,
    regularisation_number: Option<f64>,
}

/// A settling case's scales and fluid, resolved from its [`GroupInputs`].
pub(super) struct Settling {
    /// $d$ [m].
    pub diameter: f64,
    pub fluid_density: f64,
    pub particle_density: f64,
    /// $|\mathbf g|$ [m/s²] (along $-z$).
    pub gravity: f64,
    /// $u_g$ [m/s].
    pub velocity_scale: f64,
    /// $\mu_c = K (u_g/d)^{n-1}$ [Pa s].
    pub reference_viscosity: f64,
    /// The `[fluid]` table without gravity and body force.
    pub fluid: toml::Table,
}

/// Resolves the groups of a settling case given in the table `table_name`.
pub(super) fn resolve_groups(
    inputs: &GroupInputs,
    table_name: &str,
    file: &str,
) -> Result<Settling, CaseError> {
    let key = |name: &str| format!("{table_name}.{name}");
    let required = |value: Option<f64>, name: &str, hint: &str| {
        value.ok_or_else(|| CaseError::Missing {
            file: file.into(),
            key: key(name),
            hint: hint.into(),
        })
    };
    let ratio = positive(
        &key("density_ratio"),
        required(inputs.density_ratio, "density_ratio", "ρ_p/ρ_f, e.g. 2.5")?,
        file,
    )?;
    if (ratio - 1.0).abs() < 1e-6 {
        return Err(invalid(
            &key("density_ratio"),
            "differ from 1 (a neutrally buoyant sphere does not settle)",
            ratio,
            file,
        ));
    }
    let galileo = positive(
        &key("galileo"),
        required(
            inputs.galileo,
            "galileo",
            "Ga = ρ_f u_g^(2−n) d^n / K, e.g. 10",
        )?,
        file,
    )?;
    let y = non_negative(&key("yield_number"), inputs.yield_number, file)?;
    let n = positive_or(table_name, "flow_index", inputs.flow_index, 1.0, file)?;
    let d = positive_or(
        table_name,
        "diameter",
        inputs.diameter,
        DEFAULT_DIAMETER,
        file,
    )?;
    let rho_f = positive_or(
        table_name,
        "fluid_density",
        inputs.fluid_density,
        DEFAULT_FLUID_DENSITY,
        file,
    )?;
    let g = positive_or(table_name, "gravity", inputs.gravity, 9.81, file)?;
    let rho_p = ratio * rho_f;
    let u_g = ((ratio - 1.0).abs() * g * d).sqrt();
    let fluid = Fluid {
        density: rho_f,
        yield_stress: y * (rho_p - rho_f).abs() * g * d,
        consistency: rho_f * u_g.powf(2.0 - n) * d.powf(n) / galileo,
        flow_index: n,
        shear_rate: u_g / d,
    };
    Ok(Settling {
        diameter: d,
        fluid_density: rho_f,
        particle_density: rho_p,
        gravity: g,
        velocity_scale: u_g,
        reference_viscosity: fluid.consistency * fluid.shear_rate.powf(n - 1.0),
        fluid: fluid.table(
            &RegularisationInputs {
                regularisation: inputs.regularisation.clone(),
                regularisation_number: inputs.regularisation_number,
            },
            table_name,
            file,
        )?,
    })
}

/// Default column width and height [d].
pub const DEFAULT_WIDTH: f64 = 8.0;
pub const DEFAULT_HEIGHT: f64 = 32.0;
/// Default height of a settling box [d] (its width is the column's).
pub const DEFAULT_BOX_HEIGHT: f64 = 16.0;
/// Default release height of a box's sphere, as a fraction of the box's height.
pub const DEFAULT_RELEASE: f64 = 0.75;
/// Default longest run [d/u_g].
pub const DEFAULT_DURATION: f64 = 200.0;

/// The body force [m/s²] on the fluid of a periodic box of `volume` that balances the mixture
/// weight, the spheres in it weighing `excess_mass` $= \sum_p V_p(\rho_p - \rho_f)$ [kg]
/// more than the fluid they displace: $\rho_m = \rho_f + \sum_p V_p(\rho_p - \rho_f)/V$.
pub fn mixture_body_force(
    gravity: [f64; 3],
    fluid_density: f64,
    excess_mass: f64,
    volume: f64,
) -> [f64; 3] {
    let mixture = fluid_density + excess_mass / volume;
    gravity.map(|g| -g * mixture / fluid_density)
}

/// The case keys of a `[settling]` table, for a column or (`kind` = `SettlingBox`) a box.
pub(super) fn generate(inputs: Value, kind: Kind, file: &str) -> Result<toml::Table, CaseError> {
    let key = |name: &str| format!("{SETTLING_TABLE}.{name}");
    let inputs: Inputs = read_inputs(inputs, SETTLING_TABLE, file)?;
    let is_box = kind == Kind::SettlingBox;
    if !inputs.unbounded {
        Unbounded::refuse_without_it(
            [inputs.far_field, inputs.core, inputs.max_ratio],
            SETTLING_TABLE,
            file,
        )?;
    }
    if is_box && inputs.unbounded {
        return Err(invalid(
            &key("unbounded"),
            "be given only with kind = \"settling-column\" (a box is closed)",
            true,
            file,
        ));
    }
    let box_only = [
        ("release_height", inputs.release_height.is_some()),
        ("restitution", inputs.contact.restitution.is_some()),
        ("friction", inputs.contact.friction.is_some()),
        ("collision_time", inputs.contact.collision_time.is_some()),
    ];
    if let Some((name, _)) = box_only.iter().find(|(_, given)| *given && !is_box) {
        return Err(invalid(
            &key(name),
            "be given only with kind = \"settling-box\" (a column's sphere never lands)",
            "a value",
            file,
        ));
    }
    let settling = resolve_groups(&inputs.groups, SETTLING_TABLE, file)?;
    let per_d = resolution(inputs.cells_per_diameter, SETTLING_TABLE, file)?;
    let duration = positive_or(
        SETTLING_TABLE,
        "duration",
        inputs.duration,
        DEFAULT_DURATION,
        file,
    )?;
    let time = time_table(
        duration * settling.diameter / settling.velocity_scale,
        relaxation_time(
            settling.diameter,
            settling.particle_density,
            settling.fluid_density,
            settling.reference_viscosity,
        ),
        inputs.steps_per_relaxation,
        SETTLING_TABLE,
        file,
    )?;
    if inputs.unbounded {
        return unbounded(&inputs, settling, per_d, time, file);
    }
    let width = positive_or(SETTLING_TABLE, "width", inputs.width, DEFAULT_WIDTH, file)?;
    let default_height = if is_box {
        DEFAULT_BOX_HEIGHT
    } else {
        DEFAULT_HEIGHT
    };
    let height = positive_or(
        SETTLING_TABLE,
        "height",
        inputs.height,
        default_height,
        file,
    )?;
    let cells_per_diameter = key("cells_per_diameter");
    let across = axis_cells(
        &key("width"),
        width,
        per_d,
        &cells_per_diameter,
        !is_box,
        file,
    )?;
    let along = axis_cells(
        &key("height"),
        height,
        per_d,
        &cells_per_diameter,
        !is_box,
        file,
    )?;
    let release = inputs.release_height.unwrap_or(DEFAULT_RELEASE * height);
    if is_box && !(release > 0.5 && release < height - 0.5) {
        return Err(invalid(
            &key("release_height"),
            &format!(
                "keep the sphere inside the box, in (0.5, height − 0.5) = (0.5, {})",
                height - 0.5
            ),
            release,
            file,
        ));
    }

    let Settling {
        diameter: d,
        fluid_density: rho_f,
        particle_density: rho_p,
        gravity: g,
        velocity_scale: u_g,
        fluid: mut fluid_table,
        ..
    } = settling;
    let size = [width * d, width * d, height * d];
    let gravity = [0.0, 0.0, -g];
    fluid_table.insert("gravity".into(), float3(gravity));
    if !is_box {
        let excess_mass = (rho_p - rho_f) * PI * d.powi(3) / 6.0;
        let body_force = mixture_body_force(gravity, rho_f, excess_mass, size.iter().product());
        fluid_table.insert("body_force".into(), float3(body_force));
    }
    let cells = [across, across, along];
    let [domain, boundary] = if is_box {
        walled_box(size, cells)
    } else {
        periodic_box(size, cells)
    };
    let centre = [0.5 * size[0], 0.5 * size[1], release * d];
    let mut keys = table([
        domain,
        boundary,
        ("fluid", Value::Table(fluid_table)),
        ("time", time),
        ("particles", sphere(d, rho_p, centre, "free")),
    ]);
    if is_box {
        for (name, value) in inputs.contact.tables(d, u_g, SETTLING_TABLE, file)? {
            keys.insert(name.into(), value);
        }
    }
    Ok(keys)
}

/// The case keys of a sphere settling through unbounded fluid on a grid that follows it (see
/// the module doc), with its `[time]` table.
fn unbounded(
    inputs: &Inputs,
    settling: Settling,
    per_d: f64,
    time: Value,
    file: &str,
) -> Result<toml::Table, CaseError> {
    let key = |name: &str| format!("{SETTLING_TABLE}.{name}");
    let box_keys = [
        ("width", inputs.width.is_some()),
        ("height", inputs.height.is_some()),
    ];
    let far = Unbounded::new(
        inputs.far_field,
        inputs.core,
        inputs.max_ratio,
        box_keys,
        SETTLING_TABLE,
        file,
    )?;
    let (d, rho_p) = (settling.diameter, settling.particle_density);
    // The wake trails above a heavy sphere, below a light one.
    let wake = if rho_p > settling.fluid_density {
        "z_max"
    } else {
        "z_min"
    };
    let (tables, centre) = far.domain(
        d,
        per_d,
        [0.0; 3],
        wake,
        &key("cells_per_diameter"),
        &key("core"),
        file,
    )?;
    let [domain, boundary] = tables;
    let mut fluid_table = settling.fluid;
    fluid_table.insert("gravity".into(), float3([0.0, 0.0, -settling.gravity]));
    let frame = table([("follow", Value::Integer(0))]);
    Ok(table([
        domain,
        boundary,
        ("fluid", Value::Table(fluid_table)),
        ("time", time),
        ("particles", sphere(d, rho_p, centre, "free")),
        ("frame", Value::Table(frame)),
    ]))
}
