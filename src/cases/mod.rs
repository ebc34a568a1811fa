//! Case kinds: the scenarios a sweep runs, named by `kind = "…"` at the top of a case file.
//!
//! | kind | what | dimensionless table |
//! |---|---|---|
//! | `settling-box` | one free sphere released in a closed box (ten Cate et al. 2002), landing through its contacts | `[settling]`: as a column, with the release height and the contact material |
//! | `settling-column` | one free sphere in a triply periodic column, the mean pressure gradient balancing the mixture weight | `[settling]`: $\rho_p/\rho_f$, Ga, Y, n, $d/\Delta x$ |
//! | `towed` | one sphere held in a triply periodic box through which the fluid is driven at the mean velocity $U$ (drag at a chosen Re and Bi) | `[towed]`: Re, Bi, n, $d/\Delta x$ |
//! | `suspension` | free spheres (one size or two) at volume fraction $\phi$ in a triply periodic cube, with contacts and the mixture-weight balance | `[suspension]`: $\rho_p/\rho_f$, Ga, Y, n, $\phi$, $d/\Delta x$ |
//!
//! A kind's dimensionless table is resolved against reference scales ($d$, $\rho_f$, $g$ or $U$)
//! into ordinary case keys before validation (`expand`); a key the table sets may not also be
//! given. The resolved case is written back in full, dimensional, with its `kind`, and the kind's
//! rules are checked on the validated case however it was given (`check`), so a hand-written
//! `settling-column` without the mixture-weight balance is refused.

mod contact_material;
mod regularisation;
mod rules;
mod settling_column;
mod suspension;
mod towed;
mod unbounded;

pub use rules::check;
pub use settling_column::{mixture_body_force, SETTLING_TABLE};
pub use suspension::SUSPENSION_TABLE;
pub use towed::TOWED_TABLE;

use crate::config::{multigrid_friendly, CaseError, MIN_CELLS_PER_DIAMETER};

/// What a case is, as far as its terminal state and summary go.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Kind {
    SettlingBox,
    SettlingColumn,
    Towed,
    Suspension,
}

impl Kind {
    pub const NAMES: &'static str =
        "\"settling-box\", \"settling-column\", \"towed\", \"suspension\"";

    pub fn parse(name: &str) -> Option<Kind> {
        match name {
            "settling-box" => Some(Kind::SettlingBox),
            "settling-column" => Some(Kind::SettlingColumn),
            "towed" => Some(Kind::Towed),
            "suspension" => Some(Kind::Suspension),
            _ => None,
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Kind::SettlingBox => "settling-box",
            Kind::SettlingColumn => "settling-column",
            Kind::Towed => "towed",
            Kind::Suspension => "suspension",
        }
    }

    /// Whether the spheres move freely under gravity (their settling velocity is the result).
    pub fn is_settling(&self) -> bool {
        matches!(
            self,
            Kind::SettlingBox | Kind::SettlingColumn | Kind::Suspension
        )
    }
}

/// Resolves a kind's dimensionless table in `table` (the parsed case file) into case keys, and
/// removes it. A table without its kind, or a generated key also given, is an error.
pub fn expand(table: &mut toml::Table, file: &str) -> Result<(), CaseError> {
    let kind = match table.get("kind") {
        None => None,
        Some(toml::Value::String(name)) => {
            Some(Kind::parse(name).ok_or_else(|| CaseError::Invalid {
                file: file.into(),
                key: "kind".into(),
                rule: format!("be one of {}", Kind::NAMES),
                value: format!("\"{name}\""),
            })?)
        }
        Some(other) => {
            return Err(CaseError::Type {
                file: file.into(),
                key: "kind".into(),
                message: format!("expected a string, found {}", other.type_str()),
            })
        }
    };
    let owners: [(&str, &[Kind]); 3] = [
        (SETTLING_TABLE, &[Kind::SettlingColumn, Kind::SettlingBox]),
        (TOWED_TABLE, &[Kind::Towed]),
        (SUSPENSION_TABLE, &[Kind::Suspension]),
    ];
    for (name, owned_by) in owners {
        let Some(inputs) = table.remove(name) else {
            continue;
        };
        let Some(kind) = kind.filter(|k| owned_by.contains(k)) else {
            let names: Vec<String> = owned_by
                .iter()
                .map(|k| format!("kind = \"{}\"", k.name()))
                .collect();
            return Err(CaseError::Invalid {
                file: file.into(),
                key: name.into(),
                rule: format!("come with {}", names.join(" or ")),
                value: kind.map_or("no kind".into(), |k| format!("kind = \"{}\"", k.name())),
            });
        };
        let generated = match kind {
            Kind::SettlingColumn | Kind::SettlingBox => {
                settling_column::generate(inputs, kind, file)?
            }
            Kind::Suspension => suspension::generate(inputs, file)?,
            Kind::Towed => towed::generate(inputs, file)?,
        };
        merge(table, generated, name, "", file)?;
    }
    Ok(())
}

