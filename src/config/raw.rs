//! The case file as written: serde structs mirroring the TOML, every key optional, unknown keys
//! rejected. Units are SI throughout and stated in `docs/CASE.md`.

use super::CaseError;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawCase {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
    pub domain: Option<RawDomain>,
    pub boundary: Option<RawBoundaries>,
    pub fluid: Option<RawFluid>,
    pub time: Option<RawTime>,
    pub solver: Option<RawSolver>,
    pub output: Option<RawOutput>,
    pub health: Option<RawHealth>,
    pub ibm: Option<RawIbm>,
    pub stream: Option<RawStream>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub flow: Option<RawFlow>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame: Option<RawFrame>,
    pub packing: Option<RawPacking>,
    pub particles: Option<Vec<RawParticle>>,
    pub contacts: Option<RawContacts>,
    pub materials: Option<Vec<RawMaterial>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub terminal: Option<RawTerminal>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawTerminal {
    pub tolerance: Option<f64>,
    pub window: Option<f64>,
    pub arrest_ratio: Option<f64>,
    pub transient: Option<f64>,
    pub batches: Option<i64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawDomain {
    pub size: Option<[f64; 3]>,
    pub cells: Option<[i64; 3]>,
    pub origin: Option<[f64; 3]>,
    /// A uniform core with stretched cells around it (`stretching`).
    pub core: Option<RawCore>,
}

/// `[domain.core]`: the uniform core of a stretched grid.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawCore {
    pub lower: Option<[f64; 3]>,
    pub size: Option<[f64; 3]>,
    pub cells: Option<[i64; 3]>,
    pub max_ratio: Option<f64>,
}

/// Each face is a string (`"periodic"`, `"wall"`, `"free-slip"`) or a table
/// `{ type = "wall", velocity = [u, v, w] }`; checked in `validate`.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawBoundaries {
    pub x_min: Option<toml::Value>,
    pub x_max: Option<toml::Value>,
    pub y_min: Option<toml::Value>,
    pub y_max: Option<toml::Value>,
    pub z_min: Option<toml::Value>,
    pub z_max: Option<toml::Value>,
}

