//! The cases of a sweep: the design's points, each written into the base case file and
//! validated by the case file's own rules, with a stable id.
//!
//! A grid enumerates every combination, the last axis fastest. A Latin hypercube of $n$
//! samples gives sample $k$ the value at $u_{a,k} = (\pi_a(k) + r_{a,k})/n$ along each axis
//! $a$ (`AxisValues::at`), with $\pi_a$ a random permutation of $0..n$ and $r_{a,k}$ uniform
//! in $[0, 1)$, both from the seeded ChaCha8 stream: each axis's $n$ strata hold one sample
//! each. A case's id is the first 16 hex digits of the SHA-256 of its resolved case file (the
//! `case.toml` its run writes, every default filled in), so the same case has the same id in
//! any sweep, in any order.

use super::spec::{Design, KeyPath, Segment, Spec, SpecError};
use crate::config::Input;
use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepCase {
    /// Its place in the design.
    pub index: usize,
    pub id: String,
    /// The value of each axis.
    pub inputs: Vec<(KeyPath, toml::Value)>,
    /// The case file, resolved.
    pub resolved: String,
}

/// The id of a resolved case file.
pub fn case_id(resolved: &str) -> String {
    let digest = Sha256::digest(resolved.as_bytes());
    digest[..8].iter().map(|b| format!("{b:02x}")).collect()
}

/// The design's points: for each case, the value of each axis.
pub fn points(spec: &Spec) -> Vec<Vec<toml::Value>> {
    match spec.design {
        Design::Grid => {
            let counts: Vec<usize> = spec.axes.iter().map(|a| a.values.count()).collect();
            (0..spec.case_count())
                .map(|k| {
                    // k in mixed radix, the last axis the fastest digit.
                    let mut digits = vec![0; counts.len()];
                    let mut rest = k;
                    for a in (0..counts.len()).rev() {
                        digits[a] = rest % counts[a];
                        rest /= counts[a];
                    }
                    let values = digits.iter().zip(&spec.axes);
                    values.map(|(&i, axis)| axis.values.grid_value(i)).collect()
                })
                .collect()
        }
        Design::LatinHypercube { samples, seed } => {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut uniform = move || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
            let columns: Vec<Vec<toml::Value>> = spec
                .axes
                .iter()
                .map(|axis| {
                    let mut strata: Vec<usize> = (0..samples).collect();
                    for i in (1..samples).rev() {
                        let j = ((uniform() * (i + 1) as f64) as usize).min(i);
                        strata.swap(i, j);
                    }
                    strata
                        .iter()
                        .map(|&s| axis.values.at((s as f64 + uniform()) / samples as f64))
                        .collect()
                })
                .collect();
            (0..samples)
                .map(|k| columns.iter().map(|c| c[k].clone()).collect())
                .collect()
        }
    }
}

/// Sets the part of `key` from segment `depth` on to `value` inside `here`, creating missing
/// tables on its way; a list index must exist in the base case.
fn set(
    here: &mut toml::Value,
    key: &KeyPath,
    depth: usize,
    value: toml::Value,
) -> Result<(), String> {
    let Some(segment) = key.0.get(depth) else {
        *here = value;
        return Ok(());
    };
    let parent = KeyPath(key.0[..depth].to_vec());
    let child = match (segment, here) {
        (Segment::Name(name), toml::Value::Table(table)) => table
            .entry(name.clone())
            .or_insert_with(|| match key.0.get(depth + 1) {
                Some(Segment::Index(_)) => toml::Value::Array(Vec::new()),
                _ => toml::Value::Table(toml::Table::new()),
            }),
        (Segment::Index(i), toml::Value::Array(items)) => {
            let len = items.len();
            items.get_mut(*i).ok_or_else(|| {
                format!("{parent}[{i}] does not exist: the base case has {len} of {parent}")
            })?
        }
        (Segment::Name(_), _) => return Err(format!("{parent} is not a table in the base case")),
        (Segment::Index(_), _) => return Err(format!("{parent} is not a list in the base case")),
    };
    set(child, key, depth + 1, value)
}

/// The spec's cases, each validated; an error names the case, its inputs and the broken rule
/// (an axis key the case file does not have is an unknown key there).
pub fn cases(spec: &Spec) -> Result<Vec<SweepCase>, SpecError> {
    let bad = |message: String| SpecError::new(&spec.file, message);
    let base_name = spec.base.display().to_string();
    let text = std::fs::read_to_string(&spec.base)
        .map_err(|e| bad(format!("base {base_name}: cannot read: {e}")))?;
    let base: toml::Value =
        toml::Value::Table(text.parse().map_err(|e: toml::de::Error| {
            bad(format!("base {base_name}: {}", e.message().trim()))
        })?);
    let mut cases: Vec<SweepCase> = Vec::new();
    for (index, point) in points(spec).into_iter().enumerate() {
        let inputs: Vec<(KeyPath, toml::Value)> =
            spec.axes.iter().map(|a| a.key.clone()).zip(point).collect();
        let described = inputs
            .iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ");
        let mut case = base.clone();
        for (key, value) in &inputs {
            set(&mut case, key, 0, value.clone()).map_err(|e| bad(format!("axis {key}: {e}")))?;
        }
        let case_text = toml::to_string(&case).expect("a TOML value prints");
        let input = Input::from_toml(&case_text, &format!("case {index} ({described})"))
            .map_err(|e| bad(e.to_string()))?;
        let resolved = input.to_toml();
        let id = case_id(&resolved);
        if let Some(twin) = cases.iter().find(|c| c.id == id) {
            return Err(bad(format!(
                "axes must give distinct cases: case {index} ({described}) resolves to the same case as case {}",
                twin.index
            )));
        }
        cases.push(SweepCase {
            index,
            id,
            inputs,
            resolved,
        });
    }
    Ok(cases)
}

