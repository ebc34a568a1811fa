//! `suspension`: a triply periodic cube of $W$ diameters holding free spheres at the solid
//! volume fraction $\phi$, one size or two, placed at random without overlap (`[packing]`),
//! colliding through Hertz–Mindlin contacts with lubrication (`[contacts]`), gravity along
//! $-z$, and the mean pressure gradient that balances the mixture weight,
//!
//! $$\mathbf b = -\frac{\rho_m}{\rho_f}\,\mathbf g,\qquad
//!   \rho_m = \rho_f + \frac{1}{V}\sum_p V_p\,(\rho_p - \rho_f),$$
//!
//! over the spheres actually placed (their count is rounded). The result is the hindered
//! settling velocity, the spheres' mean velocity relative to the fluid's (`run::terminal`).
//!
//! `[suspension]` takes the groups and reference scales of `[settling]` (ρ_p/ρ_f, Ga, Y, n, d,
//! ρ_f, g, the regularisation), with $d$ the large spheres' diameter, and: φ; a second,
//! smaller species of diameter `size_ratio` $d$ holding `small_share` of the solid volume; the
//! packing's `seed`; $d/\Delta x$ and $W$; the contact material (`contact_material`); and the
//! run's `duration` $d/u_g$ and `steps_per_relaxation` (of the smallest sphere's relaxation
//! time).

use super::contact_material::ContactInputs;
use super::settling_column::{resolve_groups, GroupInputs, Settling};
use super::{
    axis_cells, float3, invalid, mixture_body_force, periodic_box, positive_or, read_inputs,
    resolution, table, time_table,
};
use crate::config::{CaseError, MIN_CELLS_PER_DIAMETER};
use crate::observe::relaxation_time;
use crate::particles::{species_counts, Species};
use serde::Deserialize;
use std::f64::consts::PI;
use toml::Value;

/// The dimensionless table of a suspension.
pub const SUSPENSION_TABLE: &str = "suspension";

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct Inputs {
    #[serde(flatten)]
    groups: GroupInputs,
    volume_fraction: Option<f64>,
    size_ratio: Option<f64>,
    small_share: Option<f64>,
    seed: Option<i64>,
    cells_per_diameter: Option<f64>,
    width: Option<f64>,
    duration: Option<f64>,
    steps_per_relaxation: Option<f64>,
    #[serde(flatten)]
    contact: ContactInputs,
}

