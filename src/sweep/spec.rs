//! A sweep spec (`SPEC.toml`): a base case file, axes over its keys, the design that combines
//! them and a cap on the number of cases.
//!
//! ```toml
//! base = "examples/hb_settling.toml"  # the base case, relative to the spec
//! design = "grid"                     # the Cartesian product of the axes (default), or
//!                                     # "latin-hypercube" with `samples` and `seed`
//! cap = 200                           # most cases the sweep may hold (default 1000)
//!
//! [[axes]]
//! key = "fluid.rheology.yield_stress" # a dotted key of the case file (`particles[0].density`)
//! values = [0.0, 0.5, 2.0]            # or linear = { from, to, count }
//!                                     # or log = { from, to, count } (from, to > 0)
//! ```
//!
//! A `linear` axis takes `count` equally spaced values from `from` to `to` (both included), a
//! `log` axis `count` values equally spaced in $\ln$; `count = 1` gives `from`. Rules: `base`
//! is required; at least one axis; each axis names a `key` once and has exactly one of
//! `values` (not empty), `linear` or `log` (`count` ≥ 1, finite ends); `samples` ≥ 1 only with
//! the Latin hypercube; the design's number of cases ≤ `cap`. Whether a key exists, and whether
//! a value suits it, the case file's own rules decide when the cases are built (`design`).

use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// Default cap on the number of cases.
pub const DEFAULT_CAP: usize = 1000;

/// A bad spec: the key and the rule it breaks.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}: {message}")]
pub struct SpecError {
    pub file: String,
    pub message: String,
}