impl RawBoundaries {
    /// The six faces with their key names, in axis order.
    pub fn faces(&self) -> [(&'static str, &Option<toml::Value>); 6] {
        [
            ("x_min", &self.x_min),
            ("x_max", &self.x_max),
            ("y_min", &self.y_min),
            ("y_max", &self.y_max),
            ("z_min", &self.z_min),
            ("z_max", &self.z_max),
        ]
    }
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawFluid {
    pub density: Option<f64>,
    pub viscosity: Option<f64>,
    pub gravity: Option<[f64; 3]>,
    pub body_force: Option<[f64; 3]>,
    pub rheology: Option<RawRheology>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawRheology {
    pub model: Option<String>,
    pub viscosity: Option<f64>,
    pub yield_stress: Option<f64>,
    pub plastic_viscosity: Option<f64>,
    pub consistency: Option<f64>,
    pub flow_index: Option<f64>,
    pub minimum_shear_rate: Option<f64>,
    pub zero_shear_viscosity: Option<f64>,
    pub infinite_shear_viscosity: Option<f64>,
    pub relaxation_time: Option<f64>,
    pub regularisation: Option<String>,
    pub exponent: Option<f64>,
    pub plateau_viscosity: Option<f64>,
    pub epsilon: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawTime {
    pub end_time: Option<f64>,
    pub steps: Option<i64>,
    pub dt: Option<f64>,
    pub cfl: Option<f64>,
    pub dt_max: Option<f64>,
    pub step_limit: Option<String>,
    pub steady_tolerance: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawSolver {
    pub divergence_tolerance: Option<f64>,
    pub viscous_tolerance: Option<f64>,
    pub viscous_reduction: Option<f64>,
    pub max_cycles: Option<i64>,
    pub max_iterations: Option<i64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawOutput {
    pub series_every: Option<i64>,
    pub fields_interval: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawHealth {
    pub every: Option<i64>,
    pub max_cfl: Option<f64>,
    pub max_divergence: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawParticle {
    pub diameter: Option<f64>,
    pub density: Option<f64>,
    pub position: Option<[f64; 3]>,
    pub velocity: Option<[f64; 3]>,
    pub angular_velocity: Option<[f64; 3]>,
    pub motion: Option<String>,
    pub release_time: Option<f64>,
    pub material: Option<String>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawPacking {
    pub seed: Option<i64>,
    pub volume_fraction: Option<f64>,
    pub species: Option<Vec<RawSpecies>>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawSpecies {
    pub diameter: Option<f64>,
    pub density: Option<f64>,
    pub share: Option<f64>,
    pub material: Option<String>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawIbm {
    /// Withdrawn (issue 20): read only to say so.
    pub forcing_iterations: Option<i64>,
    pub retraction: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawStream {
    pub velocity: Option<[f64; 3]>,
    pub fringe: Option<[f64; 2]>,
    pub rate: Option<f64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawFlow {
    pub mean_velocity: Option<[f64; 3]>,
}

/// `[frame]`: the grid follows a sphere.
#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawFrame {
    pub follow: Option<i64>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawContacts {
    pub gravity: Option<[f64; 3]>,
    pub steps_per_collision: Option<f64>,
    pub impact_velocity: Option<f64>,
    pub skin: Option<f64>,
    pub wall_material: Option<String>,
    pub pipe: Option<RawPipe>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawPipe {
    pub axis: Option<String>,
    pub centre: Option<[f64; 2]>,
    pub radius: Option<f64>,
    pub material: Option<String>,
}

#[derive(Debug, Clone, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RawMaterial {
    pub name: Option<String>,
    pub young_modulus: Option<f64>,
    pub collision_time: Option<f64>,
    pub poisson_ratio: Option<f64>,
    pub restitution: Option<f64>,
    pub friction: Option<f64>,
    pub rolling_friction: Option<f64>,
}

/// Parses TOML text into the raw schema, mapping every serde error to a one-line `CaseError`.
pub fn parse(text: &str, file: &str) -> Result<RawCase, CaseError> {
    let table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        let (line, column) = e
            .span()
            .map(|span| line_and_column(text, span.start))
            .unwrap_or((0, 0));
        CaseError::Syntax {
            file: file.into(),
            line,
            column,
            message: e.message().trim().replace("\n", "; "),
        }
    })?;
    let mut table = table;
    crate::cases::expand(&mut table, file)?;
    serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        let path = e.path().to_string();
        let message = e.inner().to_string();
        map_serde_error(file, &path, &message)
    })
}

pub(crate) fn map_serde_error(file: &str, path: &str, message: &str) -> CaseError {
    // The path may end at the unknown key itself or at the table holding it.
    let join = |name: &str| {
        if path.is_empty() || path == "." {
            name.to_string()
        } else if path == name || path.ends_with(&format!(".{name}")) {
            path.to_string()
        } else {
            format!("{path}.{name}")
        }
    };
    // "unknown field `x`, expected one of `a`, `b`" (then, on a line of its own, where).
    let first_line = message.lines().next().unwrap_or("");
    let quoted: Vec<&str> = first_line.split('`').skip(1).step_by(2).collect();
    if message.starts_with("unknown field") && !quoted.is_empty() {
        CaseError::UnknownKey {
            file: file.into(),
            key: join(quoted[0]),
            allowed: quoted[1..].join(", "),
        }
    } else {
        CaseError::Type {
            file: file.into(),
            key: if path.is_empty() {
                "(top level)".into()
            } else {
                path.into()
            },
            message: message.lines().next().unwrap_or("").to_string(),
        }
    }
}

fn line_and_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.len() - before.rfind('\n').map_or(0, |p| p + 1) + 1;
    (line, column)
}

/// Serialises a raw case (normally the fully resolved one).
pub fn to_toml(raw: &RawCase) -> String {
    toml::to_string(raw).expect("a raw case always serialises")
}
