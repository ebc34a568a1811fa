//! The dataset's columns: name, type, unit and definition, in table order. `data/README.md`
//! documents the same list (a test checks that it names every column), and the summary fields
//! they come from are `observe::Summary`'s.

/// How a column's values are stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColumnType {
    Text,
    Number,
    Integer,
}

/// One column of the dataset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnSpec {
    pub name: &'static str,
    /// The summary section it is read from (`""` for the case's own entries).
    pub section: &'static str,
    pub kind: ColumnType,
    pub unit: &'static str,
}

const fn column(
    name: &'static str,
    section: &'static str,
    kind: ColumnType,
    unit: &'static str,
) -> ColumnSpec {
    ColumnSpec {
        name,
        section,
        kind,
        unit,
    }
}

use ColumnType::{Integer, Number, Text};

/// Columns that describe the case in the sweep, before the summary's.
pub const CASE_COLUMNS: [ColumnSpec; 5] = [
    column("case_id", "", Text, "-"),
    column("case_index", "", Integer, "-"),
    column("status", "", Text, "-"),
    column("error", "", Text, "-"),
    column("settle_version", "", Text, "-"),
];

/// Columns read from `summary.json`, section by section.
pub const SUMMARY_COLUMNS: [ColumnSpec; 35] = [
    column("kind", "", Text, "-"),
    column("rheology", "inputs", Text, "-"),
    column("regularisation", "inputs", Text, "-"),
    column(
        "regularisation_parameter",
        "inputs",
        Number,
        "s, Pa s or 1/s",
    ),
    column("fluid_density", "inputs", Number, "kg/m³"),
    column("yield_stress", "inputs", Number, "Pa"),
    column("consistency", "inputs", Number, "Pa sⁿ"),
    column("flow_index", "inputs", Number, "-"),
    column("gravity", "inputs", Number, "m/s²"),
    column("diameter", "inputs", Number, "m"),
    column("particle_density", "inputs", Number, "kg/m³"),
    column("density_ratio", "inputs", Number, "-"),
    column("volume_fraction", "inputs", Number, "-"),
    column("cells_per_diameter", "inputs", Number, "-"),
    column("towing_speed", "inputs", Number, "m/s"),
    column("ga", "groups", Number, "-"),
    column("y", "groups", Number, "-"),
    column("y_g", "groups", Number, "-"),
    column("re", "groups", Number, "-"),
    column("re_pl", "groups", Number, "-"),
    column("re_star", "groups", Number, "-"),
    column("bi", "groups", Number, "-"),
    column("cd", "groups", Number, "-"),
    column("x", "groups", Number, "-"),
    column("st", "groups", Number, "-"),
    column("velocity", "outputs", Number, "m/s"),
    column("velocity_stderr", "outputs", Number, "m/s"),
    column("creep_velocity", "outputs", Number, "m/s"),
    column("drag", "outputs", Number, "N"),
    column("envelope_along", "outputs", Number, "d"),
    column("envelope_across", "outputs", Number, "d"),
    column("steps", "run", Integer, "-"),
    column("time", "run", Number, "s"),
    column("stop_reason", "run", Text, "-"),
    column("wall_time", "run", Number, "s"),
];

/// The prefix of a sweep axis's column: `axis.KEY` holds the value the spec gave `KEY`.
pub const AXIS_PREFIX: &str = "axis.";
