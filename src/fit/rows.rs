//! The rows of a dataset (data/README.md) a fit uses: each terminal case as a sphere in its
//! fluid, the weight it carries and what was observed, a terminal velocity
//! (`steady` settling and suspension cases), an arrest (`arrested`), or the drag at a
//! prescribed speed (`steady` towed cases). Rows of any other status (`unsteady`, `peak`,
//! `failed`, `pending`, …) are not terminal states and are counted as skipped.
//!
//! `--filter COLUMN<VALUE` (also `<=`, `>`, `>=`, `=`) keeps the rows whose value passes, and
//! the rows where the column is empty (the velocity groups of an arrested row).

use super::drag_law::Sphere;
use super::error::FitError;
use super::fluid::Fluid;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What a case observed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Observation {
    /// Terminal velocity `velocity` [m/s], with its standard error [m/s] if reported.
    Settles { velocity: f64, stderr: Option<f64> },
    /// Held by the yield stress.
    Arrested,
    /// A sphere towed at `velocity` [m/s] felt `drag` [N].
    Towed { velocity: f64, drag: f64 },
}

/// One terminal case.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The line in the CSV file (the header is line 1).
    pub line: usize,
    pub case_id: String,
    pub sphere: Sphere,
    /// The weight [N] a settling sphere's drag balances (the `drag` column); for a towed
    /// sphere its measured drag.
    pub weight: f64,
    /// Whether the row is a suspension (its velocity the hindered settling velocity).
    pub suspension: bool,
    /// $\rho_p$ [kg/m³] and $|g|$ [m/s²], where given.
    pub particle_density: Option<f64>,
    pub gravity: Option<f64>,
    pub observation: Observation,
    /// Every column's text, for grouping and reporting.
    pub fields: BTreeMap<String, String>,
}

impl Row {
    /// The observed velocity [m/s], if the sphere moved.
    pub fn velocity(&self) -> Option<f64> {
        match self.observation {
            Observation::Settles { velocity, .. } | Observation::Towed { velocity, .. } => {
                Some(velocity)
            }
            Observation::Arrested => None,
        }
    }

    pub fn is_towed(&self) -> bool {
        matches!(self.observation, Observation::Towed { .. })
    }
}

/// A row filter, `COLUMN OP VALUE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Filter {
    pub column: String,
    operator: Operator,
    pub value: f64,
    /// As given.
    pub text: String,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Operator {
    Less,
    LessOrEqual,
    Greater,
    GreaterOrEqual,
    Equal,
}

impl std::str::FromStr for Filter {
    type Err = FitError;

    fn from_str(text: &str) -> Result<Self, FitError> {
        let bad = || {
            FitError::BadArgument(format!(
                "--filter {text:?} must be COLUMN OP NUMBER with OP one of <, <=, >, >=, = (e.g. re_star<1)"
            ))
        };
        let at = text.find(['<', '>', '=']).ok_or_else(bad)?;
        let (column, rest) = text.split_at(at);
        let (operator, number) = [
            ("<=", Operator::LessOrEqual),
            (">=", Operator::GreaterOrEqual),
            ("<", Operator::Less),
            (">", Operator::Greater),
            ("=", Operator::Equal),
        ]
        .into_iter()
        .find_map(|(symbol, op)| rest.strip_prefix(symbol).map(|n| (op, n)))
        .ok_or_else(bad)?;
        let value: f64 = number.trim().parse().map_err(|_| bad())?;
        let column = column.trim();
        if column.is_empty() || !value.is_finite() {
            return Err(bad());
        }
        Ok(Filter {
            column: column.into(),
            operator,
            value,
            text: text.into(),
        })
    }
}

impl Filter {
    fn keeps(&self, field: &str) -> bool {
        let Ok(x) = field.trim().parse::<f64>() else {
            return field.trim().is_empty();
        };
        match self.operator {
            Operator::Less => x < self.value,
            Operator::LessOrEqual => x <= self.value,
            Operator::Greater => x > self.value,
            Operator::GreaterOrEqual => x >= self.value,
            Operator::Equal => x == self.value,
        }
    }
}

/// The rows of a dataset file, with what was skipped and the file's hash.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetRows {
    pub path: PathBuf,
    /// SHA-256 of the file's bytes, hex.
    pub sha256: String,
    /// Data rows in the file.
    pub total: usize,
    pub rows: Vec<Row>,
    /// Rows not used, by reason (their status, or the filter that dropped them).
    pub skipped: BTreeMap<String, usize>,
    /// The column names, in file order.
    pub columns: Vec<String>,
}

/// Columns every dataset must have, and why.
const REQUIRED: [(&str, &str); 9] = [
    ("status", "says whether a case reached its terminal state"),
    ("kind", "says what a case's velocity means"),
    ("fluid_density", "the groups need"),
    ("yield_stress", "the groups need"),
    ("consistency", "the groups need"),
    ("flow_index", "the groups need"),
    ("diameter", "the groups need"),
    ("drag", "is the weight a settling sphere carries"),
    ("velocity", "is the observed terminal velocity"),
];