/// Puts every key of `generated` into `table`; a key already there is an error.
fn merge(
    table: &mut toml::Table,
    generated: toml::Table,
    source: &str,
    prefix: &str,
    file: &str,
) -> Result<(), CaseError> {
    for (key, value) in generated {
        let path = format!("{prefix}{key}");
        match (table.get_mut(&key), value) {
            (None, value) => {
                table.insert(key, value);
            }
            (Some(toml::Value::Table(inner)), toml::Value::Table(value)) => {
                merge(inner, value, source, &format!("{path}."), file)?
            }
            (Some(_), _) => {
                return Err(CaseError::Invalid {
                    file: file.into(),
                    key: path,
                    rule: format!("be left out: [{source}] sets it; give one or the other"),
                    value: "a value".into(),
                })
            }
        }
    }
    Ok(())
}

/// Reads a dimensionless table into its serde struct, errors naming `name.key`.
fn read_inputs<T: serde::de::DeserializeOwned>(
    inputs: toml::Value,
    name: &str,
    file: &str,
) -> Result<T, CaseError> {
    serde_path_to_error::deserialize(inputs).map_err(|e| {
        let path = e.path().to_string();
        let path = if path.is_empty() || path == "." {
            name.to_string()
        } else {
            format!("{name}.{path}")
        };
        crate::config::map_serde_error(file, &path, &e.inner().to_string())
    })
}

/// A `toml::Table` from `(key, value)` pairs.
fn table<const N: usize>(entries: [(&str, toml::Value); N]) -> toml::Table {
    entries
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
}

fn float3(v: [f64; 3]) -> toml::Value {
    toml::Value::Array(v.iter().map(|&x| toml::Value::Float(x)).collect())
}

fn int3(v: [usize; 3]) -> toml::Value {
    toml::Value::Array(v.iter().map(|&x| toml::Value::Integer(x as i64)).collect())
}

/// Default time steps per relaxation time (see [`time_table`]).
pub const DEFAULT_STEPS_PER_RELAXATION: f64 = 20.0;

/// The `[time]` table of a run lasting `end_time` [s] with steps of at most
/// $\tau/N$, $\tau = (\rho_p + \rho_f/2)\,d^2/(18\,\mu_c)$ the relaxation time of the sphere
/// at the viscosity `viscosity` $\mu_c$ of the case's shear-rate scale and $N$ =
/// `steps_per_relaxation`. An accuracy bound, not a stability one (the coupling is implicit):
/// a sphere moving half a cell a step through the grid has a time-step error of 1.2–1.7 % in
/// its drag at the CFL step, 0.1–0.3 % at $\tau/20$ (docs/VALIDATION.md, issue 20).
fn time_table(
    end_time: f64,
    relaxation: f64,
    steps_per_relaxation: Option<f64>,
    table_name: &str,
    file: &str,
) -> Result<toml::Value, CaseError> {
    let n = positive(
        &format!("{table_name}.steps_per_relaxation"),
        steps_per_relaxation.unwrap_or(DEFAULT_STEPS_PER_RELAXATION),
        file,
    )?;
    Ok(toml::Value::Table(table([
        ("end_time", toml::Value::Float(end_time)),
        ("dt_max", toml::Value::Float(relaxation / n)),
    ])))
}