impl SpecError {
    pub fn new(file: &str, message: impl Into<String>) -> Self {
        SpecError {
            file: file.into(),
            message: message.into(),
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpec {
    base: Option<String>,
    design: Option<String>,
    samples: Option<i64>,
    seed: Option<u64>,
    cap: Option<i64>,
    axes: Option<Vec<RawAxis>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAxis {
    key: Option<String>,
    values: Option<Vec<toml::Value>>,
    linear: Option<RawRange>,
    log: Option<RawRange>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRange {
    from: f64,
    to: f64,
    count: i64,
}

/// One step of a key path: a table key or an array index.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Segment {
    Name(String),
    Index(usize),
}

/// A key of the case file, as `fluid.rheology.yield_stress` or `particles[0].density`.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct KeyPath(pub Vec<Segment>);

impl KeyPath {
    /// Parses a dotted key with optional `[index]` suffixes; `None` if malformed.
    pub fn parse(text: &str) -> Option<KeyPath> {
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (name, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            let valid = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '-';
            if name.is_empty() || !name.chars().all(valid) {
                return None;
            }
            segments.push(Segment::Name(name.into()));
            while let Some(inner) = rest.strip_prefix('[') {
                let close = inner.find(']')?;
                segments.push(Segment::Index(inner[..close].parse().ok()?));
                rest = &inner[close + 1..];
            }
            if !rest.is_empty() {
                return None;
            }
        }
        Some(KeyPath(segments))
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (n, segment) in self.0.iter().enumerate() {
            match segment {
                Segment::Name(name) if n == 0 => write!(f, "{name}")?,
                Segment::Name(name) => write!(f, ".{name}")?,
                Segment::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// The values an axis takes.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    List(Vec<toml::Value>),
    Linear { from: f64, to: f64, count: usize },
    Log { from: f64, to: f64, count: usize },
}

impl AxisValues {
    /// How many values the axis has on a grid.
    pub fn count(&self) -> usize {
        match self {
            AxisValues::List(values) => values.len(),
            AxisValues::Linear { count, .. } | AxisValues::Log { count, .. } => *count,
        }
    }

    /// The value at `u` in [0, 1] along the axis: for a range its point there (in $\ln$ for
    /// `log`), for a list the entry whose share of [0, 1) holds `u`.
    pub fn at(&self, u: f64) -> toml::Value {
        match self {
            AxisValues::List(values) => {
                let k = ((u * values.len() as f64) as usize).min(values.len() - 1);
                values[k].clone()
            }
            AxisValues::Linear { from, to, .. } => toml::Value::Float(from + u * (to - from)),
            AxisValues::Log { from, to, .. } => {
                toml::Value::Float((from.ln() + u * (to.ln() - from.ln())).exp())
            }
        }
    }

    /// The `k`-th of the grid's values.
    pub fn grid_value(&self, k: usize) -> toml::Value {
        match self {
            AxisValues::List(values) => values[k].clone(),
            AxisValues::Linear { from, .. } | AxisValues::Log { from, .. } if k == 0 => {
                toml::Value::Float(*from)
            }
            AxisValues::Linear { to, count, .. } | AxisValues::Log { to, count, .. }
                if k + 1 == *count =>
            {
                toml::Value::Float(*to)
            }
            _ => self.at(k as f64 / (self.count() - 1) as f64),
        }
    }
}

/// One axis of the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub key: KeyPath,
    pub values: AxisValues,
}

/// How the axes combine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// Every combination.
    Grid,
    /// `samples` points, each axis's range cut into `samples` strata, one point per stratum
    /// and axis, the strata paired at random (seeded).
    LatinHypercube { samples: usize, seed: u64 },
}

/// A validated spec.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    /// The spec file, as named in messages.
    pub file: String,
    /// The base case file.
    pub base: PathBuf,
    pub design: Design,
    pub cap: usize,
    pub axes: Vec<Axis>,
}

impl Spec {
    /// Reads and validates the spec at `path`.
    pub fn load(path: &Path) -> Result<Spec, SpecError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SpecError::new(&file, format!("cannot read: {e}")))?;
        let folder = path.parent().unwrap_or(Path::new(""));
        Spec::from_toml(&text, &file, folder)
    }

    /// Validates spec text; `file` names it in messages, `folder` is where `base` is relative to.
    pub fn from_toml(text: &str, file: &str, folder: &Path) -> Result<Spec, SpecError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| SpecError::new(file, e.message().trim()))?;
        let raw: RawSpec =
            serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
                let path = e.path().to_string();
                let at = if path == "." {
                    String::new()
                } else {
                    format!("{path}: ")
                };
                SpecError::new(file, format!("{at}{}", e.inner()))
            })?;
        let bad = |message: String| SpecError::new(file, message);
        let base = raw
            .base
            .ok_or_else(|| bad("base is required (the case file the axes change)".into()))?;
        let design = match raw.design.as_deref().unwrap_or("grid") {
            "grid" => {
                if raw.samples.is_some() {
                    return Err(bad(
                        "samples is for design = \"latin-hypercube\" only (a grid takes every combination)".into(),
                    ));
                }
                Design::Grid
            }
            "latin-hypercube" => match raw.samples {
                Some(n) if n >= 1 => Design::LatinHypercube {
                    samples: n as usize,
                    seed: raw.seed.unwrap_or(1),
                },
                Some(n) => return Err(bad(format!("samples must be ≥ 1, got {n}"))),
                None => {
                    return Err(bad(
                        "samples is required with design = \"latin-hypercube\"".into()
                    ))
                }
            },
            other => {
                return Err(bad(format!(
                    "design must be \"grid\" or \"latin-hypercube\", got \"{other}\""
                )))
            }
        };
        let cap = match raw.cap {
            None => DEFAULT_CAP,
            Some(c) if c >= 1 => c as usize,
            Some(c) => return Err(bad(format!("cap must be ≥ 1, got {c}"))),
        };
        let raw_axes = raw.axes.unwrap_or_default();
        if raw_axes.is_empty() {
            return Err(bad("axes must hold at least one [[axes]] table".into()));
        }
        let mut axes: Vec<Axis> = Vec::new();
        for (n, axis) in raw_axes.into_iter().enumerate() {
            let name = format!("axes[{n}]");
            let text = axis
                .key
                .ok_or_else(|| bad(format!("{name}.key is required")))?;
            let key = KeyPath::parse(&text).ok_or_else(|| {
                bad(format!(
                    "{name}.key must be a dotted case key such as fluid.viscosity or particles[0].density, got \"{text}\""
                ))
            })?;
            if let Some(earlier) = axes.iter().position(|a| a.key == key) {
                return Err(bad(format!(
                    "{name}.key must differ from axes[{earlier}].key, got \"{key}\" twice"
                )));
            }
            let values = match (axis.values, axis.linear, axis.log) {
                (Some(values), None, None) => {
                    if values.is_empty() {
                        return Err(bad(format!("{name}.values must not be empty")));
                    }
                    AxisValues::List(values)
                }
                (None, Some(r), None) => {
                    let (from, to, count) = range(&bad, &format!("{name}.linear"), &r)?;
                    AxisValues::Linear { from, to, count }
                }
                (None, None, Some(r)) => {
                    let (from, to, count) = range(&bad, &format!("{name}.log"), &r)?;
                    if from <= 0.0 || to <= 0.0 {
                        return Err(bad(format!(
                            "{name}.log.from and .to must be > 0, got {from} and {to}"
                        )));
                    }
                    AxisValues::Log { from, to, count }
                }
                _ => {
                    return Err(bad(format!(
                        "{name} must have exactly one of values, linear or log"
                    )))
                }
            };
            axes.push(Axis { key, values });
        }
        let spec = Spec {
            file: file.into(),
            base: folder.join(base),
            design,
            cap,
            axes,
        };
        let count = spec.case_count();
        if count > spec.cap {
            return Err(bad(format!(
                "cap must be ≥ the number of cases the design gives ({count}), got {}; shrink the axes or raise cap",
                spec.cap
            )));
        }
        Ok(spec)
    }

    /// The number of cases the design gives.
    pub fn case_count(&self) -> usize {
        match self.design {
            Design::Grid => self
                .axes
                .iter()
                .map(|a| a.values.count())
                .fold(1usize, |n, c| n.saturating_mul(c)),
            Design::LatinHypercube { samples, .. } => samples,
        }
    }
}