/// Reads `path`, keeping the terminal rows that pass `filters`.
pub fn read_dataset(path: &Path, filters: &[Filter]) -> Result<DatasetRows, FitError> {
    let read_error = |reason: String| FitError::Read {
        path: path.into(),
        reason,
    };
    let bytes = std::fs::read(path).map_err(|e| read_error(e.to_string()))?;
    let sha256 = Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let columns: Vec<String> = reader
        .headers()
        .map_err(|e| read_error(e.to_string()))?
        .iter()
        .map(String::from)
        .collect();
    let missing = |column: &str, why: &str| FitError::MissingColumn {
        path: path.into(),
        column: column.into(),
        why: why.into(),
    };
    for (column, why) in REQUIRED {
        if !columns.iter().any(|c| c == column) {
            return Err(missing(column, why));
        }
    }
    for filter in filters {
        if !columns.contains(&filter.column) {
            return Err(missing(&filter.column, "--filter names"));
        }
    }
    let mut dataset = DatasetRows {
        path: path.into(),
        sha256,
        total: 0,
        rows: Vec::new(),
        skipped: BTreeMap::new(),
        columns: columns.clone(),
    };
    for (index, record) in reader.records().enumerate() {
        let line = index + 2;
        let record = record.map_err(|e| read_error(format!("line {line}: {e}")))?;
        dataset.total += 1;
        let fields: BTreeMap<String, String> = columns
            .iter()
            .cloned()
            .zip(record.iter().map(String::from))
            .collect();
        if let Some(filter) = filters.iter().find(|f| !f.keeps(&fields[&f.column])) {
            *dataset
                .skipped
                .entry(format!("filter {}", filter.text))
                .or_default() += 1;
            continue;
        }
        match parse_row(path, line, fields)? {
            Parsed::Row(row) => dataset.rows.push(*row),
            Parsed::Skipped(reason) => *dataset.skipped.entry(reason).or_default() += 1,
        }
    }
    Ok(dataset)
}

enum Parsed {
    Row(Box<Row>),
    Skipped(String),
}

fn parse_row(
    path: &Path,
    line: usize,
    fields: BTreeMap<String, String>,
) -> Result<Parsed, FitError> {
    let status = fields["status"].as_str();
    let kind = fields["kind"].as_str();
    let terminal = matches!(
        (status, kind),
        ("steady" | "arrested", "settling-column" | "suspension") | ("steady", "towed")
    );
    if !terminal {
        return Ok(Parsed::Skipped(
            if status == "steady" || status == "arrested" {
                format!("{status} {kind}")
            } else {
                status.to_string()
            },
        ));
    }
    let bad = |column: &str, rule: &str| FitError::BadValue {
        path: path.into(),
        line,
        column: column.into(),
        value: fields.get(column).cloned().unwrap_or_default(),
        rule: rule.into(),
    };
    let optional = |column: &str| -> Result<Option<f64>, FitError> {
        match fields.get(column).map(|s| s.trim()) {
            None | Some("") => Ok(None),
            Some(text) => match text.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(bad(column, "a finite number")),
            },
        }
    };
    let positive = |column: &str| -> Result<f64, FitError> {
        match optional(column)? {
            Some(x) if x > 0.0 => Ok(x),
            _ => Err(bad(column, "a positive number")),
        }
    };
    let yield_stress = match optional("yield_stress")? {
        Some(x) if x >= 0.0 => x,
        _ => return Err(bad("yield_stress", "a number ≥ 0")),
    };
    let fluid = Fluid {
        density: positive("fluid_density")?,
        yield_stress,
        consistency: positive("consistency")?,
        flow_index: positive("flow_index")?,
    };
    let volume_fraction = match optional("volume_fraction")? {
        None => 0.0,
        Some(x) if (0.0..1.0).contains(&x) => x,
        Some(_) => return Err(bad("volume_fraction", "in [0, 1)")),
    };
    let sphere = Sphere {
        fluid,
        diameter: positive("diameter")?,
        yield_number: optional("y")?.unwrap_or(0.0),
        volume_fraction,
    };
    let weight = positive("drag")?;
    let observation = match (status, kind) {
        ("arrested", _) => Observation::Arrested,
        (_, "towed") => Observation::Towed {
            velocity: positive("velocity")?,
            drag: weight,
        },
        _ => {
            let velocity = positive("velocity")?;
            let stderr = optional("velocity_stderr")?;
            if stderr.is_some_and(|s| s <= 0.0) {
                return Err(bad("velocity_stderr", "positive, or empty"));
            }
            Observation::Settles { velocity, stderr }
        }
    };
    Ok(Parsed::Row(Box::new(Row {
        line,
        case_id: fields.get("case_id").cloned().unwrap_or_default(),
        sphere,
        weight,
        suspension: kind == "suspension",
        particle_density: optional("particle_density")?,
        gravity: optional("gravity")?,
        observation,
        fields,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filters_parse_and_keep_empty_fields() {
        let f: Filter = "re_star<=1.5".parse().unwrap();
        assert!(f.keeps("1.5") && !f.keeps("2") && f.keeps(""));
        assert!("re_star".parse::<Filter>().is_err());
        assert!("<1".parse::<Filter>().is_err());
        assert!("re<abc".parse::<Filter>().is_err());
    }
}