/// The cells per diameter of a dimensionless table (`None`: the least the immersed boundary
/// allows).
fn resolution(value: Option<f64>, table_name: &str, file: &str) -> Result<f64, CaseError> {
    let per_d = value.unwrap_or(MIN_CELLS_PER_DIAMETER);
    if per_d.is_finite() && per_d >= MIN_CELLS_PER_DIAMETER {
        return Ok(per_d);
    }
    Err(invalid(
        &format!("{table_name}.cells_per_diameter"),
        &format!("be ≥ {MIN_CELLS_PER_DIAMETER} (the immersed boundary's least resolution)"),
        per_d,
        file,
    ))
}

/// Checks an input that may be zero (a yield stress).
fn non_negative(key: &str, value: f64, file: &str) -> Result<f64, CaseError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(key, "be ≥ 0", value, file))
    }
}

/// The `[domain]` and `[boundary]` tables of a case.
type DomainTables = [(&'static str, toml::Value); 2];

/// The `[domain]` and `[boundary]` tables of a triply periodic box of `size` [m] and `cells`.
fn periodic_box(size: [f64; 3], cells: [usize; 3]) -> DomainTables {
    bounded_box(size, cells, "periodic")
}

/// The `[domain]` and `[boundary]` tables of a closed box of `size` [m] and `cells`, a wall at
/// rest on every face.
fn walled_box(size: [f64; 3], cells: [usize; 3]) -> DomainTables {
    bounded_box(size, cells, "wall")
}

/// The `[domain]` and `[boundary]` tables of a box of `size` [m] and `cells` with `face` on
/// every face.
fn bounded_box(size: [f64; 3], cells: [usize; 3], face: &str) -> DomainTables {
    let faces = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];
    let boundary = faces
        .iter()
        .map(|f| (f.to_string(), toml::Value::String(face.into())))
        .collect();
    [
        (
            "domain",
            toml::Value::Table(table([("size", float3(size)), ("cells", int3(cells))])),
        ),
        ("boundary", toml::Value::Table(boundary)),
    ]
}

/// One `[[particles]]` entry: a sphere of `diameter` and `density` at `position`.
fn sphere(diameter: f64, density: f64, position: [f64; 3], motion: &str) -> toml::Value {
    let entry = table([
        ("diameter", toml::Value::Float(diameter)),
        ("density", toml::Value::Float(density)),
        ("position", float3(position)),
        ("motion", toml::Value::String(motion.into())),
    ]);
    toml::Value::Array(vec![toml::Value::Table(entry)])
}

/// Default reference scales of a dimensionless table: $d$ [m] and $\rho_f$ [kg/m³].
pub const DEFAULT_DIAMETER: f64 = 0.01;
pub const DEFAULT_FLUID_DENSITY: f64 = 1000.0;

/// The positive input `table_name.name`, or `default` when it is not given.
fn positive_or(
    table_name: &str,
    name: &str,
    value: Option<f64>,
    default: f64,
    file: &str,
) -> Result<f64, CaseError> {
    positive(
        &format!("{table_name}.{name}"),
        value.unwrap_or(default),
        file,
    )
}

/// Checks a positive input.
fn positive(key: &str, value: f64, file: &str) -> Result<f64, CaseError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(key, "be > 0", value, file))
    }
}

fn invalid(key: &str, rule: &str, value: impl std::fmt::Display, file: &str) -> CaseError {
    CaseError::Invalid {
        file: file.into(),
        key: key.into(),
        rule: rule.into(),
        value: value.to_string(),
    }
}

/// The cells along an axis of `length` diameters at `per_diameter` cells each: a whole number
/// the multigrid coarsens (a power of two along a `periodic` axis, `config::multigrid_friendly`).
fn axis_cells(
    key: &str,
    length: f64,
    per_diameter: f64,
    per_diameter_key: &str,
    periodic: bool,
    file: &str,
) -> Result<usize, CaseError> {
    let cells = length * per_diameter;
    let n = cells.round() as usize;
    let rule = if (cells - n as f64).abs() > 1e-9 {
        Some("be a whole number (the cells along the axis)".to_string())
    } else if !periodic && n < 2 {
        Some("be at least 2 (the cells between two walls)".to_string())
    } else {
        multigrid_friendly(n, periodic)
            .err()
            .map(|rule| format!("{rule} (the cells along the axis)"))
    };
    match rule {
        Some(rule) => Err(invalid(
            &format!("{key} × {per_diameter_key}"),
            &rule,
            format!("{length} × {per_diameter} = {cells}"),
            file,
        )),
        None => Ok(n),
    }
}