fn range(
    bad: &impl Fn(String) -> SpecError,
    name: &str,
    r: &RawRange,
) -> Result<(f64, f64, usize), SpecError> {
    if !r.from.is_finite() || !r.to.is_finite() {
        return Err(bad(format!(
            "{name}.from and .to must be finite, got {} and {}",
            r.from, r.to
        )));
    }
    if r.count < 1 {
        return Err(bad(format!("{name}.count must be ≥ 1, got {}", r.count)));
    }
    Ok((r.from, r.to, r.count as usize))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(text: &str) -> Result<Spec, SpecError> {
        Spec::from_toml(text, "spec.toml", Path::new("sweeps"))
    }

    #[test]
    fn keys_parse_with_indices_and_print_back() {
        let key = KeyPath::parse("particles[0].density").unwrap();
        assert_eq!(
            key.0,
            vec![
                Segment::Name("particles".into()),
                Segment::Index(0),
                Segment::Name("density".into())
            ]
        );
        assert_eq!(key.to_string(), "particles[0].density");
        for bad in ["", "a..b", "a[", "a[x]", "a[0]b", "a b"] {
            assert_eq!(KeyPath::parse(bad), None, "{bad}");
        }
    }

    #[test]
    fn a_grid_multiplies_its_axes_and_ranges_include_both_ends() {
        let s = spec(
            "base = \"b.toml\"\n[[axes]]\nkey = \"fluid.viscosity\"\nlog = { from = 0.01, to = 1.0, count = 3 }\n[[axes]]\nkey = \"fluid.density\"\nvalues = [1000.0, 1100.0]",
        )
        .unwrap();
        assert_eq!(s.base, Path::new("sweeps/b.toml"));
        assert_eq!(s.case_count(), 6);
        let log = &s.axes[0].values;
        assert_eq!(log.grid_value(0), toml::Value::Float(0.01));
        assert_eq!(log.grid_value(2), toml::Value::Float(1.0));
        let middle = log.grid_value(1).as_float().unwrap();
        assert!((middle - 0.1).abs() < 1e-15, "{middle}");
    }

    #[test]
    fn bad_specs_name_the_key_and_the_rule() {
        let axis = "[[axes]]\nkey = \"fluid.viscosity\"\n";
        for (text, expected) in [
            ("[[axes]]\nkey = \"a\"\nvalues = [1]", "base is required"),
            ("base = \"b\"", "axes must hold at least one"),
            ("base = \"b\"\nbogus = 1", "unknown field `bogus`"),
            (
                &format!("base = \"b\"\n{axis}values = []"),
                "axes[0].values must not be empty",
            ),
            (
                &format!("base = \"b\"\n{axis}linear = {{ from = 1.0, to = 2.0, count = 0 }}"),
                "axes[0].linear.count must be ≥ 1, got 0",
            ),
            (
                &format!("base = \"b\"\n{axis}log = {{ from = 0.0, to = 2.0, count = 3 }}"),
                "axes[0].log.from and .to must be > 0",
            ),
            (
                &format!("base = \"b\"\n{axis}"),
                "axes[0] must have exactly one of",
            ),
            (
                &format!("base = \"b\"\n{axis}values = [1]\n{axis}values = [2]"),
                "axes[1].key must differ from axes[0].key",
            ),
            (
                &format!(
                    "base = \"b\"\ncap = 3\n{axis}linear = {{ from = 1.0, to = 2.0, count = 4 }}"
                ),
                "cap must be ≥ the number of cases the design gives (4), got 3",
            ),
            (
                &format!("base = \"b\"\ndesign = \"latin-hypercube\"\n{axis}values = [1]"),
                "samples is required",
            ),
            (
                &format!("base = \"b\"\nsamples = 3\n{axis}values = [1]"),
                "samples is for design",
            ),
            (
                "base = \"b\"\n[[axes]]\nkey = \"fluid..viscosity\"\nvalues = [1]",
                "axes[0].key must be a dotted case key",
            ),
        ] {
            let message = spec(text).unwrap_err().to_string();
            assert!(message.contains(expected), "{text}: {message}");
            assert!(message.starts_with("spec.toml: "), "{message}");
        }
    }
}