/// Default cube side [d].
pub const DEFAULT_WIDTH: f64 = 8.0;
/// Default longest run [d/u_g].
pub const DEFAULT_DURATION: f64 = 400.0;
/// The case keys of a `[suspension]` table.
pub(super) fn generate(inputs: Value, file: &str) -> Result<toml::Table, CaseError> {
    let name = SUSPENSION_TABLE;
    let key = |input: &str| format!("{name}.{input}");
    let inputs: Inputs = read_inputs(inputs, name, file)?;
    let settling = resolve_groups(&inputs.groups, name, file)?;
    let phi = inputs.volume_fraction.ok_or_else(|| CaseError::Missing {
        file: file.into(),
        key: key("volume_fraction"),
        hint: "φ, the solid volume fraction, e.g. 0.1".into(),
    })?;
    if !(phi > 0.0 && phi < 0.5) {
        return Err(invalid(
            &key("volume_fraction"),
            "be in (0, 0.5)",
            phi,
            file,
        ));
    }
    let ratio = positive_or(name, "size_ratio", inputs.size_ratio, 1.0, file)?;
    if ratio > 1.0 {
        return Err(invalid(
            &key("size_ratio"),
            "be ≤ 1 (the small spheres' diameter over d, the large ones')",
            ratio,
            file,
        ));
    }
    let small_share = match (ratio < 1.0, inputs.small_share) {
        (true, Some(w)) if w > 0.0 && w < 1.0 => w,
        (true, Some(w)) => return Err(invalid(&key("small_share"), "be in (0, 1)", w, file)),
        (true, None) => {
            return Err(CaseError::Missing {
                file: file.into(),
                key: key("small_share"),
                hint: "the small spheres' share of the solid volume, e.g. 0.5".into(),
            })
        }
        (false, Some(w)) => {
            return Err(invalid(
                &key("small_share"),
                "come with a size_ratio below 1 (a second species)",
                w,
                file,
            ))
        }
        (false, None) => 0.0,
    };
    let seed = inputs.seed.unwrap_or(0);
    if seed < 0 {
        return Err(invalid(&key("seed"), "be ≥ 0", seed, file));
    }
    let per_d = resolution(inputs.cells_per_diameter, name, file)?;
    if ratio * per_d < MIN_CELLS_PER_DIAMETER {
        return Err(invalid(
            &format!("{name}.size_ratio × {name}.cells_per_diameter"),
            &format!("be ≥ {MIN_CELLS_PER_DIAMETER} (the small spheres' cells per diameter)"),
            format!("{ratio} × {per_d} = {}", ratio * per_d),
            file,
        ));
    }
    let width = positive_or(name, "width", inputs.width, DEFAULT_WIDTH, file)?;
    let duration = positive_or(name, "duration", inputs.duration, DEFAULT_DURATION, file)?;
    let cells = axis_cells(
        &key("width"),
        width,
        per_d,
        &key("cells_per_diameter"),
        true,
        file,
    )?;

    let Settling {
        diameter: d,
        fluid_density: rho_f,
        particle_density: rho_p,
        gravity: g,
        velocity_scale: u_g,
        reference_viscosity,
        fluid: mut fluid_table,
    } = settling;
    let size = [width * d; 3];
    let volume: f64 = size.iter().product();
    let species: Vec<Species> = [(d, 1.0 - small_share), (ratio * d, small_share)]
        .into_iter()
        .filter(|&(_, share)| share > 0.0)
        .map(|(diameter, share)| Species {
            diameter,
            density: rho_p,
            share,
            material: 0,
        })
        .collect();
    let counts = species_counts(&species, phi, volume);
    if counts.iter().sum::<usize>() < 2 {
        return Err(invalid(
            &key("volume_fraction"),
            "give two or more spheres in the box (raise it or the width)",
            format!("φ = {phi} in a cube of {width} d: {counts:?} spheres"),
            file,
        ));
    }
    let excess_mass: f64 = species
        .iter()
        .zip(&counts)
        .map(|(s, &n)| n as f64 * PI * s.diameter.powi(3) / 6.0 * (rho_p - rho_f))
        .sum();
    let gravity = [0.0, 0.0, -g];
    let body_force = mixture_body_force(gravity, rho_f, excess_mass, volume);
    fluid_table.insert("gravity".into(), float3(gravity));
    fluid_table.insert("body_force".into(), float3(body_force));

    let species_tables = species
        .iter()
        .map(|s| {
            Value::Table(table([
                ("diameter", Value::Float(s.diameter)),
                ("density", Value::Float(s.density)),
                ("share", Value::Float(s.share)),
            ]))
        })
        .collect();
    let packing = table([
        ("seed", Value::Integer(seed)),
        ("volume_fraction", Value::Float(phi)),
        ("species", Value::Array(species_tables)),
    ]);
    let [contacts, materials] = inputs.contact.tables(d, u_g, name, file)?;
    let smallest = ratio * d;
    let [domain, boundary] = periodic_box(size, [cells; 3]);
    Ok(table([
        domain,
        boundary,
        ("fluid", Value::Table(fluid_table)),
        (
            "time",
            time_table(
                duration * d / u_g,
                relaxation_time(smallest, rho_p, rho_f, reference_viscosity),
                inputs.steps_per_relaxation,
                name,
                file,
            )?,
        ),
        ("packing", Value::Table(packing)),
        contacts,
        materials,
    ]))
}