#[cfg(test)]
mod tests {
    use super::super::spec::{Axis, AxisValues};
    use super::*;
    use std::path::PathBuf;

    fn axis(key: &str, values: AxisValues) -> Axis {
        Axis {
            key: KeyPath::parse(key).unwrap(),
            values,
        }
    }

    fn spec(design: Design, axes: Vec<Axis>) -> Spec {
        Spec {
            file: "spec.toml".into(),
            base: PathBuf::from("sweeps/examples/cavity.toml"),
            design,
            cap: 1000,
            axes,
        }
    }

    #[test]
    fn a_grid_runs_the_last_axis_fastest() {
        let s = spec(
            Design::Grid,
            vec![
                axis("a", AxisValues::List(vec![1.into(), 2.into()])),
                axis(
                    "b",
                    AxisValues::Linear {
                        from: 0.0,
                        to: 1.0,
                        count: 3,
                    },
                ),
            ],
        );
        let p = points(&s);
        assert_eq!(p.len(), 6);
        assert_eq!(p[1], vec![toml::Value::from(1), toml::Value::Float(0.5)]);
        assert_eq!(p[3], vec![toml::Value::from(2), toml::Value::Float(0.0)]);
    }

    #[test]
    fn a_latin_hypercube_puts_one_sample_in_each_stratum_of_each_axis() {
        let n = 16;
        let s = spec(
            Design::LatinHypercube {
                samples: n,
                seed: 3,
            },
            vec![
                axis(
                    "a",
                    AxisValues::Linear {
                        from: 0.0,
                        to: 1.0,
                        count: 2,
                    },
                ),
                axis(
                    "b",
                    AxisValues::Log {
                        from: 1.0,
                        to: 1e4,
                        count: 2,
                    },
                ),
            ],
        );
        let p = points(&s);
        assert_eq!(p, points(&s), "seeded");
        for (a, to_unit) in [
            (0, (|x: f64| x) as fn(f64) -> f64),
            (1, |x: f64| x.log10() / 4.0),
        ] {
            let mut strata: Vec<usize> = p
                .iter()
                .map(|point| (to_unit(point[a].as_float().unwrap()) * n as f64) as usize)
                .collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "axis {a}");
        }
    }

    #[test]
    fn values_go_into_nested_tables_and_listed_entries() {
        let mut case: toml::Value = toml::Value::Table(
            "[fluid]\ndensity = 1.0\n[[particles]]\ndiameter = 1.0"
                .parse()
                .unwrap(),
        );
        let key = |k: &str| KeyPath::parse(k).unwrap();
        set(
            &mut case,
            &key("fluid.rheology.yield_stress"),
            0,
            2.0.into(),
        )
        .unwrap();
        set(&mut case, &key("particles[0].density"), 0, 3.0.into()).unwrap();
        assert_eq!(
            case["fluid"]["rheology"]["yield_stress"].as_float(),
            Some(2.0)
        );
        assert_eq!(case["particles"][0]["density"].as_float(), Some(3.0));
        let err = set(&mut case, &key("particles[1].density"), 0, 3.0.into()).unwrap_err();
        assert!(err.contains("particles[1] does not exist"), "{err}");
        let err = set(&mut case, &key("fluid.density.x"), 0, 3.0.into()).unwrap_err();
        assert!(err.contains("fluid.density is not a table"), "{err}");
    }

    #[test]
    fn cases_are_validated_and_get_ids_of_their_resolved_files() {
        let s = spec(
            Design::Grid,
            vec![axis(
                "fluid.viscosity",
                AxisValues::List(vec![0.01.into(), 0.02.into()]),
            )],
        );
        let cases = cases(&s).unwrap();
        assert_eq!(cases.len(), 2);
        assert_ne!(cases[0].id, cases[1].id);
        assert_eq!(cases[0].id.len(), 16);
        assert_eq!(cases[0].id, case_id(&cases[0].resolved));
        let unknown = spec(
            Design::Grid,
            vec![axis(
                "fluid.viscosityy",
                AxisValues::List(vec![0.01.into()]),
            )],
        );
        let message = super::cases(&unknown).unwrap_err().to_string();
        assert!(
            message.contains("unknown key `fluid.viscosityy`"),
            "{message}"
        );
        let twins = spec(
            Design::Grid,
            vec![axis(
                "fluid.viscosity",
                AxisValues::List(vec![0.01.into(), 0.01.into()]),
            )],
        );
        let message = super::cases(&twins).unwrap_err().to_string();
        assert!(
            message.contains("axes must give distinct cases"),
            "{message}"
        );
    }
}
